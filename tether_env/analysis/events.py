"""Tether events of a recorded run as a list: slack periods, snap loads, a failure.

Read from the recorded tension (every record step, so a slack period shorter than the record
spacing can be missed; the kernel's own counters in `dynamics.simulator.Events` see every
physics step). A slack period starts where the tension reaches zero (below zero for the
rigid link, whose constraint tension is signed); its snap load is the largest tension within
SNAP_WINDOW s after it ends, as the kernel defines it. After a failure the line carries
nothing: the record stops counting there.
"""

from __future__ import annotations

import numpy as np

from tether_env.dynamics.kernel import SNAP_WINDOW


def event_list(t, tension, rigid: bool = False, failure: float | None = None) -> list[dict]:
    """[{type, time, ...}] in time order: 'slack' (time s, duration s), 'snap' (time s,
    tension N) and 'failure' (time s, the tension just before it, N) of a record t (s),
    tension (N)."""
    t = np.asarray(t, float)
    tension = np.asarray(tension, float)
    end = t.size if failure is None else int(np.searchsorted(t, failure, side="left"))
    slack = tension[:end] < 0.0 if rigid else tension[:end] <= 0.0
    events = []
    edges = np.flatnonzero(np.diff(np.concatenate([[0], slack.astype(np.int8), [0]])))
    for start, stop in zip(edges[0::2], edges[1::2], strict=True):
        events.append({"type": "slack", "time": float(t[start]),
                       "duration": float(t[min(stop, end - 1)] - t[start])})
        if stop < end:
            window = np.flatnonzero((t[stop:end] - t[stop]) < SNAP_WINDOW) + stop
            peak = int(window[np.argmax(tension[window])])
            events.append({"type": "snap", "time": float(t[peak]),
                           "tension": float(tension[peak])})
    if failure is not None:
        before = float(tension[end - 1]) if end > 0 else float("nan")
        events.append({"type": "failure", "time": float(failure), "tension": before})
    return sorted(events, key=lambda e: e["time"])


EVENT_UNITS = "time s, duration s, tension N"

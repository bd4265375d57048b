"""Progress bars on stderr for long runs (tqdm, a core dependency), or a silent stand-in."""

from __future__ import annotations

import sys


class _Silent:
    def update(self, n=1):
        pass

    def close(self):
        pass


def progress_bar(total: float, enabled: bool, desc: str, unit: str = "s simulated",
                 scale: float = 1.0):
    """A tqdm bar on stderr counting to `total`, shown as `scale` `unit`s per count (a
    step count with scale = dt shows seconds without float round-off overshooting the
    total), or a no-op when not `enabled`."""
    if not enabled:
        return _Silent()
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr,
                unit_scale=scale if scale != 1.0 else False,
                bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} " + unit + " [{elapsed}]")


def advance_recorded(sim, n_steps: int, every: int, enabled: bool, desc: str):
    """Advance a BatchSimulator `n_steps` steps recording every `every`-th, in chunks of
    about 10 s simulated behind a progress bar; returns the records (n, n_rec, 5)."""
    import numpy as np

    dt = sim.model.dt
    chunk = max(1, int(round(10.0 / dt)) // every) * every
    parts, done = [], 0
    bar = progress_bar(n_steps, enabled, desc, scale=dt)
    while done < n_steps:
        n = min(chunk, n_steps - done)
        parts.append(sim.advance(n, record_every=every))
        done += n
        bar.update(n)
    bar.close()
    return np.concatenate(parts, axis=1)

"""Episode metrics, kept current at every control step of every member.

- subharmonic_pitch (rad): amplitude (sqrt 2 x RMS) of the pitch within +-25 % of the
  nominal floater's w1, over the episode's second half;
- harmonic_pitch (rad): the same within +-25 % of the wave frequency (regular) or the
  spectral peak frequency (irregular);
- rms_pitch, max_abs_pitch (rad): over the whole episode;
- min_tension, max_tension (N): anchor tension extremes over every physics step;
- slack_time (s): time with a slack tether;
- damper_energy (J): dissipated by the keel damper; ram_work (J): positive mechanical work
  of the ram on the line; actuator_energy (J): their sum;
- clipped_actions: actions with a component outside [-1, 1] (clipped);
- episode_return: the sum of the rewards; duration (s): simulated time;
- termination: "time_limit", "capsize", "breaking", "diverged", or "running".

The bands are order-8 Butterworth band-passes run at the control rate (`analysis.online`),
so a sinusoid in the band reads as its amplitude; in a regular sea near 2 w1 the
sub-harmonic equals `tether-env regular`'s `channels.pitch.subharmonic`.
"""

from __future__ import annotations

import math

import numpy as np

from tether_env.analysis.online import (
    ORDER,
    band_amplitudes,
    bandpass_sections,
    bandpass_sections_batch,
    track,
)
from tether_env.dynamics import layout as L

BAND = 0.25  # half-width of each band, fraction of its centre
TERMINATIONS = ("running", "time_limit", "capsize", "breaking", "diverged", "tether_failure")
UNITS = {"subharmonic_pitch": "rad", "harmonic_pitch": "rad", "rms_pitch": "rad",
         "max_abs_pitch": "rad", "min_tension": "N", "max_tension": "N", "slack_time": "s",
         "damper_energy": "J", "ram_work": "J", "actuator_energy": "J",
         "clipped_actions": "count", "episode_return": "reward", "duration": "s",
         "termination": "reason"}
KEYS = tuple(UNITS)


class EpisodeTracker:
    """Per-member running statistics of the pitch (n members, sampled every dt s)."""

    def __init__(self, n: int, w1: float, dt: float, capacity: int):
        self.dt, self.w1 = dt, w1
        self.sub = bandpass_sections(w1, BAND * w1, dt)
        self.sections = np.zeros((n, 2, ORDER, 6))
        self.sections[:, 0] = self.sub
        self.sections[:, 1] = self.sub
        self.state = np.zeros((n, 2, ORDER, 2))
        self.squares = np.zeros((n, 2, max(int(capacity), 1)), np.float32)
        self.sums = np.zeros((n, 2))
        self.counts = np.zeros(n, np.int64)
        self.sum_sq = np.zeros(n)
        self.max_abs = np.zeros(n)
        self.clipped = np.zeros(n, np.int64)
        self.returns = np.zeros(n)
        self.energy_seen = np.zeros(n)  # J, actuator energy already charged by the reward

    def start(self, i: int, wave_frequency: float) -> None:
        """Member i starts an episode in a sea of `wave_frequency` (rad/s)."""
        self.start_many([i], [wave_frequency])

    def start_many(self, idx, wave_frequencies) -> None:
        """Members idx start episodes in seas of `wave_frequencies` (rad/s), one each."""
        i = np.asarray(idx, np.int64)
        if i.size == 1:  # an integer index: cheaper than a fancy one for the scalar env
            i = int(i[0])
        nyquist = np.pi / self.dt
        centre = np.minimum(np.asarray(wave_frequencies, float), nyquist / (1 + BAND) * 0.999)
        self.sections[i, 1] = bandpass_sections_batch(centre, BAND * centre, self.dt)
        self.state[i] = 0.0
        self.sums[i] = 0.0
        self.counts[i] = 0
        self.sum_sq[i] = self.max_abs[i] = 0.0
        self.clipped[i] = 0
        self.returns[i] = 0.0
        self.energy_seen[i] = 0.0

    def grow(self) -> None:
        """Double the capacity of `squares` (episodes longer than foreseen)."""
        grown = np.zeros(self.squares.shape[:2] + (2 * self.squares.shape[2],), np.float32)
        grown[:, :, :self.squares.shape[2]] = self.squares
        self.squares = grown

    def add(self, pitch: np.ndarray, rewards: np.ndarray, clipped: np.ndarray) -> None:
        """One control step of every member: pitch (n,) rad, rewards (n,), clipped (n,)."""
        if self.counts.max() >= self.squares.shape[2]:
            self.grow()
        track(np.ascontiguousarray(pitch, float), self.sections, self.state, self.squares,
              self.sums, self.counts, self.sum_sq, self.max_abs)
        self.returns += rewards
        self.clipped += clipped

    def metrics(self, idx, events: np.ndarray, time: np.ndarray,
                termination: np.ndarray) -> dict:
        """Metrics of members idx as a dict of arrays (keys: KEYS); events the simulator's
        (n, N_EVENTS) counters, time (n,) s, termination (n,) codes into TERMINATIONS."""
        idx = np.atleast_1d(idx)
        amp = band_amplitudes(self.sums[idx], self.counts[idx])
        count = np.maximum(self.counts[idx], 1)
        ev = events[idx]
        return {
            "subharmonic_pitch": amp[:, 0], "harmonic_pitch": amp[:, 1],
            "rms_pitch": np.sqrt(self.sum_sq[idx] / count), "max_abs_pitch": self.max_abs[idx],
            "min_tension": ev[:, L.E_TMIN], "max_tension": ev[:, L.E_TMAX],
            "slack_time": ev[:, L.E_SLACK_TIME], "damper_energy": ev[:, L.E_DAMPER_ENERGY],
            "ram_work": ev[:, L.E_RAM_WORK],
            "actuator_energy": ev[:, L.E_DAMPER_ENERGY] + ev[:, L.E_RAM_WORK],
            "clipped_actions": self.clipped[idx].copy(), "episode_return": self.returns[idx],
            "duration": time[idx].copy(),
            "termination": np.array([TERMINATIONS[c] for c in termination[idx]], dtype=object),
        }


def member(metrics: dict, k: int) -> dict:
    """Row k of a dict of arrays as plain Python values (strict-JSON-able)."""
    out = {}
    for key, values in metrics.items():
        v = values[k]
        if isinstance(v, str):
            out[key] = v
        elif isinstance(v, (np.integer, int)):
            out[key] = int(v)
        else:
            v = float(v)
            out[key] = v if np.isfinite(v) else None
    return out


def from_row(values: list, finite: bool, termination: int) -> dict:
    """Plain-Python metrics (keys KEYS, strict-JSON-able: non-finite values become None) of
    one member from its numeric values in the order of KEYS without `termination` (as
    `envs.shell.metric_values` fills them), whether they are all finite, and its
    termination code (into TERMINATIONS). Written out, as the scalar env builds one every
    step."""
    sub, harm, rms, peak, t_min, t_max, slack, damper, ram, actuator, clipped, ret, dur = values
    out = {"subharmonic_pitch": sub, "harmonic_pitch": harm, "rms_pitch": rms,
           "max_abs_pitch": peak, "min_tension": t_min, "max_tension": t_max,
           "slack_time": slack, "damper_energy": damper, "ram_work": ram,
           "actuator_energy": actuator, "clipped_actions": int(clipped),
           "episode_return": ret, "duration": dur, "termination": TERMINATIONS[termination]}
    if not finite:
        out = {k: None if isinstance(v, float) and not math.isfinite(v) else v
               for k, v in out.items()}
    return out

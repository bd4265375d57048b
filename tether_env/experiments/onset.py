"""Time-domain onset of sub-harmonic pitch: growth rates and onset amplitudes by bisection.

A run "grows" when its sub-harmonic pitch grows exponentially. The criterion is the growth
rate itself, not an arbitrary level: the sub-harmonic amplitude A(t) is extracted in
consecutive windows of two sub-harmonic periods (8 pi/w) by least squares on the mean and
the harmonics w/2, w, 3w/2, 2w, 5w/2, 3w (exact for each included frequency whatever the
sampling), and sigma (1/s) is the slope of a straight-line fit of ln A(t) over the window
from `settle` s to the end of the run, or to the first time A exceeds `cap` times its
value at `settle` (beyond which the growth saturates nonlinearly) or falls below FLOOR
times it (the round-off floor). sigma > 0 grows, sigma < 0
decays; near the onset sigma passes through zero linearly in the amplitude, so the onset is
the zero crossing of sigma(a), bracketed by bisection and located in the final bracket by
linear interpolation of sigma.

Every run starts at rest in the pitch mode shape with pitch `perturbation` rad (sign from
the seed) and the wave ramped in over `ramp` s, as in `experiments.regular`. All candidates
of one bisection step (one per frequency) are integrated together in one batch.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics import layout as L
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.dynamics.simulator import BatchSimulator
from tether_env.errors import SimulationError, WaveError
from tether_env.experiments.regular import RECORD_DT, TABLE_DT, excitation_table
from tether_env.hydro import database
from tether_env.waves.limits import amplitude_limit, check_regular

PERTURBATION = 1e-3  # rad, initial pitch in the pitch mode shape
SETTLE = 20.0  # s, start of the growth-rate fit (ramp of 10 s and the pitch transient gone)
CAP = 20.0  # the fit stops where the sub-harmonic exceeds CAP x its value at `settle`
FLOOR = 1e-6  # ... or falls below FLOOR x that value (round-off floor near 1e-11 rad)
DURATION = 300.0  # s
_ORDERS = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)


@dataclass
class Growth:
    """Sub-harmonic growth of one regular-wave run."""

    omega: float  # rad/s
    amplitude: float  # m
    rate: float  # 1/s, fitted exponential growth rate of the sub-harmonic pitch
    fit_window: tuple[float, float]  # s
    time: np.ndarray = field(repr=False)  # s, window centres
    envelope: np.ndarray = field(repr=False)  # rad, sub-harmonic pitch amplitude
    diverged: bool = False

    @property
    def grows(self) -> bool:
        return self.rate > 0


def subharmonic_envelope(t: np.ndarray, x: np.ndarray, omega: float, periods: int = 2):
    """(window centres s, amplitude of the w/2 component) over consecutive windows of
    `periods` sub-harmonic periods; least squares with the mean and _ORDERS harmonics."""
    dt = t[1] - t[0]
    n_win = int(round(periods * 4 * np.pi / omega / dt))
    n = (len(t) // n_win) * n_win
    tt = t[:n].reshape(-1, n_win)
    xx = x[:n].reshape(-1, n_win)
    centres, amp = np.empty(tt.shape[0]), np.empty(tt.shape[0])
    for i in range(tt.shape[0]):
        ti = tt[i] - tt[i].mean()
        cols = [np.ones_like(ti)]
        for k in _ORDERS:
            cols += [np.cos(k * omega * tt[i]), np.sin(k * omega * tt[i])]
        coef, *_ = np.linalg.lstsq(np.column_stack(cols), xx[i], rcond=None)
        centres[i] = tt[i].mean()
        amp[i] = np.hypot(coef[1], coef[2])
    return centres, amp


def growth_rate(t: np.ndarray, x: np.ndarray, omega: float, settle: float = SETTLE,
                cap: float = CAP):
    """(sigma 1/s, (t0, t1) fit window s, window centres, envelope) of a pitch record."""
    tc, env = subharmonic_envelope(t, x, omega)
    start = int(np.searchsorted(tc, settle))
    if start >= len(tc) - 3:
        raise SimulationError(f"run of {t[-1]:.0f} s is too short for a growth-rate fit "
                              f"after {settle:g} s")
    ref = max(env[start], 1e-300)
    over = np.flatnonzero((env[start:] > cap * ref) | (env[start:] < FLOOR * ref))
    stop = start + (int(over[0]) if over.size else len(tc) - start)
    stop = max(stop, start + 4)
    sel = slice(start, stop)
    y = np.log(np.maximum(env[sel], 1e-300))
    slope = float(np.polyfit(tc[sel], y, 1)[0])
    return slope, (float(tc[start]), float(tc[stop - 1])), tc, env


def run_growth(cfg: FloaterConfig, omegas, amplitudes, duration: float = DURATION,
               ramp: float = 10.0, seed: int = 0, model: FloaterModel | None = None,
               perturbation: float = PERTURBATION, pretension: float | None = None,
               settle: float = SETTLE, cap: float = CAP,
               force_scale=(1.0, 1.0, 1.0)) -> list[Growth]:
    """Growth rate of the sub-harmonic pitch for each (omega rad/s, amplitude m) pair,
    all runs in one batch. `force_scale` multiplies the wave's (surge force, heave force,
    pitch moment), e.g. (0.1, 1, 0.1) for the paper's reduced horizontal loads."""
    omegas, amplitudes = np.broadcast_arrays(np.atleast_1d(np.asarray(omegas, float)),
                                             np.atleast_1d(np.asarray(amplitudes, float)))
    omegas, amplitudes = omegas.ravel(), amplitudes.ravel()
    for w, a in zip(omegas, amplitudes, strict=True):
        check_regular(a, w, cfg.water_depth, cfg.g)
    model = model or build_model(cfg)
    variant = cfg if pretension is None else cfg.with_pretension(pretension)
    db = database.load_for(cfg)
    sim = BatchSimulator(model, len(omegas), table_dt=TABLE_DT)
    rng = np.random.default_rng(seed)
    sign = np.where(rng.random(len(omegas)) < 0.5, -1.0, 1.0)
    params = model.params_for(variant)
    scale = np.asarray(force_scale, float)
    for i, (w, a) in enumerate(zip(omegas, amplitudes, strict=True)):
        sim.reset([i], state=model.mode_state(sign[i] * perturbation, variant), params=params,
                  table=excitation_table(db, w, a, duration, ramp) * scale)
    every = max(1, int(round(RECORD_DT / model.dt)))
    rec = sim.advance(int(round(duration / model.dt)), record_every=every)
    t = np.arange(rec.shape[1]) * every * model.dt
    out = []
    for i, (w, a) in enumerate(zip(omegas, amplitudes, strict=True)):
        ev = sim.events_of(i)
        pitch = rec[i, :, L.C_PITCH]
        if ev.diverged or not np.all(np.isfinite(pitch)):
            out.append(Growth(float(w), float(a), np.inf, (np.nan, np.nan), np.zeros(0),
                              np.zeros(0), diverged=True))
            continue
        rate, win, tc, env = growth_rate(t, pitch, w, settle, cap)
        out.append(Growth(float(w), float(a), rate, win, tc, env))
    return out


@dataclass
class Onset:
    """Time-domain onset amplitude at one frequency and its bisection history."""

    omega: float  # rad/s
    amplitude: float | None  # m, zero crossing of the growth rate (None: not bracketed)
    bracket: tuple[float, float]  # m, (decaying, growing) amplitudes of the last step
    history: list = field(default_factory=list)  # (amplitude m, rate 1/s) per run


def onset_amplitudes(cfg: FloaterConfig, omegas, low, high, steps: int = 8,
                     duration: float = DURATION, seed: int = 0,
                     model: FloaterModel | None = None, pretension: float | None = None,
                     perturbation: float = PERTURBATION, progress: bool = False,
                     force_scale=(1.0, 1.0, 1.0)) -> list[Onset]:
    """Onset amplitude (m) at each frequency (rad/s) by bisection between `low` and `high`
    (m, per frequency or scalar; high is capped at the breaking limit). The bracket ends
    are run first (one batch); then `steps` bisection steps, each one batch over every
    frequency whose bracket holds a sign change."""
    w = np.atleast_1d(np.asarray(omegas, float))
    lo = np.broadcast_to(np.asarray(low, float), w.shape).astype(float).copy()
    hi = np.broadcast_to(np.asarray(high, float), w.shape).astype(float).copy()
    lim = np.array([amplitude_limit(x, cfg.water_depth, cfg.g) for x in w])
    hi = np.minimum(hi, lim)
    if np.any(lo <= 0) or np.any(lo >= hi):
        raise WaveError("onset bisection needs 0 < low < high (m) below the breaking limit")
    model = model or build_model(cfg)
    kw = dict(duration=duration, seed=seed, model=model, pretension=pretension,
              perturbation=perturbation, force_scale=force_scale)
    bar = _bar(steps + 1, progress)
    ends = run_growth(cfg, np.concatenate([w, w]), np.concatenate([lo, hi]), **kw)
    bar.update(1)
    r_lo = np.array([g.rate for g in ends[:w.size]])
    r_hi = np.array([g.rate for g in ends[w.size:]])
    hist = [[(lo[i], r_lo[i]), (hi[i], r_hi[i])] for i in range(w.size)]
    ok = (r_lo <= 0) & (r_hi > 0)
    for _ in range(steps):
        idx = np.flatnonzero(ok)
        if idx.size == 0:
            break
        mid = 0.5 * (lo[idx] + hi[idx])
        res = run_growth(cfg, w[idx], mid, **kw)
        for j, g in zip(idx, res, strict=True):
            hist[j].append((g.amplitude, g.rate))
            if g.rate > 0:
                hi[j], r_hi[j] = g.amplitude, g.rate
            else:
                lo[j], r_lo[j] = g.amplitude, g.rate
        bar.update(1)
    bar.close()
    out = []
    for i in range(w.size):
        if not ok[i]:
            out.append(Onset(float(w[i]), None, (float(lo[i]), float(hi[i])), hist[i]))
            continue
        span = r_hi[i] - r_lo[i]
        a = lo[i] + (hi[i] - lo[i]) * (-r_lo[i] / span) if span > 0 else 0.5 * (lo[i] + hi[i])
        out.append(Onset(float(w[i]), float(a), (float(lo[i]), float(hi[i])), hist[i]))
    return out


class _NoBar:
    def update(self, n=1):
        pass

    def close(self):
        pass


def _bar(total, progress):
    if not progress:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, desc="onset bisection", unit="batch", file=sys.stderr)

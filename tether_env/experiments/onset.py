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

`orbit_floquet` is the exact Floquet analysis of the simulator's periodic response (the
variational equation of the kernel about its simulated periodic orbit, see below), and
`orbit_critical_amplitudes` its onset amplitude: they include the second-order effects of
the harmonic surge and pitch response that the first-order (linear-modulation) Floquet model
of `analysis.stability` leaves out.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit, prange

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics import kernel
from tether_env.dynamics import layout as L
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.dynamics.simulator import BatchSimulator
from tether_env.errors import ConfigError, SimulationError, WaveError
from tether_env.experiments.journal import Journal
from tether_env.experiments.progress import progress_bar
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
    if model.fk_columns:  # (Morison strips run here in still water, as they always did)
        raise SimulationError("the growth-rate runs take wave forces only: the nonlinear "
                              "hydrostatics need the wave kinematics (use tether-env "
                              "regular --hydrostatics nonlinear)")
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


def _brackets(cfg, omegas, low, high, what):
    """Frequencies (rad/s) and amplitude brackets (m), high capped at the breaking limit."""
    w = np.atleast_1d(np.asarray(omegas, float))
    lo = np.broadcast_to(np.asarray(low, float), w.shape).astype(float).copy()
    hi = np.broadcast_to(np.asarray(high, float), w.shape).astype(float).copy()
    hi = np.minimum(hi, [amplitude_limit(x, cfg.water_depth, cfg.g) for x in w])
    if np.any(lo <= 0) or np.any(lo >= hi):
        raise WaveError(f"{what} bisection needs 0 < low < high (m) below the breaking limit")
    return w, lo, hi


def bisect_growth(w, lo, hi, steps, rates, progress=False) -> list[Onset]:
    """Bisect, per frequency w (rad/s), the amplitude (m) in [lo, hi] where the growth rate
    `rates(ws, amps)` (1/s, one batch per call) changes sign; the bracket ends are run
    first, then `steps` steps over every frequency still bracketed; the last bracket is
    interpolated linearly in the rate."""
    bar = progress_bar(steps + 1, progress, "bisection", "batches")
    ends = rates(np.concatenate([w, w]), np.concatenate([lo, hi]))
    bar.update(1)
    r_lo, r_hi = ends[:w.size].copy(), ends[w.size:].copy()
    hist = [[(lo[i], r_lo[i]), (hi[i], r_hi[i])] for i in range(w.size)]
    ok = (r_lo <= 0) & (r_hi > 0)
    for _ in range(steps):
        idx = np.flatnonzero(ok)
        if idx.size == 0:
            break
        mid = 0.5 * (lo[idx] + hi[idx])
        for j, a, r in zip(idx, mid, rates(w[idx], mid), strict=True):
            hist[j].append((a, r))
            if r > 0:
                hi[j], r_hi[j] = a, r
            else:
                lo[j], r_lo[j] = a, r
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


def journaled(rates, journal: Journal | None, key: str):
    """`rates(ws, amps)` whose k-th call is kept in `journal` as `key/k` (frequencies,
    amplitudes and rates) and taken from it when already there; the rates returned are
    always the journal's, so a resumed bisection retraces the uninterrupted one exactly.
    No journal: `rates` itself."""
    if journal is None:
        return rates
    calls = itertools.count()

    def wrapped(ws, amps):
        k = f"{key}/{next(calls)}"
        ws, amps = [float(x) for x in ws], [float(x) for x in amps]
        if journal.get(k) is None:
            journal.record(k, {"omegas": ws, "amplitudes": amps, "rates": rates(ws, amps)})
        rec = journal.get(k)
        if rec["omegas"] != ws or rec["amplitudes"] != amps:
            raise ConfigError(f"the journal's batch {k} ran other waves than this run's; "
                              f"choose another --out")
        return np.array(rec["rates"], float)

    return wrapped


def onset_amplitudes(cfg: FloaterConfig, omegas, low, high, steps: int = 8,
                     duration: float = DURATION, seed: int = 0,
                     model: FloaterModel | None = None, pretension: float | None = None,
                     perturbation: float = PERTURBATION, progress: bool = False,
                     force_scale=(1.0, 1.0, 1.0), journal: Journal | None = None) -> list[Onset]:
    """Onset amplitude (m) at each frequency (rad/s) by bisection between `low` and `high`
    (m, per frequency or scalar; high is capped at the breaking limit). The bracket ends
    are run first (one batch); then `steps` bisection steps, each one batch over every
    frequency whose bracket holds a sign change. Each batch finished is kept in `journal`
    (see `journaled`)."""
    w, lo, hi = _brackets(cfg, omegas, low, high, "onset")
    model = model or build_model(cfg)
    kw = dict(duration=duration, seed=seed, model=model, pretension=pretension,
              perturbation=perturbation, force_scale=force_scale)

    def rates(ws, amps):
        return np.array([g.rate for g in run_growth(cfg, ws, amps, **kw)])

    return bisect_growth(w, lo, hi, steps, journaled(rates, journal, "onset"), progress)


# ------------------------------------------------------------------ Floquet about the orbit
#
# The linear-modulation Floquet model of `analysis.stability` keeps the first order in the
# wave amplitude only. The time domain also feels the harmonic surge and pitch response
# itself, at second order (mean tension and heave shifts, geometric and hydrostatic
# nonlinearity), which for the SPM buoy moves the principal tongue up by about 2 %. The
# exact Floquet stability of the simulator's periodic response is that of its variational
# equation about the periodic orbit: `orbit_floquet` simulates the orbit (no perturbation,
# so the w/2 mode stays at round-off), fits it by a Fourier series in w, and integrates
# Phi' = J(y_p(t)) Phi over one period with J the kernel's own Jacobian (central
# differences of `kernel.rhs`; the actuator states, driven only by commands, are left out).

ORBIT_HARMONICS = 12  # Fourier harmonics of the periodic orbit
ORBIT_SETTLE = 80.0  # s before the orbit is sampled (feedback on from the end of the ramp)
ORBIT_PERIODS = 4  # wave periods sampled for the Fourier fit
_FD = 1e-7  # relative central-difference step of the Jacobian
PYRAGAS_SURGE = 1.0  # N s/m, delayed-feedback gain on the surge rate
PYRAGAS_PITCH = 0.01  # N m s/rad, on the pitch rate (about 2 J w1 of the SPM buoy)


@njit(cache=True)
def _orbit_state(coef, omega, t, keep, y_full):
    """y_full[keep] <- Fourier series coef (n_keep, 2K+1) at time t (other slots unchanged)."""
    nk, m = coef.shape
    kmax = (m - 1) // 2
    for i in range(nk):
        v = coef[i, 0]
        for k in range(1, kmax + 1):
            v += coef[i, 2 * k - 1] * math.cos(k * omega * t) + coef[i, 2 * k] * math.sin(
                k * omega * t)
        y_full[keep[i]] = v


@njit(cache=True)
def _jacobian(y_full, keep, p, shared, flags, table, kin, out):
    """out <- d rhs[keep] / d y[keep] at y_full (central differences of kernel.rhs; still
    water, no commands: the wave forces are additive and drop out)."""
    n = keep.size
    ny = y_full.size
    dp = np.empty(ny)
    dm = np.empty(ny)
    aux = np.empty(2)
    work = np.empty(kernel.rhs_work_size(ny))
    for jj in range(n):
        j = keep[jj]
        y0 = y_full[j]
        h = _FD * max(1e-3, abs(y0))
        y_full[j] = y0 + h
        kernel.rhs(y_full, 0.0, table, kin, 1.0, 0.0, 0.0, p, shared, flags, dp, aux, work)
        y_full[j] = y0 - h
        kernel.rhs(y_full, 0.0, table, kin, 1.0, 0.0, 0.0, p, shared, flags, dm, aux, work)
        y_full[j] = y0
        for ii in range(n):
            out[ii, jj] = (dp[keep[ii]] - dm[keep[ii]]) / (2.0 * h)


@njit(cache=True, parallel=True)
def _orbit_monodromy(coefs, omegas, keep, y_base, p_all, shared, flags, kin, n_steps, out):
    nb = coefs.shape[0]
    n = keep.size
    for b in prange(nb):
        table = np.zeros((4, 3))
        y = y_base.copy()
        w = omegas[b]
        m = n_steps[b]
        h = 2.0 * math.pi / w / m
        phi = np.eye(n)
        ja = np.empty((n, n))
        jb = np.empty((n, n))
        jc = np.empty((n, n))
        _orbit_state(coefs[b], w, 0.0, keep, y)
        _jacobian(y, keep, p_all[b], shared, flags, table, kin, ja)
        for k in range(m):
            t = k * h
            _orbit_state(coefs[b], w, t + 0.5 * h, keep, y)
            _jacobian(y, keep, p_all[b], shared, flags, table, kin, jb)
            _orbit_state(coefs[b], w, t + h, keep, y)
            _jacobian(y, keep, p_all[b], shared, flags, table, kin, jc)
            k1 = ja @ phi
            k2 = jb @ (phi + 0.5 * h * k1)
            k3 = jb @ (phi + 0.5 * h * k2)
            k4 = jc @ (phi + h * k3)
            phi = phi + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            ja[:, :] = jc
        out[b] = phi


@dataclass
class OrbitFloquet:
    """Floquet result about the simulated periodic orbit at one wave."""

    omega: float  # rad/s
    amplitude: float  # m
    multiplier: complex  # dominant Floquet multiplier of the variational equation
    growth_rate: float  # 1/s
    orbit_residual: float  # rms misfit of the Fourier orbit / rms orbit (pitch), -
    feedback: float  # rms stabilising feedback moment / rms wave moment over the sampling

    @property
    def unstable(self) -> bool:
        return abs(self.multiplier) > 1.0


def orbit_floquet(cfg: FloaterConfig, omegas, amplitudes, model: FloaterModel | None = None,
                  pretension: float | None = None, ramp: float = 10.0,
                  settle: float = ORBIT_SETTLE, harmonics: int = ORBIT_HARMONICS,
                  step_rate: float = 0.4) -> list[OrbitFloquet]:
    """Exact Floquet multipliers of the simulator's periodic response to each regular wave
    (omega rad/s, amplitude m; broadcast), all orbits simulated in one batch."""
    omegas, amplitudes = np.broadcast_arrays(np.atleast_1d(np.asarray(omegas, float)),
                                             np.atleast_1d(np.asarray(amplitudes, float)))
    omegas, amplitudes = omegas.ravel().copy(), amplitudes.ravel().copy()
    for w, a in zip(omegas, amplitudes, strict=True):
        check_regular(a, w, cfg.water_depth, cfg.g)
    model = model or build_model(cfg)
    if model.kin_width:
        raise SimulationError("orbit Floquet supports the linear damping model and the "
                              "calm-water hydrostatics only (Morison drag and the nonlinear "
                              "hydrostatics depend on the water kinematics along the orbit)")
    if model.tether == "rigid":
        raise SimulationError("orbit Floquet needs a force-based tether (elastic or lumped); "
                              "the rigid link is a constraint")
    variant = cfg if pretension is None else cfg.with_pretension(pretension)
    nb = omegas.size
    sim, ys, control = _stabilised_orbit(cfg, variant, model, omegas, amplitudes, ramp,
                                         settle)
    params = model.params_for(variant)
    n_rec = ys.shape[0]
    keep = np.array([i for i in range(model.n_state) if i not in (L.Y_STROKE, L.Y_DAMPER)],
                    np.int64)
    t = np.arange(n_rec) * model.dt
    coefs = np.empty((nb, keep.size, 2 * harmonics + 1))
    resid = np.empty(nb)
    for b, w in enumerate(omegas):
        n_b = int(np.ceil(ORBIT_PERIODS * 2 * np.pi / w / model.dt))
        tb = t[:n_b]
        cols = [np.ones_like(tb)]
        for k in range(1, harmonics + 1):
            cols += [np.cos(k * w * tb), np.sin(k * w * tb)]
        basis = np.column_stack(cols)
        sol, *_ = np.linalg.lstsq(basis, ys[:n_b, b][:, keep], rcond=None)
        coefs[b] = sol.T
        fit = basis @ sol[:, L.Y_TH]
        obs = ys[:n_b, b, L.Y_TH]
        resid[b] = np.sqrt(np.mean((fit - obs) ** 2) / max(np.mean((obs - obs.mean()) ** 2),
                                                           1e-300))
    # steps: the fastest rate of the Jacobian at rest bounds h
    shared, flags = sim._args()[5:7]
    kin = np.zeros((4, model.kin_width))
    jac0 = np.empty((keep.size, keep.size))
    y0 = model.rest_state(variant)
    _jacobian(y0.copy(), keep, params, shared, flags, np.zeros((4, 3)), kin, jac0)
    fastest = float(np.abs(np.linalg.eigvals(jac0)).max())
    steps = np.maximum(np.ceil(2 * np.pi / omegas * fastest / step_rate), 64).astype(np.int64)
    out = np.empty((nb, keep.size, keep.size))
    _orbit_monodromy(coefs, omegas, keep, y0, np.tile(params, (nb, 1)), shared, flags, kin,
                     steps, out)
    vals = np.linalg.eigvals(out)
    res = []
    for b in range(nb):
        m = vals[b][np.argmax(np.abs(vals[b]))]
        res.append(OrbitFloquet(float(omegas[b]), float(amplitudes[b]), complex(m),
                                float(np.log(abs(m)) * omegas[b] / (2 * np.pi)),
                                float(resid[b]), float(control[b])))
    return res


def _stabilised_orbit(cfg, variant, model, omegas, amplitudes, ramp, settle):
    """Simulate each wave to its periodic response with time-delayed feedback (Pyragas):
    a surge force and pitch moment -G (v(t) - v(t - T)), T = 2 pi/w, added to the wave
    forces through the excitation table (held over each step). The feedback vanishes on
    any T-periodic motion, so it leaves the periodic orbit exactly as it is, but damps
    every other motion, the growing w/2 mode included (so an unstable orbit can be
    reached). Returns the simulator, the states (n_rec, n, n_state) over ORBIT_PERIODS
    periods after `settle` s (feedback still on) and the rms feedback moment over them
    relative to the rms wave moment."""
    db = database.load_for(cfg)
    nb = omegas.size
    dt = model.dt
    periods = 2 * np.pi / omegas
    n_rec = int(np.ceil(ORBIT_PERIODS * periods.max() / dt))
    n_settle = int(round(settle / dt))
    span = (n_settle + n_rec + 4) * dt
    sim = BatchSimulator(model, nb, table_dt=TABLE_DT)
    params = model.params_for(variant)
    for i, (w, a) in enumerate(zip(omegas, amplitudes, strict=True)):
        sim.reset([i], state=model.rest_state(variant), params=params,
                  table=excitation_table(db, w, a, span, ramp))
    base = sim.tables.copy()
    delay = periods / dt  # steps
    hist_len = int(np.ceil(delay.max())) + 3
    hist = np.zeros((hist_len, nb, 2))  # (surge rate, pitch rate) ring buffer
    gain = np.array([PYRAGAS_SURGE, PYRAGAS_PITCH])
    ys = np.empty((n_rec, nb, model.n_state))
    u_sq = np.zeros(nb)
    m_sq = np.zeros(nb)
    rows = np.arange(nb)
    for k in range(n_settle + n_rec):
        v = sim.y[:, [L.Y_VX, L.Y_VTH]]
        hist[k % hist_len] = v
        if k * dt > ramp and k > hist_len:
            back = k - delay
            lo = np.floor(back).astype(int)
            f = (back - lo)[:, None]
            past = (1 - f) * hist[lo % hist_len, rows] + f * hist[(lo + 1) % hist_len, rows]
            u = -gain * (v - past)
        else:
            u = np.zeros((nb, 2))
        j0 = max(int(np.floor(k * dt / TABLE_DT)) - 1, 0)
        j1 = int(np.floor((k + 1) * dt / TABLE_DT)) + 3
        sim.tables[:, j0:j1, 0] = base[:, j0:j1, 0] + u[:, 0:1]
        sim.tables[:, j0:j1, 2] = base[:, j0:j1, 2] + u[:, 1:2]
        if k >= n_settle:
            ys[k - n_settle] = sim.y
            u_sq += u[:, 1] ** 2
            m_sq += base[:, j0, 2] ** 2
        sim.advance(1)
    if np.any(sim.events[:, L.E_NONFINITE] > 0):
        raise SimulationError("a periodic orbit diverged (capsize or non-finite state)")
    return sim, ys, np.sqrt(u_sq / np.maximum(m_sq, 1e-300))


def orbit_critical_amplitudes(cfg: FloaterConfig, omegas, low, high, steps: int = 10,
                              model: FloaterModel | None = None,
                              pretension: float | None = None,
                              progress: bool = False,
                              journal: Journal | None = None) -> list[Onset]:
    """Critical amplitude (m) of the orbit Floquet analysis at each frequency (rad/s), by
    bisection on |multiplier| - 1 between `low` and `high` (m), one batch of orbits per
    step (each kept in `journal`, see `journaled`); the last bracket is interpolated
    linearly in the growth rate."""
    w, lo, hi = _brackets(cfg, omegas, low, high, "orbit")
    model = model or build_model(cfg)

    def rates(ws, amps):
        return np.array([o.growth_rate for o in orbit_floquet(cfg, ws, amps, model=model,
                                                                pretension=pretension)])

    return bisect_growth(w, lo, hi, steps, journaled(rates, journal, "orbit"), progress)

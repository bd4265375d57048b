"""Regular-wave runs (one or a batch), analysed as physics.md section 8 prescribes.

All runs of a batch share one floater design and tether model and are integrated together
by the batched kernel; each may have its own wave frequency, amplitude and pretension.
Defaults follow design.md: 150 s, a 10 s ramp of the wave, a small seeded pitch-mode
perturbation at t = 0, the last half of the run (trimmed to whole sub-harmonic periods) as
the analysis window.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tether_env.analysis.events import event_list
from tether_env.analysis.harmonics import harmonics, steady_window
from tether_env.config.floater import FloaterConfig
from tether_env.dynamics import layout as L
from tether_env.dynamics.budget import check_duration, check_floaters, check_run
from tether_env.dynamics.forcing import wave_forcing
from tether_env.dynamics.loads import Wind, check_current
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.dynamics.simulator import BatchSimulator, Events
from tether_env.errors import SimulationError
from tether_env.experiments.progress import advance_recorded
from tether_env.hydro import database
from tether_env.waves.excitation import excitation_series
from tether_env.waves.limits import check_regular
from tether_env.waves.synthesis import regular_components

PERTURBATION = 1e-3  # rad, standard deviation of the initial pitch-mode perturbation
TABLE_DT = 0.005  # s, spacing of the precomputed excitation table
RECORD_DT = 0.005  # s, target spacing of the recorded channels


@dataclass(frozen=True)
class RegularCase:
    """One regular-wave condition."""

    omega: float  # rad/s
    amplitude: float  # m
    pretension: float | None = None  # N, None = the config's
    name: str = ""


@dataclass
class RegularResult:
    """Harmonic analysis of one run plus its time series."""

    case: RegularCase
    channels: dict  # channel -> {mean, harmonic, subharmonic, second_harmonic, third_harmonic}
    phases: dict  # channel -> {order: phase rad}
    window: tuple[float, float]  # s
    events: Events
    time: np.ndarray = field(repr=False)
    series: np.ndarray = field(repr=False)  # (n_t, 5) channels of layout.CHANNELS
    rigid_invalid: bool = False  # rigid tether whose constraint tension turned negative
    failure: float | None = None  # s, when the tether was cut (None: intact)
    event_list: list = field(default_factory=list)  # analysis.events.event_list of the record

    @property
    def subharmonic_ratio(self) -> float:
        """Sub-harmonic over harmonic pitch amplitude."""
        p = self.channels["pitch"]
        return p["subharmonic"] / p["harmonic"] if p["harmonic"] > 0 else float("inf")

    @property
    def subharmonic(self) -> bool:
        """The run's verdict: sub-harmonic pitch exceeds the harmonic one."""
        return self.subharmonic_ratio > 1.0


def excitation_table(db, omega: float, amplitude: float, duration: float, ramp: float,
                     dt: float = TABLE_DT) -> np.ndarray:
    """(n_t, 3) wave force/moment on the floater, F = r(t) Re(a X e^{-i w t}), every dt s;
    WaveError if `omega` lies outside the database's band."""
    database.check_in_band(db, omega)
    comps = regular_components(amplitude, omega, db.water_depth, db.g)
    return excitation_series(comps, db, duration + 4 * dt, dt, ramp=ramp)


def initial_pitches(n: int, seed: int, perturbation: float = PERTURBATION) -> list[float]:
    """The seeded initial pitch (rad) of each of `n` runs of a batch, in order."""
    rng = np.random.default_rng(seed)
    return [perturbation * rng.standard_normal() for _ in range(n)]


def run_regular(cfg: FloaterConfig, cases, duration: float = 150.0, ramp: float = 10.0,
                tether: str = "elastic", ablation: str = "full", seed: int = 0,
                model: FloaterModel | None = None, dt: float | None = None,
                perturbation: float = PERTURBATION, progress: bool = False,
                label: str = "regular runs", kicks=None,
                current: float = 0.0, wind: Wind | None = None,
                fail_at: float | None = None, drift: str = "off") -> list[RegularResult]:
    """Run every case of `cases` (RegularCase list) together; return their analyses.
    With `progress`, the batch advances in chunks behind a progress bar on stderr.
    `kicks` (rad, one per case) replaces the initial pitches drawn from `seed`; `current`
    (m/s, +x) a steady current and `wind` a wind on every case (`dynamics.loads`);
    `fail_at` (s) cuts every tether then (`BatchSimulator.cut_tether`, at the record step
    nearest to it); `drift` "newman" the slow-drift surge force (`dynamics.forcing`), which
    for a regular wave is the steady mean drift D(w) a^2."""
    cases = list(cases)
    check_seed(seed)
    check_current(current)
    if fail_at is not None:
        _check_failure_time(fail_at, duration)
    check_floaters(len(cases), "regular-wave cases in one batch")
    check_duration(duration)
    db = database.load_for(cfg)
    for case in cases:
        database.check_in_band(db, case.omega)
        check_regular(case.amplitude, case.omega, cfg.water_depth)
    model = model or build_model(cfg, tether=tether, ablation=ablation, dt=dt)
    check_run(duration, model.dt, len(cases), RECORD_DT)
    sim = BatchSimulator(model, len(cases), table_dt=TABLE_DT)
    if kicks is None:
        kicks = initial_pitches(len(cases), seed, perturbation)
    for i, (case, kick) in enumerate(zip(cases, kicks, strict=True)):
        variant = cfg if case.pretension is None else cfg.with_pretension(case.pretension)
        comps = regular_components(case.amplitude, case.omega, db.water_depth, db.g)
        forcing = wave_forcing(model, db, comps, duration, ramp, TABLE_DT, elevation=False,
                               current=current, wind=wind, drift=drift)
        sim.reset([i], state=model.mode_state(kick, variant),
                  params=model.params_for(variant, current),
                  table=forcing.excitation, kinematics=forcing.kinematics)
    every = max(1, int(round(RECORD_DT / model.dt)))
    n_steps = max(1, int(round(duration / model.dt)))
    if fail_at is None:
        rec, failure = advance_recorded(sim, n_steps, every, progress, label), None
    else:
        n_cut = _failure_step(fail_at, duration, model.dt, every)
        before = advance_recorded(sim, n_cut, every, progress, label)
        sim.cut_tether(np.arange(len(cases)))
        rec = np.concatenate([before, advance_recorded(sim, n_steps - n_cut, every, progress,
                                                        label)], axis=1)
        failure = n_cut * model.dt
    t = np.arange(rec.shape[1]) * every * model.dt
    return [_analyse(case, t, rec[i], sim.events_of(i), model, failure)
            for i, case in enumerate(cases)]


def after_failure(res) -> dict:
    """What the floater did after its tether was cut: the rise of its mean heave (from the
    10 s before the cut to the last 10 s), its surge drift over that span and its mean surge
    velocity over the last 10 s."""
    t, x, z = res.time, res.series[:, L.C_SURGE], res.series[:, L.C_HEAVE]
    before = (t >= res.failure - 10.0) & (t < res.failure)
    late = t >= t[-1] - 10.0
    span = t[late][-1] - t[late][0]
    return {"time": res.failure, "heave_rise": float(z[late].mean() - z[before].mean()),
            "surge_drift": float(x[late].mean() - x[before].mean()),
            "surge_velocity": float((x[late][-1] - x[late][0]) / span) if span > 0 else None}


def _check_failure_time(fail_at, duration: float) -> None:
    """SimulationError unless the cut at `fail_at` (s) lies within the run (0, duration)."""
    if not (isinstance(fail_at, (int, float)) and 0.0 < fail_at < duration):
        raise SimulationError(f"tether failure time must lie within the run, 0..{duration:g} "
                              f"s, got {fail_at!r}")


def _failure_step(fail_at, duration: float, dt: float, every: int) -> int:
    """The physics step of a cut at `fail_at` s: a whole number of record steps, within the
    run (`_check_failure_time`)."""
    _check_failure_time(fail_at, duration)
    n_steps = max(1, int(round(duration / dt)))
    return min(max(every, int(round(fail_at / (dt * every))) * every), n_steps - 1)


def check_seed(seed) -> int:
    """`seed` if it is a non-negative integer (numpy's generators take no other)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise SimulationError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def _analyse(case, t, series, events, model, failure=None) -> RegularResult:
    if events.diverged:
        raise SimulationError(
            f"run at {case.omega} rad/s, a = {case.amplitude} m diverged (non-finite state or "
            f"pitch beyond {np.degrees(1.2):.0f} deg); try a smaller step (--dt)")
    i0, i1 = steady_window(t, case.omega)
    channels, phases = {}, {}
    for j, name in enumerate(L.CHANNELS):
        h = harmonics(t[i0:i1], series[i0:i1, j], case.omega)
        channels[name] = {"mean": h.mean, **h.amplitude}
        phases[name] = h.phase
    rigid_invalid = model.tether == "rigid" and events.min_tension < 0
    listed = event_list(t, series[:, L.C_TENSION], model.tether == "rigid", failure)
    return RegularResult(case, channels, phases, (float(t[i0]), float(t[i1 - 1])), events,
                         t, series, rigid_invalid, failure, listed)

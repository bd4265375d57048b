"""Sweeps of regular-wave runs: the paper's test table or a frequency grid at fixed steepness,
for one or several ablations, normalised as the paper reports them (physics.md 6.1).

Every case of one ablation is integrated in one batch (the numba kernel runs the floaters
in parallel over the available cores); the batch is advanced in chunks of simulated time so
that a progress bar on stderr can follow it. Set-up and analysis are those of
`experiments.regular.run_regular` (same seeded perturbation, ramp and analysis window), so
a sweep's results equal run_regular's for the same cases and seed.

Normalisation: harmonic RAO = first-harmonic amplitude / (k a) for pitch and tether angle
(rad per rad of wave slope), / a for surge and heave, / (rho g A_w a) for the tension; the
sub-harmonic pseudo-RAO divides the w/2 amplitude by the same first-order quantity, so both
are plotted against the wave frequency on one axis.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.dynamics.simulator import Events
from tether_env.errors import ConfigError, WaveError
from tether_env.experiments.journal import Journal
from tether_env.experiments.paper_cases import TABLES
from tether_env.experiments.regular import (
    PERTURBATION,
    RegularCase,
    RegularResult,
    initial_pitches,
    run_regular,
)
from tether_env.waves import dispersion
from tether_env.waves.limits import check_regular

CHANNEL_NORMS = {"pitch": "k a", "surge": "a", "heave": "a", "tether_angle": "k a",
                 "tension": "rho g A_w a"}
UNITS = {"omega": "rad/s", "amplitude": "m", "pitch": "rad/rad (per wave slope k a)",
         "tether_angle": "rad/rad (per wave slope k a)", "surge": "m/m", "heave": "m/m",
         "tension": "N/N (per rho g A_w a)", "duration": "s"}


def paper_table(cfg: FloaterConfig) -> tuple[RegularCase, ...]:
    """The paper's regular-wave test table of a built-in floater (by its name)."""
    try:
        return TABLES[cfg.name]
    except KeyError:
        raise ConfigError(f"no paper test table for floater {cfg.name!r}; tables exist for "
                          f"{', '.join(TABLES)} (use --grid LO:HI:STEP --steepness S)") from None


def grid_cases(cfg: FloaterConfig, omegas, steepness: float) -> list[RegularCase]:
    """Regular waves at each omega (rad/s) of steepness H/lambda = `steepness` with the
    finite-depth wavelength: amplitude a = steepness lambda / 2 (m)."""
    if not (np.isfinite(steepness) and steepness > 0):
        raise WaveError(f"--steepness must be a positive H/lambda, got {steepness}")
    w = np.atleast_1d(np.asarray(omegas, float))
    lam = dispersion.wavelength(w, cfg.water_depth, cfg.g)
    cases = []
    for wi, li in zip(w, np.atleast_1d(lam), strict=True):
        a = 0.5 * steepness * float(li)
        check_regular(a, float(wi), cfg.water_depth, cfg.g)
        cases.append(RegularCase(float(wi), a, name=f"w{wi:.3g}"))
    return cases


def run_cases(cfg: FloaterConfig, cases, duration: float = 300.0, ramp: float = 10.0,
              seed: int = 0, model: FloaterModel | None = None, tether: str = "elastic",
              ablation: str = "full", perturbation: float = PERTURBATION,
              progress: bool = False, label: str = "", journal: Journal | None = None,
              key: str = "case") -> list[RegularResult]:
    """`run_regular` of `cases` in one batch, with a progress bar.

    With a `journal`, the cases it holds (keys `key/i`, i the index in `cases`) are taken
    from it, the others run in batches of `journal.batch_size` and each finished case is
    recorded; the results are then those read back from the journal (no time series), the
    same whether the run was interrupted and resumed or not."""
    cases = list(cases)
    if not cases:
        raise WaveError("a sweep needs at least one wave case")
    model = model or build_model(cfg, tether=tether, ablation=ablation)
    label = label or f"sweep {model.ablation}"
    kw = dict(duration=duration, ramp=ramp, seed=seed, model=model, perturbation=perturbation,
              progress=progress)
    if journal is None:
        return run_regular(cfg, cases, label=label, **kw)
    keys = [f"{key}/{i}" for i in range(len(cases))]
    kicks = initial_pitches(len(cases), seed, perturbation)
    todo = [i for i, k in enumerate(keys) if journal.get(k) is None]
    size = journal.batch_size or max(len(todo), 1)
    for j in range(0, len(todo), size):
        part = todo[j:j + size]
        done = len(cases) - len(todo) + j
        results = run_regular(cfg, [cases[i] for i in part], kicks=[kicks[i] for i in part],
                              label=f"{label} [{done + 1}-{done + len(part)}]", **kw)
        for i, res in zip(part, results, strict=True):
            journal.record(keys[i], result_record(res))
    return [result_from_record(case, journal.get(k)) for case, k in zip(cases, keys,
                                                                         strict=True)]


def result_record(res: RegularResult) -> dict:
    """What a journal keeps of a regular run: its case and analysis, no time series."""
    return {"case": dataclasses.asdict(res.case), "channels": res.channels,
            "phases": res.phases, "window": res.window,
            "events": dataclasses.asdict(res.events), "rigid_invalid": res.rigid_invalid,
            "event_list": res.event_list}


def result_from_record(case: RegularCase, rec: dict) -> RegularResult:
    """The RegularResult (empty time series) of a journal record of `case`."""
    if RegularCase(**rec["case"]) != case:
        raise ConfigError(f"the journal's record {rec['case']} is not the case {case} of this "
                          f"run; choose another --out")
    return RegularResult(case, rec["channels"], rec["phases"], tuple(rec["window"]),
                         Events(**rec["events"]), np.zeros(0), np.zeros((0, 5)),
                         rec["rigid_invalid"], event_list=rec.get("event_list", []))


def run_sweep(cfg: FloaterConfig, cases, ablations=("full",), tether: str = "elastic",
              duration: float = 300.0, seed: int = 0, progress: bool = False,
              dt: float | None = None, radiation: str = "memory",
              hydrostatics: str = "pitched", journal: Journal | None = None) -> dict:
    """{ablation: list of RegularResult} for each ablation (one batch each, or batches of
    `journal.batch_size` recorded in the `journal`, see `run_cases`)."""
    cases = list(cases)
    out = {}
    for ab in ablations:
        model = build_model(cfg, tether=tether, ablation=ab, dt=dt, radiation=radiation,
                            hydrostatics=hydrostatics)
        out[ab] = run_cases(cfg, cases, duration=duration, seed=seed, model=model,
                            progress=progress, label=f"sweep {ab} ({len(cases)} runs)",
                            journal=journal, key=f"sweep {ab}")
    return out


def normalised(results, cfg: FloaterConfig) -> dict:
    """Arrays over the runs: omega, amplitude, wave slope k a and, per channel,
    {'harmonic', 'subharmonic', 'second_harmonic'} in the paper's normalisation."""
    w = np.array([r.case.omega for r in results])
    a = np.array([r.case.amplitude for r in results])
    k = dispersion.wavenumber(w, cfg.water_depth, cfg.g)
    scale = {"pitch": k * a, "tether_angle": k * a, "surge": a, "heave": a,
             "tension": cfg.rho * cfg.g * cfg.waterplane_area * a}
    out = {"omega": w, "amplitude": a, "wave_slope": k * a,
           "case": [r.case.name for r in results]}
    for ch, s in scale.items():
        out[ch] = {order: np.array([r.channels[ch][order] for r in results]) / s
                   for order in ("harmonic", "subharmonic", "second_harmonic")}
    return out


def linear_normalised(lin, cfg: FloaterConfig, omegas) -> dict:
    """The frequency-domain RAO in the same normalisation, over `omegas` (rad/s)."""
    w = np.asarray(omegas, float)
    resp = lin.response(w)
    k = dispersion.wavenumber(w, cfg.water_depth, cfg.g)
    scale = {"pitch": k, "tether_angle": k, "surge": np.ones_like(w), "heave": np.ones_like(w),
             "tension": cfg.rho * cfg.g * cfg.waterplane_area * np.ones_like(w)}
    return {"omega": w, **{ch: np.abs(resp[ch]) / s for ch, s in scale.items()}}

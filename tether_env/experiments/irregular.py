"""Irregular-wave runs and their spectral analysis (physics.md section 8).

`run_irregular` synthesises one sea per seed (random phases and jittered frequencies from
`numpy.random.default_rng(seed)`, at the floater's water depth), builds each sea's wave
force table with `excitation_series` and integrates all of them together in one batch from
rest; the wave elevation at x = 0 is evaluated on the record's own time grid (the same ramp
as the forces). `analyse_irregular` drops the first `discard` s and reports, pooled over the
realisations:

- statistics per channel (pitch rad, surge m, heave m, tether angle rad, tension N): mean,
  std, significant amplitude (2 std), min, max; tension minimum and slack events;
- Welch spectra of the wave and of each channel;
- the response function |H(w)| = |G_eta,x / G_eta,eta| with its coherence, next to the
  linear frequency-domain RAO (`analysis.linear`) on the same grid, and their largest
  relative difference where the coherence exceeds 0.95 and the wave spectrum holds at least
  1 % of its peak density;
- the sub-harmonic band energy: the pitch response energy in [0.8, 1.2] w1 against its
  linear prediction int |RAO|^2 S_eta dw over the same band (S_eta the measured wave
  spectrum). A sea peaked near 2 w1 has almost no linear energy there, so a ratio well
  above 1 is the irregular-sea fingerprint of the Mathieu instability.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from tether_env.analysis import spectral
from tether_env.analysis.events import event_list
from tether_env.analysis.linear import CHANNELS, LinearModel, linear_model
from tether_env.config.floater import FloaterConfig
from tether_env.dynamics.budget import check_duration, check_run
from tether_env.dynamics.forcing import drift_force, wave_forcing
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.dynamics.simulator import BatchSimulator, Events
from tether_env.errors import SimulationError, WaveError
from tether_env.experiments.journal import Journal, pack_array, unpack_array
from tether_env.experiments.progress import advance_recorded
from tether_env.hydro import database
from tether_env.waves import limits, synthesis
from tether_env.waves.drift import check_mode
from tether_env.waves.excitation import (
    elevation_series,
    excitation_series,
    fraction_outside,
)

TABLE_DT = 0.005  # s
RECORD_DT = 0.005  # s, target record spacing
MAX_DROPPED = 0.5  # largest fraction of m0 outside the database's band (dropped, reported)
DISCARD = 60.0  # s, transient dropped before the analysis
BAND = (0.8, 1.2)  # sub-harmonic band, fractions of the pitch natural frequency
COHERENCE_MIN = 0.95
WAVE_FLOOR = 0.01  # RAO agreement only where S_eta >= WAVE_FLOOR max S_eta
UNITS = {"pitch": "rad", "surge": "m", "heave": "m", "tether_angle": "rad", "tension": "N",
         "omega": "rad/s", "wave_spectrum": "m^2 s/rad",
         "response_spectrum": "(channel unit)^2 s/rad",
         "spectral_rao": "channel unit per m of wave amplitude (pitch rad/m, tension N/m)",
         "coherence": "1", "band": "rad/s", "energy": "(channel unit)^2",
         "duration": "s", "discard": "s", "dt": "s", "hs": "m", "tp": "s",
         "events": "time s, duration s, tension N (per seed)",
         "m0_dropped_fraction": "1, largest over the seeds: the sea's m0 outside the hydro "
                                "database's band, dropped (no excitation there)"}


@dataclass
class IrregularRun:
    """Records of one batch of irregular-wave runs (one realisation per seed)."""

    cfg: FloaterConfig
    spectrum: object
    seeds: tuple[int, ...]
    components: list
    time: np.ndarray = field(repr=False)  # s, (n_t,)
    eta: np.ndarray = field(repr=False)  # m, (n_seed, n_t), elevation at x = 0
    series: np.ndarray = field(repr=False)  # (n_seed, n_t, 5) channels of CHANNELS
    events: list[Events] = field(default_factory=list)
    model: FloaterModel | None = field(default=None, repr=False)

    @property
    def dt(self) -> float:
        return float(self.time[1] - self.time[0])


def run_irregular(cfg: FloaterConfig, spectrum, duration: float = 1200.0, seeds=(0,),
                  model: FloaterModel | None = None, tether: str = "elastic",
                  ablation: str = "full", n_components: int = synthesis.DEFAULT_COMPONENTS,
                  ramp: float = 10.0, progress: bool = False,
                  journal: Journal | None = None, drift: str = "off") -> IrregularRun:
    """Integrate one realisation of `spectrum` per seed, all in one batch (SI units).

    With a `journal`, the seeds it holds (keys `seed/S`) are read from it, the others run
    in batches of `journal.batch_size` and each finished seed's record (channels and
    events) is kept in it; the run is then assembled from the journal's records, the same
    whether it was interrupted and resumed or not. `drift` "newman" adds the slow-drift
    surge force of each sea (`dynamics.forcing.drift_force`)."""
    seeds = tuple(int(s) for s in np.atleast_1d(seeds))
    if not seeds or any(s < 0 for s in seeds):
        raise WaveError("irregular runs need one or more non-negative integer seeds")
    check_duration(duration)
    synthesis.check_components(n_components)
    limits.check(spectrum, cfg.water_depth, cfg.g)
    model = model or build_model(cfg, tether=tether, ablation=ablation)
    check_run(duration, model.dt, len(seeds), RECORD_DT)
    db = database.load_for(cfg)
    every = max(1, int(round(RECORD_DT / model.dt)))
    rec_dt = every * model.dt
    comps = []
    for s in seeds:
        c = synthesis.synthesise(spectrum, np.random.default_rng(s), n_components,
                                 depth=cfg.water_depth, g=cfg.g)
        if fraction_outside(c, db.omega) > MAX_DROPPED:
            raise WaveError(f"{fraction_outside(c, db.omega):.1%} of the sea's m0 (seed {s}) "
                            f"lies outside the hydro database's band {db.omega[0]:g}.."
                            f"{db.omega[-1]:g} rad/s; at most {MAX_DROPPED:.0%} can be dropped")
        comps.append(c)
    n_total = max(1, int(round(duration / model.dt)) // every) * every
    sea = dict(model=model, db=db, duration=duration, ramp=ramp,
               n_total=n_total, every=every, progress=progress, drift=check_mode(drift))
    if journal is None:
        series, events = _simulate(comps, label="irregular run", **sea)
    else:
        series, events = _journaled_seeds(seeds, comps, journal, sea)
    t = np.arange(series.shape[1]) * rec_dt
    eta = np.stack([elevation_series(c, t[-1] + rec_dt / 2, rec_dt, ramp=ramp)[:t.size]
                    for c in comps])
    for s, ev in zip(seeds, events, strict=True):
        if ev.diverged:
            raise SimulationError(f"irregular run (seed {s}) diverged: non-finite state or "
                                  f"capsize; reduce Hs or the step (--dt)")
    return IrregularRun(cfg, spectrum, seeds, comps, t, eta, series, events, model)


def _simulate(comps, model, db, duration, ramp, n_total, every, progress, label, drift):
    """(records (n, n_t, 5), Events per sea) of one batch from rest, one sea per comps."""
    sim = BatchSimulator(model, len(comps), table_dt=TABLE_DT)
    for i, c in enumerate(comps):
        if model.fk_columns:  # the wetted-hull pressure needs its wave columns
            forcing = wave_forcing(model, db, c, duration, ramp, TABLE_DT, elevation=False,
                                   drift=drift)
            sim.reset([i], state=model.rest_state(), table=forcing.excitation,
                      kinematics=forcing.kinematics)
            continue
        table = excitation_series(c, db, duration + 4 * TABLE_DT, TABLE_DT, ramp=ramp)
        if drift == "newman":
            table[:, 0] += drift_force(model, db, c, np.arange(len(table)) * TABLE_DT, ramp)
        sim.reset([i], state=model.rest_state(), table=table)
    series = advance_recorded(sim, n_total, every, progress, label)
    return series, [sim.events_of(i) for i in range(len(comps))]


def mean_drift_summary(run: IrregularRun, spectrum, discard: float = DISCARD) -> dict:
    """The slow-drift force's mean per seed, sum_i D_i a_i^2 (N), beside the spectral sum
    2 int D S dw (N) and the mean surge offset of the records after `discard` s (m)."""
    from tether_env.dynamics.forcing import mean_drift, spectral_mean_drift

    db = database.load_for(run.cfg)
    keep = run.time >= discard
    return {"per_seed": [mean_drift(run.model, db, c) for c in run.components],
            "spectral": spectral_mean_drift(run.model, db, spectrum),
            "mean_surge": [float(np.mean(s[keep, CHANNELS.index("surge")]))
                           for s in run.series],
            "units": {"per_seed": "N", "spectral": "N", "mean_surge": "m"}}


def _journaled_seeds(seeds, comps, journal: Journal, sea: dict):
    """`_simulate` of the seeds `journal` lacks, in batches, each seed recorded; then
    everything read back from the journal."""
    keys = [f"seed/{s}" for s in seeds]
    todo = [i for i, k in enumerate(keys) if journal.get(k) is None]
    size = journal.batch_size or max(len(todo), 1)
    for j in range(0, len(todo), size):
        part = todo[j:j + size]
        label = f"irregular run (seed {', '.join(str(seeds[i]) for i in part)})"
        series, events = _simulate([comps[i] for i in part], label=label, **sea)
        for i, rec, ev in zip(part, series, events, strict=True):
            journal.record(keys[i], {"seed": seeds[i], "series": pack_array(rec),
                                     "events": dataclasses.asdict(ev)})
    recs = [journal.get(k) for k in keys]
    return (np.stack([unpack_array(r["series"]) for r in recs]),
            [Events(**r["events"]) for r in recs])


def analyse_irregular(run: IrregularRun, lin: LinearModel | None = None,
                      discard: float = DISCARD, segment_duration: float | None = None,
                      band=BAND, coherence_min: float = COHERENCE_MIN,
                      omega_max: float | None = None) -> dict:
    """JSON-ready analysis of an irregular run (module docstring). `segment_duration` (s)
    defaults to min(200 s, a fifth of the analysed record); `omega_max` (rad/s) bounds the
    reported spectra (default: the highest component frequency, within the hydro
    database)."""
    if not 0 <= discard < run.time[-1] - 16 * run.dt:
        raise WaveError(f"--discard {discard:g} s leaves no record of the {run.time[-1]:.0f} s "
                        f"run to analyse")
    lin = lin or linear_model(model=run.model)
    i0 = int(np.searchsorted(run.time, discard))
    eta = run.eta[:, i0:]
    ys = np.transpose(run.series[:, i0:, :], (0, 2, 1))
    span = eta.shape[1] * run.dt
    seg = segment_duration if segment_duration is not None else min(200.0, span / 5)
    if not 16 * run.dt <= seg <= span:
        raise WaveError(f"--segment {seg:g} s must lie between 16 samples ({16 * run.dt:.3g} s) "
                        f"and the analysed record ({span:.4g} s)")
    cs = spectral.cross_spectra(eta, ys, run.dt, seg)
    top = omega_max or min(float(max(c.omega.max() for c in run.components)),
                           float(lin.db.omega[-1]))
    keep = (cs.omega > 0) & (cs.omega <= top) & (cs.omega >= float(lin.db.omega[0]))
    w = cs.omega[keep]
    s_eta = cs.g_xx[keep]
    h = cs.transfer[:, keep]
    coh = cs.coherence[:, keep]
    lin_resp = lin.response(w)
    wave_mask = s_eta >= WAVE_FLOOR * s_eta.max()
    spectral_rao, agreement, stats = {}, {}, {}
    for j, ch in enumerate(CHANNELS):
        ref = np.abs(lin_resp[ch])
        spectral_rao[ch] = {"omega": w, "magnitude": np.abs(h[j]), "coherence": coh[j],
                            "phase": np.angle(h[j]), "linear": ref}
        dev, nbin = spectral.rao_agreement(np.abs(h[j]), coh[j], ref, wave_mask, coherence_min)
        agreement[ch] = {"max_relative_deviation": dev, "bins": nbin}
        stats[ch] = spectral.statistics(run.series[:, i0:, j])
    stats["tension"]["slack_events"] = int(sum(e.slack_events for e in run.events))
    stats["tension"]["slack_time"] = float(sum(e.slack_time for e in run.events))
    w1 = lin.pitch_frequency
    lo, hi = band[0] * w1, band[1] * w1
    pitch_s = cs.g_yy[0, keep]
    energy = spectral.band_energy(w, pitch_s, lo, hi)
    predicted = spectral.band_energy(w, np.abs(lin_resp["pitch"]) ** 2 * s_eta, lo, hi)
    total = spectral.band_energy(w, pitch_s, w[0], w[-1])
    target = getattr(run.spectrum, "density", None)
    return {
        "floater": run.cfg.name, "seeds": list(run.seeds),
        "hs": float(getattr(run.spectrum, "hs", np.nan)),
        "tp": float(getattr(run.spectrum, "tp", np.nan)),
        "duration": float(run.time[-1] + run.dt), "discard": float(discard), "dt": run.dt,
        "hs_record": float(4 * np.std(eta)),
        "m0_dropped_fraction": max(fraction_outside(c, lin.db.omega) for c in run.components),
        "segment_duration": cs.segment_duration, "segments": cs.n_segments,
        "statistics": stats,
        "spectra": {"omega": w, "wave": s_eta,
                    "wave_target": target(w) if target is not None else None,
                    **{ch: cs.g_yy[j, keep] for j, ch in enumerate(CHANNELS)}},
        "spectral_rao": spectral_rao,
        "rao_agreement": {"coherence_min": coherence_min, "wave_floor": WAVE_FLOOR,
                          "channels": agreement},
        "subharmonic_band": {"band": [lo, hi], "pitch_natural_frequency": w1,
                             "energy": energy, "linear_prediction": predicted,
                             "ratio": energy / predicted if predicted > 0 else None,
                             "fraction_of_pitch_energy": energy / total if total > 0
                             else None},
        "events": [dict(e, seed=int(seed)) for seed, rec in zip(run.seeds, run.series,
                                                                strict=True)
                   for e in event_list(run.time, rec[:, CHANNELS.index("tension")],
                                       run.model is not None and run.model.tether == "rigid")],
        "units": UNITS,
    }

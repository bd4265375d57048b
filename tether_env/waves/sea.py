"""Synthesise a sea from named parameters and summarise it (what `tether-env waves` runs).

`make_sea(...)` builds the target (spectrum, or a measured record), checks the breaking
limit, synthesises components from a seeded generator and evaluates the elevation on a
uniform grid; `SeaReport.payload` holds the statistics with their units:

- hs_series: 4 std(eta) of the synthesised record (m);
- tp_series: peak period of the record's smoothed spectrum (s), `spectra.record_peak_period`
  (Welch, Hann, segments of 1/8 of the record, 50 % overlap; Gaussian smoothing of sigma =
  5 % of the peak frequency; 3-point parabolic refinement);
- hs_spectrum, tp_spectrum: of the target spectrum (Hs = 4 sqrt(m0); Tp its exact peak; for
  a table the tabulated maximum; for a record its own series statistics).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tether_env.constants import GRAVITY
from tether_env.errors import WaveError
from tether_env.waves import limits, spectra, synthesis

KINDS = ("jonswap", "pm", "bretschneider", "issc", "regular", "table", "record")
DEFAULT_DURATION = 1800.0  # s
SAMPLES_PER_PEAK_PERIOD = 40
TP_METHOD = ("Welch (Hann, segments 1/8 of the record, 50 % overlap), Gaussian smoothing "
             "sigma = 5 % of the peak frequency, 3-point parabolic peak refinement")
UNITS = {
    "hs_series": "m", "tp_series": "s", "hs_spectrum": "m", "tp_spectrum": "s",
    "hs_components": "m", "t1_spectrum": "s", "hs_limit": "m",
    "breaking_ratio": "1 (2 Hs / H_Miche(Tp); regular: 2a / H_Miche(omega))",
    "duration": "s", "dt": "s", "depth": "m (null = deep water)", "band": "rad/s",
    "gamma": "1", "n_components": "1", "n_samples": "1", "seed": "1",
    "record_duration": "s", "record_dt": "s",
}


@dataclass(frozen=True, eq=False)
class SeaReport:
    """A synthesised sea: target (spectrum or None for a record), components, t (s),
    eta (m) and the JSON-ready `payload`."""

    target: object
    components: synthesis.WaveComponents
    t: np.ndarray
    eta: np.ndarray
    payload: dict


def _require(kind: str, given: dict, allowed: set, required: set) -> None:
    extra = sorted(k for k, v in given.items() if v is not None and k not in allowed)
    if extra:
        raise WaveError(f"--{extra[0].replace('_', '-')} does not apply to --spectrum {kind}")
    missing = sorted(k for k in required if given.get(k) is None)
    if missing:
        raise WaveError(f"--spectrum {kind} needs --{missing[0].replace('_', '-')}")


def make_target(kind: str, *, hs=None, tp=None, t1=None, gamma=None, path=None):
    """The target spectrum for a parametric or tabulated sea (hs m, tp/t1 s, path file).

    Options that do not apply to `kind` are a WaveError rather than silently ignored.
    """
    given = {"hs": hs, "tp": tp, "t1": t1, "gamma": gamma, "file": path}
    if kind not in KINDS or kind == "record":
        raise WaveError(f"unknown spectrum {kind!r}; valid: {', '.join(KINDS)}")
    if kind == "table":
        _require(kind, given, {"file"}, {"file"})
        return spectra.TabulatedSpectrum.from_file(path)
    if hs is None:
        raise WaveError(f"--spectrum {kind} needs --hs (m)")
    if kind in ("bretschneider", "issc"):
        _require(kind, given, {"hs", "tp", "t1"}, {"hs"})
        if (tp is None) == (t1 is None):
            raise WaveError(f"--spectrum {kind} needs exactly one of --tp and --t1 (s)")
        return spectra.from_name(kind, hs=hs, tp=tp, t1=t1)
    if kind == "jonswap":
        _require(kind, given, {"hs", "tp", "gamma"}, {"hs", "tp"})
        return spectra.Jonswap(hs, tp, 3.3 if gamma is None else gamma)
    _require(kind, given, {"hs", "tp"}, {"hs", "tp"})
    return spectra.from_name(kind, hs=hs, tp=tp)


def _check_dt(dt: float, components) -> None:
    if not (math.isfinite(dt) and dt > 0):
        raise WaveError(f"--dt must be a positive time step (s), got {dt}")
    top = float(components.omega.max()) if components.n else 0.0
    if np.pi / dt < top:
        raise WaveError(f"--dt {dt:g} s is too coarse: its Nyquist frequency {np.pi / dt:.3g} "
                        f"rad/s is below the highest component {top:.3g} rad/s")


MAX_SAMPLES = 50_000_000  # samples of one synthesised record
MAX_WORK = 10_000_000_000  # samples x components of one record (about a minute)


def _check_size(duration: float, dt: float, n_components: int) -> None:
    """WaveError if the record (duration s at dt s) or its evaluation is too large."""
    samples = duration / dt
    if samples > MAX_SAMPLES:
        raise WaveError(f"--duration {duration:g} s at --dt {dt:.3g} s is {samples:.3g} "
                        f"samples, more than {MAX_SAMPLES:.0e}")
    if samples * n_components > MAX_WORK:
        raise WaveError(f"{samples:.3g} samples x {n_components} components is more than "
                        f"{MAX_WORK:.0e} evaluations: fewer --components or a shorter record")


def make_sea(kind: str, *, hs=None, tp=None, t1=None, gamma=None, path=None,
             depth: float | None = None, duration: float | None = None, seed: int = 0,
             dt: float | None = None, n_components: int = synthesis.DEFAULT_COMPONENTS,
             rayleigh: bool = False, jitter: bool = True, g: float = GRAVITY) -> SeaReport:
    """Build, check and synthesise a sea; see the module docstring. Units m, s, rad/s."""
    if not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise WaveError(f"seed must be a non-negative integer, got {seed!r}")
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise WaveError(f"duration must be positive (s), got {duration}")
    if kind == "record":
        return _record_sea(path, hs=hs, tp=tp, t1=t1, gamma=gamma, depth=depth,
                           duration=duration, dt=dt, seed=seed, g=g)
    target = make_target(kind, hs=hs, tp=tp, t1=t1, gamma=gamma, path=path)
    ratio = limits.check(target, depth, g)
    rng = np.random.default_rng(seed)
    comps = synthesis.synthesise(target, rng, n_components, depth, rayleigh=rayleigh,
                                 jitter=jitter, g=g)
    dt = target.tp / SAMPLES_PER_PEAK_PERIOD if dt is None else dt
    _check_dt(dt, comps)
    duration = DEFAULT_DURATION if duration is None else duration
    _check_size(duration, dt, comps.n)
    t = np.arange(int(round(duration / dt)) + 1) * dt
    eta = comps.elevation(t)
    payload = _statistics(eta, dt, comps)
    band = ([float(comps.omega[0])] * 2 if isinstance(target, spectra.RegularWave)
            else list(synthesis.spectral_band(target)))
    payload.update(
        spectrum=kind, hs_spectrum=target.hs, tp_spectrum=target.tp,
        t1_spectrum=_mean_period(target), gamma=getattr(target, "gamma", None),
        duration=float(t[-1]), dt=dt, n_samples=t.size, n_components=comps.n, seed=seed,
        depth=depth, breaking_ratio=ratio, hs_limit=_hs_limit(target, depth, g), band=band,
        rayleigh=rayleigh, jitter=jitter, tp_method=TP_METHOD, units=UNITS)
    return SeaReport(target, comps, t, eta, payload)


def _record_sea(path, *, hs, tp, t1, gamma, depth, duration, dt, seed, g) -> SeaReport:
    _require("record", {"hs": hs, "tp": tp, "t1": t1, "gamma": gamma, "file": path},
             {"file"}, {"file"})
    t_rec, eta_rec = synthesis.read_record(path)
    comps = synthesis.components_from_record(t_rec, eta_rec, depth, g=g)
    rec_dt = (t_rec[-1] - t_rec[0]) / (t_rec.size - 1)
    rec_duration = rec_dt * t_rec.size
    dt = rec_dt if dt is None else dt
    if not (math.isfinite(dt) and dt > 0):
        raise WaveError(f"--dt must be a positive time step (s), got {dt}")
    duration = rec_duration - rec_dt if duration is None else duration
    _check_size(duration, dt, comps.n)
    t = np.arange(int(round(duration / dt)) + 1) * dt
    eta = comps.elevation(t)
    payload = _statistics(eta, dt, comps)
    rec_hs = 4.0 * float(np.std(eta_rec))
    rec_tp = spectra.record_peak_period(eta_rec, rec_dt)
    ratio = limits.check_sea_state(rec_hs, rec_tp, depth, g)
    payload.update(
        spectrum="record", hs_spectrum=rec_hs, tp_spectrum=rec_tp, duration=float(t[-1]),
        dt=dt, n_samples=t.size, n_components=comps.n, seed=seed, depth=depth,
        breaking_ratio=ratio, hs_limit=limits.hs_limit(rec_tp, depth, g),
        band=[float(comps.omega[0]), float(comps.omega[-1])], record=str(path),
        record_duration=rec_duration, record_dt=rec_dt, repeats=bool(t[-1] >= rec_duration),
        tp_method=TP_METHOD, units=UNITS)
    return SeaReport(None, comps, t, eta, payload)


def _statistics(eta, dt, comps) -> dict:
    hs = 4.0 * float(np.std(eta))
    tp = spectra.record_peak_period(eta, dt) if hs > 0 else math.nan
    return {"hs_series": hs, "tp_series": tp, "hs_components": comps.hs}


def _mean_period(target):
    if isinstance(target, spectra.RegularWave):
        return target.tp
    m0, m1 = spectra.spectral_moment(target, 0), spectra.spectral_moment(target, 1)
    return 2.0 * math.pi * m0 / m1 if m1 > 0 else math.nan


def _hs_limit(target, depth, g):
    if isinstance(target, spectra.RegularWave):
        return 2.0 * math.sqrt(2.0) * limits.amplitude_limit(target.omega, depth, g)
    return limits.hs_limit(target.tp, depth, g)

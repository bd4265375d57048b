"""Validation studies of physics.md section 6: the sub-harmonic tongue, the paper's cases,
the pretension at which SPM_03 reproduces the test, ablations and the harmonic RAO.

Every study is a batch of regular runs integrated together; results are plain dicts so the
CLI can print them and tests can check them against the published observations.
"""

from __future__ import annotations

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics.model import build_model
from tether_env.experiments.regular import RegularCase, run_regular
from tether_env.waves import dispersion


def crossing_edges(x: np.ndarray, ratio: np.ndarray, level: float = 1.0) -> list[tuple]:
    """Intervals of x where ratio > level, edges linearly interpolated (None = open end)."""
    above = ratio > level
    edges = []
    i = 0
    while i < len(x):
        if not above[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(x) and above[j + 1]:
            j += 1
        lo = None if i == 0 else _interp_cross(x[i - 1], x[i], ratio[i - 1], ratio[i], level)
        hi = None if j == len(x) - 1 else _interp_cross(x[j], x[j + 1], ratio[j], ratio[j + 1],
                                                        level)
        edges.append((lo, hi))
        i = j + 1
    return edges


def _interp_cross(x0, x1, r0, r1, level):
    return float(x0 + (level - r0) * (x1 - x0) / (r1 - r0))


def _run(cfg, cases, tether, ablation, duration, dt=None, radiation="memory"):
    model = build_model(cfg, tether=tether, ablation=ablation, dt=dt, radiation=radiation)
    return run_regular(cfg, cases, duration=duration, model=model), model


def tongue_scan(cfg: FloaterConfig, amplitude: float, omegas, tether: str = "elastic",
                ablation: str = "full", duration: float = 300.0, pretension=None) -> dict:
    """Sub-harmonic over harmonic pitch along a line of constant wave amplitude (m)."""
    omegas = np.asarray(omegas, float)
    cases = [RegularCase(float(w), amplitude, pretension) for w in omegas]
    results, _ = _run(cfg, cases, tether, ablation, duration)
    ratio = np.array([r.subharmonic_ratio for r in results])
    return {"omega": omegas, "ratio": ratio,
            "harmonic": np.array([r.channels["pitch"]["harmonic"] for r in results]),
            "subharmonic": np.array([r.channels["pitch"]["subharmonic"] for r in results]),
            "bands": crossing_edges(omegas, ratio), "results": results}


def pretension_scan(cfg: FloaterConfig, case: RegularCase, factors, tether: str = "elastic",
                    duration: float = 300.0) -> dict:
    """One wave condition at pretensions factor x the config's (the installation varies)."""
    t0 = cfg.tether.pretension
    cases = [RegularCase(case.omega, case.amplitude, t0 * f, case.name) for f in factors]
    results, _ = _run(cfg, cases, tether, "full", duration)
    return {"pretension": np.array([c.pretension for c in cases]),
            "ratio": np.array([r.subharmonic_ratio for r in results]), "results": results}


def harmonic_rao(cfg: FloaterConfig, omegas, amplitude: float = 0.005,
                 tether: str = "elastic", duration: float = 120.0) -> dict:
    """Harmonic pitch RAO |theta2| / (k a) (rad per rad of wave slope) from small regular
    runs, the paper's normalisation (physics.md 6.1)."""
    omegas = np.asarray(omegas, float)
    cases = [RegularCase(float(w), amplitude) for w in omegas]
    results, _ = _run(cfg, cases, tether, "full", duration)
    k = dispersion.wavenumber(omegas, cfg.water_depth, cfg.g)
    pitch = np.array([r.channels["pitch"]["harmonic"] for r in results])
    return {"omega": omegas, "pitch_rao": pitch / (k * amplitude),
            "peak_omega": float(omegas[int(np.argmax(pitch / (k * amplitude)))])}


def heave_amplitude(result) -> float:
    """Half the peak-to-peak heave (m) in a run's analysis window."""
    i0 = np.searchsorted(result.time, result.window[0])
    z = result.series[i0:, 2]
    return float(0.5 * (z.max() - z.min()))

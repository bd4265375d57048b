"""Physical limits of a sea state: the finite-depth breaking (steepness) limit.

Criterion (Miche 1944): a wave of circular frequency w in depth h breaks above

    H_max(w, h) = 0.142 L tanh(k h),      w^2 = g k tanh(k h),  L = 2 pi / k

(deep water H/L <= 0.142; shallow water H <= 0.89 h).

- Regular wave of amplitude a: its height 2a is compared with H_max(w).
- Irregular sea (Hs, Tp): the design wave H = 2 Hs (the most probable largest of ~3000
  Rayleigh waves) is compared with H_max at the peak frequency 2 pi/Tp; equivalently Hs
  with Hs_max = H_max(2 pi/Tp) / 2. In deep water that caps Hs/Lp at 0.071 (1/14).

`breaking_ratio` (never raises for a valid sea) is the height over its limit; `check`
raises WaveError above 1, with a message giving the height, the limit, the period and the
depth. A sea beyond the limit is never simulated silently.
"""

from __future__ import annotations

import math

import numpy as np

from tether_env.constants import GRAVITY
from tether_env.errors import WaveError
from tether_env.waves import dispersion
from tether_env.waves.spectra import RegularWave


def hs_limit(tp: float, depth: float | None = None, g: float = GRAVITY) -> float:
    """Largest significant wave height (m) at peak period `tp` (s), depth (m, None = deep)."""
    if not (math.isfinite(tp) and tp > 0):
        raise WaveError(f"Tp must be a positive period in s, got {tp}")
    h_max = float(dispersion.breaking_height(2.0 * np.pi / tp, depth, g))
    return h_max / dispersion.DESIGN_WAVE_FACTOR


def amplitude_limit(omega: float, depth: float | None = None, g: float = GRAVITY) -> float:
    """Largest regular-wave amplitude (m) at `omega` (rad/s): half the Miche height."""
    if not (math.isfinite(omega) and omega > 0):
        raise WaveError(f"wave frequency must be positive (rad/s), got {omega}")
    return 0.5 * float(dispersion.breaking_height(omega, depth, g))


def _describe(sea):
    """('regular', amplitude, omega) or ('irregular', hs, tp) for a wave-like object."""
    if isinstance(sea, RegularWave) or getattr(sea, "kind", None) == "regular":
        return "regular", float(sea.amplitude), float(sea.omega)
    if hasattr(sea, "hs") and hasattr(sea, "tp"):
        return "irregular", float(sea.hs), float(sea.tp)
    raise WaveError(f"cannot judge the breaking limit of {type(sea).__name__}: need a "
                    f"spectrum, a RegularWave or a SeaState")


def breaking_ratio(sea, depth: float | None = None, g: float = GRAVITY) -> float:
    """Wave height over its breaking limit (dimensionless; above 1 the sea breaks).

    `sea`: a spectrum (hs, tp in m, s), a RegularWave (amplitude m, omega rad/s) or a
    sampled SeaState; depth in m (None = deep).
    """
    kind, height, period_or_omega = _describe(sea)
    if kind == "regular":
        return height / amplitude_limit(period_or_omega, depth, g)
    return height / hs_limit(period_or_omega, depth, g)


def breaking_ratios(regular, height, frequency, depth: float | None = None,
                    g: float = GRAVITY) -> np.ndarray:
    """`breaking_ratio` of many seas at one depth (m), equal to one call each: `regular`
    (m,) bool, `height` (m,) the amplitude (m) of a regular wave or Hs (m) of a sea,
    `frequency` (m,) its omega (rad/s) or Tp (s)."""
    regular = np.asarray(regular, bool)
    frequency = np.asarray(frequency, float)
    if frequency.size == 1 and math.isfinite(frequency[0]) and frequency[0] > 0:
        return np.array([float(np.asarray(height, float).reshape(-1)[0])
                         / _limit_one(bool(regular.reshape(-1)[0]), float(frequency[0]),
                                      depth, g)])
    if not np.all(np.isfinite(frequency) & (frequency > 0)):
        bad = frequency[~(np.isfinite(frequency) & (frequency > 0))][0]
        raise WaveError(f"wave frequency (rad/s) or Tp (s) must be positive, got {bad}")
    omega = np.where(regular, frequency, 2.0 * np.pi / frequency)
    h_max = dispersion.breaking_heights(omega, depth, g)
    limit = np.where(regular, 0.5 * h_max, h_max / dispersion.DESIGN_WAVE_FACTOR)
    return np.asarray(height, float) / limit


def _limit_one(regular: bool, frequency: float, depth, g: float) -> float:
    """The breaking limit (m) of `breaking_ratios` for one sea, in floats (the same value):
    half the Miche height at omega = frequency (regular), or that height over
    DESIGN_WAVE_FACTOR at Tp = frequency."""
    omega = frequency if regular else 2.0 * np.pi / frequency
    if dispersion.is_deep(depth):
        k, t = omega * omega / g, 1.0
    else:
        k = dispersion.wavenumber_one(omega, depth, g)
        t = float(np.tanh(k * depth))
    h_max = dispersion.MICHE_COEFFICIENT * 2.0 * np.pi / k * t
    return 0.5 * h_max if regular else h_max / dispersion.DESIGN_WAVE_FACTOR


def _depth_text(depth) -> str:
    return "deep water" if dispersion.is_deep(depth) else f"depth {depth:.3g} m"


def check_sea_state(hs: float, tp: float, depth: float | None = None,
                    g: float = GRAVITY) -> float:
    """Raise WaveError if Hs (m) at Tp (s) breaks; else return the breaking ratio."""
    limit = hs_limit(tp, depth, g)
    if hs > limit:
        raise WaveError(f"Hs {hs:.3g} m exceeds the breaking limit {limit:.2g} m at Tp "
                        f"{tp:.3g} s, {_depth_text(depth)} (Miche: 2 Hs <= 0.142 L tanh kh)")
    return hs / limit


def check_regular(amplitude: float, omega: float, depth: float | None = None,
                  g: float = GRAVITY) -> float:
    """Raise WaveError if a regular wave (amplitude m, omega rad/s) breaks; else its ratio."""
    limit = amplitude_limit(omega, depth, g)
    if amplitude > limit:
        raise WaveError(f"regular wave amplitude {amplitude:.3g} m exceeds the breaking limit "
                        f"{limit:.2g} m at {omega:.3g} rad/s (T {2 * np.pi / omega:.3g} s), "
                        f"{_depth_text(depth)} (Miche: H = 2a <= 0.142 L tanh kh)")
    return amplitude / limit


def check(sea, depth: float | None = None, g: float = GRAVITY) -> float:
    """Raise WaveError if `sea` (see `breaking_ratio`) breaks; else return its ratio."""
    kind, height, period_or_omega = _describe(sea)
    if kind == "regular":
        return check_regular(height, period_or_omega, depth, g)
    return check_sea_state(height, period_or_omega, depth, g)

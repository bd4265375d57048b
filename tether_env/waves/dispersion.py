"""Linear (Airy) wave theory in finite depth: dispersion, particle kinematics, breaking limit.

Conventions: z is up with z = 0 at the still-water level and z = -h at the seabed; waves
travel along +x; a component is eta = a cos(w t - k x + phi), so at x = 0 it is
a cos(w t + phi). `depth=None` (or inf) means deep water.
"""

from __future__ import annotations

import math

import numpy as np

from tether_env.constants import GRAVITY
from tether_env.errors import WaveError

MICHE_COEFFICIENT = 0.142  # H/L limit of deep-water waves (Miche 1944)
# H_max / Hs for irregular seas: the most probable largest of ~3000 Rayleigh waves
# (sqrt(ln N / 2) = 2.0). In deep water this caps the significant steepness Hs/Lp at
# 0.071 = 1/14, between the observed 1/13 and DNV-RP-C205's 1/15.
DESIGN_WAVE_FACTOR = 2.0


def is_deep(depth: float | None) -> bool:
    """True for deep water (`depth` None or +inf); a non-positive depth is a WaveError."""
    if depth is None or depth == math.inf:
        return True
    if not (math.isfinite(depth) and depth > 0):
        raise WaveError(f"water depth must be positive (m), got {depth}")
    return False


def _guo_start(y):
    """Guo's (2002) x = k h for y = w^2 h / g (error < 1 %)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(y > 0, y / (1.0 - np.exp(-(y**1.25))) ** 0.4, 0.0)
    # very long waves (y below ~1e-13): 1 - exp rounds to 0; there x = sqrt(y) (shallow water)
    return np.where(np.isfinite(x), x, np.sqrt(y))


def _checked(w: np.ndarray) -> np.ndarray:
    """w (rad/s), or a WaveError unless every frequency is finite and non-negative."""
    if np.any(w < 0) or not np.all(np.isfinite(w)):
        raise WaveError("wave frequencies must be finite and non-negative (rad/s)")
    return w


def wavenumber(omega, depth: float | None = None, g: float = GRAVITY) -> np.ndarray:
    """Wavenumber k (rad/m) solving w^2 = g k tanh(k h) for circular frequencies `omega` (rad/s).

    Vectorised. Starts from Guo's (2002) explicit approximation (error < 1 %) and refines
    with Newton on x tanh x = w^2 h / g (x = k h) to machine precision. k = 0 at w = 0.
    """
    w = np.asarray(omega, dtype=float)
    if w.size == 1 and not is_deep(depth) and math.isfinite(w.flat[0]) and w.flat[0] >= 0:
        k = wavenumber_one(float(w.flat[0]), depth, g)  # the same value, in floats
        return np.float64(k) if w.ndim == 0 else np.full(w.shape, k)
    w = _checked(w)
    if is_deep(depth):
        return w**2 / g
    y = w**2 * depth / g
    x = _guo_start(y)
    for _ in range(50):
        t = np.tanh(x)
        step = (x * t - y) / (t + x * (1.0 - t * t) + (x == 0))
        x = x - step
        if np.all(np.abs(step) <= 1e-15 * np.maximum(x, 1.0)):
            break
    return x / depth


def wavenumber_each(omega, depth: float | None = None, g: float = GRAVITY) -> np.ndarray:
    """`wavenumber` of every element of the 1-D `omega` (rad/s) as if alone: each element's
    Newton iteration stops at its own convergence, so the values equal one scalar call
    each (`wavenumber` stops when the whole array has converged)."""
    w = np.asarray(omega, dtype=float).reshape(-1)
    if w.size == 1 and not is_deep(depth) and math.isfinite(w[0]) and w[0] >= 0:
        return np.array([wavenumber_one(float(w[0]), depth, g)])
    w = _checked(w)
    if is_deep(depth):
        return w**2 / g
    y = w**2 * depth / g
    x = _guo_start(y)
    active = np.arange(w.size)
    for _ in range(50):
        xa, ya = x[active], y[active]
        t = np.tanh(xa)
        step = (xa * t - ya) / (t + xa * (1.0 - t * t) + (xa == 0))
        xa = xa - step
        x[active] = xa
        active = active[~(np.abs(step) <= 1e-15 * np.maximum(xa, 1.0))]
        if not active.size:
            break
    return x / depth


def wavenumber_one(w: float, depth: float, g: float = GRAVITY) -> float:
    """`wavenumber_each` (and `wavenumber`) of one finite, non-negative frequency w (rad/s)
    at a finite depth (m), in floats: the same operations (numpy's tanh, exp and power), the
    same value."""
    y = w * w * depth / g
    x = 0.0
    if y > 0:
        den = float(np.power(1.0 - float(np.exp(-float(np.power(y, 1.25)))), 0.4))
        x = y / den if den != 0 else math.inf
    if not math.isfinite(x):
        x = math.sqrt(y)
    for _ in range(50):
        t = float(np.tanh(x))
        step = (x * t - y) / (t + x * (1.0 - t * t) + (x == 0))
        x = x - step
        if abs(step) <= 1e-15 * max(x, 1.0):
            break
    return x / depth


def wavelength(omega, depth: float | None = None, g: float = GRAVITY) -> np.ndarray:
    """Wavelength L = 2 pi / k (m)."""
    return 2.0 * np.pi / wavenumber(omega, depth, g)


def depth_factors(k, z, depth: float | None):
    """Vertical decay of the orbital motion: cosh(k(z+h))/sinh(kh) and sinh(k(z+h))/sinh(kh).

    Broadcasts `k` (rad/m) against `z` (m). Written with decaying exponentials so it neither
    overflows for large k h nor differs from the deep-water e^{kz} beyond round-off. z is
    clipped to [-h, 0]: linear theory says nothing above the still-water level.
    """
    k = np.asarray(k, dtype=float)
    if is_deep(depth):
        e = np.exp(k * np.minimum(z, 0.0))
        return e, e
    z = np.clip(z, -depth, 0.0)
    up = np.exp(k * z)
    down = np.exp(-k * (z + 2.0 * depth))
    denom = -np.expm1(-2.0 * k * depth)
    return (up + down) / denom, (up - down) / denom


def kinematics(omega, amplitude, phase, k, depth: float | None, z, t):
    """Exact particle velocity and acceleration at x = 0 for a sum of components.

    omega (rad/s), amplitude (m), phase (rad), k (rad/m): arrays (n,). z (m): array (nz,).
    t (s): array (nt,). Returns (u, w, du/dt, dw/dt), each (nt, nz), in m/s and m/s^2:
    u = sum a w C cos(th), w = -sum a w S sin(th), th = w t + phi, with C, S the
    `depth_factors`.
    """
    c, s = depth_factors(np.asarray(k)[:, None], np.atleast_1d(z)[None, :], depth)  # (n, nz)
    theta = np.multiply.outer(np.atleast_1d(t), omega) + phase  # (nt, n)
    cos, sin = np.cos(theta), np.sin(theta)
    aw, aw2 = amplitude * omega, amplitude * omega**2
    return (cos @ (aw[:, None] * c), -sin @ (aw[:, None] * s),
            -sin @ (aw2[:, None] * c), -cos @ (aw2[:, None] * s))


def breaking_height(omega, depth: float | None = None, g: float = GRAVITY) -> np.ndarray:
    """Largest non-breaking wave height (m), Miche: H_max = 0.142 L tanh(k h).

    Deep water: H/L <= 0.142; shallow water: H <= 0.142 * 2 pi h = 0.89 h.
    """
    k = wavenumber(omega, depth, g)
    t = 1.0 if is_deep(depth) else np.tanh(k * depth)
    return MICHE_COEFFICIENT * 2.0 * np.pi / k * t


def breaking_heights(omega, depth: float | None = None, g: float = GRAVITY) -> np.ndarray:
    """`breaking_height` (m) of every element of the 1-D `omega` (rad/s) as if alone
    (`wavenumber_each`)."""
    k = wavenumber_each(omega, depth, g)
    t = 1.0 if is_deep(depth) else np.tanh(k * depth)
    return MICHE_COEFFICIENT * 2.0 * np.pi / k * t


def breaking_ratio(height: float, omega: float, depth: float | None = None,
                   g: float = GRAVITY) -> float:
    """Wave height over its Miche limit at `omega`; above 1 the wave breaks."""
    return float(height / breaking_height(omega, depth, g))


def sea_state_breaking_ratio(hs: float, tp: float, depth: float | None = None,
                             g: float = GRAVITY) -> float:
    """Breaking ratio of an irregular sea: the design wave 2 Hs (m) against Miche at Tp (s).

    See DESIGN_WAVE_FACTOR; equivalently Hs against the limit Hs_max = H_Miche(Tp) / 2.
    """
    if not (math.isfinite(tp) and tp > 0):
        raise WaveError(f"Tp must be a positive period in s, got {tp}")
    return breaking_ratio(DESIGN_WAVE_FACTOR * hs, 2.0 * np.pi / tp, depth, g)


def check_breaking(ratio: float, what: str) -> None:
    """Raise WaveError if `ratio` (from the functions above) exceeds 1.

    `what` names the wave (e.g. "regular wave a = 0.05 m at 9 rad/s, depth 0.42 m").
    `tether_env.waves.limits.check` words the message in heights and periods.
    """
    if ratio > 1.0:
        raise WaveError(f"{what} is beyond the breaking limit (Miche H/L <= 0.142 tanh kh): "
                        f"height is {ratio:.2f} x the limit")

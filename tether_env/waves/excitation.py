"""Wave excitation and flow kinematics as precomputed time series for the simulator.

Convention (Capytaine, e^{-i w t}): the hydro database gives X(w) per unit amplitude for
surge, heave (N/m) and pitch about the CoG (N m/m), such that the elevation a cos(w t) at
x = 0 produces F(t) = Re(a X e^{-i w t}) = a |X| cos(w t - arg X). For a sea
eta = sum a_i cos(w_i t + phi_i),

    F(t) = r(t) Re sum_i a_i X(w_i) e^{-i (w_i t + phi_i)}

with r(t) the half-cosine wave ramp (`synthesis.ramp_factor`). Series are sampled on the
uniform grid t_k = k dt_table, k = 0 .. n_t - 1, n_t = ceil(duration / dt_table) + 1, so an
RK4 integrator of step dt that asks for dt_table = dt/2 reads F(t_n), F(t_n + dt/2) and
F(t_n + dt) at rows 2n, 2n + 1 and 2n + 2 directly. The sum over components is evaluated by
blocks (one matrix product per chunk, memory bounded; see `synthesis`), e.g. 3.6e6 samples
of 200 components in a few seconds.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np
from numba import njit

from tether_env.errors import WaveError
from tether_env.waves.synthesis import (
    DEFAULT_RAMP,
    WaveComponents,
    harmonic_sum,
    ramp_factor,
    uniform_harmonic_sum,
)


def n_samples(duration: float, dt_table: float) -> int:
    """Number of samples n_t = ceil(duration / dt_table) + 1 (both in s); t_last >= duration."""
    if not (math.isfinite(duration) and duration >= 0):
        raise WaveError(f"duration must be a non-negative time (s), got {duration}")
    if not (math.isfinite(dt_table) and dt_table > 0):
        raise WaveError(f"table time step must be positive (s), got {dt_table}")
    return int(math.ceil(duration / dt_table - 1e-9)) + 1


def time_grid(duration: float, dt_table: float) -> np.ndarray:
    """The table times t_k = k dt_table (s), k < n_samples(duration, dt_table)."""
    return np.arange(n_samples(duration, dt_table)) * dt_table


def _same_depth(a, b) -> bool:
    deep_a = a is None or math.isinf(a)
    deep_b = b is None or math.isinf(b)
    if deep_a or deep_b:
        return deep_a and deep_b
    return abs(a - b) <= 0.01 * b


def fraction_outside(components: WaveComponents, grid) -> float:
    """Fraction of the components' m0 outside the frequencies `grid` (rad/s) of a hydro
    database, where they get no excitation (0 for a calm sea)."""
    if not components.m0 > 0:
        return 0.0
    outside = (components.omega < grid[0]) | (components.omega > grid[-1])
    return 0.5 * float(np.sum(components.amplitude[outside] ** 2)) / components.m0


def excitation_coefficients(components: WaveComponents, db) -> np.ndarray:
    """Complex force amplitudes a_i X(w_i), (n, 3) in N and N m (surge, heave, pitch).

    `db` is a HydroDatabase (or anything with `interp_excitation(omega) -> (..., 3)` and
    `water_depth`). X is zero outside the database's frequency grid: a warning is issued if
    more than 1 % of the sea's m0 lies there. Components synthesised for another depth
    than the database's are a WaveError.
    """
    _check_depth(components.depth, db)
    grid = getattr(db, "omega", None)
    if grid is not None and components.m0 > 0:
        lost = fraction_outside(components, grid)
        if lost > 0.01:
            warnings.warn(f"{100 * lost:.1f} % of the sea's energy lies outside the hydro "
                          f"database's {grid[0]:g}-{grid[-1]:g} rad/s: no excitation there",
                          stacklevel=3)
    return components.amplitude[:, None] * np.asarray(db.interp_excitation(components.omega))


def _check_depth(depth: float, db) -> None:
    """WaveError unless components synthesised for `depth` (m) suit the database's depth."""
    db_depth = getattr(db, "water_depth", depth)
    if not _same_depth(depth, db_depth):
        raise WaveError(f"wave components are for depth {depth} m but the hydro "
                        f"database is for {db_depth} m: synthesise with depth=db.water_depth")


def excitation_coefficients_many(omega, amplitude, depth, db) -> np.ndarray:
    """`excitation_coefficients` of m seas at one depth (m) given as padded arrays omega
    (rad/s) and amplitude (m), (m, W) (padding: amplitude 0): (m, W, 3) complex, N and N m,
    equal to one call each, with the same depth check and warning."""
    _check_depth(depth, db)
    omega, amplitude = np.asarray(omega, float), np.asarray(amplitude, float)
    grid = getattr(db, "omega", None)
    outside = None if grid is None else (omega < grid[0]) | (omega > grid[-1])
    if outside is not None and outside.any():  # else nothing is lost and nothing warned
        energy = 0.5 * np.sum(amplitude**2, axis=1)
        lost = 0.5 * np.sum(np.where(outside, amplitude, 0.0) ** 2, axis=1)
        worst = np.max(np.where(energy > 0, lost / np.where(energy > 0, energy, 1.0), 0.0),
                       initial=0.0)
        if worst > 0.01:
            warnings.warn(f"{100 * worst:.1f} % of the sea's energy lies outside the hydro "
                          f"database's {grid[0]:g}-{grid[-1]:g} rad/s: no excitation there",
                          stacklevel=3)
    return amplitude[..., None] * np.asarray(db.interp_excitation(omega))


def excitation_parts_one(omega, amplitude, depth, db, out_re, out_im) -> None:
    """`excitation_coefficients_many` of one sea (omega, amplitude (W,) rad/s and m, padding
    amplitude 0) written as out_re[:, :W], out_im[:, :W] (out (3, W' >= W), C-contiguous: one
    compiled version for every width) = its coefficients' real and imaginary parts (N, N m):
    the same values, depth check and warning, the interpolation compiled (the scalar reset's
    path; `db` a HydroDatabase)."""
    _check_depth(depth, db)
    re, im = db._excitation_parts
    if _coefficients_one(omega, amplitude, db.omega, re, im, out_re, out_im):
        excitation_coefficients_many(omega[None], amplitude[None], depth, db)  # its warning


@njit(cache=True)
def _interp_zero(x, xp, fp):
    """np.interp(x, xp, fp, left=0, right=0) of one x (xp increasing, 2 points or more):
    numpy's binary search and formula, so the same value."""
    n = xp.shape[0]
    if np.isnan(x):
        return x
    if x < xp[0] or x > xp[n - 1]:
        return 0.0
    if x == xp[n - 1]:
        return fp[n - 1]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    if xp[lo] == x:
        return fp[lo]
    slope = (fp[lo + 1] - fp[lo]) / (xp[lo + 1] - xp[lo])
    r = slope * (x - xp[lo]) + fp[lo]
    if np.isnan(r):
        r = slope * (x - xp[lo + 1]) + fp[lo + 1]
        if np.isnan(r) and fp[lo] == fp[lo + 1]:
            r = fp[lo]
    return r


@njit(cache=True)
def _coefficients_one(omega, amplitude, grid, re, im, out_re, out_im):
    """The loop of `excitation_parts_one`; returns whether a component with energy lies
    outside the grid (the caller then warns as the array path does). The complex products
    of the array path (X = re + 1j im, then amplitude X) are spelt out, signed zeros
    included."""
    outside = False
    for i in range(omega.shape[0]):
        w, a = omega[i], amplitude[i]
        if (w < grid[0] or w > grid[grid.shape[0] - 1]) and a != 0.0:
            outside = True
        for j in range(3):
            x_im = _interp_zero(w, grid, im[j])
            x_r = _interp_zero(w, grid, re[j]) + (0.0 * x_im - 1.0 * 0.0)
            x_i = 0.0 + (0.0 * 0.0 + 1.0 * x_im)
            out_re[j, i] = a * x_r - 0.0 * x_i
            out_im[j, i] = a * x_i + 0.0 * x_r
    return outside


def excitation_series(components: WaveComponents, db, duration: float, dt_table: float,
                      ramp: float = DEFAULT_RAMP) -> np.ndarray:
    """Wave force series F(t_k) (n_t, 3) float64: surge (N), heave (N), pitch (N m) at the CoG.

    duration, dt_table and ramp in s (ramp = 0: no ramp). See the module docstring.
    """
    n_t = n_samples(duration, dt_table)
    coeffs = excitation_coefficients(components, db)
    out = uniform_harmonic_sum(components.omega, components.phase, coeffs, 0.0, dt_table, n_t)
    out *= ramp_factor(np.arange(n_t) * dt_table, ramp)[:, None]
    return out


def excitation_series_batch(components: Sequence[WaveComponents], db, duration: float,
                            dt_table: float, ramp: float = DEFAULT_RAMP) -> np.ndarray:
    """`excitation_series` for one sea per env: (n_env, n_t, 3) float64.

    `db`: one database for all envs or a sequence of one per env.
    """
    components = list(components)
    dbs = list(db) if isinstance(db, (list, tuple)) else [db] * len(components)
    if len(dbs) != len(components):
        raise WaveError(f"{len(components)} seas but {len(dbs)} hydro databases")
    n_t = n_samples(duration, dt_table)
    r = ramp_factor(np.arange(n_t) * dt_table, ramp)[:, None]
    out = np.empty((len(components), n_t, 3))
    for i, (comps, dbi) in enumerate(zip(components, dbs, strict=True)):
        coeffs = excitation_coefficients(comps, dbi)
        out[i] = uniform_harmonic_sum(comps.omega, comps.phase, coeffs, 0.0, dt_table, n_t)
        out[i] *= r
    return out


def elevation_series(components: WaveComponents, duration: float, dt_table: float,
                     ramp: float = DEFAULT_RAMP, x: float = 0.0) -> np.ndarray:
    """Ramped elevation r(t_k) eta(x, t_k) (m), (n_t,), on the same grid as the excitation."""
    n_t = n_samples(duration, dt_table)
    eta = uniform_harmonic_sum(components.omega, components.phase_at(x),
                               components.amplitude.astype(complex), 0.0, dt_table, n_t)[:, 0]
    return eta * ramp_factor(np.arange(n_t) * dt_table, ramp)


def kinematics_series(components: WaveComponents, z_points, t, x: float = 0.0,
                      ramp: float = DEFAULT_RAMP):
    """Ramped particle kinematics at x (m) and depths `z_points` (m, z up, >= -h).

    t (s): 1-D times (uniform grids are evaluated by blocks). Returns (u, w, du/dt, dw/dt),
    each (n_t, n_z): horizontal/vertical velocity (m/s) and acceleration (m/s^2), times the
    ramp r(t) (the same ramp as the excitation, so Morison drag starts from calm water;
    ramp = 0 for none). Linear theory; points above z = 0 get the still-water-level values.
    """
    t = np.asarray(t, dtype=float).reshape(-1)
    coeffs, nz = components.kinematic_coefficients(z_points)
    out = harmonic_sum(components.omega, components.phase_at(x), coeffs, t)
    out *= ramp_factor(t, ramp)[:, None]
    return tuple(out[:, q * nz:(q + 1) * nz] for q in range(4))


def surface_profile(components: WaveComponents, x, t: float,
                    ramp: float = DEFAULT_RAMP) -> np.ndarray:
    """Ramped elevation r(t) eta(x, t) (m) along the points x (m) at one time t (s)."""
    x = np.asarray(x, dtype=float)
    phase = components.omega * t + components.phase
    terms = components.amplitude * np.cos(phase[None, :] - np.outer(x, components.wavenumber))
    return terms.sum(axis=1) * float(ramp_factor(t, ramp))

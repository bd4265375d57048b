"""Hydrostatic and incident-wave (Froude-Krylov) pressure over the instantaneous wetted hull.

The "nonlinear" hydrostatics mode (docs/model.md, "Nonlinear hydrostatics"): the hull is
cut into slices along its axis (discs of the coaxial cylinder sections); each slice, in the
floater's displaced and pitched position, is wetted below the undisturbed incident elevation at its
axis point. Its wet volume V and centroid come in closed form (a tilted disc cut by a
horizontal plane is a circular segment; the segment's area and moments integrate exactly
along the axis), so the hydrostatic part is exact for cylinders at any heel. The pressure
p = -rho g z + p_d, with p_d the linear incident-wave pressure under Wheeler stretching,
vanishes on the cut, so by Gauss the slice carries f = -V grad p at its wet centroid.

The kernel adds the difference between this integral under the wave and in calm water
(`wave_delta`); the force table loses the same integral linearised about the mean wetted
hull (`linear_table`), so the mode reduces to the BEM excitation plus the pitched
hydrostatics as the amplitude goes to 0, and equals them exactly in calm water.

Wave columns (per table row, after the hull strips' 2 n_strips velocity columns):
eta, d eta/dx, d2 eta/dx2 at x = 0 (m, 1, 1/m), then for each point z'_j of a uniform grid of
stretched depths: dp/dx, dp/dz', d2p/dx2, d2p/dx dz' (Pa/m, Pa/m, Pa/m^2, Pa/m^2) at x = 0.
grid = (z'_0 m, spacing m, n points, water depth m or 0 for deep water).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

N_HEAD = 3  # eta, eta_x, eta_xx
N_PER_POINT = 4  # p_x, p_z, p_xx, p_xz
TINY_HEEL = 1e-9  # |sin(theta)| below which a slice is cut level (the segment limit)


@njit(cache=True, _nrt=False)
def _g(w, r):
    """Antiderivative in w of the segment area A(w) (the disc part beyond w), m^3."""
    if w <= -r:
        return math.pi * r * r * w
    if w >= r:
        return 0.0
    q = math.sqrt(r * r - w * w)
    return r * r * w * math.acos(w / r) - r * r * q + q * q * q / 3.0


@njit(cache=True, _nrt=False)
def _h(w, r):
    """Antiderivative in w of the segment's first moment (2/3)(r^2 - w^2)^(3/2), m^4."""
    if w <= -r:
        return -math.pi * r**4 / 8.0
    if w >= r:
        return math.pi * r**4 / 8.0
    q = math.sqrt(r * r - w * w)
    return (2.0 / 3.0) * (w / 8.0 * (5.0 * r * r - 2.0 * w * w) * q
                          + 3.0 * r**4 / 8.0 * math.asin(w / r))


@njit(cache=True, _nrt=False)
def _k(w, r):
    """Antiderivative in w of w A(w), m^4."""
    if w <= -r:
        return math.pi * r * r * w * w / 2.0 - math.pi * r**4 / 16.0
    if w >= r:
        return math.pi * r**4 / 16.0
    q = math.sqrt(r * r - w * w)
    asn = math.asin(w / r)
    return (r * r * (0.5 * w * w * math.acos(w / r) + 0.25 * r * r * asn - 0.25 * w * q)
            - (w / 8.0 * (2.0 * w * w - r * r) * q + r**4 / 8.0 * asn))


@njit(cache=True, _nrt=False)
def slice_wet(s0, s1, r, z0, sn, cs, level):
    """Wet part of the slice s0..s1 (m along the axis from the keel) of radius r (m) whose
    axis point at s0 is at height z0 (m), pitched (sin, cos), below the horizontal `level`
    (m): (volume m^3, axial first moment m^4, first moment along the in-plane normal
    (cos th, -sin th), m^4)."""
    big = abs(sn)
    if big < TINY_HEEL:
        wet = min(max((level - z0) / cs, 0.0), s1 - s0)
        a = math.pi * r * r
        return a * wet, a * wet * (s0 + 0.5 * wet), 0.0
    c = cs / big
    w0 = (z0 - level) / big
    w1 = w0 + (s1 - s0) * c
    dg = _g(w1, r) - _g(w0, r)
    vol = dg / c
    axial = s0 * vol + (_k(w1, r) - _k(w0, r) - w0 * dg) / (c * c)
    normal = (_h(w1, r) - _h(w0, r)) / c
    return vol, axial, normal if sn >= 0.0 else -normal


@njit(cache=True, _nrt=False)
def _rows(dte, t, n):
    """Catmull-Rom rows and weights of time t (s) in a table of n rows every dte s."""
    u = t / dte
    j = int(math.floor(u))
    f = u - j
    f2 = f * f
    f3 = f2 * f
    return (min(max(j - 1, 0), n - 1), min(max(j, 0), n - 1), min(max(j + 1, 0), n - 1),
            min(max(j + 2, 0), n - 1), -0.5 * f3 + f2 - 0.5 * f, 1.5 * f3 - 2.5 * f2 + 1.0,
            -1.5 * f3 + 2.0 * f2 + 0.5 * f, 0.5 * f3 - 0.5 * f2)


@njit(cache=True, _nrt=False)
def _at(kin, col, j0, j1, j2, j3, w0, w1, w2, w3):
    return w0 * kin[j0, col] + w1 * kin[j1, col] + w2 * kin[j2, col] + w3 * kin[j3, col]


@njit(cache=True, _nrt=False)
def wave_delta(x, z, sn, cs, t, kin, dte, col, p_rhog, kg, draft, slices, grid):
    """Generalised force (F_x N, F_z N, M_y N m about the CoG) of the hydrostatic and
    incident-wave pressure on the wetted slices under the wave at time t (s), less the
    same in calm water. x, z: CoG surge and heave from rest (m); kin's wave columns start
    at `col`; slices (n, 3): axis start, end (m above the keel), radius (m)."""
    n_t = kin.shape[0]
    j0, j1, j2, j3, w0, w1, w2, w3 = _rows(dte, t, n_t)
    eta0 = _at(kin, col, j0, j1, j2, j3, w0, w1, w2, w3)
    eta1 = _at(kin, col + 1, j0, j1, j2, j3, w0, w1, w2, w3)
    eta2 = _at(kin, col + 2, j0, j1, j2, j3, w0, w1, w2, w3)
    zmin, dzg, n_g, depth = grid[0], grid[1], int(grid[2]), grid[3]
    zg = -draft + kg + z
    fx = fz = m = 0.0
    for i in range(slices.shape[0]):
        s0, s1, r = slices[i, 0], slices[i, 1], slices[i, 2]
        za = zg + (s0 - kg) * cs
        # calm water: the hydrostatic part only
        v, ax, nr = slice_wet(s0, s1, r, za, sn, cs, 0.0)
        if v > 0.0:
            sc, uc = ax / v - kg, nr / v
            fz -= p_rhog * v
            m += p_rhog * v * (sc * sn + uc * cs)
        xm = x + (0.5 * (s0 + s1) - kg) * sn  # the slice's axis point: its local elevation
        level = eta0 + xm * eta1 + 0.5 * xm * xm * eta2
        v, ax, nr = slice_wet(s0, s1, r, za, sn, cs, level)
        if v <= 0.0:
            continue
        sc, uc = ax / v - kg, nr / v
        dx = sc * sn + uc * cs
        dz = sc * cs - uc * sn
        xc, zc = x + dx, zg + dz
        e_loc = eta0 + xc * eta1 + 0.5 * xc * xc * eta2
        e_x = eta1 + xc * eta2
        if depth > 0.0:  # Wheeler: z' = h (z - eta) / (h + eta)
            hh = depth + e_loc
            zs = depth * (zc - e_loc) / hh
            dzs_dz = depth / hh
            dzs_dx = -e_x * depth * (depth + zc) / (hh * hh)
        else:
            zs = zc - e_loc
            dzs_dz = 1.0
            dzs_dx = -e_x
        u = min(max((zs - zmin) / dzg, 0.0), n_g - 1.0)
        g = min(int(u), n_g - 2)
        f = u - g
        c0 = col + N_HEAD + N_PER_POINT * g
        c1 = c0 + N_PER_POINT
        px = ((1.0 - f) * _at(kin, c0, j0, j1, j2, j3, w0, w1, w2, w3)
              + f * _at(kin, c1, j0, j1, j2, j3, w0, w1, w2, w3))
        pz = ((1.0 - f) * _at(kin, c0 + 1, j0, j1, j2, j3, w0, w1, w2, w3)
              + f * _at(kin, c1 + 1, j0, j1, j2, j3, w0, w1, w2, w3))
        pxx = ((1.0 - f) * _at(kin, c0 + 2, j0, j1, j2, j3, w0, w1, w2, w3)
               + f * _at(kin, c1 + 2, j0, j1, j2, j3, w0, w1, w2, w3))
        pxz = ((1.0 - f) * _at(kin, c0 + 3, j0, j1, j2, j3, w0, w1, w2, w3)
               + f * _at(kin, c1 + 3, j0, j1, j2, j3, w0, w1, w2, w3))
        pz_here = pz + xc * pxz
        gx = px + xc * pxx + pz_here * dzs_dx
        gz = pz_here * dzs_dz - p_rhog
        fx -= v * gx
        fz -= v * gz
        m += dz * (-v * gx) - dx * (-v * gz)
    return fx, fz, m


def slices_of(bounds: np.ndarray, diameters: np.ndarray, per_metre: float,
              minimum: int = 4) -> np.ndarray:
    """Slices (n, 3) = (axis start m, end m, radius m) of coaxial cylinders with section
    bounds (n_sec + 1,) m above the keel: `per_metre` slices per metre of hull, at least
    `minimum` per section."""
    rows = []
    for i, d in enumerate(diameters):
        n = max(minimum, int(math.ceil((bounds[i + 1] - bounds[i]) * per_metre)))
        edges = np.linspace(bounds[i], bounds[i + 1], n + 1)
        rows += [(a, b, 0.5 * d) for a, b in zip(edges[:-1], edges[1:], strict=True)]
    return np.array(rows, float)


def grid_of(draft: float, depth: float | None, points: int, margin: float) -> np.ndarray:
    """The stretched-depth grid (z'_0, spacing, n, depth or 0): from `margin` times the
    draft below the keel (no deeper than the seabed) up to the still-water level."""
    bottom = draft * (1.0 + margin)
    if depth is not None and math.isfinite(depth):
        bottom = min(bottom, depth)
    return np.array([-bottom, bottom / (points - 1), float(points),
                     0.0 if depth is None or not math.isfinite(depth) else float(depth)])


def wave_coefficients(components, grid: np.ndarray, rho: float, g: float) -> np.ndarray:
    """Complex coefficients (n_comp, N_HEAD + N_PER_POINT n) of the wave columns, such that
    column = Re sum_i q_i e^{-i (w_i t + phi_i)} at x = 0 (`synthesis.harmonic_sum`)."""
    k = components.wavenumber[:, None]
    a = components.amplitude[:, None]
    n = int(grid[2])
    z = grid[0] + grid[1] * np.arange(n)[None, :]
    depth = grid[3]
    if depth > 0:
        # cosh k(z + h) / cosh kh and k sinh k(z + h) / cosh kh, without overflow
        up, down = np.exp(k * z), np.exp(-k * (z + 2 * depth))
        den = 1.0 + np.exp(-2 * k * depth)
        prof, slope = (up + down) / den, k * (up - down) / den
    else:
        prof = np.exp(k * z)
        slope = k * prof
    ik = 1j * k  # d/dx of e^{-i(w t - k x + phi)}
    press = rho * g * a * prof
    out = np.empty((k.shape[0], N_HEAD + N_PER_POINT * n), complex)
    out[:, 0], out[:, 1], out[:, 2] = a[:, 0], (ik * a)[:, 0], (ik * ik * a)[:, 0]
    out[:, N_HEAD::N_PER_POINT] = ik * press
    out[:, N_HEAD + 1::N_PER_POINT] = rho * g * a * slope
    out[:, N_HEAD + 2::N_PER_POINT] = ik * ik * press
    out[:, N_HEAD + 3::N_PER_POINT] = ik * rho * g * a * slope
    return out


def linear_table(cols: np.ndarray, slices: np.ndarray, grid: np.ndarray, rho_g: float,
                 draft: float, kg: float) -> np.ndarray:
    """The pressure integral over the wetted hull at rest, linearised in the wave: (n_t, 3)
    N, N, N m from the wave columns (n_t, N_HEAD + N_PER_POINT n): the incident-wave
    gradient over the mean wet slices plus the waterline's rho g A eta, as `wave_delta`
    discretises them."""
    out = np.zeros((cols.shape[0], 3))
    n_g = int(grid[2])
    for s0, s1, r in slices:
        if s0 <= draft < s1:
            out[:, 1] += rho_g * np.pi * r * r * cols[:, 0]
        wet = min(max(draft - s0, 0.0), s1 - s0)
        if wet <= 0:
            continue
        vol = np.pi * r * r * wet
        zc = -draft + s0 + 0.5 * wet
        u = min(max((zc - grid[0]) / grid[1], 0.0), n_g - 1.0)
        j = min(int(u), n_g - 2)
        f = u - j
        px = (1 - f) * cols[:, N_HEAD + N_PER_POINT * j] + f * cols[:, N_HEAD + N_PER_POINT
                                                                     * (j + 1)]
        pz = (1 - f) * cols[:, N_HEAD + N_PER_POINT * j + 1] + f * cols[
            :, N_HEAD + N_PER_POINT * (j + 1) + 1]
        out[:, 0] -= vol * px
        out[:, 1] -= vol * pz
        out[:, 2] -= (zc - (-draft + kg)) * vol * px
    return out

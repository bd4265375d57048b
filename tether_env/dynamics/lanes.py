"""RK4 of floaters on an elastic massless tether in SIMD lanes: blocks of floaters held by
column, so that every operation of the right-hand side runs over the block's floaters as
vector instructions.

The physics is `kernel.rhs` for the elastic tether without Morison strips, the same
operations in the same order, rearranged into passes over the block (buoyancy sections and
radiation states each a loop of their own over the floaters); the RK4 update, the exact
actuator lags, events and energies are those of `kernel._advance_one`. Only the pitch's sine
and cosine come from `lane_sincos` (a polynomial, within 2 ulp of libm for |theta| <= 1.2
rad; libm beyond), because calls to libm would not vectorise.
"""

from __future__ import annotations

import math

from numba import njit

from tether_env.dynamics.layout import (
    HYDRO_FROZEN,
    HYDRO_HEAVE,
    P_AW,
    P_CAX,
    P_DAMP,
    P_DRAFT,
    P_FB0,
    P_GM0,
    P_HEIGHT,
    P_K,
    P_KG,
    P_L0,
    P_L1,
    P_L2,
    P_MINV,
    P_RATE,
    P_RHOG,
    P_STROKE,
    P_TAU_S,
    P_WEIGHT,
    Y_DAMPER,
    Y_RAD,
    Y_STROKE,
)

LANE_BLOCK = 32  # floaters per block: its columns of states fit the L1 cache
POLY_LIMIT = 1.2  # rad: |theta| up to which the sine and cosine are the polynomials
N_SCRATCH = 23  # per-floater scratch rows of a block (see `kernel._advance_lanes`)

# Taylor coefficients: sin to x^23, cos to x^24; the first term left out is below 1e-20 at
# |x| = 1.2, so the sums are exact to round-off there.
_SIN = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(12))
_COS = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(13))
S0, S1, S2, S3, S4, S5, S6, S7, S8, S9, S10, S11 = _SIN
C0, C1, C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, C12 = _COS


@njit(cache=True, _nrt=False, inline="always")
def lane_sincos(x):
    """(sin x, cos x) by their Taylor polynomials in Horner form; for |x| <= POLY_LIMIT."""
    u = x * x
    s = S11
    s = s * u + S10
    s = s * u + S9
    s = s * u + S8
    s = s * u + S7
    s = s * u + S6
    s = s * u + S5
    s = s * u + S4
    s = s * u + S3
    s = s * u + S2
    s = s * u + S1
    s = s * u + S0
    c = C12
    c = c * u + C11
    c = c * u + C10
    c = c * u + C9
    c = c * u + C8
    c = c * u + C7
    c = c * u + C6
    c = c * u + C5
    c = c * u + C4
    c = c * u + C3
    c = c * u + C2
    c = c * u + C1
    c = c * u + C0
    return x * s, c


@njit(cache=True, _nrt=False, error_model="numpy")
def _trig(ys, sc, w):
    """sc[0], sc[1] <- sin, cos of every column's pitch; libm where |theta| > POLY_LIMIT."""
    far = False
    for e in range(w):
        th = ys[2, e]
        sc[0, e], sc[1, e] = lane_sincos(th)
        far = far or abs(th) > POLY_LIMIT
    if far:
        for e in range(w):
            th = ys[2, e]
            if abs(th) > POLY_LIMIT:
                sc[0, e], sc[1, e] = math.sin(th), math.cos(th)


@njit(cache=True, _nrt=False, error_model="numpy")
def _excitation(tables, e0, times, dte, q, w):
    """q[0:3] <- the Catmull-Rom interpolated wave forces of every column (as
    `kernel.excitation_at`) at its time."""
    n = tables.shape[1]
    for e in range(w):
        table = tables[e0 + e]
        u = times[e] / dte
        j = int(math.floor(u))
        f = u - j
        j0 = min(max(j - 1, 0), n - 1)
        j1 = min(max(j, 0), n - 1)
        j2 = min(max(j + 1, 0), n - 1)
        j3 = min(max(j + 2, 0), n - 1)
        f2 = f * f
        f3 = f2 * f
        w0 = -0.5 * f3 + f2 - 0.5 * f
        w1 = 1.5 * f3 - 2.5 * f2 + 1.0
        w2 = -1.5 * f3 + 2.0 * f2 + 0.5 * f
        w3 = 0.5 * f3 - 0.5 * f2
        for c in range(3):
            q[c, e] = (w0 * table[j0, c] + w1 * table[j1, c] + w2 * table[j2, c]
                       + w3 * table[j3, c])


@njit(cache=True, _nrt=False, error_model="numpy")
def _buoyancy(ys, pc, sc, zb, area, inertia, mode, s, w):
    """Buoyancy (s[0], N) and its moment about the CoG (s[1], N m) of every column, as
    `kernel._buoyancy`; s[2:6] scratch."""
    if mode == HYDRO_FROZEN:
        for e in range(w):
            s[0, e] = pc[P_FB0, e] - pc[P_RHOG, e] * pc[P_AW, e] * ys[1, e]
            s[1, e] = -pc[P_FB0, e] * pc[P_GM0, e] * sc[0, e]
        return
    d, tn, vol, mom, iw = s[2], s[3], s[4], s[5], s[6]
    last = inertia[inertia.shape[0] - 1]
    for e in range(w):
        if mode == HYDRO_HEAVE:
            d[e] = min(max(pc[P_DRAFT, e] - ys[1, e], 1e-9), pc[P_HEIGHT, e])
            tn[e] = 0.0
        else:
            sec = 1.0 / sc[1, e]
            keel = -pc[P_DRAFT, e] + ys[1, e] + pc[P_KG, e] * (1.0 - sc[1, e])
            d[e] = min(max(-keel * sec, 1e-9), pc[P_HEIGHT, e])
            tn[e] = sc[0, e] * sec
        vol[e] = 0.0
        mom[e] = 0.0
        iw[e] = last
    for i in range(area.shape[0]):
        lo, hi, a, inert = zb[i], zb[i + 1], area[i], inertia[i]
        for e in range(w):
            wet = min(max(d[e] - lo, 0.0), hi - lo)
            v = wet * a
            vol[e] += v
            mom[e] += v * (lo + 0.5 * wet)
            iw[e] = inert if lo <= d[e] < hi else iw[e]
    for e in range(w):
        gz = sc[0, e] * ((mom[e] + iw[e] * (1.0 + 0.5 * tn[e] * tn[e])) / vol[e] - pc[P_KG, e])
        fb = pc[P_RHOG, e] * vol[e]
        s[0, e] = fb
        s[1, e] = -fb * gz


@njit(cache=True, _nrt=False, error_model="numpy")
def stage(ys, times, e0, tables, dte, cmd, pc, shared, hydro, dys, sc, q, s, tension, w2,
           w):
    """dys/dt of the block's w columns (kernel.rhs, elastic tether): tension (N) at the anchor
    and w2, the squared rotation rate across the keel damper (rad^2/s^2), per column.

    sc (2, W) receives sin, cos of the pitch; q (3, W), s (7, W): scratch."""
    zb, area, inertia = shared[0], shared[1], shared[2]
    a_col, a_val, br, cr = shared[5], shared[6], shared[7], shared[8]
    _trig(ys, sc, w)
    _excitation(tables, e0, times, dte, q, w)
    _buoyancy(ys, pc, sc, zb, area, inertia, hydro, s, w)
    for e in range(w):
        vx, vz, vth = ys[3, e], ys[4, e], ys[5, e]
        dys[0, e], dys[1, e], dys[2, e] = vx, vz, vth
        dys[Y_STROKE, e] = dys[Y_DAMPER, e] = 0.0  # the caller integrates the lags exactly
        q[0, e] = q[0, e] - (pc[P_DAMP, e] * vx + pc[P_DAMP + 1, e] * vz
                             + pc[P_DAMP + 2, e] * vth)
        q[1, e] = q[1, e] + s[0, e] - pc[P_WEIGHT, e] - (pc[P_DAMP + 3, e] * vx
                                                       + pc[P_DAMP + 4, e] * vz
                                                       + pc[P_DAMP + 5, e] * vth)
        q[2, e] = q[2, e] + s[1, e] - (pc[P_DAMP + 6, e] * vx + pc[P_DAMP + 7, e] * vz
                                       + pc[P_DAMP + 8, e] * vth)
    for i in range(br.shape[0]):
        r, c0, c1 = Y_RAD + i, Y_RAD + a_col[i, 0], Y_RAD + a_col[i, 1]
        b0, b1, b2, a0, a1 = br[i, 0], br[i, 1], br[i, 2], a_val[i, 0], a_val[i, 1]
        g0, g1, g2 = cr[0, i], cr[1, i], cr[2, i]
        for e in range(w):
            dys[r, e] = (b0 * ys[3, e] + b1 * ys[4, e] + b2 * ys[5, e] + a0 * ys[c0, e]
                         + a1 * ys[c1, e])
            xi = ys[r, e]
            q[0, e] -= g0 * xi
            q[1, e] -= g1 * xi
            q[2, e] -= g2 * xi
    for e in range(w):
        _tether(ys, e, cmd, e0, pc, sc, q, dys, tension, w2)


@njit(cache=True, _nrt=False, inline="always")
def _tether(ys, e, cmd, e0, pc, sc, q, dys, tension, w2):
    """Keel damper and elastic tether of column e, then its accelerations (kernel.rhs)."""
    sn, cs = sc[0, e], sc[1, e]
    s_ = ys[Y_STROKE, e]
    target = min(max(cmd[e0 + e, 0], -pc[P_STROKE, e]), pc[P_STROKE, e])
    sd = (target - s_) / pc[P_TAU_S, e]
    rate = pc[P_RATE, e]
    sd = rate if sd > rate else (-rate if sd < -rate else sd)
    c_d = max(ys[Y_DAMPER, e], 0.0)
    vth = ys[5, e]
    l1, l2 = pc[P_L1, e], pc[P_L2, e]
    px = ys[0, e] - l2 * sn
    pz = l1 + l2 + ys[1, e] - l2 * cs
    vpx = ys[3, e] - l2 * cs * vth
    vpz = ys[4, e] + l2 * sn * vth
    r2 = px * px + pz * pz
    r = math.sqrt(r2)
    inv_r = 1.0 / r
    inv_r2 = inv_r * inv_r
    th1d = (vpx * pz - px * vpz) * inv_r2
    w_rel = vth - th1d
    w2[e] = w_rel * w_rel
    fdx = c_d * w_rel * pz * inv_r2
    fdz = -c_d * w_rel * px * inv_r2
    q0 = q[0, e] + fdx
    q1 = q[1, e] + fdz
    q2 = q[2, e] + (-l2 * cs * fdx + l2 * sn * fdz - c_d * w_rel)
    stretch = r - (pc[P_L0, e] + s_)
    rd = (px * vpx + pz * vpz) * inv_r
    t = max(pc[P_K, e] * stretch + pc[P_CAX, e] * (rd - sd), 0.0) if stretch > 0.0 else 0.0
    tension[e] = t
    fx = -t * px * inv_r
    fz = -t * pz * inv_r
    q0 = q0 + fx
    q1 = q1 + fz
    q2 = q2 - l2 * cs * fx + l2 * sn * fz
    m = P_MINV
    dys[3, e] = pc[m, e] * q0 + pc[m + 1, e] * q1 + pc[m + 2, e] * q2
    dys[4, e] = pc[m + 3, e] * q0 + pc[m + 4, e] * q1 + pc[m + 5, e] * q2
    dys[5, e] = pc[m + 6, e] * q0 + pc[m + 7, e] * q1 + pc[m + 8, e] * q2


__all__ = ["LANE_BLOCK", "N_SCRATCH", "POLY_LIMIT", "lane_sincos", "stage"]

"""RK4 of floaters on an elastic massless tether in SIMD lanes: blocks of floaters held by
column, so that every operation of the right-hand side runs over the block's floaters as
vector instructions.

The physics is `kernel.rhs` for the elastic tether without Morison strips, the same
operations in the same order, rearranged into passes over the block (buoyancy sections and
radiation states each a loop of their own over the floaters); the RK4 update, the exact
actuator lags, events and energies are those of `kernel._advance_one`, so both give the same
numbers to the last bit. The pitch's sine and cosine are `pitch_sincos` in both: a
polynomial within 2 ulp of libm for |theta| <= 1.2 rad (libm beyond), because calls to libm
would not vectorise.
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
    P_TAU_S,
    P_WEIGHT,
    Y_DAMPER,
    Y_RAD,
    Y_STROKE,
)

LANE_BLOCK = 32  # floaters per block: its columns of states fit the L1 cache
POLY_LIMIT = 1.2  # rad: |theta| up to which the sine and cosine are the polynomials

# rows of a block's per-floater scratch L (N_SCRATCH, W). One array for all of them keeps
# the number of distinct arrays per loop small, which LLVM needs to vectorise the loops.
R_TIME, R_ALIVE, R_MID = 0, 1, 2  # s (the floater's clock); 1/0; s (a stage's time)
R_TENSION, R_W2 = 3, 4  # N at the anchor; (rad/s)^2 across the keel damper
R_DECAY_S, R_DECAY_C = 5, 6  # exp(-dt / 2 tau) of the ram and of the damper valve
R_HALF, R_END = 7, 9  # (stroke m, damper N m s/rad) at mid-step and at the step's end
R_SN, R_CS = 11, 12  # sine and cosine of the pitch
R_Q = 13  # 3 rows: generalised force without the tether (N, N, N m)
R_FB, R_MHS, R_D, R_TN, R_VOL, R_MOM, R_IW = range(16, 23)  # buoyancy N, its moment N m;
# draft along the axis m, tan(theta); volume m^3, its moment m^4, waterline inertia m^4
R_TARGET = 23  # m, the ram's stroke command within its stroke limit
R_TARGET_C = 24  # N m s/rad, the damper's coefficient command within [0, c_max]
R_EX = 25  # 3 rows: the wave forces (N, N, N m) at the time of the last fresh stage
N_SCRATCH = 28

# Taylor coefficients: sin to x^23, cos to x^24; the first term left out is below 1e-20 at
# |x| = 1.2, so the sums are exact to round-off there.
_SIN = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(11, -1, -1))
_COS = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(12, -1, -1))  # high first


@njit(cache=True, _nrt=False, inline="always")
def lane_sincos(x):
    """(sin x, cos x) by their Taylor polynomials in Horner form; for |x| <= POLY_LIMIT."""
    u = x * x
    s = _SIN[0]
    for a in _SIN[1:]:
        s = s * u + a
    c = _COS[0]
    for a in _COS[1:]:
        c = c * u + a
    return x * s, c


@njit(cache=True, _nrt=False, inline="always")
def pitch_sincos(th):
    """(sin, cos) of a pitch th (rad) as the whole kernel takes them: `lane_sincos` up to
    POLY_LIMIT, libm beyond."""
    if abs(th) <= POLY_LIMIT:
        return lane_sincos(th)
    return math.sin(th), math.cos(th)


@njit(cache=True, _nrt=False, error_model="numpy")
def _trig(ys, lane, w):
    """`pitch_sincos` of every column's pitch: the polynomials in one loop (vectorised),
    libm where |theta| > POLY_LIMIT in another."""
    for e in range(w):
        lane[R_SN, e], lane[R_CS, e] = lane_sincos(ys[2, e])
    for e in range(w):
        th = ys[2, e]
        if abs(th) > POLY_LIMIT:
            lane[R_SN, e], lane[R_CS, e] = math.sin(th), math.cos(th)


@njit(cache=True, _nrt=False, error_model="numpy")
def excitation(tables, e0, lane, times, dte, w):
    """Rows R_EX.. <- the Catmull-Rom interpolated wave forces of every column (as
    `kernel.excitation_at`) at its time times[e] (s; a row of lane)."""
    n = tables.shape[1]
    for e in range(w):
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
            lane[R_EX + c, e] = (w0 * tables[e0 + e, j0, c] + w1 * tables[e0 + e, j1, c]
                                + w2 * tables[e0 + e, j2, c] + w3 * tables[e0 + e, j3, c])


@njit(cache=True, _nrt=False, error_model="numpy")
def _buoyancy(ys, pc, lane, zb, area, inertia, mode, w):
    """Buoyancy (row R_FB, N) and its moment about the CoG (R_MHS, N m) of every column, as
    `kernel._buoyancy`."""
    if mode == HYDRO_FROZEN:
        for e in range(w):
            lane[R_FB, e] = pc[P_FB0, e] - pc[P_RHOG, e] * pc[P_AW, e] * ys[1, e]
            lane[R_MHS, e] = -pc[P_FB0, e] * pc[P_GM0, e] * lane[R_SN, e]
        return
    if mode == HYDRO_HEAVE:
        for e in range(w):
            lane[R_D, e] = min(max(pc[P_DRAFT, e] - ys[1, e], 1e-9), pc[P_HEIGHT, e])
            lane[R_TN, e] = 0.0
    else:
        for e in range(w):
            sec = 1.0 / lane[R_CS, e]
            keel = -pc[P_DRAFT, e] + ys[1, e] + pc[P_KG, e] * (1.0 - lane[R_CS, e])
            lane[R_D, e] = min(max(-keel * sec, 1e-9), pc[P_HEIGHT, e])
            lane[R_TN, e] = lane[R_SN, e] * sec
    last = inertia[inertia.shape[0] - 1]
    for e in range(w):
        lane[R_VOL, e] = 0.0
        lane[R_MOM, e] = 0.0
        lane[R_IW, e] = last
    for i in range(area.shape[0]):
        lo, hi, a, inert = zb[i], zb[i + 1], area[i], inertia[i]
        for e in range(w):
            d = lane[R_D, e]
            wet = min(max(d - lo, 0.0), hi - lo)
            v = wet * a
            lane[R_VOL, e] += v
            lane[R_MOM, e] += v * (lo + 0.5 * wet)
            lane[R_IW, e] = inert if lo <= d < hi else lane[R_IW, e]
    for e in range(w):
        tn = lane[R_TN, e]
        gz = lane[R_SN, e] * ((lane[R_MOM, e] + lane[R_IW, e] * (1.0 + 0.5 * tn * tn))
                              / lane[R_VOL, e] - pc[P_KG, e])
        fb = pc[P_RHOG, e] * lane[R_VOL, e]
        lane[R_FB, e] = fb
        lane[R_MHS, e] = -fb * gz


@njit(cache=True, _nrt=False, error_model="numpy")
def _hull(ys, pc, lane, dys, w):
    """Positions' rates; wave forces (rows R_EX..) plus buoyancy less weight less linear
    damping into rows R_Q.."""
    for e in range(w):
        dys[0, e], dys[1, e], dys[2, e] = ys[3, e], ys[4, e], ys[5, e]
        dys[Y_STROKE, e] = 0.0  # the caller integrates the actuator lags exactly
        dys[Y_DAMPER, e] = 0.0
    for e in range(w):
        vx, vz, vth = ys[3, e], ys[4, e], ys[5, e]
        lane[R_Q, e] = lane[R_EX, e] - (pc[P_DAMP, e] * vx + pc[P_DAMP + 1, e] * vz
                                       + pc[P_DAMP + 2, e] * vth)
        lane[R_Q + 1, e] = lane[R_EX + 1, e] + lane[R_FB, e] - pc[P_WEIGHT, e] - (
            pc[P_DAMP + 3, e] * vx + pc[P_DAMP + 4, e] * vz + pc[P_DAMP + 5, e] * vth)
        lane[R_Q + 2, e] = lane[R_EX + 2, e] + lane[R_MHS, e] - (
            pc[P_DAMP + 6, e] * vx + pc[P_DAMP + 7, e] * vz + pc[P_DAMP + 8, e] * vth)


@njit(cache=True, _nrt=False, error_model="numpy")
def _radiation(ys, lane, dys, a_col, a_val, br, cr, w):
    """Radiation states' rates and their force C_r x off rows R_Q.."""
    for i in range(br.shape[0]):
        r, c0, c1 = Y_RAD + i, Y_RAD + a_col[i, 0], Y_RAD + a_col[i, 1]
        b0, b1, b2, a0, a1 = br[i, 0], br[i, 1], br[i, 2], a_val[i, 0], a_val[i, 1]
        for e in range(w):
            dys[r, e] = (b0 * ys[3, e] + b1 * ys[4, e] + b2 * ys[5, e] + a0 * ys[c0, e]
                         + a1 * ys[c1, e])
        g0, g1, g2 = cr[0, i], cr[1, i], cr[2, i]
        for e in range(w):
            xi = ys[r, e]
            lane[R_Q, e] -= g0 * xi
            lane[R_Q + 1, e] -= g1 * xi
            lane[R_Q + 2, e] -= g2 * xi


@njit(cache=True, _nrt=False, error_model="numpy")
def _tether(ys, pc, lane, dys, w):
    """Keel damper and elastic tether of every column, then its accelerations (kernel.rhs);
    rows R_TENSION and R_W2."""
    for e in range(w):
        sn, cs = lane[R_SN, e], lane[R_CS, e]
        s_ = ys[Y_STROKE, e]
        sd = (lane[R_TARGET, e] - s_) / pc[P_TAU_S, e]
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
        lane[R_W2, e] = w_rel * w_rel
        fdx = c_d * w_rel * pz * inv_r2
        fdz = -c_d * w_rel * px * inv_r2
        q0 = lane[R_Q, e] + fdx
        q1 = lane[R_Q + 1, e] + fdz
        q2 = lane[R_Q + 2, e] + (-l2 * cs * fdx + l2 * sn * fdz - c_d * w_rel)
        stretch = r - (pc[P_L0, e] + s_)
        rd = (px * vpx + pz * vpz) * inv_r
        taut = max(pc[P_K, e] * stretch + pc[P_CAX, e] * (rd - sd), 0.0)
        t = taut if stretch > 0.0 else 0.0
        lane[R_TENSION, e] = t
        fx = -t * px * inv_r
        fz = -t * pz * inv_r
        lane[R_Q, e] = q0 + fx
        lane[R_Q + 1, e] = q1 + fz
        lane[R_Q + 2, e] = q2 - l2 * cs * fx + l2 * sn * fz
    m = P_MINV
    for e in range(w):
        q0, q1, q2 = lane[R_Q, e], lane[R_Q + 1, e], lane[R_Q + 2, e]
        dys[3, e] = pc[m, e] * q0 + pc[m + 1, e] * q1 + pc[m + 2, e] * q2
        dys[4, e] = pc[m + 3, e] * q0 + pc[m + 4, e] * q1 + pc[m + 5, e] * q2
        dys[5, e] = pc[m + 6, e] * q0 + pc[m + 7, e] * q1 + pc[m + 8, e] * q2


@njit(cache=True, _nrt=False, error_model="numpy")
def stage(ys, pc, shared, hydro, dys, lane, w):
    """dys/dt of the block's w columns (kernel.rhs, elastic tether, no hull strips) with the
    wave forces already in rows R_EX.. (`excitation` at the stage's times, or those of an
    earlier stage at the same times: RK4's second and third stages, a step's first stage
    and the last one of the step before); the anchor tension (N) into lane[R_TENSION] and
    the squared rotation rate across the keel damper (rad^2/s^2) into lane[R_W2].

    ys, dys (ny, W) by column; pc (N_PARAM, W) the parameter rows; lane (N_SCRATCH, W) with
    the stroke command in R_TARGET. Its arguments are never literal constants, so that
    numba compiles it once."""
    _trig(ys, lane, w)
    _buoyancy(ys, pc, lane, shared[0], shared[1], shared[2], hydro, w)
    _hull(ys, pc, lane, dys, w)
    _radiation(ys, lane, dys, shared[5], shared[6], shared[7], shared[8], w)
    _tether(ys, pc, lane, dys, w)


__all__ = ["LANE_BLOCK", "N_SCRATCH", "POLY_LIMIT", "excitation", "lane_sincos", "pitch_sincos",
           "stage"]

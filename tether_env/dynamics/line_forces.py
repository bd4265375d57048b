"""Forces of the lumped-mass line, vectorised over a block of floaters.

A block holds one floater per column (a SIMD lane): states ys (ny, W), the free nodes in
rows base: as (x, z, vx, vz) from the anchor up; per-floater inputs, outputs and line
parameters in the lane scratch (rows layout.LN_*). The lanes are the innermost loops, and
every loop body is branch-free, so LLVM turns them into vector instructions. Used by the
kernel for the coupled floater and by `dynamics.line` for the line under imposed motion.
"""

from __future__ import annotations

import math

from numba import njit

from tether_env.dynamics.layout import (
    LN_AVX,
    LN_AVZ,
    LN_AX,
    LN_AZ,
    LN_C,
    LN_DRAG,
    LN_FDX,
    LN_FDZ,
    LN_FX,
    LN_FZ,
    LN_IM,
    LN_IMN,
    LN_K,
    LN_KVX,
    LN_KVZ,
    LN_KX,
    LN_KZ,
    LN_L0,
    LN_TA,
    LN_U,
    LN_W,
    P_CURRENT,
    P_EA,
    P_NODE_DRAG,
    P_NODE_M,
    P_NODE_MA,
    P_NODE_W,
    P_SEG_C,
    P_SEG_L0,
)


@njit(cache=True, _nrt=False, error_model="numpy", inline="always")
def _segment(x0, z0, vx0, vz0, x1, z1, vx1, vz1, l0, k_seg, c_seg):
    """Tension (N) and unit vector (lower -> upper end) of one line segment of unstretched
    length l0 (m), axial stiffness k_seg (N/m) and damping c_seg (N s/m) on its rate of
    elongation; no compression. Branch-free, so that a loop over floaters vectorises."""
    dx, dz = x1 - x0, z1 - z0
    length = math.sqrt(dx * dx + dz * dz)
    inv = 1.0 / length
    ux, uz = dx * inv, dz * inv
    stretch = length - l0
    rate = ux * (vx1 - vx0) + uz * (vz1 - vz0)
    tension = max(k_seg * stretch + c_seg * rate, 0.0)
    return (tension if stretch > 0.0 else 0.0), ux, uz


@njit(cache=True, _nrt=False, error_model="numpy", inline="always")
def _node(ys, seg, lane, i, k, e, fdx, fdz):
    """(dx, dz, dvx, dvz) of free node i (state rows k..k+3) of lane e, between segments i
    and i + 1, with an extra force (fdx, fdz) N on it."""
    t_lo, ux_lo, uz_lo = seg[0, i, e], seg[1, i, e], seg[2, i, e]
    t_hi, ux, uz = seg[0, i + 1, e], seg[1, i + 1, e], seg[2, i + 1, e]
    vx0, vz0 = ys[k + 2, e], ys[k + 3, e]
    fx = t_hi * ux - t_lo * ux_lo + fdx
    fz = t_hi * uz - t_lo * uz_lo - lane[LN_W, e] + fdz
    # the line's direction at the node, q = (qx, qz) / |q| (|q| is never formed)
    qx, qz = ux + ux_lo, uz + uz_lo
    inv_q2 = 1.0 / (qx * qx + qz * qz)
    rx = vx0 - lane[LN_U, e]  # the node's velocity relative to the current
    vt = (rx * qx + vz0 * qz) * inv_q2
    vnx, vnz = rx - vt * qx, vz0 - vt * qz
    drag = lane[LN_DRAG, e] * math.sqrt(vnx * vnx + vnz * vnz)
    fx -= drag * vnx
    fz -= drag * vnz
    # M = m I + ma (I - q q^T)  ->  M^-1 f = (f - (f.q) q)/(m + ma) + (f.q) q / m
    ft = (fx * qx + fz * qz) * inv_q2
    return (vx0, vz0, (fx - ft * qx) * lane[LN_IMN, e] + ft * qx * lane[LN_IM, e],
            (fz - ft * qz) * lane[LN_IMN, e] + ft * qz * lane[LN_IM, e])


@njit(cache=True, _nrt=False, error_model="numpy")
def line_block(ys, base, n_free, lane, seg, dys):
    """Lumped-mass lines of a block of floaters, one per column (SIMD lanes), from the
    anchor to the keel pin.

    ys (ny, W): states, the free nodes in rows base: as (x, z, vx, vz) from the anchor up;
    their derivatives go to dys. lane (N_LANE, W): anchor and keel pin positions (m) and
    velocities (m/s), the force on the last free node (N) and the line parameters (rows
    LN_*, layout); receives the line's force on the pin (N) and the anchor tension (N).
    seg (3, n_free + 1, W): scratch for the segments' tensions and directions. Node mass is
    isotropic plus added mass normal to the line (the mean of the adjacent segments'
    directions); normal Morison drag on the velocity relative to a uniform current
    (lane[LN_U], m/s along +x; no tangential drag); weight less buoyancy. The lanes are
    the innermost loops, which LLVM turns into vector instructions.
    """
    w = ys.shape[1]
    # segment j joins node j - 1 (the anchor for j = 0) to node j (the pin for j = n_free);
    # the ends get loops of their own, so that no inner loop branches
    if n_free == 0:
        for e in range(w):
            seg[0, 0, e], seg[1, 0, e], seg[2, 0, e] = _segment(
                lane[LN_AX, e], lane[LN_AZ, e], lane[LN_AVX, e], lane[LN_AVZ, e],
                lane[LN_KX, e], lane[LN_KZ, e], lane[LN_KVX, e], lane[LN_KVZ, e],
                lane[LN_L0, e], lane[LN_K, e], lane[LN_C, e])
    else:
        for e in range(w):
            seg[0, 0, e], seg[1, 0, e], seg[2, 0, e] = _segment(
                lane[LN_AX, e], lane[LN_AZ, e], lane[LN_AVX, e], lane[LN_AVZ, e],
                ys[base, e], ys[base + 1, e], ys[base + 2, e], ys[base + 3, e],
                lane[LN_L0, e], lane[LN_K, e], lane[LN_C, e])
        for j in range(1, n_free):
            lo, hi = base + 4 * (j - 1), base + 4 * j
            for e in range(w):
                seg[0, j, e], seg[1, j, e], seg[2, j, e] = _segment(
                    ys[lo, e], ys[lo + 1, e], ys[lo + 2, e], ys[lo + 3, e],
                    ys[hi, e], ys[hi + 1, e], ys[hi + 2, e], ys[hi + 3, e],
                    lane[LN_L0, e], lane[LN_K, e], lane[LN_C, e])
        lo = base + 4 * (n_free - 1)
        for e in range(w):
            seg[0, n_free, e], seg[1, n_free, e], seg[2, n_free, e] = _segment(
                ys[lo, e], ys[lo + 1, e], ys[lo + 2, e], ys[lo + 3, e],
                lane[LN_KX, e], lane[LN_KZ, e], lane[LN_KVX, e], lane[LN_KVZ, e],
                lane[LN_L0, e], lane[LN_K, e], lane[LN_C, e])
    for i in range(n_free - 1):
        k = base + 4 * i
        for e in range(w):
            dys[k, e], dys[k + 1, e], dys[k + 2, e], dys[k + 3, e] = _node(
                ys, seg, lane, i, k, e, 0.0, 0.0)
    if n_free > 0:
        k = base + 4 * (n_free - 1)
        for e in range(w):
            dys[k, e], dys[k + 1, e], dys[k + 2, e], dys[k + 3, e] = _node(
                ys, seg, lane, n_free - 1, k, e, lane[LN_FDX, e], lane[LN_FDZ, e])
    for e in range(w):
        lane[LN_FX, e] = -seg[0, n_free, e] * seg[1, n_free, e]
        lane[LN_FZ, e] = -seg[0, n_free, e] * seg[2, n_free, e]
        lane[LN_TA, e] = seg[0, 0, e]


@njit(cache=True, _nrt=False)
def line_parameters(p, lane, e):
    """Copy the line parameters of parameter row p into column e of the lane scratch."""
    lane[LN_L0, e] = p[P_SEG_L0]
    lane[LN_K, e] = p[P_EA] / p[P_SEG_L0]
    lane[LN_C, e] = p[P_SEG_C]
    lane[LN_W, e] = p[P_NODE_W]
    lane[LN_DRAG, e] = p[P_NODE_DRAG]
    lane[LN_U, e] = p[P_CURRENT]
    lane[LN_IM, e] = 1.0 / p[P_NODE_M]
    lane[LN_IMN, e] = 1.0 / (p[P_NODE_M] + p[P_NODE_MA])

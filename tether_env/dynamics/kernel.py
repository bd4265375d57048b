"""The batched physics kernel: right-hand side and fixed-step integration of the
floater-tether system.

numba-compiled (`cache=True`), looping over floaters in parallel. Everything a floater needs
is in its parameter row P (see `layout`), its state row Y and its excitation table; the
hull sections and the radiation state space are shared by the batch. The tether and the
floater are integrated together in one state vector (strong coupling): the rigid tether
through a Lagrange multiplier solved at every stage, the elastic one as a force of the
current state, the lumped line (`line_forces`) with its nodes in the state. Massless
tethers: RK4, the elastic one without hull strips on blocks of floaters held by column
(`lanes`: every pass of the right-hand side vectorises over the block, with the same
numbers as one floater at a time), the others one floater at a time; lumped lines:
midpoint RK2 on blocks of floaters held by column, so that lines, radiation memory and
updates vectorise. Generalised coordinates
are the CoG surge X, heave Z (from rest) and pitch theta; the anchor pin is the origin, the
keel pin at rest is at height L1.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from tether_env.dynamics.lanes import (
    LANE_BLOCK,
    N_SCRATCH,
    R_ALIVE,
    R_CS,
    R_DECAY_C,
    R_DECAY_S,
    R_END,
    R_HALF,
    R_MID,
    R_SN,
    R_TARGET,
    R_TARGET_C,
    R_TENSION,
    R_TIME,
    R_W2,
    excitation,
    pitch_sincos,
    stage,
)
from tether_env.dynamics.layout import (
    C_ANGLE,
    C_HEAVE,
    C_PITCH,
    C_SURGE,
    C_TENSION,
    E_CLOCK,
    E_DAMPER_ENERGY,
    E_FIRST_SLACK,
    E_NONFINITE,
    E_RAM_WORK,
    E_SINCE_SLACK,
    E_SLACK_EVENTS,
    E_SLACK_TIME,
    E_SNAP_MAX,
    E_TMAX,
    E_TMIN,
    E_WAS_SLACK,
    HYDRO_FROZEN,
    HYDRO_HEAVE,
    HYDRO_NONLINEAR,
    LN_AVX,
    LN_AVZ,
    LN_AX,
    LN_AZ,
    LN_CD,
    LN_CS,
    LN_FDX,
    LN_FDZ,
    LN_FX,
    LN_FZ,
    LN_KVX,
    LN_KVZ,
    LN_KX,
    LN_KZ,
    LN_Q0,
    LN_Q1,
    LN_Q2,
    LN_SN,
    LN_TA,
    LN_WREL,
    LUMPED_BLOCK,
    N_EVENTS,
    N_LANE,
    N_PARAM,
    P_AW,
    P_BAUM,
    P_CAX,
    P_CMAX,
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
    P_TAU_C,
    P_TAU_S,
    P_TEQ,
    P_WEIGHT,
    TETHER_ELASTIC,
    TETHER_LUMPED,
    TETHER_RIGID,
    Y_DAMPER,
    Y_RAD,
    Y_STROKE,
)
from tether_env.dynamics.line_forces import line_block, line_parameters
from tether_env.dynamics.wetted import wave_delta

LANE_MIN = 4  # floaters from which a serial call uses the lanes (below, their loops' set-up
# costs more than they save; both paths give the same numbers)
SNAP_WINDOW = 1.0  # s after a slack period in which a tension peak counts as a snap load
MAX_PITCH = 1.2  # rad: beyond this the floater has capsized or the model has exploded


@njit(cache=True, _nrt=False)
def excitation_at(table, dte, t):
    """Catmull-Rom interpolation of the (n_t, 3) force table sampled every `dte` s at t (s);
    returns (F_x N, F_z N, M_y N m)."""
    n = table.shape[0]
    u = t / dte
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
    return (w0 * table[j0, 0] + w1 * table[j1, 0] + w2 * table[j2, 0] + w3 * table[j3, 0],
            w0 * table[j0, 1] + w1 * table[j1, 1] + w2 * table[j2, 1] + w3 * table[j3, 1],
            w0 * table[j0, 2] + w1 * table[j1, 2] + w2 * table[j2, 2] + w3 * table[j3, 2])


@njit(cache=True)
def hydrostatics(z, th, p, zb, area, inertia, mode):
    """Buoyancy (N, up) and its moment about the CoG (N m) of the heaved, pitched hull.

    mode (layout.HYDRO_*): pitched: wall-sided at the waterline, V from the draft along the
    axis and GZ = sin(th) (KB + BM (1 + tan^2(th)/2) - KG); heave: V and GM from the
    draft less the heave alone, GZ = GM sin(th) (the paper's model); frozen (the "nc"
    ablation: restoring at its still-water values, no heave-pitch coupling):
    F_B0 - rho g A_w z and -F_B0 GM0 sin(th).
    """
    return _buoyancy(z, math.sin(th), math.cos(th), p, zb, area, inertia, mode)


@njit(cache=True, _nrt=False)
def _buoyancy(z, sn, cs, p, zb, area, inertia, mode):
    """`hydrostatics` from the sine and cosine of the pitch (shared with the tether)."""
    if mode == HYDRO_FROZEN:
        return p[P_FB0] - p[P_RHOG] * p[P_AW] * z, -p[P_FB0] * p[P_GM0] * sn
    if mode == HYDRO_HEAVE:
        d = min(max(p[P_DRAFT] - z, 1e-9), p[P_HEIGHT])
        tn = 0.0
    else:
        sec = 1.0 / cs
        keel = -p[P_DRAFT] + z + p[P_KG] * (1.0 - cs)
        d = min(max(-keel * sec, 1e-9), p[P_HEIGHT])
        tn = sn * sec
    vol = 0.0
    mom = 0.0
    iw = inertia[inertia.shape[0] - 1]
    for i in range(area.shape[0]):
        wet = min(max(d - zb[i], 0.0), zb[i + 1] - zb[i])
        v = wet * area[i]
        vol += v
        mom += v * (zb[i] + 0.5 * wet)
        if zb[i] <= d < zb[i + 1]:
            iw = inertia[i]
    gz = sn * ((mom + iw * (1.0 + 0.5 * tn * tn)) / vol - p[P_KG])
    fb = p[P_RHOG] * vol
    return fb, -fb * gz


@njit(cache=True, _nrt=False)
def hull_drag(x, z, th, vx, vz, vth, t, kin, dte, strip_z, strip_k, l2):
    """Morison drag of the hull strips normal to the axis, relative to the water.

    strip_z (m above the keel), strip_k = 1/2 rho C_D D h (kg/m) per strip; kin (n_t, 2 n)
    holds the water velocity (u, w) at each strip's mean depth every dte s. Returns the
    generalised force (F_x N, F_z N, M_y N m) about the CoG.
    """
    n = strip_z.shape[0]
    if n == 0:
        return 0.0, 0.0, 0.0
    sn, cs = math.sin(th), math.cos(th)
    nt = kin.shape[0]
    u = t / dte
    j = min(max(int(math.floor(u)), 0), nt - 2)
    f = min(max(u - j, 0.0), 1.0)
    fx = fz = m = 0.0
    for i in range(n):
        arm = strip_z[i] - l2
        uw = (1.0 - f) * kin[j, 2 * i] + f * kin[j + 1, 2 * i]
        ww = (1.0 - f) * kin[j, 2 * i + 1] + f * kin[j + 1, 2 * i + 1]
        vn = (vx + arm * cs * vth - uw) * cs - (vz - arm * sn * vth - ww) * sn
        fn = -strip_k[i] * abs(vn) * vn
        fx += fn * cs
        fz -= fn * sn
        m += arm * fn
    return fx, fz, m


@njit(cache=True, _nrt=False)
def _stroke_target(cmd_s, p):
    """The ram's stroke command (m) within its stroke limit."""
    return min(max(cmd_s, -p[P_STROKE]), p[P_STROKE])


@njit(cache=True, _nrt=False)
def _damper_target(cmd_c, p):
    """The damper's coefficient command (N m s/rad) within [0, c_max]."""
    return min(max(cmd_c, 0.0), p[P_CMAX])


@njit(cache=True, _nrt=False)
def _stroke_rate(s, target, p):
    """(stroke rate m/s, stroke acceleration m/s^2) of the rate-limited ram lag at s."""
    sd = (target - s) / p[P_TAU_S]
    if abs(sd) > p[P_RATE]:
        return math.copysign(p[P_RATE], sd), 0.0
    return sd, -sd / p[P_TAU_S]


@njit(cache=True, _nrt=False)
def _actuators(y, cmd_s, cmd_c, p, dy):
    """Ram stroke (first-order lag, rate and stroke limited) and damper valve lag.

    Returns (stroke rate m/s, stroke acceleration m/s^2) for the rigid constraint.
    """
    sd, sdd = _stroke_rate(y[Y_STROKE], _stroke_target(cmd_s, p), p)
    dy[Y_STROKE] = sd
    dy[Y_DAMPER] = (_damper_target(cmd_c, p) - y[Y_DAMPER]) / p[P_TAU_C]
    return sd, sdd


@njit(cache=True, _nrt=False, inline="always")
def _floater_forces(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, hydro, radiate, dy):
    """The floater without its tether: dy of the positions and actuators; returns the
    generalised force (N, N, N m) of waves, drag, buoyancy less weight, linear damping and,
    if `radiate` (else see `_radiation`), radiation memory with its states' dy; the pitch's
    (sin, cos), the ram's stroke rate (m/s) and acceleration (m/s^2) and the damper
    coefficient (N m s/rad)."""
    zb, area, inertia, strip_z, strip_k = shared[0], shared[1], shared[2], shared[3], shared[4]
    x, z, th = y[0], y[1], y[2]
    vx, vz, vth = y[3], y[4], y[5]
    dy[0], dy[1], dy[2] = vx, vz, vth
    sd, sdd = _actuators(y, cmd_s, cmd_c, p, dy)
    c_d = max(y[Y_DAMPER], 0.0)
    e0, e1, e2 = excitation_at(table, dte, t)
    d0, d1, d2 = hull_drag(x, z, th, vx, vz, vth, t, kin, dte, strip_z, strip_k, p[P_L2])
    sn, cs = pitch_sincos(th)
    if hydro == HYDRO_NONLINEAR:
        n0, n1, n2 = wave_delta(x, z, sn, cs, t, kin, dte, 2 * strip_z.shape[0], p[P_RHOG],
                                p[P_KG], p[P_DRAFT], shared[9], shared[10])
        e0, e1, e2 = e0 + n0, e1 + n1, e2 + n2
    fb, mhs = _buoyancy(z, sn, cs, p, zb, area, inertia, hydro)
    q0 = e0 + d0 - (p[P_DAMP] * vx + p[P_DAMP + 1] * vz + p[P_DAMP + 2] * vth)
    q1 = e1 + d1 + fb - p[P_WEIGHT] - (p[P_DAMP + 3] * vx + p[P_DAMP + 4] * vz
                                         + p[P_DAMP + 5] * vth)
    q2 = e2 + d2 + mhs - (p[P_DAMP + 6] * vx + p[P_DAMP + 7] * vz + p[P_DAMP + 8] * vth)
    if radiate:
        a_col, a_val, br, cr = shared[5], shared[6], shared[7], shared[8]
        for i in range(br.shape[0]):
            dy[Y_RAD + i] = _radiation_rate(br[i, 0], br[i, 1], br[i, 2], a_val[i, 0],
                                            a_val[i, 1], vx, vz, vth,
                                            y[Y_RAD + a_col[i, 0]], y[Y_RAD + a_col[i, 1]])
            xi = y[Y_RAD + i]
            q0 -= cr[0, i] * xi
            q1 -= cr[1, i] * xi
            q2 -= cr[2, i] * xi
    return q0, q1, q2, sn, cs, sd, sdd, c_d


@njit(cache=True, _nrt=False, inline="always")
def _radiation_rate(b0, b1, b2, a0, a1, vx, vz, vth, x_a, x_b):
    """dx_i/dt of a radiation state: row (b0, b1, b2) of B_r on the body velocities plus
    the <= 2 entries (a0, a1) of row i of the block-diagonal A_r on their states x_a, x_b
    (`model._row_pairs`)."""
    return b0 * vx + b1 * vz + b2 * vth + a0 * x_a + a1 * x_b


@njit(cache=True, _nrt=False, error_model="numpy")
def _radiation(ys, dys, shared, q):
    """Radiation memory of floaters held by column (ys, dys (ny, W)): the derivatives of
    its states x (rows Y_RAD..), and its force C_r x taken off the generalised forces
    q (3, W); vectorised over the floaters."""
    a_col, a_val, br, cr = shared[5], shared[6], shared[7], shared[8]
    w = ys.shape[1]
    for i in range(br.shape[0]):
        r, c0, c1 = Y_RAD + i, Y_RAD + a_col[i, 0], Y_RAD + a_col[i, 1]
        b0, b1, b2, a0, a1 = br[i, 0], br[i, 1], br[i, 2], a_val[i, 0], a_val[i, 1]
        g0, g1, g2 = cr[0, i], cr[1, i], cr[2, i]
        for e in range(w):
            dys[r, e] = _radiation_rate(b0, b1, b2, a0, a1, ys[3, e], ys[4, e], ys[5, e],
                                        ys[c0, e], ys[c1, e])
            xi = ys[r, e]
            q[0, e] -= g0 * xi
            q[1, e] -= g1 * xi
            q[2, e] -= g2 * xi


@njit(cache=True, _nrt=False, inline="always")
def _accelerate(p, q0, q1, q2, dy):
    """dy[3:6] = M^-1 q of the floater."""
    m = P_MINV
    dy[3] = p[m] * q0 + p[m + 1] * q1 + p[m + 2] * q2
    dy[4] = p[m + 3] * q0 + p[m + 4] * q1 + p[m + 5] * q2
    dy[5] = p[m + 6] * q0 + p[m + 7] * q1 + p[m + 8] * q2


@njit(cache=True, _nrt=False, inline="always")
def _pin(y, p, sn, cs):
    """Keel pin position (m, anchor at the origin) and velocity (m/s)."""
    l2 = p[P_L2]
    return (y[0] - l2 * sn, p[P_L1] + l2 + y[1] - l2 * cs,
            y[3] - l2 * cs * y[5], y[4] + l2 * sn * y[5])


@njit(cache=True, _nrt=False)
def _lumped_floater(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, hydro, dy, lane, e,
                    base, n_free, angle):
    """The floater side of a lumped line, before the line: its forces into column e of the
    lane scratch, the anchor (raised by the ram's stroke), the keel pin, and the keel
    damper on the rotation relative to the last segment, whose reaction loads the last
    free node. Returns the tether angle (rad) if `angle`, else 0."""
    q0, q1, q2, sn, cs, sd, sdd, c_d = _floater_forces(y, t, table, kin, dte, cmd_s, cmd_c,
                                                       p, shared, hydro, False, dy)
    px, pz, vpx, vpz = _pin(y, p, sn, cs)
    s = y[Y_STROKE]
    if n_free > 0:
        k = base + 4 * (n_free - 1)
        dx, dz = px - y[k], pz - y[k + 1]
        dvx, dvz = vpx - y[k + 2], vpz - y[k + 3]
    else:
        dx, dz, dvx, dvz = px, pz - s, vpx, vpz - sd
    d2 = dx * dx + dz * dz
    w_rel = y[5] - (dvx * dz - dx * dvz) / d2
    lane[LN_AX, e], lane[LN_AZ, e], lane[LN_AVX, e], lane[LN_AVZ, e] = 0.0, s, 0.0, sd
    lane[LN_KX, e], lane[LN_KZ, e], lane[LN_KVX, e], lane[LN_KVZ, e] = px, pz, vpx, vpz
    lane[LN_FDX, e] = -c_d * w_rel * dz / d2
    lane[LN_FDZ, e] = c_d * w_rel * dx / d2
    lane[LN_Q0, e], lane[LN_Q1, e], lane[LN_Q2, e] = q0, q1, q2
    lane[LN_SN, e], lane[LN_CS, e], lane[LN_CD, e], lane[LN_WREL, e] = sn, cs, c_d, w_rel
    return math.atan2(px, pz) if angle else 0.0


@njit(cache=True, _nrt=False)
def _lumped_finish(p, lane, e, dy):
    """The floater side of a lumped line, after it: pin force and damper into M^-1 q.
    Returns the anchor tension (N)."""
    fx = lane[LN_FX, e] - lane[LN_FDX, e]
    fz = lane[LN_FZ, e] - lane[LN_FDZ, e]
    l2 = p[P_L2]
    q2 = (lane[LN_Q2, e] - l2 * lane[LN_CS, e] * fx + l2 * lane[LN_SN, e] * fz
          - lane[LN_CD, e] * lane[LN_WREL, e])
    _accelerate(p, lane[LN_Q0, e] + fx, lane[LN_Q1, e] + fz, q2, dy)
    return lane[LN_TA, e]


@njit(cache=True, _nrt=False)
def _rhs_lumped(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, hydro, dy, aux, work):
    """`rhs` of one floater with a lumped line: a block of one (work holds its lane and
    segment scratch)."""
    ny = y.shape[0]
    base = Y_RAD + shared[7].shape[0]
    n_free = (ny - base) // 4
    lane = work[:N_LANE].reshape((N_LANE, 1))
    seg = work[N_LANE:N_LANE + 3 * (n_free + 1)].reshape((3, n_free + 1, 1))
    line_parameters(p, lane, 0)
    angle = _lumped_floater(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, hydro, dy,
                            lane, 0, base, n_free, aux.shape[0] > 1)
    ys, dys = y.reshape((ny, 1)), dy.reshape((ny, 1))
    _radiation(ys, dys, shared, lane[LN_Q0:LN_Q0 + 3])
    line_block(ys, base, n_free, lane, seg, dys)
    aux[0] = _lumped_finish(p, lane, 0, dy)
    if aux.shape[0] > 1:
        aux[1] = angle
    if aux.shape[0] > 2:
        aux[2] = lane[LN_WREL, 0] * lane[LN_WREL, 0]


@njit(cache=True, _nrt=False)
def rhs(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, flags, dy, aux, work):
    """dy/dt of one floater; aux <- (tension at the anchor N, tether angle rad, squared
    rotation rate across the keel damper rad^2/s^2). A length-1 aux takes the tension only
    (the RK4 stages that need no angle skip its atan2), a length-3 one all three.

    shared = (section bounds, areas, inertias, strip heights, strip drag constants, A_r
    columns, A_r values, B_r, C_r, wetted-hull slices, stretched-depth grid: `wetted`) of
    the design; flags = (tether model, hydrostatics
    mode, linear mooring). work: scratch of `rhs_work_size(ny)` floats for the
    lumped line (the massless tethers take an empty one).
    """
    if flags[0] == TETHER_LUMPED and not flags[2]:
        _rhs_lumped(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, flags[1], dy, aux, work)
        return
    _rhs_massless(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, flags, dy, aux)


@njit(cache=True, _nrt=False)
def _rhs_massless(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, flags, dy, aux):
    """`rhs` of the massless tethers (rigid, elastic) and of the linearised mooring: the
    one-floater RK4's right-hand side, compiled without the lumped line's."""
    tether, hydro, linear_mooring = flags
    ny = y.shape[0]
    q0, q1, q2, sn, cs, sd, sdd, c_d = _floater_forces(y, t, table, kin, dte, cmd_s, cmd_c,
                                                       p, shared, hydro, True, dy)
    s = y[Y_STROKE]
    x, z, th = y[0], y[1], y[2]
    vx, vz, vth = y[3], y[4], y[5]
    l1, l2 = p[P_L1], p[P_L2]
    if linear_mooring:
        # Section 3 linearisation: constant tension, small angles, heave on a linear spring.
        th1 = (x - l2 * th) / l1
        th1d = (vx - l2 * vth) / l1
        t0 = p[P_TEQ]
        tension = max(t0 + p[P_K] * (z - s) + p[P_CAX] * (vz - sd), 0.0)
        w_rel = vth - th1d
        q0 += -t0 * th1 + c_d * w_rel / l1
        q1 -= tension
        q2 += t0 * l2 * (th1 - th) - c_d * w_rel * (1.0 + l2 / l1)
        _accelerate(p, q0, q1, q2, dy)
        for i in range(Y_RAD + shared[7].shape[0], ny):
            dy[i] = 0.0  # a lumped line's nodes stay where they are
        aux[0] = tension
        if aux.shape[0] > 1:
            aux[1] = th1
        if aux.shape[0] > 2:
            aux[2] = w_rel * w_rel
        return

    px, pz, vpx, vpz = _pin(y, p, sn, cs)
    r2 = px * px + pz * pz
    r = math.sqrt(r2)
    inv_r = 1.0 / r
    inv_r2 = inv_r * inv_r
    if aux.shape[0] > 1:
        aux[1] = math.atan2(px, pz)
    th1d = (vpx * pz - px * vpz) * inv_r2
    # keel-hinge rotary damper: moment on the floater, reaction through the massless tether
    w_rel = vth - th1d
    if aux.shape[0] > 2:
        aux[2] = w_rel * w_rel
    fdx = c_d * w_rel * pz * inv_r2
    fdz = -c_d * w_rel * px * inv_r2
    q0 += fdx
    q1 += fdz
    q2 += -l2 * cs * fdx + l2 * sn * fdz - c_d * w_rel

    if tether == TETHER_RIGID:
        m0, m1, m2, m3, m4, m5, m6, m7, m8 = (p[P_MINV], p[P_MINV + 1], p[P_MINV + 2],
                                              p[P_MINV + 3], p[P_MINV + 4], p[P_MINV + 5],
                                              p[P_MINV + 6], p[P_MINV + 7], p[P_MINV + 8])
        length = l1 + s
        gth = -l2 * cs * px + l2 * sn * pz
        g = 0.5 * (r2 - length * length)
        gd = px * vpx + pz * vpz - length * sd
        hx, hz = l2 * sn * vth * vth, l2 * cs * vth * vth
        alpha = p[P_BAUM]
        target = (-(vpx * vpx + vpz * vpz + px * hx + pz * hz - sd * sd - length * sdd)
                  - 2.0 * alpha * gd - alpha * alpha * g)
        a0 = m0 * q0 + m1 * q1 + m2 * q2
        a1 = m3 * q0 + m4 * q1 + m5 * q2
        a2 = m6 * q0 + m7 * q1 + m8 * q2
        g0 = m0 * px + m1 * pz + m2 * gth
        g1 = m3 * px + m4 * pz + m5 * gth
        g2 = m6 * px + m7 * pz + m8 * gth
        lam = (target - (px * a0 + pz * a1 + gth * a2)) / (px * g0 + pz * g1 + gth * g2)
        dy[3] = a0 + lam * g0
        dy[4] = a1 + lam * g1
        dy[5] = a2 + lam * g2
        aux[0] = -lam * r
        return

    stretch = r - (p[P_L0] + s)
    tension = 0.0
    if stretch > 0.0:
        rd = (px * vpx + pz * vpz) * inv_r
        tension = max(p[P_K] * stretch + p[P_CAX] * (rd - sd), 0.0)
    fx = -tension * px * inv_r
    fz = -tension * pz * inv_r
    _accelerate(p, q0 + fx, q1 + fz, q2 - l2 * cs * fx + l2 * sn * fz, dy)
    aux[0] = tension


@njit(cache=True)
def rhs_work_size(ny):
    """Floats of `rhs`'s `work` scratch that suffice for a state of ny entries."""
    return N_LANE + 3 * (ny // 4 + 1)


@njit(cache=True, _nrt=False)
def _update_events(ev, tension, dt, rigid):
    """Slack periods, snap loads, tension extremes of one floater after one step."""
    ev[E_TMIN] = min(ev[E_TMIN], tension)
    ev[E_TMAX] = max(ev[E_TMAX], tension)
    slack = tension < 0.0 if rigid else tension <= 0.0
    if slack:
        if ev[E_FIRST_SLACK] < 0.0:
            ev[E_FIRST_SLACK] = ev[E_CLOCK]
        ev[E_SLACK_TIME] += dt
        if ev[E_WAS_SLACK] == 0.0:
            ev[E_SLACK_EVENTS] += 1.0
        ev[E_WAS_SLACK] = 1.0
        ev[E_SINCE_SLACK] = 0.0
    else:
        if ev[E_WAS_SLACK] > 0.0:
            ev[E_WAS_SLACK] = 0.0
        if ev[E_SLACK_EVENTS] > 0.0 and ev[E_SINCE_SLACK] < SNAP_WINDOW:
            ev[E_SNAP_MAX] = max(ev[E_SNAP_MAX], tension)
        ev[E_SINCE_SLACK] += dt
    ev[E_CLOCK] += dt


@njit(cache=True, _nrt=False)
def _add_energy(ev, p, cmd_c, c0, c1, w2, tension, ds, dt):
    """Actuator energies of one step of dt s: the damper dissipates c w^2 dt with c its
    exact mean over the step (its valve lag from c0 to c1, N m s/rad) and w^2 the squared
    relative rotation rate at the step's start; the ram does max(0, -T ds) on the line
    (ds its exact stroke change, m; pulling in against the tension T, N, is positive)."""
    c_mean = _damper_target(cmd_c, p) + (c0 - c1) * p[P_TAU_C] / dt
    ev[E_DAMPER_ENERGY] += max(c_mean, 0.0) * w2 * dt
    ev[E_RAM_WORK] += max(-tension * ds, 0.0)


@njit(cache=True, _nrt=False)
def _lag(s0, target, tau, rate, t, decay):
    """Exact value at time t (s) of the lag s' = clip((target - s) / tau, -rate, rate) that
    starts at s0 with a constant target: on the rate limit first, then exponential.
    decay = exp(-t / tau), precomputed by the caller."""
    e = target - s0
    if abs(e) > rate * tau:
        sign = 1.0 if e >= 0.0 else -1.0
        ramp = (abs(e) - rate * tau) / rate  # s on the rate limit
        if t <= ramp:
            return s0 + sign * rate * t
        return target - sign * rate * tau * math.exp(-(t - ramp) / tau)
    return target - e * decay


@njit(cache=True, _nrt=False)
def _actuators_at(y, cmd_s, cmd_c, p, t, decay_s, decay_c, out):
    """Actuator states (stroke m, damper N m s/rad) t s after y, exactly: the commands are
    constant over a step and the actuators do not feel the floater, so RK4 need not
    resolve their lags (which would otherwise bound the step). decay_s, decay_c:
    exp(-t / tau) of the ram and of the damper valve."""
    out[0] = _lag(y[Y_STROKE], _stroke_target(cmd_s, p), p[P_TAU_S], p[P_RATE], t, decay_s)
    out[1] = _lag(y[Y_DAMPER], _damper_target(cmd_c, p), p[P_TAU_C], math.inf, t, decay_c)


@njit(cache=True, _nrt=False)
def _project_rigid(y, p, cmd_s):
    """Put the rigid tether's keel pin back on its circle, |pin| = L1 + stroke, and its
    velocity on the circle's tangent: one mass-weighted (M^-1) projection of (X, Z, theta)
    and of their rates, so the constraint cannot drift with the step."""
    m = p[P_MINV:P_MINV + 9]
    l1, l2 = p[P_L1], p[P_L2]
    s = y[Y_STROKE]
    sd = _stroke_rate(s, _stroke_target(cmd_s, p), p)[0]
    length = l1 + s
    for it in range(2):
        sn, cs = math.sin(y[2]), math.cos(y[2])
        px = y[0] - l2 * sn
        pz = l1 + l2 + y[1] - l2 * cs
        g0, g1, g2 = px, pz, -l2 * cs * px + l2 * sn * pz
        w0 = m[0] * g0 + m[1] * g1 + m[2] * g2
        w1 = m[3] * g0 + m[4] * g1 + m[5] * g2
        w2 = m[6] * g0 + m[7] * g1 + m[8] * g2
        gmg = g0 * w0 + g1 * w1 + g2 * w2
        if it == 0:
            f = 0.5 * (px * px + pz * pz - length * length) / gmg
            y[0] -= f * w0
            y[1] -= f * w1
            y[2] -= f * w2
        else:
            f = (g0 * y[3] + g1 * y[4] + g2 * y[5] - length * sd) / gmg
            y[3] -= f * w0
            y[4] -= f * w1
            y[5] -= f * w2


@njit(cache=True, _nrt=False)
def _record(rec, e, slot, y, tension, angle):
    """The channels of floater e at record slot `slot`."""
    rec[e, slot, C_PITCH] = y[2]
    rec[e, slot, C_SURGE] = y[0]
    rec[e, slot, C_HEAVE] = y[1]
    rec[e, slot, C_ANGLE] = angle
    rec[e, slot, C_TENSION] = tension


@njit(cache=True, _nrt=False)
def _advance_one(e, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                 rec, rec_every, events, work):
    """RK4 steps of floater `e` with a massless tether (see `advance`); the actuator lags
    are exact.

    work: (8, ny) scratch. This function and everything it calls are compiled without
    numba's reference counting (`_nrt=False`: they allocate nothing), whose atomic
    increments on every array passed or unpacked were over half of the step's cost.
    """
    ny = y_all.shape[1]
    n_rec = rec.shape[1]
    rigid = flags[0] == TETHER_RIGID
    y = y_all[e]
    p = p_all[e]
    table = tables[e]
    kin = kins[e]
    ev = events[e]
    cs_, cc_ = cmd[e, 0], cmd[e, 1]
    k1, k2, k3, k4, tmp = work[0], work[1], work[2], work[3], work[4]
    aux = work[5, 0:3]  # tension, tether angle, damper rate^2: the first stage
    aux1 = work[6, 0:1]  # tension only
    half = work[7, 0:2]
    end = work[7, 2:4]
    half_s, half_c = math.exp(-0.5 * dt / p[P_TAU_S]), math.exp(-0.5 * dt / p[P_TAU_C])
    t = t_all[e]
    for k in range(n_steps):
        if ev[E_NONFINITE] > 0.0:
            break
        record = rec_every > 0 and k % rec_every == 0 and k // rec_every < n_rec
        _rhs_massless(y, t, table, kin, dte, cs_, cc_, p, shared, flags, k1, aux)
        if record:
            _record(rec, e, k // rec_every, y, aux[0], aux[1])
        _update_events(ev, aux[0], dt, rigid)
        _actuators_at(y, cs_, cc_, p, 0.5 * dt, half_s, half_c, half)
        _actuators_at(y, cs_, cc_, p, dt, half_s * half_s, half_c * half_c, end)
        _add_energy(ev, p, cc_, y[Y_DAMPER], end[1], aux[2], aux[0], end[0] - y[Y_STROKE],
                    dt)
        for i in range(ny):
            tmp[i] = y[i] + 0.5 * dt * k1[i]
        tmp[Y_STROKE], tmp[Y_DAMPER] = half[0], half[1]
        _rhs_massless(tmp, t + 0.5 * dt, table, kin, dte, cs_, cc_, p, shared, flags, k2, aux1)
        for i in range(ny):
            tmp[i] = y[i] + 0.5 * dt * k2[i]
        tmp[Y_STROKE], tmp[Y_DAMPER] = half[0], half[1]
        _rhs_massless(tmp, t + 0.5 * dt, table, kin, dte, cs_, cc_, p, shared, flags, k3, aux1)
        for i in range(ny):
            tmp[i] = y[i] + dt * k3[i]
        tmp[Y_STROKE], tmp[Y_DAMPER] = end[0], end[1]
        _rhs_massless(tmp, t + dt, table, kin, dte, cs_, cc_, p, shared, flags, k4, aux1)
        ok = True
        for i in range(ny):
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            if not math.isfinite(y[i]):
                ok = False
        y[Y_STROKE], y[Y_DAMPER] = end[0], end[1]
        if rigid and not flags[2]:
            _project_rigid(y, p, cs_)
        t += dt
        if not ok or abs(y[2]) > MAX_PITCH:
            ev[E_NONFINITE] = 1.0
    t_all[e] = t


@njit(cache=True, _nrt=False)
def _lumped_stage(ys, times, e0, tables, kins, dte, cmd, p_all, shared, hydro, lane, seg,
                  dys, angles, want_angles):
    """dys/dt of a block of floaters e0.. with lumped lines, one per column of ys: the
    floaters one by one, then all their lines at once (`line_block`). angles (W,) receives
    the tether angles (rad) if `want_angles`, lane[LN_TA] the anchor tensions (N)."""
    w = ys.shape[1]
    base = Y_RAD + shared[7].shape[0]
    n_free = (ys.shape[0] - base) // 4
    for e in range(w):
        f = e0 + e
        angles[e] = _lumped_floater(ys[:, e], times[e], tables[f], kins[f], dte, cmd[f, 0],
                                    cmd[f, 1], p_all[f], shared, hydro, dys[:, e], lane, e,
                                    base, n_free, want_angles)
    _radiation(ys, dys, shared, lane[LN_Q0:LN_Q0 + 3])
    line_block(ys, base, n_free, lane, seg, dys)
    for e in range(w):
        _lumped_finish(p_all[e0 + e], lane, e, dys[:, e])


@njit(cache=True, _nrt=False, error_model="numpy")
def _advance_block(e0, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                   n_steps, rec, rec_every, events, ys, k1, tmp, lane, seg, lanes):
    """Midpoint-RK2 steps of the floaters e0 .. e0 + W - 1 with lumped lines, together
    (W = ys.shape[1]); the actuator lags are exact.

    The line's stiff axial modes bound the step, not accuracy, so the cheapest stable
    scheme per step wins: RK2 (MoorDyn's default) at 1.8 rad of the highest axial mode.
    The block's states are held by column (ys (ny, W), k1, tmp the same) so the RK updates
    and the lines vectorise over floaters; lanes (11, W) is per-floater scratch. A floater
    whose state turns non-finite or capsizes is written back, flagged and left behind.
    """
    ny, w = ys.shape
    n_rec = rec.shape[1]
    hydro = flags[1]
    times, alive, angles, total, mid = lanes[0], lanes[1], lanes[2], lanes[3], lanes[4]
    decay_s, decay_c = lanes[5], lanes[6]  # exp(-dt / 2 tau) of the ram and the valve
    half, end = lanes[7:9], lanes[9:11]  # (stroke, damper) at mid-step and step end
    for e in range(w):
        f = e0 + e
        decay_s[e] = math.exp(-0.5 * dt / p_all[f, P_TAU_S])
        decay_c[e] = math.exp(-0.5 * dt / p_all[f, P_TAU_C])
        for i in range(ny):
            ys[i, e] = y_all[f, i]
        times[e] = t_all[f]
        alive[e] = 0.0 if events[f, E_NONFINITE] > 0.0 else 1.0
        line_parameters(p_all[f], lane, e)
    n_alive = 0
    for e in range(w):
        n_alive += int(alive[e])
    for k in range(n_steps):
        if n_alive == 0:
            break
        record = rec_every > 0 and k % rec_every == 0 and k // rec_every < n_rec
        _lumped_stage(ys, times, e0, tables, kins, dte, cmd, p_all, shared, hydro, lane,
                      seg, k1, angles, record)
        for e in range(w):
            if alive[e] == 0.0:
                continue
            f = e0 + e
            p = p_all[f]
            if record:
                _record(rec, f, k // rec_every, ys[:, e], lane[LN_TA, e], angles[e])
            _update_events(events[f], lane[LN_TA, e], dt, False)
            ds, dc = decay_s[e], decay_c[e]
            _actuators_at(ys[:, e], cmd[f, 0], cmd[f, 1], p, 0.5 * dt, ds, dc, half[:, e])
            _actuators_at(ys[:, e], cmd[f, 0], cmd[f, 1], p, dt, ds * ds, dc * dc, end[:, e])
            w_rel = lane[LN_WREL, e]
            _add_energy(events[f], p, cmd[f, 1], ys[Y_DAMPER, e], end[1, e], w_rel * w_rel,
                        lane[LN_TA, e], end[0, e] - ys[Y_STROKE, e], dt)
        for i in range(ny):
            for e in range(w):
                tmp[i, e] = ys[i, e] + 0.5 * dt * k1[i, e]
        for e in range(w):
            tmp[Y_STROKE, e], tmp[Y_DAMPER, e] = half[0, e], half[1, e]
            mid[e] = times[e] + 0.5 * dt
        _lumped_stage(tmp, mid, e0, tables, kins, dte, cmd, p_all, shared, hydro, lane,
                      seg, k1, angles, False)
        for e in range(w):
            total[e] = 0.0
        for i in range(ny):
            for e in range(w):
                ys[i, e] += dt * k1[i, e]
                total[e] += ys[i, e]
        for e in range(w):
            if alive[e] == 0.0:
                continue
            ys[Y_STROKE, e], ys[Y_DAMPER, e] = end[0, e], end[1, e]
            times[e] += dt
            if not math.isfinite(total[e]) or abs(ys[2, e]) > MAX_PITCH:
                events[e0 + e, E_NONFINITE] = 1.0
                alive[e] = 0.0
                n_alive -= 1
                _write_back(ys, times, e, y_all, t_all, e0 + e)
    for e in range(w):
        if alive[e] > 0.0:
            _write_back(ys, times, e, y_all, t_all, e0 + e)


@njit(cache=True, _nrt=False)
def _write_back(ys, times, e, y_all, t_all, f):
    """Column e of a block's states and times back to floater f's rows."""
    for i in range(ys.shape[0]):
        y_all[f, i] = ys[i, e]
    t_all[f] = times[e]


@njit(cache=True, _nrt=False, error_model="numpy")
def _lane_lags(ys, pc, lane, dt, w):
    """`_actuators_at` of every column over dt / 2 (rows R_HALF..) and dt (rows R_END..):
    the exponential lag in one loop over the block (vectorised), the ram on its rate limit
    (`_lag`'s other branch) in another."""
    for e in range(w):
        ds, dc = lane[R_DECAY_S, e], lane[R_DECAY_C, e]
        err_s = lane[R_TARGET, e] - ys[Y_STROKE, e]
        err_c = lane[R_TARGET_C, e] - ys[Y_DAMPER, e]
        lane[R_HALF, e] = lane[R_TARGET, e] - err_s * ds
        lane[R_END, e] = lane[R_TARGET, e] - err_s * (ds * ds)
        lane[R_HALF + 1, e] = lane[R_TARGET_C, e] - err_c * dc
        lane[R_END + 1, e] = lane[R_TARGET_C, e] - err_c * (dc * dc)
    for e in range(w):
        tau, rate = pc[P_TAU_S, e], pc[P_RATE, e]
        s0, target = ys[Y_STROKE, e], lane[R_TARGET, e]
        if abs(target - s0) > rate * tau:
            ds = lane[R_DECAY_S, e]
            lane[R_HALF, e] = _lag(s0, target, tau, rate, 0.5 * dt, ds)
            lane[R_END, e] = _lag(s0, target, tau, rate, dt, ds * ds)
        tau_c, c0, target_c = pc[P_TAU_C, e], ys[Y_DAMPER, e], lane[R_TARGET_C, e]
        if abs(target_c - c0) > math.inf * tau_c:
            dc = lane[R_DECAY_C, e]
            lane[R_HALF + 1, e] = _lag(c0, target_c, tau_c, math.inf, 0.5 * dt, dc)
            lane[R_END + 1, e] = _lag(c0, target_c, tau_c, math.inf, dt, dc * dc)


@njit(cache=True, _nrt=False, error_model="numpy")
def _lane_events(ys, pc, lane, ev, dt, w):
    """`_update_events` (elastic tether) and `_add_energy` of every live column after a
    step that starts with the anchor tension lane[R_TENSION] and ends with the actuator
    states in rows R_END..; ev (N_EVENTS, W) the block's events by column. One loop of
    selects over the block."""
    for e in range(w):
        live = lane[R_ALIVE, e] != 0.0
        tension = lane[R_TENSION, e]
        t_min, t_max = ev[E_TMIN, e], ev[E_TMAX, e]
        first, clock = ev[E_FIRST_SLACK, e], ev[E_CLOCK, e]
        slack_t, n_slack = ev[E_SLACK_TIME, e], ev[E_SLACK_EVENTS, e]
        was, since, snap = ev[E_WAS_SLACK, e], ev[E_SINCE_SLACK, e], ev[E_SNAP_MAX, e]
        slack = tension <= 0.0
        new_first = clock if slack and first < 0.0 else first
        new_slack_t = slack_t + dt if slack else slack_t
        new_n = n_slack + 1.0 if slack and was == 0.0 else n_slack
        new_was = 1.0 if slack else (0.0 if was > 0.0 else was)
        snapping = not slack and n_slack > 0.0 and since < SNAP_WINDOW
        new_snap = max(snap, tension) if snapping else snap
        new_since = 0.0 if slack else since + dt
        c_mean = lane[R_TARGET_C, e] + (ys[Y_DAMPER, e] - lane[R_END + 1, e]) * pc[
            P_TAU_C, e] / dt
        energy = ev[E_DAMPER_ENERGY, e] + max(c_mean, 0.0) * lane[R_W2, e] * dt
        work = ev[E_RAM_WORK, e] + max(-tension * (lane[R_END, e] - ys[Y_STROKE, e]), 0.0)
        ev[E_TMIN, e] = min(t_min, tension) if live else t_min
        ev[E_TMAX, e] = max(t_max, tension) if live else t_max
        ev[E_FIRST_SLACK, e] = new_first if live else first
        ev[E_SLACK_TIME, e] = new_slack_t if live else slack_t
        ev[E_SLACK_EVENTS, e] = new_n if live else n_slack
        ev[E_WAS_SLACK, e] = new_was if live else was
        ev[E_SNAP_MAX, e] = new_snap if live else snap
        ev[E_SINCE_SLACK, e] = new_since if live else since
        ev[E_CLOCK, e] = clock + dt if live else clock
        ev[E_DAMPER_ENERGY, e] = energy if live else ev[E_DAMPER_ENERGY, e]
        ev[E_RAM_WORK, e] = work if live else ev[E_RAM_WORK, e]


@njit(cache=True, _nrt=False, error_model="numpy")
def _advance_lanes(e0, y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt, n_steps,
                   rec, rec_every, events, out, ys, acc, tmp, k, pc, lane, ev):
    """RK4 steps of the floaters e0 .. e0 + W - 1 on an elastic massless tether without
    hull strips, together in SIMD lanes (`lanes.stage`; W = ys.shape[1]): the steps of
    `_advance_one`, with the states held by column (ys, acc, tmp, k (ny, W)), the
    parameter rows in pc (N_PARAM, W), the events in ev (N_EVENTS, W) and per-floater
    scratch in lane (N_SCRATCH, W, rows lanes.R_*). The wave forces are interpolated
    once per distinct stage time (11 times in 5 steps, not 20). A floater whose state
    turns non-finite or capsizes is written back, flagged and left behind. A non-empty out
    (n, 5) receives the channels after the last step (as `observe`), from one more stage
    while the block is at hand."""
    ny, w = ys.shape
    n_rec = rec.shape[1]
    hydro = flags[1]
    half, end = lane[R_HALF:R_HALF + 2], lane[R_END:R_END + 2]
    _load_lanes(e0, y_all, t_all, p_all, cmd, dt, ys, pc, lane)
    n_alive = 0
    for e in range(w):
        for i in range(N_EVENTS):
            ev[i, e] = events[e0 + e, i]
        lane[R_ALIVE, e] = 0.0 if ev[E_NONFINITE, e] > 0.0 else 1.0
        n_alive += int(lane[R_ALIVE, e])
    cached = False  # rows R_EX.. hold the forces at the columns' clocks
    for step in range(n_steps):
        if n_alive == 0:
            break
        if not cached:
            excitation(tables, e0, lane, lane[R_TIME], dte, w)
        stage(ys, pc, shared, hydro, k, lane, w)
        if rec_every > 0 and step % rec_every == 0 and step // rec_every < n_rec:
            for e in range(w):
                if lane[R_ALIVE, e] != 0.0:
                    _record(rec, e0 + e, step // rec_every, ys[:, e], lane[R_TENSION, e],
                            _lane_angle(ys, pc, lane, e))
        _lane_lags(ys, pc, lane, dt, w)
        _lane_events(ys, pc, lane, ev, dt, w)
        for i in range(ny):
            for e in range(w):
                acc[i, e] = k[i, e]
                tmp[i, e] = ys[i, e] + 0.5 * dt * k[i, e]
        for e in range(w):
            tmp[Y_STROKE, e], tmp[Y_DAMPER, e] = half[0, e], half[1, e]
            lane[R_MID, e] = lane[R_TIME, e] + 0.5 * dt
        excitation(tables, e0, lane, lane[R_MID], dte, w)
        stage(tmp, pc, shared, hydro, k, lane, w)
        for i in range(ny):
            for e in range(w):
                acc[i, e] = acc[i, e] + 2.0 * k[i, e]
                tmp[i, e] = ys[i, e] + 0.5 * dt * k[i, e]
        for e in range(w):
            tmp[Y_STROKE, e], tmp[Y_DAMPER, e] = half[0, e], half[1, e]
        stage(tmp, pc, shared, hydro, k, lane, w)
        for i in range(ny):
            for e in range(w):
                acc[i, e] = acc[i, e] + 2.0 * k[i, e]
                tmp[i, e] = ys[i, e] + dt * k[i, e]
        for e in range(w):
            tmp[Y_STROKE, e], tmp[Y_DAMPER, e] = end[0, e], end[1, e]
            lane[R_MID, e] = lane[R_TIME, e] + dt
        excitation(tables, e0, lane, lane[R_MID], dte, w)
        stage(tmp, pc, shared, hydro, k, lane, w)
        cached = True  # the clock moves on by the same sum: R_TIME + dt
        for e in range(w):
            lane[R_MID, e] = 0.0  # the sum of the new states: finite or not
        for i in range(ny):
            for e in range(w):
                ys[i, e] += dt / 6.0 * (acc[i, e] + k[i, e])
                lane[R_MID, e] += ys[i, e]
        for e in range(w):
            if lane[R_ALIVE, e] == 0.0:
                continue
            ys[Y_STROKE, e], ys[Y_DAMPER, e] = end[0, e], end[1, e]
            lane[R_TIME, e] += dt
            if not math.isfinite(lane[R_MID, e]) or abs(ys[2, e]) > MAX_PITCH:
                ev[E_NONFINITE, e] = 1.0
                lane[R_ALIVE, e] = 0.0
                n_alive -= 1
                _write_back(ys, lane[R_TIME], e, y_all, t_all, e0 + e)
    for e in range(w):
        if lane[R_ALIVE, e] > 0.0:
            _write_back(ys, lane[R_TIME], e, y_all, t_all, e0 + e)
        for i in range(N_EVENTS):
            events[e0 + e, i] = ev[i, e]
    if out.shape[0] > 0:
        if not cached:
            excitation(tables, e0, lane, lane[R_TIME], dte, w)
        _lane_channels(e0, ys, pc, shared, hydro, k, lane, out)


@njit(cache=True, _nrt=False)
def _lane_channels(e0, ys, pc, shared, hydro, dys, lane, out):
    """The channels (pitch, surge, heave, tether angle, tension) of a block's columns at
    their clocks -> rows e0.. of out, the wave forces at the clocks in rows R_EX.. (dys:
    scratch)."""
    w = ys.shape[1]
    stage(ys, pc, shared, hydro, dys, lane, w)
    for e in range(w):
        f = e0 + e
        out[f, C_PITCH] = ys[2, e]
        out[f, C_SURGE] = ys[0, e]
        out[f, C_HEAVE] = ys[1, e]
        out[f, C_ANGLE] = _lane_angle(ys, pc, lane, e)
        out[f, C_TENSION] = lane[R_TENSION, e]


@njit(cache=True, _nrt=False)
def _load_lanes(e0, y_all, t_all, p_all, cmd, dt, ys, pc, lane):
    """A block's columns from the floaters' rows: states, parameters, clocks, the actuator
    lags' decays over dt / 2 and the actuators' commands within their limits."""
    ny, w = ys.shape
    for e in range(w):
        f = e0 + e
        for i in range(ny):
            ys[i, e] = y_all[f, i]
        for i in range(N_PARAM):
            pc[i, e] = p_all[f, i]
        lane[R_TIME, e] = t_all[f]
        lane[R_DECAY_S, e] = math.exp(-0.5 * dt / p_all[f, P_TAU_S])
        lane[R_DECAY_C, e] = math.exp(-0.5 * dt / p_all[f, P_TAU_C])
        lane[R_TARGET, e] = _stroke_target(cmd[f, 0], p_all[f])
        lane[R_TARGET_C, e] = _damper_target(cmd[f, 1], p_all[f])


@njit(cache=True, _nrt=False)
def _lane_angle(ys, pc, lane, e):
    """The tether's angle from the vertical (rad) of column e, from its keel pin."""
    l2 = pc[P_L2, e]
    return math.atan2(ys[0, e] - l2 * lane[R_SN, e],
                      pc[P_L1, e] + l2 + ys[1, e] - l2 * lane[R_CS, e])


@njit(cache=True)
def _run_lanes(b, width, y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt, n_steps,
               rec, rec_every, events, out):
    """Block b (floaters b * width ..) of an elastic-tether batch, with its own scratch."""
    n, ny = y_all.shape
    e0 = b * width
    w = min(width, n - e0)
    _advance_lanes(e0, y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt, n_steps,
                   rec, rec_every, events, out, np.empty((ny, w)), np.empty((ny, w)),
                   np.empty((ny, w)), np.empty((ny, w)), np.empty((N_PARAM, w)),
                   np.empty((N_SCRATCH, w)), np.empty((N_EVENTS, w)))


@njit(cache=True)
def _run_block(b, width, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
               n_steps, rec, rec_every, events):
    """Block b (floaters b * width ..) of a lumped-line batch, with its own scratch."""
    n, ny = y_all.shape
    e0 = b * width
    w = min(width, n - e0)
    n_free = (ny - Y_RAD - shared[7].shape[0]) // 4
    _advance_block(e0, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                   n_steps, rec, rec_every, events, np.empty((ny, w)), np.empty((ny, w)),
                   np.empty((ny, w)), np.empty((N_LANE, w)), np.empty((3, n_free + 1, w)),
                   np.empty((11, w)))


# --- the three paths, each compiled only when a batch takes it -----------------------------
# The entry points below choose a path in Python, so that a batch on the elastic tether never
# compiles the lumped line's code and the reverse (numba compiles every branch of a compiled
# function). Block widths are passed as run-time values, never as literal constants, so that
# numba compiles each callee once for the serial and the parallel callers.

@njit(cache=True, parallel=True)
def _lumped_parallel(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                     rec, rec_every, events):
    """The lumped line: midpoint RK2 in blocks of up to LUMPED_BLOCK floaters, on both
    threads."""
    n = y_all.shape[0]
    width = max(1, min(LUMPED_BLOCK, (n + 1) // 2))  # both threads busy
    for b in prange((n + width - 1) // width):
        _run_block(b, width, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                   n_steps, rec, rec_every, events)


@njit(cache=True)
def _lumped_serial(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                   rec, rec_every, events):
    """`_lumped_parallel` on one thread, in blocks of LUMPED_BLOCK."""
    n = y_all.shape[0]
    width = max(1, min(LUMPED_BLOCK, n))
    for b in range((n + width - 1) // width):
        _run_block(b, width, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                   n_steps, rec, rec_every, events)


@njit(cache=True, parallel=True)
def _lanes_parallel(y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt, n_steps, rec,
                    rec_every, events, out):
    """The elastic tether without hull strips: RK4 in SIMD lanes of up to LANE_BLOCK
    floaters, on both threads; a non-empty out (n, 5) receives the channels after the last
    step."""
    n = y_all.shape[0]
    width = max(1, min(LANE_BLOCK, (n + 1) // 2))
    for b in prange((n + width - 1) // width):
        _run_lanes(b, width, y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt,
                   n_steps, rec, rec_every, events, out)


@njit(cache=True)
def _lanes_serial(y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt, n_steps, rec,
                  rec_every, events, out):
    """`_lanes_parallel` on one thread, in blocks of LANE_BLOCK."""
    n = y_all.shape[0]
    width = max(1, min(LANE_BLOCK, n))
    for b in range((n + width - 1) // width):
        _run_lanes(b, width, y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt,
                   n_steps, rec, rec_every, events, out)


@njit(cache=True, parallel=True)
def _each_parallel(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                   rec, rec_every, events):
    """The massless tethers one floater at a time (`_advance_one`), on both threads."""
    for e in prange(y_all.shape[0]):
        work = np.empty((8, max(y_all.shape[1], 4)))
        _advance_one(e, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                     n_steps, rec, rec_every, events, work)


@njit(cache=True)
def _each_serial(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                 rec, rec_every, events):
    """`_each_parallel` on one thread."""
    work = np.empty((8, max(y_all.shape[1], 4)))
    for e in range(y_all.shape[0]):
        _advance_one(e, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                     n_steps, rec, rec_every, events, work)


@njit(cache=True, _nrt=False)
def _channels_of(e, y, aux, out):
    """Row e of `observe`'s out from a floater's state and its rhs's (tension, angle)."""
    out[e, C_PITCH] = y[2]
    out[e, C_SURGE] = y[0]
    out[e, C_HEAVE] = y[1]
    out[e, C_ANGLE] = aux[1]
    out[e, C_TENSION] = aux[0]


@njit(cache=True)
def _observe_each(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out):
    """`observe` of floaters on a massless tether, one at a time."""
    dy = np.empty(y_all.shape[1])
    aux = np.empty(2)
    for e in range(y_all.shape[0]):
        _rhs_massless(y_all[e], t_all[e], tables[e], kins[e], dte, cmd[e, 0], cmd[e, 1],
                      p_all[e], shared, flags, dy, aux)
        _channels_of(e, y_all[e], aux, out)


@njit(cache=True)
def _observe_lumped(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out):
    """`observe` of floaters on a lumped line, one at a time."""
    ny = y_all.shape[1]
    dy = np.empty(ny)
    aux = np.empty(2)
    work = np.empty(rhs_work_size(ny))
    for e in range(y_all.shape[0]):
        _rhs_lumped(y_all[e], t_all[e], tables[e], kins[e], dte, cmd[e, 0], cmd[e, 1],
                    p_all[e], shared, flags[1], dy, aux, work)
        _channels_of(e, y_all[e], aux, out)


@njit(cache=True)
def _observe_lanes(e0, w, y_all, t_all, p_all, tables, dte, cmd, shared, flags, out):
    """`observe` of the floaters e0 .. e0 + w - 1 on lanes (`lanes.stage`)."""
    ny = y_all.shape[1]
    ys, dys, pc = np.empty((ny, w)), np.empty((ny, w)), np.empty((N_PARAM, w))
    lane = np.empty((N_SCRATCH, w))
    _load_lanes(e0, y_all, t_all, p_all, cmd, 1.0, ys, pc, lane)
    excitation(tables, e0, lane, lane[R_TIME], dte, w)
    _lane_channels(e0, ys, pc, shared, flags[1], dys, lane, out)


@njit(cache=True)
def _observe_on_lanes(y_all, t_all, p_all, tables, dte, cmd, shared, flags, out):
    """`observe` of an elastic-tether batch in blocks of LANE_BLOCK lanes."""
    n = y_all.shape[0]
    width = max(1, min(LANE_BLOCK, n))
    for b in range((n + width - 1) // width):
        _observe_lanes(b * width, min(width, n - b * width), y_all, t_all, p_all, tables, dte,
                       cmd, shared, flags, out)


@njit(cache=True)
def advance_observed_small(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                           n_steps, events, out):
    """`advance_observed_serial` without the lanes, callable from compiled code: for batches
    below LANE_MIN (the scalar env's compiled step)."""
    rec = np.empty((0, 0, 5))
    if flags[0] == TETHER_LUMPED and not flags[2]:
        _lumped_serial(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                       n_steps, rec, 0, events)
        _observe_lumped(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out)
        return
    _each_serial(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps, rec,
                 0, events)
    _observe_each(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out)


LUMPED, LANES, EACH = 0, 1, 2  # `_path`'s answers
_NO_OUT = np.empty((0, 5))  # `_lanes_*`'s out when the caller wants no channels
_NO_REC = np.empty((0, 0, 5))


def _on_lanes(flags, shared) -> bool:
    """Whether a batch can be stepped in SIMD lanes: elastic tether, no hull strips, no
    wave pressure over the wetted hull (the lanes take the calm-water hydrostatics)."""
    return (flags[0] == TETHER_ELASTIC and not flags[2] and shared[3].shape[0] == 0
            and flags[1] != HYDRO_NONLINEAR)


def _path(flags, shared, n: int, serial: bool) -> int:
    """LUMPED, LANES or EACH: how a batch of n floaters is stepped (a serial call of fewer
    than LANE_MIN floaters leaves the lanes, whose set-up would cost more than it saves)."""
    if flags[0] == TETHER_LUMPED and not flags[2]:
        return LUMPED
    if _on_lanes(flags, shared) and (n >= LANE_MIN or not serial):
        return LANES
    return EACH


def advance(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps, rec,
            rec_every, events):
    """Advance every floater by `n_steps` steps of `dt` s, in place, in parallel: RK4 for
    the massless tethers (in SIMD lanes on the elastic one without hull strips), midpoint
    RK2 in blocks of LUMPED_BLOCK for the lumped line.

    y_all (n, ny) states, t_all (n,) times s, p_all (n, N_PARAM), tables (n, n_t, 3) force
    tables every `dte` s, cmd (n, 2) = (stroke command m, damper command N m s/rad).
    rec (n, n_rec, 5) receives the channels every `rec_every` steps (n_rec may be 0).
    A floater whose state turns non-finite or capsizes is flagged in events and frozen.
    """
    _step(False, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps, rec,
          rec_every, events, _NO_OUT)


def advance_serial(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                   rec, rec_every, events):
    """`advance` on one thread: no thread-pool start-up, for small batches and short calls."""
    _step(True, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps, rec,
          rec_every, events, _NO_OUT)


def observe(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out):
    """Channels (pitch, surge, heave, tether angle, tension) of every floater now -> out (n, 5)."""
    path = _path(flags, shared, y_all.shape[0], True)
    if path == LANES:
        _observe_on_lanes(y_all, t_all, p_all, tables, dte, cmd, shared, flags, out)
    elif path == LUMPED:
        _observe_lumped(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out)
    else:
        _observe_each(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out)


def advance_observed(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                     events, out):
    """`advance` (no recording), then `observe` into out (n, 5); on lanes the observation
    is one more stage of each block, in parallel with the steps."""
    _step(False, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
          _NO_REC, 0, events, out)


def advance_observed_serial(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                            n_steps, events, out):
    """`advance_observed` on one thread."""
    _step(True, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
          _NO_REC, 0, events, out)


def _step(serial, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
          rec, rec_every, events, out):
    """The entry points' work on the batch's path; a non-empty out receives `observe`'s
    channels after the steps."""
    path = _path(flags, shared, y_all.shape[0], serial)
    if path == LANES:
        run = _lanes_serial if serial else _lanes_parallel
        run(y_all, t_all, p_all, tables, dte, cmd, shared, flags, dt, n_steps, rec, rec_every,
            events, out)
        return
    if path == LUMPED:
        run = _lumped_serial if serial else _lumped_parallel
    else:
        run = _each_serial if serial else _each_parallel
    run(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps, rec,
        rec_every, events)
    if out.shape[0] > 0:
        observe(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out)

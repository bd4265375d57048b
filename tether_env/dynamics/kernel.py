"""The batched physics kernel: right-hand side and fixed-step RK4 of the floater-tether system.

numba-compiled (`cache=True`), looping over floaters in parallel. Everything a floater needs
is in its parameter row P (see `layout`), its state row Y and its excitation table; the
hull sections and the radiation state space are shared by the batch. The tether and the
floater are integrated together in one state vector (strong coupling): the rigid tether
through a Lagrange multiplier solved at every stage, the elastic one as a force of the
current state. Generalised coordinates are the CoG surge X, heave Z (from rest) and pitch
theta; the anchor pin is the origin, the keel pin at rest is at height L1.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from tether_env.dynamics.layout import (
    C_ANGLE,
    C_HEAVE,
    C_PITCH,
    C_SURGE,
    C_TENSION,
    E_CLOCK,
    E_FIRST_SLACK,
    E_NONFINITE,
    E_SINCE_SLACK,
    E_SLACK_EVENTS,
    E_SLACK_TIME,
    E_SNAP_MAX,
    E_TMAX,
    E_TMIN,
    E_WAS_SLACK,
    P_AW,
    P_BAUM,
    P_CAX,
    P_CMAX,
    P_DAMP,
    P_DRAFT,
    P_EA,
    P_FB0,
    P_GM0,
    P_HEIGHT,
    P_K,
    P_KG,
    P_L0,
    P_L1,
    P_L2,
    P_MINV,
    P_NODE_DRAG,
    P_NODE_M,
    P_NODE_MA,
    P_NODE_W,
    P_RATE,
    P_RHOG,
    P_SEG_C,
    P_SEG_L0,
    P_STROKE,
    P_TAU_C,
    P_TAU_S,
    P_TEQ,
    P_WEIGHT,
    TETHER_LUMPED,
    TETHER_RIGID,
    Y_DAMPER,
    Y_RAD,
    Y_STROKE,
)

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
def hydrostatics(z, th, p, zb, area, inertia, follow):
    """Buoyancy (N, up) and its moment about the CoG (N m) of the heaved, pitched hull.

    following: wall-sided at the waterline, V from the draft along the axis and
    GZ = sin(th) (KB + BM (1 + tan^2(th)/2) - KG); frozen (the "nc" ablation: restoring
    at its still-water values, no heave-pitch coupling): F_B0 - rho g A_w z and
    -F_B0 GM0 sin(th).
    """
    return _buoyancy(z, math.sin(th), math.cos(th), p, zb, area, inertia, follow)


@njit(cache=True, _nrt=False)
def _buoyancy(z, sn, cs, p, zb, area, inertia, follow):
    """`hydrostatics` from the sine and cosine of the pitch (shared with the tether)."""
    if not follow:
        return p[P_FB0] - p[P_RHOG] * p[P_AW] * z, -p[P_FB0] * p[P_GM0] * sn
    sec = 1.0 / cs
    keel = -p[P_DRAFT] + z + p[P_KG] * (1.0 - cs)
    d = min(max(-keel * sec, 1e-9), p[P_HEIGHT])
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
    tn = sn * sec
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


@njit(cache=True, _nrt=False)
def _segment_force(x0, z0, vx0, vz0, x1, z1, vx1, vz1, p, k_seg):
    """Tension (N) and unit vector (lower -> upper node) of one line segment of axial
    stiffness k_seg (N/m); no compression, damping on the rate of elongation."""
    dx, dz = x1 - x0, z1 - z0
    length = math.sqrt(dx * dx + dz * dz)
    inv = 1.0 / length
    ux, uz = dx * inv, dz * inv
    stretch = length - p[P_SEG_L0]
    tension = 0.0
    if stretch > 0.0:
        rate = ux * (vx1 - vx0) + uz * (vz1 - vz0)
        tension = max(k_seg * stretch + p[P_SEG_C] * rate, 0.0)
    return tension, ux, uz


@njit(cache=True, _nrt=False)
def line_rhs(y, base, n_free, p, ax, az, avx, avz, kx, kz, kvx, kvz, fdx, fdz, dy):
    """Lumped-mass line from the anchor (ax, az) to the keel pin (kx, kz), m and m/s.

    Free nodes sit in y[base:] as (x, z, vx, vz); their derivatives go to dy. (fdx, fdz) is
    an extra force (N) on the last free node (the keel damper's reaction). Node mass is
    isotropic plus added mass normal to the line (the mean of the adjacent segments'
    directions); normal Morison drag in still water; weight less buoyancy.
    Returns (force on the keel pin x, z in N, tension at the anchor N).
    """
    # segment 0: anchor -> node 1 (or the keel if there is no free node)
    if n_free > 0:
        x1, z1, vx1, vz1 = y[base], y[base + 1], y[base + 2], y[base + 3]
    else:
        x1, z1, vx1, vz1 = kx, kz, kvx, kvz
    k_seg = p[P_EA] / p[P_SEG_L0]
    t_prev, ux_prev, uz_prev = _segment_force(ax, az, avx, avz, x1, z1, vx1, vz1, p, k_seg)
    t_anchor = t_prev
    inv_m = 1.0 / p[P_NODE_M]  # along the line
    inv_mn = 1.0 / (p[P_NODE_M] + p[P_NODE_MA])  # normal to it
    for i in range(n_free):
        k = base + 4 * i
        x0, z0, vx0, vz0 = y[k], y[k + 1], y[k + 2], y[k + 3]
        if i + 1 < n_free:
            x1, z1, vx1, vz1 = y[k + 4], y[k + 5], y[k + 6], y[k + 7]
        else:
            x1, z1, vx1, vz1 = kx, kz, kvx, kvz
        t_next, ux, uz = _segment_force(x0, z0, vx0, vz0, x1, z1, vx1, vz1, p, k_seg)
        fx = t_next * ux - t_prev * ux_prev
        fz = t_next * uz - t_prev * uz_prev - p[P_NODE_W]
        qx, qz = ux + ux_prev, uz + uz_prev
        qn = 1.0 / math.sqrt(qx * qx + qz * qz)
        qx, qz = qx * qn, qz * qn
        vt = vx0 * qx + vz0 * qz
        vnx, vnz = vx0 - vt * qx, vz0 - vt * qz
        vn = math.sqrt(vnx * vnx + vnz * vnz)
        fx -= p[P_NODE_DRAG] * vn * vnx
        fz -= p[P_NODE_DRAG] * vn * vnz
        if i == n_free - 1:
            fx += fdx
            fz += fdz
        # M = m I + ma (I - q q^T)  ->  M^-1 f = (f - (f.q) q)/(m + ma) + (f.q) q / m
        ft = fx * qx + fz * qz
        dy[k] = vx0
        dy[k + 1] = vz0
        dy[k + 2] = (fx - ft * qx) * inv_mn + ft * qx * inv_m
        dy[k + 3] = (fz - ft * qz) * inv_mn + ft * qz * inv_m
        t_prev, ux_prev, uz_prev = t_next, ux, uz
    return -t_prev * ux_prev, -t_prev * uz_prev, t_anchor


@njit(cache=True, _nrt=False)
def rhs(y, t, table, kin, dte, cmd_s, cmd_c, p, shared, flags, dy, aux):
    """dy/dt of one floater; aux <- (tension at the anchor N, tether angle rad). A length-1
    aux takes the tension only (the RK4 stages that need no angle skip its atan2).

    shared = (section bounds, areas, inertias, strip heights, strip drag constants, A_r
    columns, A_r values, B_r, C_r) of the design; flags = (tether model, following
    hydrostatics, linear mooring).

    A_r is block diagonal with blocks of at most 2x2, so it comes as the (column, value)
    of the two entries of each row (`model._row_pairs`): no inner loop.
    """
    zb, area, inertia, strip_z, strip_k, a_col, a_val, br, cr = shared
    tether, follow, linear_mooring = flags
    x, z, th = y[0], y[1], y[2]
    vx, vz, vth = y[3], y[4], y[5]
    dy[0], dy[1], dy[2] = vx, vz, vth
    sd, sdd = _actuators(y, cmd_s, cmd_c, p, dy)
    s = y[Y_STROKE]
    c_d = max(y[Y_DAMPER], 0.0)

    e0, e1, e2 = excitation_at(table, dte, t)
    d0, d1, d2 = hull_drag(x, z, th, vx, vz, vth, t, kin, dte, strip_z, strip_k, p[P_L2])
    e0 += d0
    e1 += d1
    e2 += d2
    sn, cs = math.sin(th), math.cos(th)
    fb, mhs = _buoyancy(z, sn, cs, p, zb, area, inertia, follow)
    q0 = e0 - (p[P_DAMP] * vx + p[P_DAMP + 1] * vz + p[P_DAMP + 2] * vth)
    q1 = e1 + fb - p[P_WEIGHT] - (p[P_DAMP + 3] * vx + p[P_DAMP + 4] * vz
                                    + p[P_DAMP + 5] * vth)
    q2 = e2 + mhs - (p[P_DAMP + 6] * vx + p[P_DAMP + 7] * vz + p[P_DAMP + 8] * vth)
    nr = br.shape[0]
    for i in range(nr):
        dy[Y_RAD + i] = (br[i, 0] * vx + br[i, 1] * vz + br[i, 2] * vth
                         + a_val[i, 0] * y[Y_RAD + a_col[i, 0]]
                         + a_val[i, 1] * y[Y_RAD + a_col[i, 1]])
        xi = y[Y_RAD + i]
        q0 -= cr[0, i] * xi
        q1 -= cr[1, i] * xi
        q2 -= cr[2, i] * xi

    l1, l2 = p[P_L1], p[P_L2]
    m0, m1, m2, m3, m4, m5, m6, m7, m8 = (p[P_MINV], p[P_MINV + 1], p[P_MINV + 2],
                                          p[P_MINV + 3], p[P_MINV + 4], p[P_MINV + 5],
                                          p[P_MINV + 6], p[P_MINV + 7], p[P_MINV + 8])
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
        dy[3] = m0 * q0 + m1 * q1 + m2 * q2
        dy[4] = m3 * q0 + m4 * q1 + m5 * q2
        dy[5] = m6 * q0 + m7 * q1 + m8 * q2
        aux[0] = tension
        if aux.shape[0] > 1:
            aux[1] = th1
        return

    px = x - l2 * sn
    pz = l1 + l2 + z - l2 * cs
    vpx = vx - l2 * cs * vth
    vpz = vz + l2 * sn * vth
    r2 = px * px + pz * pz
    r = math.sqrt(r2)
    inv_r = 1.0 / r
    inv_r2 = inv_r * inv_r
    if aux.shape[0] > 1:
        aux[1] = math.atan2(px, pz)
    th1d = (vpx * pz - px * vpz) * inv_r2
    if tether == TETHER_LUMPED:
        base = Y_RAD + nr
        n_free = (y.shape[0] - base) // 4
        # keel-hinge damper on the rotation relative to the last segment
        if n_free > 0:
            k = base + 4 * (n_free - 1)
            dx, dz = px - y[k], pz - y[k + 1]
            dvx, dvz = vpx - y[k + 2], vpz - y[k + 3]
        else:
            dx, dz, dvx, dvz = px, pz - s, vpx, vpz - sd
        d2 = dx * dx + dz * dz
        w_rel = vth - (dvx * dz - dx * dvz) / d2
        fdx = c_d * w_rel * dz / d2
        fdz = -c_d * w_rel * dx / d2
        # the ram paying out s of line is the anchor raised by s
        fx, fz, tension = line_rhs(y, base, n_free, p, 0.0, s, 0.0, sd, px, pz, vpx, vpz,
                                   -fdx, -fdz, dy)
        fx += fdx
        fz += fdz
        q0 += fx
        q1 += fz
        q2 += -l2 * cs * fx + l2 * sn * fz - c_d * w_rel
        dy[3] = m0 * q0 + m1 * q1 + m2 * q2
        dy[4] = m3 * q0 + m4 * q1 + m5 * q2
        dy[5] = m6 * q0 + m7 * q1 + m8 * q2
        aux[0] = tension
        return

    # keel-hinge rotary damper: moment on the floater, reaction through the massless tether
    w_rel = vth - th1d
    fdx = c_d * w_rel * pz * inv_r2
    fdz = -c_d * w_rel * px * inv_r2
    q0 += fdx
    q1 += fdz
    q2 += -l2 * cs * fdx + l2 * sn * fdz - c_d * w_rel

    if tether == TETHER_RIGID:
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
    q0 += fx
    q1 += fz
    q2 += -l2 * cs * fx + l2 * sn * fz
    dy[3] = m0 * q0 + m1 * q1 + m2 * q2
    dy[4] = m3 * q0 + m4 * q1 + m5 * q2
    dy[5] = m6 * q0 + m7 * q1 + m8 * q2
    aux[0] = tension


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
def _advance_one(e, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                 rec, rec_every, events, work):
    """RK4 steps of floater `e` (see `advance`); the actuator lags are exact.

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
    aux = work[5, 0:2]  # tension and tether angle, for the recorded steps
    aux1 = work[6, 0:1]  # tension only
    half = work[7, 0:2]
    end = work[7, 2:4]
    half_s, half_c = math.exp(-0.5 * dt / p[P_TAU_S]), math.exp(-0.5 * dt / p[P_TAU_C])
    t = t_all[e]
    for k in range(n_steps):
        if ev[E_NONFINITE] > 0.0:
            break
        record = rec_every > 0 and k % rec_every == 0 and k // rec_every < n_rec
        stage_aux = aux if record else aux1
        rhs(y, t, table, kin, dte, cs_, cc_, p, shared, flags, k1, stage_aux)
        if record:
            slot = k // rec_every
            rec[e, slot, C_PITCH] = y[2]
            rec[e, slot, C_SURGE] = y[0]
            rec[e, slot, C_HEAVE] = y[1]
            rec[e, slot, C_ANGLE] = aux[1]
            rec[e, slot, C_TENSION] = aux[0]
        _update_events(ev, stage_aux[0], dt, rigid)
        _actuators_at(y, cs_, cc_, p, 0.5 * dt, half_s, half_c, half)
        _actuators_at(y, cs_, cc_, p, dt, half_s * half_s, half_c * half_c, end)
        for i in range(ny):
            tmp[i] = y[i] + 0.5 * dt * k1[i]
        tmp[Y_STROKE], tmp[Y_DAMPER] = half[0], half[1]
        rhs(tmp, t + 0.5 * dt, table, kin, dte, cs_, cc_, p, shared, flags, k2, aux1)
        for i in range(ny):
            tmp[i] = y[i] + 0.5 * dt * k2[i]
        tmp[Y_STROKE], tmp[Y_DAMPER] = half[0], half[1]
        rhs(tmp, t + 0.5 * dt, table, kin, dte, cs_, cc_, p, shared, flags, k3, aux1)
        for i in range(ny):
            tmp[i] = y[i] + dt * k3[i]
        tmp[Y_STROKE], tmp[Y_DAMPER] = end[0], end[1]
        rhs(tmp, t + dt, table, kin, dte, cs_, cc_, p, shared, flags, k4, aux1)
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


@njit(cache=True, parallel=True)
def advance(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps, rec,
            rec_every, events):
    """Advance every floater by `n_steps` RK4 steps of `dt` s, in place, in parallel.

    y_all (n, ny) states, t_all (n,) times s, p_all (n, N_PARAM), tables (n, n_t, 3) force
    tables every `dte` s, cmd (n, 2) = (stroke command m, damper command N m s/rad).
    rec (n, n_rec, 5) receives the channels every `rec_every` steps (n_rec may be 0).
    A floater whose state turns non-finite or capsizes is flagged in events and frozen.
    """
    for e in prange(y_all.shape[0]):
        work = np.empty((8, max(y_all.shape[1], 4)))
        _advance_one(e, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                     n_steps, rec, rec_every, events, work)


@njit(cache=True)
def advance_serial(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt, n_steps,
                   rec, rec_every, events):
    """`advance` on one thread: no thread-pool start-up, for small batches and short calls."""
    work = np.empty((8, max(y_all.shape[1], 4)))
    for e in range(y_all.shape[0]):
        _advance_one(e, y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, dt,
                     n_steps, rec, rec_every, events, work)


@njit(cache=True)
def observe(y_all, t_all, p_all, tables, kins, dte, cmd, shared, flags, out):
    """Channels (pitch, surge, heave, tether angle, tension) of every floater now -> out (n, 5)."""
    n, ny = y_all.shape
    dy = np.empty(ny)
    aux = np.empty(2)
    for e in range(n):
        y = y_all[e]
        rhs(y, t_all[e], tables[e], kins[e], dte, cmd[e, 0], cmd[e, 1], p_all[e], shared, flags,
            dy, aux)
        out[e, C_PITCH] = y[2]
        out[e, C_SURGE] = y[0]
        out[e, C_HEAVE] = y[1]
        out[e, C_ANGLE] = aux[1]
        out[e, C_TENSION] = aux[0]

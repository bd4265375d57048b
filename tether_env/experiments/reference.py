"""An independent reference integration of the floater model with scipy's `solve_ivp`.

The batched numba kernel (`tether_env.dynamics.kernel`) integrates the floater-tether
system with a fixed-step RK4 and precomputed excitation tables. This module integrates the
SAME model (ablation "full": following hydrostatics, exact tether geometry, radiation
memory as a state space, linear damping) for one floater in a regular wave, written again
from the physics in plain numpy/math, with an adaptive RK45 (rtol 1e-6, atol 1e-9) and the
wave force computed directly as

    F(t) = r(t) Re(a X(omega) e^{-i omega t}),   r = synthesis.ramp_factor (half cosine).

Nothing of the kernel is called; only the model's arrays are read (rigid-body + A_inf mass
matrix, linear damping matrix, radiation state space A_r, B_r, C_r) and the config's
geometry. Actuators are idle (zero stroke, keel damper off), as in a plain regular run.

Generalised coordinates q = (X, Z, theta): CoG surge, heave from rest, pitch. The keel pin
is at p = (X - L2 sin theta, L1 + L2 + Z - L2 cos theta), the anchor pin at the origin.

Tethers
- "elastic": massless spring-dashpot, T = max(0, k (r - L0) + c_ax r') while r > L0
  (T = 0 otherwise), k = EA/L1, L0 = L1 - T_eq/k, c_ax = 2 zeta sqrt(k (m + A33_inf)),
  applied along the tether at the keel pin. State (q, q', x_r).
- "rigid": MINIMAL COORDINATES phi = (theta1, theta2) (not the kernel's Lagrange
  multiplier with Baumgarte stabilisation): X = L1 sin th1 + L2 sin th2,
  Z = L1 (cos th1 - 1) + L2 (cos th2 - 1), theta = th2, so the constraint holds exactly.
  With J = dq/dphi, (J^T M J) phi'' = J^T (Q - M J' phi'); the tension is recovered from
  the constraint force F_c = M q'' - Q as T = -(F_c . p)/|p| (pin force components),
  which is negative when the link pushes. State (phi, phi', x_r).
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.hydro import database
from tether_env.waves.synthesis import ramp_factor

RTOL = 1e-6
ATOL = 1e-9
RECORD_DT = 0.005  # s, target spacing of the records (the kernel's run_regular uses the same)


class _Floater:
    """Plain-Python model of one floater: forces of the state (SI units)."""

    def __init__(self, cfg: FloaterConfig, model: FloaterModel, db, omega: float,
                 amplitude: float, ramp: float):
        self.l1 = cfg.tether.length
        self.l2 = cfg.cog_height
        self.kg = cfg.cog_height
        self.draft = cfg.draft
        self.rhog = cfg.rho * cfg.g
        self.weight = cfg.mass * cfg.g
        self.t_eq = cfg.buoyancy - cfg.weight
        self.k = cfg.tether.axial_stiffness / self.l1
        self.l0 = self.l1 - self.t_eq / self.k
        self.mass = np.array(model.mass_matrix, float)
        self.minv = np.linalg.inv(self.mass)
        self.c_ax = 2.0 * cfg.tether.axial_damping_ratio * math.sqrt(self.k * self.mass[1, 1])
        self.damp = np.array(model.damping.matrix, float)
        self.ar = np.array(model.rad_a, float)
        self.br = np.array(model.rad_b, float)
        self.cr = np.array(model.rad_c, float)
        self.nr = self.ar.shape[0]
        # hull: coaxial cylinders from the keel up
        heights = [s.height for s in cfg.sections]
        dias = [s.diameter for s in cfg.sections]
        self.z_lo = np.concatenate([[0.0], np.cumsum(heights)[:-1]]).tolist()
        self.z_hi = np.cumsum(heights).tolist()
        self.area = [math.pi * d * d / 4.0 for d in dias]
        self.iwp = [math.pi * d ** 4 / 64.0 for d in dias]
        self.hull_height = float(sum(heights))
        # regular wave: F = r(t) Re(a X e^{-i w t}) = r (Re(aX) cos wt + Im(aX) sin wt)
        ax = amplitude * np.asarray(db.interp_excitation(np.array([omega])))[0]
        self.f_cos = ax.real.tolist()
        self.f_sin = ax.imag.tolist()
        self.omega = float(omega)
        self.ramp = float(ramp)

    # --- loads -----------------------------------------------------------------------
    def wave(self, t: float):
        r = float(ramp_factor(t, self.ramp)) if t < self.ramp else 1.0
        c, s = math.cos(self.omega * t), math.sin(self.omega * t)
        return [r * (self.f_cos[i] * c + self.f_sin[i] * s) for i in range(3)]

    def buoyancy(self, z: float, th: float):
        """Vertical buoyancy (N) and its pitch moment about the CoG (N m), wall-sided.

        The keel is at -draft + z + KG (1 - cos th) relative to the still-water level; the
        wetted length along the axis is its depth over cos th; the restoring arm is
        GZ = sin th (KB + BM (1 + tan^2 th / 2) - KG), BM = I_wp / V of the section cut by
        the waterline.
        """
        c = math.cos(th)
        keel = -self.draft + z + self.kg * (1.0 - c)
        d = min(max(-keel / c, 1e-9), self.hull_height)
        vol = 0.0
        first_moment = 0.0
        iwp = self.iwp[-1]
        for lo, hi, a, i_s in zip(self.z_lo, self.z_hi, self.area, self.iwp, strict=True):
            wet = min(max(d - lo, 0.0), hi - lo)
            vol += a * wet
            first_moment += a * wet * (lo + 0.5 * wet)
            if lo <= d < hi:
                iwp = i_s
        kb = first_moment / vol
        bm = iwp / vol
        tn = math.tan(th)
        gz = math.sin(th) * (kb + bm * (1.0 + 0.5 * tn * tn) - self.kg)
        fb = self.rhog * vol
        return fb, -fb * gz

    def generalised_force(self, t, q, v, xr):
        """Q(q, q', x_r, t) without the tether: wave + hydrostatics + gravity - damping -
        radiation memory, (3,) in N, N, N m."""
        f = self.wave(t)
        fb, mhs = self.buoyancy(q[1], q[2])
        f[1] += fb - self.weight
        f[2] += mhs
        dv = self.damp @ v
        q_out = np.array(f) - dv
        if self.nr:
            q_out -= self.cr @ xr
        return q_out

    def pin(self, q, v):
        sn, cs = math.sin(q[2]), math.cos(q[2])
        px = q[0] - self.l2 * sn
        pz = self.l1 + self.l2 + q[1] - self.l2 * cs
        vpx = v[0] - self.l2 * cs * v[2]
        vpz = v[1] + self.l2 * sn * v[2]
        return px, pz, vpx, vpz

    def elastic_tension(self, q, v):
        px, pz, vpx, vpz = self.pin(q, v)
        r = math.hypot(px, pz)
        tension = 0.0
        if r > self.l0:
            rdot = (px * vpx + pz * vpz) / r
            tension = max(self.k * (r - self.l0) + self.c_ax * rdot, 0.0)
        return tension, px, pz, r

    # --- elastic tether: y = (q, q', x_r) ----------------------------------------------
    def rhs_elastic(self, t, y):
        q, v, xr = y[0:3], y[3:6], y[6:]
        qf = self.generalised_force(t, q, v, xr)
        tension, px, pz, r = self.elastic_tension(q, v)
        fx, fz = -tension * px / r, -tension * pz / r
        sn, cs = math.sin(q[2]), math.cos(q[2])
        qf[0] += fx
        qf[1] += fz
        qf[2] += -self.l2 * cs * fx + self.l2 * sn * fz  # f . dp/dtheta
        dy = np.empty_like(y)
        dy[0:3] = v
        dy[3:6] = self.minv @ qf
        if self.nr:
            dy[6:] = self.ar @ xr + self.br @ v
        return dy

    def channels_elastic(self, y):
        q, v = y[0:3], y[3:6]
        tension, px, pz, _ = self.elastic_tension(q, v)
        return q[2], q[0], q[1], math.atan2(px, pz), tension

    # --- rigid tether, minimal coordinates: y = (th1, th2, th1', th2', x_r) ------------
    def _rigid_kinematics(self, y):
        th1, th2, w1, w2 = y[0], y[1], y[2], y[3]
        s1, c1, s2, c2 = math.sin(th1), math.cos(th1), math.sin(th2), math.cos(th2)
        l1, l2 = self.l1, self.l2
        q = np.array([l1 * s1 + l2 * s2, l1 * (c1 - 1.0) + l2 * (c2 - 1.0), th2])
        jac = np.array([[l1 * c1, l2 * c2], [-l1 * s1, -l2 * s2], [0.0, 1.0]])
        v = jac @ np.array([w1, w2])
        jdot_w = np.array([-l1 * s1 * w1 * w1 - l2 * s2 * w2 * w2,
                           -l1 * c1 * w1 * w1 - l2 * c2 * w2 * w2, 0.0])
        return q, v, jac, jdot_w, s1, c1

    def _rigid_accel(self, t, y):
        q, v, jac, jdot_w, s1, c1 = self._rigid_kinematics(y)
        xr = y[4:]
        qf = self.generalised_force(t, q, v, xr)
        m_red = jac.T @ self.mass @ jac
        rhs = jac.T @ (qf - self.mass @ jdot_w)
        phidd = np.linalg.solve(m_red, rhs)
        return phidd, q, v, jac, jdot_w, qf, s1, c1, xr

    def rhs_rigid(self, t, y):
        phidd, q, v, jac, jdot_w, qf, s1, c1, xr = self._rigid_accel(t, y)
        dy = np.empty_like(y)
        dy[0], dy[1] = y[2], y[3]
        dy[2], dy[3] = phidd[0], phidd[1]
        if self.nr:
            dy[4:] = self.ar @ xr + self.br @ v
        return dy

    def channels_rigid(self, t, y):
        phidd, q, v, jac, jdot_w, qf, s1, c1, _ = self._rigid_accel(t, y)
        qdd = jac @ phidd + jdot_w
        fc = self.mass @ qdd - qf  # constraint force (generalised) = pin force mapped
        tension = -(fc[0] * s1 + fc[1] * c1)  # p/|p| = (sin th1, cos th1)
        return q[2], q[0], q[1], y[0], tension


def record_times(model: FloaterModel, duration: float, record_dt: float = RECORD_DT):
    """The instants (s) at which the kernel's run_regular records its channels: every
    `every` steps of model.dt from t = 0, n_steps // every samples."""
    every = max(1, int(round(record_dt / model.dt)))
    n_steps = int(round(duration / model.dt))
    return np.arange(n_steps // every) * every * model.dt


def reference_regular(cfg: FloaterConfig, omega: float, amplitude: float, duration: float,
                      tether: str = "elastic", model: FloaterModel | None = None,
                      ramp: float = 10.0, pitch0: float = 0.0, t_eval=None,
                      rtol: float = RTOL, atol: float = ATOL, db=None):
    """Integrate one floater in the regular wave a cos(omega t) with solve_ivp (RK45).

    omega rad/s, amplitude m, duration s, ramp s (half-cosine), pitch0 rad: the initial
    pitch-mode perturbation (theta2 = pitch0, theta1 = lambda pitch0, at rest otherwise;
    run_regular seeds the same). `model` (default build_model(cfg, tether)) supplies the
    mass, damping and radiation arrays; `t_eval` defaults to the kernel's record instants.

    Returns (t (n_t,) s, channels (n_t, 5): pitch rad, surge m, heave m, tether angle rad,
    tension N, wall time s of the integration).
    """
    if tether not in ("elastic", "rigid"):
        raise ValueError(f"reference tether must be 'elastic' or 'rigid', got {tether!r}")
    model = model or build_model(cfg, tether=tether)
    if model.ablation != "full":
        raise ValueError(f"the reference implements the full model only, not {model.ablation!r}")
    db = db if db is not None else database.load_for(cfg)
    fl = _Floater(cfg, model, db, omega, amplitude, ramp)
    t = record_times(model, duration) if t_eval is None else np.asarray(t_eval, float)
    lam = model.pitch_motion_ratio
    th1, th2 = lam * pitch0, pitch0
    nr = fl.nr
    if tether == "elastic":
        y0 = np.zeros(6 + nr)
        y0[0] = fl.l1 * math.sin(th1) + fl.l2 * math.sin(th2)
        y0[1] = fl.l1 * (math.cos(th1) - 1.0) + fl.l2 * (math.cos(th2) - 1.0)
        y0[2] = th2
        fun = fl.rhs_elastic
    else:
        y0 = np.zeros(4 + nr)
        y0[0], y0[1] = th1, th2
        fun = fl.rhs_rigid
    t_end = float(max(t[-1], 0.0)) if t.size else 0.0
    wall0 = time.perf_counter()
    sol = solve_ivp(fun, (0.0, t_end), y0, method="RK45", t_eval=t, rtol=rtol, atol=atol)
    wall = time.perf_counter() - wall0
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    ys = sol.y.T
    if tether == "elastic":
        channels = np.array([fl.channels_elastic(y) for y in ys])
    else:
        channels = np.array([fl.channels_rigid(ti, y) for ti, y in zip(t, ys, strict=True)])
    return t, channels, wall

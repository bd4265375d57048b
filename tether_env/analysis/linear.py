"""The simulator's equations linearised about rest, in the frequency domain: RAOs.

Degrees of freedom are those of the kernel (`tether_env.dynamics.kernel.rhs`): CoG surge X,
heave Z (from rest) and pitch theta2, x = (X, Z, theta2). For a wave eta = a cos(w t) at
x = 0 every quantity is q(t) = Re(a Q(w) e^{-i w t}) (Capytaine's convention, as the
excitation), and the complex response per unit wave amplitude solves

    [-w^2 M(w) - i w (C + B(w)) + K] X(w) = F_exc(w)

with
- M: rigid-body mass plus added mass, the full 3x3 matrix (A15 included);
- C: the linear damping the time domain uses (`fit_linear_damping`, fitted so that C plus
  radiation gives the configured modal ratios);
- radiation, as the time domain represents it (`radiation`):
  "memory"   A(inf) in M and the fitted state space (a_r, b_r, c_r) of the FloaterModel,
             whose transfer is conj(K^(i w)) = B_fit(w) - i w (A_fit(w) - A(inf));
  "constant" A(w_ref), B(w_ref) at the pitch natural frequency (the FloaterModel's);
  "bem"      A(w), B(w) interpolated from the hydro database (what the state space fits);
- K: the exact linearisation of the kernel's forces about rest,
      K_XX = T/L1,  K_X0 = K_0X = -T L2/L1,  K_00 = T L2 + T L2^2/L1 + dM_hs/d0,
      K_ZZ = k_ax + rho g A_w (in every ablation: nc keeps the still-water restoring),
  with T = T_eq = F_B0 - m g the exact static tension of the geometry (0.3 % off the
  nominal pretension for the SPM buoy), k_ax = EA/L1 the line's axial stiffness and the
  hydrostatic derivatives taken from the kernel's own hydrostatics (central differences).
The tether line's axial damping c_ax damps heave. Output channels:
    pitch theta2 (rad/m), surge X (m/m), heave Z (m/m),
    tether angle theta1 = (X - L2 theta2)/L1 (rad/m),
    dynamic tension at the anchor dT = k_ax Z - i w c_ax Z (N/m).
A rigid tether locks heave to first order (Z = 0) and its tension is the heave equation's
constraint force, dT = F_z - Z_zX X - Z_z0 theta2 (the cross terms vanish for axisymmetric
hulls). The lumped line is treated as the massless elastic line (its mass, 1e-3 of the
floater's for the built-ins, is neglected here). The linear-mooring ablations have the same
linearisation as the full model (lm = full, lmnc = nc), which is the point of them.

Heave is of second order in the angles in the time domain (physics.md section 2): its
first-harmonic response is this linear one, but the total heave is dominated by 2 w.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics import kernel
from tether_env.dynamics import layout as L
from tether_env.dynamics.model import FloaterModel, build_model
from tether_env.errors import ConfigError, WaveError
from tether_env.hydro import database

CHANNELS = ("pitch", "surge", "heave", "tether_angle", "tension")
UNITS = {"pitch": "rad/m", "surge": "m/m", "heave": "m/m", "tether_angle": "rad/m",
         "tension": "N/m", "omega": "rad/s"}
RADIATION = ("memory", "constant", "bem")
_FD_STEP = 1e-6  # m and rad, central differences of the kernel's hydrostatics


@dataclass(frozen=True)
class LinearModel:
    """Linearised floater-tether system about rest (see the module docstring); SI units."""

    cfg: FloaterConfig
    tether: str
    ablation: str
    radiation: str  # "memory" | "constant" | "bem"
    mass: np.ndarray  # (3, 3) kg | kg m | kg m^2: rigid + A(inf) (memory), + A(w_ref)
    # (constant), rigid body only (bem: A(w) is added per frequency)
    damping: np.ndarray  # (3, 3) frequency-independent damping (linear fit, + B(w_ref))
    stiffness: np.ndarray  # (3, 3) N/m | N | N m/rad in (X, Z, theta2)
    rad_a: np.ndarray  # (n_r, n_r) 1/s, state-space radiation (memory only, else empty)
    rad_b: np.ndarray  # (n_r, 3)
    rad_c: np.ndarray  # (3, n_r)
    db: database.HydroDatabase
    l1: float  # m
    l2: float  # m
    t_eq: float  # N, static tension
    k_axial: float  # N/m, EA/L1 (inf for the rigid tether)
    c_axial: float  # N s/m
    pitch_hydrostatic_heave: float  # N m/(rad m): d K_00 / dZ (0 with frozen hydrostatics)
    pitch_frequency: float  # rad/s, coupled linear pitch mode (modes.coupled_modes)
    surge_frequency: float  # rad/s, coupled linear surge mode
    pitch_motion_ratio: float  # lambda = theta1/theta2 of the pitch mode

    @property
    def rigid(self) -> bool:
        return self.tether == "rigid"

    @property
    def tether_stiffness_per_tension(self) -> np.ndarray:
        """d K / d T in (X, theta2), 1/m | - | m: how tension enters the restoring."""
        l1, l2 = self.l1, self.l2
        return np.array([[1.0 / l1, -l2 / l1], [-l2 / l1, l2 + l2 * l2 / l1]])

    # --- frequency-dependent parts ------------------------------------------------------
    def radiation_impedance(self, omega) -> np.ndarray:
        """Radiation force per unit displacement beyond M and C, (n, 3, 3) complex:
        F_rad = -Z_rad X (memory: -i w conj(K^(i w)) ; bem: -w^2 (A(w)) - i w B(w))."""
        w = np.atleast_1d(np.asarray(omega, float))
        out = np.zeros((w.size, 3, 3), complex)
        if self.radiation == "memory" and self.rad_a.size:
            eye = np.eye(self.rad_a.shape[0])
            for i, wi in enumerate(w):
                # x_r' = a_r x_r + b_r v, v = -i w X  ->  x_r = (-i w - a_r)^-1 b_r (-i w X)
                x_r = np.linalg.solve(-1j * wi * eye - self.rad_a, self.rad_b)
                out[i] = -1j * wi * (self.rad_c @ x_r)
        elif self.radiation == "bem":
            for i, wi in enumerate(w):
                out[i] = (-wi**2 * self.db.interp_added_mass(wi)
                          - 1j * wi * self.db.interp_damping(wi))
        return out

    def impedance(self, omega) -> np.ndarray:
        """Z(w) = -w^2 M - i w C + K + Z_rad(w), (n, 3, 3) complex (N/m | N | N m)."""
        w = np.atleast_1d(np.asarray(omega, float))
        z = (-w[:, None, None] ** 2 * self.mass - 1j * w[:, None, None] * self.damping
             + self.stiffness)
        return z + self.radiation_impedance(w)

    def excitation(self, omega) -> np.ndarray:
        """F_exc(w) per unit wave amplitude, (n, 3) complex (N/m, N/m, N m/m)."""
        return np.asarray(self.db.interp_excitation(np.atleast_1d(omega)), complex)

    def dofs(self, omega) -> np.ndarray:
        """Complex response (X, Z, theta2) per unit wave amplitude, (n, 3)."""
        w = np.atleast_1d(np.asarray(omega, float))
        z = self.impedance(w)
        f = self.excitation(w)
        out = np.zeros((w.size, 3), complex)
        for i in range(w.size):
            if self.rigid:
                sel = [0, 2]
                out[i, sel] = np.linalg.solve(z[i][np.ix_(sel, sel)], f[i, sel])
            else:
                out[i] = np.linalg.solve(z[i], f[i])
        return out

    def response(self, omega) -> dict[str, np.ndarray]:
        """Complex RAO per channel (see CHANNELS, UNITS), each (n,)."""
        w = np.atleast_1d(np.asarray(omega, float))
        x = self.dofs(w)
        if self.rigid:
            z = self.impedance(w)
            f = self.excitation(w)
            tension = f[:, 1] - z[:, 1, 0] * x[:, 0] - z[:, 1, 2] * x[:, 2]
        else:
            tension = (self.k_axial - 1j * w * self.c_axial) * x[:, 1]
        return {"pitch": x[:, 2], "surge": x[:, 0], "heave": x[:, 1],
                "tether_angle": (x[:, 0] - self.l2 * x[:, 2]) / self.l1, "tension": tension}

    def tension_response(self, omega) -> np.ndarray:
        """R_T(w): dynamic tension per unit wave amplitude (N/m), complex, (n,)."""
        return self.response(omega)["tension"]

    def heave_response(self, omega) -> np.ndarray:
        """R_Z(w): heave per unit wave amplitude (m/m), complex, (n,)."""
        return self.dofs(omega)[:, 1]


def hydrostatic_derivatives(model: FloaterModel) -> dict[str, float]:
    """Linear hydrostatic coefficients of the kernel's own hydrostatics at rest (central
    differences): heave stiffness rho g A_w (N/m), pitch stiffness F_B0 GM0 (N m/rad) and
    d(pitch stiffness)/dZ (N m/(rad m)); frozen hydrostatics give rho g A_w, F_B0 GM0, 0."""
    p, h = model.params, _FD_STEP
    args = (p, model.section_bounds, model.section_areas, model.section_inertias,
            model.hydrostatics_code)

    def moment(z, th):
        return kernel.hydrostatics(z, th, *args)[1]

    kzz = -(kernel.hydrostatics(h, 0.0, *args)[0] - kernel.hydrostatics(-h, 0.0, *args)[0]) / (
        2 * h)
    ktt = -(moment(0.0, h) - moment(0.0, -h)) / (2 * h)
    hh = 1e-4  # m: d K_00 / dZ from pitch stiffness at +-0.1 mm of heave
    kt_up = -(moment(hh, h) - moment(hh, -h)) / (2 * h)
    kt_dn = -(moment(-hh, h) - moment(-hh, -h)) / (2 * h)
    return {"heave": float(kzz), "pitch": float(ktt),
            "pitch_per_heave": float((kt_up - kt_dn) / (2 * hh))}


MORISON_AMPLITUDE = 0.02  # rad: pitch amplitude of the Morison drag's equivalent damping


def morison_damping(model: FloaterModel, amplitude: float = MORISON_AMPLITUDE) -> np.ndarray:
    """Equivalent linear damping (3, 3) of the hull strips' Morison drag in the pitch mode
    at pitch amplitude `amplitude` (rad): per strip c = 8/(3 pi) k |v| (Borgman), v the
    strip's normal velocity amplitude in the mode, acting on the strip's normal motion
    X + arm theta2 (arm = strip height - L2). Zero without strips."""
    out = np.zeros((3, 3))
    if not model.n_strips:
        return out
    cfg = model.cfg
    x_cog = cfg.tether.length * model.pitch_motion_ratio + cfg.cog_height
    arms = model.strip_heights - cfg.cog_height
    c = 8 / (3 * np.pi) * model.strip_drag * np.abs(x_cog + arms) * model.pitch_frequency * (
        amplitude)
    out[0, 0] = np.sum(c)
    out[0, 2] = out[2, 0] = np.sum(c * arms)
    out[2, 2] = np.sum(c * arms**2)
    return out


def linear_model(cfg: FloaterConfig | None = None, tether: str = "elastic",
                 ablation: str = "full", radiation: str = "memory",
                 model: FloaterModel | None = None, db=None,
                 morison_amplitude: float = MORISON_AMPLITUDE) -> LinearModel:
    """The linearisation of `model` (default: build_model(cfg, tether, ablation, radiation
    = "memory" or "constant")). radiation "bem" keeps the model's linear damping and takes
    A(w), B(w) from the database instead of the state space. With Morison hull drag
    (damping.model: morison) its equivalent linear damping at pitch amplitude
    `morison_amplitude` (rad) stands in for the drag (`morison_damping`)."""
    if radiation not in RADIATION:
        raise ConfigError(f"unknown radiation {radiation!r}: choose from {', '.join(RADIATION)}")
    if model is None:
        if cfg is None:
            raise ConfigError("linear_model needs a floater config or a FloaterModel")
        model = build_model(cfg, tether=tether, ablation=ablation,
                            radiation="constant" if radiation == "constant" else "memory")
    elif radiation != "bem" and radiation != model.radiation:
        raise ConfigError(f"radiation {radiation!r} differs from the model's "
                          f"{model.radiation!r}")
    cfg = model.cfg
    db = db if db is not None else database.load_for(cfg)
    p = model.params
    t_eq, l1, l2 = float(p[L.P_TEQ]), float(p[L.P_L1]), float(p[L.P_L2])
    k_ax, c_ax = float(p[L.P_K]), float(p[L.P_CAX])
    hs = hydrostatic_derivatives(model)
    stiffness = np.zeros((3, 3))
    stiffness[0, 0] = t_eq / l1
    stiffness[0, 2] = stiffness[2, 0] = -t_eq * l2 / l1
    stiffness[2, 2] = t_eq * l2 + t_eq * l2**2 / l1 + hs["pitch"]
    stiffness[1, 1] = (0.0 if model.tether == "rigid" else k_ax) + hs["heave"]
    mass = np.array(model.mass_matrix, float)
    damping = np.array(model.damping.matrix, float) + morison_damping(model, morison_amplitude)
    rad = (model.rad_a, model.rad_b, model.rad_c)
    if radiation == "bem":
        if model.radiation == "constant":
            raise ConfigError("radiation 'bem' needs a model built with radiation='memory'")
        mass = np.diag([cfg.mass, cfg.mass, cfg.pitch_inertia])
        rad = (np.zeros((0, 0)), np.zeros((0, 3)), np.zeros((3, 0)))
    from tether_env.dynamics.modes import coupled_modes

    pitch, surge = coupled_modes(cfg, db)
    return LinearModel(
        cfg=cfg, tether=model.tether, ablation=model.ablation, radiation=radiation,
        mass=mass, damping=damping, stiffness=stiffness,
        rad_a=np.asarray(rad[0], float), rad_b=np.asarray(rad[1], float),
        rad_c=np.asarray(rad[2], float), db=db, l1=l1, l2=l2, t_eq=t_eq,
        k_axial=np.inf if model.tether == "rigid" else k_ax, c_axial=c_ax,
        pitch_hydrostatic_heave=hs["pitch_per_heave"],
        pitch_frequency=float(model.pitch_frequency), surge_frequency=float(surge.omega),
        pitch_motion_ratio=float(model.pitch_motion_ratio))


def check_omegas(lin: LinearModel, omega) -> np.ndarray:
    """Frequencies (rad/s) as an array, all positive and inside the hydro database's grid
    (outside it the excitation is unknown): WaveError otherwise."""
    w = np.atleast_1d(np.asarray(omega, float))
    lo, hi = float(lin.db.omega[0]), float(lin.db.omega[-1])
    if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise WaveError("wave frequencies must be positive numbers (rad/s)")
    if w.min() < lo * (1 - 1e-9) or w.max() > hi * (1 + 1e-9):
        raise WaveError(f"wave frequencies {w.min():g}..{w.max():g} rad/s leave the hydro "
                        f"database's band {lo:g}..{hi:g} rad/s (no excitation is known there)")
    return w


def rao(lin: LinearModel, omega) -> dict:
    """{'omega', channel: |RAO|, 'phase': {channel: arg RAO (rad, e^{-i w t} convention:
    q = a |Q| cos(w t - arg Q))}} over `omega` (rad/s)."""
    w = check_omegas(lin, omega)
    resp = lin.response(w)
    out = {"omega": w}
    out.update({ch: np.abs(resp[ch]) for ch in CHANNELS})
    out["phase"] = {ch: np.angle(resp[ch]) for ch in CHANNELS}
    return out

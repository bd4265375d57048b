"""Linear damping fitted to target modal damping ratios (the paper's choice, physics.md sec. 5).

The pitch- and surge-dominant modes of the linearised (X, theta) model (full added-mass
matrix at each mode's own frequency) get the configured fractions of critical damping, less
what radiation damping already gives them; the two modes are left uncoupled by the
damping. Heave gets its ratio on the hydrostatic heave stiffness rho g A_w.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.dynamics.modes import _stiffness_matrix, coupled_modes, mass_matrix
from tether_env.hydro.database import HydroDatabase


@dataclass(frozen=True)
class LinearDamping:
    """Damping matrix in (X, Z, theta) and how it was obtained."""

    matrix: np.ndarray  # (3, 3): N s/m, N s, N m s/rad
    mode_frequencies: tuple[float, float]  # rad/s, (pitch-dominant, surge-dominant)
    target_ratios: tuple[float, float]  # fractions of critical
    radiation_ratios: tuple[float, float]  # fractions of critical already from B(omega_i)


def _mode_shape(cfg, db, omega):
    """Eigenvector (X, theta) of the mode nearest omega, with M at A(omega)."""
    m = mass_matrix(cfg, db.interp_added_mass(omega))
    w2, vecs = np.linalg.eig(np.linalg.solve(m, _stiffness_matrix(cfg)))
    i = int(np.argmin(abs(np.sqrt(abs(w2.real)) - omega)))
    return vecs[:, i].real, m


def fit_linear_damping(cfg: FloaterConfig, db: HydroDatabase, include_radiation: bool = True,
                       targets: tuple[float, float] | None = None) -> LinearDamping:
    """Damping matrix giving the configured pitch/surge/heave ratios of critical damping
    (or `targets` = (pitch, surge) ratios, used by `calibrate` to correct the fit)."""
    pitch, surge = coupled_modes(cfg, db)
    omegas = (pitch.omega, surge.omega)
    wanted = (cfg.damping.pitch_ratio, cfg.damping.surge_ratio)
    targets = targets or wanted
    shapes, rad, rows, rhs = [], [], [], []
    for w, zeta in zip(omegas, targets, strict=True):
        phi, m = _mode_shape(cfg, db, w)
        modal_mass = phi @ m @ phi
        b = db.interp_damping(w)[np.ix_([0, 2], [0, 2])]
        z_rad = float(phi @ b @ phi / (2 * w * modal_mass)) if include_radiation else 0.0
        rad.append(z_rad)
        shapes.append(phi)
        # phi^T C phi = 2 zeta w (phi^T M phi) for C = [[c11, c15], [c15, c55]]
        rows.append([phi[0] ** 2, 2 * phi[0] * phi[1], phi[1] ** 2])
        rhs.append(2 * max(zeta - z_rad, 0.0) * w * modal_mass)
    p1, p2 = shapes
    rows.append([p1[0] * p2[0], p1[0] * p2[1] + p1[1] * p2[0], p1[1] * p2[1]])
    rhs.append(0.0)
    c11, c15, c55 = np.linalg.solve(np.array(rows), np.array(rhs))
    a33 = db.interp_added_mass(pitch.omega)[1, 1]
    c33 = 2 * cfg.damping.heave_ratio * np.sqrt(
        cfg.rho * cfg.g * cfg.waterplane_area * (cfg.mass + a33))
    matrix = np.array([[c11, 0.0, c15], [0.0, c33, 0.0], [c15, 0.0, c55]])
    return LinearDamping(matrix, omegas, wanted, tuple(rad))


def morison_equivalent_ratio(model, amplitude: float) -> float:
    """Equivalent linear damping ratio of the pitch mode from the hull strips' Morison drag
    at pitch amplitude `amplitude` (rad): per strip c_eq = 8/(3 pi) k |v|, v the strip's
    normal velocity amplitude in the mode (Borgman's energy equivalence)."""
    cfg = model.cfg
    lam, w = model.pitch_motion_ratio, model.pitch_frequency
    # mode shape per unit pitch: X = L1 lambda + L2 (CoG), strip normal displacement X + arm
    x_cog = cfg.tether.length * lam + cfg.cog_height
    arms = model.strip_heights - cfg.cog_height
    disp = x_cog + arms
    c_modal = float(np.sum(8 / (3 * np.pi) * model.strip_drag * np.abs(disp) * w * amplitude
                           * disp**2))
    phi = np.array([x_cog, 0.0, 1.0])
    modal_mass = float(phi @ model.mass_matrix @ phi)
    return c_modal / (2 * w * modal_mass)


def linear_modal_ratios(mass, damping, stiffness, rad_a, rad_b, rad_c) -> dict:
    """Damped modes of the linearised floater as the time domain integrates it: mass
    (rigid + A_inf), linear damping, stiffness (3x3 in X, Z, theta) and the radiation state
    space. Returns {"pitch": (omega rad/s, ratio), "surge": (...)} for the two modes with
    the most pitch and the most surge (per unit generalised displacement)."""
    n_r = rad_a.shape[0]
    minv = np.linalg.inv(mass)
    a = np.zeros((6 + n_r, 6 + n_r))
    a[0:3, 3:6] = np.eye(3)
    a[3:6, 0:3] = -minv @ stiffness
    a[3:6, 3:6] = -minv @ damping
    a[3:6, 6:] = -minv @ rad_c
    a[6:, 3:6] = rad_b
    a[6:, 6:] = rad_a
    lam, vec = np.linalg.eig(a)
    keep = lam.imag > 1e-6
    lam, vec = lam[keep], vec[:, keep]
    out = {}
    for name, dof in (("pitch", 2), ("surge", 0)):
        share = np.abs(vec[dof]) / np.linalg.norm(np.abs(vec[:3]), axis=0)
        i = int(np.argmax(share))
        out[name] = (float(abs(lam[i])), float(-lam[i].real / abs(lam[i])))
    return out


def calibrate(cfg: FloaterConfig, db: HydroDatabase, mass, stiffness, rad_a, rad_b, rad_c,
              extra: np.ndarray | None = None, iterations: int = 3) -> LinearDamping:
    """Fit the linear damping, then correct its targets until the time-domain linear model
    (A_inf and the radiation state space, not A(w) and B(w)) has the configured ratios."""
    extra = np.zeros((3, 3)) if extra is None else extra
    wanted = np.array([cfg.damping.pitch_ratio, cfg.damping.surge_ratio])
    targets = wanted.copy()
    fit = fit_linear_damping(cfg, db)
    for _ in range(iterations):
        got = linear_modal_ratios(mass, fit.matrix + extra, stiffness, rad_a, rad_b, rad_c)
        achieved = np.array([got["pitch"][1], got["surge"][1]])
        targets = targets + (wanted - achieved)
        fit = fit_linear_damping(cfg, db, targets=(float(targets[0]), float(targets[1])))
    return fit

"""Linear modes of the floater-tether pendulum (physics.md section 3).

`closed_form_modes` is the paper's two-mode formula (no surge-pitch added-mass coupling);
`coupled_modes` solves the same linearisation with the full added-mass matrix (A15 included),
which is what the simulator integrates. Added mass is taken at each mode's own frequency.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.hydro.database import HydroDatabase


@dataclass(frozen=True)
class Mode:
    """One linear mode: frequency (rad/s), motion ratio lambda = theta1/theta2 (-)."""

    omega: float
    motion_ratio: float
    surge_added_mass: float  # kg, A11 at omega
    pitch_added_inertia: float  # kg m^2, A55 at omega


def restoring(cfg: FloaterConfig) -> float:
    """K = T0 L2 + F_B0 GM0, N m/rad."""
    return cfg.tether.pretension * cfg.cog_height + cfg.buoyancy * cfg.gm0


def motion_ratio(cfg: FloaterConfig, omega: float, m_x: float) -> float:
    """lambda(omega) = omega^2 M_x L2 / (T0 - omega^2 M_x L1)."""
    t0, l1, l2 = cfg.tether.pretension, cfg.tether.length, cfg.cog_height
    return omega**2 * m_x * l2 / (t0 - omega**2 * m_x * l1)


def closed_form_frequencies(cfg: FloaterConfig, m_x: float, j: float) -> tuple[float, float]:
    """(omega1, omega2) in rad/s from A w^4 - B w^2 + C = 0 for given M_x (kg) and J (kg m^2)."""
    t0, l1, l2 = cfg.tether.pretension, cfg.tether.length, cfg.cog_height
    k = restoring(cfg)
    a = m_x * j * l1
    b = t0 * j + m_x * l1 * k + m_x * t0 * l2**2
    c = t0 * k
    root = np.sqrt(b * b - 4 * a * c)
    return float(np.sqrt((b + root) / (2 * a))), float(np.sqrt((b - root) / (2 * a)))


def _stiffness_matrix(cfg: FloaterConfig) -> np.ndarray:
    """Linear stiffness in (X, theta2): tether at constant T0 plus hydrostatics."""
    t0, l1, l2 = cfg.tether.pretension, cfg.tether.length, cfg.cog_height
    return np.array([[t0 / l1, -t0 * l2 / l1],
                     [-t0 * l2 / l1, restoring(cfg) + t0 * l2**2 / l1]])


def mass_matrix(cfg: FloaterConfig, added: np.ndarray, coupled: bool = True) -> np.ndarray:
    """Mass matrix in (X, theta2) from the 3x3 added mass (surge, heave, pitch)."""
    a15 = added[0, 2] if coupled else 0.0
    return np.array([[cfg.mass + added[0, 0], a15], [a15, cfg.pitch_inertia + added[2, 2]]])


def _ratio_from_shape(cfg: FloaterConfig, shape: np.ndarray) -> float:
    x, th2 = shape
    return float((x - cfg.cog_height * th2) / (cfg.tether.length * th2))


def _iterate(db, solve, index, iterations=6):
    """Fixed-point on omega: start without added mass, then take A(omega) of the mode itself."""
    added = np.zeros((3, 3))
    omega, ratio = solve(added, index)
    for _ in range(iterations if db is not None else 0):
        added = db.interp_added_mass(omega)
        omega, ratio = solve(added, index)
    return Mode(omega, ratio, float(added[0, 0]), float(added[2, 2]))


def closed_form_modes(cfg: FloaterConfig, db: HydroDatabase | None) -> tuple[Mode, Mode]:
    """(pitch-dominant, surge-dominant) modes from the paper's closed form."""

    def solve(added, index):
        m_x = cfg.mass + added[0, 0]
        j = cfg.pitch_inertia + added[2, 2]
        w = closed_form_frequencies(cfg, m_x, j)[index]
        return w, motion_ratio(cfg, w, m_x)

    return _iterate(db, solve, 0), _iterate(db, solve, 1)


def coupled_modes(cfg: FloaterConfig, db: HydroDatabase) -> tuple[Mode, Mode]:
    """(pitch-dominant, surge-dominant) modes with the full added-mass matrix (A15 kept)."""
    k = _stiffness_matrix(cfg)

    def solve(added, index):
        w2, vecs = np.linalg.eig(np.linalg.solve(mass_matrix(cfg, added), k))
        order = np.argsort(-w2.real)
        w2, vecs = w2.real[order], vecs.real[:, order]
        return float(np.sqrt(w2[index])), _ratio_from_shape(cfg, vecs[:, index])

    return _iterate(db, solve, 0), _iterate(db, solve, 1)

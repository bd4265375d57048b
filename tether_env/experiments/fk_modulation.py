"""The pitch stiffness modulation of the nonlinear hydrostatics beside the tether's.

Under a regular wave of amplitude a (m) at omega (rad/s), the hydrostatic and Froude-Krylov
pitch moment integrated over the wetted hull (`dynamics.wetted`, the `nonlinear` mode) has
a stiffness -dM/dtheta (N m/rad) that follows the wave. Evaluated with the floater at rest
at the two instants of the cycle where the heave excitation F_z is largest and smallest,
half their difference is the stiffness modulation at omega in phase with F_z (positive:
stiffer while F_z pulls the tension up). The tether's own term is (1 - lambda) L2 a f_z
(physics.md section 2: K1 = a f_z (1 - lambda) L2, lambda the pitch mode's ratio, L2 the
keel-to-CoG lever, f_z = |X_3| the heave excitation per metre of wave).

    python -m tether_env.experiments.fk_modulation [FLOATER OMEGA AMPLITUDE]

prints one JSON object per floater (default: SPM at 9.0 rad/s and TLSPAR at 2 w1, 1 cm).
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np

from tether_env.config.floater import load_floater
from tether_env.dynamics import kernel, wetted
from tether_env.dynamics import layout as L
from tether_env.dynamics.forcing import wave_columns
from tether_env.dynamics.model import build_model
from tether_env.hydro import database
from tether_env.waves.synthesis import regular_components

STEP = 1e-4  # rad, the central difference of dM/dtheta


def stiffness_modulation(floater: str, omega: float | None, amplitude: float) -> dict:
    """{omega (rad/s), amplitude (m), hydrostatic (N m/rad: the modulation in phase with
    F_z), at_fz_max / at_fz_min (N m/rad: -dM/dtheta there), tether (N m/rad), ratio}
    for a built-in floater or YAML path; omega None: twice the pitch frequency."""
    cfg = load_floater(floater)
    model = build_model(cfg, hydrostatics="nonlinear")
    db = database.load_for(cfg)
    w = float(omega) if omega is not None else 2.0 * model.pitch_frequency
    components = regular_components(amplitude, w, db.water_depth, db.g)
    heave = db.interp_excitation(np.array([w]))[0, 1]  # N/m, heave excitation
    p = model.params
    sections = (model.section_bounds, model.section_areas, model.section_inertias)

    def stiffness(t: float) -> float:
        columns = wave_columns(model, components, np.full(4, t), 0.0)  # constant rows

        def moment(theta: float) -> float:
            _, calm = kernel.hydrostatics(0.0, theta, p, *sections, L.HYDRO_PITCHED)
            delta = wetted.wave_delta(0.0, 0.0, math.sin(theta), math.cos(theta), 0.0,
                                      columns, 1.0, 0, cfg.rho * cfg.g, p[L.P_KG],
                                      p[L.P_DRAFT], model.fk_slices, model.fk_grid)
            return calm + delta[2]

        return -(moment(STEP) - moment(-STEP)) / (2.0 * STEP)

    high, low = (stiffness((np.angle(heave) + phase) / w) for phase in (0.0, math.pi))
    hydrostatic = 0.5 * (high - low)
    tether = (1.0 - model.pitch_motion_ratio) * cfg.cog_height * amplitude * abs(heave)
    return {"floater": cfg.name, "omega": w, "amplitude": amplitude,
            "at_fz_max": high, "at_fz_min": low, "hydrostatic": hydrostatic,
            "tether": tether, "ratio": hydrostatic / tether}


def main(argv: list[str]) -> None:
    cases = [(argv[0], float(argv[1]), float(argv[2]))] if argv else \
        [("spm", 9.0, 0.01), ("tlspar", None, 0.01)]
    for floater, omega, amplitude in cases:
        print(json.dumps(stiffness_modulation(floater, omega, amplitude)))


if __name__ == "__main__":
    main(sys.argv[1:])

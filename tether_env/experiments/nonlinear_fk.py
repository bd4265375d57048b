"""What the nonlinear hydrostatics change: the pitch stiffness modulation beside the
tether's, and the sub-harmonic over a grid across the principal tongue.

Under a regular wave of amplitude a (m) at omega (rad/s), the hydrostatic and Froude-Krylov
pitch moment integrated over the wetted hull (`dynamics.wetted`, the `nonlinear` mode) has
a stiffness -dM/dtheta (N m/rad) that follows the wave. Evaluated with the floater at rest
at the two instants of the cycle where the heave excitation F_z is largest and smallest,
half their difference is the stiffness modulation at omega in phase with F_z (positive:
stiffer while F_z pulls the tension up). The tether's own term is (1 - lambda) L2 a f_z
(physics.md section 2: K1 = a f_z (1 - lambda) L2, lambda the pitch mode's ratio, L2 the
keel-to-CoG lever, f_z = |X_3| the heave excitation per metre of wave).

The tongue grid runs regular waves at w / w1 x a (the passive floater, 120 s from the
seeded initial pitch of `run_regular`) with `pitched` and with `nonlinear` hydrostatics and
reports the steady pitch sub-harmonic (rad) of each.

    python -m tether_env.experiments.nonlinear_fk modulation [FLOATER OMEGA AMPLITUDE]
    python -m tether_env.experiments.nonlinear_fk tongue FLOATER RATIOS AMPLITUDES

(RATIOS, AMPLITUDES comma-separated; amplitudes in m) print JSON lines: modulation defaults
to SPM at 9.0 rad/s and TLSPAR at 2 w1, 1 cm.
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
from tether_env.experiments.regular import RegularCase, run_regular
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


def tongue_grid(floater: str, ratios, amplitudes, duration: float = 120.0) -> list[dict]:
    """[{hydrostatics, ratio (w / w1), amplitude (m), subharmonic, harmonic (rad)}] of the
    passive floater for both hydrostatics modes, each grid run as one batch."""
    cfg = load_floater(floater)
    rows = []
    for mode in ("pitched", "nonlinear"):
        model = build_model(cfg, hydrostatics=mode)
        cells = [(r, a) for r in ratios for a in amplitudes]
        cases = [RegularCase(r * model.pitch_frequency, a) for r, a in cells]
        for (r, a), res in zip(cells, run_regular(cfg, cases, duration=duration, model=model),
                               strict=True):
            pitch = res.channels["pitch"]
            rows.append({"hydrostatics": mode, "ratio": r, "amplitude": a,
                         "subharmonic": pitch["subharmonic"], "harmonic": pitch["harmonic"]})
    return rows


def main(argv: list[str]) -> None:
    if argv and argv[0] == "tongue":
        floater, ratios, amplitudes = argv[1], argv[2], argv[3]
        for row in tongue_grid(floater, [float(x) for x in ratios.split(",")],
                               [float(x) for x in amplitudes.split(",")]):
            print(json.dumps(row))
        return
    argv = argv[1:] if argv and argv[0] == "modulation" else argv
    cases = [(argv[0], float(argv[1]), float(argv[2]))] if argv else \
        [("spm", 9.0, 0.01), ("tlspar", None, 0.01)]
    for floater, omega, amplitude in cases:
        print(json.dumps(stiffness_modulation(floater, omega, amplitude)))


if __name__ == "__main__":
    main(sys.argv[1:])

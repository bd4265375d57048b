"""Froude scaling of a hydrodynamic database (`tether_env.config.scaling` for the floater).

With lengths x s and times x s^0.5 at the same density and gravity, an entry coupling degrees
of freedom i and j scales with s to the power of its unit's: added mass s^(3 + r_i + r_j),
radiation damping s^(2.5 + r_i + r_j), hydrostatic stiffness s^(2 + r_i + r_j), excitation per
unit wave amplitude s^(2 + r_i), where r is 0 for surge and heave and 1 for pitch (a moment is
a force times a length, a rotation a length over a length); frequencies scale as s^-0.5. The
excitation's phases are those of the original (the wave number scales as 1/s).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tether_env.config.scaling import check_factor, scaled_name
from tether_env.hydro.database import HydroDatabase

ROTATIONAL = np.array([0.0, 0.0, 1.0])  # r of surge, heave, pitch


def scale_database(db: HydroDatabase, factor: float) -> HydroDatabase:
    """`db` Froude-scaled by `factor` (see the module docstring)."""
    s = check_factor(factor)
    pair = ROTATIONAL[:, None] + ROTATIONAL[None, :]
    single = ROTATIONAL
    attrs = dict(db.attrs or {})
    attrs.update(froude_factor=s, scaled_from=db.floater or "")
    return dataclasses.replace(
        db, omega=db.omega / np.sqrt(s),
        added_mass=db.added_mass * s ** (3.0 + pair),
        radiation_damping=db.radiation_damping * s ** (2.5 + pair),
        froude_krylov=db.froude_krylov * s ** (2.0 + single),
        diffraction=db.diffraction * s ** (2.0 + single),
        hydrostatic_stiffness=db.hydrostatic_stiffness * s ** (2.0 + pair),
        water_depth=db.water_depth * s, draft=db.draft * s, cog_height=db.cog_height * s,
        floater=scaled_name(db.floater, s) if db.floater else "", attrs=attrs)

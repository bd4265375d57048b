"""Froude scaling of a floater configuration: lengths x s, masses x s^3, times x s^0.5.

Gravity and the water's density are kept, so the Froude number and every ratio of inertia,
gravity and hydrostatic forces are those of the original; dimensionless entries (damping
ratios, drag coefficients, segment and panel counts) stay. Viscous (Reynolds) effects do not
scale this way: the drag coefficients are kept as they are, as model tests are read.
"""

from __future__ import annotations

import dataclasses
import math

from tether_env.config.floater import FloaterConfig, validate
from tether_env.config.geometry import Section
from tether_env.errors import ConfigError

MIN_FACTOR, MAX_FACTOR = 1e-3, 1e4  # scale factors a run can take


def check_factor(factor: float) -> float:
    """The scale factor as a float; ConfigError unless finite and within the bounds."""
    try:
        s = float(factor)
    except (TypeError, ValueError):
        raise ConfigError(f"scale factor must be a number, got {factor!r}") from None
    if not (math.isfinite(s) and MIN_FACTOR <= s <= MAX_FACTOR):
        raise ConfigError(f"scale factor must lie within {MIN_FACTOR:g}..{MAX_FACTOR:g}, "
                          f"got {factor!r}")
    return s


def scaled_name(name: str, factor: float) -> str:
    """Name of the floater scaled by `factor` ('spm' x 200 -> 'spm_x200')."""
    return f"{name}_x{factor:g}"


def scale_floater(cfg: FloaterConfig, factor: float, database: str = "") -> FloaterConfig:
    """`cfg` Froude-scaled by `factor` (lengths), named `scaled_name`; its BEM band and
    panels follow, and `database` (a file name or path) is the scaled database it reads."""
    s = check_factor(factor)
    length, mass, time = s, s ** 3, math.sqrt(s)
    t = cfg.tether
    tether = dataclasses.replace(
        t, length=t.length * length, pretension=t.pretension * mass,  # forces scale as masses
        axial_stiffness=t.axial_stiffness * mass, diameter=t.diameter * length,
        mass_per_length=t.mass_per_length * mass / length)
    a = cfg.actuators
    actuators = dataclasses.replace(
        a, tensioner_stroke=a.tensioner_stroke * length,
        tensioner_rate=a.tensioner_rate * length / time,
        tensioner_time_constant=a.tensioner_time_constant * time,
        damper_max=a.damper_max * mass * length ** 2 / time,  # N m s/rad = kg m^2 / s
        damper_time_constant=a.damper_time_constant * time)
    w = cfg.windage
    windage = dataclasses.replace(
        w, area=w.area * length ** 2, height=w.height * length,
        rotor_diameter=w.rotor_diameter * length, hub_height=w.hub_height * length,
        gust_length=w.gust_length * length)
    b = cfg.bem
    bem = dataclasses.replace(b, omega_min=b.omega_min / time, omega_max=b.omega_max / time,
                              panel_size=b.panel_size * length, database=database)
    out = dataclasses.replace(
        cfg, name=scaled_name(cfg.name, s),
        description=f"{cfg.description or cfg.name}, Froude-scaled x{s:g}",
        sections=tuple(Section(diameter=x.diameter * length, height=x.height * length)
                       for x in cfg.sections),
        draft=cfg.draft * length, mass=cfg.mass * mass,
        pitch_inertia=cfg.pitch_inertia * mass * length ** 2,
        cog_height=cfg.cog_height * length, water_depth=cfg.water_depth * length,
        tether=tether, actuators=actuators, windage=windage, bem=bem)
    validate(out)
    return out


def floater_mapping(cfg: FloaterConfig) -> dict:
    """The fields of `cfg` as a plain mapping that `load_floater` reads back (YAML)."""
    data = dataclasses.asdict(cfg)
    data.pop("source", None)
    return data


__all__ = ["check_factor", "floater_mapping", "scale_floater", "scaled_name"]

"""`tether-env info FLOATER`: static properties and linear modes."""

from __future__ import annotations

from tether_env.cli.common import add_floater_args, add_json_flag, emit, floater_from_args
from tether_env.dynamics.modes import closed_form_modes, coupled_modes
from tether_env.hydro import database


def register(sub) -> None:
    p = sub.add_parser("info", help="static properties and linear modes of a floater")
    add_floater_args(p)
    add_json_flag(p)
    p.set_defaults(func=run)


def floater_info(cfg) -> dict:
    """The JSON payload of `info` (SI units, listed in `units`)."""
    db = database.load_for(cfg)
    pitch, surge = closed_form_modes(cfg, db)
    cpitch, csurge = coupled_modes(cfg, db)
    return {
        "floater": cfg.name,
        "source": cfg.source,
        "mass": cfg.mass,
        "displacement": cfg.displacement,
        "buoyancy": cfg.buoyancy,
        "weight": cfg.weight,
        "pretension": cfg.tether.pretension,
        "pretension_from_buoyancy": cfg.buoyancy - cfg.weight,
        "draft": cfg.draft,
        "tether_length": cfg.tether.length,
        "cog_height": cfg.cog_height,
        "gm0": cfg.gm0,
        "gm0_stability_bound": -cfg.tether.pretension * cfg.cog_height / cfg.buoyancy,
        "waterplane_area": cfg.waterplane_area,
        "water_depth": cfg.water_depth,
        "natural_frequencies": {"pitch": pitch.omega, "surge": surge.omega},
        "motion_ratio": {"pitch": pitch.motion_ratio, "surge": surge.motion_ratio},
        "added_mass_at_mode": {
            "pitch": {"surge": pitch.surge_added_mass, "pitch": pitch.pitch_added_inertia},
            "surge": {"surge": surge.surge_added_mass, "pitch": surge.pitch_added_inertia},
        },
        "coupled_added_mass": {
            "natural_frequencies": {"pitch": cpitch.omega, "surge": csurge.omega},
            "motion_ratio": {"pitch": cpitch.motion_ratio, "surge": csurge.motion_ratio},
            "note": "full added-mass matrix (surge-pitch A15 kept), as the simulator uses",
        },
        "hydro_database": str(database.database_path(cfg)),
        "hydro_draft": db.draft,
        "units": {
            "mass": "kg", "displacement": "m^3", "buoyancy": "N", "weight": "N",
            "pretension": "N", "pretension_from_buoyancy": "N", "draft": "m",
            "tether_length": "m", "cog_height": "m", "gm0": "m", "gm0_stability_bound": "m",
            "waterplane_area": "m^2", "water_depth": "m", "natural_frequencies": "rad/s",
            "motion_ratio": "rad/rad (theta1/theta2)",
            "added_mass_at_mode": "kg (surge), kg m^2 (pitch)",
        },
    }


def run(args) -> None:
    cfg = floater_from_args(args)
    info = floater_info(cfg)
    nf, mr = info["natural_frequencies"], info["motion_ratio"]
    cp = info["coupled_added_mass"]["natural_frequencies"]
    human = "\n".join([
        f"{cfg.name}: {cfg.description}",
        f"  mass {cfg.mass:.4g} kg, displacement {info['displacement']:.5g} m^3, "
        f"buoyancy {info['buoyancy']:.4g} N",
        f"  pretension {info['pretension']:.4g} N (buoyancy - weight "
        f"{info['pretension_from_buoyancy']:.4g} N), GM0 {info['gm0'] * 1000:.2f} mm",
        f"  pitch mode  {nf['pitch']:.3f} rad/s, lambda {mr['pitch']:+.3f} "
        f"(with A15: {cp['pitch']:.3f} rad/s)",
        f"  surge mode  {nf['surge']:.3f} rad/s, lambda {mr['surge']:+.3f} "
        f"(with A15: {cp['surge']:.3f} rad/s)",
    ])
    if info["hydro_draft"] != cfg.draft:
        human += (f"\n  note: BEM database at the nominal draft {info['hydro_draft']:.4f} m "
                  f"(this installation: {cfg.draft:.4f} m)")
    emit(args, info, human)

"""`tether-env scale FLOATER --factor S --out DIR`: a Froude-scaled floater and its database."""

from __future__ import annotations

from pathlib import Path

from tether_env.cli.common import add_json_flag, emit, positive


def register(sub) -> None:
    p = sub.add_parser("scale", help="Froude-scale a floater and its hydrodynamic database")
    p.add_argument("floater", metavar="FLOATER",
                   help="built-in floater name (spm, tlspar) or path to a floater YAML")
    p.add_argument("--factor", type=positive("--factor"), required=True,
                   help="length scale factor (200: a 1/200 model to prototype scale)")
    p.add_argument("--out", metavar="DIR", required=True,
                   help="directory for NAME_xS.yaml and its database NAME_xS.nc")
    add_json_flag(p)
    p.set_defaults(func=run)


def scale_files(floater: str, factor: float, out: str | Path) -> dict:
    """Write the scaled floater's YAML and database into `out`; their paths and the scaled
    floater's main figures (SI units)."""
    import math

    import yaml

    from tether_env.config.floater import load_floater
    from tether_env.config.scaling import check_factor, floater_mapping, scale_floater, scaled_name
    from tether_env.dynamics.modes import coupled_modes
    from tether_env.files import make_dir, write_text
    from tether_env.hydro import database, drift
    from tether_env.hydro.scaling import scale_database

    cfg = load_floater(floater)
    s = check_factor(factor)
    name = scaled_name(cfg.name, s)
    out = Path(out)
    make_dir(out)
    db = database.load_for(cfg)
    scaled = scale_floater(cfg, s, database=f"{name}.nc")
    db_path = database.save(scale_database(db, s), out / f"{name}.nc")
    side = drift.sidecar_path(database.database_path(cfg))
    if side.is_file():  # the mean-drift coefficients follow the database
        drift.save(drift.scale_table(drift.load(side), s), drift.sidecar_path(db_path))
    yaml_path = out / f"{name}.yaml"
    header = (f"# {scaled.description}: written by `tether-env scale {floater} --factor {s:g}` "
              f"from {cfg.source}\n")
    write_text(yaml_path, header + yaml.safe_dump(floater_mapping(scaled), sort_keys=False))
    reloaded = load_floater(yaml_path)
    pitch = coupled_modes(reloaded, database.load_for(reloaded))[0].omega
    pitch0 = coupled_modes(cfg, db)[0].omega
    return {
        "floater": cfg.name, "factor": s, "name": name, "config": str(yaml_path),
        "database": str(db_path), "mass": reloaded.mass, "draft": reloaded.draft,
        "pretension": reloaded.tether.pretension,
        "pitch_frequency": pitch, "model_pitch_frequency": pitch0,
        "pitch_frequency_ratio": pitch / pitch0, "froude_frequency_ratio": 1 / math.sqrt(s),
        "units": {"mass": "kg", "draft": "m", "pretension": "N", "pitch_frequency": "rad/s",
                  "model_pitch_frequency": "rad/s", "pitch_frequency_ratio": "-",
                  "froude_frequency_ratio": "-"},
    }


def run(args) -> None:
    p = scale_files(args.floater, args.factor, args.out)
    human = (f"{p['name']}: {p['config']} and {p['database']} (mass {p['mass']:.4g} kg, "
             f"pretension {p['pretension']:.4g} N, pitch mode {p['pitch_frequency']:.4g} rad/s "
             f"= {p['pitch_frequency_ratio']:.6f} x the model's; Froude: "
             f"{p['froude_frequency_ratio']:.6f})")
    emit(args, p, human)

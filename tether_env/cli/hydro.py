"""`tether-env hydro build FLOATER`: regenerate a floater's BEM database with Capytaine."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import numpy as np

from tether_env.cli.common import (
    add_floater_args,
    add_json_flag,
    emit,
    floater_from_args,
    positive,
)
from tether_env.hydro import database


def register(sub) -> None:
    p = sub.add_parser("hydro", help="hydrodynamic database tools")
    hsub = p.add_subparsers(dest="hydro_command", required=True)
    b = hsub.add_parser("build", help="run Capytaine and write the NetCDF database")
    add_floater_args(b)
    b.add_argument("--output", type=Path, default=None,
                   help="output file (default: the packaged database of the floater)")
    b.add_argument("--n-omega", type=int, default=None, help="number of frequencies")
    b.add_argument("--omega-max", type=positive("--omega-max"), default=None, help="rad/s")
    b.add_argument("--panel-size", type=positive("--panel-size"), default=None, help="m")
    add_json_flag(b)
    b.set_defaults(func=run_build)


def run_build(args) -> None:
    from tether_env.hydro.bem import build_database

    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="%(message)s")
    cfg = floater_from_args(args)
    n = args.n_omega or cfg.bem.n_omega
    omega = np.linspace(cfg.bem.omega_min, args.omega_max or cfg.bem.omega_max, n)
    db = build_database(cfg, omega=omega, panel_size=args.panel_size, progress=not args.json)
    out = database.save(db, args.output or database.database_path(cfg))
    payload = {"path": str(out), "n_omega": n, "omega": [float(omega[0]), float(omega[-1])],
               "n_panels": db.attrs["n_panels"], "units": {"omega": "rad/s"}}
    emit(args, payload, f"wrote {out} ({n} frequencies, {db.attrs['n_panels']} panels)")

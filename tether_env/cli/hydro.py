"""`tether-env hydro build FLOATER`: regenerate a floater's BEM database with Capytaine."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

import numpy as np

from tether_env.cli.common import (
    add_floater_args,
    add_json_flag,
    bounded,
    count,
    emit,
    floater_from_args,
    plot_file,
    positive,
)
from tether_env.errors import TetherEnvError
from tether_env.extras import require
from tether_env.hydro import database


def register(sub) -> None:
    p = sub.add_parser("hydro", help="hydrodynamic database tools")
    hsub = p.add_subparsers(dest="hydro_command", required=True)
    b = hsub.add_parser("build", help="run Capytaine and write the NetCDF database")
    add_floater_args(b)
    b.add_argument("--output", type=output_file, default=None,
                   help="output file (default: the packaged database of the floater)")
    b.add_argument("--n-omega", type=count("--n-omega", 4, MAX_N_OMEGA), default=None,
                   help=f"number of frequencies (4 to {MAX_N_OMEGA})")
    b.add_argument("--omega-max", type=positive("--omega-max"), default=None, help="rad/s")
    b.add_argument("--panel-size", type=positive("--panel-size"), default=None, help="m")
    add_json_flag(b)
    b.set_defaults(func=run_build)
    d = hsub.add_parser("drift", help="mean-drift coefficients (Capytaine Kochin functions, "
                                      "Maruo far field) into the sidecar FLOATER.drift.nc")
    add_floater_args(d)
    d.add_argument("--output", type=output_file, default=None,
                   help="output file (default: FLOATER.drift.nc beside the database)")
    d.add_argument("--n-omega", type=count("--n-omega", 4, MAX_N_OMEGA), default=48,
                   help=f"number of frequencies (4 to {MAX_N_OMEGA}, default 48)")
    d.add_argument("--omega-max", type=positive("--omega-max"), default=None,
                   help="rad/s (default: the top of the floater's wave band)")
    d.add_argument("--panel-size", type=positive("--panel-size"), default=None, help="m")
    add_json_flag(d)
    d.set_defaults(func=run_drift)
    m = hsub.add_parser("memory", help="radiation memory: Ogilvie check and state-space fit")
    add_floater_args(m)
    m.add_argument("--band", type=positive("--band"), nargs=2, metavar=("LO", "HI"),
                   default=None, help="wave band for the fit errors, rad/s "
                                      "(default: the floater's, spm 1-20, tlspar 0.5-12)")
    m.add_argument("--tol", type=bounded("--tol", 1.0, unit=""), default=0.05,
                   help="relative error allowed per term (default 0.05)")
    m.add_argument("--max-order", type=count("--max-order", 1, 40), default=10,
                   help="largest SISO order per term (1 to 40)")
    m.add_argument("--max-pole", type=bounded("--max-pole", 1e6, unit="rad/s"), default=1000.0,
                   help="fastest pole allowed, rad/s")
    m.add_argument("--plot", type=plot_file, default=None, metavar="FILE.png",
                   help="plot K(t) and the rebuilt A, B against the BEM ones")
    add_json_flag(m)
    m.set_defaults(func=run_memory)


MAX_N_OMEGA = 4096


def output_file(text: str) -> Path:
    """argparse type of --output: a .nc file in an existing directory, not a directory."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"--output {text!r} is a directory; give a .nc file")
    if path.suffix != ".nc":
        raise argparse.ArgumentTypeError(f"--output {text!r} must end in .nc")
    if not path.parent.is_dir():
        raise argparse.ArgumentTypeError(f"--output {text!r}: no directory {str(path.parent)!r}")
    return path


def run_build(args) -> None:
    # before Capytaine's import, which installs a stdout handler on a bare root logger
    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="%(message)s")
    require("capytaine", "bem", "tether-env hydro build")
    from tether_env.hydro.bem import build_database

    cfg = floater_from_args(args)
    n = args.n_omega or cfg.bem.n_omega
    top = args.omega_max or cfg.bem.omega_max
    if not top > cfg.bem.omega_min:
        raise TetherEnvError(f"--omega-max {top:g} rad/s must exceed the floater's "
                             f"bem.omega_min {cfg.bem.omega_min:g} rad/s")
    omega = np.linspace(cfg.bem.omega_min, top, n)
    db = build_database(cfg, omega=omega, panel_size=args.panel_size, progress=not args.json)
    out = database.save(db, args.output or database.database_path(cfg))
    payload = {"path": str(out), "n_omega": n, "omega": [float(omega[0]), float(omega[-1])],
               "n_panels": db.attrs["n_panels"], "units": {"omega": "rad/s"}}
    emit(args, payload, f"wrote {out} ({n} frequencies, {db.attrs['n_panels']} panels)")


def run_drift(args) -> None:
    # before Capytaine's import, which installs a stdout handler on a bare root logger
    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="%(message)s")
    require("capytaine", "bem", "tether-env hydro drift")
    from tether_env.analysis.linear import linear_model
    from tether_env.hydro import drift
    from tether_env.hydro.radiation import wave_band

    cfg = floater_from_args(args)
    db = database.load_for(cfg)
    top = min(args.omega_max or wave_band(db)[1], float(db.omega[-1]))
    if not top > cfg.bem.omega_min:
        raise TetherEnvError(f"--omega-max {top:g} rad/s must exceed the floater's "
                             f"bem.omega_min {cfg.bem.omega_min:g} rad/s")
    omega = np.linspace(cfg.bem.omega_min, top, args.n_omega)
    table = drift.build_table(cfg, omega, panel_size=args.panel_size, progress=not args.json)
    out = drift.save(table, args.output or drift.sidecar_path(database.database_path(cfg)))
    coeff = drift.coefficients(table, linear_model(cfg, radiation="bem", db=db), omega)
    payload = {"path": str(out), "n_omega": int(omega.size),
               "omega": [float(omega[0]), float(omega[-1])],
               "n_panels": table.attrs["n_panels"], "seconds": table.attrs["build_seconds"],
               "drift_fixed": [float(v) for v in table.fixed()],
               "drift_moving": [float(v) for v in coeff],
               "units": {"omega": "rad/s", "drift": "N/m^2 (mean surge force / a^2)"}}
    emit(args, payload, f"wrote {out} ({omega.size} frequencies, {table.attrs['n_panels']} "
                        f"panels, {table.attrs['build_seconds']:.0f} s)")


def run_memory(args) -> None:
    import time

    from tether_env.hydro import radiation

    cfg = floater_from_args(args)
    db = database.load_for(cfg)
    band = tuple(args.band) if args.band else radiation.wave_band(db)
    if not band[0] < band[1]:
        raise TetherEnvError(f"--band LO HI needs LO < HI, got {band[0]:g} {band[1]:g} rad/s")
    t0 = time.perf_counter()
    ss = radiation.fit_state_space(db, band, tol=args.tol, max_order=args.max_order,
                                   max_pole=args.max_pole)
    fit_time = time.perf_counter() - t0
    ogilvie_band = radiation.default_ogilvie_band(db, ss.omega_cut)
    check = radiation.ogilvie_check(db, ogilvie_band, ss.omega_cut)
    payload = {
        "floater": cfg.name, "omega_cut": ss.omega_cut, "ogilvie_band": ogilvie_band,
        "ogilvie": check, "a_inf": ss.a_inf, "omega_band": ss.omega_band, "tol": ss.tol,
        "n_states": ss.n_states, "fastest_pole": ss.fastest_pole,
        "rk4_step_limit": 2.7 / ss.fastest_pole if ss.fastest_pole else None,
        "fit_seconds": fit_time, "notes": list(ss.notes),
        "terms": {t.name: {"order": t.order, "states": t.n_states,
                           "err_added_mass": t.err_added_mass, "err_damping": t.err_damping,
                           "converged": t.converged, "note": t.note} for t in ss.terms},
        "units": {"omega": "rad/s", "a_inf": "kg | kg m | kg m^2", "fastest_pole": "rad/s",
                  "rk4_step_limit": "s", "errors": "fraction of the term's scale"},
    }
    if args.plot:
        from tether_env.experiments.figures import plot_memory

        plot_memory(db, ss, args.plot)
        payload["plot"] = str(args.plot)
    emit(args, payload, _memory_text(payload))


def _memory_text(p: dict) -> str:
    lines = [f"{p['floater']}: BEM damping used up to {p['omega_cut']:.2f} rad/s",
             f"Ogilvie check over {p['ogilvie_band'][0]:.2f}-{p['ogilvie_band'][1]:.2f} "
             f"rad/s (relative):"]
    for name, c in p["ogilvie"].items():
        lines.append(f"  {name:12s} A(inf) = {c['a_inf']:.5g}  spread {c['a_inf_spread']:.2%}"
                     f"  rebuilt B error {c['rebuilt_damping_error']:.2%}")
    lines.append(f"state space: {p['n_states']} states, fastest pole {p['fastest_pole']:.1f} "
                 f"rad/s, fit in {p['fit_seconds']:.2f} s; errors over "
                 f"{p['omega_band'][0]:g}-{p['omega_band'][1]:g} rad/s (tol {p['tol']:.0%}):")
    for name, t in p["terms"].items():
        if t["order"] == 0:
            lines.append(f"  {name:12s} skipped ({t['note']})")
        else:
            lines.append(f"  {name:12s} order {t['order']} ({t['states']} states)  "
                         f"A-A(inf) {t['err_added_mass']:.2%}  B {t['err_damping']:.2%}"
                         + ("" if t["converged"] else "  NOT CONVERGED"))
    lines += [f"note: {n}" for n in p["notes"]]
    if "plot" in p:
        lines.append(f"plot: {p['plot']}")
    return "\n".join(lines)

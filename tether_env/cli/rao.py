"""`tether-env rao FLOATER`: linear frequency-domain response per unit wave amplitude."""

from __future__ import annotations

import numpy as np

from tether_env.cli.common import (
    add_floater_args,
    add_json_flag,
    emit,
    floater_from_args,
)
from tether_env.cli.stability import add_plot_arg, parse_range, plot_path


def register(sub) -> None:
    p = sub.add_parser(
        "rao", help="linear frequency-domain RAO of pitch, surge, heave, tether angle, tension",
        description="Complex response per unit wave amplitude of the simulator linearised "
                    "about rest (full added-mass matrix, the time domain's linear damping and "
                    "radiation). Pitch and tether angle in rad/m, surge and heave m/m, "
                    "tension N/m; phases in the e^{-i w t} convention (lag behind eta).")
    add_floater_args(p)
    p.add_argument("--omegas", type=parse_range("--omegas"), default=None, metavar="LO:HI:STEP",
                   help="wave frequencies (rad/s); default 400 points from 0.5 w2 to 3 w1")
    p.add_argument("--model", choices=("full", "nc", "lm", "lmnc"), default="full")
    p.add_argument("--tether", choices=("rigid", "elastic", "lumped"), default="elastic")
    p.add_argument("--radiation", choices=("memory", "constant", "bem"), default="memory",
                   help="memory: the time domain's state space (default); constant: A, B at "
                        "w1; bem: A(w), B(w) of the hydro database")
    add_plot_arg(p, "rao")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    from tether_env.analysis.linear import CHANNELS, UNITS, linear_model, rao
    from tether_env.dynamics.model import build_model

    cfg = floater_from_args(args)
    model = build_model(cfg, tether=args.tether, ablation=args.model,
                        radiation="constant" if args.radiation == "constant" else "memory")
    lin = linear_model(model=model, radiation=args.radiation)
    if args.omegas is None:
        lo = max(0.5 * lin.surge_frequency, float(lin.db.omega[0]))
        hi = min(3.0 * lin.pitch_frequency, float(lin.db.omega[-1]))
        omegas = np.linspace(lo, hi, 400)
    else:
        omegas = args.omegas
    out = rao(lin, omegas)
    w = out["omega"]
    payload = {"floater": cfg.name, "model": args.model, "tether": args.tether,
               "radiation": args.radiation, "omega": w,
               **{ch: out[ch] for ch in CHANNELS}, "phase": out["phase"],
               "natural_frequencies": {"pitch": lin.pitch_frequency,
                                       "surge": lin.surge_frequency},
               "units": {**UNITS, "phase": "rad (e^{-i w t}: q = a |Q| cos(w t - phase))",
                         "natural_frequencies": "rad/s"}}
    path = plot_path(args, cfg, "rao")
    if path:
        from tether_env.experiments.figures import plot_rao

        plot_rao(out, path, natural=payload["natural_frequencies"],
                 title=f"{cfg.name} linear RAO ({args.model}, {args.tether}, radiation "
                       f"{args.radiation})")
        payload["plot"] = path
    i = int(np.argmax(out["pitch"]))
    human = (f"{cfg.name}: linear RAO over {w[0]:.3g}-{w[-1]:.3g} rad/s ({w.size} points); "
             f"pitch peak {out['pitch'][i]:.4g} rad/m at {w[i]:.3f} rad/s (w1 = "
             f"{lin.pitch_frequency:.3f} rad/s)")
    if path:
        human += f"\n  plot: {path}"
    emit(args, payload, human)

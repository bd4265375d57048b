"""`tether-env sweep FLOATER`: many regular runs, RAO and sub-harmonic pseudo-RAO plot."""

from __future__ import annotations

from tether_env.cli.common import (
    add_floater_args,
    add_json_flag,
    add_model_args,
    duration,
    emit,
    floater_from_args,
    positive,
    seed_arg,
)
from tether_env.cli.regular import result_payload
from tether_env.cli.resume import add_resume_args, journal_from_args, model_options
from tether_env.cli.stability import add_plot_arg, parse_range, plot_path
from tether_env.errors import ConfigError

ABLATIONS = ("full", "nc", "lm", "lmnc")


def _ablations(text: str) -> tuple[str, ...]:
    import argparse

    names = tuple(x.strip() for x in text.split(",") if x.strip())
    bad = [x for x in names if x not in ABLATIONS]
    if bad or not names:
        raise argparse.ArgumentTypeError(f"--ablations takes a comma-separated list of "
                                         f"{', '.join(ABLATIONS)}; got {text!r}")
    return names


def register(sub) -> None:
    p = sub.add_parser(
        "sweep", help="regular-wave sweep (paper test table or frequency grid), RAO plot",
        description="Runs the paper's test table (--cases paper) and/or a frequency grid at "
                    "fixed steepness (--grid LO:HI:STEP --steepness S) in one parallel batch "
                    "per model, and plots harmonic RAO and sub-harmonic pseudo-RAO per "
                    "channel in the paper's normalisation (pitch / ka, surge and heave / a, "
                    "tension / (rho g A_w a)).")
    add_floater_args(p)
    p.add_argument("--cases", choices=("paper",), default=None,
                   help="the paper's regular-wave test table of the floater")
    p.add_argument("--grid", type=parse_range("--grid"), default=None, metavar="LO:HI:STEP",
                   help="wave frequencies (rad/s) at constant --steepness")
    p.add_argument("--steepness", type=positive("--steepness"), default=None, metavar="S",
                   help="wave steepness H/lambda of the grid (finite-depth wavelength)")
    p.add_argument("--ablations", type=_ablations, default=(), metavar="nc,lm,...",
                   help="further models overlaid on --model (full, nc, lm, lmnc)")
    p.add_argument("--duration", type=duration(), default=300.0, help="s")
    seed_arg(p)
    p.add_argument("--no-progress", dest="progress", action="store_false",
                   help="no progress bar on stderr")
    add_model_args(p)
    add_plot_arg(p, "sweep")
    add_resume_args(p)
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    from tether_env.analysis.linear import linear_model
    from tether_env.experiments import sweep as S

    cfg = floater_from_args(args)
    if args.cases is None and args.grid is None:
        raise ConfigError("sweep needs --cases paper and/or --grid LO:HI:STEP --steepness S")
    if (args.grid is None) != (args.steepness is None):
        raise ConfigError("--grid LO:HI:STEP and --steepness S go together")
    cases = list(S.paper_table(cfg)) if args.cases == "paper" else []
    if args.grid is not None:
        cases += S.grid_cases(cfg, args.grid, args.steepness)
    cases.sort(key=lambda c: c.omega)
    models = (args.model,) + tuple(a for a in args.ablations if a != args.model)
    journal = journal_from_args(args, "sweep", cfg, cases=cases, models=models,
                                duration=args.duration, seed=args.seed, **model_options(args))
    with journal:
        sweeps = S.run_sweep(cfg, cases, models, tether=args.tether, duration=args.duration,
                             seed=args.seed, progress=args.progress, dt=args.dt,
                             radiation=args.radiation, hydrostatics=args.hydrostatics,
                             journal=journal)
    runs = []
    for ab, results in sweeps.items():
        for res in results:
            payload = result_payload(res, cfg, args)
            payload.update(model=ab, duration=args.duration)
            runs.append(payload)
    out = {"floater": cfg.name, "models": list(models), "tether": args.tether,
           "hydrostatics": args.hydrostatics,
           "duration": args.duration, "runs": runs,
           "normalised": {ab: S.normalised(r, cfg) for ab, r in sweeps.items()},
           "units": {**S.UNITS, "runs": "see each run's units",
                     "normalised": "harmonic and sub-harmonic amplitudes over k a (pitch, "
                                   "tether angle), a (surge, heave), rho g A_w a (tension)"}}
    path = plot_path(args, cfg, "sweep")
    lin = linear_model(cfg, tether=args.tether, ablation=args.model)
    if path:
        import numpy as np

        from tether_env.experiments.figures import plot_sweep

        w = [c.omega for c in cases]
        grid = np.linspace(max(min(w) * 0.8, float(lin.db.omega[0])),
                           min(max(w) * 1.1, float(lin.db.omega[-1])), 400)
        plot_sweep(out["normalised"], path, linear=S.linear_normalised(lin, cfg, grid),
                   natural={"pitch": lin.pitch_frequency, "surge": lin.surge_frequency},
                   title=f"{cfg.name}: regular-wave sweep ({args.tether} tether, "
                         f"{args.duration:g} s runs)")
        out["plot"] = path
    lines = [f"{cfg.name}: {len(cases)} cases x {len(models)} model(s), {args.duration:g} s "
             f"runs ({args.tether} tether); w1 = {lin.pitch_frequency:.3f} rad/s"]
    for ab, results in sweeps.items():
        for r in results:
            p = r.channels["pitch"]
            lines.append(f"  {ab:<5} {r.case.name or '':<10} {r.case.omega:6.3f} rad/s a = "
                         f"{r.case.amplitude * 100:.3g} cm: pitch harmonic {p['harmonic']:.3g} "
                         f"rad, sub-harmonic {p['subharmonic']:.3g} rad (ratio "
                         f"{r.subharmonic_ratio:.2f})")
    if path:
        lines.append(f"  plot: {path}")
    emit(args, out, "\n".join(lines))

"""`tether-env irregular FLOATER --spectrum ... --hs --tp`: irregular-wave run and spectra."""

from __future__ import annotations

from tether_env.cli.common import (
    add_drift_arg,
    add_floater_args,
    add_json_flag,
    add_model_args,
    count,
    duration,
    emit,
    floater_from_args,
    model_from_args,
    non_negative,
    positive,
)
from tether_env.cli.resume import add_resume_args, journal_from_args, model_options
from tether_env.cli.stability import add_plot_arg, plot_path
from tether_env.dynamics.budget import MAX_FLOATERS
from tether_env.waves.synthesis import MAX_COMPONENTS

SPECTRA = ("jonswap", "pm", "bretschneider", "issc")


def register(sub) -> None:
    p = sub.add_parser(
        "irregular", help="irregular-wave run: statistics, spectra, cross-spectral RAO",
        description="Random-phase sea at the floater's depth, simulated from rest; after "
                    "--discard s: statistics per channel, Welch spectra, the response function "
                    "G_eta,x/G_eta,eta with coherence against the linear RAO, and the pitch "
                    "energy in [0.8, 1.2] w1 against its linear prediction.")
    add_floater_args(p)
    p.add_argument("--spectrum", required=True, choices=SPECTRA)
    p.add_argument("--hs", type=positive("--hs"), required=True, help="significant height (m)")
    p.add_argument("--tp", type=positive("--tp"), default=None, help="peak period (s)")
    p.add_argument("--t1", type=positive("--t1"), default=None,
                   help="mean period (s), bretschneider/issc instead of --tp")
    p.add_argument("--gamma", type=positive("--gamma"), default=None,
                   help="JONSWAP peak enhancement (default 3.3)")
    p.add_argument("--duration", type=duration(), default=1200.0, help="s")
    p.add_argument("--seed", type=count("--seed", 0), default=0)
    p.add_argument("--seeds", type=count("--seeds", 1, MAX_FLOATERS), default=1, metavar="K",
                   help="realisations (seeds SEED..SEED+K-1) in one batch, spectra pooled")
    p.add_argument("--components", type=count("--components", 1, MAX_COMPONENTS), default=800,
                   help="wave components per realisation (default 800: the cross-spectral "
                        "RAO needs a dense line spectrum near sharp resonances)")
    p.add_argument("--discard", type=non_negative("--discard"), default=60.0,
                   help="initial transient dropped (s)")
    p.add_argument("--segment", type=positive("--segment"), default=None,
                   help="Welch segment length (s); default min(200, record/5)")
    p.add_argument("--no-progress", dest="progress", action="store_false")
    add_drift_arg(p)
    add_model_args(p)
    add_plot_arg(p, "irregular")
    add_resume_args(p)
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    from tether_env.analysis.linear import linear_model
    from tether_env.experiments.irregular import (
        analyse_irregular,
        mean_drift_summary,
        run_irregular,
    )
    from tether_env.waves.sea import make_target

    cfg = floater_from_args(args)
    spectrum = make_target(args.spectrum, hs=args.hs, tp=args.tp, t1=args.t1, gamma=args.gamma)
    model = model_from_args(cfg, args)
    seeds = tuple(range(args.seed, args.seed + args.seeds))
    journal = journal_from_args(args, "irregular", cfg, spectrum=args.spectrum, hs=args.hs,
                                tp=args.tp, t1=args.t1, gamma=args.gamma,
                                duration=args.duration, seeds=seeds,
                                components=args.components, **model_options(args),
                                **({"drift": args.drift} if args.drift != "off" else {}))
    with journal:
        run_ = run_irregular(cfg, spectrum, duration=args.duration, seeds=seeds, model=model,
                             n_components=args.components, progress=args.progress,
                             journal=journal, drift=args.drift)
    lin = linear_model(model=model)
    res = analyse_irregular(run_, lin, discard=args.discard, segment_duration=args.segment)
    res.update(model=args.model, tether=args.tether, hydrostatics=args.hydrostatics,
               spectrum=args.spectrum, components=args.components, drift=args.drift)
    if args.drift != "off":
        res["mean_drift_force"] = mean_drift_summary(run_, spectrum, args.discard)
    path = plot_path(args, cfg, "irregular")
    if path:
        from tether_env.experiments.figures import plot_irregular

        plot_irregular(res, path)
        res["plot"] = path
    st = res["statistics"]
    sb = res["subharmonic_band"]
    ag = res["rao_agreement"]["channels"]
    lines = [f"{cfg.name}: {args.spectrum} Hs {args.hs:g} m, {res['duration']:.0f} s x "
             f"{len(seeds)} seed(s), analysed after {args.discard:g} s (record Hs "
             f"{res['hs_record']:.3g} m)"]
    for ch, unit in (("pitch", "rad"), ("surge", "m"), ("heave", "m"), ("tether_angle", "rad"),
                     ("tension", "N")):
        s = st[ch]
        lines.append(f"  {ch:<12} mean {s['mean']:.4g} {unit}, std {s['std']:.4g}, significant "
                     f"{s['significant']:.4g}, min {s['min']:.4g}, max {s['max']:.4g}; RAO vs "
                     f"linear where coherence > 0.95: {ag[ch]['max_relative_deviation']:.3g}")
    lines.append(f"  sub-harmonic band {sb['band'][0]:.2f}-{sb['band'][1]:.2f} rad/s: pitch "
                 f"energy {sb['energy']:.3g} rad^2, linear prediction "
                 f"{sb['linear_prediction']:.3g} rad^2")
    if path:
        lines.append(f"  plot: {path}")
    emit(args, res, "\n".join(lines))

"""`tether-env decay FLOATER`: free decay of the pitch mode."""

from __future__ import annotations

from tether_env.analysis.events import event_list
from tether_env.cli.common import (
    add_floater_args,
    add_json_flag,
    add_model_args,
    duration,
    emit,
    events_payload,
    floater_from_args,
    model_from_args,
    plot_file,
    positive,
)
from tether_env.dynamics.layout import C_TENSION


def register(sub) -> None:
    p = sub.add_parser("decay", help="free-decay simulation of the pitch mode")
    add_floater_args(p)
    add_model_args(p)
    p.add_argument("--pitch", type=positive("--pitch"), default=0.05,
                   help="initial pitch (rad), released in the pitch mode shape")
    p.add_argument("--duration", type=duration(), default=30.0, help="s")
    p.add_argument("--plot", type=plot_file, metavar="FILE.png", default=None)
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    from tether_env.experiments.decay import run_decay
    from tether_env.experiments.plots import plot_decay

    cfg = floater_from_args(args)
    model = model_from_args(cfg, args)
    res = run_decay(cfg, pitch=args.pitch, duration=args.duration, model=model)
    if args.plot:
        plot_decay(res, args.plot, cfg.name)
    d = res.decay
    payload = {
        "floater": cfg.name, "model": args.model, "tether": args.tether,
        "radiation": args.radiation, "hydrostatics": args.hydrostatics,
        "pretension": cfg.tether.pretension,
        "frequency": d.frequency, "damping_ratio": d.damping_ratio,
        "frequency_from_periods": d.peak_frequency_from_periods, "cycles": d.cycles,
        "linear_frequency": res.linear_frequency, "initial_pitch": res.initial_pitch,
        "dt": model.dt, "events": event_list(res.time, res.series[:, C_TENSION],
                                             args.tether == "rigid"),
        "event_summary": events_payload(res.events),
        "damping_model": cfg.damping.model,
        "morison_equivalent_damping_ratio": res.morison_equivalent_ratio,
        "units": {"frequency": "rad/s", "frequency_from_periods": "rad/s",
                  "linear_frequency": "rad/s", "damping_ratio": "fraction of critical",
                  "morison_equivalent_damping_ratio": "fraction of critical, at initial_pitch",
                  "initial_pitch": "rad", "pretension": "N", "dt": "s",
                  "events": "time s, duration s, tension N",
                  "event_summary": "N (tensions), s (slack_time)"},
    }
    human = (f"{cfg.name} decay ({args.model}, {args.tether}): pitch mode "
             f"{d.frequency:.3f} rad/s, damping {d.damping_ratio * 100:.2f} % of critical "
             f"(linear model {res.linear_frequency:.3f} rad/s)")
    if res.morison_equivalent_ratio is not None:
        human += (f"\n  Morison hull drag: equivalent linear damping "
                  f"{res.morison_equivalent_ratio * 100:.2f} % at {args.pitch} rad")
    emit(args, payload, human)

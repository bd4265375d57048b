"""`tether-env regular FLOATER --omega W --amplitude A`: one regular-wave run."""

from __future__ import annotations

from tether_env.cli.common import (
    add_drift_arg,
    add_floater_args,
    add_json_flag,
    add_model_args,
    bounded,
    duration,
    emit,
    events_payload,
    floater_from_args,
    fraction,
    model_from_args,
    non_negative,
    plot_file,
    positive,
    seed_arg,
)
from tether_env.dynamics.loads import MAX_CURRENT, MAX_WIND, Wind

UNITS = {"pitch": "rad", "surge": "m", "heave": "m", "tether_angle": "rad", "tension": "N",
         "window": "s", "omega": "rad/s", "amplitude": "m", "pretension": "N", "dt": "s",
         "current": "m/s", "wind": "m/s", "mean_drift_force": "N", "gust_intensity": "-",
         "events": "time s, duration s, tension N", "event_summary": "N, s",
         "after_failure": "heave_rise m, surge_drift m, surge_velocity m/s, time s"}


def register(sub) -> None:
    p = sub.add_parser("regular", help="one regular-wave run with harmonic analysis")
    add_floater_args(p)
    p.add_argument("--omega", type=positive("--omega"), required=True, help="rad/s")
    p.add_argument("--amplitude", type=positive("--amplitude"), required=True,
                   help="wave amplitude (m)")
    p.add_argument("--duration", type=duration(), default=150.0, help="s")
    p.add_argument("--ramp", type=non_negative("--ramp"), default=10.0, help="wave ramp-in (s)")
    p.add_argument("--current", type=bounded("--current", MAX_CURRENT, -MAX_CURRENT, "m/s"),
                   default=0.0, metavar="U",
                   help="steady uniform current (m/s, along +x, the waves' direction): Morison "
                        "drag with `damping.model: morison`, else the hull's mean drag; the "
                        "lumped line's drag too")
    p.add_argument("--fail-at", type=positive("--fail-at"), default=None, metavar="T",
                   help="cut the tether T s into the run (elastic tether): the event, the "
                        "tensions before it and the free floater's rise and drift are reported")
    p.add_argument("--wind", type=bounded("--wind", MAX_WIND, -MAX_WIND, "m/s"), default=0.0,
                   metavar="V", help="mean wind speed (m/s, along +x) on the floater's windage")
    p.add_argument("--gust-intensity", type=fraction("--gust-intensity"),
                   default=0.0, metavar="I",
                   help="turbulence intensity of Kaimal gusts (std over the mean speed; 0: "
                        "steady), drawn from --seed")
    add_drift_arg(p)
    seed_arg(p)
    add_model_args(p)
    p.add_argument("--plot", type=plot_file, metavar="FILE.png", default=None)
    add_json_flag(p)
    p.set_defaults(func=run)


def result_payload(res, cfg, args=None) -> dict:
    """JSON of one regular run (design.md keys plus verdict and events)."""
    payload = {
        "floater": cfg.name, "omega": res.case.omega, "amplitude": res.case.amplitude,
        "pretension": cfg.tether.pretension if res.case.pretension is None
        else res.case.pretension,
        "channels": res.channels, "window": list(res.window),
        "subharmonic_ratio": res.subharmonic_ratio, "subharmonic": res.subharmonic,
        "events": res.event_list,
        "event_summary": events_payload(res.events),
        "rigid_invalid": res.rigid_invalid,
        "units": UNITS,
    }
    if res.case.name:
        payload["case"] = res.case.name
    if args is not None:
        payload.update(model=args.model, tether=args.tether, radiation=args.radiation,
                       hydrostatics=args.hydrostatics)
    if res.rigid_invalid:
        payload["warning"] = ("the rigid tether's constraint tension turned negative: a real "
                              "tether would go slack, so this run is not valid")
    return payload


def run(args) -> None:
    from tether_env.dynamics.forcing import mean_drift
    from tether_env.experiments.plots import plot_regular
    from tether_env.experiments.regular import RegularCase, after_failure, run_regular
    from tether_env.hydro import database
    from tether_env.waves.synthesis import regular_components

    cfg = floater_from_args(args)
    model = model_from_args(cfg, args)
    case = RegularCase(args.omega, args.amplitude)
    (res,) = run_regular(cfg, [case], duration=args.duration, ramp=args.ramp,
                         seed=args.seed, model=model, current=args.current,
                         wind=Wind(args.wind, args.gust_intensity, args.seed),
                         fail_at=args.fail_at, drift=args.drift)
    if args.plot:
        plot_regular(res, args.plot, cfg.name)
    payload = result_payload(res, cfg, args)
    payload["dt"] = model.dt
    payload.update(current=args.current, wind=args.wind, gust_intensity=args.gust_intensity,
                   drift=args.drift)
    if args.drift != "off":
        payload["mean_drift_force"] = mean_drift(model, database.load_for(cfg), regular_components(
            args.amplitude, args.omega, cfg.water_depth, cfg.g))
    if res.failure is not None:
        payload["after_failure"] = after_failure(res)
    p = res.channels["pitch"]
    human = (f"{cfg.name} at {args.omega:g} rad/s, a = {args.amplitude:g} m ({args.model}, "
             f"{args.tether}): pitch harmonic {p['harmonic']:.4g} rad, sub-harmonic "
             f"{p['subharmonic']:.4g} rad (ratio {res.subharmonic_ratio:.2f}); tension "
             f"{res.events.min_tension:.3g}..{res.events.max_tension:.3g} N")
    if res.rigid_invalid:
        human += "\n  warning: " + payload["warning"]
    emit(args, payload, human)

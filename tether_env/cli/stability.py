"""`tether-env stability FLOATER`: critical wave amplitude a_c(w), closed form and Floquet."""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from tether_env.cli.common import (
    add_floater_args,
    add_json_flag,
    add_model_args,
    duration,
    emit,
    floater_from_args,
    model_from_args,
    plot_file,
    seed_arg,
)
from tether_env.cli.resume import add_resume_args, journal_from_args, model_options
from tether_env.errors import ConfigError


def parse_range(name: str):
    """argparse type for LO:HI:STEP (rad/s, inclusive of HI within half a step) or a
    comma-separated list of frequencies."""

    def parse(text: str) -> np.ndarray:
        try:
            if ":" in text:
                lo, hi, step = (float(x) for x in text.split(":"))
                if not (0 < lo < hi and step > 0 and all(map(math.isfinite, (lo, hi, step)))):
                    raise ValueError
                n = int(math.floor((hi - lo) / step + 0.5)) + 1
                if n > 20000:
                    raise argparse.ArgumentTypeError(f"{name} {text} asks for {n} points; "
                                                     f"use a coarser step")
                return lo + step * np.arange(n)
            values = np.array([float(x) for x in text.split(",")])
            if values.size == 0 or not np.all(np.isfinite(values)) or np.any(values <= 0):
                raise ValueError
            return values
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{name} must be LO:HI:STEP with 0 < LO < HI and STEP > 0, or a comma-separated "
                f"list of positive frequencies (rad/s); got {text!r}") from None

    return parse


def add_plot_arg(parser, what: str) -> None:
    parser.add_argument("--plot", nargs="?", const="", default=None, metavar="FILE.png",
                        type=lambda text: text and plot_file(text),
                        help=f"write the {what} as PNG (default name FLOATER_{what}.png)")


def plot_path(args, cfg, what: str) -> str | None:
    if args.plot is None:
        return None
    return args.plot or f"{cfg.name}_{what}.png"


def register(sub) -> None:
    p = sub.add_parser(
        "stability", help="critical wave amplitude a_c(w): closed form and Floquet",
        description="Critical wave amplitude above which a perturbation grows, from the "
                    "closed form of physics.md section 4 (principal pitch tongue) and from a "
                    "Floquet analysis of the simulator's linearisation with periodic tension "
                    "(every tongue, labelled). null = stable up to the breaking limit.")
    add_floater_args(p)
    p.add_argument("--omegas", type=parse_range("--omegas"), default=None,
                   metavar="LO:HI:STEP", help="wave frequencies (rad/s); default 241 points "
                                              "from 0.9 w2 to 2.6 w1")
    add_model_args(p)
    p.add_argument("--simulate", dest="simulate", action="store_true", default=None,
                   help="run the paper's test table in the time domain to mark the cases "
                        "(default when plotting)")
    p.add_argument("--no-simulate", dest="simulate", action="store_false")
    p.add_argument("--duration", type=duration(), default=300.0,
                   help="duration of the simulated test cases and onset runs (s)")
    p.add_argument("--onset", type=parse_range("--onset"), default=None, metavar="W1,W2,...",
                   help="also bisect the time-domain onset amplitude at these frequencies")
    p.add_argument("--orbit", type=parse_range("--orbit"), default=None, metavar="W1,W2,...",
                   help="also the exact Floquet onset about the simulated periodic orbit "
                        "(second-order effects of the harmonic response included) at these "
                        "frequencies")
    seed_arg(p)
    add_plot_arg(p, "stability")
    add_resume_args(p)
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    from tether_env.analysis import stability as S
    from tether_env.analysis.linear import linear_model
    from tether_env.experiments.paper_cases import TABLES

    cfg = floater_from_args(args)
    if args.radiation not in ("memory", "constant"):
        raise ConfigError("--radiation must be memory or constant for the Floquet analysis")
    model = model_from_args(cfg, args)
    lin = linear_model(model=model, radiation=args.radiation)
    system = S.floquet_system(lin)
    diagram = S.stability_diagram(lin, args.omegas, system)
    path = plot_path(args, cfg, "stability")
    simulate = args.simulate if args.simulate is not None else path is not None
    cases = []
    table = TABLES.get(cfg.name, ())
    sims = {}
    journal = journal_from_args(args, "stability", cfg, duration=args.duration, seed=args.seed,
                                onset=args.onset, orbit=args.orbit, **model_options(args))
    if simulate and table:
        from tether_env.experiments.sweep import run_cases

        with journal:
            res = run_cases(cfg, table, duration=args.duration, seed=args.seed, model=model,
                            progress=True, label="test cases", journal=journal,
                            key="test cases")
        sims = {r.case.name: r.subharmonic_ratio for r in res}
    for c in table:
        verdict = S.is_stable(lin, c.omega, c.amplitude, system)
        entry = {"name": c.name, "omega": c.omega, "amplitude": c.amplitude, **verdict}
        if simulate:
            entry["subharmonic_ratio"] = sims.get(c.name)
        cases.append(entry)
    diagram["cases"] = cases
    onsets = []
    if args.onset is not None:
        with journal:
            onsets = onset_check(cfg, lin, system, model, args.onset, args.duration, args.seed,
                                 journal)
        diagram["onset"] = onsets
    orbits = []
    if args.orbit is not None:
        with journal:
            orbits = orbit_check(cfg, system, model, args.orbit, journal)
        diagram["orbit_floquet"] = orbits
    if path:
        from tether_env.experiments.figures import plot_stability

        plot_stability(diagram, path, cases=cases,
                       onsets=[{"omega": o["omega"], "amplitude": o["time_domain"]}
                               for o in onsets],
                       orbits=[{"omega": o["omega"], "amplitude": o["critical_amplitude"]}
                               for o in orbits])
        diagram["plot"] = path
    emit(args, diagram, human(diagram, lin))


def onset_check(cfg, lin, system, model, omegas, duration, seed, journal=None) -> list[dict]:
    """Time-domain onset amplitudes at `omegas` against both predictions."""
    from tether_env.analysis import stability as S
    from tether_env.experiments.onset import onset_amplitudes

    w = np.atleast_1d(omegas)
    fl = S.floquet_critical_amplitude(system, w)["critical_amplitude"]
    cf = S.closed_form_critical_amplitude(lin, w, system)
    guess = np.where(np.isfinite(fl), fl, np.where(np.isfinite(cf), cf, np.nan))
    if np.any(~np.isfinite(guess)):
        bad = ", ".join(f"{x:g}" for x in w[~np.isfinite(guess)])
        raise ConfigError(f"--onset: no instability predicted below the breaking limit at "
                          f"{bad} rad/s; choose frequencies inside a tongue")
    res = onset_amplitudes(cfg, w, 0.5 * guess, 2.0 * guess, duration=duration, seed=seed,
                           model=model, progress=True, journal=journal)
    out = []
    for o, f, c in zip(res, fl, cf, strict=True):
        td = o.amplitude
        out.append({"omega": o.omega, "time_domain": td, "floquet": f, "closed_form": c,
                    "difference_floquet": None if td is None else td / f - 1,
                    "difference_closed_form": None if td is None else td / c - 1,
                    "bracket": list(o.bracket)})
    return out


def orbit_check(cfg, system, model, omegas, journal=None) -> list[dict]:
    """Orbit-Floquet onset amplitudes at `omegas`, bracketed around the linear Floquet's."""
    from tether_env.analysis import stability as S
    from tether_env.experiments.onset import orbit_critical_amplitudes

    w = np.atleast_1d(omegas)
    fl = S.floquet_critical_amplitude(system, w)["critical_amplitude"]
    if np.any(~np.isfinite(fl)):
        bad = ", ".join(f"{x:g}" for x in w[~np.isfinite(fl)])
        raise ConfigError(f"--orbit: the Floquet analysis finds no instability below the "
                          f"breaking limit at {bad} rad/s; choose frequencies inside a tongue")
    res = orbit_critical_amplitudes(cfg, w, 0.5 * fl, 2.0 * fl, model=model, progress=True,
                                    journal=journal)
    return [{"omega": o.omega, "critical_amplitude": o.amplitude, "linear_floquet": f,
             "bracket": list(o.bracket)} for o, f in zip(res, fl, strict=True)]


def human(d: dict, lin) -> str:
    w1 = lin.pitch_frequency
    lines = [f"{d['floater']}: pitch mode w1 = {w1:.3f} rad/s, surge w2 = "
             f"{lin.surge_frequency:.3f} rad/s ({d['model']}, {d['tether']}, radiation "
             f"{d['radiation']})"]
    for t in d["tongues"]:
        m = t["minimum"]
        lines.append(f"  {t['method']:<11} {t['name']:<16} {t['omega_range'][0]:6.2f}-"
                     f"{t['omega_range'][1]:6.2f} rad/s, minimum a_c {m['amplitude'] * 100:.3g} "
                     f"cm at {m['omega']:.3f} rad/s ({m['omega'] / w1:.3f} w1)"
                     + ("  [beyond slack]" if t.get("beyond_slack") else ""))
    for c in d.get("cases", []):
        sim = c.get("subharmonic_ratio")
        lines.append(f"  {c['name']:<10} {c['omega']:5.2f} rad/s a = {c['amplitude'] * 100:.3g} "
                     f"cm: Floquet {'stable' if c['floquet_stable'] else 'UNSTABLE'}, closed "
                     f"form {'stable' if c['closed_form_stable'] else 'UNSTABLE'}"
                     + ("" if sim is None else f", simulated sub/harmonic {sim:.3g}"))
    for o in d.get("onset", []):
        td = o["time_domain"]
        lines.append(f"  onset at {o['omega']:.3f} rad/s: time domain "
                     + ("not bracketed" if td is None else f"{td * 100:.3g} cm")
                     + f", Floquet {o['floquet'] * 100:.3g} cm, closed form "
                       f"{o['closed_form'] * 100:.3g} cm")
    for o in d.get("orbit_floquet", []):
        a = o["critical_amplitude"]
        lines.append(f"  orbit Floquet at {o['omega']:.3f} rad/s: "
                     + ("not bracketed" if a is None else f"{a * 100:.3g} cm")
                     + f" (first-order Floquet {o['linear_floquet'] * 100:.3g} cm)")
    if d.get("plot"):
        lines.append(f"  plot: {d['plot']}")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    sys.exit("use: tether-env stability")

"""`tether-env waves`: synthesise a sea, report its statistics, optionally plot it."""

from __future__ import annotations

import sys

from tether_env.cli.common import add_json_flag, count, emit, non_negative, plot_file, positive
from tether_env.experiments.figures import plot_sea
from tether_env.waves import sea, synthesis


def register(sub) -> None:
    p = sub.add_parser(
        "waves", help="synthesise a sea state and report Hs, Tp of the record and target",
        description="Random-phase synthesis at x = 0 (eta = sum a_i cos(w_i t + phi_i)). "
                    "Table files: CSV with columns omega (rad/s), S (m^2 s/rad) or frequency "
                    "(Hz), S (m^2/Hz), or NetCDF (wavespectra: freq in Hz, density per Hz, "
                    "a dir dimension integrated). Record files: CSV with t (s), eta (m), or "
                    "NetCDF with variable eta on coordinate time.")
    p.add_argument("--spectrum", required=True, choices=sea.KINDS,
                   help="jonswap, pm (Pierson-Moskowitz), bretschneider/issc, regular "
                        "(energy-equivalent amplitude Hs/(2 sqrt 2) at 2 pi/Tp), table, record")
    p.add_argument("--hs", type=non_negative("--hs"), metavar="H",
                   help="significant wave height (m)")
    p.add_argument("--tp", type=positive("--tp"), metavar="T", help="peak period (s)")
    p.add_argument("--t1", type=positive("--t1"), metavar="T1",
                   help="mean period 2 pi m0/m1 (s), bretschneider/issc instead of --tp")
    p.add_argument("--gamma", type=positive("--gamma"), metavar="G",
                   help="JONSWAP peak enhancement (default 3.3)")
    p.add_argument("--depth", type=positive("--depth"), metavar="D",
                   help="water depth (m); default deep water")
    p.add_argument("--file", metavar="PATH", help="spectrum table or elevation record")
    p.add_argument("--duration", type=positive("--duration"), metavar="S",
                   help="record length (s); default 1800 (record: its own length)")
    p.add_argument("--seed", type=count("--seed", 0), default=0, metavar="N",
                   help="random seed (default 0)")
    p.add_argument("--dt", type=positive("--dt"), metavar="DT",
                   help="sampling interval (s); default Tp/40 (record: its own)")
    p.add_argument("--components", type=count("--components", 1, synthesis.MAX_COMPONENTS),
                   default=200, metavar="N",
                   help="number of wave components (default 200)")
    p.add_argument("--rayleigh", action="store_true",
                   help="Rayleigh-distributed amplitudes instead of deterministic ones")
    p.add_argument("--no-jitter", dest="jitter", action="store_false",
                   help="component frequencies at the bin centres (repeats after 2 pi/dw)")
    p.add_argument("--plot", type=plot_file, metavar="FILE.png",
                   help="plot target vs estimated spectrum and the elevation series")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    report = sea.make_sea(
        args.spectrum, hs=args.hs, tp=args.tp, t1=args.t1, gamma=args.gamma, path=args.file,
        depth=args.depth, duration=args.duration, seed=args.seed, dt=args.dt,
        n_components=args.components, rayleigh=args.rayleigh, jitter=args.jitter)
    out = report.payload
    if out.get("repeats"):
        sys.stderr.write(f"tether-env: note: the record is {out['record_duration']:g} s long; "
                         f"the replay repeats it\n")
    if args.plot:
        plot_sea(report, args.plot)
    depth = "deep water" if out["depth"] is None else f"depth {out['depth']:g} m"
    human = "\n".join([
        f"{out['spectrum']}: {out['duration']:g} s at dt {out['dt']:.4g} s, "
        f"{out['n_components']} components, seed {out['seed']}, {depth}",
        f"  target  Hs {out['hs_spectrum']:.4g} m, Tp {out['tp_spectrum']:.4g} s",
        f"  series  Hs {out['hs_series']:.4g} m, Tp {out['tp_series']:.4g} s",
        f"  breaking ratio {out['breaking_ratio']:.3f} (1 = Miche limit)",
    ])
    emit(args, out, human)

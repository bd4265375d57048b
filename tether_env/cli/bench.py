"""`tether-env bench`: environment throughput, with Gymnasium reference envs in the same run."""

from __future__ import annotations

import argparse
import dataclasses
import sys

from tether_env.cli.common import add_json_flag, bounded, count, emit
from tether_env.dynamics.budget import MAX_FLOATERS
from tether_env.errors import ConfigError
from tether_env.provenance import provenance

UNITS = {"env_steps_per_second": "sub-environment steps per wall-clock s",
         "simulated_seconds_per_second": "simulated s x environments per wall-clock s",
         "wall": "s", "ratios": "dimensionless (env-steps/s over the reference's)"}


def _sizes(text: str) -> list[int]:
    try:
        sizes = [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--num-envs must be comma-separated integers, got {text!r}") from None
    if not sizes or min(sizes) < 1 or max(sizes) > MAX_FLOATERS:
        raise argparse.ArgumentTypeError(f"--num-envs sizes must be from 1 to {MAX_FLOATERS}, "
                                         f"got {text!r}")
    return sizes


def register(sub) -> None:
    p = sub.add_parser("bench", help="environment steps per second against reference envs")
    p.add_argument("--envs", nargs="+", default=["tether_env:SPMDamper-v0"], metavar="ID",
                   help="environment ids to time (default tether_env:SPMDamper-v0)")
    p.add_argument("--num-envs", type=_sizes, default=[1, 16, 256], metavar="N,N,...",
                   help="vector sizes (default 1,16,256)")
    p.add_argument("--seconds", type=bounded("--seconds", 3600.0), default=3.0,
                   help="wall time per case, s (default 3)")
    p.add_argument("--seed", type=count("--seed", least=0), default=0)
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    import gymnasium as gym

    from tether_env.envs.throughput import env_spec, measure

    for env_id in args.envs:
        try:
            env_spec(env_id)
        except (gym.error.Error, ModuleNotFoundError):
            raise ConfigError(f"unknown environment id {env_id!r} (see `tether-env envs`)"
                              ) from None

    def log(row):
        sys.stderr.write(f"{row.env_id} {row.kind} n={row.num_envs}: "
                         f"{row.env_steps_per_second:,.0f} env-steps/s\n")

    out = measure(args.envs, args.num_envs, args.seconds, args.seed, log=log)
    payload = {"results": [dataclasses.asdict(r) for r in out["results"]],
               "reference": [dataclasses.asdict(r) for r in out["reference"]],
               "ratios": out["ratios"], "seconds_per_case": args.seconds,
               **provenance(), "units": UNITS}
    lines = [f"{'env':36s}{'kind':>8s}{'n':>6s}{'env-steps/s':>14s}{'sim-s/s':>10s}"
             + "".join(f"{'/' + name:>16s}" for name in out["ratios"][0]["over"])]
    for r, q in zip(out["results"], out["ratios"], strict=True):
        sim = f"{r.simulated_seconds_per_second:10.0f}" if r.simulated_seconds_per_second \
            else f"{'-':>10s}"
        lines.append(f"{r.env_id:36s}{r.kind:>8s}{r.num_envs:6d}{r.env_steps_per_second:14,.0f}"
                     + sim + "".join(f"{v:16.3f}" for v in q["over"].values()))
    lines.append("reference:")
    for r in out["reference"]:
        lines.append(f"{r.env_id:36s}{r.kind:>8s}{r.num_envs:6d}{r.env_steps_per_second:14,.0f}")
    emit(args, payload, "\n".join(lines))

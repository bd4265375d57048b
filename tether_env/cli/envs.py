"""`tether-env envs`: the registered environment ids."""

from __future__ import annotations

from tether_env.cli.common import add_json_flag, emit
from tether_env.envs.registration import ENVS


def register(sub) -> None:
    p = sub.add_parser("envs", help="list the registered Gymnasium environment ids")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> None:
    rows = [{"id": f"tether_env:{env_id}", "floater": floater, "control": control}
            for env_id, (floater, control) in ENVS.items()]
    human = "\n".join(f"{r['id']:36s} {r['floater']:8s} {r['control']}" for r in rows)
    emit(args, {"envs": rows}, human)

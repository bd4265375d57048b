"""`tether-env envs`: the registered environment ids, their spaces and default horizon."""

from __future__ import annotations

from tether_env.cli.common import add_json_flag, emit
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import CONTROLS

UNITS = {"control_dt": "s", "episode_duration": "s", "max_episode_steps": "control steps",
         "observation_space": "scaled channels, dimensionless (see the env docstring)",
         "action_space": "fractions of the actuator limits, dimensionless"}


def register(sub) -> None:
    p = sub.add_parser("envs", help="list the registered Gymnasium environment ids, their "
                                    "spaces and default horizon")
    add_json_flag(p)
    p.set_defaults(func=run)


def space_json(space) -> dict:
    """A Box as {shape, dtype, low, high} (bounds as lists)."""
    return {"shape": list(space.shape), "dtype": str(space.dtype),
            "low": space.low.tolist(), "high": space.high.tolist()}


def describe(env_id: str) -> dict:
    """One id as `gymnasium.make` builds it with its defaults."""
    import gymnasium as gym

    floater, control = ENVS[env_id]
    env = gym.make(env_id, disable_env_checker=True)
    try:
        settings = env.unwrapped.settings
        return {"id": f"tether_env:{env_id}", "floater": floater, "control": control,
                "observation_space": space_json(env.observation_space),
                "action_space": space_json(env.action_space),
                "observations": list(settings.channels), "actions": list(CONTROLS[control]),
                "max_episode_steps": env.spec.max_episode_steps,
                "episode_duration": settings.episode_duration,
                "control_dt": settings.control_dt}
    finally:
        env.close()


def table(rows: list[dict]) -> str:
    """The human listing: one line per id, then the observation channels."""
    head = f"{'id':36s} {'floater':8s} {'control':17s} {'obs':>4s} {'act':>4s} " \
           f"{'steps':>6s} {'dt (s)':>7s}"
    lines = [head]
    for r in rows:
        lines.append(f"{r['id']:36s} {r['floater']:8s} {r['control']:17s} "
                     f"{r['observation_space']['shape'][0]:4d} "
                     f"{r['action_space']['shape'][0]:4d} "
                     f"{r['max_episode_steps']:6d} {r['control_dt']:7.3g}")
    channels = {tuple(r["observations"]) for r in rows}
    if len(channels) == 1:
        lines.append(f"observations (every id): {', '.join(channels.pop())}")
    else:
        lines += [f"observations of {r['id']}: {', '.join(r['observations'])}" for r in rows]
    return "\n".join(lines)


def run(args) -> None:
    rows = [describe(env_id) for env_id in ENVS]
    emit(args, {"envs": rows, "units": UNITS}, table(rows))

"""`tether-env bench`: environment and training throughput over windows of whole episodes,
with Pendulum-v1, CartPoleVectorEnv and SB3 PPO on Pendulum timed in the same process
(`tether_env.envs.throughput` says what each window holds)."""

from __future__ import annotations

import argparse
import sys
import time

from tether_env.cli.common import add_json_flag, count, emit
from tether_env.errors import ConfigError

MAX_NUM_ENVS = 65_536  # the vector env's own limit
MAX_EPISODES = 1_000
MAX_VECTOR_EPISODES = 100
MAX_DURATION = 1e4  # s of simulated episode
MAX_PPO_STEPS = 10**7


def _bounded(name: str, least: int, most: int):
    """argparse type: an integer in [least, most], the message naming the option."""
    parse_count = count(name, least)

    def parse(text: str) -> int:
        value = parse_count(text)
        if value > most:
            raise argparse.ArgumentTypeError(f"{name} must be at most {most}, got {text}")
        return value

    return parse


def _size_list(name: str, text: str) -> list[int]:
    """Distinct batch sizes, ascending, from "N,N,..." (each 1-MAX_NUM_ENVS)."""
    try:
        sizes = [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{name} must be comma-separated integers, got {text!r}") from None
    if not sizes or min(sizes) < 1 or max(sizes) > MAX_NUM_ENVS:
        raise argparse.ArgumentTypeError(f"{name} sizes must be 1-{MAX_NUM_ENVS}, got "
                                         f"{text!r}")
    return sorted(set(sizes))


def _sizes(text: str) -> list[int]:
    return _size_list("--num-envs", text)


def _memory_sizes(text: str) -> tuple[int, int]:
    sizes = _size_list("--memory-sizes", text)
    if len(sizes) != 2:
        raise argparse.ArgumentTypeError(
            f"--memory-sizes must be two different sizes A,B (1-{MAX_NUM_ENVS}), got {text!r}")
    return sizes[0], sizes[1]


def _duration(name: str):
    """argparse type: an episode duration (s), positive, finite, at most MAX_DURATION."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number of seconds, got "
                                             f"{text!r}") from None
        if not 0 < value <= MAX_DURATION:  # also rejects nan
            raise argparse.ArgumentTypeError(f"{name} must be above 0 and at most "
                                             f"{MAX_DURATION:g} s, got {text}")
        return value

    return parse


def register(sub) -> None:
    p = sub.add_parser("bench", help="env and PPO steps per second against reference envs, "
                                     "over whole episodes")
    p.add_argument("--envs", nargs="+", default=["SPMDamper-v1"], metavar="ID",
                   help="tether_env ids to time (default SPMDamper-v1)")
    p.add_argument("--num-envs", type=_sizes, default=[1, 256], metavar="N,N,...",
                   help=f"native vector env sizes, 1-{MAX_NUM_ENVS} (default 1,256; the "
                        f"judged case: 4096)")
    p.add_argument("--episodes", type=_bounded("--episodes", 1, MAX_EPISODES), default=20,
                   metavar="K", help="whole episodes in the scalar windows of short episodes "
                                     "and of Pendulum-v1 (default 20: 4,000 steps, about "
                                     "0.1 s; 5 left the ratio at the mercy of one timer "
                                     "interrupt)")
    p.add_argument("--short-episode", type=_duration("--short-episode"), default=10.0,
                   metavar="S", help="episode_duration of the scalar short-episode window, s "
                                     "(default 10: 200 steps, as Pendulum-v1's episodes)")
    p.add_argument("--episode-duration", type=_duration("--episode-duration"), default=None,
                   metavar="S", help="episode of the scalar default-episode window, the "
                                     "vector windows and the memory case, s (default: the "
                                     "env's default episode)")
    p.add_argument("--vector-episodes", default=1, metavar="K",
                   type=_bounded("--vector-episodes", 1, MAX_VECTOR_EPISODES),
                   help="vector windows hold K x horizon + 1 steps: at least K resets of "
                        "every member (default 1)")
    p.add_argument("--cartpole-envs", type=_bounded("--cartpole-envs", 1, MAX_NUM_ENVS),
                   default=4096, metavar="N", help="CartPoleVectorEnv size (default 4096)")
    p.add_argument("--memory-sizes", type=_memory_sizes, default=(4, 32), metavar="A,B",
                   help="the two batch sizes of the tracemalloc memory case (default 4,32)")
    p.add_argument("--ppo-steps", type=_bounded("--ppo-steps", 0, MAX_PPO_STEPS),
                   default=16_384, metavar="N",
                   help="SB3 PPO timesteps on --ppo-config and on Pendulum-v1, "
                        "rounded up to whole rollouts; 0: no PPO (default 16384)")
    p.add_argument("--ppo-config", default="spm_damper_residual", metavar="CONFIG",
                   help="agents config of the PPO case (default spm_damper_residual, the "
                        "SPM damper's residual PPO, as in the recorded speed runs)")
    p.add_argument("--seed", type=count("--seed", least=0), default=0)
    add_json_flag(p)
    p.set_defaults(func=run)


def _check(args) -> list[str]:
    """Every input checked before anything is built: the ids (returned bare), the episode
    durations against the env settings, the PPO config."""
    from tether_env.envs.settings import EnvSettings
    from tether_env.envs.throughput import ppo_missing, tether_id

    try:
        ids = [tether_id(e) for e in args.envs]
    except ValueError as exc:
        raise ConfigError(f"--envs: {exc}") from None
    for name, value in (("--short-episode", args.short_episode),
                        ("--episode-duration", args.episode_duration)):
        if value is not None:
            try:
                EnvSettings(episode_duration=value)
            except ConfigError as exc:
                raise ConfigError(f"{name}: {exc}") from None
    if args.ppo_steps and ppo_missing() is None:
        from agents.config import load_config

        try:
            load_config(args.ppo_config)
        except ConfigError as exc:
            raise ConfigError(f"--ppo-config: {exc}") from None
    return list(dict.fromkeys(ids))


def run(args) -> None:
    ids = _check(args)
    from tether_env.envs.throughput import UNITS, measure

    out = measure(ids, args.num_envs, episodes=args.episodes,
                  short_duration=args.short_episode, episode_duration=args.episode_duration,
                  vector_episodes=args.vector_episodes, cartpole_envs=args.cartpole_envs,
                  ppo_config=args.ppo_config, ppo_steps=args.ppo_steps,
                  memory_sizes=args.memory_sizes, seed=args.seed,
                  log=_logger())
    settings = {k: getattr(args, k) for k in (
        "num_envs", "episodes", "short_episode", "episode_duration", "vector_episodes",
        "cartpole_envs", "memory_sizes", "ppo_steps", "ppo_config", "seed")}
    payload = {"units": UNITS, "settings": {"envs": ids, **settings}, **out}
    emit(args, payload, human(out))


def _logger():
    """Progress lines on stderr, prefixed by the seconds since the command started."""
    t0 = time.perf_counter()
    return lambda text: sys.stderr.write(f"[{time.perf_counter() - t0:6.1f} s] {text}\n")


def _f(value, spec: str = ",.0f") -> str:
    return "-" if value is None else format(value, spec)


def human(out: dict) -> str:
    """The table of `tether-env bench` without --json."""
    res, refs, m = out["results"], out["references"], out["machine"]
    lines = [f"rev {str(m['git_revision'])[:10]}, {m['cpu_count']} CPUs, load average "
             f"{_f(m['load_average_at_start'], '.2f')} at start, "
             f"{_f(m['load_average_at_end'], '.2f')} at end"]
    pendulum = refs["Pendulum-v1"]
    lines.append(f"scalar (steps/s)        with resets  without  default episode"
                 f"   Pendulum-v1 {_f(pendulum['steps_per_second'])} / "
                 f"{_f(pendulum['steps_per_second_without_resets'])}")
    for env_id, sc in res["scalar"].items():
        s, d = sc["short_episodes"], sc["default_episode"]
        q = out["ratios"][env_id]["scalar/Pendulum-v1"]
        lines.append(f"  {env_id:22s}{_f(s['steps_per_second']):>12s}"
                     f"{_f(s['steps_per_second_without_resets']):>9s}"
                     f"{_f(d['steps_per_second']):>17s}   x Pendulum-v1 "
                     f"{_f(q['with_resets'], '.3f')} / {_f(q['without_resets'], '.3f')}")
    cart = next(v for k, v in refs.items() if k.startswith("CartPoleVectorEnv"))
    lines.append(f"vector (env-steps/s)    with resets  stepping  reset ms/member  "
                 f"CartPoleVectorEnv({cart['num_envs']}) {_f(cart['env_steps_per_second'])}")
    for env_id, rows in res["vector"].items():
        ratios = next(v for k, v in out["ratios"][env_id].items() if k.startswith("vector/"))
        for n, r in rows.items():
            lines.append(f"  {env_id + ' n=' + n:22s}{_f(r['env_steps_per_second']):>12s}"
                         f"{_f(r['env_steps_per_second_stepping_only']):>10s}"
                         f"{_f(1e3 * r['reset_seconds_per_member'], '.2f'):>17s}"
                         f"  x CartPole {_f(ratios[n]['with_resets'], '.4f')} / "
                         f"{_f(ratios[n]['stepping_only'], '.4f')}")
    for env_id, mem in res["memory"].items():
        lines.append(f"memory {env_id}: {_f(mem['bytes_per_member'] / 1e3)} kB/member held, "
                     f"{_f(mem['peak_bytes_per_member'] / 1e3)} kB/member at the peak "
                     f"(tracemalloc, {mem['sizes'][0]} -> {mem['sizes'][1]} members)")
    ppo = res["ppo"]
    if "skipped" in ppo:
        lines.append(f"PPO: {ppo['skipped']}")
    else:
        ref = refs["ppo/Pendulum-v1"]
        lines.append(f"PPO {ppo['config']}: {_f(ppo['timesteps_per_second'])} steps/s; "
                     f"Pendulum-v1: {_f(ref['timesteps_per_second'])} steps/s (x "
                     f"{_f(out['ratios']['ppo/Pendulum-v1'], '.3f')})")
    return "\n".join(lines)

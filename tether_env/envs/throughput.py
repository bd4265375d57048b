"""Environment throughput: steps per wall-clock second of the tether_env environments, with
Gymnasium's own reference environments timed in the same run so that the ratios, not the
machine, are what a reader compares.

Every case steps random actions (seeded) for about `seconds` of wall time after a short
untimed warm-up (numba compilation, thread pool start). Scalar environments are reset when
an episode ends (the reset is timed: it is part of what training pays). Vector
environments autoreset. `env_steps_per_second` counts sub-environment steps: num_envs times
the vector steps.
"""

from __future__ import annotations

import importlib
import time
from dataclasses import dataclass

import gymnasium as gym

import tether_env  # noqa: F401  (registers the ids)

REFERENCE_ENVS = ("CartPole-v1", "Pendulum-v1")
WARMUP_STEPS = 5


@dataclass(frozen=True)
class Throughput:
    """One timed case. Rates are per wall-clock second."""

    env_id: str
    kind: str  # "scalar" or "vector"
    num_envs: int
    steps: int  # calls of step()
    wall: float  # s
    env_steps_per_second: float  # sub-environment steps / s
    simulated_seconds_per_second: float | None  # env time / wall time (None: no time step)


def env_spec(env_id: str):
    """The registry entry of `env_id`, importing the module of a "module:Name-vN" id first
    as `gym.make` does. Raises gymnasium.error.Error or ModuleNotFoundError if unknown."""
    if ":" in env_id:
        module, env_id = env_id.split(":", 1)
        importlib.import_module(module)
    return gym.spec(env_id)


def _timed(env, env_id: str, kind: str, num_envs: int, seconds: float, seed: int,
           step) -> Throughput:
    """Seed and reset `env`, warm up, then call `step(env)` for `seconds` of wall time."""
    env.action_space.seed(seed)
    env.reset(seed=seed)
    for _ in range(WARMUP_STEPS):
        step(env)
    steps, t0 = 0, time.perf_counter()
    while True:
        step(env)
        steps += 1
        wall = time.perf_counter() - t0
        if wall >= seconds:
            break
    dt = getattr(getattr(env.unwrapped, "settings", None), "control_dt", None)
    env.close()
    rate = num_envs * steps / wall
    return Throughput(env_id, kind, num_envs, steps, wall, rate, rate * dt if dt else None)


def _scalar_step(env) -> None:
    _, _, term, trunc, _ = env.step(env.action_space.sample())
    if term or trunc:
        env.reset()


def time_scalar(env_id: str, seconds: float, seed: int = 0, **kwargs) -> Throughput:
    """Steps per second of `gym.make(env_id)` under random actions."""
    return _timed(gym.make(env_id, **kwargs), env_id, "scalar", 1, seconds, seed,
                  _scalar_step)


def time_vector(env_id: str, num_envs: int, seconds: float, seed: int = 0,
                **kwargs) -> Throughput:
    """Sub-environment steps per second of `gym.make_vec(env_id, num_envs)`: the native
    vector env where the id has one, else Gymnasium's synchronous vectorisation."""
    mode = "vector_entry_point" if env_spec(env_id).vector_entry_point else "sync"
    env = gym.make_vec(env_id, num_envs, vectorization_mode=mode, **kwargs)
    return _timed(env, env_id, "vector", num_envs, seconds, seed,
                  lambda e: e.step(e.action_space.sample()))


def measure(env_ids, num_envs, seconds: float, seed: int = 0, log=None) -> dict:
    """Time every env id and every reference env, scalar and at each vector size.

    Returns {"results": [...], "reference": [...], "ratios": [...]}: a ratio is a tether_env
    case's env-steps/s over each reference env's at the same kind and num_envs.
    """
    def run(ids):
        rows = []
        for env_id in ids:
            rows.append(time_scalar(env_id, seconds, seed))
            if log:
                log(rows[-1])
            for n in num_envs:
                rows.append(time_vector(env_id, n, seconds, seed))
                if log:
                    log(rows[-1])
        return rows

    results, reference = run(env_ids), run(REFERENCE_ENVS)
    ref = {(r.env_id, r.kind, r.num_envs): r.env_steps_per_second for r in reference}
    ratios = [{"env_id": r.env_id, "kind": r.kind, "num_envs": r.num_envs,
               "over": {name: r.env_steps_per_second / ref[(name, r.kind, r.num_envs)]
                        for name in REFERENCE_ENVS}} for r in results]
    return {"results": results, "reference": reference, "ratios": ratios}

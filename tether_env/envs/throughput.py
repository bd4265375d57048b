"""Environment throughput over windows of whole episodes, with Gymnasium's reference
environments (Pendulum-v1, CartPoleVectorEnv) and SB3 PPO on Pendulum timed in the same
process, so that the ratios, not the machine, are what a reader compares.

What a window contains is fixed before it starts, never "whatever fits in N seconds":

- scalar (`gym.make`, random actions): a seeded reset, then steps until `episodes` whole
  episodes have ended, each next one started by a timed reset. Timed: the env's `reset()`
  and `step()` calls (action sampling is outside the clock). With resets: steps over the
  time of both; without: steps over the time of the steps alone.
- vector (`gym.make_vec(..., vectorization_mode="vector_entry_point")`, random actions,
  next-step autoreset): a seeded full `reset()` (timed on its own: the reset time per
  member), then `episodes x horizon + 1` vector steps. Every member's episode ends within
  `horizon` steps and it is reset on the step after, so the window holds at least
  `episodes` resets of every member. With resets: every step of the window; stepping only:
  the window's steps in which no member was reset.
- memory: traced allocations (tracemalloc: Python objects and numpy buffers) of building,
  resetting and stepping a batch, at two batch sizes, held by the live env and at the
  peak; per member is the growth between the sizes over the members added. Also the RSS
  growth of building and resetting each timed vector case, over its members.

`env_steps` count sub-environment steps: num_envs times the vector steps.
"""

from __future__ import annotations

import math
import os
import time
import tracemalloc

import gymnasium as gym
import numpy as np

import tether_env  # noqa: F401  (registers the ids)
from tether_env.envs.registration import ENVS

PENDULUM = "Pendulum-v1"
CARTPOLE = "CartPole-v1"  # its vector entry point is CartPoleVectorEnv
CARTPOLE_NAME = "CartPoleVectorEnv"
WARMUP_STEPS = 1000  # at most: the warm-up ends with the first episode's end
WARMUP_MEMBERS = 2
MEMORY_SIZES = (4, 32)  # members of the two tracemalloc'd batches
MEMORY_STEPS = 3
UNITS = {
    "steps_per_second": "env steps per wall-clock s (scalar)",
    "env_steps_per_second": "sub-environment steps per wall-clock s (num_envs x vector "
                            "steps / s)",
    "wall": "s (time inside the env's reset/step calls)",
    "reset_seconds": "s", "reset_seconds_per_member": "s",
    "bytes_per_member": "bytes", "rss_growth_per_member": "bytes",
    "peak_traced_bytes": "bytes", "held_traced_bytes": "bytes",
    "peak_bytes_per_member": "bytes", "rss_before": "bytes", "rss_after_reset": "bytes",
    "episode_duration": "s", "timesteps_per_second": "PPO timesteps (env steps) per "
                                                     "wall-clock s of model.learn()",
    "load_average": "1-minute load average", "ratios": "dimensionless (rate over the "
                                                       "reference's rate)",
}


def tether_id(env_id: str) -> str:
    """The registered id of a tether_env id given with or without the `tether_env:` prefix;
    ValueError naming the allowed ids otherwise."""
    bare = env_id.split(":", 1)[1] if env_id.startswith("tether_env:") else env_id
    if bare not in ENVS:
        raise ValueError(f"unknown environment id {env_id!r} (allowed: "
                         f"{', '.join(ENVS)}, optionally prefixed tether_env:)")
    return bare


def rss_bytes() -> int | None:
    """Resident set size of this process (bytes), or None where /proc is missing."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return None


def load_average() -> float | None:
    """1-minute load average, or None where the OS has none."""
    try:
        return os.getloadavg()[0]
    except (OSError, AttributeError):
        return None


# --- scalar -----------------------------------------------------------------------------
def _timed_call(fn, *args, **kwargs):
    t0 = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - t0


def _warm_up(env, seed: int) -> None:
    """Untimed reset, steps up to the first episode's end (at most WARMUP_STEPS) and a
    reset: numba compilation and the loading of its cached functions, the table refills'
    and the episode end's code paths, caches, the thread pool. Five steps were too few: a
    first refill loading its compiled code inside a 1,000-step window doubled its time."""
    env.action_space.seed(seed + 1)
    env.reset(seed=seed + 1)
    for _ in range(WARMUP_STEPS):
        _, _, term, trunc, _ = env.step(env.action_space.sample())
        if np.any(term) or np.any(trunc):
            break
    env.reset(seed=seed + 2)


def _warm_up_vector(env_id: str, seed: int, **kwargs) -> None:
    """`_warm_up` on a small native vector env of `env_id`, closed after."""
    env = make_vec(env_id, WARMUP_MEMBERS, **kwargs)
    _warm_up(env, seed)
    env.close()


def scalar_window(env, episodes: int, seed: int) -> dict:
    """Random actions over `episodes` whole episodes of `env`, resets timed (module doc)."""
    _warm_up(env, seed)
    env.action_space.seed(seed)
    _, reset_wall = _timed_call(env.reset, seed=seed)
    step_wall, steps, ended = 0.0, 0, 0
    while ended < episodes:
        action = env.action_space.sample()
        (_, _, term, trunc, _), dt = _timed_call(env.step, action)
        step_wall += dt
        steps += 1
        if term or trunc:
            ended += 1
            if ended < episodes:
                _, dt = _timed_call(env.reset)
                reset_wall += dt
    env.close()
    wall = step_wall + reset_wall
    return {"episodes": episodes, "steps": steps, "wall": wall, "step_wall": step_wall,
            "reset_wall": reset_wall, "steps_per_second": steps / wall,
            "steps_per_second_without_resets": steps / step_wall,
            "reset_seconds": reset_wall / episodes}


def time_scalar(env_id: str, episodes: int, seed: int, **kwargs) -> dict:
    """`scalar_window` of `gym.make(env_id, **kwargs)`; records the episode settings."""
    env = gym.make(env_id, **kwargs)
    row = {"env_id": env_id, "max_episode_steps": env.spec.max_episode_steps,
           **({"episode_duration": kwargs["episode_duration"]}
              if "episode_duration" in kwargs else {})}
    return {**row, **scalar_window(env, episodes, seed)}


# --- vector -----------------------------------------------------------------------------
def make_vec(env_id: str, num_envs: int, **kwargs):
    return gym.make_vec(env_id, num_envs, vectorization_mode="vector_entry_point", **kwargs)


def horizon(env) -> int:
    """Control steps after which every episode of the vector env `env` is truncated."""
    limits = [getattr(env, "max_episode_steps", None), getattr(env.spec, "max_episode_steps",
                                                               None)]
    settings = getattr(env, "settings", None)
    if settings is not None:
        limits.append(settings.max_steps)
    limits = [int(v) for v in limits if v is not None and v > 0]
    if not limits:
        raise ValueError(f"{env.spec.id}: no episode horizon, so no window of whole episodes")
    return min(limits)


def vector_window(env, episodes: int, seed: int) -> dict:
    """Timed full reset, then `episodes x horizon + 1` random vector steps (module doc)."""
    n = env.num_envs
    h = horizon(env)
    env.action_space.seed(seed)
    _, reset_wall = _timed_call(env.reset, seed=seed)
    rss_reset = rss_bytes()
    steps = episodes * h + 1
    wall = clean_wall = 0.0
    clean_steps = member_resets = 0
    pending = np.zeros(n, bool)  # members reset by the next step (next-step autoreset)
    for _ in range(steps):
        action = env.action_space.sample()
        (_, _, term, trunc, _), dt = _timed_call(env.step, action)
        wall += dt
        resets = int(np.count_nonzero(pending))
        member_resets += resets
        if resets == 0:
            clean_wall += dt
            clean_steps += 1
        pending = np.logical_or(term, trunc)
    env.close()
    return {"num_envs": n, "horizon": h, "episodes": episodes, "steps": steps,
            "env_steps": n * steps, "wall": wall, "member_resets": member_resets,
            "env_steps_per_second": n * steps / wall,
            "steps_without_resets": clean_steps,
            "env_steps_per_second_stepping_only": (n * clean_steps / clean_wall
                                                   if clean_steps else None),
            "reset_seconds": reset_wall, "reset_seconds_per_member": reset_wall / n,
            "rss_after_reset": rss_reset}


def time_vector(env_id: str, num_envs: int, episodes: int, seed: int, warm_up: bool = True,
                **kwargs) -> dict:
    """`vector_window` of the native vector env, after an untimed warm-up on a small batch
    (unless `warm_up` is False); with the RSS growth of building and resetting it."""
    if warm_up:
        _warm_up_vector(env_id, seed, **kwargs)
    before = rss_bytes()
    row = vector_window(make_vec(env_id, num_envs, **kwargs), episodes, seed)
    after = row.pop("rss_after_reset")
    growth = (after - before) / num_envs if before is not None and after is not None \
        else None
    return {"env_id": env_id, **row, "rss_before": before, "rss_after_reset": after,
            "rss_growth_per_member": growth}


# --- memory -----------------------------------------------------------------------------
def traced_bytes(env_id: str, num_envs: int, seed: int, **kwargs) -> tuple[int, int]:
    """(held, peak) tracemalloc bytes of building, resetting and stepping `num_envs`
    members: held with the env still alive after the steps; peak the most at any time
    during the reset and steps (the transients of building the model, which do not grow
    with the members, are left out)."""
    tracemalloc.start()
    try:
        env = make_vec(env_id, num_envs, **kwargs)
        env.action_space.seed(seed)
        tracemalloc.reset_peak()
        env.reset(seed=seed)
        for _ in range(MEMORY_STEPS):
            env.step(env.action_space.sample())
        held, peak = tracemalloc.get_traced_memory()
        env.close()
        return held, peak
    finally:
        tracemalloc.stop()


def memory_per_member(env_id: str, seed: int, sizes=MEMORY_SIZES, warm_up: bool = True,
                      **kwargs) -> dict:
    """Growth of the traced memory per member added between two batch sizes: held by the
    live env after reset and steps (`bytes_per_member`), and of the peak. `warm_up` False:
    the env's caches are already filled (else one small env is reset untraced first)."""
    small, large = sizes
    if warm_up:  # lazily filled caches (of a reset too) are not the members' memory
        _warm_up_vector(env_id, seed, **kwargs)
    traced = {n: traced_bytes(env_id, n, seed, **kwargs) for n in sizes}
    per = [(traced[large][k] - traced[small][k]) / (large - small) for k in (0, 1)]
    return {"env_id": env_id, "method": "tracemalloc (Python objects and numpy buffers), "
                                        "growth between two batch sizes over the members "
                                        "added",
            "sizes": list(sizes),
            "held_traced_bytes": {str(n): t[0] for n, t in traced.items()},
            "peak_traced_bytes": {str(n): t[1] for n, t in traced.items()},
            "bytes_per_member": per[0], "peak_bytes_per_member": per[1]}


# --- PPO --------------------------------------------------------------------------------
def ppo_missing() -> str | None:
    """Why end-to-end PPO cannot be timed here (None: it can)."""
    try:
        import stable_baselines3  # noqa: F401
        import torch  # noqa: F401

        import agents.train  # noqa: F401
    except ImportError as exc:
        return f"skipped: {exc.name or exc} is not installed (the [train] extra)"
    return None


def _learn_rate(model, timesteps: int) -> dict:
    t0 = time.perf_counter()
    model.learn(total_timesteps=timesteps)
    wall = time.perf_counter() - t0
    done = int(model.num_timesteps)
    model.get_env().close()
    return {"timesteps": done, "wall": wall, "timesteps_per_second": done / wall}


def pendulum_venv(n_envs: int, normalize: bool, gamma: float, seed: int):
    """DummyVecEnv of `n_envs` Pendulum-v1 with the monitor and normalisation of the
    training env (agents.train.make_training_env)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor, VecNormalize

    venv = DummyVecEnv([lambda: gym.make(PENDULUM)] * n_envs)
    venv.seed(seed)
    venv = VecMonitor(venv)
    return VecNormalize(venv, norm_obs=True, norm_reward=True, gamma=gamma) if normalize \
        else venv


def time_ppo(config_name: str, timesteps: int) -> dict:
    """SB3 PPO steps/s on the agents config `config_name` (its env, VecNormalize and
    hyper-parameters, built as agents.train does) and on Pendulum-v1 with the same n_envs
    and hyper-parameters, `timesteps` each (rounded up to whole rollouts by SB3)."""
    import torch

    from agents.config import load_config
    from agents.train import build_model, make_training_env

    config = load_config(config_name)
    torch.set_num_threads(config.torch_threads)
    main = _learn_rate(build_model(config, make_training_env(config)), timesteps)
    venv = pendulum_venv(config.n_envs, config.ppo.normalize, config.ppo.gamma, config.seed)
    ref = _learn_rate(build_model(config, venv), timesteps)
    common = {"n_envs": config.n_envs, "n_steps": config.ppo.n_steps,
              "torch_threads": config.torch_threads}
    return {"config": config_name, "env_id": config.env_id, **common, **main,
            "reference": {"env_id": PENDULUM, "wrapper": "DummyVecEnv", **common, **ref}}


# --- the whole run ----------------------------------------------------------------------
def ratio(a: float | None, b: float | None) -> float | None:
    return a / b if a is not None and b and math.isfinite(a) else None


def machine_facts() -> dict:
    """Provenance (git revision, versions, CPU count, numba threads) and library versions."""
    from tether_env.provenance import provenance

    facts = provenance()
    extra = {}
    for name in ("torch", "stable_baselines3"):
        try:
            extra[name] = __import__(name).__version__
        except ImportError:
            extra[name] = None
    return {**facts.pop("machine"), **extra, **facts}


def scalar_ratios(row: dict, short: dict, pendulum: dict) -> dict:
    """A tether env's scalar rates over Pendulum-v1's, measured the same way."""
    return {"with_resets": ratio(short["steps_per_second"], pendulum["steps_per_second"]),
            "without_resets": ratio(short["steps_per_second_without_resets"],
                                    pendulum["steps_per_second_without_resets"]),
            "default_episode_with_resets": ratio(row["steps_per_second"],
                                                 pendulum["steps_per_second"])}


def vector_ratios(row: dict, cartpole: dict) -> dict:
    """A vector case's rates over CartPoleVectorEnv's whole-window rate (its resets are
    masked array updates inside its step, part of its stepping)."""
    return {"with_resets": ratio(row["env_steps_per_second"], cartpole["env_steps_per_second"]),
            "stepping_only": ratio(row["env_steps_per_second_stepping_only"],
                                   cartpole["env_steps_per_second"])}


def measure(env_ids, sizes, *, episodes: int, short_duration: float,
            episode_duration: float | None, vector_episodes: int, cartpole_envs: int,
            ppo_config: str, ppo_steps: int, memory_sizes=MEMORY_SIZES, seed: int = 0,
            log=None) -> dict:
    """Every case of `tether-env bench` and its references, in this process (module doc).
    `episode_duration` None: the env's default episode. `ppo_steps` 0: no PPO."""
    log = log or (lambda text: None)
    facts = {**machine_facts(), "load_average_at_start": load_average()}  # before any edit
    default = {} if episode_duration is None else {"episode_duration": episode_duration}
    results: dict = {"scalar": {}, "vector": {}, "memory": {}}
    # Pendulum-v1 just before the scalar windows, so that both run in the same state of the
    # machine (after the vector cases, numba's threads may still be winding down)
    pendulum = time_scalar(PENDULUM, episodes, seed)
    log(f"{PENDULUM}: {pendulum['steps_per_second']:,.0f} steps/s with resets")
    for env_id in env_ids:
        short = time_scalar(env_id, episodes, seed, episode_duration=short_duration)
        log(f"{env_id} scalar, {episodes} episodes of {short_duration:g} s: "
            f"{short['steps_per_second']:,.0f} steps/s with resets")
        full = time_scalar(env_id, 1, seed, **default)
        log(f"{env_id} scalar, one default episode: {full['steps_per_second']:,.0f} steps/s")
        results["scalar"][env_id] = {"short_episodes": short, "default_episode": full}
        results["vector"][env_id] = {}
        for k, n in enumerate(sizes):
            row = time_vector(env_id, n, vector_episodes, seed, warm_up=k == 0, **default)
            results["vector"][env_id][str(n)] = row
            log(f"{env_id} vector n={n}: {row['env_steps_per_second']:,.0f} env-steps/s "
                f"with resets, reset {1e3 * row['reset_seconds_per_member']:.2f} ms/member")
    _warm_up_vector(CARTPOLE, seed)
    cartpole = {"name": CARTPOLE_NAME, **vector_window(make_vec(CARTPOLE, cartpole_envs),
                                                       vector_episodes, seed)}
    log(f"{CARTPOLE_NAME}({cartpole_envs}): {cartpole['env_steps_per_second']:,.0f} "
        f"env-steps/s")
    for env_id in env_ids:
        results["memory"][env_id] = memory_per_member(env_id, seed, memory_sizes,
                                                      warm_up=False, **default)
        log(f"{env_id} memory: {results['memory'][env_id]['bytes_per_member'] / 1e3:,.0f} "
            f"kB/member (tracemalloc)")
    references = {PENDULUM: pendulum, f"{CARTPOLE_NAME}({cartpole_envs})": cartpole}
    ratios: dict = {}
    for env_id in env_ids:
        sc = results["scalar"][env_id]
        ratios[env_id] = {
            f"scalar/{PENDULUM}": scalar_ratios(sc["default_episode"], sc["short_episodes"],
                                                pendulum),
            f"vector/{CARTPOLE_NAME}({cartpole_envs})": {
                n: vector_ratios(row, cartpole) for n, row in results["vector"][env_id].items()}}
    missing = ppo_missing() if ppo_steps else "skipped: --ppo-steps 0"
    if missing is None:
        ppo = time_ppo(ppo_config, ppo_steps)
        references[f"ppo/{PENDULUM}"] = ppo.pop("reference")
        results["ppo"] = ppo
        ratios[f"ppo/{PENDULUM}"] = ratio(ppo["timesteps_per_second"],
                                          references[f"ppo/{PENDULUM}"]
                                          ["timesteps_per_second"])
        log(f"PPO {ppo_config}: {ppo['timesteps_per_second']:,.0f} steps/s, on {PENDULUM} "
            f"{references[f'ppo/{PENDULUM}']['timesteps_per_second']:,.0f}")
    else:
        results["ppo"] = {"config": ppo_config, "skipped": missing}
    facts["load_average_at_end"] = load_average()
    return {"machine": facts, "results": results,
            "references": references, "ratios": ratios}

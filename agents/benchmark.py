"""Benchmark runner: every policy on the same seeded episodes, batched through the vector env.

Episode k of every policy starts from `reset(seed=first_seed + k)`, so all policies meet the
same sea states, pretensions and initial pitch. The results file (`benchmark.json`) is
rewritten after each policy, so a failure keeps every policy that finished (and the failure
is recorded before it propagates). Metrics: see `agents.metrics`; the pitch and damper
series are read from the (float32, clipped) observations, scaled back to rad and N m s/rad.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from agents.baselines import ConstantDamper, Passive, PitchScheduledDamper
from agents.config import AgentConfig, env_settings
from agents.metrics import UNITS, episode_metrics, summarise
from tether_env.config.floater import load_floater
from tether_env.envs.core import CONTROLS, OBSERVATIONS, EnvSettings
from tether_env.envs.floater_env import TetheredFloaterVectorEnv
from tether_env.files import make_dir, write_json
from tether_env.provenance import provenance

RESULTS = "benchmark.json"
PITCH = OBSERVATIONS.index("pitch")
DAMPER = OBSERVATIONS.index("damper")

Policy = Callable[[np.ndarray], np.ndarray]


def baseline_policies() -> list[tuple[str, Policy]]:
    return [("passive", Passive()), ("constant_1.0", ConstantDamper(1.0)),
            ("constant_0.5", ConstantDamper(0.5)), ("pitch_scheduled", PitchScheduledDamper())]


def default_policies(model_path: str | Path | None = None) -> list[tuple[str, Policy]]:
    """The baselines, and PPO when a model is given (with its vecnormalize.pkl beside it)."""
    policies = baseline_policies()
    if model_path is not None:
        from agents.ppo_policy import PPOPolicy

        policies.append(("ppo", PPOPolicy.from_path(model_path)))
    return policies


def run_episodes(policy: Policy, settings: EnvSettings, seeds: list[int], band: float,
                 keep: int | None = None) -> tuple[list[dict], dict | None]:
    """All `seeds` episodes of `policy` at once; per-episode metrics and, for episode index
    `keep` (-1: the episode with the most sub-harmonic pitch), its time series (time s,
    pitch rad, damper command and state N m s/rad, and its index)."""
    venv = TetheredFloaterVectorEnv(len(seeds), settings=settings)
    c_max = load_floater(settings.floater).actuators.damper_max
    damper_dims = [k for k, name in enumerate(CONTROLS[settings.control]) if name == "damper"]
    obs, _ = venv.reset(seed=list(seeds))
    n, steps = len(seeds), int(round(settings.episode_duration / settings.control_dt))
    pitch = np.zeros((n, steps))
    damper = np.zeros((n, steps))
    actions = np.zeros((n, steps, venv.single_action_space.shape[0]))
    returns, length = np.zeros(n), np.zeros(n, int)
    alive, ended, final = np.ones(n, bool), np.zeros(n, bool), [None] * n
    for k in range(steps):
        a = np.asarray(policy(obs), np.float32)
        if a.shape != (n, actions.shape[2]) or not np.all(np.isfinite(a)):
            raise ValueError(f"policy {policy!r} returned actions of shape {a.shape} "
                             f"(expected {(n, actions.shape[2])}, finite)")
        a = np.clip(a, -1, 1)
        obs, rewards, terminated, truncated, _ = venv.step(a)
        actions[alive, k] = a[alive]
        pitch[alive, k] = obs[alive, PITCH] * settings.pitch_scale
        damper[alive, k] = obs[alive, DAMPER] * c_max
        returns[alive] += rewards[alive]
        length[alive] += 1
        for i in np.flatnonzero(alive & (terminated | truncated)):
            final[i] = venv.member_info(i)
            ended[i] = bool(terminated[i])
        alive &= ~(terminated | truncated)
        if not alive.any():
            break
    for i in np.flatnonzero(alive):  # safety: episodes cut by the step budget
        final[i] = venv.member_info(i)
    venv.close()
    episodes = []
    for i, seed in enumerate(seeds):
        m = length[i]
        row = {"seed": int(seed), "return": float(returns[i]), "steps": int(m),
               "terminated": bool(ended[i]),
               **episode_metrics(pitch[i, :m], actions[i, :m], settings.control_dt,
                                 venv.pitch_frequency, band, damper_dims),
               "max_tension": final[i]["max_tension"], "min_tension": final[i]["min_tension"],
               "slack_time": final[i]["slack_time"], "pretension": final[i]["pretension"],
               "sea_state": final[i]["sea_state"]}
        episodes.append(row)
    series = None
    if keep is not None:
        if keep < 0:
            keep = int(np.argmax([e["subharmonic_pitch"] for e in episodes]))
        m = length[keep]
        command = 0.5 * (actions[keep, :m, damper_dims[0]] + 1) * c_max if damper_dims else \
            np.zeros(m)
        series = {"seed": int(seeds[keep]), "index": keep,
                  "time": (np.arange(1, m + 1) * settings.control_dt).tolist(),
                  "pitch": pitch[keep, :m].tolist(), "damper_command": command.tolist(),
                  "damper": damper[keep, :m].tolist()}
    return episodes, series


def run_benchmark(config: AgentConfig, out_dir: str | Path, model_path: str | Path | None = None,
                  policies: list[tuple[str, Policy]] | None = None,
                  progress: Callable[[str], None] | None = None) -> dict:
    """Evaluate `policies` (default: the baselines, plus PPO if `model_path`) on the
    config's benchmark episodes; writes and returns the results payload."""
    out = make_dir(out_dir)
    if policies is None:
        policies = default_policies(model_path)
    settings = env_settings(config)
    seeds = config.eval_seeds
    _set_torch_threads(config.torch_threads)
    probe = TetheredFloaterVectorEnv(1, settings=settings)
    payload = {"config": config.to_dict(), **provenance(),
               "env_settings": dataclasses.asdict(settings), "seeds": seeds,
               "pitch_frequency": probe.pitch_frequency,
               "model": str(model_path) if model_path is not None else None,
               "units": UNITS, "results": [], "failed": None}
    probe.close()
    path = out / RESULTS
    write_json(path, payload)
    keep = config.benchmark.representative
    for name, policy in policies:
        if progress is not None:
            progress(f"benchmark: {name} on {len(seeds)} episodes")
        t0 = time.perf_counter()
        try:
            episodes, series = run_episodes(policy, settings, seeds, config.benchmark.band,
                                            keep=keep)
            keep = payload["representative"] = series["index"]  # -1 resolved on the first
        except BaseException as exc:
            payload["failed"] = {"policy": name, "error": f"{type(exc).__name__}: {exc}"}
            write_json(path, payload)
            raise
        payload["results"].append({"policy": name, "description": repr(policy),
                                   "wall_time": time.perf_counter() - t0,
                                   "summary": summarise(episodes), "episodes": episodes,
                                   "series": series})
        write_json(path, payload)
    return payload


def _set_torch_threads(n: int) -> None:
    try:
        import torch
    except ImportError:
        return
    torch.set_num_threads(n)


def table(payload: dict) -> list[dict]:
    """One row per policy: the headline numbers (means over the episodes)."""
    rows = []
    for r in payload["results"]:
        s = r["summary"]
        rows.append({"policy": r["policy"], "return": s["return"]["mean"],
                     "return_std": s["return"]["std"], "rms_pitch": s["rms_pitch"]["mean"],
                     "subharmonic_pitch": s["subharmonic_pitch"]["mean"],
                     "damper_effort": s["damper_effort"]["mean"],
                     "max_tension": s["max_tension"]["max"],
                     "slack_time": s["slack_time"]["mean"], "terminated": s["terminated"]})
    return rows

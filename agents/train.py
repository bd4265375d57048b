"""PPO training (stable-baselines3) on `n_envs` floaters batched in one process.

Writes into `out_dir`: `model.zip` (+ `vecnormalize.pkl` when observations and rewards are
normalised), `checkpoints/` every `checkpoint_every` timesteps (and on failure), the log
`train_log.csv` (one row per rollout, flushed as it goes) and `train_summary.json`.

Reproducibility: PPO, torch, numpy and the training envs are seeded from `config.seed`, and
torch runs on `config.torch_threads` CPU threads; with one thread the same config and
library versions give the same model on the same machine.
"""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from agents.config import AgentConfig, env_settings
from tether_env.files import make_dir, write_json
from tether_env.provenance import provenance

MODEL = "model.zip"
VECNORMALIZE = "vecnormalize.pkl"
LOG = "train_log.csv"
SUMMARY = "train_summary.json"
LOG_COLUMNS = ("timesteps", "episodes", "mean_return", "mean_return_last100", "wall_time_s")
UNITS = {"timesteps": "control steps (all envs)", "mean_return": "reward per episode",
         "wall_time_s": "s"}


@dataclass(frozen=True)
class TrainResult:
    model_path: Path
    vecnormalize_path: Path | None
    log_path: Path
    timesteps: int
    wall_time: float  # s
    episodes: int
    final_mean_return: float | None  # mean of the last (up to) 100 training episodes


def make_training_env(config: AgentConfig):
    """SB3 VecEnv: the batched floaters, episode statistics, optional VecNormalize."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from tether_env.envs.sb3 import SB3VecEnv

    venv = VecMonitor(SB3VecEnv(config.n_envs, settings=env_settings(config)))
    if config.ppo.normalize:
        venv = VecNormalize(venv, norm_obs=True, norm_reward=True, gamma=config.ppo.gamma)
    return venv


def _callback(config: AgentConfig, out: Path, progress: Callable[[str], None] | None):
    from stable_baselines3.common.callbacks import BaseCallback

    class LogAndCheckpoint(BaseCallback):
        """A log row per rollout; a checkpoint every `checkpoint_every` timesteps."""

        def __init__(self):
            super().__init__()
            self.t0 = time.perf_counter()
            self.episodes = 0
            self.returns: list[float] = []
            self.next_checkpoint = config.checkpoint_every
            self.file = open(out / LOG, "w", newline="")  # noqa: SIM115
            self.writer = csv.writer(self.file)
            self.writer.writerow(LOG_COLUMNS)
            self.file.flush()

        def _on_step(self) -> bool:
            for info in self.locals.get("infos", []):
                if "episode" in info:
                    self.returns.append(float(info["episode"]["r"]))
            if self.num_timesteps >= self.next_checkpoint:
                save_checkpoint(self.model, out, f"{self.num_timesteps}")
                self.next_checkpoint += config.checkpoint_every
            return True

        def _on_rollout_end(self) -> None:
            self.episodes += len(self.returns)
            recent = [float(e["r"]) for e in self.model.ep_info_buffer]
            row = (self.num_timesteps, self.episodes,
                   _mean(self.returns), _mean(recent), time.perf_counter() - self.t0)
            self.writer.writerow(["" if v is None else (f"{v:.6g}" if isinstance(v, float)
                                                        else v) for v in row])
            self.file.flush()
            if progress is not None:
                last = "" if row[3] is None else f", mean return (last 100) {row[3]:.2f}"
                progress(f"train: {self.num_timesteps}/{config.total_timesteps} steps, "
                         f"{self.episodes} episodes{last}, {row[4]:.0f} s")
            self.returns = []

        def close(self) -> None:
            self.file.close()

    return LogAndCheckpoint()


def _mean(values) -> float | None:
    return float(np.mean(values)) if len(values) else None


def save_checkpoint(model, out: Path, tag: str) -> Path:
    """`checkpoints/model_TAG.zip` and, with VecNormalize, `vecnormalize_TAG.pkl`."""
    folder = make_dir(out / "checkpoints")
    path = folder / f"model_{tag}.zip"
    model.save(path)
    norm = model.get_vec_normalize_env()
    if norm is not None:
        norm.save(folder / f"vecnormalize_{tag}.pkl")
    return path


def build_model(config: AgentConfig, venv):
    """SB3 PPO with the config's hyper-parameters, on CPU."""
    from stable_baselines3 import PPO

    p = config.ppo
    return PPO("MlpPolicy", venv, learning_rate=p.learning_rate, n_steps=p.n_steps,
               batch_size=p.batch_size, n_epochs=p.n_epochs, gamma=p.gamma,
               gae_lambda=p.gae_lambda, clip_range=p.clip_range, ent_coef=p.ent_coef,
               vf_coef=p.vf_coef, max_grad_norm=p.max_grad_norm, seed=config.seed,
               device="cpu", verbose=0,
               policy_kwargs={"net_arch": list(p.net_arch), "log_std_init": p.log_std_init})


def train(config: AgentConfig, out_dir: str | Path,
          progress: Callable[[str], None] | None = None) -> TrainResult:
    """Train PPO as configured; everything goes into `out_dir` (see the module docstring)."""
    import torch

    out = make_dir(out_dir)
    torch.set_num_threads(config.torch_threads)
    venv = make_training_env(config)
    model = build_model(config, venv)
    callback = _callback(config, out, progress)
    t0 = time.perf_counter()
    try:
        model.learn(total_timesteps=config.total_timesteps, callback=callback)
    except BaseException:
        save_checkpoint(model, out, f"interrupted_{model.num_timesteps}")
        raise
    finally:
        callback.close()
        venv.close()
    wall = time.perf_counter() - t0
    model.save(out / MODEL)
    norm = model.get_vec_normalize_env()
    norm_path = None
    if norm is not None:
        norm_path = out / VECNORMALIZE
        norm.save(norm_path)
    recent = [float(e["r"]) for e in model.ep_info_buffer]
    result = TrainResult(model_path=out / MODEL, vecnormalize_path=norm_path,
                         log_path=out / LOG, timesteps=int(model.num_timesteps),
                         wall_time=wall, episodes=callback.episodes,
                         final_mean_return=_mean(recent))
    write_json(out / SUMMARY, {
        "config": config.to_dict(), **provenance(), "timesteps": result.timesteps,
        "wall_time": wall, "episodes": result.episodes,
        "final_mean_return": result.final_mean_return,
        "steps_per_second": result.timesteps / wall if wall > 0 else None,
        "model": str(result.model_path), "vecnormalize": str(norm_path) if norm_path else None,
        "units": {**UNITS, "wall_time": "s", "steps_per_second": "control steps/s",
                  "final_mean_return": "reward per episode"}})
    if progress is not None and result.final_mean_return is not None and \
            math.isfinite(result.final_mean_return):
        progress(f"train: done, {result.timesteps} steps in {wall:.0f} s")
    return result

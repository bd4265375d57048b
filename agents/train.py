"""PPO training (stable-baselines3) on `n_envs` floaters batched in one process.

Writes into `out_dir`: `model.zip` (+ `vecnormalize.pkl` when observations and rewards are
normalised, + the sidecar `model.json`), `checkpoints/model_N.zip` (+ `vecnormalize_N.pkl`,
`model_N.json`) every `checkpoint_every` timesteps, on SIGINT / SIGTERM and (as
`model_failed_N`) on failure, the log `train_log.csv` (one row per rollout, appended and
fsync'd as it goes), the learning curve `validation.csv` (timesteps, mean score, reduction
and energy of the deterministic policy on the validation cells, `agents.validation`: at
the start, every total / `validation.evaluations` timesteps and at the end), with
`validation.json` (the cells and the tuned baselines' scores on them), and
`train_summary.json`. Progress: one line (`agents.progress.ProgressLine`). Every file but
the logs is written atomically (see `agents.checkpoint` for the files of one saved model).

Interruption: SIGINT (Ctrl-C) and SIGTERM set a flag that the training callback checks at
every environment step; training stops at that step, a checkpoint of the model (policy,
optimiser, timesteps) and of the normalisation statistics of the same step is saved, and the
command exits with one line and status 130 (SIGINT) or 143 (SIGTERM). A second signal acts at
once (KeyboardInterrupt / termination) without a checkpoint.

Resume: `resume=True` (`--resume`) continues from the saved model with the most timesteps
(final model or checkpoint): the rollout it was in is discarded and collected anew from
fresh episodes, the log keeps its rows up to that step and is appended to. The config must
match the run's (everything but total_timesteps, checkpoint_every and the benchmark
settings). Without `resume`, a directory that already holds a training run is an error (the
run is never replaced silently). A resumed run is a valid continuation, not bit-identical to
an uninterrupted one (the episodes restart and the random streams are reseeded with
seed + timesteps).

Reproducibility: PPO, torch, numpy and the training envs are seeded from `config.seed`, and
torch runs on `config.torch_threads` CPU threads; with one thread the same config and
library versions give the same model on the same machine.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
import os
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from agents import checkpoint
from agents.config import AgentConfig, env_settings
from tether_env.errors import TetherEnvError
from tether_env.files import make_dir, read_text, write_json, write_text
from tether_env.provenance import provenance

MODEL = "model.zip"
VECNORMALIZE = "vecnormalize.pkl"
LOG = "train_log.csv"
SUMMARY = "train_summary.json"
CHECKPOINTS = "checkpoints"
VALIDATION = "validation.csv"
VALIDATION_INFO = "validation.json"
LOG_COLUMNS = ("timesteps", "episodes", "mean_return", "mean_return_last100", "wall_time_s")
UNITS = {"timesteps": "control steps (all envs)", "mean_return": "reward per episode",
         "wall_time_s": "s"}
EXIT_CODES = {signal.SIGINT: 130, signal.SIGTERM: 143}


@dataclass(frozen=True)
class TrainResult:
    model_path: Path
    vecnormalize_path: Path | None
    log_path: Path
    timesteps: int
    wall_time: float  # s
    episodes: int
    final_mean_return: float | None  # mean of the last (up to) 100 training episodes
    validation: list[dict] | None = None  # the learning curve's rows (validation.COLUMNS)
    validation_baselines: dict | None = None  # {baseline: its scores on the same cells}


class TrainingInterrupted(Exception):
    """Training stopped by a signal after saving `checkpoint` at `timesteps`."""

    def __init__(self, signum: int, checkpoint_path: Path, timesteps: int):
        self.signum, self.checkpoint, self.timesteps = signum, checkpoint_path, timesteps
        self.exit_code = EXIT_CODES.get(signum, 130)
        super().__init__(f"interrupted by {signal.Signals(signum).name} at {timesteps} "
                         f"timesteps; checkpoint {checkpoint_path} saved (continue with "
                         f"--resume)")


class StopFlag:
    """SIGINT and SIGTERM set `signum` (first signal) instead of ending the process; the
    previous handlers come back on exit, or at the first signal (so a second one acts)."""

    def __init__(self):
        self.signum: int | None = None
        self._previous: dict = {}

    def __enter__(self) -> StopFlag:
        if threading.current_thread() is threading.main_thread():
            for sig in EXIT_CODES:
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum, frame) -> None:
        self.signum = signum
        self._restore()

    def _restore(self) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous = {}

    def __exit__(self, *exc) -> None:
        self._restore()


@dataclass
class Progress:
    """Counters carried across a resume: episodes finished, wall time spent (s)."""

    episodes: int = 0
    wall_time: float = 0.0


def make_training_env(config: AgentConfig, stats: Path | None = None):
    """SB3 VecEnv: the batched floaters (behind the residual wrapper when the config has
    one, `agents.residual`), episode statistics, optional VecNormalize (fresh, or the
    statistics file `stats` of a resumed run)."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from tether_env.envs.sb3 import SB3VecEnv

    spec, settings = residual_spec(config), env_settings(config)
    if spec is not None and config.residual.twin_reward:
        from agents.twin import TwinRewardVecEnv

        venv = TwinRewardVecEnv(config.n_envs, spec.build_baseline(), settings=settings,
                                log_tau=config.residual.twin_log_tau)
    else:
        venv = SB3VecEnv(config.n_envs, settings=settings)
    if spec is not None:
        from agents.residual import ResidualVecEnv

        venv = ResidualVecEnv(venv, spec)
    venv = VecMonitor(venv)
    if not config.ppo.normalize:
        return venv
    if stats is None:
        return VecNormalize(venv, norm_obs=True, norm_reward=True, gamma=config.ppo.gamma)
    norm = checkpoint.load_normalizer(stats, venv.observation_space.shape[0])
    norm.set_venv(venv)
    norm.training = True
    return norm


def residual_spec(config: AgentConfig):
    """The config's `agents.residual.ResidualSpec`, None for plain PPO."""
    if not config.residual.baseline:
        return None
    from agents.residual import ResidualSpec

    return ResidualSpec.for_config(config)


class Curve:
    """The learning curve: the validation set, its rows (kept across a resume) and the
    timesteps of the next evaluation."""

    def __init__(self, config: AgentConfig, out: Path, timesteps: int, say):
        from agents.validation import COLUMNS, ValidationSet

        v = config.validation
        say(f"train: validation cells of {v.suite} (passive and the tuned baselines)")
        self.set = ValidationSet(config.env_id, v.suite, v.seeds, v.cases,
                                 env_settings(config).observations)
        self.baselines = self.set.baselines()
        write_json(out / VALIDATION_INFO, {**self.set.describe(), "suite": v.suite,
                                           "baselines": self.baselines})
        self.path, self.columns = out / VALIDATION, COLUMNS
        self.residual = residual_spec(config)
        prepare_log(self.path, timesteps, say, COLUMNS)
        self.rows = [dict(zip(COLUMNS, (int(r[0]), *map(float, r[1:])), strict=True))
                     for r in list(csv.reader(io.StringIO(read_text(self.path))))[1:]]
        self.every = max(1.0, config.total_timesteps / v.evaluations)
        self.next = self._after(timesteps - 1 if not self.rows else timesteps)

    def _after(self, timesteps: int) -> int:
        """The first evaluation point (k * every) above `timesteps`."""
        k = math.floor(timesteps / self.every) + 1 if timesteps >= 0 else 0
        return int(round(k * self.every))

    def evaluate(self, model, timesteps: int) -> dict:
        from agents.validation import LivePolicy

        policy = LivePolicy(model, model.get_vec_normalize_env())
        if self.residual is not None:
            from agents.residual import ResidualPolicy

            policy = ResidualPolicy(self.residual, policy)
        result = {"timesteps": int(timesteps), **self.set.evaluate(policy)}
        self.rows = [r for r in self.rows if r["timesteps"] < timesteps] + [result]
        with open(self.path, "a", newline="") as file:
            csv.writer(file).writerow([result["timesteps"], *(
                repr(float(result[c])) for c in self.columns[1:])])  # exact round trip
            file.flush()
            os.fsync(file.fileno())
        self.next = self._after(timesteps)
        return result


def _callback(config: AgentConfig, out: Path, line, start: Progress, stop: StopFlag,
              identity: dict, curve: Curve | None):
    from stable_baselines3.common.callbacks import BaseCallback

    class LogAndCheckpoint(BaseCallback):
        """A log row per rollout; a checkpoint every `checkpoint_every` timesteps; stops at
        the step after a signal."""

        def __init__(self):
            super().__init__()
            self.t0 = time.perf_counter()
            self.episodes = start.episodes
            self.returns: list[float] = []
            self.next_checkpoint = None
            self.file = open(out / LOG, "a", newline="")  # noqa: SIM115
            self.writer = csv.writer(self.file)

        def wall_time(self) -> float:
            return start.wall_time + time.perf_counter() - self.t0

        def info(self) -> dict:
            """Sidecar fields of a model saved now."""
            return {**identity, "episodes": self.episodes + len(self.returns),
                    "wall_time": self.wall_time()}

        def _on_step(self) -> bool:
            for info in self.locals.get("infos", []):
                if "episode" in info:
                    self.returns.append(float(info["episode"]["r"]))
            if stop.signum is not None:
                return False
            if self.next_checkpoint is None:
                every = config.checkpoint_every
                self.next_checkpoint = (self.num_timesteps - 1) // every * every + every
            if self.num_timesteps >= self.next_checkpoint:
                save_checkpoint(self.model, out, self.info())
                while self.next_checkpoint <= self.num_timesteps:
                    self.next_checkpoint += config.checkpoint_every
            note = None
            if curve is not None and self.num_timesteps >= curve.next and \
                    self.num_timesteps < config.total_timesteps:
                note = _note(curve.evaluate(self.model, self.num_timesteps))
            if line is not None:
                line.update(self.num_timesteps, note)
            return True

        def _on_training_start(self) -> None:
            if curve is not None and curve.next <= self.num_timesteps:
                note = _note(curve.evaluate(self.model, self.num_timesteps))
                if line is not None:
                    line.update(self.num_timesteps, note)

        def _on_rollout_end(self) -> None:
            self.episodes += len(self.returns)
            recent = [float(e["r"]) for e in self.model.ep_info_buffer]
            row = (self.num_timesteps, self.episodes,
                   _mean(self.returns), _mean(recent), self.wall_time())
            self.writer.writerow(["" if v is None else (f"{v:.6g}" if isinstance(v, float)
                                                        else v) for v in row])
            self.file.flush()
            os.fsync(self.file.fileno())
            self.returns = []

        def close(self) -> None:
            self.file.close()

    return LogAndCheckpoint()


def _note(row: dict) -> str:
    return f"validation score {row['score']:.3f} (reduction {row['reduction']:.2f})"


def _mean(values) -> float | None:
    return float(np.mean(values)) if len(values) else None


def save_checkpoint(model, out: Path, info: dict, tag: str | None = None) -> Path:
    """`checkpoints/model_TAG.zip` (TAG: the timesteps), its statistics and sidecar."""
    folder = make_dir(out / CHECKPOINTS)
    tag = str(model.num_timesteps) if tag is None else tag
    return checkpoint.save(model, folder / f"model_{tag}.zip", info)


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


def existing_run(out: Path) -> list[str]:
    """Names of the training files already in `out`."""
    names = [n for n in (MODEL, LOG, SUMMARY) if (out / n).exists()]
    if any((out / CHECKPOINTS).glob("model_*.zip")):
        names.append(f"{CHECKPOINTS}/")
    return names


def resume_point(out: Path) -> tuple[Path, dict] | None:
    """The saved model (final or checkpoint, with a sidecar) of most timesteps in `out`."""
    candidates = [c for c in (checkpoint.newest(out / CHECKPOINTS),) if c is not None]
    if checkpoint.sidecar_path(out / MODEL).is_file() and (out / MODEL).is_file():
        candidates.append((out / MODEL, checkpoint.read_sidecar(out / MODEL)))
    return max(candidates, key=lambda c: c[1]["timesteps"]) if candidates else None


def _check_same_training(config: AgentConfig, path: Path, info: dict) -> None:
    """TetherEnvError naming the differing keys if `path` was trained with another config."""
    if info["config_hash"] == checkpoint.training_hash(config.to_dict()):
        return
    stored = info.get("training_config") if isinstance(info.get("training_config"), dict) \
        else {}
    now = _identity(config)["training_config"]
    differ = sorted(k for k in set(stored) | set(now) if stored.get(k) != now.get(k)) or \
        ["(unknown)"]
    raise TetherEnvError(f"{path} was trained with another config ({', '.join(differ)} "
                         f"differ): train into another --out, or without --resume")


def _identity(config: AgentConfig) -> dict:
    """Sidecar fields naming the training config."""
    cfg = config.to_dict()
    keep = {k: v for k, v in cfg.items()
            if k not in ("total_timesteps", "checkpoint_every", "source", "benchmark",
                         "validation")}
    spec = residual_spec(config)
    return {"env_id": config.env_id, "config_hash": checkpoint.training_hash(cfg),
            "training_config": keep, **({} if spec is None else {"residual": spec.to_dict()})}


def prepare_log(path: Path, timesteps: int, progress: Callable[[str], None] | None,
                columns: tuple[str, ...] = LOG_COLUMNS) -> None:
    """Keep the log's rows up to `timesteps` (rows after the resumed step, or cut short by a
    kill, are dropped in one atomic rewrite); a new log gets its header."""
    header = ",".join(columns) + "\n"
    if not path.is_file():
        write_text(path, header)
        return
    rows = list(csv.reader(io.StringIO(read_text(path, "training log (CSV)"))))
    if not rows or tuple(rows[0]) != columns:
        raise TetherEnvError(f"{path}: not a training log (expected the header "
                             f"{','.join(columns)})")
    keep = [r for r in rows[1:] if len(r) == len(columns) and r[0].isdigit()
            and int(r[0]) <= timesteps]
    if len(keep) == len(rows) - 1 and read_text(path).endswith("\n"):
        return
    buffer = io.StringIO()
    csv.writer(buffer).writerows([columns, *keep])
    write_text(path, buffer.getvalue())
    if progress is not None:
        progress(f"train: {path.name}: dropped {len(rows) - 1 - len(keep)} row(s) after the "
                 f"resumed step {timesteps}")


def _start(config: AgentConfig, out: Path, resume: bool,
           progress: Callable[[str], None] | None):
    """(model, venv, Progress) fresh or from the resume point; checks the directory."""
    point = resume_point(out) if resume else None
    if not resume and existing_run(out):
        raise TetherEnvError(f"{out} already holds a training run ({', '.join(existing_run(out))})"
                             f": continue it with --resume, or train into another --out")
    if point is None:
        if resume and progress is not None:
            progress(f"train: nothing to resume in {out}: starting from 0 timesteps")
        prepare_log(out / LOG, 0, progress)
        venv = make_training_env(config)
        return build_model(config, venv), venv, Progress()
    path, info = point
    _check_same_training(config, path, info)
    stats = checkpoint.stats_path(path) if info["normalize"] else None
    if stats is not None and not stats.is_file():
        raise TetherEnvError(f"{path}: its normalisation statistics {stats} are missing")
    venv = make_training_env(config, stats)
    model = checkpoint.load_model(path, env=venv)
    if int(model.num_timesteps) != info["timesteps"]:
        raise TetherEnvError(f"{path}: holds {model.num_timesteps} timesteps, its sidecar "
                             f"says {info['timesteps']}")
    model.set_random_seed(config.seed + info["timesteps"])
    prepare_log(out / LOG, info["timesteps"], progress)
    if progress is not None:
        progress(f"train: resuming {path} at {info['timesteps']} timesteps")
    return model, venv, Progress(info["episodes"], info["wall_time"])


def train(config: AgentConfig, out_dir: str | Path,
          progress: Callable[[str], None] | None = None, resume: bool = False,
          line_writer: Callable[[str], None] | None = None, tty: bool = False) -> TrainResult:
    """Train PPO as configured; everything goes into `out_dir` (see the module docstring).
    `progress`: messages (one line each); `line_writer`: the raw text of the one progress
    line (rewritten with '\r' when `tty`). Raises TrainingInterrupted after saving a
    checkpoint on SIGINT / SIGTERM."""
    import torch

    from agents.progress import ProgressLine

    out = make_dir(out_dir)
    torch.set_num_threads(config.torch_threads)
    model, venv, start = _start(config, out, resume, progress)
    identity = _identity(config)
    remaining = config.total_timesteps - int(model.num_timesteps)
    say = progress or (lambda message: None)
    curve = Curve(config, out, int(model.num_timesteps), say) \
        if config.validation.evaluations > 0 else None
    line = None if line_writer is None else ProgressLine(
        "train", config.total_timesteps, line_writer, tty, start=int(model.num_timesteps))
    callback = None
    try:
        with StopFlag() as stop:
            if remaining > 0:
                callback = _callback(config, out, line, start, stop, identity, curve)
                try:
                    model.learn(total_timesteps=remaining, callback=callback,
                                reset_num_timesteps=False)
                except Exception:
                    save_checkpoint(model, out, {**identity, **dataclasses.asdict(start)},
                                    tag=f"failed_{model.num_timesteps}")
                    raise
        episodes = callback.episodes if callback is not None else start.episodes
        wall = callback.wall_time() if callback is not None else start.wall_time
        if stop.signum is not None and model.num_timesteps < config.total_timesteps:
            path = save_checkpoint(model, out, callback.info())
            raise TrainingInterrupted(stop.signum, path, int(model.num_timesteps))
        if curve is not None and (not curve.rows or
                                  curve.rows[-1]["timesteps"] < model.num_timesteps):
            note = _note(curve.evaluate(model, int(model.num_timesteps)))
            if line is not None:
                line.update(int(model.num_timesteps), note)
    finally:
        if line is not None:
            line.close()
        if callback is not None:
            callback.close()
        venv.close()
    result = _finish(config, out, model, identity, episodes, wall, progress)
    if curve is None:
        return result
    return dataclasses.replace(result, validation=curve.rows,
                               validation_baselines=curve.baselines)


def _finish(config: AgentConfig, out: Path, model, identity: dict, episodes: int,
            wall: float, progress: Callable[[str], None] | None) -> TrainResult:
    """Save the final model, statistics, sidecar and summary."""
    checkpoint.save(model, out / MODEL, {**identity, "episodes": episodes, "wall_time": wall})
    norm_path = out / VECNORMALIZE if model.get_vec_normalize_env() is not None else None
    recent = [float(e["r"]) for e in model.ep_info_buffer or ()]
    result = TrainResult(model_path=out / MODEL, vecnormalize_path=norm_path,
                         log_path=out / LOG, timesteps=int(model.num_timesteps),
                         wall_time=wall, episodes=episodes, final_mean_return=_mean(recent))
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

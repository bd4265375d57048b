"""Hyper-parameter search for PPO on one agent config: Optuna's TPE sampler over the PPO
settings (and the residual scale of a residual config), every trial an `agents.train` run
from scratch of the same budget and training seed, scored by the config's validation set
(the learning curve's cells and seeds; the score of `agents.score`, lower is better) at its
end. No pruning: every trial runs its whole budget, so the scores compare like for like.

    tether-agents search CONFIG --trials N --timesteps T --out DIR [--seed S] [--json]

DIR holds
- `study.log`: Optuna's journal. Rerunning the command continues the study: finished trials
  count towards N, a trial cut short by a crash or a signal is marked failed and not redone.
  One call runs at most the trials still missing; one that fails (a non-finite score) is
  not retried until the next call.
- `trials/NNNN/`: each trial's training run (model, log, validation curve).
- `trials.json`: every trial (number, state, the settings tried, validation score and
  sub-harmonic reduction at the end, the curve, wall time), rewritten after each trial.
- `best.yaml`: the config with the best trial's settings at the config's own budget
  (`tether-agents train DIR/best.yaml --out RUN`).
- `hyperparams.yml`: the best settings in rl-zoo3's format (agents/configs/zoo/ppo.yml),
  keyed by the plain env id; for a residual config rl-zoo3 would train plain PPO with them,
  which the file says.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from pathlib import Path

import yaml

from agents.config import AgentConfig
from tether_env.errors import TetherEnvError
from tether_env.files import make_dir, write_json, write_text
from tether_env.jsonable import to_jsonable
from tether_env.provenance import provenance

STUDY = "ppo"
JOURNAL = "study.log"
TRIALS = "trials.json"
BEST = "best.yaml"
ZOO = "hyperparams.yml"
STARTUP_TRIALS = 5  # random trials before TPE models the results (fewer if N is smaller)
MAX_TRIALS = 1000

# The space: (kind, choices or (low, high)); "log" is log-uniform, "float" uniform.
SPACE = {
    "learning_rate": ("log", (1e-4, 3e-3)),
    "n_steps": ("choice", (128, 256, 512)),  # per env and rollout
    "batch_size": ("choice", (256, 512, 1024)),  # divides n_steps x n_envs for n_envs >= 8
    "n_epochs": ("choice", (3, 5, 10)),
    "gamma": ("choice", (0.98, 0.99, 0.995, 0.999)),  # per 0.05 s step: 1 s to 50 s
    "gae_lambda": ("choice", (0.9, 0.95, 0.98)),
    "clip_range": ("choice", (0.1, 0.2, 0.3)),
    "ent_coef": ("choice", (0.0, 1e-4, 1e-3)),
    "log_std_init": ("float", (-3.0, -0.5)),
}
RESIDUAL_SPACE = {"scale": ("choice", (0.25, 0.5, 1.0))}


def _suggest(trial, name: str, spec):
    kind, values = spec
    if kind == "log":
        return trial.suggest_float(name, *values, log=True)
    if kind == "float":
        return trial.suggest_float(name, *values)
    return trial.suggest_categorical(name, list(values))


def trial_config(config: AgentConfig, params: dict, timesteps: int) -> AgentConfig:
    """`config` with a trial's settings (SPACE names; `residual.scale`) and budget."""
    ppo = dataclasses.replace(config.ppo, **{k: v for k, v in params.items() if k in SPACE})
    residual = config.residual
    if "residual.scale" in params:
        residual = dataclasses.replace(residual, scale=params["residual.scale"])
    return dataclasses.replace(config, ppo=ppo, residual=residual,
                               total_timesteps=int(timesteps))


def check(config: AgentConfig, trials: int, timesteps: int) -> None:
    """TetherEnvError (exit 2) for a search that cannot run as asked."""
    if not 1 <= trials <= MAX_TRIALS:
        raise TetherEnvError(f"--trials must lie in 1-{MAX_TRIALS}, got {trials}")
    if config.validation.evaluations < 1:
        raise TetherEnvError(f"{config.source or config.env_id}: the search scores trials on "
                             f"the validation set; validation.evaluations is 0")
    if config.n_envs * min(SPACE["n_steps"][1]) % max(SPACE["batch_size"][1]):
        raise TetherEnvError(f"the search space's batch sizes must divide n_steps x n_envs: "
                             f"n_envs {config.n_envs} is too small (at least 8)")
    rollout = config.n_envs * max(SPACE["n_steps"][1])
    if timesteps < rollout:
        raise TetherEnvError(f"--timesteps {timesteps} is less than one rollout of the "
                             f"space's longest n_steps ({rollout} steps)")


def _study(out: Path, seed: int, trials: int):
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = JournalStorage(JournalFileBackend(str(out / JOURNAL)))
    sampler = optuna.samplers.TPESampler(seed=seed,
                                         n_startup_trials=min(STARTUP_TRIALS, trials))
    study = optuna.create_study(study_name=STUDY, storage=storage, sampler=sampler,
                                direction="minimize", load_if_exists=True)
    for t in study.get_trials(deepcopy=False):  # cut short by an earlier crash or signal
        if t.state == optuna.trial.TrialState.RUNNING:
            study.tell(t.number, state=optuna.trial.TrialState.FAIL)
    return study


def _row(trial, out: Path) -> dict:
    return {"number": trial.number, "state": trial.state.name, "params": trial.params,
            "score": trial.value, "reduction": trial.user_attrs.get("reduction"),
            "wall_time": trial.user_attrs.get("wall_time"),
            "curve": trial.user_attrs.get("curve"), "dir": str(_trial_dir(out, trial.number))}


def _trial_dir(out: Path, number: int) -> Path:
    return out / "trials" / f"{number:04d}"


def search(config: AgentConfig, out_dir: str | Path, trials: int, timesteps: int,
           seed: int = 0, progress: Callable[[str], None] | None = None) -> dict:
    """Run (or continue) the search; returns the summary written to DIR/trials.json."""
    import optuna

    from agents.train import train

    check(config, trials, timesteps)
    say = progress or (lambda message: None)
    out = make_dir(out_dir)
    study = _study(out, seed, trials)
    space = dict(SPACE)
    if config.residual.baseline:
        space.update({f"residual.{k}": v for k, v in RESIDUAL_SPACE.items()})
    complete = optuna.trial.TrialState.COMPLETE
    missing = trials - sum(t.state == complete for t in study.trials)
    if missing < trials:
        say(f"search: continuing {out / JOURNAL}: {trials - missing} of {trials} trials done")
    t0, summary = time.perf_counter(), None
    for ran in range(1, missing + 1):  # a failed trial is not retried in this call
        trial = study.ask()
        params = {name: _suggest(trial, name, spec) for name, spec in space.items()}
        start = time.perf_counter()
        # an error ends the search; the trial, left running, is marked failed by a rerun
        result = train(trial_config(config, params, timesteps), _trial_dir(out, trial.number))
        last = result.validation[-1]
        trial.set_user_attr("reduction", last["reduction"])
        trial.set_user_attr("wall_time", time.perf_counter() - start)
        trial.set_user_attr("curve", [{"timesteps": r["timesteps"], "score": r["score"]}
                                      for r in result.validation])
        score = float(last["score"])
        if math.isfinite(score):
            study.tell(trial, score)
        else:
            study.tell(trial, state=optuna.trial.TrialState.FAIL)
        summary = _write(out, study, config, timesteps, seed, trials)
        best = summary["best"]
        eta = (time.perf_counter() - t0) / ran * (missing - ran)
        say(f"search: trial {trial.number} ({ran}/{missing} of this run): score {score:.4f}, "
            + (f"best {best['score']:.4f} (trial {best['number']}), " if best else "")
            + f"{time.perf_counter() - start:.0f} s, ETA {eta:.0f} s")
    return summary or _write(out, study, config, timesteps, seed, trials)


def _write(out: Path, study, config: AgentConfig, timesteps: int, seed: int,
           trials: int) -> dict:
    """trials.json, best.yaml and hyperparams.yml from the study as it stands."""
    table = [_row(t, out) for t in study.trials]
    complete = [r for r in table if r["state"] == "COMPLETE"]
    best = min(complete, key=lambda r: r["score"]) if complete else None
    summary = {"config": config.source or config.env_id, "env_id": config.env_id,
               "trials_asked": trials, "timesteps_per_trial": timesteps, "seed": seed,
               "training_seed": config.seed, "sampler": "TPE",
               "startup_trials": min(STARTUP_TRIALS, trials), "pruning": None,
               "objective": "validation score at the end of the trial (agents.score, lower "
                            "is better) on the config's validation cells and seeds",
               "space": {k: {"kind": v[0], "values": list(v[1])} for k, v in SPACE.items()},
               "trials": table, "best": best, **provenance()}
    write_json(out / TRIALS, summary)
    if best is not None:
        cfg = trial_config(config, best["params"], config.total_timesteps)
        data = to_jsonable(cfg.to_dict())
        data.pop("source", None)
        write_text(out / BEST, f"# The best trial ({best['number']}, validation score "
                               f"{best['score']:.4f} after {timesteps} steps) of the search in "
                               f"{out}, at the config's own budget\n"
                   + yaml.safe_dump(data, sort_keys=False))
        write_text(out / ZOO, zoo_text(cfg))
    return summary


def zoo_hyperparams(config: AgentConfig) -> dict:
    """The config's PPO settings in rl-zoo3's hyperparameter format (one env id's entry)."""
    ppo = dataclasses.asdict(config.ppo)
    policy = {"net_arch": list(ppo.pop("net_arch")), "log_std_init": ppo.pop("log_std_init")}
    return {"n_envs": config.n_envs, "n_timesteps": config.total_timesteps,
            "policy": "MlpPolicy", **ppo, "policy_kwargs": policy,
            "env_kwargs": to_jsonable(config.env)}


def zoo_text(config: AgentConfig) -> str:
    key = config.env_id.split(":", 1)[-1]
    note = ""
    if config.residual.baseline:
        note = (f"# Found for residual PPO on the {config.residual.baseline} baseline "
                f"(scale {config.residual.scale}); rl-zoo3 has no residual wrapper and would "
                f"train plain PPO with these settings.\n")
    return ("# rl-zoo3 hyperparameters (python -m rl_zoo3.train --algo ppo --gym-packages "
            f"tether_env --env {key} --conf-file THIS_FILE)\n" + note
            + yaml.safe_dump({key: zoo_hyperparams(config)}, sort_keys=False))

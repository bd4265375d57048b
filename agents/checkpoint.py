"""Saved PPO models (the final model and checkpoints): their files, saving and loading them.

**Untrusted files.** A model `.zip` (stable-baselines3 stores some of its settings with
cloudpickle) and a VecNormalize `.pkl` are Python pickles: loading one runs whatever code its
author put in it. Load only models you trained yourself or trust. Only files the user names
are read: the model path given and, in the same folder, its sidecar `<stem>.json` and the
statistics file of the same step; no other folder is searched.

One saved model is three files side by side, each written atomically, in this order:

- `<stem>.zip`: the SB3 PPO model (policy, optimiser state, `num_timesteps`);
- `vecnormalize<tag>.pkl`: the VecNormalize statistics of the same step, when the model was
  trained with `ppo.normalize` (`model.zip` <-> `vecnormalize.pkl`, `model_4096.zip` <->
  `vecnormalize_4096.pkl`);
- `<stem>.json`, the sidecar: timesteps, episodes and wall time so far (s), `normalize`, the
  statistics file's name, the env id and the training-config hash. It is written last, so a
  checkpoint with a sidecar is complete.

A model whose sidecar says `normalize: true` cannot be loaded without its statistics. A model
without a sidecar (saved before sidecars existed) loads the same-step statistics if present
and otherwise runs unnormalised, with a warning.
"""

from __future__ import annotations

import hashlib
import json
import pickle
import re
import zipfile
from pathlib import Path

import numpy as np

from tether_env.errors import TetherEnvError
from tether_env.files import atomic_path, read_json, write_json

CHECKPOINT = re.compile(r"model_(\d+)\.zip")
# What a corrupt or foreign file makes the SB3 / pickle loaders raise (all from the file's
# contents, none from this program's state).
LOAD_ERRORS = (pickle.UnpicklingError, EOFError, AttributeError, ImportError, IndexError,
               KeyError, TypeError, ValueError, OverflowError, RuntimeError, RecursionError,
               AssertionError, zipfile.BadZipFile, OSError)
SIDECAR_KEYS = {"timesteps": int, "episodes": int, "wall_time": float, "normalize": bool,
                "env_id": str, "config_hash": str}


def stats_path(model_path: str | Path) -> Path:
    """The VecNormalize file of the same step beside `model_path`."""
    model_path = Path(model_path)
    stem = model_path.stem
    tag = stem[len("model"):] if stem.startswith("model") else f"_{stem}"
    return model_path.with_name(f"vecnormalize{tag}.pkl")


def sidecar_path(model_path: str | Path) -> Path:
    return Path(model_path).with_suffix(".json")


def save(model, model_path: Path, info: dict) -> Path:
    """Model, statistics (if the model has a VecNormalize env) and sidecar, atomically."""
    with atomic_path(model_path) as tmp:
        model.save(tmp)
    norm = model.get_vec_normalize_env()
    if norm is not None:
        with atomic_path(stats_path(model_path)) as tmp:
            norm.save(tmp)
    write_json(sidecar_path(model_path), {
        **info, "timesteps": int(model.num_timesteps), "normalize": norm is not None,
        "vecnormalize": stats_path(model_path).name if norm is not None else None})
    return model_path


def read_sidecar(model_path: str | Path) -> dict | None:
    """The sidecar of `model_path` (None if there is none); TetherEnvError if malformed."""
    path = sidecar_path(model_path)
    if not path.is_file():
        return None
    data = read_json(path, "model sidecar (JSON)")
    if not isinstance(data, dict):
        raise TetherEnvError(f"{path}: a model sidecar must be a JSON object")
    for key, kind in SIDECAR_KEYS.items():
        value = data.get(key)
        if not _is(value, kind):
            raise TetherEnvError(f"{path}: '{key}' must be a {kind.__name__}, got {value!r}")
    if data["timesteps"] < 0:
        raise TetherEnvError(f"{path}: 'timesteps' must be non-negative")
    return data


def _is(value, kind: type) -> bool:
    """JSON type check: bools are not numbers, ints are floats."""
    if isinstance(value, bool):
        return kind is bool
    return isinstance(value, (int, float)) if kind is float else isinstance(value, kind)


def newest(folder: Path) -> tuple[Path, dict] | None:
    """The complete checkpoint (one with a sidecar) of most timesteps in `folder`."""
    best = None
    for path in folder.glob("model_*.zip") if folder.is_dir() else ():
        if CHECKPOINT.fullmatch(path.name) and sidecar_path(path).is_file():
            info = read_sidecar(path)
            if best is None or info["timesteps"] > best[1]["timesteps"]:
                best = (path, info)
    return best


def load_model(path: Path, env=None):
    """SB3 PPO model from `path` (runs pickle, see the module docstring); TetherEnvError
    naming the file when it is not one."""
    from stable_baselines3 import PPO

    if not path.is_file():
        raise TetherEnvError(f"{path}: no such model file")
    if not zipfile.is_zipfile(path):
        raise TetherEnvError(f"{path}: not a stable-baselines3 model (not a zip archive)")
    with zipfile.ZipFile(path) as archive:
        names = set(archive.namelist())
    if not {"data", "policy.pth"} <= names:
        raise TetherEnvError(f"{path}: not a stable-baselines3 model (the archive has no "
                             f"'data' and 'policy.pth')")
    try:
        return PPO.load(path, env=env, device="cpu")
    except LOAD_ERRORS as exc:
        raise TetherEnvError(f"{path}: not a loadable PPO model ({type(exc).__name__}: "
                             f"{_first_line(exc)})") from None


def load_normalizer(path: Path, obs_dim: int):
    """VecNormalize statistics from `path` (a pickle, see the module docstring), checked to
    be a VecNormalize for `obs_dim` observations with finite statistics."""
    from stable_baselines3.common.vec_env import VecNormalize

    if not path.is_file():
        raise TetherEnvError(f"{path}: no such VecNormalize statistics file")
    try:
        with open(path, "rb") as f:
            norm = pickle.load(f)  # noqa: S301 (documented: trusted files only)
    except LOAD_ERRORS as exc:
        raise TetherEnvError(f"{path}: not a VecNormalize statistics file, corrupt or "
                             f"truncated ({type(exc).__name__}: {_first_line(exc)})") from None
    if not isinstance(norm, VecNormalize):
        raise TetherEnvError(f"{path}: holds a {type(norm).__name__}, expected VecNormalize "
                             f"statistics")
    rms = getattr(norm, "obs_rms", None)
    mean, var = getattr(rms, "mean", None), getattr(rms, "var", None)
    if not (isinstance(mean, np.ndarray) and isinstance(var, np.ndarray)
            and mean.shape == var.shape == (obs_dim,)):
        raise TetherEnvError(f"{path}: VecNormalize statistics are not for {obs_dim} "
                             f"observations")
    if not (np.all(np.isfinite(mean)) and np.all(np.isfinite(var)) and np.all(var >= 0)):
        raise TetherEnvError(f"{path}: VecNormalize statistics are not finite")
    return norm


def file_hash(path: Path) -> str:
    """sha256 of a file's bytes (hex)."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def training_hash(config_dict: dict) -> str:
    """Hash of what a training run is made of: the config without its length
    (total_timesteps), checkpoint spacing, source file, benchmark and validation settings
    (neither changes what is trained)."""
    keep = {k: v for k, v in config_dict.items()
            if k not in ("total_timesteps", "checkpoint_every", "source", "benchmark",
                         "validation")}
    text = json.dumps(keep, sort_keys=True, default=list)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0][:200] if text else "no detail"

"""A trained PPO model as a batch policy: observations (n, obs_dim) -> actions (n, k).

A residual model (its sidecar has a `residual` entry, `agents.residual`) acts as the
composite it was trained as: the saved baseline's action plus the scaled model action.

Loading a model runs pickle (see `agents.checkpoint`): load only models you trust. Only the
model file named and, beside it, its sidecar and same-step statistics are read.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from agents import checkpoint
from tether_env.errors import TetherEnvError


class PPOPolicy:
    """Deterministic (mean) actions of a saved SB3 PPO model.

    `vecnormalize` is the VecNormalize statistics saved with the model (None if it was
    trained without); observations are normalised with them, frozen. `residual`: the
    `agents.residual.ResidualSpec` the model was trained with (None: plain PPO); `reset(n)`
    then resets its baseline.
    """

    def __init__(self, model_path: str | Path, vecnormalize: str | Path | None = None,
                 residual=None):
        self.model_path = Path(model_path)
        self.model = checkpoint.load_model(self.model_path)
        space = self.model.observation_space
        if space is None or len(getattr(space, "shape", ()) or ()) != 1:
            raise TetherEnvError(f"{model_path}: the model's observations are not a vector")
        self.obs_dim = int(space.shape[0])
        self.normalizer = None
        self.stats_path = Path(vecnormalize) if vecnormalize is not None else None
        if self.stats_path is not None:
            self.normalizer = checkpoint.load_normalizer(self.stats_path, self.obs_dim)
            self.normalizer.training = False
        self.residual = residual
        self._act = self._model_actions
        if residual is not None:
            from agents.residual import ResidualPolicy

            self._act = ResidualPolicy(residual, self._model_actions)

    @classmethod
    def from_path(cls, model_path: str | Path) -> PPOPolicy:
        """A model with the statistics of the same step beside it, as its sidecar says
        (`model_4096.zip` -> `vecnormalize_4096.pkl`); an error if the model was trained
        with normalisation and its statistics are missing."""
        model_path = Path(model_path)
        if not model_path.is_file():
            raise TetherEnvError(f"{model_path}: no such model file")
        info = checkpoint.read_sidecar(model_path)
        stats = checkpoint.stats_path(model_path)
        residual = None
        if info is not None and info.get("residual") is not None:
            from agents.residual import ResidualSpec

            residual = ResidualSpec.from_dict(info["residual"],
                                              str(checkpoint.sidecar_path(model_path)))
        if info is None:
            if stats.is_file():
                return cls(model_path, stats)
            sys.stderr.write(f"benchmark: warning: {model_path} has no sidecar "
                             f"{checkpoint.sidecar_path(model_path).name} and no {stats.name}"
                             f" beside it: running it on unnormalised observations\n")
            return cls(model_path, None)
        if info["normalize"]:
            if not stats.is_file():
                raise TetherEnvError(f"{model_path}: trained with normalised observations "
                                     f"but its statistics {stats} are missing")
            return cls(model_path, stats, residual)
        return cls(model_path, None, residual)

    def check_spaces(self, obs_dim: int, action_dim: int) -> None:
        """TetherEnvError unless the model fits an env of these dimensions."""
        act = getattr(self.model.action_space, "shape", None)
        # a residual model sees a subset of the channels and the laws' estimates
        want = obs_dim if self.residual is None else self.residual.observed(obs_dim, action_dim)
        drives = action_dim if self.residual is None else \
            self.residual.correction_dim(action_dim)
        if self.obs_dim != want or act != (drives,):
            raise TetherEnvError(f"{self.model_path}: the model takes {self.obs_dim} "
                                 f"observations and gives actions of shape {act}; on an "
                                 f"environment of {obs_dim} channels and ({action_dim},) "
                                 f"actions it would get {want} and give ({drives},)")

    def identity(self) -> dict:
        """What the policy's results depend on: the model's and statistics' bytes."""
        out = {"kind": "ppo", "model_sha256": checkpoint.file_hash(self.model_path),
               "vecnormalize_sha256": checkpoint.file_hash(self.stats_path)
               if self.stats_path is not None else None}
        return out if self.residual is None else {**out, "residual": self.residual.to_dict()}

    def reset(self, n: int = 1) -> None:
        """Resets a residual model's baseline (a plain model has no memory)."""
        if self.residual is not None:
            self._act.reset(n)

    def _model_actions(self, x: np.ndarray) -> np.ndarray:
        """The model's deterministic actions (n, k) on its own observations (n, obs_dim)."""
        if self.normalizer is not None:
            x = self.normalizer.normalize_obs(x).astype(np.float32)
        actions, _ = self.model.predict(x, deterministic=True)
        return np.asarray(actions, np.float32)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        batch = np.ndim(obs) == 2
        actions = self._act(np.asarray(obs, np.float32).reshape(-1, np.shape(obs)[-1]))
        return actions if batch else actions[0]

    def __repr__(self) -> str:
        return f"PPOPolicy({str(self.model_path)!r})"

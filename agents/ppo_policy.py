"""A trained PPO model as a batch policy: observations (n, obs_dim) -> actions (n, k)."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np

from tether_env.errors import TetherEnvError


class PPOPolicy:
    """Deterministic (mean) actions of a saved SB3 PPO model.

    `vecnormalize` is the VecNormalize statistics saved with the model (None if it was
    trained without); observations are normalised with them, frozen.
    """

    def __init__(self, model_path: str | Path, vecnormalize: str | Path | None = None):
        from stable_baselines3 import PPO

        model_path = Path(model_path)
        if not model_path.is_file():
            raise TetherEnvError(f"model not found: {model_path}")
        try:
            self.model = PPO.load(model_path, device="cpu")
        except Exception as exc:  # a foreign or truncated zip
            raise TetherEnvError(f"{model_path}: not a loadable PPO model ({exc})") from None
        self.normalizer = None
        if vecnormalize is not None:
            with open(vecnormalize, "rb") as f:
                self.normalizer = pickle.load(f)
            self.normalizer.training = False
        self.model_path = model_path

    @classmethod
    def from_dir(cls, model_path: str | Path) -> PPOPolicy:
        """Load a model and the `vecnormalize.pkl` beside it, if there is one."""
        from agents.train import VECNORMALIZE

        model_path = Path(model_path)
        norm = model_path.with_name(VECNORMALIZE)
        return cls(model_path, norm if norm.is_file() else None)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        batch = np.ndim(obs) == 2
        x = np.asarray(obs, np.float32).reshape(-1, np.shape(obs)[-1])
        if self.normalizer is not None:
            x = self.normalizer.normalize_obs(x).astype(np.float32)
        actions, _ = self.model.predict(x, deterministic=True)
        actions = np.asarray(actions, np.float32)
        return actions if batch else actions[0]

    def __repr__(self) -> str:
        return f"PPOPolicy({str(self.model_path)!r})"

"""Baseline policies for the damper-controlled environments.

A policy maps one observation (the env's scaled vector, `tether_env.envs.settings.OBSERVATIONS`)
to one action in [-1, 1], or a batch (n, obs_dim) of observations to (n, action_dim)
actions. For the keel damper, -1 is c = 0 and +1 is c = c_max.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.envs.settings import OBSERVATIONS

PITCH = OBSERVATIONS.index("pitch")


def _shaped(action: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """`action` (n, k) for a batch of observations, (k,) for a single one."""
    return action if np.ndim(obs) == 2 else action[0]


def _rows(obs: np.ndarray) -> int:
    return np.shape(obs)[0] if np.ndim(obs) == 2 else 1


@dataclass(frozen=True)
class Passive:
    """Damper off (c = 0): the uncontrolled floater."""

    action_dim: int = 1

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return _shaped(-np.ones((_rows(obs), self.action_dim), np.float32), obs)


@dataclass(frozen=True)
class ConstantDamper:
    """Damper held at a fixed fraction of c_max (1 = fully on)."""

    fraction: float = 1.0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return _shaped(np.full((_rows(obs), 1), 2.0 * self.fraction - 1.0, np.float32), obs)


@dataclass(frozen=True)
class PitchScheduledDamper:
    """Damper coefficient growing with the pitch magnitude: c = c_max min(1, |pitch| /
    threshold), threshold in units of the observation's pitch scale."""

    threshold: float = 0.5

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        pitch = np.asarray(obs, np.float64).reshape(_rows(obs), -1)[:, PITCH]
        frac = np.minimum(1.0, np.abs(pitch) / self.threshold)
        return _shaped((2.0 * frac - 1.0).astype(np.float32)[:, None], obs)


def rollout(env, policy, seed: int) -> dict:
    """One episode: total reward, mean squared pitch (rad^2), steps and the env's
    episode_metrics."""
    obs, _ = env.reset(seed=seed)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        if terminated or truncated:
            break
    metrics = info["episode_metrics"]
    return {"return": total, "mean_square_pitch": metrics["rms_pitch"] ** 2, "steps": steps,
            "metrics": metrics}

"""Baseline policies for the damper-controlled environments.

A policy maps one observation (the env's scaled vector, `tether_env.envs.core.OBSERVATIONS`)
to one action in [-1, 1]. For the keel damper, -1 is c = 0 and +1 is c = c_max.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.envs.core import OBSERVATIONS

PITCH = OBSERVATIONS.index("pitch")


@dataclass(frozen=True)
class Passive:
    """Damper off (c = 0): the uncontrolled floater."""

    action_dim: int = 1

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return -np.ones(self.action_dim, np.float32)


@dataclass(frozen=True)
class ConstantDamper:
    """Damper held at a fixed fraction of c_max (1 = fully on)."""

    fraction: float = 1.0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.array([2.0 * self.fraction - 1.0], np.float32)


@dataclass(frozen=True)
class PitchScheduledDamper:
    """Damper coefficient growing with the pitch magnitude: c = c_max min(1, |pitch| /
    threshold), threshold in units of the observation's pitch scale."""

    threshold: float = 0.5

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        frac = min(1.0, abs(float(obs[PITCH])) / self.threshold)
        return np.array([2.0 * frac - 1.0], np.float32)


def rollout(env, policy, seed: int) -> dict:
    """One episode: total reward, mean squared pitch (rad^2) and steps."""
    obs, _ = env.reset(seed=seed)
    total, pitch_sq, steps = 0.0, 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        pitch_sq += info["pitch"] ** 2
        steps += 1
        if terminated or truncated:
            break
    return {"return": total, "mean_square_pitch": pitch_sq / steps, "steps": steps}

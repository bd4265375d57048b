"""Twin-relative reward: every training floater sails beside a twin in the same sea.

Member i of the agent and its twin n + i share one batched env of 2n floaters and start
every episode from the same seed (the same sea, pretension and seed pitch). The twin is
steered by a baseline on its own observations; the agent's reward is its own reward less
the twin's, r_i - r_{n+i}. Both floaters feel the same waves, so the difference is what the
agent's commands changed: the sea-to-sea spread of the reward cancels, and its episode sum
is the agent's return less the baseline's in the same episode. At the baseline's own
actions the two floaters move identically and the reward is exactly zero.

With `log_tau` > 0 the pitch part of the reward is a log ratio instead:
ln(m_twin + EPS) - ln(m_agent + EPS), m each floater's mean square of the reward's pitch term
(the band-passed pitch over pitch_scale, squared, with reward="subharmonic") averaged over
`log_tau` s; the effort and terminal parts stay differences. The benchmark's score is the
fraction of the sub-harmonic left, so halving it is worth as much at 0.1 mrad as at 10 mrad;
the plain difference of squares sees almost nothing once the baseline has removed 99 %.

A pair ends together: when either member's episode ends both start the next one, with a
seed from the env's pair generator (seeded by `seed()` / the first `reset()`). A twin that
fails first cuts the agent's episode as a time limit, and its failure penalty counts in the
agent's favour.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from tether_env.envs.core import EnvSettings
from tether_env.envs.floater_env import TetheredFloaterVectorEnv
from tether_env.envs.sb3 import SB3VecEnv

SEED_SPAN = 2**31  # pair seeds are drawn in [0, SEED_SPAN)
EPS = 1e-8  # floor of the log ratio's mean squares: (1e-4 pitch_scale)^2, 0.01 mrad at 0.1 rad


class TwinRewardVecEnv(SB3VecEnv):
    """`num_envs` agent floaters, each with a baseline-driven twin (module docstring).

    `baseline`: a batch policy (agents.baselines) with reset(n) / reset_members(idx) /
    __call__(obs (n, d)) -> actions (n, k); this env keeps it for the twins. Infos carry
    `TimeLimit.truncated`, and at an episode's end the agent member's `episode_metrics`
    and `twin_metrics` (the twin's). Actions are checked and attributes reached as in
    SB3VecEnv. `log_tau` (s): 0 for the plain difference, > 0 for the log ratio."""

    def __init__(self, num_envs: int, baseline, settings: EnvSettings | None = None,
                 log_tau: float = 0.0, **overrides):
        self.venv = TetheredFloaterVectorEnv(2 * num_envs, settings=settings, **overrides)
        if log_tau < 0:
            raise ValueError(f"log_tau must be >= 0 s, got {log_tau}")
        self._blend = 1.0 - np.exp(-self.venv.settings.control_dt / log_tau) if log_tau else 0.0
        self._mean_square = np.zeros(2 * num_envs)
        VecEnv.__init__(self, num_envs, self.venv.single_observation_space,
                        self.venv.single_action_space)
        self.baseline = baseline
        self._pairs: np.random.Generator | None = None  # pair seeds, from reset() on
        self._twin_obs: np.ndarray | None = None
        self._actions: np.ndarray | None = None

    def _start(self, i: int, seed: int) -> np.ndarray:
        """Pair i's next episode from `seed`; returns the agent's first observation."""
        n = self.num_envs
        obs, self.reset_infos[i] = self.venv.reset_member(i, seed)
        self._twin_obs[i] = self.venv.reset_member(n + i, seed)[0]
        self._mean_square[[i, n + i]] = 0.0
        return obs

    def reset(self) -> np.ndarray:
        n = self.num_envs
        first = self._seeds[0] if self._seeds and self._seeds[0] is not None else None
        self._pairs = np.random.default_rng(first)
        self._twin_obs = np.empty((n, *self.observation_space.shape), np.float32)
        obs = np.empty_like(self._twin_obs)
        for i in range(n):
            seed = self._seeds[i] if self._seeds[i] is not None else \
                int(self._pairs.integers(SEED_SPAN))
            obs[i] = self._start(i, seed)
        self.baseline.reset(n)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_wait(self):
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        if self._twin_obs is None:
            raise RuntimeError("TwinRewardVecEnv: step before reset()")
        n = self.num_envs
        twin = np.asarray(self.baseline(self._twin_obs), np.float32).reshape(n, -1)
        obs, rewards, terminated, truncated, info = self.venv.step(
            np.concatenate([self._actions, twin]))
        self._actions = None
        obs = np.array(obs, np.float32)  # a new array, its twin half kept here only
        self._twin_obs, agent = obs[n:], obs[:n].copy()
        gain = self._gain(rewards, info["reward_terms"]).astype(np.float32)
        ended = terminated | truncated
        done = ended[:n] | ended[n:]
        # a pair cut short by its twin is a time limit for the agent, not a failure
        cut = truncated[:n] | (ended[n:] & ~terminated[:n])
        infos: list[dict[str, Any]] = [{"TimeLimit.truncated": bool(cut[i])} for i in range(n)]
        finished = np.flatnonzero(done)
        for i in finished:
            infos[i]["episode_metrics"] = self.venv.member_metrics(i)
            infos[i]["twin_metrics"] = self.venv.member_metrics(n + i)
            infos[i]["terminal_observation"] = agent[i].copy()
            agent[i] = self._start(i, int(self._pairs.integers(SEED_SPAN)))
        if finished.size:
            self.baseline.reset_members(finished)
        return agent, gain, done.astype(bool), infos

    def _gain(self, rewards: np.ndarray, terms: dict) -> np.ndarray:
        """The agents' rewards (n,) from all 2n floaters' rewards and reward terms."""
        n = self.num_envs
        if not self._blend:
            return rewards[:n] - rewards[n:]
        self._mean_square += self._blend * (-terms["pitch"] - self._mean_square)
        log = np.log(self._mean_square + EPS)
        rest = rewards - terms["pitch"]
        return log[n:] - log[:n] + rest[:n] - rest[n:]

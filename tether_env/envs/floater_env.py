"""Gymnasium shells over `envs.core.FloaterBatch`: a scalar Env and a native VectorEnv."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from tether_env.envs.core import (
    OBS_LIMIT,
    OBSERVATIONS,
    EnvSettings,
    FloaterBatch,
    check_actions,
)


def _spaces(batch: FloaterBatch):
    obs = spaces.Box(-OBS_LIMIT, OBS_LIMIT, (len(OBSERVATIONS),), np.float32)
    act = spaces.Box(-1.0, 1.0, (batch.action_dim,), np.float32)
    return obs, act


def _settings(settings: EnvSettings | None, overrides: dict) -> EnvSettings:
    base = settings or EnvSettings()
    return dataclasses.replace(base, **overrides) if overrides else base


class TetheredFloaterEnv(gym.Env):
    """Suppress the sub-harmonic (Mathieu) pitch of a floater held by one tether.

    ## Description
    A buoy or spar on one pre-tensioned tether in random seas near twice its pitch natural
    frequency, where the wave-driven tension variation pumps sub-harmonic pitch. The agent
    commands a semi-active keel-hinge damper, an anchor tensioner, or both. The physics is
    the validated batched simulator of `tether_env.dynamics`.

    ## Action Space
    `Box(-1, 1, (k,), float32)`: damper coefficient (-1 -> 0, +1 -> c_max) and/or tensioner
    stroke (-1 -> -stroke_max, +1 -> +stroke_max; + pays out line), in the order of
    `control` ("damper", "tensioner", "damper_tensioner"). An action must have exactly
    the shape (k,) (a bare scalar is refused, as by `Box.contains`), real numbers of any
    dtype, all finite: otherwise `step` raises ValueError saying what was expected. Finite
    values outside [-1, 1] are clipped to it; `info["clipped_actions"]` counts the steps of
    the episode so far with a clipped value (so the final step's info holds the episode's).

    ## Observation Space
    `Box(-10, 10, (11,), float32)`, scaled to O(1): pitch / pitch_scale, pitch rate /
    (pitch_scale w1), surge and its rate over L2 pitch_scale, heave / (0.1 r_wl), tension /
    pretension - 1, tether angle / pitch_scale, stroke / stroke_max, damper / c_max, wave
    elevation at the floater / r_wl and its rate / (r_wl w1).

    ## Rewards
    Per step -(pitch / pitch_scale)^2 - action_cost |u|^2, u the actuator effort as
    fractions of the limits: c / c_max in [0, 1] for the damper (off is free), s / s_max in
    [-1, 1] for the tensioner.

    ## Starting State
    Rest in the pitch mode shape with a small random pitch (std `initial_pitch`); the sea
    state (regular or JONSWAP around 2 w1) and the pretension (installation uncertainty,
    `pretension_range`) are drawn from the episode's generator; waves ramp in over `ramp` s.

    ## Episode End
    Terminated if the state diverges or the floater capsizes; truncated after
    `episode_duration` s.

    ## Arguments
    `settings` (EnvSettings) and/or any EnvSettings field as a keyword, e.g.
    `gym.make("tether_env:SPMDamper-v0", episode_duration=30.0)`.

    ## Version History
    - v0: first release.
    """

    metadata = {"render_modes": []}

    def __init__(self, settings: EnvSettings | None = None, **overrides):
        self.settings = _settings(settings, overrides)
        self._batch = FloaterBatch(self.settings, 1)
        self.observation_space, self.action_space = _spaces(self._batch)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self._batch.reset(0, self.np_random)
        return self._batch.observations()[0], self._batch.info(0)

    def step(self, action):
        a = self._batch.act(check_actions(action, self.action_space.shape)[None])
        self._batch.advance()
        obs = self._batch.observations()[0]
        reward = float(self._batch.rewards(a)[0])
        terminated = bool(self._batch.terminated()[0])
        truncated = bool(self._batch.truncated()[0]) and not terminated
        return obs, reward, terminated, truncated, self._batch.info(0)


class TetheredFloaterVectorEnv(VectorEnv):
    """`num_envs` TetheredFloaterEnv episodes integrated together by the batched kernel.

    Autoreset follows Gymnasium's next-step mode: the step after an episode ends returns
    the first observation of the next one (reward 0, not done). Sub-environment i is seeded
    with seed + i. Actions: shape (num_envs, k), checked and clipped as the scalar env's;
    on a step where episodes end, `infos["clipped_actions"]` (masked by
    `infos["_clipped_actions"]`) holds those episodes' clipped-step counts.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, settings: EnvSettings | None = None, **overrides):
        self.settings = _settings(settings, overrides)
        self.num_envs = int(num_envs)
        self._batch = FloaterBatch(self.settings, self.num_envs)
        self.single_observation_space, self.single_action_space = _spaces(self._batch)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs = [np.random.default_rng() for _ in range(self.num_envs)]
        self._needs_reset = np.zeros(self.num_envs, dtype=bool)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seeds = seed if isinstance(seed, (list, tuple)) else \
                [int(seed) + i for i in range(self.num_envs)]
            self._rngs = [np.random.default_rng(s) for s in seeds]
        for i in range(self.num_envs):
            self._batch.reset(i, self._rngs[i])
        self._needs_reset[:] = False
        return self._batch.observations(), {}

    @property
    def pitch_frequency(self) -> float:
        """w1 (rad/s): the pitch natural frequency of the nominal floater."""
        return float(self._batch.model.pitch_frequency)

    def reset_member(self, i: int, seed: int | None = None) -> tuple[np.ndarray, dict]:
        """Start member i's next episode now (for same-step autoreset adapters such as SB3's).

        `seed` re-seeds the member's generator; None continues it. Returns the member's
        first observation and its info; the next `step` does not reset it again.
        """
        if seed is not None:
            self._rngs[i] = np.random.default_rng(seed)
        self._batch.reset(i, self._rngs[i])
        self._needs_reset[i] = False
        return self._batch.observations()[i], self._batch.info(i)

    def member_info(self, i: int) -> dict:
        """Member i's info dict (what the scalar env returns for that member)."""
        return self._batch.info(i)

    def step(self, actions):
        a = self._batch.act(check_actions(actions, self.action_space.shape))
        self._batch.advance()
        rewards = self._batch.rewards(a)
        terminated = self._batch.terminated()
        truncated = self._batch.truncated() & ~terminated
        for i in np.flatnonzero(self._needs_reset):
            self._batch.reset(i, self._rngs[i])
            rewards[i] = 0.0
            terminated[i] = truncated[i] = False
        obs = self._batch.observations()
        self._needs_reset = terminated | truncated
        return obs, rewards, terminated, truncated, self._final_infos(self._needs_reset)

    def _final_infos(self, done: np.ndarray) -> dict:
        """Gymnasium vector infos of the members whose episode ends now ({} if none)."""
        if not done.any():
            return {}
        return {"clipped_actions": np.where(done, self._batch.clipped_actions, 0),
                "_clipped_actions": done.copy()}

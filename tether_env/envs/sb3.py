"""Stable-Baselines3 adapter: the native vector env as an SB3 `VecEnv`.

Importing this module imports stable_baselines3 (the `[train]` extra); nothing in
`tether_env` imports it otherwise.

SB3 semantics, not Gymnasium's: a member whose episode ends is reset in the same step, the
returned observation is the new episode's first, the last one is in
`infos[i]["terminal_observation"]` and `infos[i]["TimeLimit.truncated"]` marks a time limit;
the ended member's `episode_metrics` (`envs.metrics`) are in `infos[i]["episode_metrics"]`.
`seed(s)` seeds member i with s + i at the next `reset()`, like SB3's DummyVecEnv over
scalar envs reset with those seeds, so both give the same trajectories.

Actions of shape (num_envs, k), finite real numbers, else `step_async` raises ValueError
(nothing non-finite reaches VecNormalize or the policy's buffers); out-of-range values are
clipped and counted (`episode_metrics.clipped_actions`). `set_options` passes reset options
(`envs.tasks`) to the next `reset()`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from tether_env.envs.core import EnvSettings, check_actions
from tether_env.envs.floater_env import TetheredFloaterVectorEnv


class SB3VecEnv(VecEnv):
    """`num_envs` floaters in one batched kernel, behind SB3's VecEnv interface.

    Give an existing `TetheredFloaterVectorEnv` as `venv`, or build one from `num_envs`,
    `settings` and EnvSettings overrides. Infos carry `TimeLimit.truncated` every step and,
    when an episode ends, the member's `episode_metrics`.
    The members share one vector env, so `get_attr`/`set_attr`/`env_method` act on it.
    """

    def __init__(self, num_envs: int = 1, settings: EnvSettings | None = None,
                 venv: TetheredFloaterVectorEnv | None = None, **overrides):
        self.venv = venv if venv is not None else \
            TetheredFloaterVectorEnv(num_envs, settings=settings, **overrides)
        super().__init__(self.venv.num_envs, self.venv.single_observation_space,
                         self.venv.single_action_space)
        self._actions: np.ndarray | None = None

    @property
    def settings(self) -> EnvSettings:
        return self.venv.settings

    def reset(self) -> np.ndarray:
        obs = np.empty((self.num_envs, *self.observation_space.shape), np.float32)
        for i in range(self.num_envs):
            obs[i], self.reset_infos[i] = self.venv.reset_member(i, self._seeds[i],
                                                                 self._options[i] or None)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        a = check_actions(actions, (self.num_envs, *self.action_space.shape))
        # rounded to the space's float32 as before; clipping at +-2 first keeps huge finite
        # values finite and still out of range (so they are clipped and counted downstream)
        self._actions = np.clip(a, -2.0, 2.0).astype(np.float32)

    def step_wait(self):
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        obs, rewards, terminated, truncated, _ = self.venv.step(self._actions)
        self._actions = None
        obs = np.array(obs, np.float32)
        dones = terminated | truncated
        infos: list[dict[str, Any]] = [{"TimeLimit.truncated": bool(truncated[i])}
                                       for i in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            infos[i]["episode_metrics"] = self.venv.member_metrics(i)
            infos[i]["terminal_observation"] = obs[i].copy()
            obs[i], self.reset_infos[i] = self.venv.reset_member(i)
        return obs, rewards.astype(np.float32), dones.astype(bool), infos

    def close(self) -> None:
        self.venv.close()

    # --- attribute access: one shared vector env ---------------------------------------------
    def _count(self, indices: VecEnvIndices) -> int:
        return len(self._get_indices(indices))

    def _get_indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [getattr(self.venv, attr_name)] * self._count(indices)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None,
                   **method_kwargs) -> list[Any]:
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result] * self._count(indices)

    def env_is_wrapped(self, wrapper_class, indices: VecEnvIndices = None) -> list[bool]:
        return [False] * self._count(indices)

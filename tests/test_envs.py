"""Gymnasium environments: checker, seeding, pickling, subprocesses, vector equivalence."""

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest

import tether_env  # noqa: F401  (registers the ids)
from tests.conftest import run_python
from tether_env.dynamics import layout as L
from tether_env.envs.floater_env import TetheredFloaterEnv, TetheredFloaterVectorEnv
from tether_env.envs.registration import ENVS

SHORT = {"episode_duration": 2.0}


def _rollout(env, seed, n=30):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(123)
    for _ in range(n):
        obs, r, term, trunc, _ = env.step(rng.uniform(-1, 1, env.action_space.shape))
        out.append(np.append(obs, r))
        if term or trunc:
            break
    return out


@pytest.mark.parametrize("render_mode", [None, "rgb_array"])
@pytest.mark.parametrize("env_id", list(ENVS))
def test_gymnasium_checker_passes_without_warnings(env_id, render_mode):
    from gymnasium.utils.env_checker import check_env

    env = gym.make(f"tether_env:{env_id}", render_mode=render_mode, **SHORT)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=render_mode is None)


def test_registered_ids_and_spaces():
    for env_id in ENVS:
        assert env_id in gym.registry
    env = gym.make("tether_env:SPMDamperTensioner-v1", **SHORT)
    assert env.action_space.shape == (2,) and env.action_space.dtype == np.float32
    assert np.all(np.isfinite(env.observation_space.low))


def test_same_seed_same_trajectory_different_seed_different():
    env = gym.make("tether_env:SPMDamper-v1", **SHORT)
    a, b, c = _rollout(env, 7), _rollout(env, 7), _rollout(env, 8)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=False))


def test_pickled_env_continues_identically():
    env = TetheredFloaterEnv(floater="spm", control="damper", **SHORT)
    env.reset(seed=3)
    for _ in range(5):
        env.step(np.array([0.3], np.float32))
    clone = pickle.loads(pickle.dumps(env))
    for _ in range(10):
        o1, r1, *_ = env.step(np.array([-0.2], np.float32))
        o2, r2, *_ = clone.step(np.array([-0.2], np.float32))
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2


def test_make_in_a_fresh_subprocess():
    code = ("import gymnasium as gym; e = gym.make('tether_env:SPMTensioner-v1', "
            "episode_duration=1.0); o, _ = e.reset(seed=0); print(o.shape)")
    assert run_python(code) == "(11,)"


def test_vector_env_matches_scalar_envs():
    vec = gym.make_vec("tether_env:SPMDamper-v1", num_envs=3,
                       vectorization_mode="vector_entry_point", **SHORT)
    assert isinstance(vec.unwrapped, TetheredFloaterVectorEnv)
    obs_v, _ = vec.reset(seed=10)
    scalars = [TetheredFloaterEnv(floater="spm", control="damper", **SHORT) for _ in range(3)]
    obs_s = np.stack([env.reset(seed=10 + i)[0] for i, env in enumerate(scalars)])
    np.testing.assert_allclose(obs_v, obs_s, rtol=0, atol=1e-6)
    actions = np.linspace(-1, 1, 3, dtype=np.float32).reshape(3, 1)
    for _ in range(10):
        obs_v, rew_v, *_ = vec.step(actions)
        steps = [env.step(actions[i]) for i, env in enumerate(scalars)]
        np.testing.assert_allclose(obs_v, np.stack([s[0] for s in steps]), atol=1e-5)
        np.testing.assert_allclose(rew_v, [s[1] for s in steps], rtol=1e-6, atol=1e-9)


def test_vector_autoreset_next_step():
    vec = TetheredFloaterVectorEnv(2, floater="spm", control="damper", episode_duration=0.5)
    vec.reset(seed=0)
    zeros = np.zeros((2, 1), np.float32)
    done_seen = False
    for _ in range(12):
        obs, rew, term, trunc, _ = vec.step(zeros)
        if done_seen:
            assert np.all(rew == 0) and not np.any(term | trunc)
            assert np.all(vec._batch.steps == 0)
            break
        done_seen = bool(np.all(trunc))
    assert done_seen


def test_actions_drive_the_actuators_within_limits():
    env = TetheredFloaterEnv(floater="spm", control="damper_tensioner", **SHORT)
    env.reset(seed=0)
    for _ in range(20):
        env.step(np.array([1.0, -5.0], np.float32))
    y = env._batch.sim.y[0]
    act = env._batch.cfg.actuators
    assert y[L.Y_DAMPER] == pytest.approx(act.damper_max, rel=1e-3)
    assert y[L.Y_STROKE] == pytest.approx(-act.tensioner_stroke, rel=1e-3)

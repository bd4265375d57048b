"""The SB3 VecEnv adapter: SB3's checker, same-step autoreset, scalar equivalence, seeding."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import tether_env  # noqa: F401  (registers the ids)
from tests.conftest import run_python
from tether_env.envs.floater_env import TetheredFloaterEnv

pytest.importorskip("stable_baselines3")

from stable_baselines3.common.vec_env import VecMonitor  # noqa: E402

from tether_env.envs.sb3 import SB3VecEnv  # noqa: E402

SHORT = {"floater": "spm", "control": "damper", "episode_duration": 0.5}  # 10 steps


@pytest.mark.parametrize("env_id, render_mode", [("SPMDamper-v1", None),
                                                  ("TLSPARDamperTensioner-v1", "rgb_array"),
                                                  ("SPMTensioner-v1", "rgb_array")])
def test_sb3_checker_passes_on_the_scalar_env_without_warnings(env_id, render_mode):
    from stable_baselines3.common.env_checker import check_env

    env = gym.make(f"tether_env:{env_id}", render_mode=render_mode, episode_duration=2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, warn=True)
        check_env(env, warn=True)


def test_adapter_matches_scalar_envs_across_autoresets():
    """Same seeds -> the adapter's observations, rewards, dones and terminal observations
    are the scalar envs' (reset by hand as SB3's DummyVecEnv does)."""
    n = 3
    vec = SB3VecEnv(n, **SHORT)
    assert vec.seed(20) == [20, 21, 22]
    obs = vec.reset()
    assert obs.dtype == np.float32 and obs.shape == (n, 11)
    scalars = [TetheredFloaterEnv(**SHORT) for _ in range(n)]
    expected = np.stack([env.reset(seed=20 + i)[0] for i, env in enumerate(scalars)])
    np.testing.assert_allclose(obs, expected, rtol=0, atol=1e-6)
    rng = np.random.default_rng(1)
    ends = 0
    for _ in range(25):  # two and a half episodes
        actions = rng.uniform(-1, 1, (n, 1)).astype(np.float32)
        obs, rewards, dones, infos = vec.step(actions)
        assert obs.dtype == np.float32 and rewards.dtype == np.float32
        for i, env in enumerate(scalars):
            o, r, term, trunc, _ = env.step(actions[i])
            assert dones[i] == (term or trunc)
            assert infos[i]["TimeLimit.truncated"] == (trunc and not term)
            assert r == pytest.approx(float(rewards[i]), rel=1e-6, abs=1e-9)
            if dones[i]:
                ends += 1
                np.testing.assert_allclose(infos[i]["terminal_observation"], o, atol=1e-5)
                o, _ = env.reset()
            np.testing.assert_allclose(obs[i], o, atol=1e-5)
    assert ends == 2 * n


def test_truncation_gives_terminal_observation_and_a_fresh_episode():
    vec = SB3VecEnv(2, **SHORT)
    vec.seed(0)
    vec.reset()
    zeros = np.zeros((2, 1), np.float32)
    for step in range(1, 11):
        obs, _, dones, infos = vec.step(zeros)
        if step < 10:
            assert not dones.any() and "terminal_observation" not in infos[0]
    assert dones.all()
    for i in range(2):
        assert infos[i]["TimeLimit.truncated"] is True
        assert infos[i]["terminal_observation"].shape == (11,)
        assert not np.array_equal(infos[i]["terminal_observation"], obs[i])
        assert np.isfinite(infos[i]["episode_metrics"]["max_tension"])
    # the new episodes really started: ten more steps to the next truncation
    for step in range(1, 11):
        _, _, dones, _ = vec.step(zeros)
        assert dones.all() == (step == 10)


def test_same_seed_same_rollout_and_vecmonitor_episodes():
    def run(seed):
        vec = VecMonitor(SB3VecEnv(2, **SHORT))
        vec.seed(seed)
        out = [vec.reset()]
        episodes = []
        for k in range(12):
            obs, rew, _, infos = vec.step(np.full((2, 1), np.sin(k), np.float32))
            out.append(np.column_stack([obs, rew]))
            episodes += [info["episode"] for info in infos if "episode" in info]
        return out, episodes

    a, ep = run(5)
    b, _ = run(5)
    c, _ = run(6)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[1], c[1])
    assert len(ep) == 2 and all(e["l"] == 10 for e in ep)


def test_attribute_access_and_wrapping():
    vec = SB3VecEnv(3, **SHORT)
    assert vec.get_attr("render_mode") == [None] * 3
    assert vec.get_attr("num_envs", indices=[0, 2]) == [3, 3]
    assert vec.env_is_wrapped(gym.Wrapper) == [False] * 3
    assert vec.settings.episode_duration == 0.5


def test_importing_tether_env_does_not_import_sb3_or_torch():
    code = ("import sys, gymnasium as gym, tether_env; gym.make('tether_env:SPMDamper-v1'); "
            "print(any(m in sys.modules for m in ('stable_baselines3', 'torch')))")
    assert run_python(code) == "False"

"""Bad actions are refused (ValueError naming what was expected); out-of-range ones are
clipped and counted; no NaN reaches a reward or an observation."""

import numpy as np
import pytest

from tether_env.dynamics import layout as L
from tether_env.envs.core import check_actions
from tether_env.envs.floater_env import TetheredFloaterEnv, TetheredFloaterVectorEnv

SHORT = {"episode_duration": 0.5}
BAD_VALUES = [np.nan, np.inf, -np.inf]


@pytest.fixture(scope="module")
def scalar_env():
    return TetheredFloaterEnv(control="damper_tensioner", **SHORT)


@pytest.fixture(scope="module")
def vector_env():
    return TetheredFloaterVectorEnv(3, control="damper", **SHORT)


@pytest.mark.parametrize("bad", BAD_VALUES)
def test_scalar_env_refuses_non_finite_actions(scalar_env, bad):
    scalar_env.reset(seed=0)
    t0 = scalar_env._batch.sim.t.copy()
    with pytest.raises(ValueError, match=r"finite.*1 of its 2 values.*\(2,\)"):
        scalar_env.step(np.array([0.1, bad]))
    assert np.array_equal(scalar_env._batch.sim.t, t0)  # nothing was simulated
    obs, reward, terminated, _, _ = scalar_env.step(np.zeros(2, np.float32))
    assert np.isfinite(reward) and np.all(np.isfinite(obs)) and not terminated


@pytest.mark.parametrize("action", [np.zeros(3), np.zeros((1, 2)), 0.5, [], np.zeros((2, 1))])
def test_scalar_env_refuses_wrong_shapes(scalar_env, action):
    scalar_env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2,\).*got shape"):
        scalar_env.step(action)


def test_a_bare_scalar_is_not_an_action_of_a_size_one_box():
    env = TetheredFloaterEnv(control="damper", **SHORT)
    env.reset(seed=0)
    assert not env.action_space.contains(np.array(0.5, np.float32))  # Gymnasium's own convention
    with pytest.raises(ValueError, match=r"shape \(1,\)"):
        env.step(0.5)
    env.step([0.5])  # a list of the right shape is fine


@pytest.mark.parametrize("action", [["a", "b"], [None, 1.0], [1 + 2j, 0], [[1.0], [1.0, 2.0]],
                                    [10**400, 0]])
def test_scalar_env_refuses_non_numbers(scalar_env, action):
    scalar_env.reset(seed=0)
    with pytest.raises(ValueError, match=r"real numbers of shape \(2,\)"):
        scalar_env.step(action)


@pytest.mark.parametrize("bad", BAD_VALUES)
def test_vector_env_refuses_non_finite_actions(vector_env, bad):
    vector_env.reset(seed=0)
    a = np.zeros((3, 1))
    a[1, 0] = bad
    with pytest.raises(ValueError, match=r"finite.*1 of its 3 values.*\(3, 1\)"):
        vector_env.step(a)
    obs, rewards, *_ = vector_env.step(np.zeros((3, 1)))
    assert np.all(np.isfinite(obs)) and np.all(np.isfinite(rewards))


@pytest.mark.parametrize("action", [np.zeros(3), np.zeros((3, 1, 1)), np.zeros((1, 3)),
                                    np.zeros((3, 2)), np.zeros((1, 1))])
def test_vector_env_refuses_wrong_shapes(vector_env, action):
    vector_env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(3, 1\)"):
        vector_env.step(action)


def test_out_of_range_actions_are_clipped_and_counted_per_episode():
    """A clipped action drives the actuators exactly as the bound would; each step with a
    clipped value counts once; the count restarts with the episode."""
    inside = TetheredFloaterEnv(control="damper_tensioner", **SHORT)
    outside = TetheredFloaterEnv(control="damper_tensioner", **SHORT)
    inside.reset(seed=4)
    outside.reset(seed=4)
    plan = [([1.0, -1.0], [7.0, -3.0]), ([0.2, 0.3], [0.2, 0.3]), ([1.0, 0.5], [1.5, 0.5])]
    for k, (a_in, a_out) in enumerate(plan * 4):
        o1, r1, term1, trunc1, info1 = inside.step(np.array(a_in))
        o2, r2, term2, trunc2, info2 = outside.step(np.array(a_out))
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2 and (term1, trunc1) == (term2, trunc2)
        assert info1["episode_metrics"]["clipped_actions"] == 0
        assert info2["episode_metrics"]["clipped_actions"] == 2 * (k // 3) + (1 if k % 3 < 2 else 2)
        if trunc2:
            break
    # 10 steps of 0.05 s, 7 clipped
    assert trunc2 and info2["episode_metrics"]["clipped_actions"] == 7
    outside.reset(seed=5)
    _, _, _, _, info = outside.step(np.zeros(2))
    assert info["episode_metrics"]["clipped_actions"] == 0


def test_vector_env_reports_clipped_counts_of_ending_episodes():
    env = TetheredFloaterVectorEnv(2, control="damper", **SHORT)
    env.reset(seed=0)
    a = np.array([[2.0], [0.0]])
    for _ in range(env._batch.horizon - 1):
        _, _, _, trunc, infos = env.step(a)
        assert "episode_metrics" not in infos and not trunc.any()
    _, _, _, trunc, infos = env.step(a)
    assert trunc.all()
    metrics = infos["episode_metrics"]
    np.testing.assert_array_equal(metrics["clipped_actions"], [env._batch.horizon, 0])
    np.testing.assert_array_equal(metrics["_clipped_actions"], [True, True])
    np.testing.assert_array_equal(infos["_episode_metrics"], [True, True])
    env.step(a)  # next-step autoreset: counters restart
    np.testing.assert_array_equal(env._batch.tracker.clipped, [0, 0])


def test_diverged_state_gives_a_finite_reward_and_observation():
    env = TetheredFloaterEnv(control="damper", **SHORT)
    env.reset(seed=0)
    env._batch.sim.y[0, L.Y_TH] = np.nan  # as the kernel leaves a diverged floater
    env._batch.sim.events[0, L.E_NONFINITE] = 1.0
    obs, reward, terminated, _, _ = env.step(np.zeros(1))
    assert terminated and np.isfinite(reward) and np.all(np.isfinite(obs))
    assert reward <= -(env.settings.max_pitch / env.settings.pitch_scale) ** 2
    assert env._batch.metrics([0])["termination"][0] == "diverged"


def test_check_actions_keeps_valid_values_exactly():
    a = np.array([[0.25, -1.5]], np.float32)
    out = check_actions(a, (1, 2))
    assert out.dtype == np.float64 and np.array_equal(out, a.astype(np.float64))
    assert check_actions([True, 0], (2,)).tolist() == [1.0, 0.0]


def test_sb3_adapter_refuses_bad_actions():
    pytest.importorskip("stable_baselines3")
    from tether_env.envs.sb3 import SB3VecEnv

    vec = SB3VecEnv(2, control="damper", **SHORT)
    vec.reset()
    for bad in (np.array([[np.nan], [0.0]]), np.array([[0.0], [np.inf]])):
        with pytest.raises(ValueError, match="finite"):
            vec.step(bad)
    with pytest.raises(ValueError, match=r"shape \(2, 1\)"):
        vec.step(np.zeros(2))
    obs, rewards, dones, infos = vec.step(np.array([[1e300], [0.0]]))
    assert np.all(np.isfinite(obs)) and np.all(np.isfinite(rewards))
    for _ in range(20):
        obs, rewards, dones, infos = vec.step(np.array([[1e300], [0.0]]))
        if dones.any():
            break
    assert dones.all()
    assert [i["episode_metrics"]["clipped_actions"] for i in infos] == \
        [vec.venv._batch.horizon, 0]

"""Environments aimed at a task: reset options, JSON specs, horizons, info, episode ends,
sensing. The regular-wave episode is checked against `tether-env regular`'s analysis."""

import json

import gymnasium as gym
import numpy as np
import pytest

import tether_env  # noqa: F401  (registers the ids)
from tether_env.config.floater import load_floater
from tether_env.envs.floater_env import TetheredFloaterEnv, TetheredFloaterVectorEnv
from tether_env.envs.metrics import KEYS
from tether_env.envs.registration import ENVS
from tether_env.experiments.regular import RegularCase, run_regular

REGULAR = {"kind": "regular", "omega": 9.6, "amplitude": 0.03}


def _passive(env_or_vec, n=1):
    """The passive action: damper off (-1), ram at zero stroke (0)."""
    controls = env_or_vec.unwrapped._batch.actuators
    a = np.array([-1.0 if c == "damper" else 0.0 for c in controls])
    return a if n == 1 else np.tile(a, (n, 1))


@pytest.mark.slow
@pytest.mark.parametrize("name, omega, amplitude, pretension", [
    ("spm", 9.3, 0.0344, 1.2),  # deep in the tongue at a short tether
    ("spm", 9.73, 0.0344, 1.4),  # the tongue at the nominal pretension
    ("spm", 8.0, 0.03, 1.4),  # outside: no sub-harmonic
    ("tlspar", 6.44, 0.04, 14.71),  # TLSPAR's tongue
])
def test_passive_regular_episode_matches_the_regular_command(name, omega, amplitude,
                                                             pretension):
    """The env's episode_metrics.subharmonic_pitch equals `tether-env regular`'s
    channels.pitch.subharmonic for the same sea, pretension and duration (issue criterion:
    within 10 % or 0.005 rad)."""
    cfg = load_floater(name)
    (res,) = run_regular(cfg, [RegularCase(omega, amplitude, pretension)], duration=300.0)
    env = TetheredFloaterVectorEnv(1, floater=name, control="damper", episode_duration=300.0)
    env.reset(seed=0, options={"sea": {"kind": "regular", "omega": omega,
                                       "amplitude": amplitude}, "pretension": pretension})
    while True:
        _, _, term, trunc, info = env.step(_passive(env, 1).reshape(1, -1))
        if term[0] or trunc[0]:
            break
    metrics = info["episode_metrics"]
    assert metrics["termination"][0] == "time_limit"
    expected = res.channels["pitch"]["subharmonic"]
    got = metrics["subharmonic_pitch"][0]
    assert abs(got - expected) <= max(0.1 * expected, 0.005), (got, expected)
    harmonic = res.channels["pitch"]["harmonic"]
    assert metrics["harmonic_pitch"][0] == pytest.approx(harmonic, rel=0.05)


def test_options_fix_the_episode():
    env = TetheredFloaterEnv(floater="spm", control="damper", episode_duration=1.0)
    _, info = env.reset(seed=3, options={"sea": REGULAR, "pretension": 1.3,
                                         "initial_pitch": 0.01})
    assert info["sea"] == REGULAR and info["pretension"] == pytest.approx(1.3)
    assert env.unwrapped._batch.sim.y[0, 2] == 0.01
    _, info = env.reset(seed=3, options={"pretension_fraction": 0.9})
    assert info["pretension"] == pytest.approx(0.9 * load_floater("spm").tether.pretension)
    _, info = env.reset(seed=4, options={"sea": {"kind": "jonswap", "hs": 0.03, "tp": 1.3,
                                                 "gamma": 2.0}})
    assert info["sea"]["kind"] == "jonswap" and info["sea"]["gamma"] == 2.0
    _, info = env.reset(seed=4, options={"sea": {"kind": "regular", "omega_ratio": [1.9, 2.1],
                                                 "amplitude": [0.01, 0.02]}})
    w1 = env.unwrapped._batch.w1
    assert 1.9 * w1 <= info["sea"]["omega"] <= 2.1 * w1
    assert 0.01 <= info["sea"]["amplitude"] <= 0.02


@pytest.mark.parametrize("options, message", [
    ({"seaa": REGULAR}, "unknown reset option"),
    ({"sea": {"kind": "swell"}}, "kind must be one of"),
    ({"sea": {"kind": "regular", "omega": 9.6}}, "amplitude"),
    ({"sea": {"kind": "regular", "omega": 0.1, "amplitude": 0.01}}, "outside the hydro"),
    ({"sea": {"kind": "regular", "omega": 9.6, "amplitude": 5.0}}, "breaking"),
    ({"sea": {"kind": "pm", "hs": 0.02, "tp": 1.0, "gamma": 3}}, "unknown key"),
    ({"sea": {"kind": "jonswap", "hs": float("nan"), "tp": 1.0}}, "positive"),
    ({"pretension": -1.0}, "positive"),
    ({"pretension": 1.4, "pretension_fraction": 1.0}, "not both"),
    ({"initial_pitch": 2.0}, "capsize"),
    ({"initial_pitch": "0.1"}, "number"),
    ("regular", "must be a dict"),
])
def test_bad_options_raise_value_error_naming_them(options, message):
    env = TetheredFloaterEnv(floater="spm", control="damper", episode_duration=1.0)
    with pytest.raises(ValueError, match=message):
        env.reset(seed=0, options=options)


def test_vector_env_takes_member_options_and_a_reset_mask():
    vec = TetheredFloaterVectorEnv(3, floater="spm", control="damper", episode_duration=1.0)
    vec.reset(seed=0, options=[{"pretension": 1.2}, None, {"pretension": 1.6}])
    p = vec._batch.pretension.copy()
    assert p[0] == pytest.approx(1.2) and p[2] == pytest.approx(1.6)
    for _ in range(3):
        vec.step(_passive(vec, 3))
    t = vec._batch.sim.t.copy()
    vec.reset(options={"reset_mask": np.array([False, True, False]), "pretension": 1.5})
    assert vec._batch.sim.t[1] == 0 and vec._batch.sim.t[0] == t[0] and vec._batch.sim.t[2] == t[2]
    assert vec._batch.pretension[1] == pytest.approx(1.5)
    with pytest.raises(ValueError, match="list of num_envs = 3"):
        vec.reset(options=[{}, {}])
    with pytest.raises(ValueError, match="reset_mask"):
        vec.reset(options={"reset_mask": [1, 0, 1]})


def test_spec_with_a_sea_survives_json_and_make():
    env = gym.make("tether_env:TLSPARTensioner-v1", episode_duration=2.0,
                   sea={"kind": "mixture", "seas": [{"kind": "regular", "omega_ratio": 2.0,
                                                     "amplitude": 0.02},
                                                    {"kind": "pm", "hs": [0.02, 0.04],
                                                     "tp": 1.0}], "weights": [1, 3]},
                   observations=["pitch", "pitch_rate", "tension"], obs_noise={"pitch": 1e-4})
    text = env.spec.to_json()
    spec = gym.envs.registration.EnvSpec.from_json(text)
    again = gym.make(spec)
    assert json.loads(again.spec.to_json()) == json.loads(text)
    a, _ = env.reset(seed=5)
    b, _ = again.reset(seed=5)
    np.testing.assert_array_equal(a, b)
    assert a.shape == (3,)


def test_registered_horizon_and_overrides():
    for env_id in ENVS:
        assert gym.spec(env_id).max_episode_steps == 6000
    env = gym.make("tether_env:SPMDamper-v1", max_episode_steps=7)
    env.reset(seed=0)
    for _ in range(7):
        _, _, term, trunc, info = env.step(np.zeros(1, np.float32))
    assert trunc and not term
    assert set(KEYS) <= set(info["episode_metrics"])
    assert info["episode_metrics"]["duration"] == pytest.approx(0.35)
    env = gym.make("tether_env:SPMDamper-v1", episode_duration=0.5)
    env.reset(seed=0)
    for _ in range(10):
        _, _, _, trunc, info = env.step(np.zeros(1, np.float32))
    assert trunc and info["episode_metrics"]["termination"] == "time_limit"
    vec = gym.make_vec("tether_env:SPMDamper-v1", 2, vectorization_mode="vector_entry_point",
                       max_episode_steps=4)
    vec.reset(seed=0)
    for _ in range(4):
        _, _, _, trunc, info = vec.step(np.zeros((2, 1), np.float32))
    assert trunc.all() and info["_episode_metrics"].all()
    assert info["episode_metrics"]["duration"] == pytest.approx([0.2, 0.2])


def test_reward_terms_sum_and_metrics_at_every_end():
    vec = TetheredFloaterVectorEnv(4, floater="spm", control="damper_tensioner",
                                   episode_duration=0.4)
    vec.reset(seed=1)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(30):
        _, rewards, term, trunc, info = vec.step(rng.uniform(-1.5, 1.5, (4, 2)))
        terms = info["reward_terms"]
        total = terms["pitch"] + terms["effort"] + terms["terminal"]
        np.testing.assert_array_equal(total, rewards)
        if (term | trunc).any():
            done = term | trunc
            np.testing.assert_array_equal(info["_episode_metrics"], done)
            for key in KEYS:
                values = info["episode_metrics"][key][done]
                if key != "termination":
                    assert np.all(np.isfinite(values.astype(float))), key
            ends += int(done.sum())
    assert ends >= 8
    env = TetheredFloaterEnv(floater="tlspar", control="tensioner", episode_duration=0.3)
    env.reset(seed=2)
    while True:
        _, r, term, trunc, info = env.step(env.action_space.sample())
        assert sum(info["reward_terms"].values()) == r
        json.dumps(info, allow_nan=False)
        if term or trunc:
            break


def test_capsize_and_breaking_end_the_episode_with_a_penalty():
    env = TetheredFloaterEnv(floater="spm", control="damper", max_pitch=0.02,
                             episode_duration=120.0)
    env.reset(seed=0, options={"sea": {"kind": "regular", "omega": 9.3, "amplitude": 0.0344},
                               "pretension": 1.2})
    steps, rewards = 0, []
    while True:
        _, r, term, trunc, info = env.step(np.array([-1.0]))
        steps += 1
        rewards.append(r)
        if term or trunc:
            break
    assert term and info["episode_metrics"]["termination"] == "capsize"
    remaining = 2400 - steps
    assert info["reward_terms"]["terminal"] == pytest.approx(
        -((0.02 / 0.1) ** 2 + 0.01) * remaining)
    # failing never pays: the penalty exceeds the worst the remaining steps could cost
    assert sum(rewards) < -((0.02 / 0.1) ** 2) * 2400 * 0.99
    env = TetheredFloaterEnv(floater="spm", control="damper", breaking_load=1.45,
                             episode_duration=30.0)
    env.reset(seed=0, options={"sea": REGULAR, "pretension": 1.4})
    while True:
        _, _, term, trunc, info = env.step(np.array([-1.0]))
        if term or trunc:
            break
    assert term and info["episode_metrics"]["termination"] == "breaking"
    assert info["episode_metrics"]["max_tension"] > 1.45


def test_sensing_subset_noise_and_latency():
    base = dict(floater="spm", control="damper", episode_duration=2.0)
    plain = TetheredFloaterEnv(**base)
    late = TetheredFloaterEnv(**base, obs_latency=3)
    few = TetheredFloaterEnv(**base, observations=["pitch", "pitch_rate", "tension"])
    noisy = TetheredFloaterEnv(**base, obs_noise={"pitch": 0.01})
    assert few.observation_space.shape == (3,)
    outs = {k: [e.reset(seed=9, options={"sea": REGULAR})[0]]
            for k, e in (("plain", plain), ("late", late), ("few", few), ("noisy", noisy))}
    for _ in range(10):
        for k, e in (("plain", plain), ("late", late), ("few", few), ("noisy", noisy)):
            outs[k].append(e.step(np.zeros(1))[0])
    plain_o, late_o = np.array(outs["plain"]), np.array(outs["late"])
    np.testing.assert_array_equal(late_o[3:], plain_o[:-3])
    np.testing.assert_array_equal(late_o[:3], np.repeat(plain_o[:1], 3, axis=0))
    np.testing.assert_array_equal(np.array(outs["few"]), plain_o[:, [0, 1, 5]])
    noise = (np.array(outs["noisy"]) - plain_o)[:, 0] * 0.1  # pitch channel is theta / 0.1
    assert 0.003 < np.std(noise) < 0.03 and np.allclose(np.array(outs["noisy"])[:, 1:],
                                                        plain_o[:, 1:])


def test_measure_all_reads_every_channel_as_the_full_observation_does():
    """measure_all: every channel as a full, noise-free sensor set reads it, whatever the
    env's channels, noise and latency (the benchmark's time series of a reduced-sensing
    policy come from it)."""
    base = dict(floater="spm", control="damper", episode_duration=2.0)
    full = TetheredFloaterVectorEnv(2, **base)
    few = TetheredFloaterVectorEnv(2, **base, observations=["tension", "pitch", "pitch_rate"],
                                   obs_noise={"pitch": 0.01}, obs_latency=2)
    options = {"sea": REGULAR}
    obs, _ = full.reset(seed=[3, 4], options=options)
    few_obs, _ = few.reset(seed=[3, 4], options=options)
    rng = np.random.default_rng(2)
    for _ in range(12):
        np.testing.assert_array_equal(full.measure_all(), obs)
        np.testing.assert_array_equal(few.measure_all(), obs)
        assert few_obs.shape == (2, 3)
        a = rng.uniform(-1, 1, (2, 1)).astype(np.float32)
        obs = full.step(a)[0]
        few_obs = few.step(a)[0]


@pytest.mark.parametrize("control", ["damper", "tensioner", "damper_tensioner"])
def test_no_channel_saturates_in_the_default_seas(control):
    vec = TetheredFloaterVectorEnv(8, floater="spm", control=control, episode_duration=120.0)
    obs, _ = vec.reset(seed=11)
    rng = np.random.default_rng(1)
    peak = np.abs(obs).max(axis=0)
    for _ in range(2400):
        obs, *_ = vec.step(rng.uniform(-1, 1, (8, vec._batch.action_dim)))
        peak = np.maximum(peak, np.abs(obs).max(axis=0))
    assert peak.max() < 0.5 * vec.single_observation_space.high[0], peak

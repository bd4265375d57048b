"""Residual PPO (agents.residual): the wrapper, per-member baseline resets, the loaded
composite and the config option."""

import json

import numpy as np
import pytest
import yaml

from agents.config import load_config
from agents.policies import load_policy, registry
from tether_env.envs.settings import OBSERVATIONS
from tether_env.errors import ConfigError

pytest.importorskip("stable_baselines3")

ALL_LAWS = sorted(n for n in registry() if n.startswith("TLSPARDamperTensioner-v1/"))


def _observations(steps: int, n: int, seed: int) -> np.ndarray:
    """(steps, n, channels) smooth random observations (a few sinusoids and noise)."""
    rng = np.random.default_rng(seed)
    t = np.arange(steps)[:, None, None] * 0.05
    w = rng.uniform(2.0, 7.0, (1, n, len(OBSERVATIONS)))
    phase = rng.uniform(0, 2 * np.pi, (1, n, len(OBSERVATIONS)))
    return (0.5 * np.sin(w * t + phase) + 0.05 * rng.standard_normal(
        (steps, n, len(OBSERVATIONS)))).astype(np.float32)


@pytest.mark.parametrize("name", ALL_LAWS)
@pytest.mark.parametrize("as_mask", [False, True])
def test_reset_members_restarts_only_those_members(name, as_mask):
    """Batched with one member restarted = each member run alone (the restarted one by a
    fresh policy from the restart on)."""
    obs = _observations(60, 3, seed=len(name))
    cut = 25
    batch = load_policy(name)
    batch.reset(3)
    got = [batch(obs[k]) for k in range(cut)]
    batch.reset_members(np.array([False, True, False]) if as_mask else [1])
    got = np.array(got + [batch(obs[k]) for k in range(cut, len(obs))])
    for i in range(3):
        alone = load_policy(name)
        alone.reset(1)
        start = cut if i == 1 else 0
        ref = np.array([alone(obs[k, i:i + 1])[0] for k in range(start, len(obs))])
        np.testing.assert_array_equal(got[start:, i], ref)


def _residual_settings(scale=0.5, observe=False) -> dict:
    return {"baseline": "skyhook", "scale": scale, "observe_baseline": observe}


def _config_dict(residual: dict, **extra) -> dict:
    return {"env_id": "tether_env:TLSPARDamper-v1",
            "env": {"episode_duration": 1.0, "initial_pitch": 0.05,
                    "sea": {"kind": "regular", "omega_ratio": [1.9, 2.1],
                            "amplitude": [0.03, 0.07]}},
            "n_envs": 3, "total_timesteps": 96, "seed": 3, "checkpoint_every": 10_000,
            "ppo": {"n_steps": 16, "batch_size": 48, "n_epochs": 1, "net_arch": [8, 8],
                    "log_std_init": -1.5},
            "validation": {"evaluations": 0}, "residual": residual, **extra}


def _config(tmp_path, residual: dict):
    path = tmp_path / "residual.yaml"
    path.write_text(yaml.safe_dump(_config_dict(residual)))
    return load_config(path)


def _zero_correction_ends(spec, settings, baseline, n: int, seed: int, steps: int,
                          observe: bool = False) -> int:
    """Step the residual wrapper with zero PPO actions beside the plain env driven by
    `baseline`, asserting equal observations (the baseline's action appended when
    `observe`), rewards and dones; the number of (all-member) episode ends."""
    from agents.residual import ResidualVecEnv
    from tether_env.envs.sb3 import SB3VecEnv

    wrapped = ResidualVecEnv(SB3VecEnv(n, settings=settings), spec)
    plain = SB3VecEnv(n, settings=settings)
    wrapped.seed(seed)
    plain.seed(seed)
    obs_w, obs_p = wrapped.reset(), plain.reset()
    baseline.reset(n)
    ends = 0
    for _ in range(steps):
        action = baseline(obs_p)
        if observe:
            np.testing.assert_array_equal(obs_w[:, -1:], action)
        np.testing.assert_array_equal(obs_w[:, :obs_p.shape[1]], obs_p)
        obs_w, r_w, d_w, _ = wrapped.step(np.zeros(action.shape, np.float32))
        obs_p, r_p, d_p, _ = plain.step(action)
        np.testing.assert_array_equal(r_w, r_p)
        np.testing.assert_array_equal(d_w, d_p)
        if d_p.any():
            assert d_p.all()  # one time limit for all members
            baseline.reset(n)
            ends += 1
    return ends


@pytest.mark.parametrize("observe", [False, True])
def test_wrapper_at_zero_correction_is_the_baseline(tmp_path, observe):
    """Zero PPO actions through the wrapper give the trajectories of the baseline run on
    the plain env (two autoresets included: 20-step episodes, 50 steps)."""
    from agents.config import env_settings
    from agents.residual import ResidualSpec

    cfg = _config(tmp_path, _residual_settings(observe=observe))
    spec = ResidualSpec.for_config(cfg)
    settings = env_settings(cfg)
    baseline = load_policy("TLSPARDamper-v1/skyhook", settings)
    assert _zero_correction_ends(spec, settings, baseline, 3, 40, 50, observe) == 2


def test_a_residual_on_passive_starts_with_every_actuator_off(tmp_path):
    """On the passive baseline (both actuators of a damper-tensioner id), zero PPO actions
    give the passive floater's trajectories (damper off, stroke 0), where plain PPO's zero
    action would hold the damper at half c_max."""
    from agents.config import env_settings
    from agents.residual import ResidualSpec

    data = _config_dict({"baseline": "passive", "scale": 1.0},
                        env_id="tether_env:TLSPARDamperTensioner-v1")
    path = tmp_path / "passive.yaml"
    path.write_text(yaml.safe_dump(data))
    cfg = load_config(path)
    spec = ResidualSpec.for_config(cfg)
    settings = env_settings(cfg)
    baseline = load_policy("TLSPARDamperTensioner-v1/passive", settings)
    baseline.reset(2)
    np.testing.assert_array_equal(baseline(np.zeros((2, len(OBSERVATIONS)), np.float32)),
                                  [[-1.0, 0.0], [-1.0, 0.0]])
    assert _zero_correction_ends(spec, settings, baseline, 2, 7, 30) == 1


class Scripted:
    """A stand-in SB3 VecEnv: given observations; member `ends_member` ends at `ends_at`."""

    def __init__(self, obs: np.ndarray, ends_member: int, ends_at: int):
        from gymnasium import spaces
        from stable_baselines3.common.vec_env.base_vec_env import VecEnv

        class Env(VecEnv):
            def __init__(inner):
                super().__init__(obs.shape[1], spaces.Box(-9, 9, (obs.shape[2],), np.float32),
                                 spaces.Box(-1, 1, (1,), np.float32))
                inner.k, inner.sent = 0, []

            def reset(inner):
                inner.k = 0
                return obs[0].copy()

            def step_async(inner, actions):
                inner.sent.append(np.array(actions))

            def step_wait(inner):
                inner.k += 1
                done = np.zeros(obs.shape[1], bool)
                done[ends_member] = inner.k == ends_at
                infos = [{} for _ in range(obs.shape[1])]
                if done.any():
                    infos[ends_member]["terminal_observation"] = obs[inner.k, ends_member]
                return obs[inner.k].copy(), np.zeros(obs.shape[1], np.float32), done, infos

            def close(inner): ...
            def get_attr(inner, *a, **k): return [None] * obs.shape[1]
            def set_attr(inner, *a, **k): ...
            def env_method(inner, *a, **k): return [None] * obs.shape[1]
            def env_is_wrapped(inner, *a, **k): return [False] * obs.shape[1]

        self.env = Env()


def test_wrapper_resets_the_baseline_of_the_member_whose_episode_ends(tmp_path):
    """Member 1 ends at step 12 (the others carry on): the env then gets, for member 1, a
    fresh baseline's actions from its new first observation; for the others, those of a
    baseline that never restarted. (Here the new first observation is the scripted next
    one, standing in for the reset member's.)"""
    from agents.residual import ResidualSpec, ResidualVecEnv

    spec = ResidualSpec.for_config(_config(tmp_path, _residual_settings(observe=True)))
    obs = _observations(40, 3, seed=9)
    fake = Scripted(obs, ends_member=1, ends_at=12).env
    wrapped = ResidualVecEnv(fake, spec)
    first = wrapped.reset()
    seen = [first]
    for _ in range(len(obs) - 1):
        seen.append(wrapped.step(np.zeros((3, 1), np.float32))[0])
    sent = np.array(fake.sent)[:, :, 0]  # (steps, members) the env received
    for i in range(3):
        alone = load_policy("TLSPARDamper-v1/skyhook")
        alone.reset(1)
        start = 12 if i == 1 else 0
        ref = np.array([alone(obs[k, i:i + 1])[0, 0] for k in range(start, len(obs) - 1)])
        np.testing.assert_array_equal(sent[start:, i], ref)
        np.testing.assert_array_equal(np.array(seen)[start:-1, i, -1], ref)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    from agents.train import train

    out = tmp_path_factory.mktemp("residual_run")
    path = out / "cfg.yaml"
    path.write_text(yaml.safe_dump(_config_dict(_residual_settings(scale=0.7,
                                                                   observe=True))))
    train(load_config(path), out / "run")
    return out / "run"


def test_loaded_composite_is_baseline_plus_scaled_model_action(trained):
    """load_policy(model.zip) = clip(skyhook + 0.7 * the model's deterministic action on
    the normalised observation with the skyhook's action appended), step after step."""
    import pickle

    from stable_baselines3 import PPO

    from agents.config import env_settings
    from tether_env.envs.sb3 import SB3VecEnv

    sidecar = json.loads((trained / "model.json").read_text())
    assert sidecar["residual"]["baseline"] == "TLSPARDamper-v1/skyhook"
    model = PPO.load(trained / "model.zip", device="cpu")
    with open(trained / "vecnormalize.pkl", "rb") as f:
        norm = pickle.load(f)  # noqa: S301 (written by this test)
    cfg = load_config(trained.parent / "cfg.yaml")
    policy = load_policy(str(trained / "model.zip"))
    baseline = load_policy("TLSPARDamper-v1/skyhook", env_settings(cfg))
    env = SB3VecEnv(3, settings=env_settings(cfg))
    env.seed(5)
    obs = env.reset()
    policy.reset(3)
    baseline.reset(3)
    moved = 0.0
    for _ in range(15):
        b = baseline(obs)
        x = norm.normalize_obs(np.concatenate([obs, b], axis=1)).astype(np.float32)
        u = np.clip(model.predict(x, deterministic=True)[0], -1, 1)
        expected = np.clip(b + 0.7 * u, -1, 1).astype(np.float32)
        got = policy(obs)
        np.testing.assert_array_equal(got, expected)
        moved = max(moved, float(np.max(np.abs(got - b))))
        obs = env.step(got)[0]
    assert moved > 0  # the model's correction is not nil: the check sees the model
    assert policy.identity()["residual"]["scale"] == 0.7
    policy.check_spaces(len(OBSERVATIONS), 1)  # the env's 11 channels, not the model's 12


def test_initial_correction_is_near_zero(tmp_path):
    """A fresh residual model's mean action is ~0 (SB3 initialises the action layer with
    gain 0.01), so training starts at the baseline."""
    from agents.train import build_model, make_training_env

    cfg = _config(tmp_path, _residual_settings())
    venv = make_training_env(cfg)
    model = build_model(cfg, venv)
    obs = venv.reset()
    u = model.predict(obs, deterministic=True)[0]
    assert np.max(np.abs(u)) < 0.05
    venv.close()


def test_config_residual_option(tmp_path):
    plain = _config_dict(_residual_settings())
    plain.pop("residual")
    path = tmp_path / "plain.yaml"
    path.write_text(yaml.safe_dump(plain))
    assert "residual" not in load_config(path).to_dict()  # plain runs keep their hash
    for bad, key in (({"baseline": "detuning"}, "residual.baseline"),
                     ({"baseline": "skyhook", "scale": 0.0}, "residual.scale"),
                     ({"baseline": "skyhook", "scale": 2.5}, "residual.scale")):
        path.write_text(yaml.safe_dump(_config_dict(bad)))
        with pytest.raises(ConfigError, match=key):
            load_config(path)


def test_two_law_baseline_round_trips_and_zero_correction_is_the_combination(tmp_path):
    """A residual on a damper-tensioner combination: its spec survives JSON (the sidecar)
    and rebuilds the same combined law; zero PPO actions through the wrapper give the
    combination's own trajectories on the plain env."""
    from agents.config import env_settings
    from agents.residual import ResidualSpec

    data = _config_dict({"baseline": "skyhook_detuning", "scale": 0.5})
    data["env_id"] = "tether_env:TLSPARDamperTensioner-v1"
    path = tmp_path / "both.yaml"
    path.write_text(yaml.safe_dump(data))
    cfg = load_config(path)
    settings = env_settings(cfg)
    spec = ResidualSpec.from_dict(json.loads(json.dumps(ResidualSpec.for_config(cfg).to_dict())),
                                  "sidecar")
    combination = load_policy("TLSPARDamperTensioner-v1/skyhook_detuning", settings)
    assert spec.build_baseline() == combination
    assert _zero_correction_ends(spec, settings, combination, 2, 8, 30) == 1


def test_subharmonic_estimate_of_a_sinusoid_at_w1_is_its_amplitude_and_phase():
    """Pitch a sin(w1 t) (pitch_scale units) and its rate: once the resonators have rung
    in, the skyhook's estimate is the input itself (unit gain, zero phase at the centre),
    so the features are (sin w1 t, cos w1 t, log10 a)."""
    from agents.residual import subharmonic_features

    sky = load_policy("TLSPARDamper-v1/skyhook", observations=("pitch", "pitch_rate",
                                                               "tether_angle"))
    sky.reset(2)
    w1, dt = sky.plant.w1, sky.control_dt
    amps = np.array([0.3, 0.002])
    for k in range(4000):
        phase = w1 * k * dt
        obs = np.stack([amps * np.sin(phase), amps * np.cos(phase), np.zeros(2)], axis=1)
        sky(obs.astype(np.float32))
    got = subharmonic_features(*sky.subharmonic_estimate())
    np.testing.assert_allclose(got[:, 0], np.sin(phase), atol=0.01)
    np.testing.assert_allclose(got[:, 1], np.cos(phase), atol=0.01)
    np.testing.assert_allclose(got[:, 2], np.log10(amps), atol=0.005)


def test_subharmonic_features_bounds():
    from agents.residual import LOG_AMPLITUDE, subharmonic_features

    got = subharmonic_features(np.array([0.0, 1e-9, 30.0]), np.array([0.0, 0.0, 40.0]))
    np.testing.assert_array_equal(got[0], [0.0, 0.0, LOG_AMPLITUDE[0]])
    np.testing.assert_array_equal(got[1], [1.0, 0.0, LOG_AMPLITUDE[0]])
    np.testing.assert_allclose(got[2], [0.6, 0.8, LOG_AMPLITUDE[1]], rtol=1e-6)


def test_observed_subharmonic_follows_each_members_own_baseline(tmp_path):
    """With observe_subharmonic, the three appended values are the features of a baseline
    run on that member alone (member 1 ends at step 12 and restarts its baseline; its
    terminal observation carries the old episode's estimate)."""
    from agents.residual import ResidualSpec, ResidualVecEnv, subharmonic_features

    spec = ResidualSpec.for_config(_config(tmp_path, {**_residual_settings(),
                                                      "observe_subharmonic": True}))
    assert spec.extra_observations(1) == 3
    obs = _observations(40, 3, seed=4)
    fake = Scripted(obs, ends_member=1, ends_at=12).env
    wrapped = ResidualVecEnv(fake, spec)
    assert wrapped.observation_space.shape == (len(OBSERVATIONS) + 3,)
    seen, infos = [wrapped.reset()], []
    for _ in range(len(obs) - 1):
        step = wrapped.step(np.zeros((3, 1), np.float32))
        seen.append(step[0])
        infos.append(step[3])
    seen = np.array(seen)
    ending = load_policy("TLSPARDamper-v1/skyhook")  # member 1's old episode, continued
    ending.reset(1)
    for k in range(13):
        ending(obs[k, 1:2])
    terminal = infos[11][1]["terminal_observation"]
    np.testing.assert_array_equal(terminal[:-3], obs[12, 1])
    np.testing.assert_array_equal(terminal[-3:],
                                  subharmonic_features(*ending.subharmonic_estimate())[0])
    for i in range(3):
        alone = load_policy("TLSPARDamper-v1/skyhook")
        alone.reset(1)
        start = 12 if i == 1 else 0
        for k in range(start, len(obs) - 1):
            alone(obs[k, i:i + 1])
            ref = subharmonic_features(*alone.subharmonic_estimate())[0]
            np.testing.assert_array_equal(seen[k, i, -3:], ref)
            np.testing.assert_array_equal(seen[k, i, :-3], obs[k, i])


def test_observe_subharmonic_option(tmp_path):
    """Off: the config and the spec keep the fields they had before it (hashes and model
    identities unchanged); on: it needs a baseline that keeps an estimate; a saved spec
    without it reads as off."""
    from agents.residual import ResidualSpec
    from tether_env.errors import TetherEnvError

    cfg = _config(tmp_path, _residual_settings())
    assert "observe_subharmonic" not in cfg.to_dict()["residual"]
    saved = ResidualSpec.for_config(cfg).to_dict()
    assert "observe_subharmonic" not in saved
    assert ResidualSpec.from_dict(saved, "sidecar").extra_observations(1) == 0
    with pytest.raises(ConfigError, match="residual.observe_subharmonic"):
        _config(tmp_path, {"observe_subharmonic": True})
    with pytest.raises(TetherEnvError, match="keeps no such estimate"):
        ResidualSpec.for_config(_config(tmp_path, {"baseline": "constant", "scale": 0.5,
                                                   "observe_subharmonic": True}))
    with pytest.raises(TetherEnvError, match="observe_subharmonic"):
        ResidualSpec.from_dict({**saved, "observe_subharmonic": 1}, "sidecar")


def test_composite_policy_hands_the_correction_the_estimate(tmp_path):
    """At evaluation (ResidualPolicy) the correction sees the env's observation with the
    baseline's features appended, as in training, and its output lands scaled on b."""
    from agents.residual import ResidualPolicy, ResidualSpec, subharmonic_features

    spec = ResidualSpec.for_config(_config(tmp_path, {**_residual_settings(),
                                                      "observe_subharmonic": True}))
    got = []
    policy = ResidualPolicy(spec, lambda x: got.append(np.array(x)) or
                            np.full((len(x), 1), 0.5, np.float32))
    alone = load_policy("TLSPARDamper-v1/skyhook")
    policy.reset(2)
    alone.reset(2)
    for x in _observations(30, 2, seed=8):
        b = alone(x)
        action = policy(x)
        np.testing.assert_array_equal(got[-1][:, -3:],
                                      subharmonic_features(*alone.subharmonic_estimate()))
        np.testing.assert_array_equal(action, np.clip(b + 0.25, -1, 1))


def _tensioner_config(tmp_path, residual: dict, duration: float = 1.0):
    data = _config_dict({"baseline": "passive", "scale": 1.0, **residual},
                        env_id="tether_env:TLSPARTensioner-v1")
    data["env"]["episode_duration"] = duration
    path = tmp_path / "decisions.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_config(path)


def test_decisions_hold_the_lagged_correction_and_sum_the_rewards(tmp_path):
    """decision_interval 0.25 s (5 control steps of 0.05 s) and correction_lag 0.1 s: the env
    gets, at inner step m of a decision, u + (s0 - u) (1 - dt / lag)^(m + 1), s0 the lagged
    value before it (a first-order lag's closed form, 0 at the start of an episode); one
    wrapper step is 5 env steps, its reward their sum; 20-step episodes end at decision 4."""
    from agents.config import env_settings
    from agents.residual import ResidualSpec, ResidualVecEnv
    from tether_env.envs.sb3 import SB3VecEnv

    cfg = _tensioner_config(tmp_path, {"decision_interval": 0.25, "correction_lag": 0.1})
    spec, settings = ResidualSpec.for_config(cfg), env_settings(cfg)
    assert spec.decision_steps == 5
    n, alpha = 2, 0.05 / 0.1
    wrapped, plain = ResidualVecEnv(SB3VecEnv(n, settings=settings), spec), \
        SB3VecEnv(n, settings=settings)
    wrapped.seed(11)
    plain.seed(11)
    obs_w, obs_p = wrapped.reset(), plain.reset()
    decisions = np.random.default_rng(4).uniform(-1, 1, (8, n, 1)).astype(np.float32)
    start = np.zeros((n, 1))
    for j, u in enumerate(decisions):
        np.testing.assert_array_equal(obs_w, obs_p)
        obs_w, r_w, d_w, _ = wrapped.step(u)
        total = np.zeros(n, np.float32)
        for m in range(5):
            lagged = u + (start - u) * (1 - alpha) ** (m + 1)
            obs_p, r_p, d_p, _ = plain.step(np.clip(lagged, -1, 1).astype(np.float32))
            total += r_p
        start = u + (start - u) * (1 - alpha) ** 5
        np.testing.assert_allclose(r_w, total, rtol=1e-6)
        np.testing.assert_array_equal(d_w, d_p)
        assert d_w.all() == (j % 4 == 3)
        if d_p.all():
            start = np.zeros((n, 1))


def test_the_policy_decides_at_the_steps_training_does(tmp_path):
    """ResidualPolicy with decision_steps 5 asks its correction for a new value at steps
    0, 5, 10, ... only, and its actions then equal the wrapper's (same correction as a
    function of PPO's observation, same env)."""
    from agents.config import env_settings
    from agents.residual import ResidualPolicy, ResidualSpec, ResidualVecEnv
    from tether_env.envs.sb3 import SB3VecEnv

    cfg = _tensioner_config(tmp_path, {"decision_interval": 0.25, "correction_lag": 0.1,
                                       "channels": ["pitch", "stroke"]})
    spec, settings = ResidualSpec.for_config(cfg), env_settings(cfg)
    asked = []

    def correction(seen):
        asked.append(seen.copy())
        return np.tanh(3.0 * seen[:, :1] - seen[:, 1:2]).astype(np.float32)

    policy = ResidualPolicy(spec, correction)
    policy.reset(2)
    wrapped, plain = ResidualVecEnv(SB3VecEnv(2, settings=settings), spec), \
        SB3VecEnv(2, settings=settings)
    wrapped.seed(5)
    plain.seed(5)
    obs_w, obs = wrapped.reset(), plain.reset()
    assert obs_w.shape == (2, 2)
    for _ in range(3):
        u = correction(obs_w)
        obs_w, _, _, _ = wrapped.step(u)
    asked.clear()
    for _ in range(15):
        obs, _, _, _ = plain.step(policy(obs))
    assert len(asked) == 3
    np.testing.assert_array_equal(obs[:, [OBSERVATIONS.index("pitch"),
                                          OBSERVATIONS.index("stroke")]], obs_w)


def test_margins_of_a_regular_wave_read_the_detuning_map():
    """A sinusoidal elevation of amplitude a at 1.95 w1 (the nominal installation, tension
    channel 0): the detuning law's a_hat is a, and the margins are the map's a_c and a_s at
    the nominal tension's rows over a (the table interpolated to w_hat = 1.95 w1), ln and
    clipped; stable offsets read +2; before any wave every margin reads -2."""
    from agents import baselines as B
    from agents.residual import MARGIN_CLIP, margin_features

    law = load_policy("TLSPARTensioner-v1/detuning")
    law.reset(1)
    obs = np.zeros((1, len(OBSERVATIONS)), np.float32)
    law(obs)
    first = margin_features(law)[0]
    np.testing.assert_array_equal(first[:2 * B.OFFSETS], -MARGIN_CLIP)
    assert first[2 * B.OFFSETS] == 0.0
    p, dt = law.plant, law.control_dt
    w, a = 1.95 * p.w1, 0.03
    eta, rate = OBSERVATIONS.index("elevation"), OBSERVATIONS.index("elevation_rate")
    for k in range(1, 300):
        obs[0, eta] = a / p.r_wl * np.sin(w * k * dt)
        obs[0, rate] = a / p.r_wl * w / p.w1 * np.cos(w * k * dt)
        law(obs)
    critical, slack, amplitude, _ = law.offset_margins()
    np.testing.assert_allclose(amplitude, a, rtol=1e-6)
    table = law.table
    i = int(np.abs(table.tensions - p.pretension).argmin())
    half = B.OFFSETS // 2
    for j, row in enumerate(i - np.arange(-half, half + 1)):
        expect_c = np.interp(w, table.omegas, table.critical[row])
        expect_s = np.interp(w, table.omegas, table.slack[row])
        if np.isfinite(expect_c):
            np.testing.assert_allclose(critical[0, j], expect_c / a, rtol=1e-4)
        else:
            assert np.isinf(critical[0, j])
        np.testing.assert_allclose(slack[0, j], expect_s / a, rtol=1e-4)
    got = margin_features(law)[0]
    with np.errstate(divide="ignore"):
        expect = np.clip(np.log(critical[0]), -MARGIN_CLIP, MARGIN_CLIP)
    np.testing.assert_allclose(got[:B.OFFSETS], np.nan_to_num(expect, posinf=MARGIN_CLIP),
                               rtol=1e-5)
    assert got[2 * B.OFFSETS] == 1.0 and abs(got[2 * B.OFFSETS + 1] - 3.0) < 1e-4


def test_decision_options_are_checked_and_round_trip(tmp_path):
    """Bad values are refused with the key named; a spec with the options survives its
    sidecar form, and one without them keeps its old form."""
    from agents.residual import ResidualSpec
    from tether_env.errors import TetherEnvError

    for bad, key in (({"decision_interval": 0.07}, "whole number of control steps"),
                     ({"decision_interval": 0.3}, "must divide env.episode_duration"),
                     ({"correction_lag": -1.0}, "residual.correction_lag"),
                     ({"channels": ["pitch", "bogus"]}, "residual.channels"),
                     ({"channels": ["pitch", "pitch"]}, "must not repeat")):
        with pytest.raises(ConfigError, match=key):
            _tensioner_config(tmp_path, bad)
    with pytest.raises(ConfigError, match="residual.observe_margins"):
        _config(tmp_path, {**_residual_settings(), "observe_margins": True})
    with pytest.raises(ConfigError, match="residual.decision_interval"):
        _config(tmp_path, {"decision_interval": 0.25})
    cfg = _tensioner_config(tmp_path, {"decision_interval": 0.25, "correction_lag": 3.0,
                                       "channels": ["stroke"], "observe_margins": True})
    spec = ResidualSpec.for_config(cfg)
    saved = json.loads(json.dumps(spec.to_dict()))
    assert ResidualSpec.from_dict(saved, "sidecar") == spec
    assert saved["estimator"]["tau"] > 0 and saved["channels"] == ["stroke"]
    plain = ResidualSpec.for_config(_tensioner_config(tmp_path, {}))
    assert set(plain.to_dict()) == {"baseline", "params", "scale", "observe_baseline"}
    with pytest.raises(TetherEnvError, match="decision_steps"):
        ResidualSpec.from_dict({**saved, "decision_steps": 0}, "sidecar")


def test_actuators_limit_what_ppo_drives(tmp_path):
    """On a damper-tensioner id with actuators [tensioner]: PPO's action is the stroke
    only; the env gets the baseline's damper command (passive: off, -1) beside b + u, in
    training and in the loaded composite; bad names are refused."""
    from agents.config import env_settings
    from agents.residual import ResidualPolicy, ResidualSpec, ResidualVecEnv
    from tether_env.envs.sb3 import SB3VecEnv

    data = _config_dict({"baseline": "passive", "scale": 1.0, "actuators": ["tensioner"]},
                        env_id="tether_env:TLSPARDamperTensioner-v1")
    path = tmp_path / "drives.yaml"
    path.write_text(yaml.safe_dump(data))
    cfg = load_config(path)
    spec, settings = ResidualSpec.for_config(cfg), env_settings(cfg)
    assert spec.actuators == (1,) and spec.correction_dim(2) == 1
    wrapped, plain = ResidualVecEnv(SB3VecEnv(2, settings=settings), spec), \
        SB3VecEnv(2, settings=settings)
    assert wrapped.action_space.shape == (1,)
    wrapped.seed(3)
    plain.seed(3)
    obs_w, obs_p = wrapped.reset(), plain.reset()
    u = np.array([[0.4], [-0.7]], np.float32)
    policy = ResidualPolicy(spec, lambda seen: u)
    policy.reset(2)
    full = np.array([[-1.0, 0.4], [-1.0, -0.7]], np.float32)
    for _ in range(5):
        np.testing.assert_array_equal(policy(obs_p), full)
        obs_w, r_w, _, _ = wrapped.step(u)
        obs_p, r_p, _, _ = plain.step(full)
        np.testing.assert_array_equal(obs_w, obs_p)
        np.testing.assert_array_equal(r_w, r_p)
    assert ResidualSpec.from_dict(json.loads(json.dumps(spec.to_dict())), "sidecar") == spec
    for bad, message in ((["stroke"], "must be actuators of the env id"),
                         (["tensioner", "tensioner"], "must not repeat")):
        data["residual"]["actuators"] = bad
        path.write_text(yaml.safe_dump(data))
        with pytest.raises(ConfigError, match=message):
            load_config(path)

"""The policy registry (`agents.load_policy`, `tether-agents policies`) and every baseline."""

import json
import math

import gymnasium as gym
import numpy as np
import pytest

import tether_env  # noqa: F401
from agents import load_policy
from agents.baselines import SUB_SPAN, SkyhookDamper, plant, rollout
from agents.cli import main
from agents.policies import policy_list
from tether_env.envs.registration import ENVS
from tether_env.errors import TetherEnvError

NAMES = [p["name"] for p in policy_list()]
TONGUE = {"kind": "regular", "omega_ratio": 2.0, "amplitude": 0.0344}  # SPM, a_c ~ 2.3 cm


def _obs(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).normal(0, 0.6, (n, 11)).astype(np.float32)


@pytest.fixture(scope="module")
def envs():
    """One short-episode env per id (3 s)."""
    return {e: gym.make(f"tether_env:{e}", episode_duration=3.0) for e in ENVS}


@pytest.mark.parametrize("name", NAMES)
def test_policy_shapes_range_and_an_episode(name, envs):
    policy = load_policy(name)
    env = envs[policy.env_id]
    k = env.action_space.shape
    policy.reset(5)
    batch = policy(_obs(5, 0))
    assert batch.shape == (5,) + k and batch.dtype == np.float32
    assert np.all(np.abs(batch) <= 1)
    policy.reset(1)
    single = policy(_obs(1, 0)[0])
    assert single.shape == k and single.dtype == np.float32
    if name.endswith("/ppo"):  # a network: torch sums in a batch-size dependent order
        np.testing.assert_allclose(single, batch[0], rtol=1e-5, atol=1e-6)
    else:  # the same first step, member 0
        np.testing.assert_array_equal(single, batch[0])
    run = rollout(env, policy, seed=1)
    assert run["steps"] == 60 and np.isfinite(run["return"])
    assert run["metrics"]["clipped_actions"] == 0


@pytest.mark.parametrize("name", NAMES)
def test_reset_clears_the_memory(name):
    """After reset(n) a used policy acts as a fresh one on the same observations."""
    used, fresh = load_policy(name), load_policy(name)
    for step in range(6):
        used(_obs(3, 10 + step))
    used.reset(4)
    for step in range(6):
        np.testing.assert_array_equal(used(_obs(4, 20 + step)), fresh(_obs(4, 20 + step)))


def test_skyhook_remembers_and_checks_the_batch_size():
    """The skyhook's relative rate uses the previous tether angle: after the same history,
    the same observation after a jump of the tether angle gives another action; a batch of
    another size needs reset(n)."""
    w1 = SkyhookDamper(deadband=0.01).plant.w1
    history = np.zeros((601, 1, 11), np.float32)
    t = np.arange(601) * 0.05  # 23 periods of w1 and a step: the phase is back near 0
    history[:, 0, 0] = np.sin(w1 * t)  # a sub-harmonic at w1, pitch_scale units
    history[:, 0, 1] = np.cos(w1 * t)  # its rate, pitch_scale w1 units
    policies = [load_policy("SPMDamper-v1/skyhook", deadband=0.01) for _ in range(2)]
    for policy in policies:
        policy.reset(1)
        for obs in history[:-1]:
            policy(obs)
    step = history[-1].copy()  # rate near +1: the damper opposes it (on)
    moved = step.copy()
    moved[0, 6] = history[-1, 0, 6] + 1.0  # tether angle jumps 0.1 rad in 0.05 s: off
    assert policies[0](step)[0, 0] > -1.0 and policies[1](moved)[0, 0] == -1.0
    with pytest.raises(ValueError, match="reset"):
        policies[0](np.zeros((2, 11), np.float32))
    policies[0].reset(2)
    assert policies[0](np.zeros((2, 11), np.float32)).shape == (2, 1)


def test_a_policy_reads_the_envs_channel_subset():
    env = gym.make("tether_env:SPMDamper-v1",
                   observations=["tether_angle", "pitch_rate", "pitch"], episode_duration=1.0)
    policy = load_policy("SPMDamper-v1/skyhook", env=env)
    obs, _ = env.reset(seed=0)
    assert policy(obs).shape == (1,)
    with pytest.raises(ValueError, match="shape"):
        policy(np.zeros(11, np.float32))


@pytest.mark.parametrize("ratio", [1.8, 2.0, 2.2, 3.0])
def test_the_skyhook_band_follows_half_the_wave_frequency(ratio):
    """A regular elevation at w = ratio x w1 and a pitch at w / 2: once the wave frequency
    is read, the skyhook's band is centred at w / 2 (held within SUB_SPAN x w1), where its
    two resonators pass the pitch rate with unit gain and no phase lag, so v equals the
    pitch rate channel (here a pure sub-harmonic) to 1 % of its amplitude."""
    law = load_policy("SPMDamper-v1/skyhook")
    w1, dt = plant("spm").w1, law.control_dt
    w = ratio * w1
    centre = min(max(w / 2, SUB_SPAN[0] * w1), SUB_SPAN[1] * w1)
    seen = {}
    band = law._subharmonic

    def spy(pitch, rate, centre=None):  # what the command's band gets and gives
        seen["centre"], seen["v"] = centre, band(pitch, rate, centre)[1]
        return None, seen["v"]

    law._subharmonic = spy
    law.reset(1)
    errors = []
    for k in range(1, 1201):
        t = k * dt
        ch = {"elevation": np.array([math.sin(w * t)]),
              "pitch": np.array([math.sin(0.5 * w * t)]),
              "pitch_rate": np.array([0.5 * w / w1 * math.cos(0.5 * w * t)]),
              "tether_angle": np.zeros(1)}
        law.command(ch, 1)
        if t > 40.0:
            assert seen["centre"][0] == pytest.approx(centre, rel=1e-3)
            errors.append(abs(seen["v"][0] - ch["pitch_rate"][0]) / (0.5 * w / w1))
    if centre == w / 2:
        assert max(errors) < 0.01
    else:  # off-centre (3 w1 / 2 against 1.25 w1): the band attenuates it
        assert max(errors) > 0.1


def test_a_missing_channel_is_a_clear_error():
    env = gym.make("tether_env:SPMDamper-v1", observations=["pitch", "pitch_rate"])
    with pytest.raises(ValueError, match="tether_angle"):
        load_policy("SPMDamper-v1/skyhook", env=env)
    with pytest.raises(ValueError, match="tether_angle"):
        SkyhookDamper(observations=("pitch", "pitch_rate"))


def test_load_policy_errors():
    with pytest.raises(ValueError, match="SPMDamper-v1/skyhook"):
        load_policy("SPMDamper-v1/no_such")
    with pytest.raises(ValueError, match="unknown policy"):
        load_policy("SPMDamper-v1/detuning")  # a tensioner law on the damper-only id
    with pytest.raises(ValueError, match="SPMTensioner-v1"):
        load_policy("SPMTensioner-v1/detuning", env=gym.make("tether_env:SPMDamper-v1"))
    with pytest.raises(TetherEnvError, match="no such model file"):
        load_policy("/nonexistent/model.zip")
    assert load_policy("tether_env:SPMDamper-v1/constant").env_id == "SPMDamper-v1"


def test_cli_lists_every_policy_as_strict_json(capsys):
    assert main(["policies", "--json"]) == 0
    out = capsys.readouterr().out
    payload = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-strict JSON {c}"))
    assert out.count("\n") == 1 and list(payload) == ["policies"]
    rows = payload["policies"]
    assert [r["name"] for r in rows] == NAMES
    assert all(set(r) == {"name", "kind", "env_id", "description"}
               and r["kind"] == ("trained" if r["name"].endswith("/ppo") else "baseline")
               and r["name"].startswith(r["env_id"] + "/") for r in rows)
    for env_id in ENVS:  # passive and at least two more for every id
        names = {r["name"].split("/")[1] for r in rows if r["env_id"] == env_id}
        assert "passive" in names and len(names) >= 3


def test_cli_table_and_bad_env(capsys):
    assert main(["policies", "--env", "TLSPARTensioner-v1"]) == 0
    out = capsys.readouterr().out
    assert "TLSPARTensioner-v1/detuning" in out and "SPMDamper-v1" not in out
    assert main(["policies", "--env", "Nope-v1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Nope-v1" in err


# --- physics: SPM in a regular wave at 2 w1, inside the principal tongue ------------------
@pytest.fixture(scope="module")
def tongue():
    """Episodes of 60 s at 1.4 N, starting from 0.01 rad of pitch (so the sub-harmonic
    grows within the episode)."""
    def run(env_id: str, name: str) -> dict:
        env = gym.make(f"tether_env:{env_id}", sea=TONGUE, pretension=1.4,
                       episode_duration=60.0)
        return rollout(env, load_policy(f"{env_id}/{name}", env=env), seed=0,
                       options={"initial_pitch": 0.01})
    return run


def test_detuning_takes_the_floater_out_of_the_tongue(tongue):
    passive = tongue("SPMTensioner-v1", "passive")["metrics"]
    detuned = tongue("SPMTensioner-v1", "detuning")["metrics"]
    assert passive["subharmonic_pitch"] > 0.02  # in the tongue
    assert detuned["subharmonic_pitch"] < 0.2 * passive["subharmonic_pitch"]
    assert detuned["termination"] == "time_limit"


def test_tension_regulation_reduces_the_dynamic_tension(tongue):
    passive = tongue("SPMTensioner-v1", "passive")
    regulated = tongue("SPMTensioner-v1", "tension_regulation")
    assert regulated["tension_rms"] < passive["tension_rms"]
    assert regulated["metrics"]["min_tension"] > 0  # the ram does not slacken the line


def test_skyhook_dissipates_less_than_constant_c_max(tongue):
    constant = tongue("SPMDamper-v1", "constant")["metrics"]
    skyhook = tongue("SPMDamper-v1", "skyhook")["metrics"]
    passive = tongue("SPMDamper-v1", "passive")["metrics"]
    assert skyhook["actuator_energy"] < constant["actuator_energy"]
    assert skyhook["subharmonic_pitch"] < 0.1 * passive["subharmonic_pitch"]


def test_skyhook_and_detuning_together(tongue):
    both = tongue("SPMDamperTensioner-v1", "skyhook_detuning")["metrics"]
    passive = tongue("SPMDamperTensioner-v1", "passive")["metrics"]
    assert both["subharmonic_pitch"] < 0.1 * passive["subharmonic_pitch"]

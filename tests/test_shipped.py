"""The shipped trained policies (agents/shipped/<env_id>/): one per env id, loadable by
name, listed as trained, with the command and revision that made them."""

import json

import gymnasium as gym
import numpy as np
import pytest

from agents.cli import main
from agents.policies import SHIPPED, load_policy, policy_list, shipped
from agents.suite_runner import RESULTS
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import CONTROLS, OBSERVATIONS, EnvSettings

pytest.importorskip("stable_baselines3")


def _obs(n: int, seed: int) -> np.ndarray:
    """(n, channels) random observations in the env's scaled range."""
    return np.random.default_rng(seed).uniform(-1, 1, (n, len(OBSERVATIONS))).astype(np.float32)


@pytest.mark.parametrize("env_id", list(ENVS))
def test_every_id_has_a_shipped_policy_by_name(env_id):
    a, b = load_policy(f"{env_id}/ppo"), load_policy(f"tether_env:{env_id}/ppo")
    assert a.env_id == b.env_id == env_id
    dim = len(CONTROLS[ENVS[env_id][1]])  # one action per actuator of the id
    a.reset(4)
    batch = a(_obs(4, 1))
    assert batch.shape == (4, dim) and batch.dtype == np.float32 and np.all(np.abs(batch) <= 1)
    a.reset(1)
    one = a(_obs(4, 1)[0])
    assert one.shape == (dim,)
    # one observation = member 0 of a batch, to float32 rounding: torch's matrix products
    # sum in a batch-size dependent order
    np.testing.assert_allclose(one, batch[0], rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("env_id", list(ENVS))
def test_metadata_names_the_command_revision_and_config(env_id):
    info = load_policy(f"{env_id}/ppo").metadata
    folder = SHIPPED / env_id
    assert info["env_id"] == env_id and info["name"] == f"{env_id}/ppo"
    assert info["command"].startswith("tether-agents train agents/configs/")
    assert len(info["revision"]) == 40 and int(info["revision"], 16) >= 0
    assert (folder / info["config"]).is_file()
    sidecar = json.loads((folder / "model.json").read_text())
    assert sidecar["env_id"].split(":")[-1] == env_id
    # a residual policy names its baseline in both files; a plain one in neither
    assert (sidecar.get("residual") or {}).get("baseline") == info.get("residual_baseline")
    curve = info["validation"]["curve"]
    assert curve[0]["timesteps"] == 0 and curve[-1]["timesteps"] == info["timesteps"]
    for name in ("model.zip", "vecnormalize.pkl"):  # a 64x64 MLP: small files
        assert (folder / name).stat().st_size < 400_000


def test_listed_as_trained_by_the_cli(capsys):
    assert main(["policies", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["policies"]
    trained = {r["name"]: r for r in rows if r["kind"] == "trained"}
    assert set(trained) == {f"{e}/ppo" for e in ENVS} == set(shipped())
    assert all(r["env_id"] == n.split("/")[0] and r["description"] for n, r in trained.items())
    assert [r for r in policy_list() if r["kind"] == "trained"] == list(trained.values())


@pytest.mark.parametrize("env_id", list(ENVS))
def test_a_short_rollout_runs(env_id):
    env = gym.make(f"tether_env:{env_id}", episode_duration=0.5)
    policy = load_policy(f"{env_id}/ppo", env)
    obs, _ = env.reset(seed=3, options={"sea": {"kind": "regular", "omega_ratio": 2.0,
                                                "amplitude": 0.03}})
    policy.reset(1)
    steps = 0
    done = False
    while not done:
        obs, reward, term, trunc, _ = env.step(policy(obs))
        assert np.isfinite(reward)
        steps, done = steps + 1, term or trunc
    assert steps == 10
    env.close()


def test_bad_use_of_a_shipped_name():
    with pytest.raises(ValueError, match="takes no parameters"):
        load_policy("SPMDamper-v1/ppo", gain=2.0)
    with pytest.raises(ValueError, match="the policy is for SPMDamper-v1"):
        load_policy("SPMDamper-v1/ppo", EnvSettings(floater="tlspar", control="damper"))
    with pytest.raises(ValueError, match="unknown policy 'SPMDamper-v1/ppo2'"):
        load_policy("SPMDamper-v1/ppo2")


def test_a_suite_benchmark_runs_a_shipped_policy_by_name(tmp_path, capsys):
    """`tether-agents benchmark SUITE --policies <env_id>/ppo`: its rows beside passive's,
    listed as trained with the shipped description; the same episode as run_episodes."""
    import yaml

    from agents.benchmark import run_episodes
    from agents.suite_runner import BAND
    from agents.suites import parse_suite

    data = {"name": "one", "seeds": [2], "episode_duration": 3.0, "initial_pitch": 0.05,
            "cases": [{"name": "tongue", "floater": "tlspar", "group": "regular_grid",
                       "sea": {"kind": "regular", "omega_ratio": 2.0, "amplitude": 0.05}}]}
    (tmp_path / "one.yaml").write_text(yaml.safe_dump(data))
    assert main(["benchmark", str(tmp_path / "one.yaml"), "--policies", "TLSPARDamper-v1/ppo",
                 "--out", str(tmp_path / "run"), "--no-report", "--json"]) == 0
    rows = {r["policy"]: r for r in json.loads(capsys.readouterr().out)["results"]}
    assert set(rows) == {"TLSPARDamper-v1/ppo", "TLSPARDamper-v1/passive"}
    (listed,) = [p for p in json.loads((tmp_path / "run" / RESULTS).read_text())["policies"]
                 if p["name"] == "TLSPARDamper-v1/ppo"]
    assert listed["kind"] == "trained"
    assert listed["description"] == shipped()["TLSPARDamper-v1/ppo"][2]["description"]
    settings = EnvSettings(floater="tlspar", control="damper", episode_duration=3.0)
    alone, _ = run_episodes(load_policy("TLSPARDamper-v1/ppo", settings), settings, [2], BAND,
                            options=[parse_suite(data).cases[0].options(2)])
    for key in ("actuator_energy", "subharmonic_pitch", "max_tension"):
        assert alone[0][key] == pytest.approx(rows["TLSPARDamper-v1/ppo"][key], rel=1e-9)


def test_a_model_that_sees_some_channels_fits_its_env():
    """TLSPARTensioner-v1/ppo sees the stroke channel and the margins (18 values, not the
    env's 11 channels plus 17): it fits its env, and is refused on one of 2 actions."""
    from tether_env.errors import TetherEnvError

    model = load_policy("TLSPARTensioner-v1/ppo").model
    model.check_spaces(len(OBSERVATIONS), 1)
    with pytest.raises(TetherEnvError, match="the model takes 18 observations"):
        model.check_spaces(len(OBSERVATIONS), 2)

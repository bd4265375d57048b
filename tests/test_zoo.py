"""rl-zoo3: agents/configs/zoo/ppo.yml and the documented `rl_zoo3.train` command line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tether_env.envs.registration import ENVS

ROOT = Path(__file__).resolve().parents[1]
ZOO_PPO = ROOT / "agents" / "configs" / "zoo" / "ppo.yml"
AGENT_CONFIGS = {"spm_damper": "SPMDamper-v1", "tlspar_damper": "TLSPARDamper-v1"}
POLICY_KEYS = ("net_arch", "log_std_init")  # agents' ppo keys that rl-zoo3 takes as policy_kwargs


def _zoo() -> dict:
    return yaml.safe_load(ZOO_PPO.read_text())


def test_the_zoo_file_has_hyperparameters_for_every_registered_id():
    assert set(_zoo()) - {"default"} == set(ENVS)


@pytest.mark.parametrize("name", sorted(AGENT_CONFIGS))
def test_the_zoo_damper_hyperparameters_are_the_agents_configs(name):
    agent = yaml.safe_load((ROOT / "agents" / "configs" / f"{name}.yaml").read_text())
    zoo = _zoo()[AGENT_CONFIGS[name]]
    ppo = dict(agent["ppo"])
    policy = {k: ppo.pop(k) for k in POLICY_KEYS}
    assert zoo["policy_kwargs"] == policy
    assert {k: zoo[k] for k in ppo} == ppo
    assert zoo["n_envs"] == agent["n_envs"]
    assert zoo["n_timesteps"] == agent["total_timesteps"]
    assert zoo["env_kwargs"] == agent.get("env", {})


def test_rl_zoo3_train_runs_the_documented_command_briefly(tmp_path):
    pytest.importorskip("rl_zoo3")
    from stable_baselines3 import PPO

    logs = tmp_path / "logs"
    cmd = [sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--gym-packages", "tether_env",
           "--env", "SPMDamper-v1", "--conf-file", str(ZOO_PPO), "-f", str(logs),
           "-n", "512", "--seed", "0", "--num-threads", "1",
           "--hyperparams", "n_envs:2", "n_steps:256", "batch_size:64", "n_epochs:1",
           "--env-kwargs", "episode_duration:5.0"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    run = logs / "ppo" / "SPMDamper-v1_1"
    model = PPO.load(run / "SPMDamper-v1.zip", device="cpu")
    assert model.num_timesteps == 512
    assert model.observation_space.shape == (11,) and model.action_space.shape == (1,)
    assert (run / "SPMDamper-v1" / "vecnormalize.pkl").is_file()  # normalize: true

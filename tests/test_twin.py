"""Twin-relative reward (agents.twin): pairs share their seas, the reward is the agent's less
its twin's, the twin is the baseline run alone, and the config option."""

import numpy as np
import pytest
import yaml

from agents.config import env_settings, load_config
from tether_env.errors import ConfigError

pytest.importorskip("stable_baselines3")

RESIDUAL = {"baseline": "skyhook", "scale": 0.5, "observe_baseline": False,
            "twin_reward": True}


def _config(tmp_path, residual: dict):
    data = {"env_id": "tether_env:TLSPARDamper-v1",
            "env": {"episode_duration": 1.0, "initial_pitch": 0.05,
                    "sea": {"kind": "regular", "omega_ratio": [1.9, 2.1],
                            "amplitude": [0.03, 0.07]}},
            "n_envs": 3, "total_timesteps": 96, "seed": 3, "checkpoint_every": 10_000,
            "ppo": {"n_steps": 16, "batch_size": 48, "n_epochs": 1, "net_arch": [8, 8]},
            "validation": {"evaluations": 0}, "residual": residual}
    path = tmp_path / "twin.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_config(path)


def _twin_env(cfg):
    from agents.residual import ResidualSpec, ResidualVecEnv
    from agents.twin import TwinRewardVecEnv

    spec = ResidualSpec.for_config(cfg)
    twin = TwinRewardVecEnv(cfg.n_envs, spec.build_baseline(), settings=env_settings(cfg))
    return twin, ResidualVecEnv(twin, spec)


def test_at_the_baseline_the_pairs_move_alike_and_the_reward_is_zero(tmp_path):
    """Zero corrections make the agent the baseline: over two autoresets (20-step
    episodes) every reward is exactly 0 and each pair sails the same sea."""
    cfg = _config(tmp_path, RESIDUAL)
    twin, env = _twin_env(cfg)
    env.seed(11)
    env.reset()
    n, ends = cfg.n_envs, 0
    for _ in range(50):
        for i in range(n):
            assert twin.venv.describe(i) == twin.venv.describe(n + i)
        _, rewards, dones, infos = env.step(np.zeros((n, 1), np.float32))
        np.testing.assert_array_equal(rewards, 0.0)
        if dones.any():
            assert dones.all() and all(info["TimeLimit.truncated"] for info in infos)
            for info in infos:
                assert info["episode_metrics"]["episode_return"] == \
                    info["twin_metrics"]["episode_return"]
            ends += 1
    assert ends == 2
    seas = [twin.venv.describe(i)["sea"] for i in range(n)]
    assert len({str(s) for s in seas}) == n  # the pairs differ from one another


def test_reward_is_the_agent_less_a_baseline_run_alone(tmp_path):
    """With PPO's corrections non-zero, the episode's summed reward is the agent's return
    less that of the baseline run by itself on a plain env from the same seed."""
    from agents.residual import ResidualSpec, ResidualVecEnv
    from tether_env.envs.sb3 import SB3VecEnv

    cfg = _config(tmp_path, RESIDUAL)
    settings = env_settings(cfg)
    twin, env = _twin_env(cfg)
    env.seed(5)
    env.reset()
    n = cfg.n_envs
    corrections = np.array([[-1.0], [-0.5], [1.0]], np.float32)
    total = np.zeros(n)
    while True:
        _, rewards, dones, infos = env.step(corrections)
        total += rewards
        if dones.any():
            break
    agent = np.array([info["episode_metrics"]["episode_return"] for info in infos])
    alone = ResidualVecEnv(SB3VecEnv(n, settings=settings), ResidualSpec.for_config(cfg))
    alone.seed(5)
    alone.reset()
    baseline_return = np.zeros(n)
    while True:
        _, rewards, dones, _ = alone.step(np.zeros((n, 1), np.float32))
        baseline_return += rewards
        if dones.any():
            break
    np.testing.assert_allclose(total, agent - baseline_return, rtol=1e-5, atol=1e-7)
    assert np.all(np.abs(total) > 0)  # the corrections changed every member's return


def test_twin_reward_needs_a_baseline_and_keeps_old_hashes(tmp_path):
    """twin_reward without residual.baseline is refused; a residual config without the
    twin serialises as before the option existed."""
    with pytest.raises(ConfigError, match="twin_reward"):
        _config(tmp_path, {"twin_reward": True})
    plain = _config(tmp_path, {**RESIDUAL, "twin_reward": False})
    assert "twin_reward" not in plain.to_dict()["residual"]
    assert _config(tmp_path, RESIDUAL).to_dict()["residual"]["twin_reward"] is True


def test_training_env_is_the_twin(tmp_path):
    """`make_training_env` puts the twin under the residual for such a config."""
    from agents.train import make_training_env

    cfg = _config(tmp_path, RESIDUAL)
    env = make_training_env(cfg)
    assert type(env.venv.venv.venv).__name__ == "TwinRewardVecEnv"
    env.close()

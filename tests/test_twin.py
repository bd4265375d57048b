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
    twin = TwinRewardVecEnv(cfg.n_envs, spec.build_baseline(), settings=env_settings(cfg),
                            log_tau=cfg.residual.twin_log_tau)
    return twin, ResidualVecEnv(twin, spec)


@pytest.mark.parametrize("log_tau", [0.0, 0.5])
def test_at_the_baseline_the_pairs_move_alike_and_the_reward_is_zero(tmp_path, log_tau):
    """Zero corrections make the agent the baseline: over two autoresets (20-step
    episodes) every reward is exactly 0 (also as a log ratio) and each pair sails the same
    sea."""
    cfg = _config(tmp_path, {**RESIDUAL, "twin_log_tau": log_tau})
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


def _terms_of_a_run(env, corrections: np.ndarray) -> list[dict]:
    """Every step's reward terms of the residual-wrapped plain env `env` (reset) under
    fixed corrections, until the first episode end."""
    inner, seen = env.venv.venv, []
    step = inner.step

    def recording(actions):
        out = step(actions)
        seen.append({k: np.array(v) for k, v in out[4]["reward_terms"].items()
                     if not k.startswith("_")})
        return out

    inner.step = recording
    while not env.step(corrections)[2].any():
        pass
    return seen


def test_log_ratio_reward_from_runs_alone(tmp_path):
    """twin_log_tau: every step's reward is ln(m_twin + EPS) - ln(m_agent + EPS) plus the
    agent's effort and terminal terms less the twin's, m the exponential average (over tau)
    of -pitch term, both computed here from the agent and the baseline each run alone on a
    plain env from the same seed."""
    from agents.residual import ResidualSpec, ResidualVecEnv
    from agents.twin import EPS
    from tether_env.envs.sb3 import SB3VecEnv

    tau = 0.3
    cfg = _config(tmp_path, {**RESIDUAL, "twin_log_tau": tau})
    settings = env_settings(cfg)
    n = cfg.n_envs
    corrections = np.array([[-1.0], [0.4], [1.0]], np.float32)
    _, env = _twin_env(cfg)
    env.seed(8)
    env.reset()
    got = []
    while True:
        _, rewards, dones, _ = env.step(corrections)
        got.append(rewards)
        if dones.any():
            break
    runs = []
    for u in (corrections, np.zeros_like(corrections)):
        alone = ResidualVecEnv(SB3VecEnv(n, settings=settings), ResidualSpec.for_config(cfg))
        alone.seed(8)
        alone.reset()
        runs.append(_terms_of_a_run(alone, u))
    blend = 1.0 - np.exp(-settings.control_dt / tau)
    mean = np.zeros((2, n))
    expected = []
    for agent, base in zip(*runs, strict=True):
        for k, terms in enumerate((agent, base)):
            mean[k] += blend * (-terms["pitch"] - mean[k])
        log = np.log(mean + EPS)
        expected.append(log[1] - log[0] + agent["effort"] - base["effort"] +
                        agent["terminal"] - base["terminal"])
    np.testing.assert_allclose(np.array(got), np.array(expected), rtol=1e-4, atol=1e-6)
    assert np.all(np.abs(np.array(got)[-1]) > 1e-3)  # the corrections show in the reward


def test_twin_reward_needs_a_baseline_and_keeps_old_hashes(tmp_path):
    """twin_reward without residual.baseline is refused; a residual config without the
    twin serialises as before the option existed."""
    with pytest.raises(ConfigError, match="twin_reward"):
        _config(tmp_path, {"twin_reward": True})
    with pytest.raises(ConfigError, match="twin_log_tau"):
        _config(tmp_path, {**RESIDUAL, "twin_reward": False, "twin_log_tau": 1.0})
    with pytest.raises(ConfigError, match="twin_log_tau"):
        _config(tmp_path, {**RESIDUAL, "twin_log_tau": -1.0})
    plain = _config(tmp_path, {**RESIDUAL, "twin_reward": False})
    assert "twin_reward" not in plain.to_dict()["residual"]
    assert "twin_log_tau" not in _config(tmp_path, RESIDUAL).to_dict()["residual"]
    assert _config(tmp_path, RESIDUAL).to_dict()["residual"]["twin_reward"] is True


def test_training_env_is_the_twin(tmp_path):
    """`make_training_env` puts the twin under the residual for such a config."""
    from agents.train import make_training_env

    cfg = _config(tmp_path, RESIDUAL)
    env = make_training_env(cfg)
    assert type(env.venv.venv.venv).__name__ == "TwinRewardVecEnv"
    env.close()

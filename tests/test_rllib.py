"""RLlib (the `[rllib]` extra): one PPO iteration on the native vector env."""

from __future__ import annotations

import pytest

pytest.importorskip("ray.rllib")

import ray  # noqa: E402
from ray.rllib.algorithms.ppo import PPOConfig  # noqa: E402
from ray.rllib.utils.metrics import (  # noqa: E402
    ENV_RUNNER_RESULTS,
    LEARNER_RESULTS,
    NUM_ENV_STEPS_SAMPLED_LIFETIME,
    NUM_EPISODES_LIFETIME,
)

from tether_env.envs.floater_env import TetheredFloaterVectorEnv  # noqa: E402
from tether_env.envs.settings import EnvSettings  # noqa: E402

MEMBERS = 4  # floaters in the native vector env
BATCH = 400  # env steps per iteration: 100 per member
EPISODE = 2.0  # s: 40 control steps, so every member ends (and autoresets) in the iteration


@pytest.fixture
def local_ray():
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def _config() -> PPOConfig:
    return (PPOConfig()
            .environment("tether_env:SPMDamper-v1", env_config={"episode_duration": EPISODE})
            .env_runners(num_env_runners=0, num_envs_per_env_runner=MEMBERS,
                         gym_env_vectorize_mode="vector_entry_point")
            .training(train_batch_size_per_learner=BATCH, minibatch_size=100, num_epochs=1)
            .resources(num_cpus_for_main_process=1)
            .debugging(seed=0))


def test_one_rllib_ppo_iteration_samples_the_native_vector_env(local_ray):
    algo = _config().build_algo()
    try:
        assert isinstance(algo.env_runner.env.unwrapped, TetheredFloaterVectorEnv)
        result = algo.train()
    finally:
        algo.stop()
    runners = result[ENV_RUNNER_RESULTS]
    steps = EnvSettings(episode_duration=EPISODE).max_steps
    assert runners[NUM_ENV_STEPS_SAMPLED_LIFETIME] >= BATCH
    assert runners[NUM_EPISODES_LIFETIME] >= MEMBERS * (BATCH // MEMBERS // steps)
    # next-step autoreset seen as RLlib expects: every finished episode has its full length
    assert runners["episode_len_min"] == runners["episode_len_max"] == steps
    assert result[LEARNER_RESULTS]["default_policy"]["num_module_steps_trained"] >= BATCH

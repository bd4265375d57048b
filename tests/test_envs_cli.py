"""`tether-env envs`: ids, floater and control, spaces and default horizon of every id."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
from conftest import run_cli
from gymnasium import spaces

from tether_env.cli.envs import table
from tether_env.envs.registration import ENVS
from tether_env.envs.sensing import OBS_LIMIT
from tether_env.envs.settings import OBSERVATIONS, EnvSettings


def _strict(text: str) -> dict:
    def refuse(name):
        raise AssertionError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


@pytest.fixture(scope="module")
def listing() -> dict:
    return _strict(run_cli("envs", "--json").stdout)


def _box(d: dict) -> spaces.Box:
    return spaces.Box(np.array(d["low"], d["dtype"]), np.array(d["high"], d["dtype"]),
                      tuple(d["shape"]), d["dtype"])


def test_envs_lists_every_registered_id_with_its_floater_and_control(listing):
    rows = {r["id"]: r for r in listing["envs"]}
    assert set(rows) == {f"tether_env:{k}" for k in ENVS}
    for env_id, (floater, control) in ENVS.items():
        r = rows[f"tether_env:{env_id}"]
        assert (r["floater"], r["control"]) == (floater, control)
        assert r["actions"] == control.split("_")
    assert set(listing["units"]) >= {"control_dt", "max_episode_steps", "episode_duration"}


def test_envs_gives_the_spaces_and_horizon_of_each_id(listing):
    default = EnvSettings()
    for r in listing["envs"]:
        obs, act = r["observation_space"], r["action_space"]
        assert r["observations"] == list(OBSERVATIONS)
        assert obs["shape"] == [len(OBSERVATIONS)] and obs["dtype"] == "float32"
        assert obs["low"] == [-OBS_LIMIT] * len(OBSERVATIONS)
        assert obs["high"] == [OBS_LIMIT] * len(OBSERVATIONS)
        assert act["shape"] == [len(r["actions"])] and act["dtype"] == "float32"
        assert act["low"] == [-1.0] * len(r["actions"]) and act["high"] == [1.0] * len(r["actions"])
        assert r["control_dt"] == default.control_dt
        assert r["episode_duration"] == default.episode_duration
        assert r["max_episode_steps"] == round(r["episode_duration"] / r["control_dt"])


def test_envs_spaces_are_those_gymnasium_make_builds(listing):
    r = next(r for r in listing["envs"] if r["control"] == "damper_tensioner")
    env = gym.make(r["id"])
    try:
        assert env.observation_space == _box(r["observation_space"])
        assert env.action_space == _box(r["action_space"])
        assert env.spec.max_episode_steps == r["max_episode_steps"]
    finally:
        env.close()


def test_envs_human_output_is_one_line_per_id_and_the_channels(listing):
    lines = table(listing["envs"]).splitlines()
    assert len(lines) == 1 + len(ENVS) + 1
    for line, r in zip(lines[1:-1], listing["envs"], strict=True):
        fields = line.split()
        assert fields[:3] == [r["id"], r["floater"], r["control"]]
        assert int(fields[4]) == len(r["actions"]) and int(fields[5]) == r["max_episode_steps"]
    assert lines[-1].endswith(", ".join(OBSERVATIONS))

"""Tether failure (`run_regular(fail_at=...)`, `tether-env regular --fail-at`) and the
events list of a record (tether_env.analysis.events), issue 15 items 5 and 7."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest

from tether_env.analysis.events import event_list
from tether_env.config.floater import load_floater
from tether_env.dynamics.kernel import SNAP_WINDOW
from tether_env.errors import SimulationError
from tether_env.experiments.regular import RegularCase, after_failure, run_regular

SWELL = RegularCase(6.0, 0.005)


def test_a_cut_spar_rises_by_its_pretension_over_the_waterplane_and_stays_upright():
    cfg = load_floater("tlspar")
    (res,) = run_regular(cfg, [SWELL], duration=60.0, ramp=5.0, fail_at=20.0)
    assert not res.events.diverged
    failure = [e for e in res.event_list if e["type"] == "failure"]
    assert len(failure) == 1 and failure[0]["time"] == pytest.approx(20.0, abs=0.01)
    assert failure[0]["tension"] == pytest.approx(cfg.tether.pretension, rel=0.1)
    after = res.time > res.failure
    assert np.all(res.series[after, 4] == 0.0)  # the line carries nothing
    rise = after_failure(res)["heave_rise"]
    assert rise == pytest.approx(cfg.tether.pretension / (cfg.rho * cfg.g
                                                          * cfg.waterplane_area), rel=0.02)
    assert np.abs(res.series[after, 0]).max() < 0.02  # GM 0.2 m: the free spar stays upright


def test_a_cut_buoy_lolls_to_the_wall_sided_angle():
    """Free, the SPM buoy has a negative GM (the tether held it upright): it lolls to
    tan^2(theta) = -2 GM / BM of a wall-sided cylinder at its free-floating draft."""
    cfg = load_floater("spm")
    (res,) = run_regular(cfg, [SWELL], duration=80.0, ramp=5.0, fail_at=10.0)
    d = cfg.draft - cfg.tether.pretension / (cfg.rho * cfg.g * cfg.waterplane_area)
    dia = cfg.sections[0].diameter
    bm = dia ** 2 / (16.0 * d)
    gm = d / 2 + bm - cfg.cog_height
    assert gm < 0
    loll = math.atan(math.sqrt(-2.0 * gm / bm))
    late = res.time > res.time[-1] - 20.0
    assert abs(res.series[late, 0].mean()) == pytest.approx(loll, rel=0.10)


def test_a_cut_spar_drifts_off_with_the_current():
    cfg = load_floater("tlspar")
    cfg = dataclasses.replace(cfg, damping=dataclasses.replace(cfg.damping, model="morison"))
    (res,) = run_regular(cfg, [SWELL], duration=60.0, ramp=5.0, fail_at=10.0, current=0.05)
    # quadratic drag on the relative velocity: the speed creeps up toward the current's
    # (0.044 m/s by 40-50 s after the cut for m dv/dt = k (U - v)^2 with A11 at low
    # frequency) and cannot pass it
    t, x = res.time, res.series[:, 1]
    late, earlier = t > 50.0, (t > 40.0) & (t <= 50.0)
    v_late = np.polyfit(t[late], x[late], 1)[0]
    v_earlier = np.polyfit(t[earlier], x[earlier], 1)[0]
    assert 0.025 < v_earlier < v_late < 0.05
    assert after_failure(res)["surge_drift"] > 1.0


@pytest.mark.parametrize("fail_at", [0.0, -1.0, 30.0, math.nan])
def test_a_failure_outside_the_run_is_refused(fail_at):
    with pytest.raises(SimulationError, match="failure"):
        run_regular(load_floater("spm"), [SWELL], duration=30.0, fail_at=fail_at)


@pytest.mark.parametrize("tether", ["rigid", "lumped"])
def test_a_failure_needs_the_elastic_tether(tether):
    with pytest.raises(SimulationError, match="elastic"):
        run_regular(load_floater("spm"), [SWELL], duration=2.0, tether=tether, fail_at=1.0)


def test_the_cli_reports_the_failure_and_refuses_a_bad_time():
    cmd = [sys.executable, "-m", "tether_env.cli.main", "regular", "tlspar", "--omega", "6",
           "--amplitude", "0.005", "--duration", "30", "--json"]
    ok = subprocess.run(cmd + ["--fail-at", "10"], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert '"type": "failure"' in ok.stdout and '"after_failure"' in ok.stdout
    bad = subprocess.run(cmd + ["--fail-at", "40"], capture_output=True, text=True)
    assert bad.returncode == 2 and "failure" in bad.stderr and "Traceback" not in bad.stderr


def test_the_events_list_finds_slack_periods_and_their_snap_loads():
    t = np.arange(0.0, 10.0, 0.01)
    tension = np.full(t.size, 5.0)
    tension[(t >= 2.0) & (t < 2.5)] = 0.0
    tension[(t >= 2.7) & (t < 2.8)] = 9.0  # the snap, 0.2 s after the slack period
    tension[(t >= 2.5 + SNAP_WINDOW + 0.2) & (t < 2.5 + SNAP_WINDOW + 0.3)] = 20.0  # too late
    tension[(t >= 6.0) & (t < 6.2)] = -1.0  # slack for the elastic line, not for the rigid
    events = event_list(t, tension)
    assert [e["type"] for e in events] == ["slack", "snap", "slack", "snap"]
    assert events[0]["time"] == pytest.approx(2.0) and events[0]["duration"] == pytest.approx(
        0.5, abs=0.011)
    assert events[1]["time"] == pytest.approx(2.7) and events[1]["tension"] == 9.0
    assert events[2]["time"] == pytest.approx(6.0)
    rigid = event_list(t, np.where(tension == 0.0, 1.0, tension), rigid=True)
    assert [e["type"] for e in rigid] == ["slack", "snap"]
    cut = event_list(t, tension, failure=4.0)
    assert [e["type"] for e in cut] == ["slack", "snap", "failure"]
    assert cut[-1] == {"type": "failure", "time": 4.0, "tension": 5.0}


def test_an_episode_ends_at_its_scheduled_tether_failure_without_penalty():
    import gymnasium as gym

    runs = []
    for options in ({}, {"failure_time": 2.02}):
        env = gym.make("tether_env:SPMDamper-v1", episode_duration=10.0)
        env.reset(seed=5, options=options)
        env.action_space.seed(5)
        rewards, end = [], None
        for k in range(200):
            _, r, terminated, truncated, info = env.step(env.action_space.sample())
            rewards.append(r)
            if terminated or truncated:
                end = (k + 1, terminated, info["episode_metrics"]["termination"])
                break
        runs.append((rewards, end))
    (intact, _), (cut, end) = runs
    assert end == (math.ceil(2.02 / 0.05), True, "tether_failure")
    np.testing.assert_array_equal(cut, intact[:len(cut)])  # the same steps, no penalty


def test_random_tether_failures_follow_their_rate():
    import gymnasium as gym

    rate, n = 0.5, 256
    env = gym.make_vec("tether_env:SPMDamper-v1", num_envs=n, episode_duration=60.0,
                       vectorization_mode="vector_entry_point", failure_rate=rate)
    env.reset(seed=11)
    first = np.full(n, -1)
    for k in range(1200):
        _, _, terminated, _, _ = env.step(np.zeros((n, 1), np.float32))
        first[(first < 0) & terminated] = k + 1
        if np.all(first > 0):
            break
    times = np.where(first > 0, first, 1200) * 0.05
    mean = 1.0 / rate  # exponential: mean and standard deviation 1/rate (+ half a step)
    assert abs(times.mean() - mean - 0.025) < 4.0 * mean / math.sqrt(n)
    assert np.all(first > 0)


@pytest.mark.parametrize("kw", [{"failure_rate": -0.1}, {"failure_rate": 2.0},
                                {"failure_rate": math.nan}])
def test_a_bad_failure_rate_is_refused(kw):
    import gymnasium as gym

    from tether_env.errors import ConfigError

    with pytest.raises(ConfigError, match="failure_rate"):
        gym.make("tether_env:SPMDamper-v1", **kw)


def test_a_bad_failure_time_is_refused():
    import gymnasium as gym

    env = gym.make("tether_env:SPMDamper-v1")
    with pytest.raises(ValueError, match="failure_time"):
        env.reset(seed=0, options={"failure_time": -1.0})

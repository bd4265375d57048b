"""A steady current (tether_env.dynamics.loads, `tether-env regular --current`): the mean
offsets follow the drag and tether-pendulum balance (issue 15 item 2)."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest

from tests.statics import pendulum_offsets
from tether_env.config.floater import load_floater
from tether_env.dynamics.loads import current_drag
from tether_env.errors import ConfigError
from tether_env.experiments.regular import RegularCase, run_regular

CALM = RegularCase(6.0, 0.001)  # a 1 mm swell off the tongue: the means are the statics


def _balance(cfg, speed):
    """Mean tether angle, pitch (rad) and CoG surge (m) of the small-angle statics: the
    tether (tension T0 at the keel pin, L2 below the CoG) carries the drag F, and the pitch
    balances the drag's moment, the tether's and the hydrostatic restoring B GM0."""
    f = 0.5 * cfg.rho * cfg.damping.hull_drag_coefficient * speed * abs(speed)
    tops = np.cumsum([s.height for s in cfg.sections])
    heights = np.linspace(0.0, cfg.draft, 4001)  # the wetted hull, keel up
    dia = np.array([cfg.sections[min(np.searchsorted(tops, h), len(tops) - 1)].diameter
                    for h in heights])
    force = np.trapezoid(f * dia, heights)
    moment = np.trapezoid(f * dia * (heights - cfg.cog_height), heights)
    return pendulum_offsets(cfg, force, moment)


@pytest.mark.parametrize("floater, speed", [("spm", 0.1), ("spm", -0.07), ("tlspar", 0.1)])
@pytest.mark.parametrize("damping", ["linear", "morison"])
def test_the_mean_offsets_follow_the_drag_and_pendulum_balance(floater, speed, damping):
    cfg = load_floater(floater)
    cfg = dataclasses.replace(cfg, damping=dataclasses.replace(cfg.damping, model=damping))
    (res,) = run_regular(cfg, [CALM], duration=60.0, ramp=5.0, current=speed)
    angle, pitch, surge = _balance(cfg, speed)
    ch = res.channels
    assert ch["tether_angle"]["mean"] == pytest.approx(angle, rel=0.10)
    assert ch["pitch"]["mean"] == pytest.approx(pitch, rel=0.10)
    assert ch["surge"]["mean"] == pytest.approx(surge, rel=0.10)


def test_the_hull_drag_is_the_strips_sum():
    cfg = load_floater("spm")  # one cylinder, D 0.1 m, draft 0.15 m
    fx, my = current_drag(cfg, 0.2)
    k = 0.5 * cfg.rho * cfg.damping.hull_drag_coefficient * 0.1 * 0.15
    assert fx == pytest.approx(k * 0.04, rel=1e-12)
    assert my == pytest.approx(k * 0.04 * (0.075 - cfg.cog_height), rel=1e-9)
    assert current_drag(cfg, -0.2) == pytest.approx((-fx, -my), rel=1e-12)


def test_no_current_changes_nothing():
    cfg = load_floater("spm")
    (a,) = run_regular(cfg, [CALM], duration=10.0, ramp=2.0)
    (b,) = run_regular(cfg, [CALM], duration=10.0, ramp=2.0, current=0.0)
    np.testing.assert_array_equal(a.series, b.series)


@pytest.mark.parametrize("bad", [math.nan, math.inf, 11.0, "fast"])
def test_a_bad_current_is_refused(bad):
    with pytest.raises(ConfigError, match="current"):
        run_regular(load_floater("spm"), [CALM], duration=5.0, current=bad)


def test_the_cli_takes_a_current_and_refuses_a_bad_one():
    cmd = [sys.executable, "-m", "tether_env.cli.main", "regular", "spm", "--omega", "6",
           "--amplitude", "0.001", "--duration", "20", "--json"]
    ok = subprocess.run(cmd + ["--current", "0.1"], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert '"current": 0.1' in ok.stdout
    bad = subprocess.run(cmd + ["--current", "nan"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--current" in bad.stderr and "Traceback" not in bad.stderr


@pytest.mark.parametrize("vector", [False, True])
def test_the_environments_take_the_current_as_the_regular_runs_do(vector):
    """SPMDamper-v1 with current=0.1 m/s (no damper, nominal pretension, the regular run's
    swell): the same mean offsets as `run_regular`."""
    import gymnasium as gym

    options = {"sea": {"kind": "regular", "omega": CALM.omega, "amplitude": CALM.amplitude},
               "pretension_fraction": 1.0, "initial_pitch": 0.0}
    kw = dict(current=0.1, episode_duration=60.0, ramp=5.0)
    if vector:
        env = gym.make_vec("tether_env:SPMDamper-v1", num_envs=4,
                           vectorization_mode="vector_entry_point", **kw)
        env.reset(seed=0, options=[options] * 4)
        batch = env.unwrapped._batch
    else:
        env = gym.make("tether_env:SPMDamper-v1", **kw)
        env.reset(seed=0, options=options)
        batch = env.unwrapped._batch
    surge = []
    for _ in range(1199):
        env.step(np.zeros((4, 1) if vector else 1, np.float32))
        surge.append(batch.sim.y[:, 0].copy())
    late = np.array(surge[-400:])  # the last 20 s
    (res,) = run_regular(load_floater("spm"), [CALM], duration=60.0, ramp=5.0, current=0.1)
    np.testing.assert_allclose(late.mean(axis=0), res.channels["surge"]["mean"], rtol=0.02)

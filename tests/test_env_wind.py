"""Wind as an environment option (`wind`, `gust_intensity`; issue 15 item 3): the same mean
offsets as `run_regular` under the same wind, no change at all without it, seeded gusts
with their variance, bad values refused."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from tether_env.config.floater import load_floater
from tether_env.dynamics.forcing import wave_forcing
from tether_env.dynamics.loads import RHO_AIR, Wind
from tether_env.envs.core import TABLE_DT
from tether_env.envs.settings import EnvSettings
from tether_env.experiments.regular import RegularCase, run_regular

CALM = RegularCase(6.0, 0.001)  # a 1 mm swell off the tongue: the means are the statics
OPTIONS = {"sea": {"kind": "regular", "omega": CALM.omega, "amplitude": CALM.amplitude},
           "pretension_fraction": 1.0, "initial_pitch": 0.0}
IDS = {"spm": "tether_env:SPMDamper-v1", "tlspar": "tether_env:TLSPARDamper-v1"}


def _late_means(env, batch, n_steps, last, vector=False):
    """Mean surge and pitch (m, rad) of every member over the last `last` of n_steps
    passive control steps."""
    rows = []
    for _ in range(n_steps):
        env.step(np.zeros((batch.n, 1) if vector else 1, np.float32))
        rows.append(batch.sim.y[:, [0, 2]].copy())
    return np.array(rows[-last:]).mean(axis=0)


@pytest.mark.parametrize("floater, speed, vector", [("spm", 3.0, False), ("tlspar", 0.4, False),
                                                    ("tlspar", -0.4, True)])
def test_a_steady_wind_offsets_the_env_as_the_regular_run(floater, speed, vector):
    """No damper, nominal pretension, the regular run's swell and wind: the env's mean surge
    and pitch over the run's analysis window (the last half) equal `run_regular`'s."""
    kw = dict(wind=speed, episode_duration=100.0, ramp=5.0)
    if vector:
        env = gym.make_vec(IDS[floater], num_envs=3, vectorization_mode="vector_entry_point",
                           **kw)
        env.reset(seed=0, options=[OPTIONS] * 3)
    else:
        env = gym.make(IDS[floater], **kw)
        env.reset(seed=0, options=OPTIONS)
    batch = env.unwrapped._batch
    means = _late_means(env, batch, 1999, 1000, vector)
    (res,) = run_regular(load_floater(floater), [CALM], duration=100.0, ramp=5.0,
                         wind=Wind(speed))
    ch = res.channels
    assert abs(ch["surge"]["mean"]) > 1e-3  # the wind moves the floater
    np.testing.assert_allclose(means[:, 0], ch["surge"]["mean"], rtol=0.02)
    np.testing.assert_allclose(means[:, 1], ch["pitch"]["mean"], rtol=0.02)


def test_no_wind_changes_nothing():
    """A zero wind with a gust intensity gives the very same episodes as no wind: random
    seas, pretensions, pitches and failure times drawn as before, bit for bit (wind=0 alone
    is the default, so it is not a second case)."""
    base = dict(episode_duration=20.0, failure_rate=0.02)
    runs = []
    for kw in (base, {**base, "wind": 0.0, "gust_intensity": 0.2}):
        env = gym.make("tether_env:SPMDamper-v1", **kw)
        obs = [env.reset(seed=7)[0]]
        for k in range(80):
            obs.append(env.step(np.array([0.5 * math.sin(0.3 * k)], np.float32))[0])
        runs.append((np.array(obs), env.unwrapped._batch._fail_step.copy()))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])


def _gusty(seed, **kw):
    env = gym.make("tether_env:SPMDamper-v1", wind=3.0, gust_intensity=0.15,
                   episode_duration=100.0, ramp=2.0, failure_rate=0.02, **kw)
    env.reset(seed=seed, options={k: v for k, v in OPTIONS.items() if k != "pretension_fraction"})
    return env.unwrapped._batch


def test_gusts_are_seeded_after_the_episodes_other_draws():
    """Gusts come from the episode's generator after its other draws: the pretension and the
    failure time drawn are those of the steady wind; the same seed gives the same gusts,
    another seed others."""
    a, b, c = _gusty(5), _gusty(5), _gusty(6)
    env = gym.make("tether_env:SPMDamper-v1", wind=3.0, episode_duration=100.0, ramp=2.0,
                   failure_rate=0.02)
    env.reset(seed=5, options={k: v for k, v in OPTIONS.items() if k != "pretension_fraction"})
    steady = env.unwrapped._batch
    assert a.pretension[0] == steady.pretension[0]
    assert a._fail_step[0] == steady._fail_step[0]
    np.testing.assert_array_equal(a.sim.y, steady.sim.y)
    np.testing.assert_array_equal(a.sim.tables, b.sim.tables)
    assert not np.allclose(a.sim.tables[0, :, 0], c.sim.tables[0, :, 0])


def test_the_gust_load_is_the_kaimal_wind_on_the_windage():
    """The episode's force table less the same sea's wave forcing is 1/2 rho_a C_D A V|V|
    of a wind whose gusts have the Kaimal std I V (within 10 %: 100 s of record) and no
    mean; the pitch moment is that force at the windage's lever."""
    batch = _gusty(11)
    cfg = batch.cfg
    waves = wave_forcing(batch.model, batch.db, batch.components[0], 100.0, 2.0, TABLE_DT,
                         elevation=False).excitation
    table = batch.sim.tables[0]
    assert table.shape == waves.shape
    wind = (table - waves)[int(2.0 / TABLE_DT) + 1:]  # after the ramp
    w = cfg.windage
    k = 0.5 * RHO_AIR * w.drag_coefficient * w.area
    speed = np.sign(wind[:, 0]) * np.sqrt(np.abs(wind[:, 0]) / k)
    gust = speed - 3.0
    assert gust.std() == pytest.approx(0.15 * 3.0, rel=0.10)
    assert abs(gust.mean()) < 0.05 * 0.15 * 3.0
    np.testing.assert_allclose(wind[:, 2], wind[:, 0] * (w.height - cfg.cog_height),
                               rtol=1e-6, atol=1e-12)
    assert np.all(wind[:, 1] == 0.0)


@pytest.mark.parametrize("field, bad", [("wind", math.nan), ("wind", 101.0), ("wind", True),
                                        ("wind", "3"), ("gust_intensity", -0.1),
                                        ("gust_intensity", 1.5), ("gust_intensity", math.inf)])
def test_bad_wind_values_are_refused(field, bad):
    with pytest.raises(ValueError, match=field):
        EnvSettings(**{field: bad})
    with pytest.raises(ValueError, match=field):
        gym.make("tether_env:SPMDamper-v1", **{field: bad})

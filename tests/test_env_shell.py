"""The environments' fast shell: compiled steps, batched resets, wave tables in blocks."""

import math

import numpy as np
import pytest
from scipy.signal import butter, sosfreqz

from tether_env.analysis.online import bandpass_sections, bandpass_sections_batch
from tether_env.envs.core import RATE_DT, TABLE_DT, FloaterBatch
from tether_env.envs.metrics import member
from tether_env.envs.settings import EnvSettings
from tether_env.envs.tables import BLOCK
from tether_env.waves.excitation import elevation_series, excitation_series
from tether_env.waves.synthesis import ramp_factor

REGULAR = {"kind": "regular", "omega": 9.6, "amplitude": 0.03}
JONSWAP = {"kind": "jonswap", "hs": [0.01, 0.02], "tp": [0.6, 0.7], "gamma": [1.0, 5.0]}


@pytest.mark.parametrize("centre", [0.5, 4.818, 9.6, 30.0, 40.0])
def test_closed_form_band_pass_is_scipys_butterworth(centre):
    dt = 0.05
    nyquist = math.pi / dt
    ref = butter(8, [0.75 * centre / nyquist, 1.25 * centre / nyquist], btype="bandpass",
                 output="sos")
    w = np.linspace(0.01, math.pi, 1000)
    _, h_ref = sosfreqz(ref, w)
    _, h = sosfreqz(bandpass_sections(centre, 0.25 * centre, dt), w)
    assert np.max(np.abs(h - h_ref)) < 1e-10


def test_band_pass_batch_rows_are_the_single_designs_and_bands_are_checked():
    centres = np.array([3.0, 9.6, 20.0])
    batch = bandpass_sections_batch(centres, 0.25 * centres, 0.05)
    for c, sos in zip(centres, batch, strict=True):
        np.testing.assert_array_equal(sos, bandpass_sections(c, 0.25 * c, 0.05))
    with pytest.raises(ValueError, match="Nyquist"):
        bandpass_sections(60.0, 15.0, 0.05)


def _batch(n, **kw):
    return FloaterBatch(EnvSettings(**{"episode_duration": 30.0, **kw}), n)


def _run(b, steps, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        b.step(rng.uniform(-1.0, 1.0, (b.n, b.action_dim)))


def test_block_tables_hold_the_rows_of_the_whole_episode_table():
    """After several refills every member's force table is the matching slice of the table
    of its whole episode, and its elevation block the matching control steps."""
    b = _batch(3, sea=JONSWAP, n_components=40)
    b.reset_many([0, 1, 2], [np.random.default_rng(k) for k in range(3)],
                 [b.options(None)] * 3)
    _run(b, 300)  # 15 s: past three force-table shifts and one elevation block
    s = b.settings
    for i in range(3):
        comps = b.components[i]
        g0, rows = int(b._g0[i]), b._rows
        assert g0 > 0
        full = excitation_series(comps, b.db, (g0 + rows) * TABLE_DT, TABLE_DT, s.ramp)
        np.testing.assert_allclose(b.sim.tables[i], full[g0:g0 + rows], rtol=0,
                                   atol=1e-12 * np.abs(full).max())
        k0 = int(b._k0[i])
        assert k0 == BLOCK
        eta = elevation_series(comps, (k0 + BLOCK) * s.control_dt, s.control_dt, s.ramp)
        np.testing.assert_allclose(b._eta[0, i, :, 0], eta[k0:k0 + BLOCK], atol=1e-14)
        assert b.time()[i] == pytest.approx(300 * s.control_dt, abs=1e-9)


def test_observed_elevation_and_rate_follow_the_sea_across_blocks():
    b = _batch(1, sea=REGULAR, observations=("elevation", "elevation_rate"))
    b.reset(0, np.random.default_rng(1), b.options(None))
    comps, s = b.components[0], b.settings
    r = math.sqrt(b.cfg.waterplane_area / math.pi)
    for k in range(1, 300):
        b.step(np.zeros((1, 1)))
        obs = b.observe(None)[0]
        t = k * s.control_dt
        eta, before = comps.elevation(np.array([t, t - RATE_DT])) * ramp_factor(
            np.array([t, t - RATE_DT]), s.ramp)
        assert obs[0] == pytest.approx(eta / r, rel=1e-6, abs=1e-7)
        assert obs[1] == pytest.approx((eta - before) / RATE_DT / (r * b.w1), rel=1e-5,
                                       abs=1e-6)


def test_tables_are_small_whatever_the_episode_length():
    b = FloaterBatch(EnvSettings(episode_duration=300.0), 2)
    per_member = (b.sim.tables.nbytes + b._eta.nbytes) / 2
    assert per_member < 30_000


def test_member_metrics_equal_the_dict_of_arrays():
    b = _batch(4, sea=JONSWAP, n_components=20)
    b.reset_many(range(4), [np.random.default_rng(k) for k in range(4)],
                 [b.options(None)] * 4)
    _run(b, 50, seed=2)
    for i in range(4):
        assert b.member_metrics(i) == member(b.metrics([i]), 0)


def test_reset_many_equals_one_reset_each():
    a, b = _batch(3, sea=JONSWAP, n_components=30), _batch(3, sea=JONSWAP, n_components=30)
    a.reset_many([0, 1, 2], [np.random.default_rng(k) for k in range(3)],
                 [a.options(None)] * 3)
    for k in range(3):
        b.reset(k, np.random.default_rng(k), b.options(None))
    for name in ("tables", "y", "params"):
        np.testing.assert_array_equal(getattr(a.sim, name), getattr(b.sim, name))
    np.testing.assert_array_equal(a._eta, b._eta)
    np.testing.assert_array_equal(a.tracker.sections, b.tracker.sections)

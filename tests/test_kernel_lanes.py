"""The elastic tether's SIMD-lane kernel (dynamics.lanes, kernel._advance_lanes) against the
one-floater RK4 (kernel._advance_one) it restructures, and its sine and cosine against libm."""

import math

import numpy as np
import pytest

from tether_env.dynamics import kernel
from tether_env.dynamics import layout as L
from tether_env.dynamics.lanes import LANE_BLOCK, POLY_LIMIT, lane_sincos
from tether_env.envs.core import FloaterBatch
from tether_env.envs.settings import EnvSettings


def test_sincos_within_two_ulp_of_libm():
    x = np.concatenate([np.linspace(-POLY_LIMIT, POLY_LIMIT, 20001),
                        np.geomspace(1e-12, POLY_LIMIT, 2000)])
    for v in x:
        s, c = lane_sincos(float(v))
        assert abs(s - math.sin(v)) <= 2 * np.spacing(abs(math.sin(v))), v
        assert abs(c - math.cos(v)) <= 2 * np.spacing(abs(math.cos(v))), v


def _batch(floater, n, hydrostatics="pitched", pitch=0.05, ablation="full"):
    """n members mid-episode-start with random actuator commands beyond their limits."""
    b = FloaterBatch(EnvSettings(floater=floater, control="damper_tensioner",
                                 hydrostatics=hydrostatics, ablation=ablation), n)
    b.reset_many(np.arange(n), [np.random.default_rng(i) for i in range(n)],
                 [b.options({"initial_pitch": pitch})] * n)
    rng = np.random.default_rng(7)
    p = b.sim.params
    b.sim.cmd[:, 0] = rng.uniform(-1.5, 1.5, n) * p[:, L.P_STROKE]
    b.sim.cmd[:, 1] = rng.uniform(-0.2, 1.2, n) * p[:, L.P_CMAX]
    return b.sim


def _run_one_by_one(sim, steps, rec, every):
    p, tables, kins, dte, cmd, shared, flags = sim._args()
    work = np.empty((8, sim.y.shape[1]))
    for e in range(sim.n):
        kernel._advance_one(e, sim.y, sim.t, p, tables, kins, dte, cmd, shared, flags,
                            sim.model.dt, steps, rec, every, sim.events, work)


@pytest.mark.parametrize("floater,hydro,ablation", [("spm", "pitched", "full"),
                                                    ("tlspar", "pitched", "full"),
                                                    ("spm", "heave", "full"),
                                                    ("tlspar", "pitched", "nc")])
def test_lanes_follow_the_one_floater_kernel(floater, hydro, ablation):
    n, steps, every = LANE_BLOCK + 5, 300, 10  # a full block and a ragged one
    assert n >= kernel.LANE_MIN
    sim = _batch(floater, n, hydro, ablation=ablation)
    assert kernel._on_lanes(sim._args()[6], sim._args()[5])
    start = sim.y.copy(), sim.t.copy(), sim.events.copy()
    rec = np.full((n, steps // every, 5), np.nan)
    kernel.advance_serial(sim.y, sim.t, *sim._args(), sim.model.dt, steps, rec, every,
                          sim.events)
    lanes = sim.y.copy(), sim.t.copy(), sim.events.copy(), rec.copy()
    sim.y[:], sim.t[:], sim.events[:] = start
    rec[:] = np.nan
    _run_one_by_one(sim, steps, rec, every)
    # the same operations in the same order: the same numbers to the last bit
    assert np.array_equal(lanes[1], sim.t)
    assert np.array_equal(lanes[0], sim.y)
    assert np.array_equal(lanes[2], sim.events)
    assert np.array_equal(lanes[3], rec, equal_nan=True)


def test_lanes_flag_and_freeze_a_capsizing_floater_as_the_one_floater_kernel():
    sim = _batch("spm", 6, pitch=0.0)
    sim.y[2, 2] = 1.19  # beyond MAX_PITCH within a step or two
    sim.y[2, 5] = 3.0
    sim.events[4, L.E_NONFINITE] = 1.0  # flagged before: not stepped
    start = sim.y.copy(), sim.t.copy(), sim.events.copy()
    kernel.advance_serial(sim.y, sim.t, *sim._args(), sim.model.dt, 50, sim._no_rec, 0,
                          sim.events)
    lanes = sim.y.copy(), sim.t.copy(), sim.events.copy()
    sim.y[:], sim.t[:], sim.events[:] = start
    _run_one_by_one(sim, 50, sim._no_rec, 0)
    assert lanes[2][2, L.E_NONFINITE] == 1.0
    assert np.array_equal(lanes[1], sim.t)  # frozen at the same step
    assert np.array_equal(lanes[2][:, L.E_NONFINITE], sim.events[:, L.E_NONFINITE])
    assert np.array_equal(lanes[0], sim.y, equal_nan=True)
    assert np.array_equal(lanes[0][4], start[0][4])


def test_parallel_blocks_equal_the_serial_ones():
    sim = _batch("tlspar", 70)
    start = sim.y.copy(), sim.t.copy(), sim.events.copy()
    kernel.advance(sim.y, sim.t, *sim._args(), sim.model.dt, 40, sim._no_rec, 0, sim.events)
    par = sim.y.copy(), sim.events.copy()
    sim.y[:], sim.t[:], sim.events[:] = start
    kernel.advance_serial(sim.y, sim.t, *sim._args(), sim.model.dt, 40, sim._no_rec, 0,
                          sim.events)
    assert np.array_equal(par[0], sim.y)
    assert np.array_equal(par[1], sim.events)


def test_observe_on_lanes_equals_the_one_floater_rhs():
    sim = _batch("spm", LANE_BLOCK + 3)
    sim.advance(7)
    out = sim.observe()
    p, tables, kins, dte, cmd, shared, flags = sim._args()
    dy, aux, work = np.empty(sim.y.shape[1]), np.empty(2), np.empty(0)
    for e in range(sim.n):
        kernel.rhs(sim.y[e], sim.t[e], tables[e], kins[e], dte, cmd[e, 0], cmd[e, 1], p[e],
                   shared, flags, dy, aux, work)
        assert out[e, 2] == sim.y[e, 1] and out[e, 0] == sim.y[e, 2]
        assert out[e, 4] == aux[0] and out[e, 3] == aux[1]


@pytest.mark.parametrize("tether", ["elastic", "rigid"])
def test_advance_observed_equals_advance_then_observe(tether):
    b = FloaterBatch(EnvSettings(floater="tlspar", tether=tether, control="damper_tensioner"),
                     LANE_BLOCK + 9)
    b.reset_many(np.arange(b.n), [np.random.default_rng(i) for i in range(b.n)],
                 [b.options({"initial_pitch": 0.05})] * b.n)
    sim = b.sim
    sim.cmd[:] = np.random.default_rng(3).uniform(0.0, 1.0, sim.cmd.shape) * \
        sim.params[:, [L.P_STROKE, L.P_CMAX]]
    start = sim.y.copy(), sim.t.copy(), sim.events.copy()
    sim.advance(6)
    expected, y = sim.observe(), sim.y.copy()
    sim.y[:], sim.t[:], sim.events[:] = start
    got = sim.advance_observed(6)
    assert np.array_equal(sim.y, y)
    assert np.array_equal(got, expected)

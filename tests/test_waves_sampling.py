"""Sea-state sampling: reproducibility, ranges, scatter tables, breaking handling."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from tether_env.errors import WaveError
from tether_env.waves import dispersion
from tether_env.waves.sampling import (
    Choice,
    LogUniform,
    ScatterTable,
    SeaStateConfig,
    Uniform,
    sample,
)

W1 = 4.76  # rad/s, a pitch natural frequency
DEPTH = 0.42


def miche(omega, h):
    """Miche height written out: 0.142 (2 pi / k) tanh(k h)."""
    k = float(dispersion.wavenumber(omega, h))
    return 0.142 * 2 * math.pi / k * math.tanh(k * h)


def draws(cfg, seed, n=200):
    rng = np.random.default_rng(seed)
    return [cfg.sample(rng) for _ in range(n)]


MIXED = SeaStateConfig(kind=Choice(("irregular", "regular"), (0.6, 0.4)),
                       spectrum=Choice(("jonswap", "pm", "bretschneider")),
                       hs=(0.01, 0.06), tp=(0.9, 1.5), gamma=Uniform(1.0, 7.0),
                       omega_ratio=(1.8, 2.2), amplitude=LogUniform(0.002, 0.03),
                       pitch_frequency=W1, depth=DEPTH)


def test_reproducible_from_seed_and_seed_dependent():
    assert draws(MIXED, 5) == draws(MIXED, 5)
    assert draws(MIXED, 5) != draws(MIXED, 6)
    assert sample(MIXED, np.random.default_rng(5)) == draws(MIXED, 5, 1)[0]
    assert pickle.loads(pickle.dumps(MIXED)) == MIXED


def test_draws_respect_ranges_and_physics():
    states = draws(MIXED, 1, 400)
    kinds = [s.kind for s in states]
    assert 0.5 < kinds.count("irregular") / len(kinds) < 0.7
    for s in states:
        assert s.depth == DEPTH and not s.clipped
        if s.kind == "regular":
            assert 1.8 * W1 <= s.omega <= 2.2 * W1
            assert 0.002 <= s.amplitude <= 0.03
            assert s.breaking_ratio == pytest.approx(2 * s.amplitude / miche(s.omega, DEPTH))
        else:
            assert 0.01 <= s.hs <= 0.06 and 0.9 <= s.tp <= 1.5
            assert (s.gamma is not None) == (s.spectrum == "jonswap")
            assert s.breaking_ratio == pytest.approx(
                2 * s.hs / miche(2 * math.pi / s.tp, DEPTH), rel=1e-12)
        assert s.breaking_ratio <= 1.0
    assert {s.spectrum for s in states} == {"jonswap", "pm", "bretschneider", "regular"}


def test_sea_state_synthesises_at_its_depth():
    state = draws(MIXED, 3, 1)[0]
    comps = state.components(np.random.default_rng(0), 50)
    assert comps.depth == DEPTH
    assert comps.hs == pytest.approx(state.hs, rel=1e-12)


def test_scatter_table_bins_and_probabilities():
    table = ScatterTable(hs_edges=(0.01, 0.02, 0.04), tp_edges=(0.8, 1.0, 1.4),
                         probability=((0.1, 0.2), (0.0, 0.7)))
    cfg = SeaStateConfig(scatter=table, depth=DEPTH)
    states = draws(cfg, 2, 2000)
    counts = np.zeros((2, 2))
    for s in states:
        i = int(np.searchsorted(table.hs_edges, s.hs) - 1)
        j = int(np.searchsorted(table.tp_edges, s.tp) - 1)
        counts[i, j] += 1
    p = counts / counts.sum()
    np.testing.assert_allclose(p, [[0.1, 0.2], [0.0, 0.7]], atol=0.03)
    assert counts[1, 0] == 0
    # uniform within a bin: the mean of Hs in the (1, 1) bin is its centre
    hs_11 = [s.hs for s in states if s.hs >= 0.02]
    assert np.mean(hs_11) == pytest.approx(0.03, abs=0.001)


def test_breaking_states_are_resampled_or_clipped():
    # Tp 0.5-0.7 s in 0.42 m: the Hs limit is about 0.027-0.05 m; Hs up to 0.1 m breaks often
    base = dict(hs=(0.01, 0.1), tp=(0.5, 0.7), depth=DEPTH)
    resampled = draws(SeaStateConfig(**base), 4, 300)
    assert all(s.breaking_ratio <= 1 and not s.clipped for s in resampled)
    assert max(s.hs for s in resampled) < 0.06
    clipped = draws(SeaStateConfig(on_breaking="clip", **base), 4, 300)
    assert any(s.clipped for s in clipped)
    for s in clipped:
        limit = miche(2 * math.pi / s.tp, DEPTH) / 2
        assert s.hs <= limit * (1 + 1e-12)
        if s.clipped:
            assert s.hs == pytest.approx(limit, rel=1e-9)


def test_all_breaking_ranges_raise():
    cfg = SeaStateConfig(hs=(0.5, 0.6), tp=(0.5, 0.6), depth=DEPTH, max_tries=20)
    with pytest.raises(WaveError, match="breaking limit"):
        cfg.sample(np.random.default_rng(0))


@pytest.mark.parametrize("kwargs", [
    dict(kind="regular"),  # no pitch frequency
    dict(kind="chaotic"),
    dict(spectrum="table"),
    dict(hs=(0.05, 0.01)),
    dict(tp=(-1.0, 1.0)),
    dict(gamma=0.5),
    dict(on_breaking="ignore"),
    dict(hs="big"),
    dict(depth=-1.0),
])
def test_invalid_configs(kwargs):
    with pytest.raises(WaveError):
        SeaStateConfig(**kwargs)


def test_sampling_needs_a_generator():
    with pytest.raises(WaveError, match="Generator"):
        SeaStateConfig().sample(42)

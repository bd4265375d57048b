"""The benchmark score and tongue rule (agents.score) against their stated definitions, and
the seed pitch the suites draw per seed."""

import math

import pytest

from agents import score as S
from agents.suites import load_suite


def test_energy_reference_is_the_damper_power_at_the_threshold_amplitude():
    # c_max 0.01 N m s/rad, w1 5 rad/s: rate amplitude 0.1 rad/s, mean power 0.01 * 0.1^2 / 2
    assert S.energy_reference(0.01, 5.0, 100.0) == pytest.approx(0.01 * 0.01 / 2 * 100)
    with pytest.raises(ValueError, match="positive"):
        S.energy_reference(0.0, 5.0, 100.0)


def test_score_and_reduction_in_and_out_of_the_tongue():
    assert S.score(0.05, 0.05, 0.0, 1.0) == 1.0  # passive in a tongue cell
    assert S.score(0.005, 0.05, 2.0, 1.0) == pytest.approx(0.1 + 2 * S.ENERGY_WEIGHT)
    assert S.subharmonic_reduction(0.005, 0.05, 2.0) == pytest.approx(0.9)
    # outside the tongue: no reduction, the sub-harmonic measured against the threshold
    assert S.subharmonic_reduction(0.001, 0.01, 2.0) is None
    assert S.score(0.01, 0.001, 0.0, 1.0) == pytest.approx(0.01 / S.TONGUE_THRESHOLD)


def test_a_wave_near_w1_is_not_a_tongue_cell():
    # the harmonic response of a wave at w1 falls in the sub-harmonic band of +-25 % of w1
    assert S.in_tongue(0.05, 2.0) and S.in_tongue(0.05, None)
    assert not S.in_tongue(0.05, 1.0) and not S.in_tongue(0.05, 1.3)
    assert not S.in_tongue(0.05, 2.7)
    assert S.subharmonic_reduction(0.0, 0.05, 1.0) is None


def test_seeds_draw_distinct_seed_pitches_of_the_stated_size():
    case = next(c for c in load_suite("quick").cases if c.group == "regular_grid")
    pitches = [case.options(seed)["initial_pitch"] for seed in range(40)]
    assert len(set(pitches)) == 40
    assert all(0.5 <= abs(p) / case.initial_pitch <= 1.5 for p in pitches)
    assert {math.copysign(1, p) for p in pitches} == {-1.0, 1.0}
    assert case.options(3) == case.options(3)

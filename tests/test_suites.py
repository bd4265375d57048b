"""Suite loading: built-ins, Floquet-placed grids, validation of bad input."""

import math

import pytest

from agents.baselines import plant
from agents.suites import MAX_BREAKING, critical_amplitude, load_suite, parse_suite
from tether_env.config.floater import load_floater
from tether_env.errors import ConfigError
from tether_env.waves.limits import amplitude_limit


def _suite(**changes):
    data = {"name": "t", "seeds": [0], "episode_duration": 5.0, "cases": [
        {"name": "c", "floater": "tlspar", "group": "paper_table",
         "sea": {"kind": "regular", "omega": 6.2, "amplitude": 0.025}}]}
    data.update(changes)
    return data


def test_builtins_load_and_quick_is_elastic():
    quick, full = load_suite("quick"), load_suite("full")
    assert quick.cases and {c.tether for c in quick.cases} == {"elastic"}
    assert "lumped" in {c.tether for c in full.cases}
    assert "lumped" not in {c.tether for c in load_suite("paper").cases}
    for suite in (quick, full):
        assert len({c.name for c in suite.cases}) == len(suite.cases)


def test_grid_cells_are_ratios_of_w1_and_a_c_below_the_breaking_cap():
    suite = load_suite("paper")
    for case in suite.cases:
        if case.group != "regular_grid":
            continue
        w1, a_c = plant(case.floater).w1, critical_amplitude(case.floater)
        assert case.sea["omega"] == pytest.approx(case.omega_ratio * w1, rel=1e-12)
        assert case.critical_amplitude == a_c
        limit = amplitude_limit(case.sea["omega"], load_floater(case.floater).water_depth)
        # the grid row's amplitude, or the breaking cap where that is lower
        assert case.sea["amplitude"] == pytest.approx(
            min(case.amplitude_ratio * a_c, MAX_BREAKING * limit), rel=1e-12)


def test_critical_amplitude_is_the_floquet_stability_boundary():
    """Just below a_c the Floquet system is stable at every scanned frequency, just above
    it unstable somewhere near 2 w1 (the tongue's tip)."""
    import numpy as np

    from tether_env.analysis.linear import linear_model
    from tether_env.analysis.stability import floquet_points, floquet_system

    a_c = critical_amplitude("tlspar")
    system = floquet_system(linear_model(load_floater("tlspar")))
    omegas = np.linspace(1.9, 2.1, 81) * plant("tlspar").w1
    below = floquet_points(system, omegas, np.full(omegas.size, 0.97 * a_c))
    above = floquet_points(system, omegas, np.full(omegas.size, 1.05 * a_c))
    assert not any(p.unstable for p in below)
    assert any(p.unstable for p in above)


def test_installed_omega_ratio_is_relative_to_the_installations_w1():
    from tether_env.dynamics.modes import coupled_modes
    from tether_env.hydro import database

    data = _suite(cases=[{"name": "p", "floater": "tlspar", "group": "pretension",
                          "pretension_fraction": 0.85,
                          "sea": {"kind": "regular", "installed_omega_ratio": 2.0,
                                  "amplitude": 0.03}}])
    (case,) = parse_suite(data).cases
    cfg = load_floater("tlspar")
    pitch, _ = coupled_modes(cfg.with_pretension(0.85 * cfg.tether.pretension),
                             database.load_for(cfg))
    assert case.sea["omega"] == pytest.approx(2.0 * pitch.omega, rel=1e-12)
    assert case.options(0)["pretension_fraction"] == 0.85
    assert pitch.omega < plant("tlspar").w1  # a slacker installation pitches slower


def test_jonswap_peak_ratio_resolves_to_tp():
    data = _suite(cases=[{"name": "j", "floater": "spm", "group": "jonswap",
                          "sea": {"kind": "jonswap", "hs": 0.02, "peak_ratio": 2.0,
                                  "gamma": 7.0}}])
    (case,) = parse_suite(data).cases
    assert case.sea["tp"] == pytest.approx(2 * math.pi / (2 * plant("spm").w1))


@pytest.mark.parametrize("change, word", [
    ({"colour": 1}, "colour"),
    ({"seeds": [0, 0]}, "seeds"),
    ({"episode_duration": -1}, "episode_duration"),
    ({"cases": [{"name": "c", "floater": "tlspar", "group": "nope",
                 "sea": {"kind": "regular", "omega": 6.2, "amplitude": 0.02}}]}, "group"),
    ({"cases": [{"name": "c", "floater": "buoy", "group": "jonswap",
                 "sea": {"kind": "regular", "omega": 6.2, "amplitude": 0.02}}]}, "floater"),
    ({"cases": [{"name": "c", "floater": "tlspar", "group": "jonswap", "extra": 1,
                 "sea": {"kind": "regular", "omega": 6.2, "amplitude": 0.02}}]}, "extra"),
    ({"cases": [{"name": "c", "floater": "tlspar", "group": "paper_table",
                 "sea": {"kind": "regular", "omega": 6.2, "amplitude": 5.0}}]}, "breaking"),
    ({"cases": [{"name": "c", "floater": "spm", "group": "paper_table",
                 "sea": {"kind": "regular", "omega": 200.0, "amplitude": 0.01}}]}, "hydro"),
    ({"cases": [{"grid": {"name": "g", "floater": "spm", "omega_ratios": [],
                          "amplitude_ratios": [1]}}]}, "omega_ratios"),
    ({"sweeps": [{"policy": "SPMDamper-v1/constant", "param": "fraction"}]}, "values"),
])
def test_bad_suites_name_what_is_wrong(change, word):
    with pytest.raises(ValueError, match=word):
        parse_suite(_suite(**change))


def test_duplicate_case_names_are_an_error():
    case = _suite()["cases"][0]
    with pytest.raises(ConfigError, match="duplicate"):
        parse_suite(_suite(cases=[case, dict(case)]))

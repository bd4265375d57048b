"""Closed-form linear modes (physics.md section 3) and the `info` command."""

import numpy as np
import pytest

from tests.conftest import cli_json
from tether_env.config.floater import load_floater
from tether_env.dynamics.modes import closed_form_frequencies, closed_form_modes, coupled_modes
from tether_env.hydro.database import load_for


def _determinant(cfg, m_x, j, w):
    """det of the (theta1, theta2) equations of physics.md sec. 3 at frequency w."""
    t0, l1, l2 = cfg.tether.pretension, cfg.tether.length, cfg.cog_height
    k = t0 * l2 + cfg.buoyancy * cfg.gm0
    mat = np.array([[t0 - w**2 * m_x * l1, -w**2 * m_x * l2], [-t0 * l2, k - w**2 * j]])
    return np.linalg.det(mat)


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_closed_form_roots_solve_the_two_equations(name):
    cfg = load_floater(name)
    m_x, j = cfg.mass * 2.0, cfg.pitch_inertia * 1.2
    scale = abs(_determinant(cfg, m_x, j, 0.0))
    for w in closed_form_frequencies(cfg, m_x, j):
        assert abs(_determinant(cfg, m_x, j, w)) < 1e-9 * scale


def test_spm_without_added_mass_gives_the_test_frequency():
    """physics.md: the dry inertia with no added mass gives exactly the test's 5.14 rad/s."""
    cfg = load_floater("spm")
    w1, _ = closed_form_frequencies(cfg, cfg.mass, cfg.pitch_inertia)
    assert w1 == pytest.approx(5.14, abs=0.01)


def test_spm_with_capytaine_added_mass():
    """physics.md: with Capytaine's added mass the formula gives about 4.76 and 1.46 rad/s."""
    cfg = load_floater("spm")
    pitch, surge = closed_form_modes(cfg, load_for(cfg))
    assert pitch.omega == pytest.approx(4.76, rel=0.01)
    assert surge.omega == pytest.approx(1.46, rel=0.02)
    assert pitch.motion_ratio < 0 < surge.motion_ratio
    # first estimate lambda ~ -L2/L1
    assert pitch.motion_ratio == pytest.approx(-cfg.cog_height / cfg.tether.length, rel=0.25)
    # added mass is taken at the mode's own frequency
    db = load_for(cfg)
    assert pitch.pitch_added_inertia == pytest.approx(db.interp_added_mass(pitch.omega)[2, 2])


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_coupled_added_mass_moves_modes_by_a_few_percent(name):
    cfg = load_floater(name)
    db = load_for(cfg)
    closed, coupled = closed_form_modes(cfg, db), coupled_modes(cfg, db)
    for a, b in zip(closed, coupled, strict=True):
        assert abs(b.omega / a.omega - 1) < 0.05


def test_info_spm_json_meets_the_issue():
    info = cli_json("info", "spm")
    assert abs(info["natural_frequencies"]["pitch"] / 4.57 - 1) < 0.08
    assert info["motion_ratio"]["pitch"] < 0
    assert abs(info["buoyancy"] - info["mass"] * 9.81 - info["pretension"]) < 0.02 * info[
        "pretension"]
    for key in ("mass", "displacement", "buoyancy", "pretension", "gm0", "water_depth"):
        assert key in info and key in info["units"]
    assert set(info["natural_frequencies"]) == {"pitch", "surge"}


def test_info_tlspar_json():
    info = cli_json("info", "tlspar")
    assert info["motion_ratio"]["pitch"] < 0 < info["motion_ratio"]["surge"]
    assert abs(info["buoyancy"] - info["mass"] * 9.81 - info["pretension"]) < 0.02 * info[
        "pretension"]
    assert 0 < info["natural_frequencies"]["surge"] < info["natural_frequencies"]["pitch"]


def test_info_with_pretension_lowers_pitch_frequency():
    nominal = cli_json("info", "spm")
    slack = cli_json("info", "spm", "--pretension", "1.0")
    assert slack["pretension"] == 1.0
    assert slack["natural_frequencies"]["pitch"] < nominal["natural_frequencies"]["pitch"]
    assert slack["draft"] < nominal["draft"]

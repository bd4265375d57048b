"""Floater configs: the built-ins load; bad files are rejected naming field and file."""

import math

import pytest

from tests.conftest import run_cli
from tether_env.config.floater import load_floater
from tether_env.constants import GRAVITY, RHO_WATER
from tether_env.errors import ConfigError


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_builtin_balance(name):
    cfg = load_floater(name)
    surplus = cfg.buoyancy - cfg.weight
    assert abs(surplus - cfg.tether.pretension) <= 0.02 * cfg.tether.pretension
    assert cfg.water_depth == pytest.approx(cfg.tether.length + cfg.draft, abs=1e-3)


def test_spm_particulars_match_the_paper():
    cfg = load_floater("spm")
    # physics.md 6.1: rho g pi 0.05^2 0.15 = 11.56 N
    assert cfg.buoyancy == pytest.approx(RHO_WATER * GRAVITY * math.pi * 0.05**2 * 0.15)
    assert cfg.buoyancy == pytest.approx(11.56, abs=0.01)
    assert (cfg.mass, cfg.pitch_inertia, cfg.cog_height) == (1.035, 0.00786, 0.073)
    assert (cfg.tether.length, cfg.tether.pretension, cfg.water_depth) == (0.27, 1.4, 0.42)


def test_tlspar_particulars():
    cfg = load_floater("tlspar")
    assert cfg.draft == 1.09 and cfg.height == pytest.approx(1.19, abs=1e-6)
    assert {s.diameter for s in cfg.sections} == {0.07, 0.25}
    assert cfg.tether.pretension == 14.71 and cfg.water_depth == 2.79


@pytest.mark.parametrize("changes, words", [
    ({"mass": -1.0}, ["'mass'", "positive"]),
    ({"tether__length": 0.0}, ["'tether.length'"]),
    ({"colour": "red"}, ["colour"]),
    ({"tether__stiffness": 5.0}, ["stiffness"]),
    ({"mass": "heavy"}, ["mass"]),
    ({"mass": 1.2}, ["buoyancy", "cannot carry"]),
    ({"tether__pretension": 1.6}, ["pretension", "2 %"]),
    ({"cog_height": 0.2}, ["GM0", "stability bound"]),
    ({"water_depth": 0.5}, ["water_depth"]),
])
def test_bad_config_names_field_and_file(floater_yaml, changes, words):
    path = floater_yaml(**changes)
    with pytest.raises(ConfigError) as exc:
        load_floater(path)
    message = str(exc.value)
    assert str(path) in message
    for word in words:
        assert word in message, message


def test_top_heavy_floater_allowed_if_tether_pulls(floater_yaml):
    """GM0 may be negative above the bound -T0 L2 / F_B0 (physics.md section 3)."""
    cfg = load_floater("spm")
    # raise the CoG a little: GM0 < 0 but still above the bound
    path = floater_yaml(cog_height=0.0815)
    top_heavy = load_floater(path)
    assert top_heavy.gm0 < 0 < top_heavy.gm0 + cfg.tether.pretension * 0.0815 / cfg.buoyancy


def test_with_pretension_moves_draft_consistently():
    cfg = load_floater("spm")
    lower = cfg.with_pretension(1.0)
    delta = (1.0 - 1.4) / (RHO_WATER * GRAVITY * cfg.waterplane_area)
    assert lower.draft == pytest.approx(cfg.draft + delta)
    assert lower.tether.length == pytest.approx(cfg.tether.length - delta)
    assert lower.buoyancy - lower.weight == pytest.approx(1.0 + (cfg.buoyancy - cfg.weight - 1.4))
    # physics.md: 5 mm of draft is about 30 % of the SPM pretension
    five_mm = RHO_WATER * GRAVITY * cfg.waterplane_area * 0.005
    assert five_mm / 1.4 == pytest.approx(0.28, abs=0.03)


@pytest.mark.parametrize("args, word", [
    (("info", "no-such-floater"), "no-such-floater"),
    (("info", "spm", "--pretension", "-1"), "pretension"),
])
def test_cli_bad_input_exits_2_with_one_line(args, word):
    proc = run_cli(*args, check=False)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in proc.stderr


def test_cli_negative_mass_yaml_exits_2(floater_yaml):
    path = floater_yaml(mass=-1.035)
    proc = run_cli("info", str(path), check=False)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "'mass'" in lines[0] and str(path) in lines[0]

"""A steady current on the lumped-mass line (`tether-env regular --tether lumped --current`):
the line's normal drag shifts the tether as the taut-string statics predict (issue 15
item 2).

Small-angle statics of a taut line of tension T0 and length L under a uniform horizontal
load f per unit length (f = 1/2 rho C_D d U|U|, the current uniform over the depth), its
top at the keel pin displaced by x_top: x(z) = x_top z / L + f z (L - z) / (2 T0). The line
pulls the pin back by T0 x'(L) = T0 x_top / L - f L / 2, so the floater's balance against a
hull load F_h gives x_top / L = (F_h + f L / 2) / T0 (the chord's angle), while the line
leaves the pin at F_h / T0, the angle the pitch balance sees. A lumped line carries f as
point loads at its free nodes, f l0 each at heights z_i: the pin then takes
sum_i f l0 z_i / L.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from tests.statics import pendulum_offsets
from tether_env.config.floater import load_floater
from tether_env.experiments.regular import RegularCase, run_regular

CALM = RegularCase(6.0, 0.001)  # a 1 mm swell off the tongue: the means are the statics


def _line_only(segments: int):
    """The SPM buoy with no hull drag (the current loads the line alone) and a nil keel damper
    (whose fast mode would set the lumped line's step), its line in `segments`."""
    cfg = load_floater("spm")
    return dataclasses.replace(
        cfg, damping=dataclasses.replace(cfg.damping, hull_drag_coefficient=0.0),
        tether=dataclasses.replace(cfg.tether, segments=segments),
        actuators=dataclasses.replace(cfg.actuators, damper_max=1e-9))


def _line_load(cfg, speed):
    """f (N/m), the line's normal drag per unit length in a current `speed` (m/s)."""
    tc = cfg.tether
    return 0.5 * cfg.rho * tc.drag_coefficient * tc.diameter * speed * abs(speed)


def _run(cfg, speed, duration=30.0):
    (res,) = run_regular(cfg, [CALM], duration=duration, ramp=5.0, tether="lumped",
                         current=speed)
    return res.channels


def test_the_line_drag_shifts_the_chord_by_half_its_integral():
    """20 segments: the chord angle and surge are (f L / 2) / T0 and L times that, the
    continuous line's statics, within 10 % (the free nodes carry (n - 1) / n of f L); the
    pitch stays level, as the line leaves the pin vertically."""
    cfg, speed = _line_only(20), 0.2
    ch = _run(cfg, speed)
    angle = _line_load(cfg, speed) * cfg.tether.length / 2 / cfg.tether.pretension
    assert ch["tether_angle"]["mean"] == pytest.approx(angle, rel=0.10)
    assert ch["surge"]["mean"] == pytest.approx(cfg.tether.length * angle, rel=0.10)
    assert abs(ch["pitch"]["mean"]) < 0.01 * angle


@pytest.mark.parametrize("speed", [0.2, -0.15])
def test_the_shipped_line_takes_its_nodes_share(speed):
    """The shipped 10 segments: the chord angle is the nodes' point loads' moment, sum_i
    f l0 z_i / (L T0) with z_i = i L / n, within 3 %; with no current it stays vertical."""
    cfg = _line_only(10)
    n, length = cfg.tether.segments, cfg.tether.length
    z = np.arange(1, n) * length / n
    angle = np.sum(_line_load(cfg, speed) * (length / n) * z) / length / cfg.tether.pretension
    ch = _run(cfg, speed)
    assert ch["tether_angle"]["mean"] == pytest.approx(angle, rel=0.03)
    assert ch["surge"]["mean"] == pytest.approx(length * angle, rel=0.03)
    still = _run(cfg, 0.0, duration=10.0)
    assert abs(still["tether_angle"]["mean"]) < 0.01 * abs(angle)


def test_the_cli_runs_the_lumped_line_in_a_current():
    """`tether-env regular spm --tether lumped --current 0.1`: hull drag (one cylinder, D,
    draft d, F_h = 1/2 rho C_D D d U^2 at mid-draft) and line drag together; the pitch from
    the pendulum balance with the tether leaving the pin at F_h / T0, the chord angle
    (F_h + f L / 2) / T0, the surge L chord + L2 pitch, each within 10 %."""
    speed = 0.1
    cmd = [sys.executable, "-m", "tether_env.cli.main", "regular", "spm", "--omega", "6",
           "--amplitude", "0.001", "--duration", "30", "--ramp", "5", "--tether", "lumped",
           "--current", str(speed), "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    ch = json.loads(out.stdout)["channels"]
    cfg = load_floater("spm")
    (section,) = cfg.sections
    force = 0.5 * cfg.rho * cfg.damping.hull_drag_coefficient * section.diameter \
        * cfg.draft * speed ** 2
    _, pitch, _ = pendulum_offsets(cfg, force, force * (cfg.draft / 2 - cfg.cog_height))
    t0, length = cfg.tether.pretension, cfg.tether.length
    chord = (force + _line_load(cfg, speed) * length / 2) / t0
    assert ch["tether_angle"]["mean"] == pytest.approx(chord, rel=0.10)
    assert ch["pitch"]["mean"] == pytest.approx(pitch, rel=0.10)
    assert ch["surge"]["mean"] == pytest.approx(length * chord + cfg.cog_height * pitch,
                                                rel=0.10)


def test_the_env_line_sees_the_current_as_the_regular_run(tmp_path):
    """An env of the line-only buoy (a floater YAML as `_line_only(10)`) with the lumped
    tether and a current, passive at the nominal pretension in the regular run's swell: the
    same mean surge and tether angle as `run_regular` (within 2 %), and so as the nodes'
    point loads (within 3 %)."""
    import gymnasium as gym

    from tether_env.config.floater import BUILTIN_DIR

    text = (BUILTIN_DIR / "spm.yaml").read_text()
    for old, new in (("hull_drag_coefficient: 1.0", "hull_drag_coefficient: 0.0"),
                     ("damper_max: 0.01", "damper_max: 1.0e-9")):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "spm_line.yaml"
    path.write_text(text)
    speed = 0.2
    options = {"sea": {"kind": "regular", "omega": CALM.omega, "amplitude": CALM.amplitude},
               "pretension_fraction": 1.0, "initial_pitch": 0.0}
    env = gym.make("tether_env:SPMDamper-v1", floater=str(path), tether="lumped",
                   current=speed, episode_duration=30.0, ramp=5.0)
    env.reset(seed=0, options=options)
    batch = env.unwrapped._batch
    rows = []
    for _ in range(599):
        env.step(np.zeros(1, np.float32))
        rows.append(batch._raw[0, [2, 6]].copy())  # the step's surge and tether angle
    surge, angle = np.array(rows[-300:]).mean(axis=0)
    cfg = _line_only(10)
    ch = _run(cfg, speed)
    assert surge == pytest.approx(ch["surge"]["mean"], rel=0.02)
    assert angle == pytest.approx(ch["tether_angle"]["mean"], rel=0.02)
    n, length = cfg.tether.segments, cfg.tether.length
    nodes = _line_load(cfg, speed) * (length / n) * np.arange(1, n) * length / n
    assert angle == pytest.approx(nodes.sum() / length / cfg.tether.pretension, rel=0.03)

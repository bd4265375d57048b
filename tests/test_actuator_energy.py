"""Actuator energies accumulated by the kernel, against closed forms and against the
integral of the recorded motion."""

import numpy as np
import pytest

from tether_env.config.floater import load_floater
from tether_env.dynamics import layout as L
from tether_env.dynamics.model import build_model
from tether_env.dynamics.simulator import BatchSimulator


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_ram_work_of_a_slow_pull_in_is_the_quasi_static_integral(name):
    """Pulling the line in slowly by ds against T0 + k ds, k the line and heave restoring in
    series: work = T0 ds + k ds^2 / 2 (quasi-static: almost nothing is dissipated)."""
    cfg = load_floater(name)
    model = build_model(cfg, tether="elastic")
    sim = BatchSimulator(model, 1)
    ds = 0.5 * cfg.actuators.tensioner_stroke
    steps = 400  # the command walks to -ds over 20 s, far slower than the heave mode
    for j in range(1, steps + 1):
        sim.command(stroke=-ds * j / steps)
        sim.advance(int(round(0.05 / model.dt)))
    sim.advance(int(5.0 / model.dt))
    k_line = cfg.tether.axial_stiffness / cfg.tether.length
    k_heave = cfg.rho * cfg.g * cfg.waterplane_area
    k = 1.0 / (1.0 / k_line + 1.0 / k_heave)
    expected = cfg.tether.pretension * ds + 0.5 * k * ds**2
    ev = sim.events_of(0)
    assert ev.ram_work == pytest.approx(expected, rel=0.03)
    assert ev.damper_energy == 0.0


@pytest.mark.parametrize("tether", ["rigid", "elastic"])
def test_damper_energy_is_the_integral_of_c_times_relative_rate_squared(tether):
    """A pitch decay with the damper at c_max: the kernel's energy equals
    c_max * integral (d(theta2 - theta1)/dt)^2 dt from the recorded pitch and tether angle.
    (The lumped line's damper turns against its top segment, not the anchor-keel chord
    that the recorded tether angle measures, so it has no such check.)"""
    cfg = load_floater("spm")
    model = build_model(cfg, tether=tether)
    sim = BatchSimulator(model, 1)
    sim.reset([0], state=model.mode_state(0.05))
    c = cfg.actuators.damper_max
    sim.command(damper=c)
    sim.y[0, L.Y_DAMPER] = c  # valve already open
    every = max(1, int(round(0.002 / model.dt)))
    n = int(10.0 / model.dt) // every * every
    rec = sim.advance(n, record_every=every)[0]
    dt = every * model.dt
    rel = np.gradient(rec[:, L.C_PITCH] - rec[:, L.C_ANGLE], dt)
    expected = c * np.trapezoid(rel**2, dx=dt)
    assert expected > 1e-4  # the decay does move the damper
    assert sim.events_of(0).damper_energy == pytest.approx(expected, rel=0.02)
    assert sim.events_of(0).ram_work == 0.0

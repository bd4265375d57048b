"""Morison drag on the hull strips: relative velocity, quadratic law, equivalent damping."""

import dataclasses

import numpy as np
import pytest

from tether_env.config.floater import load_floater
from tether_env.dynamics.damping import morison_equivalent_ratio
from tether_env.dynamics.kernel import hull_drag
from tether_env.dynamics.model import build_model, hull_strips
from tether_env.experiments.decay import run_decay


def _morison(cfg, cd=1.0):
    return dataclasses.replace(cfg, damping=dataclasses.replace(
        cfg.damping, model="morison", hull_drag_coefficient=cd))


def test_strips_cover_the_wetted_hull():
    cfg = load_floater("tlspar")
    z, k = hull_strips(cfg)
    h = cfg.draft / len(z)
    assert z[0] == pytest.approx(h / 2) and z[-1] == pytest.approx(cfg.draft - h / 2)
    dia = np.where(z < 0.9747, 0.07, 0.25)
    np.testing.assert_allclose(k, 0.5 * cfg.rho * cfg.damping.hull_drag_coefficient * dia * h)


def test_drag_uses_relative_velocity_and_is_quadratic():
    cfg = load_floater("spm")
    z, k = hull_strips(cfg)
    l2 = cfg.cog_height
    still = np.zeros((4, 2 * len(z)))
    moving = np.zeros((4, 2 * len(z)))
    moving[:, 0::2] = 0.1  # water moving with the floater: no drag
    assert hull_drag(0, 0, 0, 0.1, 0, 0, 1.0, moving, 0.005, z, k, l2) == (0.0, 0.0, 0.0)
    fx1, _, _ = hull_drag(0, 0, 0, 0.1, 0, 0, 1.0, still, 0.005, z, k, l2)
    fx2, _, _ = hull_drag(0, 0, 0, 0.2, 0, 0, 1.0, still, 0.005, z, k, l2)
    assert fx1 == pytest.approx(-k.sum() * 0.1**2) and fx2 == pytest.approx(4 * fx1)
    # pure pitch rotation about the CoG: strips above and below push in opposite senses
    _, _, m = hull_drag(0, 0, 0, 0, 0, 0.5, 1.0, still, 0.005, z, k, l2)
    arms = z - l2
    assert m == pytest.approx(-np.sum(k * arms * np.abs(arms * 0.5) * arms * 0.5))


def test_decay_damping_grows_with_amplitude_as_linearised():
    """Quadratic drag: the pitch-mode damping ratio grows with amplitude, and the log
    decrement matches the energy-equivalent linearisation at the cycles' mean peak.
    A large C_D lifts the drag above the estimator's noise floor (about 0.1 %)."""
    cfg = _morison(load_floater("spm"), cd=30.0)
    model = build_model(cfg)
    small, large = (run_decay(cfg, pitch=a, model=model) for a in (0.04, 0.08))
    assert large.decay.damping_ratio > 1.2 * small.decay.damping_ratio
    for res in (small, large):
        th = res.series[:, 0]
        i = np.arange(1, len(th) - 1)
        peaks = th[i[(th[i] > th[i - 1]) & (th[i] >= th[i + 1]) & (th[i] > 0)]][:6]
        expected = morison_equivalent_ratio(model, float(np.mean(peaks)))
        print(res.initial_pitch, res.decay.damping_ratio, expected)
        assert res.decay.damping_ratio == pytest.approx(expected, rel=0.35)

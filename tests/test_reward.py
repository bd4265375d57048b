"""The env's reward forms (settings.REWARDS) from their definitions (floater_env "Rewards").

- on a constructed trajectory (shell.finish_step fed a pitch and an energy history): the
  "subharmonic" pitch term of a sinusoid at w1 averages -(A / pitch_scale)^2 / 2 (the
  band-pass passes its centre with unit gain), of one at 2 w1 almost nothing; its effort
  term of a constant power P is -action_cost P dt / E_u exactly; the "pitch" form is
  -(pitch / pitch_scale)^2 - action_cost |u|^2;
- in the env: the effort terms of an episode sum to -action_cost actuator_energy / E_u
  (the episode metric), and the scalar env gives the vector env's rewards.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tether_env.dynamics import layout as L
from tether_env.envs import shell
from tether_env.envs.floater_env import TetheredFloaterEnv, TetheredFloaterVectorEnv
from tether_env.envs.metrics import EpisodeTracker
from tether_env.envs.settings import EnvSettings

W1, DT, PS, COST = 3.0, 0.05, 0.1, 0.2  # rad/s, s, rad, action_cost
E_UNIT = 7.0  # J


def _run(kind: int, pitch: np.ndarray, energy: np.ndarray, effort: np.ndarray):
    """finish_step over the histories (steps, n) of pitch (rad), actuator energy (J, the
    damper's, cumulative) and effort (one actuator); returns the terms (steps, 3, n)."""
    steps, n = pitch.shape
    tracker = EpisodeTracker(n, W1, DT, steps)
    tracker.start_many(np.arange(n), [2 * W1] * n)
    y, ev = np.zeros((n, 8)), np.zeros((n, L.N_EVENTS))
    count, termination = np.zeros(n, np.int64), np.zeros(n, np.int64)
    rewards, terms = np.empty(n), np.empty((3, n))
    ends = np.empty(n, bool), np.empty(n, bool)
    out = np.empty((steps, 3, n))
    t = tracker
    for k in range(steps):
        y[:, L.Y_TH] = pitch[k]
        ev[:, L.E_DAMPER_ENERGY] = energy[k]
        shell.finish_step(y, ev, effort[k][:, None], np.zeros(n, bool), count, steps + 1,
                          termination, 0.5, PS, COST, 1.0, 1e9, np.full(n, steps + 2), kind,
                          E_UNIT,
                          t.energy_seen, rewards, terms, *ends, t.sections, t.state,
                          t.squares, t.sums, t.counts, t.sum_sq, t.max_abs, t.clipped,
                          t.returns)
        np.testing.assert_array_equal(rewards, terms.sum(axis=0))
        out[k] = terms
    return out


def test_subharmonic_reward_on_a_constructed_trajectory():
    steps, amp, power = 1200, 0.03, 0.4  # control steps, rad, W
    time = DT * np.arange(1, steps + 1)
    pitch = np.stack([amp * np.sin(W1 * time), amp * np.sin(2 * W1 * time)], axis=1)
    energy = np.stack([power * time, 2 * power * time], axis=1)
    terms = _run(shell.SUBHARMONIC_REWARD, pitch, energy, np.ones((steps, 2)))
    period = int(round(2 * math.pi / W1 / DT * 20))  # ~20 periods at w1, after the transient
    tail = terms[-period:]
    assert tail[:, 0, 0].mean() == pytest.approx(-0.5 * (amp / PS) ** 2, rel=0.03)
    assert abs(tail[:, 0, 1].mean()) < 1e-3 * 0.5 * (amp / PS) ** 2
    np.testing.assert_allclose(terms[:, 1, 0], -COST * power * DT / E_UNIT, rtol=1e-12)
    np.testing.assert_allclose(terms[:, 1, 1], -2 * COST * power * DT / E_UNIT, rtol=1e-12)
    np.testing.assert_array_equal(terms[:, 2], 0.0)


def test_pitch_reward_on_a_constructed_trajectory():
    rng = np.random.default_rng(3)
    pitch = rng.uniform(-0.3, 0.3, (50, 3))
    effort = rng.uniform(0, 1, (50, 3))
    terms = _run(shell.PITCH_REWARD, pitch, np.cumsum(rng.uniform(0, 1, (50, 3)), 0), effort)
    np.testing.assert_allclose(terms[:, 0], -(pitch / PS) ** 2, rtol=1e-14)
    np.testing.assert_allclose(terms[:, 1], -COST * effort**2, rtol=1e-14)


def test_subharmonic_effort_terms_sum_to_the_episode_energy_and_scalar_equals_vector():
    settings = EnvSettings(floater="tlspar", control="damper", episode_duration=4.0,
                           reward="subharmonic", action_cost=0.3)
    options = {"sea": {"kind": "regular", "omega_ratio": 2.0, "amplitude": 0.05},
               "initial_pitch": 0.02}
    vec = TetheredFloaterVectorEnv(2, settings=settings)
    vec.reset(seed=[4, 5], options=options)
    one = TetheredFloaterEnv(settings=settings)
    one.reset(seed=4, options=options)
    rng = np.random.default_rng(1)
    effort, rewards = np.zeros(2), []
    while True:
        a = rng.uniform(-1, 1, (2, 1)).astype(np.float32)
        _, r, term, trunc, info = vec.step(a)
        _, r1, *_ = one.step(a[0])
        rewards.append((r[0], r1))
        effort += info["reward_terms"]["effort"]
        if (term | trunc).any():
            break
    assert trunc.all()
    unit = _energy_unit(settings)
    energy = np.asarray(info["episode_metrics"]["actuator_energy"], float)
    assert energy.min() > 0
    np.testing.assert_allclose(effort, -0.3 * energy / unit, rtol=1e-9)
    np.testing.assert_allclose(*np.array(rewards).T, rtol=1e-12, atol=1e-15)


def _energy_unit(settings: EnvSettings) -> float:
    """E_u (J) of the floater_env docstring, from the floater's nominal c_max and w1."""
    from agents.baselines import plant

    p = plant(settings.floater)
    return 0.5 * p.c_max * (p.w1 * settings.pitch_scale) ** 2 * settings.control_dt

"""Baseline damper policies in the SPM environment, in a regular sea inside the tongue."""

import gymnasium as gym
import numpy as np
import pytest

import tether_env  # noqa: F401
from agents.baselines import ConstantDamper, Passive, PitchScheduledDamper, rollout


@pytest.fixture(scope="module")
def tongue_env():
    """SPM at 2 w1 (the tongue centre), a = 3.44 cm, nominal pretension, 150 s episodes."""
    sea = {"kind": "regular", "omega_ratio": 2.0, "amplitude": 0.0344}
    return gym.make("tether_env:SPMDamper-v1", sea=sea, pretension=1.4, episode_duration=150.0)


def test_keel_damper_suppresses_the_subharmonic(tongue_env):
    """The passive floater develops sub-harmonic pitch; the damper at c_max (about 20 % of
    critical on top of 3.5 %) lifts the Mathieu threshold above this wave, so the pitch is
    the harmonic response alone."""
    passive = rollout(tongue_env, Passive(), seed=0)
    damped = rollout(tongue_env, ConstantDamper(1.0), seed=0)
    scheduled = rollout(tongue_env, PitchScheduledDamper(), seed=0)
    sub = {name: r["metrics"]["subharmonic_pitch"] for name, r in
           (("passive", passive), ("damped", damped), ("scheduled", scheduled))}
    assert sub["passive"] > 0.02  # inside the tongue
    assert sub["damped"] < 0.1 * sub["passive"]
    assert damped["mean_square_pitch"] < passive["mean_square_pitch"]
    assert scheduled["return"] > passive["return"]
    assert np.isfinite([passive["return"], damped["return"], scheduled["return"]]).all()

"""The gain search (agents.tuning), the shipped gains, and each law on synthetic signals."""

import dataclasses
import math

import numpy as np
import pytest

from agents import load_policy, tuning
from agents.baselines import (
    FIT_STROKE,
    AntiPumping,
    PitchScheduledDamper,
    SkyhookDamper,
    TensionRegulation,
    plant,
)
from agents.cli import main
from agents.policies import shipped_gains
from tether_env.envs.settings import OBSERVATIONS

CH = {c: i for i, c in enumerate(OBSERVATIONS)}
DT = 0.05


def _sinusoid(ratio: float, amplitude: float, steps: int, w1: float) -> np.ndarray:
    """(steps, 1, 11) observations of a pitch A sin(ratio w1 t) (pitch_scale units) and its
    rate in pitch_scale w1 units; every other channel 0."""
    t = np.arange(steps) * DT
    obs = np.zeros((steps, 1, len(OBSERVATIONS)), np.float32)
    obs[:, 0, CH["pitch"]] = amplitude * np.sin(ratio * w1 * t)
    obs[:, 0, CH["pitch_rate"]] = amplitude * ratio * np.cos(ratio * w1 * t)
    return obs


def _actions(policy, obs: np.ndarray) -> np.ndarray:
    policy.reset(obs.shape[1])
    return np.array([policy(o) for o in obs])


def test_grid_spans_the_space_in_a_fixed_order():
    for name, space in tuning.SPACES.items():
        points = tuning.grid(space)
        assert len(points) >= 50, name
        for param, (low, high, n, scale) in space.items():
            values = sorted({p[param] for p in points})
            assert len(values) == n
            assert values[0] == pytest.approx(low, rel=1e-5)
            assert values[-1] == pytest.approx(high, rel=1e-5)
            if scale == "log":
                assert high / low >= 10  # at least a decade per gain
                assert np.allclose(np.diff(np.log(values)), np.log(high / low) / (n - 1),
                                   rtol=1e-4)
    assert tuning.grid({"a": (1, 2, 2, "linear"), "b": (1, 10, 2, "log")}) == [
        {"a": 1.0, "b": 1.0}, {"a": 1.0, "b": 10.0}, {"a": 2.0, "b": 1.0},
        {"a": 2.0, "b": 10.0}]
    with pytest.raises(ValueError, match="scale"):
        tuning.grid({"a": (1, 2, 2, "cubic")})


def test_tuning_seeds_are_disjoint_from_the_evaluation_seeds():
    for cells in tuning.CELLS.values():
        seeds = range(tuning.TUNING_SEED, tuning.TUNING_SEED + len(cells))
        assert min(seeds) >= 100


def test_array_gains_act_as_one_policy_per_value():
    """A baseline with (n,) gains gives member i what the baseline with gain i gives."""
    rng = np.random.default_rng(3)
    obs = rng.normal(0, 0.7, (40, 3, len(OBSERVATIONS))).astype(np.float32)
    cases = [(SkyhookDamper, {"deadband": [0.01, 0.2, 0.5], "level": [1.0, 0.3, 0.6]}),
             (PitchScheduledDamper, {"threshold": [0.1, 0.5, 1.0], "deadband": [0.0, 0.1, 0.3]}),
             (AntiPumping, {"gain": [1.0, 5.0, 30.0], "slew": [0.5, 2.0, 10.0],
                            "lead": [-1.0, 0.0, 0.7]}),
             (TensionRegulation, {"gain": [0.1, 0.5, 2.0], "slew": [0.5, 2.0, 10.0]})]
    env_ids = {SkyhookDamper: "SPMDamper-v1", PitchScheduledDamper: "SPMDamper-v1"}
    for cls, params in cases:
        env_id = env_ids.get(cls, "SPMTensioner-v1")
        stacked = cls(env_id=env_id, **{k: np.array(v) for k, v in params.items()})
        together = _actions(stacked, obs)
        for i in range(3):
            alone = cls(env_id=env_id, **{k: v[i] for k, v in params.items()})
            np.testing.assert_allclose(_actions(alone, obs[:, i:i + 1]), together[:, i:i + 1],
                                       rtol=1e-6, atol=1e-7, err_msg=cls.__name__)


def test_search_is_deterministic_on_a_tiny_space():
    space = {"deadband": (0.01, 1.0, 2, "log")}
    cells = tuning.CELLS["spm"][:2]
    first = tuning.search("SPMDamper-v1", "skyhook", space=space, cells=cells)
    second = tuning.search("SPMDamper-v1", "skyhook", space=space, cells=cells)
    assert first == second
    assert first["trials"] == 2 and len(first["points"]) == 2
    order = sorted(first["points"], key=lambda p: (p["terminated"], p["score"]))
    assert first["params"] == order[0]["params"] and first["score"] == order[0]["score"]
    assert tuning.differences(first, tuning.entry(second, "x")) == []
    changed = {**tuning.entry(second, "x"), "params": {"deadband": 0.5}}
    assert tuning.differences(first, changed) and tuning.differences(first, None)


def test_shipped_gains_are_the_load_policy_defaults():
    gains = shipped_gains()
    assert set(gains) == set(tuning.tunable())
    for name, entry in gains.items():
        policy = load_policy(name)
        for key, value in entry["params"].items():
            assert getattr(policy, key) == value, name
        assert entry["trials"] >= 50 and entry["seeds"][0] >= 100
        assert entry["terminated"] == 0, name  # the tuned gains keep the line intact
    both = load_policy("SPMDamperTensioner-v1/skyhook_detuning")
    assert both.damper.deadband == gains["SPMDamperTensioner-v1/skyhook"]["params"]["deadband"]
    assert both.tensioner.tau == gains["SPMDamperTensioner-v1/detuning"]["params"]["tau"]


def test_parameter_overrides_replace_the_tuned_gains():
    policy = load_policy("SPMDamper-v1/skyhook", deadband=0.37, level=0.5)
    assert (policy.deadband, policy.level) == (0.37, 0.5)
    with pytest.raises(ValueError, match="gian"):
        load_policy("SPMTensioner-v1/anti_pumping", gian=1.0)


def test_tune_rejects_an_unknown_baseline(capsys):
    assert main(["tune", "constant_third"]) == 2
    assert "constant_third" in capsys.readouterr().err


# --- the laws on synthetic observations --------------------------------------------------
W1 = plant("spm").w1


def test_pitch_scheduled_follows_the_subharmonic_amplitude_only():
    law = PitchScheduledDamper(env_id="SPMDamper-v1", threshold=0.4, deadband=0.2)
    for amplitude in (0.1, 0.4, 0.5, 1.0):  # at w1: c / c_max = clip((A - 0.2) / 0.4)
        a = _actions(law, _sinusoid(1.0, amplitude, 600, W1))[-100:, 0, 0]
        expected = float(np.clip((amplitude - 0.2) / 0.4, 0, 1))
        assert np.allclose((a + 1) / 2, expected, atol=0.04), amplitude
    harmonic = _actions(law, _sinusoid(2.0, 1.0, 600, W1))[-100:, 0, 0]
    assert np.all(harmonic == -1.0)  # 1.0 at 2 w1 leaks about 0.1 < deadband: off


def test_skyhook_opposes_the_subharmonic_rate_beyond_its_deadband():
    law = SkyhookDamper(env_id="SPMDamper-v1", deadband=0.3, level=0.6)
    below = _actions(law, _sinusoid(1.0, 0.2, 600, W1))[-200:, 0, 0]
    assert np.all(below == -1.0)  # the sub-harmonic never exceeds the deadband
    obs = _sinusoid(1.0, 1.0, 600, W1)
    a = _actions(law, obs)[-200:, 0, 0]
    assert set(np.unique(a)) == {np.float32(-1.0), np.float32(2 * 0.6 - 1)}  # off, level c_max
    rate = obs[-200:, 0, CH["pitch_rate"]]
    on = a > -1
    # tether angle still: on while the (filtered, in-phase) rate is large, either sign
    assert np.all(np.abs(rate[on]) > 0.25) and 0.3 < on.mean() < 0.9


def test_tension_regulation_moves_within_its_slew_toward_the_target():
    p = plant("spm")
    law = TensionRegulation(env_id="SPMTensioner-v1", gain=0.5, slew=2.0)
    obs = np.zeros((40, 1, len(OBSERVATIONS)), np.float32)
    obs[:, 0, CH["tension"]] = 0.2  # tension 20 % above T0: pay out
    a = _actions(law, obs)[:, 0, 0]
    target = min(1.0, 0.5 * 0.2 * p.pretension / (p.k_tension * p.s_max))
    expected = np.minimum(np.arange(1, 41) * 2.0 * DT, target)
    np.testing.assert_allclose(a, expected, rtol=1e-6)
    obs[:, 0, CH["tension"]] = -5.0  # far below: the target saturates at -s_max
    assert _actions(law, obs)[-1, 0, 0] == -1.0


def test_anti_pumping_stiffens_while_the_pitch_moves_away():
    law = AntiPumping(env_id="SPMTensioner-v1", gain=4.0, slew=10.0, lead=0.0)
    obs = _sinusoid(1.0, 0.5, 800, W1)
    a = _actions(law, obs)[:, 0, 0]
    assert np.all(np.abs(np.diff(a)) <= 10.0 * DT + 1e-6)  # the slew limit
    y, v = obs[-300:, 0, CH["pitch"]], obs[-300:, 0, CH["pitch_rate"]]
    # stroke in (< 0) while y v > 0: action against y v (one step behind, through the filter)
    assert np.corrcoef(a[-300:], y * v)[0, 1] < -0.8
    lead = AntiPumping(env_id="SPMTensioner-v1", gain=4.0, slew=10.0, lead=math.pi / 2)
    b = _actions(lead, obs)[-300:, 0, 0]
    assert np.corrcoef(b, 0.5 * (v * v - y * y))[0, 1] < -0.8  # lead pi/2: the cos(2 phi) term


def test_detuning_estimates_the_installation_pretension():
    """A synthetic quasi-static line: tension channel (d - k_T s) / T with a wave drift
    d = 0.05 T0 eta^2 (eta the elevation channel) and the stroke channel following the
    command; once the stroke has moved (and the averages of time constant tau have
    settled: the run lasts 3 tau, at least 60 s), the estimate recovers the installation's
    T."""
    p = plant("spm")
    for fraction in (0.75, 1.0, 1.25):
        law = load_policy("SPMTensioner-v1/detuning")
        law = dataclasses.replace(law, slew=0.5)
        law.reset(1)
        t_true, stroke = fraction * p.pretension, 0.0
        for k in range(int(max(60.0, 3.0 * law.tau) / DT)):
            t = k * DT
            eta = 1.2 * min(1.0, t / 10) * math.sin(2 * W1 * t)
            obs = np.zeros(len(OBSERVATIONS), np.float32)
            obs[CH["elevation"]] = eta
            obs[CH["elevation_rate"]] = 1.2 * min(1.0, t / 10) * 2 * math.cos(2 * W1 * t)
            obs[CH["stroke"]] = stroke
            drift = 0.05 * p.pretension * eta ** 2
            obs[CH["tension"]] = (drift - p.k_tension * p.s_max * stroke) / t_true
            stroke = float(law(obs)[0])
        assert abs(stroke) > 0.3  # it moved to an offset
        ch = {c: np.array([obs[CH[c]]], np.float64) for c in law.needs()}
        w = law.wave_frequency(ch)
        envelope, _ = law.subharmonic_envelope(ch, w)
        assert np.isnan(law.ripple_pretension(ch, w, envelope)[0])  # no ripple at w here
        assert law.pretension_estimate(ch, w, envelope)[0] == pytest.approx(t_true, rel=0.05)


def test_detuning_keeps_its_last_good_pretension_fit():
    """The synthetic line of the test above at 1.25 T0: once fitted, T_hat stays at the fit
    when the stroke then rests at 0 for long enough that the fit's stroke excitation falls
    below FIT_STROKE (ill-conditioned), instead of returning to the nominal T0."""
    p = plant("spm")
    law = dataclasses.replace(load_policy("SPMTensioner-v1/detuning"), slew=0.5)
    law.reset(1)
    t_true, stroke = 1.25 * p.pretension, 0.0
    steps = int(max(60.0, 3.0 * law.tau) / DT)
    for k in range(steps * 12):
        t = k * DT
        eta = 1.2 * min(1.0, t / 10) * math.sin(2 * W1 * t)
        obs = np.zeros(len(OBSERVATIONS), np.float32)
        obs[CH["elevation"]] = eta
        obs[CH["elevation_rate"]] = 1.2 * min(1.0, t / 10) * 2 * math.cos(2 * W1 * t)
        obs[CH["stroke"]] = stroke if k < steps else 0.0  # then held at 0
        obs[CH["tension"]] = (0.05 * p.pretension * eta ** 2
                              - p.k_tension * p.s_max * obs[CH["stroke"]]) / t_true
        stroke = float(law(obs)[0])
        if k == steps - 1:
            fitted = float(law._memory["pretension_fit"][0])
    gram = law._memory["fit"]
    assert gram[2, 0] < FIT_STROKE ** 2 * gram[5, 0]  # the fit is ill-conditioned now
    assert fitted == pytest.approx(t_true, rel=0.05)
    assert float(law._memory["pretension_fit"][0]) == pytest.approx(fitted, rel=0.02)

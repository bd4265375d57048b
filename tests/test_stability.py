"""Stability analysis: the Floquet solver against the Mathieu equation's known transition
curves, the floater's Floquet model against the time-domain simulator, and both predictions
against the paper's statements (physics.md sections 4 and 6.1).

Independent references: scipy's Mathieu characteristic values, the published small-epsilon
expansions, the damped threshold h > 4 zeta, and growth rates fitted to time-domain runs.
"""

import dataclasses
import json

import numpy as np
import pytest
from scipy.special import mathieu_a, mathieu_b

from tests.conftest import run_cli
from tether_env.analysis import stability as S
from tether_env.analysis.linear import linear_model
from tether_env.config.floater import load_floater
from tether_env.dynamics.model import build_model
from tether_env.experiments.onset import (
    onset_amplitudes,
    orbit_critical_amplitudes,
    orbit_floquet,
    run_growth,
)
from tether_env.experiments.paper_cases import SPM

A_SPM03 = 0.0344  # m
ONSET_OMEGAS = (9.45, 9.6, 9.75, 9.9)  # rad/s, inside the principal tongue


# ------------------------------------------------------------------ the Mathieu equation


def _boundary(delta_lo, delta_hi, eps, zeta=0.0, n=60):
    """delta where the largest |multiplier| crosses 1 between delta_lo and delta_hi."""
    r_lo = S.mathieu_multiplier(delta_lo, eps, zeta) - 1
    for _ in range(n):
        mid = 0.5 * (delta_lo + delta_hi)
        r = S.mathieu_multiplier(mid, eps, zeta) - 1
        if (r > 1e-9) == (r_lo > 1e-9):
            delta_lo, r_lo = mid, r
        else:
            delta_hi = mid
    return 0.5 * (delta_lo + delta_hi)


@pytest.mark.parametrize("eps", [0.1, 0.3])
def test_mathieu_transition_curves_equal_the_characteristic_values(eps):
    """x'' + (delta + eps cos t) x = 0 is y'' + (a - 2q cos 2z) y = 0 with delta = a/4,
    q = 2 eps: the tongue edges are b1, a1 (principal) and b2, a2 (second) of scipy."""
    q = 2 * eps
    edges = {"b1": mathieu_b(1, q) / 4, "a1": mathieu_a(1, q) / 4,
             "b2": mathieu_b(2, q) / 4, "a2": mathieu_a(2, q) / 4}
    inside = {"b1": 0.25, "a1": 0.25, "b2": 0.5 * (edges["b2"] + edges["a2"]),
              "a2": 0.5 * (edges["b2"] + edges["a2"])}
    for name, d in edges.items():
        outer = d - 0.05 if name.startswith("b") else d + 0.05
        lo, hi = sorted((outer, inside[name]))
        found = _boundary(lo, hi, eps)
        assert found == pytest.approx(d, abs=1e-6), name


def test_mathieu_small_epsilon_expansions():
    """delta = 1/4 +- eps/2 (first order), 1 - eps^2/12 and 1 + 5 eps^2/12 (second tongue)."""
    eps = 0.04
    lo = _boundary(0.20, 0.25, eps)
    hi = _boundary(0.25, 0.30, eps)
    assert lo == pytest.approx(0.25 - eps / 2, abs=eps**2)  # next term -eps^2/8
    assert hi == pytest.approx(0.25 + eps / 2, abs=eps**2)
    lo2 = _boundary(0.99, 1.0 - eps**2 / 24, eps)
    hi2 = _boundary(1.0 + eps**2 / 6, 1.01, eps)
    assert lo2 == pytest.approx(1 - eps**2 / 12, abs=eps**3)
    assert hi2 == pytest.approx(1 + 5 * eps**2 / 12, abs=eps**3)


def test_damped_principal_threshold_is_four_zeta():
    """x'' + 2 zeta x' + (1 + h cos 2t) x = 0 is unstable for h > 4 zeta (first order)."""
    zeta = 0.01
    # time tau = 2t: x'' + zeta x' + (1/4 + h/4 cos tau) x = 0
    hs = np.linspace(3.8 * zeta, 4.2 * zeta, 801)
    unstable = S.mathieu_multiplier(0.25, hs / 4, zeta / 2) > 1
    h_c = hs[np.argmax(unstable)]
    assert h_c / (4 * zeta) == pytest.approx(1.0, abs=0.005)
    assert not S.mathieu_multiplier(0.25, 0.99 * h_c / 4, zeta / 2) > 1


# ------------------------------------------------------------------ the SPM buoy


@pytest.fixture(scope="module")
def spm():
    return load_floater("spm")


@pytest.fixture(scope="module")
def model(spm):
    return build_model(spm)


@pytest.fixture(scope="module")
def lin(model):
    return linear_model(model=model)


@pytest.fixture(scope="module")
def system(lin):
    return S.floquet_system(lin)


@pytest.fixture(scope="module")
def diagram(lin, system):
    return S.stability_diagram(lin, None, system)


@pytest.mark.parametrize("method", ["floquet", "closed_form"])
def test_principal_tongue_minimum_just_below_twice_the_pitch_frequency(diagram, lin, method):
    """physics.md sec. 4: onset is a tongue centred just below w = 2 w1."""
    m = S.principal_minimum(diagram, method)
    assert m is not None
    ratio = m["omega"] / lin.pitch_frequency
    assert 1.9 <= ratio <= 2.02, ratio


def test_spm05_stable_and_spm03_stable_at_nominal_pretension(lin, system):
    """SPM_05 (7 rad/s) shows no sub-harmonic in the paper; SPM_03 (9 rad/s) is outside our
    model's tongue at nominal pretension (it is inside at 0.8-0.9 T0, see the validation)."""
    cases = {c.name: c for c in SPM}
    for name in ("SPM_05", "SPM_03"):
        c = cases[name]
        v = S.is_stable(lin, c.omega, c.amplitude, system)
        assert v["floquet_stable"] and v["closed_form_stable"], (name, v)
    low = linear_model(model=build_model(load_floater("spm").with_pretension(0.85 * 1.4)))
    c = cases["SPM_03"]
    assert not S.is_stable(low, c.omega, c.amplitude)["floquet_stable"]


def test_every_tongue_is_found_and_labelled(diagram, lin):
    """The coupled model has the principal and second pitch tongues, the surge tongue near
    2 w2 and a combination tongue near w1 + w2 (physics.md sec. 4)."""
    by_name = {}
    for t in diagram["tongues"]:
        if t["method"] == "floquet":
            by_name.setdefault(t["name"], []).append(t)
    w1, w2 = lin.pitch_frequency, lin.surge_frequency
    near = {"principal_pitch": 2 * w1, "second_pitch": w1, "surge": 2 * w2,
            "combination": w1 + w2}
    for name, target in near.items():
        assert name in by_name, (name, list(by_name))
        best = min(by_name[name], key=lambda t: abs(t["minimum"]["omega"] - target))
        assert abs(best["minimum"]["omega"] / target - 1) < 0.06, (name, best)
    # physics.md: second tongue about 2-3 cm at 4.2-4.8 rad/s
    second = min(by_name["second_pitch"], key=lambda t: t["minimum"]["amplitude"])
    assert 0.015 <= second["minimum"]["amplitude"] <= 0.03


def test_closed_form_agrees_with_floquet_at_small_modulation(spm):
    """Near 2 w1 with 1 % damping the modulation at onset is eps ~ mu ~ 0.01: the averaging
    result must match the Floquet boundary (both use the model's w1 and zeta)."""
    cfg = dataclasses.replace(spm, damping=dataclasses.replace(spm.damping, pitch_ratio=0.01))
    lin = linear_model(cfg)
    system = S.floquet_system(lin)
    w1 = S.closed_form_parameters(lin, system)["omega1"]
    w = 2 * w1 * np.linspace(0.97, 1.03, 7)
    fl = S.floquet_critical_amplitude(system, w)["critical_amplitude"]
    cf = S.closed_form_critical_amplitude(lin, w, system)
    assert np.all(np.abs(fl / cf - 1) < 0.05), np.round(fl / cf - 1, 4)


def test_floquet_growth_equals_time_domain_without_horizontal_wave_loads(spm, model, system):
    """With the wave's surge force and pitch moment removed the harmonic response vanishes
    and the time domain is exactly the modulated linear system: growth rates must agree."""
    w = np.array([9.2, 9.6, 10.0])
    td = run_growth(spm, w, A_SPM03, model=model, force_scale=(0.0, 1.0, 0.0))
    fl = S.floquet_points(system, w, np.full(w.shape, A_SPM03))
    for g, p in zip(td, fl, strict=True):
        assert g.rate == pytest.approx(p.growth_rate, abs=0.003), (g.omega, g.rate, p)


def _five(edges):
    (lo, hi), = edges
    d = 0.12 * (hi - lo)
    return np.array([lo - d, lo + d, 0.5 * (lo + hi), hi - d, hi + d])


def test_time_domain_growth_follows_the_orbit_floquet_band(spm, model):
    """At the SPM_03 amplitude, five frequencies across the edges of the band predicted by
    the Floquet analysis about the simulated periodic orbit: long seeded runs grow exactly
    where it predicts instability."""
    grid = np.arange(9.0, 10.31, 0.05)
    of = orbit_floquet(spm, grid, A_SPM03, model=model)
    g = np.array([o.growth_rate for o in of])
    inside = grid[g > 0]
    edges = [(inside[0] - 0.025, inside[-1] + 0.025)]
    w = _five(edges)
    pred = [o.unstable for o in orbit_floquet(spm, w, A_SPM03, model=model)]
    td = [r.grows for r in run_growth(spm, w, A_SPM03, model=model)]
    assert pred == [False, True, True, True, False]
    assert td == pred, dict(zip(np.round(w, 3), td, strict=True))


@pytest.mark.xfail(strict=True, reason=(
    "known shortfall of the first-order Floquet model: the time domain's harmonic surge and "
    "pitch response (0.07 rad at 9.2 rad/s) raise the tongue's lower edge at a = 3.44 cm "
    "from 9.10 to about 9.35 rad/s (second-order effect; the orbit Floquet captures it), so "
    "the run just inside the predicted lower edge decays"))
def test_time_domain_growth_follows_the_first_order_floquet_band(spm, model, system):
    w = _five(S.band_edges(system, A_SPM03, np.arange(8.8, 10.41, 0.01)))
    pred = [p.unstable for p in S.floquet_points(system, w, np.full(w.shape, A_SPM03))]
    td = [r.grows for r in run_growth(spm, w, A_SPM03, model=model)]
    assert pred == [False, True, True, True, False]
    assert td == pred, dict(zip(np.round(w, 3), td, strict=True))


@pytest.fixture(scope="module")
def onsets(spm, model, system):
    w = np.array(ONSET_OMEGAS)
    fl = S.floquet_critical_amplitude(system, w)["critical_amplitude"]
    td = onset_amplitudes(spm, w, 0.6 * fl, 1.8 * fl, model=model)
    return w, fl, td


def test_time_domain_onset_within_25_percent_of_floquet(onsets):
    w, fl, td = onsets
    for o, f in zip(td, fl, strict=True):
        assert o.amplitude is not None, o
        assert abs(o.amplitude / f - 1) < 0.25, (o.omega, o.amplitude, f)


def test_time_domain_onset_equals_the_orbit_floquet_onset(spm, model, onsets):
    w, fl, td = onsets
    orb = orbit_critical_amplitudes(spm, w, 0.7 * fl, 1.6 * fl, steps=7, model=model)
    for o, t in zip(orb, td, strict=True):
        assert o.amplitude == pytest.approx(t.amplitude, rel=0.01), (o.omega, o, t)


# ------------------------------------------------------------------ command line


def test_stability_cli_json(tmp_path):
    png = tmp_path / "stab.png"
    proc = run_cli("stability", "spm", "--omegas", "6:10.4:0.2", "--json", "--plot", str(png),
                   "--no-simulate")
    out = json.loads(proc.stdout)
    n = len(out["omega"])
    assert n == 23
    for key in ("closed_form", "floquet"):
        assert len(out["critical_amplitude"][key]) == n
    fl = out["critical_amplitude"]["floquet"]
    assert fl[-1] is None  # 10.4 rad/s: stable up to the breaking limit
    assert any(v is not None for v in fl)
    assert {t["name"] for t in out["tongues"]} >= {"principal_pitch"}
    assert out["units"]["critical_amplitude"] == "m"
    assert {c["name"] for c in out["cases"]} == {c.name for c in SPM}
    assert png.stat().st_size > 20_000


@pytest.mark.parametrize("bad", [["--omegas", "10:6:0.1"], ["--omegas", "a:b:c"],
                                 ["--radiation", "bem"], ["--pretension", "-1"]])
def test_stability_cli_bad_input_exits_2(bad):
    proc = run_cli("stability", "spm", *bad, check=False)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.startswith("tether-env: error:") and proc.stdout == ""

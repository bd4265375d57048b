"""The nonlinear hydrostatics (dynamics.wetted): closed forms, calm water, small-amplitude limit."""

import math

import numpy as np
import pytest

from tether_env.config.floater import load_floater
from tether_env.dynamics import kernel, wetted
from tether_env.dynamics import layout as L
from tether_env.dynamics.model import build_model
from tether_env.dynamics.simulator import BatchSimulator
from tether_env.experiments.regular import RegularCase, run_regular


@pytest.fixture(scope="module")
def spm():
    cfg = load_floater("spm")
    return cfg, build_model(cfg), build_model(cfg, hydrostatics="nonlinear")


def _brute(s0, s1, r, z0, sn, cs, level, n=400):
    """Midpoint quadrature of the wet slice over (s, u, v) points of the disc."""
    s = s0 + (np.arange(n) + 0.5) * (s1 - s0) / n
    u = -r + (np.arange(n) + 0.5) * 2 * r / n
    ss, uu = np.meshgrid(s, u, indexing="ij")
    chord = 2 * np.sqrt(np.maximum(r * r - uu**2, 0.0))  # the disc's width at u
    wet = (z0 + (ss - s0) * cs - uu * sn) < level
    dv = chord * wet * (s1 - s0) / n * 2 * r / n
    return dv.sum(), (dv * ss).sum(), (dv * uu).sum()


@pytest.mark.parametrize("theta,level", [(0.3, 0.02), (-0.2, -0.01), (0.05, 0.004),
                                         (0.0, 0.013)])
def test_slice_closed_forms_match_quadrature(theta, level):
    args = (0.10, 0.13, 0.05, -0.005, math.sin(theta), math.cos(theta), level)
    exact = wetted.slice_wet(*args)
    brute = _brute(*args)
    vol = math.pi * 0.05**2 * 0.03
    for e, b in zip(exact, brute, strict=True):
        assert abs(e - b) < 2e-3 * vol * 0.1  # quadrature error of the 400 x 400 points


def _calm(model, z, th):
    """Buoyancy (N) and its moment about the CoG (N m) summed over the slices in calm water."""
    cfg = model.cfg
    sn, cs = math.sin(th), math.cos(th)
    kg, zg = cfg.cog_height, -cfg.draft + cfg.cog_height + z
    fb = m = 0.0
    for s0, s1, r in model.fk_slices:
        v, ax, nr = wetted.slice_wet(s0, s1, r, zg + (s0 - kg) * cs, sn, cs, 0.0)
        if v > 0:
            fb += cfg.rho * cfg.g * v
            m -= cfg.rho * cfg.g * v * ((ax / v - kg) * sn + nr / v * cs)
    return fb, m


@pytest.mark.parametrize("floater", ["spm", "tlspar"])
def test_calm_slices_equal_the_pitched_hydrostatics(floater):
    """The exact slice integral against the kernel's wall-sided formula (no keel cut)."""
    cfg = load_floater(floater)
    model = build_model(cfg, hydrostatics="nonlinear")
    shared = (model.section_bounds, model.section_areas, model.section_inertias)
    for z, th in ((0.0, 0.0), (0.002, 0.12), (-0.003, -0.25)):
        fb, m = kernel.hydrostatics(z, th, model.params, *shared, L.HYDRO_PITCHED)
        fb2, m2 = _calm(model, z, th)
        assert fb2 == pytest.approx(fb, rel=1e-10)
        assert m2 == pytest.approx(m, rel=1e-9, abs=1e-12 * cfg.buoyancy)


def _level_columns(model, eta):
    """Wave columns of a uniform raised level eta (m): no pressure gradient (k -> 0)."""
    kin = np.zeros((4, model.kin_width))
    kin[:, 0] = eta
    return kin


def test_raised_level_closed_form(spm):
    """A vertical cylinder under a level raised by eta: buoyancy rho g A (T + eta), and
    the pitch stiffness rho g [A d (d/2 - KG) + I] with d = T + eta."""
    cfg, pitched, model = spm
    rho_g = cfg.rho * cfg.g
    area, inertia = math.pi * 0.05**2, math.pi * 0.1**4 / 64
    p = model.params
    shared = (model.section_bounds, model.section_areas, model.section_inertias)
    for eta in (0.01, -0.02):
        kin = _level_columns(model, eta)

        def total(th, kin=kin):
            sn, cs = math.sin(th), math.cos(th)
            fb, mh = kernel.hydrostatics(0.0, th, p, *shared, L.HYDRO_PITCHED)
            d = wetted.wave_delta(0.0, 0.0, sn, cs, 0.3, kin, 0.1, 0, rho_g, p[L.P_KG],
                                  p[L.P_DRAFT], model.fk_slices, model.fk_grid)
            return fb + d[1], mh + d[2]

        fb, _ = total(0.0)
        assert fb == pytest.approx(rho_g * area * (cfg.draft + eta), rel=1e-10)
        h = 1e-4
        stiff = -(total(h)[1] - total(-h)[1]) / (2 * h)
        d = cfg.draft + eta
        assert stiff == pytest.approx(rho_g * (area * d * (d / 2 - cfg.cog_height) + inertia),
                                      rel=1e-6)


def test_calm_water_runs_equal_pitched_exactly(spm):
    cfg, pitched, model = spm
    recs = []
    for m in (pitched, model):
        sim = BatchSimulator(m, 2)
        sim.reset(np.arange(2), state=np.stack([m.mode_state(0.05), m.mode_state(-0.02)]))
        recs.append(sim.advance(400, record_every=4))
    np.testing.assert_array_equal(recs[0], recs[1])


def test_small_amplitude_limit_and_second_order_growth(spm):
    """Harmonics within 1 % of the linear model at small amplitude; the difference in the
    mean tension (a second-order force) grows as a^2."""
    cfg, pitched, model = spm
    diffs = []
    for a in (0.002, 0.004):
        lin, nl = (run_regular(cfg, [RegularCase(9.0, a)], duration=40.0, model=m,
                               kicks=[0.0])[0] for m in (pitched, model))
        for ch in ("pitch", "surge", "tension"):
            assert nl.channels[ch]["harmonic"] == pytest.approx(lin.channels[ch]["harmonic"],
                                                                rel=0.01)
        diffs.append(nl.channels["tension"]["mean"] - lin.channels["tension"]["mean"])
    assert abs(diffs[0]) > 0
    assert diffs[1] / diffs[0] == pytest.approx(4.0, rel=0.1)


def test_unknown_mode_is_a_clear_error():
    with pytest.raises(ValueError, match="hydrostatics"):
        build_model(load_floater("spm"), hydrostatics="wheeler")


def test_the_wave_modulates_the_pitch_stiffness_as_physics_md_says():
    """physics.md (section 2): the pressure integral over the tilted SPM hull at 9 rad/s
    modulates the pitch stiffness in phase with the tether term; the spar's modulation is
    smaller and of opposite sign. (Its size for SPM, "about 1.5x the tether term", is not
    asserted: we get 1.13x at 1 cm; see docs/model.md.)"""
    from tether_env.experiments.nonlinear_fk import stiffness_modulation

    spm = stiffness_modulation("spm", 9.0, 0.01)
    spar = stiffness_modulation("tlspar", None, 0.01)
    assert spm["ratio"] > 0.5
    assert spar["ratio"] < 0
    assert abs(spar["ratio"]) < 0.2 * spm["ratio"]
    half = stiffness_modulation("spm", 9.0, 0.005)  # first order in the amplitude
    assert half["hydrostatic"] == pytest.approx(0.5 * spm["hydrostatic"], rel=0.05)


def test_the_growth_rate_runs_refuse_the_nonlinear_hydrostatics():
    """run_growth gives its floaters wave forces only; without the wave kinematics the
    nonlinear mode would silently run as the pitched one, so it is an error instead."""
    from tether_env.errors import SimulationError
    from tether_env.experiments.onset import run_growth

    cfg = load_floater("spm")
    with pytest.raises(SimulationError, match="nonlinear hydrostatics"):
        run_growth(cfg, [9.6], [0.01], duration=10.0,
                   model=build_model(cfg, hydrostatics="nonlinear"))

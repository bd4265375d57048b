"""Excitation tables against a|X|cos(wt - arg X) and independent direct sums."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tether_env.errors import WaveError
from tether_env.hydro.database import HydroDatabase
from tether_env.waves import excitation, spectra, synthesis

DEPTH = 0.42


def fake_db(depth=DEPTH):
    """A HydroDatabase with made-up, smooth excitation (N/m, N m/m) on 0.25-60 rad/s."""
    w = np.linspace(0.25, 60.0, 240)
    x = np.stack([(3.0 + 1.0j) * np.exp(-w / 20) * w,
                  (-40.0 + 5.0j * w) / (1 + 0.01 * w**2),
                  (0.2 - 0.05j * w) * np.exp(-w / 15)], axis=-1)
    eye = np.broadcast_to(np.eye(3), (w.size, 3, 3)).copy()
    return HydroDatabase(omega=w, added_mass=eye, radiation_damping=0.1 * eye,
                         froude_krylov=0.6 * x, diffraction=0.4 * x,
                         hydrostatic_stiffness=np.eye(3), water_depth=depth, draft=0.15,
                         cog_height=0.073, rho=1000.0, g=9.81, floater="fake")


@pytest.mark.parametrize("omega", [3.0, 9.0, 17.3])
def test_regular_component_machine_precision(omega):
    a, dt = 0.013, 0.0025 / 2
    db = fake_db()
    comps = synthesis.regular_components(a, omega, DEPTH)
    f = excitation.excitation_series(comps, db, 20.0, dt, ramp=0.0)
    t = np.arange(f.shape[0]) * dt
    x = db.interp_excitation(np.array([omega]))[0]
    for j in range(3):
        ref = a * abs(x[j]) * np.cos(omega * t - np.angle(x[j]))
        np.testing.assert_allclose(f[:, j], ref, rtol=1e-12, atol=1e-12 * a * abs(x[j]))
    np.testing.assert_allclose(comps.elevation(t), a * np.cos(omega * t), rtol=1e-12,
                               atol=1e-12 * a)
    eta = excitation.elevation_series(comps, 20.0, dt, ramp=0.0)
    np.testing.assert_allclose(eta, a * np.cos(omega * t), rtol=1e-12, atol=1e-12 * a)


def test_ramp_multiplies_the_series():
    a, omega, dt, ramp = 0.01, 9.0, 0.001, 10.0
    db = fake_db()
    comps = synthesis.regular_components(a, omega, DEPTH)
    f = excitation.excitation_series(comps, db, 15.0, dt, ramp=ramp)
    t = np.arange(f.shape[0]) * dt
    x = db.interp_excitation(np.array([omega]))[0]
    r = np.where(t < ramp, 0.5 * (1 - np.cos(np.pi * t / ramp)), 1.0)
    ref = r[:, None] * a * np.abs(x) * np.cos(omega * t[:, None] - np.angle(x))
    np.testing.assert_allclose(f, ref, rtol=1e-12, atol=1e-12 * a * np.abs(x).max())
    assert np.all(f[0] == 0.0)


def test_grid_serves_rk4_half_steps():
    dt = 0.001
    n_steps = 1500
    f = excitation.excitation_series(synthesis.regular_components(0.01, 5.0, DEPTH), fake_db(),
                                     n_steps * dt, dt / 2)
    assert f.shape == (2 * n_steps + 1, 3)
    assert f.dtype == np.float64
    np.testing.assert_allclose(excitation.time_grid(n_steps * dt, dt / 2)[[0, 1, -1]],
                               [0.0, dt / 2, n_steps * dt], rtol=1e-15)


def test_irregular_batch_matches_independent_direct_sum():
    db = fake_db()
    spec = spectra.Jonswap(0.05, 1.2, 3.3)
    seas = [synthesis.synthesise(spec, np.random.default_rng(s), 150, DEPTH) for s in (1, 2)]
    dt, duration = 0.005, 120.0
    out = excitation.excitation_series_batch(seas, db, duration, dt, ramp=5.0)
    assert out.shape == (2, excitation.n_samples(duration, dt), 3)
    t = np.arange(out.shape[1]) * dt
    pick = np.r_[0:40, 900:960, out.shape[1] - 40:out.shape[1]]
    r = np.where(t[pick] < 5.0, 0.5 * (1 - np.cos(np.pi * t[pick] / 5.0)), 1.0)
    for i, comps in enumerate(seas):
        x = db.interp_excitation(comps.omega)  # (n, 3)
        theta = np.multiply.outer(t[pick], comps.omega) + comps.phase
        ref = sum(comps.amplitude[k] * np.abs(x[k]) * np.cos(theta[:, k:k + 1] - np.angle(x[k]))
                  for k in range(comps.n)) * r[:, None]
        scale = np.abs(ref).max()
        np.testing.assert_allclose(out[i, pick], ref, rtol=0, atol=1e-11 * scale)
        single = excitation.excitation_series(comps, db, duration, dt, ramp=5.0)
        np.testing.assert_array_equal(single, out[i])


def test_depth_mismatch_is_an_error():
    comps = synthesis.regular_components(0.01, 5.0, None)
    with pytest.raises(WaveError, match="depth"):
        excitation.excitation_series(comps, fake_db(), 1.0, 0.01)


def test_energy_outside_database_warns():
    comps = synthesis.regular_components(0.01, 80.0, DEPTH)
    with pytest.warns(UserWarning, match="outside the hydro database"):
        f = excitation.excitation_series(comps, fake_db(), 1.0, 0.01)
    assert np.all(f == 0)


def test_kinematics_series_closed_form():
    a, w, phi = 0.01, 6.0, 0.4
    comps = synthesis.make_components([w], [a], [phi], DEPTH)
    k = comps.wavenumber[0]
    z = np.array([-0.15, -0.05, 0.0])
    t = np.arange(0, 30, 0.01)
    u, wv, du, dw = excitation.kinematics_series(comps, z, t, ramp=0.0)
    assert u.shape == (t.size, z.size)
    th = (w * t + phi)[:, None]
    ch = np.cosh(k * (z + DEPTH)) / np.sinh(k * DEPTH)
    sh = np.sinh(k * (z + DEPTH)) / np.sinh(k * DEPTH)
    tol = dict(rtol=1e-11, atol=1e-12 * a * w**2)
    np.testing.assert_allclose(u, a * w * ch * np.cos(th), **tol)
    np.testing.assert_allclose(wv, -a * w * sh * np.sin(th), **tol)
    np.testing.assert_allclose(du, -a * w**2 * ch * np.sin(th), **tol)
    np.testing.assert_allclose(dw, -a * w**2 * sh * np.cos(th), **tol)
    ramped = excitation.kinematics_series(comps, z, t, ramp=10.0)[0]
    r = np.where(t < 10, 0.5 * (1 - np.cos(np.pi * t / 10)), 1.0)
    np.testing.assert_allclose(ramped, r[:, None] * u, rtol=1e-12, atol=1e-16)


def test_bad_grid_parameters():
    comps = synthesis.regular_components(0.01, 5.0, DEPTH)
    for duration, dt in ((-1.0, 0.01), (1.0, 0.0), (1.0, math.nan)):
        with pytest.raises(WaveError):
            excitation.excitation_series(comps, fake_db(), duration, dt)

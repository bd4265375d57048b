"""Dispersion, Airy kinematics and the breaking limit against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tether_env.errors import WaveError
from tether_env.waves import dispersion, limits, spectra, synthesis

G = 9.81


@settings(max_examples=200, deadline=None)
@given(omega=st.floats(1e-3, 200.0), depth=st.floats(1e-3, 1e4))
def test_dispersion_residual(omega, depth):
    k = float(dispersion.wavenumber(omega, depth))
    assert abs(G * k * math.tanh(k * depth) - omega**2) <= 1e-12 * omega**2


def test_dispersion_vectorised_and_limits():
    w = np.linspace(0.1, 50, 400)
    h = 0.42
    k = dispersion.wavenumber(w, h)
    np.testing.assert_allclose(G * k * np.tanh(k * h), w**2, rtol=1e-13)
    # deep water: kh >> 1 gives k = w^2/g; None means deep
    np.testing.assert_allclose(dispersion.wavenumber(w, None), w**2 / G, rtol=1e-15)
    deep = dispersion.wavenumber(np.array([20.0]), 5.0)  # kh = 204
    assert deep[0] == pytest.approx(400 / G, rel=1e-14)
    # shallow water: kh << 1 gives k = w / sqrt(g h) (1 + (kh)^2/6 + ...)
    ws = np.array([1e-3, 1e-2])
    ks = dispersion.wavenumber(ws, 0.42)
    np.testing.assert_allclose(ks, ws / math.sqrt(G * 0.42), rtol=2e-5)
    deep_length = G * 1.2**2 / (2 * math.pi)
    assert dispersion.wavelength(2 * math.pi / 1.2, None) == pytest.approx(deep_length)


def test_dispersion_rejects_bad_input():
    with pytest.raises(WaveError):
        dispersion.wavenumber(-1.0, 1.0)
    with pytest.raises(WaveError):
        dispersion.wavenumber(1.0, -2.0)
    with pytest.raises(WaveError):
        dispersion.wavenumber(1.0, 0.0)


def airy(a, w, phi, h, x, z, t):
    """Textbook Airy kinematics for eta = a cos(w t - k x + phi), finite depth h."""
    k = float(dispersion.wavenumber(w, h))
    th = w * t - k * x + phi
    ch = math.cosh(k * (z + h)) / math.sinh(k * h)
    sh = math.sinh(k * (z + h)) / math.sinh(k * h)
    return (a * w * ch * np.cos(th), -a * w * sh * np.sin(th),
            -a * w**2 * ch * np.sin(th), -a * w**2 * sh * np.cos(th), a * np.cos(th))


@pytest.mark.parametrize("h, z, x", [(0.42, -0.1, 0.0), (0.42, -0.42, 0.3), (0.42, 0.0, -1.0),
                                     (3.0, -1.2, 0.0)])
def test_kinematics_match_airy_at_a_point(h, z, x):
    a, w, phi = 0.012, 5.3, 0.7
    comps = synthesis.make_components([w], [a], [phi], h)
    t = np.linspace(0, 7, 141)
    u, wv, du, dw = comps.kinematics(t, [z], x=x)
    ru, rw, rdu, rdw, reta = airy(a, w, phi, h, x, z, t)
    scale = a * w**2
    for got, ref in ((u, ru), (wv, rw), (du, rdu), (dw, rdw)):
        np.testing.assert_allclose(got[:, 0], ref, rtol=1e-12, atol=1e-13 * scale)
    np.testing.assert_allclose(comps.elevation(t, x=x), reta, rtol=1e-12, atol=1e-14)


def test_kinematics_deep_water_and_surface_consistency():
    a, w = 0.01, 6.0
    comps = synthesis.make_components([w], [a], [0.0], None)
    t = np.linspace(0, 3, 50)
    z = np.array([0.0, -0.05, -0.2])
    u, wv, du, dw = comps.kinematics(t, z)
    k = w**2 / G
    np.testing.assert_allclose(u, a * w * np.exp(k * z) * np.cos(w * t)[:, None], rtol=1e-12,
                               atol=1e-16)
    # at z = 0 the vertical velocity is d eta/dt
    np.testing.assert_allclose(wv[:, 0], -a * w * np.sin(w * t), rtol=1e-12, atol=1e-16)
    # deep-water limit of the finite-depth formulas
    deep_ish = synthesis.make_components([w], [a], [0.0], 50.0)
    np.testing.assert_allclose(deep_ish.kinematics(t, z)[0], u, rtol=1e-12, atol=1e-16)


def test_kinematics_below_the_seabed_is_an_error():
    comps = synthesis.make_components([5.0], [0.01], [0.0], 0.42)
    with pytest.raises(WaveError, match="seabed"):
        comps.kinematics([0.0], [-0.5])


def test_miche_closed_forms():
    w = 2 * math.pi / 1.2
    deep = dispersion.breaking_height(w, None)
    assert deep == pytest.approx(0.142 * G * 1.2**2 / (2 * math.pi), rel=1e-12)
    h = 0.42
    k = float(dispersion.wavenumber(w, h))
    assert dispersion.breaking_height(w, h) == pytest.approx(
        0.142 * 2 * math.pi / k * math.tanh(k * h), rel=1e-12)
    # shallow-water limit: 0.142 * 2 pi h = 0.89 h
    assert dispersion.breaking_height(1e-3, h) == pytest.approx(0.142 * 2 * math.pi * h,
                                                                rel=1e-5)


def test_breaking_sea_state_is_rejected_with_a_clear_message():
    with pytest.raises(WaveError) as info:
        limits.check(spectra.Jonswap(0.3, 1.2), depth=0.42)
    msg = str(info.value)
    assert "Hs 0.3 m exceeds the breaking limit 0.12 m at Tp 1.2 s, depth 0.42 m" in msg
    assert "Miche" in msg and "\n" not in msg
    # the ratio function does not raise, and agrees with the hand computation
    w = 2 * math.pi / 1.2
    k = float(dispersion.wavenumber(w, 0.42))
    h_max = 0.142 * 2 * math.pi / k * math.tanh(k * 0.42)
    assert limits.breaking_ratio(spectra.Jonswap(0.3, 1.2), 0.42) == pytest.approx(
        2 * 0.3 / h_max, rel=1e-12)
    assert limits.check(spectra.Jonswap(0.05, 1.2), 0.42) < 1


def test_breaking_regular_wave_is_rejected():
    w, h = 9.0, 0.42
    a_lim = 0.5 * float(dispersion.breaking_height(w, h))
    assert limits.check(spectra.RegularWave(0.99 * a_lim, w), h) == pytest.approx(0.99)
    with pytest.raises(WaveError, match="regular wave amplitude .* exceeds the breaking limit"):
        limits.check(spectra.RegularWave(1.01 * a_lim, w), h)
    assert limits.breaking_ratio(spectra.RegularWave(2 * a_lim, w), h) == pytest.approx(2.0)

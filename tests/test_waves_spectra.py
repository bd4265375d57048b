"""Spectra against closed forms written here, independently of tether_env.waves.spectra."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy import integrate
from scipy.special import gamma as gamma_fn

from tether_env.errors import WaveError
from tether_env.waves import spectra

HS, TP = 0.05, 1.2
WP = 2 * math.pi / TP


def pm_textbook(w, hs, tp):
    """Pierson-Moskowitz in Hs, Tp form (e.g. DNV-RP-C205 eq. 3.5.5.1)."""
    wp = 2 * math.pi / tp
    return 5 / 16 * hs**2 * wp**4 * w**-5 * np.exp(-5 / 4 * (wp / w) ** 4)


def jonswap_textbook(w, hs, tp, gamma, sa=0.07, sb=0.09):
    """DNV-RP-C205 JONSWAP, with the normaliser A computed here by quadrature."""
    wp = 2 * math.pi / tp

    def shape(x):
        sigma = np.where(x <= wp, sa, sb)
        return pm_textbook(x, hs, tp) * gamma ** np.exp(-0.5 * ((x - wp) / (sigma * wp)) ** 2)

    m0 = sum(integrate.quad(shape, a, b, limit=400, epsabs=0, epsrel=1e-12)[0]
             for a, b in ((0.2 * wp, wp), (wp, 3 * wp), (3 * wp, 200 * wp)))
    return shape(w) * (hs**2 / 16) / m0


def issc_textbook(w, hs, t1):
    """ISSC / Bretschneider in mean-period form with the rounded textbook constants."""
    x = w * t1 / (2 * math.pi)
    return 0.11 / (2 * math.pi) * hs**2 * t1 * x**-5 * np.exp(-0.44 * x**-4)


def moment(spec, n, lo=0.05, hi=1e5):
    f = lambda w: w**n * float(spec.density(w))  # noqa: E731
    wp = 2 * math.pi / spec.tp
    edges = [lo, 0.5 * wp, wp, 2 * wp, 10 * wp, 100 * wp, 1000 * wp, hi]
    return sum(integrate.quad(f, a, b, limit=400, epsrel=1e-11)[0]
               for a, b in zip(edges, edges[1:], strict=False))


W = np.linspace(0.3 * WP, 6 * WP, 3001)


def test_pierson_moskowitz_closed_form_and_moments():
    pm = spectra.PiersonMoskowitz(HS, TP)
    np.testing.assert_allclose(pm.density(W), pm_textbook(W, HS, TP), rtol=1e-12)
    assert moment(pm, 0) == pytest.approx(HS**2 / 16, rel=1e-6)
    fine = np.linspace(0.9 * WP, 1.1 * WP, 20001)
    assert fine[np.argmax(pm.density(fine))] == pytest.approx(WP, rel=1e-4)
    assert pm.density(np.array([0.0, -1.0])).tolist() == [0.0, 0.0]


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_matches_textbook_with_own_normalisation(gamma):
    js = spectra.Jonswap(HS, TP, gamma)
    np.testing.assert_allclose(js.density(W), jonswap_textbook(W, HS, TP, gamma), rtol=1e-7)
    assert moment(js, 0) == pytest.approx(HS**2 / 16, rel=1e-6)
    # DNV's approximation of the normaliser, A = 1 - 0.287 ln(gamma), to about 1 %
    c = spectra.jonswap_normalisation(gamma, 0.07, 0.09)
    assert c == pytest.approx(1 - 0.287 * math.log(gamma), rel=0.02)


def test_jonswap_gamma_one_is_pierson_moskowitz():
    np.testing.assert_array_equal(spectra.Jonswap(HS, TP, 1.0).density(W),
                                  spectra.PiersonMoskowitz(HS, TP).density(W))


def test_jonswap_peak_and_enhancement_at_peak():
    js = spectra.Jonswap(HS, TP, 3.3)
    ratio = js.density(np.array([WP]))[0] / spectra.PiersonMoskowitz(HS, TP).density(
        np.array([WP]))[0]
    assert ratio == pytest.approx(3.3 * spectra.jonswap_normalisation(3.3, 0.07, 0.09),
                                  rel=1e-12)


def test_bretschneider_mean_period_form():
    t1 = 1.0
    br = spectra.Bretschneider.from_mean_period(HS, t1)
    # Tp / T1 = (5/4)^(1/4) Gamma(3/4) for the PM shape (derived by hand, not via the code)
    assert br.tp == pytest.approx(t1 * 1.25**0.25 * gamma_fn(0.75), rel=1e-12)
    assert 2 * math.pi * moment(br, 0) / moment(br, 1) == pytest.approx(t1, rel=1e-6)
    assert moment(br, 0) == pytest.approx(HS**2 / 16, rel=1e-6)
    w = np.linspace(0.5 * 2 * math.pi / br.tp, 3 * 2 * math.pi / br.tp, 500)
    # exact T1 form: S = A Hs^2 T1/(2 pi) x^-5 exp(-B x^-4), x = w T1/(2 pi), with
    # A = 5/(16 c^4), B = 5/(4 c^4), c = Tp/T1 (textbook rounding: A = 0.11, B = 0.44)
    c4 = (1.25**0.25 * gamma_fn(0.75)) ** 4
    x = w * t1 / (2 * math.pi)
    exact = 5 / (16 * c4) * HS**2 * t1 / (2 * math.pi) * x**-5 * np.exp(-5 / (4 * c4) * x**-4)
    np.testing.assert_allclose(br.density(w), exact, rtol=1e-12)
    ref = issc_textbook(w, HS, t1)
    big = ref > 0.05 * ref.max()
    np.testing.assert_allclose(br.density(w)[big], ref[big], rtol=0.05)
    by_name = spectra.from_name("issc", hs=HS, t1=t1)
    np.testing.assert_allclose(by_name.density(w), br.density(w), rtol=1e-14)


def test_regular_wave_energy_equivalent():
    reg = spectra.RegularWave.from_hs_tp(0.04, 1.0)
    assert reg.amplitude == pytest.approx(0.04 / (2 * math.sqrt(2)))
    assert reg.hs == pytest.approx(0.04)
    assert reg.tp == pytest.approx(1.0)


def _pm_table_hz():
    f = np.linspace(0.05, 5.0, 2000)
    return f, 2 * math.pi * pm_textbook(2 * math.pi * f, HS, TP)  # S_f = 2 pi S_w


def test_table_csv_in_rad_and_hz(tmp_path):
    f, sf = _pm_table_hz()
    p_hz = tmp_path / "hz.csv"
    p_hz.write_text("# PM in Hz\nfrequency,S\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in
                                                           zip(f, sf, strict=True)))
    w = 2 * math.pi * f
    p_w = tmp_path / "w.csv"
    p_w.write_text("omega,S\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in
                                          zip(w, pm_textbook(w, HS, TP), strict=True)))
    for path in (p_hz, p_w):
        tab = spectra.from_name("table", path=path)
        assert tab.hs == pytest.approx(HS, rel=1e-3)
        assert tab.tp == pytest.approx(TP, rel=5e-3)
        ref = pm_textbook(W[::50], HS, TP)
        np.testing.assert_allclose(tab.density(W[::50]), ref, rtol=1e-3, atol=1e-3 * ref.max())


def test_table_from_wavespectra_like_dataarray():
    f, sf = _pm_table_hz()
    dirs = np.arange(0.0, 360.0, 15.0)
    spread = np.cos(np.radians(dirs - 90) / 2) ** 10
    spread /= spread.sum() * 15.0  # per degree, integrates to 1
    efth = xr.DataArray(sf[:, None] * spread[None, :], dims=("freq", "dir"),
                        coords={"freq": f, "dir": dirs}, attrs={"units": "m^2/Hz/deg"})
    tab = spectra.TabulatedSpectrum.from_dataarray(efth)
    assert tab.hs == pytest.approx(HS, rel=1e-3)
    oned = spectra.TabulatedSpectrum.from_dataarray(xr.DataArray(sf, dims="freq",
                                                                 coords={"freq": f}))
    np.testing.assert_allclose(oned.values, tab.values, rtol=1e-12, atol=1e-30)
    np.testing.assert_allclose(oned.omega, 2 * math.pi * f)


@pytest.mark.parametrize("content, words", [
    ("omega,S\n1,0.1\n2,x\n3,0.1\n", "non-numeric"),
    ("omega,S\n1,0.1\n2\n3,0.1\n", "columns"),
    ("w,S\n1,0.1\n2,0.2\n3,0.1\n", "omega"),
    ("omega,S\n3,0.1\n2,0.2\n1,0.1\n", "increasing"),
    ("omega,S\n1,-0.1\n2,0.2\n3,0.1\n", ">= 0"),
])
def test_malformed_tables_are_wave_errors(tmp_path, content, words):
    p = tmp_path / "bad.csv"
    p.write_text(content)
    with pytest.raises(WaveError, match=words):
        spectra.TabulatedSpectrum.from_csv(p)


def test_missing_table_file():
    with pytest.raises(WaveError, match="cannot read"):
        spectra.TabulatedSpectrum.from_csv("/nonexistent/spec.csv")


@pytest.mark.parametrize("build", [
    lambda: spectra.PiersonMoskowitz(-0.1, 1.0),
    lambda: spectra.PiersonMoskowitz(0.1, 0.0),
    lambda: spectra.Jonswap(0.1, -1.0),
    lambda: spectra.Jonswap(0.1, 1.0, gamma=0.5),
    lambda: spectra.Jonswap(0.1, float("nan")),
    lambda: spectra.RegularWave(0.01, 0.0),
    lambda: spectra.from_name("nope", hs=1, tp=1),
    lambda: spectra.from_name("pm", hs=1),
    lambda: spectra.from_name("bretschneider", hs=1, tp=1, t1=1),
])
def test_bad_parameters_raise_wave_error(build):
    with pytest.raises(WaveError):
        build()


def test_record_peak_period_of_a_sinusoid():
    dt, period = 0.02, 1.37
    t = np.arange(90_000) * dt
    eta = 0.01 * np.cos(2 * math.pi * t / period + 0.3)
    assert spectra.record_peak_period(eta, dt) == pytest.approx(period, rel=2e-3)
    w, s = spectra.welch_spectrum(eta, dt)
    assert integrate.trapezoid(s, w) == pytest.approx(0.01**2 / 2, rel=1e-2)

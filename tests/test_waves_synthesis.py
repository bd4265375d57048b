"""Random-phase synthesis: statistics of long records, seeding, moments, records, ramp."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy import integrate, signal

from tether_env.errors import WaveError
from tether_env.waves import dispersion, spectra, synthesis

HS, TP, DURATION, DT = 0.05, 1.2, 1800.0, 0.03
T = np.arange(int(DURATION / DT) + 1) * DT


def jonswap_textbook(w, hs, tp, gamma, sa=0.07, sb=0.09):
    """Unnormalised-then-normalised JONSWAP written out here (see test_waves_spectra)."""
    wp = 2 * math.pi / tp

    def shape(x):
        x = np.asarray(x, dtype=float)
        sigma = np.where(x <= wp, sa, sb)
        pm = 5 / 16 * hs**2 * wp**4 * x**-5 * np.exp(-1.25 * (wp / x) ** 4)
        return pm * gamma ** np.exp(-0.5 * ((x - wp) / (sigma * wp)) ** 2)

    m0 = sum(integrate.quad(shape, a, b, limit=400, epsrel=1e-12)[0]
             for a, b in ((0.2 * wp, wp), (wp, 3 * wp), (3 * wp, 1000 * wp)))
    return shape(w) * (hs**2 / 16) / m0


def test_jonswap_record_hs_and_tp():
    comps = synthesis.synthesise(spectra.Jonswap(HS, TP, 3.3), np.random.default_rng(1234))
    eta = comps.elevation(T)
    hs = 4 * np.std(eta)
    tp = spectra.record_peak_period(eta, DT)
    print(f"JONSWAP: Hs {hs:.5f} m ({100 * (hs / HS - 1):+.2f} %), "
          f"Tp {tp:.4f} s ({100 * (tp / TP - 1):+.2f} %)")
    assert hs == pytest.approx(HS, rel=0.03)
    assert tp == pytest.approx(TP, rel=0.05)


def test_jonswap_tp_estimate_is_robust_over_seeds():
    errors = []
    for seed in range(8):
        comps = synthesis.synthesise(spectra.Jonswap(HS, TP, 3.3), np.random.default_rng(seed))
        errors.append(spectra.record_peak_period(comps.elevation(T), DT) / TP - 1)
    assert max(abs(e) for e in errors) < 0.05


def test_pierson_moskowitz_record_hs():
    comps = synthesis.synthesise(spectra.PiersonMoskowitz(HS, TP), np.random.default_rng(99))
    eta = comps.elevation(T)
    hs = 4 * np.std(eta)
    tp = spectra.record_peak_period(eta, DT)
    print(f"PM: Hs {hs:.5f} m ({100 * (hs / HS - 1):+.2f} %), "
          f"Tp {tp:.4f} s ({100 * (tp / TP - 1):+.2f} %)")
    assert hs == pytest.approx(HS, rel=0.03)
    assert tp == pytest.approx(TP, rel=0.15)  # broad peak: reported, only loosely bounded


def test_same_seed_identical_different_seed_different():
    spec = spectra.Jonswap(HS, TP)
    a = synthesis.synthesise(spec, np.random.default_rng(7)).elevation(T[:5000])
    b = synthesis.synthesise(spec, np.random.default_rng(7)).elevation(T[:5000])
    c = synthesis.synthesise(spec, np.random.default_rng(8)).elevation(T[:5000])
    np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(a - c)) > 0.1 * HS


def test_global_rng_is_not_used():
    np.random.seed(0)
    before = np.random.get_state()[1].copy()
    synthesis.synthesise(spectra.Jonswap(HS, TP), np.random.default_rng(1), rayleigh=True)
    np.testing.assert_array_equal(np.random.get_state()[1], before)
    with pytest.raises(WaveError, match="Generator"):
        synthesis.synthesise(spectra.Jonswap(HS, TP), 5)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
@pytest.mark.parametrize("jitter", [True, False])
def test_discrete_m0_and_amplitudes_follow_the_closed_form(gamma, jitter):
    comps = synthesis.synthesise(spectra.Jonswap(HS, TP, gamma), np.random.default_rng(3),
                                 jitter=jitter)
    m0 = 0.5 * np.sum(comps.amplitude**2)
    assert m0 == pytest.approx(HS**2 / 16, rel=1e-12)
    dw = np.diff(synthesis.spectral_band(spectra.Jonswap(HS, TP, gamma)))[0] / comps.n
    raw = jonswap_textbook(comps.omega, HS, TP, gamma) * dw  # a_i^2/2 before renormalising
    # all but 0.2 % of m0 lies in the band; jittered Riemann sums scatter a little more
    assert raw.sum() == pytest.approx(HS**2 / 16, rel=0.01 if jitter else 0.005)
    np.testing.assert_allclose(comps.amplitude**2 / 2, raw * (HS**2 / 16) / raw.sum(),
                               rtol=1e-9)


def test_jitter_places_one_frequency_per_bin_and_breaks_repetition():
    spec = spectra.Jonswap(HS, TP)
    lo, hi = synthesis.spectral_band(spec)
    n = 100
    dw = (hi - lo) / n
    plain = synthesis.synthesise(spec, np.random.default_rng(5), n, jitter=False)
    np.testing.assert_allclose(plain.omega, lo + (np.arange(n) + 0.5) * dw, rtol=1e-13)
    jit = synthesis.synthesise(spec, np.random.default_rng(5), n)
    bins = np.floor((jit.omega - lo) / dw).astype(int)
    np.testing.assert_array_equal(bins, np.arange(n))
    assert np.max(np.abs(jit.omega - plain.omega)) > 0.1 * dw
    # evenly spaced components repeat their envelope after 2 pi/dw (all phases advance by
    # 2 pi i plus one common angle); jittered ones do not
    period = 2 * math.pi / dw
    t = np.arange(0, 200, 0.05)
    corr = {}
    for name, comps in (("plain", plain), ("jitter", jit)):
        env1 = np.abs(signal.hilbert(comps.elevation(t)))
        env2 = np.abs(signal.hilbert(comps.elevation(t + period)))
        corr[name] = np.corrcoef(env1[200:-200], env2[200:-200])[0, 1]
    assert corr["plain"] > 0.999
    assert abs(corr["jitter"]) < 0.5


def test_rayleigh_amplitudes():
    spec = spectra.Jonswap(HS, TP)
    det = synthesis.synthesise(spec, np.random.default_rng(11), 4000, jitter=False)
    ray = synthesis.synthesise(spec, np.random.default_rng(11), 4000, jitter=False,
                               rayleigh=True)
    np.testing.assert_array_equal(det.omega, ray.omega)
    ratio = ray.amplitude / det.amplitude  # Rayleigh with E[ratio^2] = 1
    assert np.mean(ratio**2) == pytest.approx(1.0, abs=0.08)
    assert np.mean(ratio) == pytest.approx(math.sqrt(math.pi) / 2, abs=0.03)
    assert np.std(ratio) > 0.3


def test_regular_component_and_depth():
    comps = synthesis.regular_components(0.02, 9.0, 0.42)
    assert comps.n == 1 and comps.phase[0] == 0.0
    assert comps.wavenumber[0] == pytest.approx(float(dispersion.wavenumber(9.0, 0.42)))
    t = np.linspace(0, 30, 3001)
    np.testing.assert_allclose(comps.elevation(t), 0.02 * np.cos(9.0 * t), rtol=1e-13,
                               atol=1e-13 * 0.02)
    reg = synthesis.synthesise(spectra.RegularWave(0.02, 9.0), np.random.default_rng(0))
    assert reg.n == 1 and reg.phase[0] == 0.0


def test_long_uniform_grid_matches_direct_sum():
    comps = synthesis.synthesise(spectra.Jonswap(HS, TP), np.random.default_rng(2), 64)
    t = 1000.0 + np.arange(9000) * 0.01  # long enough for the block path
    ref = np.cos(np.multiply.outer(t, comps.omega) + comps.phase) @ comps.amplitude
    # both sides round w t (~3e4 rad) differently: ~1e-12 rad of phase per component
    np.testing.assert_allclose(comps.elevation(t), ref, rtol=0, atol=1e-11 * HS)


def test_ramp_factor():
    r = synthesis.ramp_factor(np.array([-1.0, 0.0, 2.5, 5.0, 7.5, 10.0, 50.0]), 10.0)
    np.testing.assert_allclose(r, [0, 0, 0.5 * (1 - math.cos(math.pi / 4)), 0.5,
                                   0.5 * (1 - math.cos(3 * math.pi / 4)), 1, 1], atol=1e-15)
    assert synthesis.ramp_factor(3.0, 0.0) == 1.0
    with pytest.raises(WaveError):
        synthesis.ramp_factor(1.0, -1.0)


def _record():
    dt = 0.04
    t = 12.0 + np.arange(2999) * dt  # odd: no Nyquist term
    rng = np.random.default_rng(0)
    eta = 0.003 + 0.01 * np.cos(5.0 * t + 0.2) + 0.004 * np.sin(7.7 * t) + \
        0.001 * rng.standard_normal(t.size)
    return t, eta


def test_record_replay_reproduces_the_record(tmp_path):
    t, eta = _record()
    comps = synthesis.components_from_record(t, eta, 0.42)
    rel_t = t - t[0]
    np.testing.assert_allclose(comps.elevation(rel_t), eta - eta.mean(), rtol=0, atol=1e-12)
    assert comps.m0 == pytest.approx(np.var(eta), rel=1e-10)  # Parseval
    path = tmp_path / "rec.csv"
    path.write_text("t,eta\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in
                                         zip(t, eta, strict=True)))
    t2, eta2 = synthesis.read_record(path)
    np.testing.assert_array_equal(eta2, eta)
    nc = tmp_path / "rec.nc"
    xr.Dataset({"eta": ("time", eta)}, coords={"time": t}).to_netcdf(nc, engine="scipy")
    t3, eta3 = synthesis.read_record(nc)
    np.testing.assert_array_equal(eta3, eta)
    np.testing.assert_array_equal(t3, t)


@pytest.mark.parametrize("content, words", [
    ("t,eta\n0,1\n0.1,2\n0.3,1\n0.4,1\n0.5,1\n0.6,1\n0.7,1\n0.8,1\n", "uniformly"),
    ("time,eta\n0,1\n0.1,2\n", "columns 't'"),
    ("t,eta\n0,1\n", "at least 8"),
    ("t,eta\n0,1\n0.1,nope\n", "non-numeric"),
])
def test_malformed_records(tmp_path, content, words):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(WaveError, match=words):
        synthesis.components_from_record(*synthesis.read_record(path))


def test_malformed_netcdf_record(tmp_path):
    path = tmp_path / "bad.nc"
    path.write_bytes(b"not a netcdf file at all")
    with pytest.raises(WaveError, match="NetCDF"):
        synthesis.read_record(path)
    good = tmp_path / "novar.nc"
    xr.Dataset({"h": ("time", np.zeros(10))}, coords={"time": np.arange(10.0)}).to_netcdf(
        good, engine="scipy")
    with pytest.raises(WaveError, match="'eta'"):
        synthesis.read_record(good)


def test_component_validation():
    with pytest.raises(WaveError):
        synthesis.WaveComponents(np.array([1.0]), np.array([-1.0]), np.array([0.0]),
                                 np.array([0.1]))
    with pytest.raises(WaveError):
        synthesis.WaveComponents(np.array([1.0, 2.0]), np.array([1.0]), np.array([0.0]),
                                 np.array([0.1]))
    comps = synthesis.regular_components(0.01, 5.0)
    with pytest.raises(ValueError):
        comps.omega[0] = 3.0  # read-only

"""Irregular seas: the cross-spectral response function of a small-amplitude run against
the linear frequency-domain RAO (physics.md sections 7-8), the spectral bookkeeping against
closed forms, and the command line."""

import json

import numpy as np
import pytest

from tests.conftest import run_cli
from tether_env.analysis import spectral
from tether_env.config.floater import load_floater
from tether_env.dynamics.model import build_model
from tether_env.experiments.irregular import analyse_irregular, run_irregular
from tether_env.waves.spectra import Jonswap

CHECKED = ("pitch", "surge", "tether_angle", "tension")


@pytest.fixture(scope="module")
def small_sea():
    """Hs 5 mm (1 m at full scale), peak at the pitch resonance: a linear regime."""
    cfg = load_floater("spm")
    model = build_model(cfg)
    run = run_irregular(cfg, Jonswap(0.005, 1.2), duration=1800, seeds=(0, 1, 2, 3),
                        model=model, n_components=800)
    return run, analyse_irregular(run, segment_duration=200)


@pytest.mark.parametrize("channel", CHECKED)
def test_cross_spectral_rao_matches_the_linear_rao_where_coherent(small_sea, channel):
    _, res = small_sea
    r = res["spectral_rao"][channel]
    dev, bins = spectral.rao_agreement(r["magnitude"], r["coherence"], r["linear"],
                                       coherence_min=0.95)
    assert bins >= 100
    assert dev < 0.10, (channel, dev)
    # the coherent band covers the wave band, the pitch resonance included
    w = np.asarray(r["omega"])[np.asarray(r["coherence"]) > 0.95]
    assert w.min() < 4.0 and w.max() > 8.0


def test_coherence_is_low_where_the_sea_has_no_energy(small_sea):
    _, res = small_sea
    r = res["spectral_rao"]["pitch"]
    w, c = np.asarray(r["omega"]), np.asarray(r["coherence"])
    assert np.nanmedian(c[w < 2.5]) < 0.5  # below the synthesis band: noise over noise


def test_pitch_variance_is_the_integral_of_its_spectrum(small_sea):
    """Parseval: std^2 of the record equals int S dw (Welch density per rad/s)."""
    _, res = small_sea
    s = res["spectra"]
    var = spectral.band_energy(s["omega"], s["pitch"], 0.0, np.inf)
    assert var == pytest.approx(res["statistics"]["pitch"]["std"] ** 2, rel=0.05)
    hs = 4 * np.sqrt(spectral.band_energy(s["omega"], s["wave"], 0.0, np.inf))
    assert hs == pytest.approx(0.005, rel=0.05)


def test_linear_band_energy_predicted_in_a_linear_sea(small_sea):
    """With the sea at the pitch resonance the band [0.8, 1.2] w1 holds most of the pitch
    energy, and the linear prediction int |H|^2 S dw accounts for it."""
    _, res = small_sea
    sb = res["subharmonic_band"]
    assert sb["fraction_of_pitch_energy"] > 0.8
    assert sb["ratio"] == pytest.approx(1.0, abs=0.05)


def test_statistics_and_events(small_sea):
    run, res = small_sea
    st = res["statistics"]
    assert st["tension"]["min"] > 0 and st["tension"]["slack_events"] == 0
    assert st["tension"]["mean"] == pytest.approx(run.model.params[23], rel=0.01)  # T_eq
    for ch in ("pitch", "surge", "heave", "tether_angle", "tension"):
        s = st[ch]
        assert s["significant"] == pytest.approx(2 * s["std"])
        assert s["min"] <= s["mean"] <= s["max"]


def test_cross_spectra_of_a_known_linear_filter():
    """y = 3 x(t - tau) + noise: |H| = 3, phase -w tau (package convention: arg Q = w tau
    lag), coherence = S_signal / (S_signal + S_noise)."""
    rng = np.random.default_rng(0)
    dt, n, lag = 0.01, 2**16, 7
    x = rng.standard_normal(n)
    y = 3 * np.roll(x, lag) + rng.standard_normal(n)
    cs = spectral.cross_spectra(x, y[None], dt, segment_duration=5.0)
    sel = (cs.omega > 1) & (cs.omega < 100)
    h = cs.transfer[0, sel]
    assert np.allclose(np.abs(h), 3, rtol=0.05)
    assert np.allclose(np.angle(h * np.exp(-1j * cs.omega[sel] * lag * dt)), 0, atol=0.05)
    assert np.allclose(cs.coherence[0, sel], 0.9, atol=0.03)


def test_irregular_cli_json(tmp_path):
    png = tmp_path / "irr.png"
    proc = run_cli("irregular", "spm", "--spectrum", "jonswap", "--hs", "0.005", "--tp", "1.2",
                   "--duration", "400", "--seed", "3", "--json", "--plot", str(png))
    out = json.loads(proc.stdout)
    for ch in ("pitch", "surge", "heave", "tether_angle", "tension"):
        assert set(out["statistics"][ch]) >= {"mean", "std", "significant", "max", "min"}
        r = out["spectral_rao"][ch]
        assert len(r["omega"]) == len(r["magnitude"]) == len(r["coherence"]) > 10
    assert set(out["subharmonic_band"]) >= {"band", "energy", "linear_prediction"}
    assert out["seeds"] == [3] and out["units"]["omega"] == "rad/s"
    assert png.stat().st_size > 20_000
    assert "irregular run" in proc.stderr  # progress bar on stderr


@pytest.mark.parametrize("bad", [["--hs", "0.2", "--tp", "0.6"],  # breaks
                                 ["--hs", "0.01"],  # jonswap needs --tp
                                 ["--hs", "0.01", "--tp", "1", "--discard", "500"]])
def test_irregular_cli_bad_input_exits_2(bad):
    proc = run_cli("irregular", "spm", "--spectrum", "jonswap", "--duration", "300", *bad,
                   check=False)
    assert proc.returncode == 2, proc.stderr
    assert "tether-env: error:" in proc.stderr and proc.stdout == ""

"""Regular-wave sweeps: case construction, equivalence with run_regular, the shape of the
paper's findings (physics.md 6.1) and the command line."""

import json

import numpy as np
import pytest
from scipy.optimize import brentq

from tests.conftest import run_cli
from tether_env.config.floater import load_floater
from tether_env.dynamics.model import build_model
from tether_env.errors import WaveError
from tether_env.experiments import sweep as S
from tether_env.experiments.paper_cases import SPM
from tether_env.experiments.regular import RegularCase, run_regular


@pytest.fixture(scope="module")
def spm():
    return load_floater("spm")


def test_grid_amplitude_is_half_the_steepness_times_the_finite_depth_wavelength(spm):
    cases = S.grid_cases(spm, [3.0, 6.0, 9.6], 0.05)
    h, g = spm.water_depth, spm.g
    for c in cases:
        k = brentq(lambda k, w=c.omega: g * k * np.tanh(k * h) - w**2, 1e-6, 1e3)
        assert c.amplitude == pytest.approx(0.05 * np.pi / k, rel=1e-6)


def test_grid_beyond_the_breaking_limit_is_refused(spm):
    with pytest.raises(WaveError):
        S.grid_cases(spm, [9.6], 0.15)  # Miche: H/L <= 0.142 tanh(kh)


def test_sweep_equals_run_regular(spm):
    cases = [RegularCase(4.8, 0.01, name="a"), RegularCase(9.6, 0.03, name="b")]
    model = build_model(spm)
    a = S.run_cases(spm, cases, duration=60, seed=3, model=model)
    b = run_regular(spm, cases, duration=60, seed=3, model=model)
    for ra, rb in zip(a, b, strict=True):
        for ch in ("pitch", "tension"):
            assert ra.channels[ch] == pytest.approx(rb.channels[ch], rel=1e-12)


@pytest.fixture(scope="module")
def paper_sweep(spm):
    """The test table plus a grid across the tongue at the SPM_03 steepness (0.09)."""
    cases = sorted(list(SPM) + S.grid_cases(spm, np.arange(8.8, 10.41, 0.2), 0.09),
                   key=lambda c: c.omega)
    res = S.run_sweep(spm, cases, ("full", "lm"), duration=300)
    return {ab: S.normalised(r, spm) for ab, r in res.items()}, build_model(spm)


def test_harmonic_pitch_peak_near_5_rad_s(paper_sweep):
    """physics.md 6.1: harmonic pitch (/ka) peaks near 5 rad/s (the pitch resonance)."""
    d, _ = paper_sweep
    full = d["full"]
    w_peak = full["omega"][np.argmax(full["pitch"]["harmonic"])]
    assert 4.5 <= w_peak <= 5.2


def test_subharmonic_pseudo_rao_only_around_twice_the_natural_frequency(paper_sweep):
    d, model = paper_sweep
    full = d["full"]
    w, sub = full["omega"], full["pitch"]["subharmonic"]
    harm = full["pitch"]["harmonic"]
    near = np.abs(w / (2 * model.pitch_frequency) - 1) < 0.06
    assert np.any((sub > harm) & near)  # sub-harmonic above harmonic somewhere in the tongue
    assert np.all(sub[~near] < 0.01 * harm[~near]), w[~near][sub[~near] >= 0.01 * harm[~near]]


def test_linear_mooring_has_no_subharmonic(paper_sweep):
    """physics.md sec. 5: only the tension-motion coupling produces sub-harmonic pitch."""
    d, _ = paper_sweep
    full, lm = d["full"], d["lm"]
    assert np.max(lm["pitch"]["subharmonic"]) < 0.01 * np.max(full["pitch"]["subharmonic"])


def test_sweep_cli_json_plot_and_progress(tmp_path):
    png = tmp_path / "sweep.png"
    proc = run_cli("sweep", "spm", "--grid", "4.8:9.6:4.8", "--steepness", "0.03",
                   "--duration", "40", "--ablations", "nc", "--json", "--plot", str(png))
    out = json.loads(proc.stdout)
    assert len(out["runs"]) == 4 and {r["model"] for r in out["runs"]} == {"full", "nc"}
    for r in out["runs"]:
        assert set(r["channels"]["pitch"]) >= {"mean", "harmonic", "subharmonic",
                                               "second_harmonic"}
        assert "units" in r
    assert "sweep" in proc.stderr  # progress bar
    assert png.stat().st_size > 20_000


@pytest.mark.parametrize("bad", [[], ["--grid", "4:9:1"], ["--cases", "paper", "--steepness",
                                                            "0.05"],
                                 ["--grid", "9.4:9.6:0.2", "--steepness", "0.2"],
                                 ["--cases", "paper", "--ablations", "xx"]])
def test_sweep_cli_bad_input_exits_2(bad):
    proc = run_cli("sweep", "spm", "--duration", "20", *bad, check=False)
    assert proc.returncode == 2, proc.stderr
    assert "tether-env: error:" in proc.stderr and proc.stdout == ""

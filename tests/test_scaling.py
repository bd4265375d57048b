"""Froude scaling (tether_env.config.scaling, hydro.scaling, `tether-env scale`): a scaled
floater must behave as the model in non-dimensional form (issue 15 item 6)."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from tether_env.cli.scale import scale_files
from tether_env.config.floater import load_floater
from tether_env.experiments.decay import run_decay
from tether_env.experiments.regular import RegularCase, run_regular
from tether_env.hydro import database

S = 200.0  # SPM is a 1/200 model: prototype scale


@pytest.fixture(scope="module")
def scaled(tmp_path_factory):
    out = tmp_path_factory.mktemp("scaled")
    info = scale_files("spm", S, out)
    return load_floater("spm"), load_floater(info["config"])


def test_the_database_entries_scale_with_their_units(scaled):
    model, proto = scaled
    a, b = database.load_for(model), database.load_for(proto)
    np.testing.assert_allclose(b.omega, a.omega / math.sqrt(S), rtol=1e-12)
    # dimensionless forms (rho, g kept): A_ij / (rho L^(3 + r_i + r_j)), B_ij / (rho
    # L^(2.5 + r_i + r_j) g^0.5), X_i / (rho g L^(2 + r_i)) are the same at both scales
    r = np.array([0, 0, 1])
    pair = r[:, None] + r[None, :]
    np.testing.assert_allclose(b.added_mass / S ** (3 + pair), a.added_mass, rtol=1e-12)
    np.testing.assert_allclose(b.radiation_damping / S ** (2.5 + pair), a.radiation_damping,
                               rtol=1e-12)
    np.testing.assert_allclose(b.excitation / S ** (2 + r), a.excitation, rtol=1e-12)
    # the heave stiffness over rho g A_w (the mesh's polygon against the circle) is kept:
    # the waterplane area scales as L^2
    np.testing.assert_allclose(b.hydrostatic_stiffness / S ** (2 + pair),
                               a.hydrostatic_stiffness, rtol=1e-12)
    assert (b.hydrostatic_stiffness[1, 1] / proto.waterplane_area
            == pytest.approx(a.hydrostatic_stiffness[1, 1] / model.waterplane_area, rel=1e-12))
    assert proto.displacement == pytest.approx(model.displacement * S ** 3, rel=1e-12)
    assert proto.windage.area == pytest.approx(model.windage.area * S ** 2, rel=1e-12)
    assert proto.windage.gust_length == pytest.approx(model.windage.gust_length * S, rel=1e-12)
    assert ((proto.buoyancy - proto.weight) / proto.tether.pretension
            == pytest.approx((model.buoyancy - model.weight) / model.tether.pretension, rel=1e-12))


def test_a_scaled_decay_has_the_froude_frequency_and_the_same_damping(scaled):
    model, proto = scaled
    a = run_decay(model, pitch=0.05, duration=20.0)
    b = run_decay(proto, pitch=0.05, duration=20.0 * math.sqrt(S))
    assert b.decay.frequency * math.sqrt(S) == pytest.approx(a.decay.frequency, rel=0.01)
    assert b.decay.damping_ratio == pytest.approx(a.decay.damping_ratio, rel=0.01)
    assert b.linear_frequency * math.sqrt(S) == pytest.approx(a.linear_frequency, rel=1e-6)


@pytest.mark.parametrize("omega, amplitude", [(6.0, 0.02), (9.64, 0.0344)])
def test_a_scaled_regular_wave_response_is_the_models(scaled, omega, amplitude):
    """Off the tongue (6 rad/s) and at the paper's SPM_01 condition (9.64 rad/s, 3.44 cm):
    pitch amplitudes in rad and surge amplitudes over the scale are the model's."""
    model, proto = scaled
    t = math.sqrt(S)
    (a,) = run_regular(model, [RegularCase(omega, amplitude)], duration=60.0, ramp=5.0)
    (b,) = run_regular(proto, [RegularCase(omega / t, amplitude * S)], duration=60.0 * t,
                       ramp=5.0 * t)
    for order in ("harmonic", "subharmonic"):
        pa, pb = a.channels["pitch"][order], b.channels["pitch"][order]
        assert pb == pytest.approx(pa, rel=0.01, abs=1e-4 * a.channels["pitch"]["harmonic"])
    sa, sb = a.channels["surge"]["harmonic"], b.channels["surge"]["harmonic"] / S
    assert sb == pytest.approx(sa, rel=0.01)
    ta, tb = a.channels["tension"]["harmonic"], b.channels["tension"]["harmonic"] / S ** 3
    assert tb == pytest.approx(ta, rel=0.01)


def test_the_cli_rejects_bad_factors_with_status_2(tmp_path):
    for factor in ("0", "-3", "nan", "1e9"):
        p = subprocess.run([sys.executable, "-m", "tether_env.cli.main", "scale", "spm",
                            "--factor", factor, "--out", str(tmp_path)],
                           capture_output=True, text=True)
        assert p.returncode == 2, p.stderr
        assert "factor" in p.stderr and "Traceback" not in p.stderr

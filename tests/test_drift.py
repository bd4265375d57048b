"""Mean and slow-drift wave forces: Newman's synthesis against its identities, the spectral
sum, the far-field coefficient against the closed form of a vertical cylinder, and the
default (off) leaving the tables as they were."""

import numpy as np
import pytest
from scipy.special import h1vp, jvp

from tether_env.config.floater import load_floater
from tether_env.dynamics.forcing import wave_forcing
from tether_env.dynamics.model import build_model
from tether_env.errors import WaveError
from tether_env.hydro import database
from tether_env.hydro import drift as hdrift
from tether_env.waves.drift import mean_force, newman_series
from tether_env.waves.spectra import Jonswap
from tether_env.waves.synthesis import (
    make_components,
    regular_components,
    spectral_band,
    synthesise,
)

RHO, G = 1000.0, 9.81


def _line(series, dt, omega):
    """Amplitude of the cos/sin projection of `series` at `omega` (rad/s)."""
    t = np.arange(series.size) * dt
    return abs(2 * np.mean(series * np.exp(1j * omega * t)))


def test_two_components_only_difference_frequency():
    w1, w2, a1, a2, d1, d2 = 6.0, 7.0, 0.02, 0.015, 3.0, 5.0
    comps = make_components([w1, w2], [a1, a2], [0.3, -1.1])
    dt, n = 0.01, 2 * 628 * 100  # a whole number of periods of 2 pi (all lines periodic)
    t = np.arange(n) * dt * (2 * np.pi / 6.28)
    dt = t[1]
    f = newman_series(comps, [d1, d2], t)
    assert np.mean(f) == pytest.approx(d1 * a1**2 + d2 * a2**2, rel=1e-12)
    assert mean_force(comps, [d1, d2]) == pytest.approx(d1 * a1**2 + d2 * a2**2, rel=1e-15)
    dw = w2 - w1
    assert _line(f, dt, dw) == pytest.approx(2 * a1 * a2 * np.sqrt(d1 * d2), rel=1e-9)
    scale = a1 * a2 * np.sqrt(d1 * d2)
    for w in (w1, w2, w1 + w2, 2 * w1, 2 * w2, 2 * dw, 0.5 * dw):
        assert _line(f, dt, w) < 1e-9 * scale, w
    # Newman's square 2 [sum a sqrt(D) cos]^2 is this plus its sum-frequency part only
    full = 2 * (a1 * np.sqrt(d1) * np.cos(w1 * t + 0.3)
                + a2 * np.sqrt(d2) * np.cos(w2 * t - 1.1)) ** 2
    rest = full - f
    assert abs(np.mean(rest)) < 1e-9 * scale and _line(rest, dt, dw) < 1e-9 * scale
    assert _line(rest, dt, w1 + w2) == pytest.approx(2 * scale, rel=1e-9)


def test_regular_wave_is_steady_and_signs_keep_the_mean():
    comps = regular_components(0.03, 5.0)
    t = np.linspace(0, 20, 4001)
    assert np.allclose(newman_series(comps, [7.0], t), 7.0 * 0.03**2, rtol=1e-12)
    mixed = make_components([4.0, 5.0, 6.5], [0.01, 0.02, 0.015], [0.0, 1.0, 2.0])
    t = np.arange(200_000) * (2 * np.pi / 0.5) / 200_000  # periods of every difference
    f = newman_series(mixed, [2.0, -3.0, 4.0], t)
    assert np.mean(f) == pytest.approx(mean_force(mixed, [2.0, -3.0, 4.0]), rel=1e-9)


def test_irregular_mean_matches_spectral_sum():
    sea = Jonswap(hs=0.05, tp=1.0, gamma=3.3)
    d = lambda w: 0.5 * w**2  # noqa: E731 - a smooth coefficient, N/m^2
    # the synthesis holds the spectrum over its band, renormalised to the full m0
    lo, hi = spectral_band(sea)
    w = np.linspace(lo, hi, 20000)
    m0 = (sea.hs / 4) ** 2
    spectral = 2 * np.trapezoid(d(w) * sea.density(w), w) * m0 / np.trapezoid(
        sea.density(w), w)
    comps = synthesise(sea, np.random.default_rng(3), 400)
    t = np.arange(0, 600, 0.02)
    f = newman_series(comps, d(comps.omega), t)
    # the exact mean of the synthesis, sum D a^2, differs from the spectral sum by the
    # jittered sampling of the bins; the record's mean also by the un-averaged slow beats
    assert mean_force(comps, d(comps.omega)) == pytest.approx(spectral, rel=0.005)
    assert np.mean(f) == pytest.approx(spectral, rel=0.10)
    with pytest.raises(WaveError):
        newman_series(comps, d(comps.omega)[:-1], t)


def _cylinder_series(kr, n_max=80):
    """Mean drift / (rho g a^2 R) of a fixed vertical cylinder in deep water from the
    MacCamy-Fuchs scattered field, c_n = J_n'(kR) / H_n'(kR), through the far-field
    momentum balance (Maruo): (1 / kR) [|c0|^2 + 2 sum |c_n|^2 - 2 sum Re c_n c*_(n+1)]."""
    n = np.arange(n_max)
    c = jvp(n, kr) / h1vp(n, kr)
    return (abs(c[0]) ** 2 + 2 * np.sum(abs(c[1:]) ** 2)
            - 2 * np.sum((c[:-1] * c[1:].conj()).real)) / kr


def test_cylinder_series_reaches_the_reflection_limit():
    """Short waves: geometric reflection from the front half gives (2/3) rho g a^2 R."""
    assert _cylinder_series(60.0, 200) == pytest.approx(2 / 3, rel=0.02)


@pytest.mark.bem
def test_far_field_drift_of_fixed_cylinder_against_maccamy_fuchs():
    cpt = pytest.importorskip("capytaine")
    from tether_env.hydro import bem

    r, draft, size, lid = 1.0, 8.0, 0.1, 0.05
    prof = np.array([(r, 0.0)] + bem._segment((r, -lid), (r, -draft), size)
                    + bem._segment((r, -draft), (0.0, -draft), size) + [(0.0, -draft)])
    lid_mesh = bem._revolve(cpt, np.array(bem._segment((0.0, -lid), (r, -lid), size)
                                          + [(r, -lid)]), 48)
    body = cpt.FloatingBody(mesh=bem._revolve(cpt, prof, 48), lid_mesh=lid_mesh,
                            dofs=cpt.rigid_body_dofs(only=["Surge"]),
                            center_of_mass=(0, 0, -1))
    k = np.array([0.8, 1.2, 2.0])  # e^{-2 k draft} < 1e-5: the deep cylinder is "infinite"
    omega = np.sqrt(G * k)
    theta, kk, hd, hr = hdrift.kochin_solve(body, omega, None, RHO, G, radiation=False)
    drift = hdrift.quadratic_form(omega, kk, hd, hr, theta, None, RHO, G)[:, 0, 0].real
    ref = np.array([_cylinder_series(x * r) for x in k]) * RHO * G * r
    # measured 1.7 %, 0.6 %, 0.7 % at 0.1 m panels; 3 % allows the mesh
    assert np.allclose(drift, ref, rtol=0.03)


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_fixed_floater_drift_is_non_negative(name):
    """A fixed body without absorption only takes momentum from the incident wave: its
    far-field drift (the linear term against the quadratic one, the optical theorem) is
    >= 0 at every frequency of the shipped sidecar."""
    table = hdrift.load_for(load_floater(name))
    assert np.all(table.fixed() >= -1e-6 * np.max(table.fixed()))


@pytest.mark.bem
def test_finite_depth_kochin_against_energy_identities():
    """Far field against near field, in the SPM's finite depth (k h 0.4 to 10): a unit
    motion radiates (1/2) w^2 B_jj, and the far-field flux with the drift's factor c2 is
    (w/k) c2 int |H_j|^2, so 2 c2 int |H_j|^2 / (k w) must equal the pressure-integrated
    damping of the shipped database; and the fixed body's optical theorem (energy kept)
    makes the drift's linear term -2 pi rho w Re H_d(0) equal to c2 int |H_d|^2."""
    pytest.importorskip("capytaine")
    from tether_env.hydro.bem import make_body

    cfg = load_floater("spm")
    db = database.load_for(cfg)
    omega = np.array([2.0, 4.0, 9.0, 15.0])
    body = make_body(cfg, 0.0065, 36)
    theta, k, hd, hr = hdrift.kochin_solve(body, omega, cfg.water_depth, cfg.rho, cfg.g)
    c2 = hdrift.depth_coefficient(omega, k, cfg.water_depth, cfg.rho, cfg.g)
    dtheta = 2 * np.pi / theta.size
    far = 2 * c2[:, None] * np.sum(np.abs(hr) ** 2, axis=-1) * dtheta / (k * omega)[:, None]
    for i, w in enumerate(omega):
        near = np.diag(db.interp_damping(w))
        for j in (0, 1, 2):  # measured within 2.6 % (a coarser mesh than the database's)
            assert far[i, j] == pytest.approx(near[j], rel=0.04), (w, j)
    linear = -2 * np.pi * cfg.rho * omega * hd[:, 0].real
    quadratic = c2 * np.sum(np.abs(hd) ** 2, axis=-1) * dtheta
    assert np.allclose(linear, quadratic, rtol=0.02)  # measured within 0.5 %


def test_drift_off_leaves_tables_bit_identical():
    cfg = load_floater("spm")
    model = build_model(cfg)
    db = database.load_for(cfg)
    comps = regular_components(0.02, 9.0, cfg.water_depth, cfg.g)
    base = wave_forcing(model, db, comps, 5.0, 1.0, 0.005)
    off = wave_forcing(model, db, comps, 5.0, 1.0, 0.005, drift="off")
    assert np.array_equal(base.excitation, off.excitation)
    on = wave_forcing(model, db, comps, 5.0, 1.0, 0.005, drift="newman")
    coeff = hdrift.floater_coefficients(model, db, [9.0])[0]
    assert coeff > 0
    diff = on.excitation - base.excitation
    assert np.array_equal(diff[:, 1:], np.zeros_like(diff[:, 1:]))
    assert np.allclose(diff[-10:, 0], coeff * 0.02**2, rtol=1e-9)  # after the ramp
    with pytest.raises(WaveError):
        wave_forcing(model, db, comps, 5.0, 1.0, 0.005, drift="yes")


def test_regular_mean_drift_offsets_follow_the_pendulum_balance():
    """With --drift newman a regular wave adds the steady force D(w) a^2 at the CoG: the
    mean surge and tether angle move by what the small-angle statics predict for it."""
    from tests.statics import pendulum_offsets
    from tether_env.experiments.regular import RegularCase, run_regular

    cfg = load_floater("spm")
    case = RegularCase(7.0, 0.03)
    runs = {d: run_regular(cfg, [case], duration=60.0, ramp=5.0, drift=d)[0]
            for d in ("off", "newman")}
    force = hdrift.floater_coefficients(build_model(cfg), database.load_for(cfg), [7.0])[0]
    angle, pitch, surge = pendulum_offsets(cfg, force * 0.03**2, 0.0)
    mean = {ch: runs["newman"].channels[ch]["mean"] - runs["off"].channels[ch]["mean"]
            for ch in ("surge", "tether_angle")}
    assert mean["surge"] == pytest.approx(surge, rel=0.10)
    assert mean["tether_angle"] == pytest.approx(angle, rel=0.10)


def test_froude_scaled_floater_has_the_scaled_drift(tmp_path):
    """`tether-env scale` carries the sidecar: the scaled floater, with its own linear RAO,
    has the model's mean drift force times s^3 at the scaled frequency and amplitude."""
    from tether_env.cli.scale import scale_files

    s = 50.0
    info = scale_files("spm", s, tmp_path)
    big = load_floater(info["config"])
    small = load_floater("spm")
    w = np.array([3.0, 4.8, 9.6, 15.0])
    d_small = hdrift.floater_coefficients(build_model(small), database.load_for(small), w)
    d_big = hdrift.floater_coefficients(build_model(big), database.load_for(big),
                                        w / np.sqrt(s))
    assert np.allclose(d_big * s**2, d_small * s**3, rtol=1e-3)


def test_regular_json_reports_the_mean_drift_force():
    import json
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "tether_env.cli.main", "regular", "spm", "--omega", "7",
           "--amplitude", "0.02", "--duration", "5", "--drift", "newman", "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    payload = json.loads(out)
    cfg = load_floater("spm")
    coeff = hdrift.floater_coefficients(build_model(cfg), database.load_for(cfg), [7.0])[0]
    assert payload["drift"] == "newman"
    assert payload["mean_drift_force"] == pytest.approx(coeff * 0.02**2, rel=1e-12)


def test_sidecar_round_trip_and_bad_files(tmp_path):
    from tether_env.errors import HydroDataError

    table = hdrift.load_for(load_floater("spm"))
    path = hdrift.save(table, tmp_path / "x.drift.nc")
    again = hdrift.load(path)
    assert np.array_equal(again.quadratic, table.quadratic)
    assert np.array_equal(again.omega, table.omega)
    with pytest.raises(HydroDataError, match="not found"):
        hdrift.load(tmp_path / "none.drift.nc")
    (tmp_path / "junk.drift.nc").write_bytes(b"not netcdf")
    with pytest.raises(HydroDataError, match="junk"):
        hdrift.load(tmp_path / "junk.drift.nc")
    with pytest.raises(HydroDataError, match="not a tether_env mean-drift"):
        hdrift.load(database.PACKAGED_DIR / "spm.nc")
    with pytest.raises(HydroDataError, match="outside"):
        table.drift([table.omega[-1] * 2], np.zeros((1, 3)))

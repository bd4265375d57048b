"""The shipped BEM databases: a coarse Capytaine rebuild agrees; the loader rejects bad files."""

import numpy as np
import pytest

from tether_env.config.floater import load_floater
from tether_env.errors import HydroDataError
from tether_env.hydro import database

# coarser than the shipped meshes (spm 0.005 m x 40, tlspar 0.01 m x 40), over the band that
# carries wave energy for each floater (rad/s)
COARSE = {"spm": dict(panel_size=0.0065, n_theta=36), "tlspar": dict(panel_size=0.02, n_theta=32)}
BAND = {"spm": [2.0, 5.0, 10.0, 15.0, 20.0], "tlspar": [1.0, 3.0, 6.0, 9.0, 12.0]}


@pytest.mark.bem
@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_coarse_rebuild_matches_shipped(name):
    pytest.importorskip("capytaine")
    from tether_env.hydro.bem import build_database

    cfg = load_floater(name)
    shipped = database.load_for(cfg)
    pick = np.searchsorted(shipped.omega, BAND[name])
    coarse = build_database(cfg, omega=shipped.omega[pick], **COARSE[name])
    for field in ("added_mass", "radiation_damping"):
        ref, new = getattr(shipped, field), getattr(coarse, field)
        for i, j in [(0, 0), (1, 1), (2, 2), (0, 2)]:
            scale = np.max(np.abs(ref[:, i, j]))
            err = np.max(np.abs(new[:, i, j] - ref[pick, i, j])) / scale
            assert err < 0.02, f"{field}[{i},{j}] differs by {err:.1%} of its maximum"
    for field in ("froude_krylov", "diffraction"):
        ref, new = getattr(shipped, field), getattr(coarse, field)
        for j in (0, 1, 2):
            scale = np.max(np.abs(ref[:, j]))
            err = np.max(np.abs(new[:, j] - ref[pick, j])) / scale
            assert err < 0.02, f"{field}[{j}] differs by {err:.1%} of its maximum"


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_shipped_database_is_consistent(name):
    cfg = load_floater(name)
    db = database.load_for(cfg)
    assert db.draft == cfg.draft and db.water_depth == cfg.water_depth
    assert db.omega[0] <= 1.0 and db.omega[-1] >= 30.0
    # radiation damping and added mass are symmetric (to BEM accuracy, relative to the
    # diagonal terms each cross term couples) and the damping is positive semi-definite
    # where the mesh resolves the waves (panel <= wavelength / 8, Capytaine's own check)
    panel = float(db.attrs["panel_size"])
    resolved = (db.omega > 2.0) & (db.omega <= np.sqrt(cfg.g * 2 * np.pi / (8 * panel)))
    for field in ("radiation_damping", "added_mass"):
        for m in getattr(db, field)[resolved]:
            d = np.sqrt(np.abs(np.outer(np.diag(m), np.diag(m))))
            assert np.all(np.abs(m - m.T) <= 0.05 * d + 1e-12 * np.abs(m).max()), field
    b = db.radiation_damping[resolved]
    for i in range(3):  # each diagonal damping is non-negative (to 1 % of its peak)
        assert b[:, i, i].min() > -0.01 * b[:, i, i].max()
    # the surge-pitch block is positive semi-definite: B11 B55 >= B15 B51 (to 1 %)
    det = b[:, 0, 0] * b[:, 2, 2] - b[:, 0, 2] * b[:, 2, 0]
    assert np.all(det >= -0.01 * b[:, 0, 0] * b[:, 2, 2])
    # long-wave limit of the heave Froude-Krylov force: rho g A_w (per unit amplitude)
    fk = db.froude_krylov[0, 1]
    assert abs(fk) == pytest.approx(cfg.rho * cfg.g * cfg.waterplane_area, rel=0.1)


def test_round_trip_and_bad_files(tmp_path):
    cfg = load_floater("spm")
    db = database.load_for(cfg)
    path = database.save(db, tmp_path / "copy.nc")
    again = database.load(path)
    np.testing.assert_array_equal(again.added_mass, db.added_mass)
    np.testing.assert_array_equal(again.excitation, db.excitation)
    truncated = tmp_path / "truncated.nc"
    truncated.write_bytes(path.read_bytes()[:2000])
    with pytest.raises(HydroDataError, match="truncated.nc"):
        database.load(truncated)
    foreign = tmp_path / "foreign.nc"
    import xarray as xr

    xr.Dataset({"x": ("t", np.arange(3.0))}).to_netcdf(foreign, engine="scipy")
    with pytest.raises(HydroDataError, match="not a tether_env"):
        database.load(foreign)
    with pytest.raises(HydroDataError, match="not found"):
        database.load(tmp_path / "missing.nc")

"""The hydrodynamic database of a floater: BEM coefficients versus frequency, stored as NetCDF.

Degrees of freedom are surge, heave and pitch about the CoG (Capytaine's Surge, Heave, Pitch
with the rotation centre at the CoG). Complex excitation is per unit wave amplitude in
Capytaine's convention: F(t) = Re(a X e^{-i w t}) for the elevation a cos(w t) at x = 0.
Complex arrays are stored split into real and imaginary parts (a trailing `complex` axis), as
Capytaine's own export does, so the scipy NetCDF3 engine suffices.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from tether_env.errors import HydroDataError

DOFS = ("surge", "heave", "pitch")
FORMAT_TAG = "tether_env hydrodynamic database v1"
PACKAGED_DIR = Path(__file__).resolve().parent.parent / "data" / "hydro"


@dataclass(frozen=True)
class HydroDatabase:
    """Frequency-domain coefficients of one floater at one draft and water depth."""

    omega: np.ndarray  # (n,) rad/s, increasing
    added_mass: np.ndarray  # (n, 3, 3) kg, kg m, kg m^2 [influenced, radiating]
    radiation_damping: np.ndarray  # (n, 3, 3) kg/s, kg m/s, kg m^2/s
    froude_krylov: np.ndarray  # (n, 3) complex, N/m and N m/m per unit wave amplitude
    diffraction: np.ndarray  # (n, 3) complex, same units
    hydrostatic_stiffness: np.ndarray  # (3, 3) N/m, N, N m (Capytaine, about the CoG)
    water_depth: float  # m
    draft: float  # m
    cog_height: float  # m above the keel (rotation centre of pitch)
    rho: float  # kg/m^3
    g: float  # m/s^2
    floater: str = ""
    attrs: dict | None = None

    @property
    def excitation(self) -> np.ndarray:
        """Total first-order excitation (Froude-Krylov + diffraction), (n, 3) complex."""
        return self.froude_krylov + self.diffraction

    def interp_added_mass(self, omega: float) -> np.ndarray:
        """A(omega), (3, 3), linear interpolation (clamped at the grid ends)."""
        return _interp_matrix(self.omega, self.added_mass, omega)

    def interp_damping(self, omega: float) -> np.ndarray:
        """B(omega), (3, 3)."""
        return _interp_matrix(self.omega, self.radiation_damping, omega)

    def interp_excitation(self, omega) -> np.ndarray:
        """X(omega) for an array of frequencies, (..., 3) complex; zero outside the grid."""
        w = np.asarray(omega, dtype=float)
        out = np.empty(w.shape + (3,), dtype=complex)
        for j in range(3):
            out[..., j] = (np.interp(w, self.omega, self.excitation[:, j].real, left=0, right=0)
                           + 1j * np.interp(w, self.omega, self.excitation[:, j].imag,
                                            left=0, right=0))
        return out


def _interp_matrix(grid, values, omega):
    flat = values.reshape(len(grid), -1)
    return np.array([np.interp(omega, grid, flat[:, k]) for k in range(flat.shape[1])]).reshape(
        values.shape[1:])


def _split(z: np.ndarray) -> np.ndarray:
    return np.stack([z.real, z.imag], axis=-1)


def to_dataset(db: HydroDatabase) -> xr.Dataset:
    """Convert to an xarray Dataset ready for NetCDF (complex split into re/im)."""
    dims3 = ("omega", "influenced_dof", "radiating_dof")
    ds = xr.Dataset(
        {
            "added_mass": (dims3, db.added_mass),
            "radiation_damping": (dims3, db.radiation_damping),
            "Froude_Krylov_force": (("omega", "influenced_dof", "complex"),
                                    _split(db.froude_krylov)),
            "diffraction_force": (("omega", "influenced_dof", "complex"), _split(db.diffraction)),
            "hydrostatic_stiffness": (("influenced_dof", "radiating_dof"),
                                      db.hydrostatic_stiffness),
        },
        coords={"omega": db.omega, "influenced_dof": list(DOFS), "radiating_dof": list(DOFS),
                "complex": ["re", "im"]},
    )
    ds.omega.attrs["units"] = "rad/s"
    ds.added_mass.attrs["units"] = "kg | kg m | kg m^2"
    ds.radiation_damping.attrs["units"] = "kg/s | kg m/s | kg m^2/s"
    ds.Froude_Krylov_force.attrs["units"] = "N/m | N m/m (per unit wave amplitude)"
    attrs = dict(db.attrs or {})
    attrs.update(
        format=FORMAT_TAG, floater=db.floater, water_depth=db.water_depth, draft=db.draft,
        cog_height=db.cog_height, rho=db.rho, g=db.g,
        phase_convention="Capytaine: F(t) = Re(a X exp(-i omega t)), eta = a cos(omega t) at x=0",
        rotation_center="CoG", dof_order="surge heave pitch",
    )
    ds.attrs.update(attrs)
    return ds


def save(db: HydroDatabase, path: str | Path) -> Path:
    """Write `db` to NetCDF (NETCDF3 via scipy, no extra library needed), atomically: a
    temporary file renamed onto `path`, so an interrupted write leaves the previous file."""
    from tether_env.files import atomic_path, make_dir

    path = Path(path)
    make_dir(path.parent)
    with atomic_path(path) as tmp:
        to_dataset(db).to_netcdf(tmp, engine="scipy")
    return path


_REQUIRED = ("added_mass", "radiation_damping", "Froude_Krylov_force", "diffraction_force",
             "hydrostatic_stiffness")


def load(path: str | Path) -> HydroDatabase:
    """Read and validate a database file; a truncated or foreign file raises HydroDataError."""
    path = Path(path)
    if not path.is_file():
        raise HydroDataError(f"hydrodynamic database not found: {path} "
                             f"(make it with `tether-env hydro build FLOATER`)")
    try:
        with xr.open_dataset(path, engine="scipy") as handle:
            ds = handle.load()
    except Exception as exc:  # noqa: BLE001 - any reader failure means a broken file
        raise HydroDataError(f"{path}: not a readable NetCDF database ({exc})") from None
    if ds.attrs.get("format") != FORMAT_TAG:
        raise HydroDataError(f"{path}: not a tether_env hydrodynamic database "
                             f"(format attribute {ds.attrs.get('format')!r})")
    missing = [v for v in _REQUIRED if v not in ds]
    if missing:
        raise HydroDataError(f"{path}: missing variable(s) {', '.join(missing)}")
    if list(ds.influenced_dof.values) != list(DOFS):
        raise HydroDataError(f"{path}: degrees of freedom must be {DOFS}")
    omega = ds.omega.values.astype(float)
    if omega.size < 4 or np.any(np.diff(omega) <= 0):
        raise HydroDataError(f"{path}: omega must hold at least 4 increasing frequencies")
    arrays = {v: ds[v].values for v in _REQUIRED}
    for name, arr in arrays.items():
        if not np.all(np.isfinite(arr)):
            raise HydroDataError(f"{path}: '{name}' holds non-finite values")
    fk = arrays["Froude_Krylov_force"]
    dif = arrays["diffraction_force"]
    return HydroDatabase(
        omega=omega,
        added_mass=arrays["added_mass"],
        radiation_damping=arrays["radiation_damping"],
        froude_krylov=fk[..., 0] + 1j * fk[..., 1],
        diffraction=dif[..., 0] + 1j * dif[..., 1],
        hydrostatic_stiffness=arrays["hydrostatic_stiffness"],
        water_depth=float(ds.attrs["water_depth"]), draft=float(ds.attrs["draft"]),
        cog_height=float(ds.attrs["cog_height"]), rho=float(ds.attrs["rho"]),
        g=float(ds.attrs["g"]), floater=str(ds.attrs.get("floater", "")),
        attrs=dict(ds.attrs),
    )


def database_path(cfg) -> Path:
    """Where the database of floater config `cfg` lives (packaged name or explicit path)."""
    name = cfg.bem.database or f"{cfg.name}.nc"
    p = Path(name)
    if p.is_absolute() or p.parent != Path("."):
        return p
    local = Path(cfg.source).parent / name
    return PACKAGED_DIR / name if not local.is_file() else local


def load_for(cfg) -> HydroDatabase:
    """Load the database that belongs to floater config `cfg`."""
    return load(database_path(cfg))

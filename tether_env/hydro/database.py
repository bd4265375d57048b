"""The hydrodynamic database of a floater: BEM coefficients versus frequency, stored as NetCDF.

Degrees of freedom are surge, heave and pitch about the CoG (Capytaine's Surge, Heave, Pitch
with the rotation centre at the CoG). Complex excitation is per unit wave amplitude in
Capytaine's convention: F(t) = Re(a X e^{-i w t}) for the elevation a cos(w t) at x = 0.
Complex arrays are stored split into real and imaginary parts (a trailing `complex` axis), as
Capytaine's own export does, so the scipy NetCDF3 engine suffices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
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
        re, im = self._excitation_parts
        for j in range(3):
            out[..., j] = (np.interp(w, self.omega, re[j], left=0, right=0)
                           + 1j * np.interp(w, self.omega, im[j], left=0, right=0))
        return out

    @cached_property
    def _excitation_parts(self) -> tuple[np.ndarray, np.ndarray]:
        """`excitation`'s real and imaginary parts, (3, n) each, contiguous and read-only
        (formed once: every reset interpolates them)."""
        x = self.excitation
        parts = (np.ascontiguousarray(x.real.T), np.ascontiguousarray(x.imag.T))
        for a in parts:
            a.setflags(write=False)
        return parts


def check_in_band(db: HydroDatabase, omega: float, what: str = "regular wave") -> None:
    """WaveError if `omega` (rad/s) lies outside the database's frequency grid (a relative
    1e-9 of slack at the ends): the excitation is unknown there."""
    from tether_env.errors import WaveError

    lo, hi = float(db.omega[0]), float(db.omega[-1])
    if not (math.isfinite(omega) and lo * (1 - 1e-9) <= omega <= hi * (1 + 1e-9)):
        raise WaveError(f"{what} at {omega:g} rad/s lies outside the hydro database's band "
                        f"{lo:g}..{hi:g} rad/s (no excitation is known there)")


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


_DIMS = {  # variable -> its dimensions and their lengths (n = the number of frequencies)
    "added_mass": ("omega", "influenced_dof", "radiating_dof"),
    "radiation_damping": ("omega", "influenced_dof", "radiating_dof"),
    "Froude_Krylov_force": ("omega", "influenced_dof", "complex"),
    "diffraction_force": ("omega", "influenced_dof", "complex"),
    "hydrostatic_stiffness": ("influenced_dof", "radiating_dof"),
}
_SIZES = {"influenced_dof": 3, "radiating_dof": 3, "complex": 2}
_ATTRS = ("water_depth", "draft", "cog_height", "rho", "g")  # positive finite numbers
MAX_FREQUENCIES = 100_000
MISMATCH = 0.10  # relative difference of depth, draft or geometry beyond which a database
# belongs to another floater


def read_netcdf(path: Path, missing: str, make: str, noun: str) -> xr.Dataset:
    """The dataset in `path`, loaded; HydroDataError "`missing`: path (`make`)" if there is
    no such file, "path: not a readable NetCDF `noun`" if it cannot be read."""
    if not path.is_file():
        raise HydroDataError(f"{missing}: {path} ({make})")
    try:
        with xr.open_dataset(path, engine="scipy") as handle:
            return handle.load()
    except Exception as exc:  # noqa: BLE001 - any reader failure means a broken file
        raise HydroDataError(f"{path}: not a readable NetCDF {noun} ({exc})") from None


def load(path: str | Path) -> HydroDatabase:
    """Read and validate a database file; a truncated, malformed or foreign file raises
    HydroDataError naming the file and what is wrong."""
    path = Path(path)
    ds = read_netcdf(path, "hydrodynamic database not found",
                     "make it with `tether-env hydro build FLOATER`", "database")
    if ds.attrs.get("format") != FORMAT_TAG:
        raise HydroDataError(f"{path}: not a tether_env hydrodynamic database "
                             f"(format attribute {ds.attrs.get('format')!r})")
    attrs = {name: _positive_attr(ds, name, path) for name in _ATTRS}
    omega = _frequencies(ds, path)
    arrays = {name: _variable(ds, name, dims, omega.size, path) for name, dims in _DIMS.items()}
    dofs = [str(d) for d in np.asarray(ds["influenced_dof"].values).ravel()]
    if dofs != list(DOFS):
        raise HydroDataError(f"{path}: degrees of freedom must be {', '.join(DOFS)}, "
                             f"got {', '.join(dofs)}")
    fk = arrays["Froude_Krylov_force"]
    dif = arrays["diffraction_force"]
    return HydroDatabase(
        omega=omega,
        added_mass=arrays["added_mass"],
        radiation_damping=arrays["radiation_damping"],
        froude_krylov=fk[..., 0] + 1j * fk[..., 1],
        diffraction=dif[..., 0] + 1j * dif[..., 1],
        hydrostatic_stiffness=arrays["hydrostatic_stiffness"],
        floater=str(ds.attrs.get("floater", "")), attrs=dict(ds.attrs), **attrs,
    )


def _positive_attr(ds: xr.Dataset, name: str, path: Path) -> float:
    """Global attribute `name` as a positive finite float."""
    if name not in ds.attrs:
        raise HydroDataError(f"{path}: missing attribute '{name}'")
    raw = ds.attrs[name]
    try:
        value = float(np.asarray(raw).item())
    except (TypeError, ValueError):
        raise HydroDataError(f"{path}: attribute '{name}' must be a number, got {raw!r}"
                             ) from None
    if not (np.isfinite(value) and value > 0):
        raise HydroDataError(f"{path}: attribute '{name}' must be positive and finite, "
                             f"got {value!r}")
    return value


def _frequencies(ds: xr.Dataset, path: Path) -> np.ndarray:
    """The omega coordinate (rad/s): finite, positive, increasing, 4 to MAX_FREQUENCIES."""
    if "omega" not in ds.coords or ds["omega"].dims != ("omega",):
        raise HydroDataError(f"{path}: missing the frequency coordinate 'omega'")
    try:
        omega = np.asarray(ds["omega"].values, dtype=float)
    except (TypeError, ValueError):
        raise HydroDataError(f"{path}: 'omega' must hold numbers (rad/s)") from None
    if not 4 <= omega.size <= MAX_FREQUENCIES:
        raise HydroDataError(f"{path}: 'omega' holds {omega.size} frequencies, needs 4 to "
                             f"{MAX_FREQUENCIES}")
    if not np.all(np.isfinite(omega)) or omega[0] <= 0 or np.any(np.diff(omega) <= 0):
        raise HydroDataError(f"{path}: 'omega' must hold finite, positive, increasing "
                             f"frequencies (rad/s)")
    return omega


def _variable(ds: xr.Dataset, name: str, dims: tuple, n_omega: int, path: Path) -> np.ndarray:
    """Data variable `name` with exactly `dims` (sizes n_omega, 3, 2), finite floats."""
    if name not in ds.data_vars:
        raise HydroDataError(f"{path}: missing variable '{name}'")
    var = ds[name]
    if var.dims != dims:
        raise HydroDataError(f"{path}: '{name}' has dimensions {var.dims}, expected {dims}")
    want = tuple(n_omega if d == "omega" else _SIZES[d] for d in dims)
    if var.shape != want:
        raise HydroDataError(f"{path}: '{name}' has shape {var.shape}, expected {want}")
    try:
        arr = np.asarray(var.values, dtype=float)
    except (TypeError, ValueError):
        raise HydroDataError(f"{path}: '{name}' must hold numbers") from None
    if not np.all(np.isfinite(arr)):
        raise HydroDataError(f"{path}: '{name}' holds non-finite values")
    return arr


def database_path(cfg) -> Path:
    """Where the database of floater config `cfg` lives (packaged name or explicit path)."""
    name = cfg.bem.database or f"{cfg.name}.nc"
    p = Path(name)
    if p.is_absolute() or p.parent != Path("."):
        return p
    local = Path(cfg.source).parent / name
    return PACKAGED_DIR / name if not local.is_file() else local


def load_for(cfg) -> HydroDatabase:
    """Load the database of floater config `cfg`, checking that it belongs to it."""
    path = database_path(cfg)
    db = load(path)
    check_belongs(db, cfg, path)
    return db


def check_belongs(db: HydroDatabase, cfg, path) -> None:
    """HydroDataError unless depth, draft, CoG height and waterplane area of `db` agree with
    floater `cfg` within MISMATCH (the drafts of --pretension variants stay well inside)."""
    area = db.hydrostatic_stiffness[1, 1] / (db.rho * db.g)
    pairs = (("water depth", db.water_depth, cfg.water_depth, "m"),
             ("draft", db.draft, cfg.draft, "m"),
             ("CoG height", db.cog_height, cfg.cog_height, "m"),
             ("waterplane area", area, cfg.waterplane_area, "m^2"))
    wrong = [f"{what} {theirs:.4g} {unit} against {ours:.4g} {unit}"
             for what, theirs, ours, unit in pairs
             if not abs(theirs - ours) <= MISMATCH * abs(ours)]
    if wrong:
        raise HydroDataError(
            f"{path}: belongs to another floater than '{cfg.name}' ({cfg.source}): its "
            f"{'; '.join(wrong)} differ by more than {MISMATCH:.0%} (set 'bem.database' or "
            f"run `tether-env hydro build`)")

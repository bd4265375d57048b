"""Mean wave-drift coefficients in surge from Capytaine's Kochin functions (Maruo's far field).

For a regular wave eta = a cos(w t) along +x the mean surge force is D(w) a^2 (D in N/m^2).
Capytaine gives the far-field (Kochin) amplitude H(theta) of the diffracted wave and of the
wave radiated by each unit motion; the body's total far field for a motion RAO X (per unit
wave amplitude, Capytaine's e^{-i w t} convention) is H = H_d + sum_j X_j H_j, and Maruo's
momentum balance on a large control cylinder (the form Capytaine's own
`post_pro.far_field_mean_drift_force` evaluates) reads, for waves heading to theta = 0,

    D = -2 pi rho w Re H(0) - c2 int_0^2pi |H(theta)|^2 cos(theta) d theta
    c2 = 2 pi rho k (w^2 h / g)^2 / (h ((k h)^2 - (w^2 h / g)^2 + w^2 h / g))  (-> 2 pi rho k^2)

with k the finite-depth wavenumber. D is a Hermitian quadratic form in v = (1, X_surge,
X_heave, X_pitch): D = Re(v^H Q v). The sidecar stores Q(w) (n, 4, 4), so the coefficient
follows any linear motion (pretension variants, damping, ablations) without a new BEM run;
`coefficients` evaluates it with the simulator's own linear RAO. The far field gives no
pitch moment (it needs a near-field pressure integration, which is not done here).

The sidecar FLOATER.drift.nc sits beside the floater's database and is written by
`tether-env hydro drift FLOATER`; the first-order database files are left as they are.
In finite depth the Kochin functions are rescaled by 1/tanh(k h) (KOCHIN_DEPTH_NOTE), which
two identities independent of the drift formula confirm.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from tether_env.errors import HydroDataError
from tether_env.hydro.database import read_netcdf

FORMAT_TAG = "tether_env mean-drift sidecar v1"
VECTOR = ("wave", "surge", "heave", "pitch")  # v = (1, X_surge, X_heave, X_pitch)
KOCHIN_DEPTH_NOTE = (
    "Capytaine 3.0's finite-depth Kochin functions are scaled here by 1/tanh(k h): without "
    "it the far-field energy of a unit motion is tanh^2(k h) times (1/2) w^2 B of the "
    "pressure-integrated damping and the fixed body's optical theorem fails by tanh(k h); "
    "with it both hold (tests/test_drift.py); deep water needs no factor")
N_THETA = 72  # Kochin directions on [0, 2 pi): the periodic trapezoid is spectrally exact


@dataclass(frozen=True)
class DriftTable:
    """Q(w) of the far-field drift D = Re(v^H Q v), v = (1, X), N/m^2 per unit amplitude^2."""

    omega: np.ndarray  # (n,) rad/s, increasing
    quadratic: np.ndarray  # (n, 4, 4) complex Hermitian
    attrs: dict

    def fixed(self) -> np.ndarray:
        """D(w) of the body held fixed (diffraction only), (n,) N/m^2."""
        return self.quadratic[:, 0, 0].real

    def drift(self, omega, motion) -> np.ndarray:
        """D at `omega` (rad/s, inside the table) for motion RAOs `motion` (n, 3) complex in
        (surge m/m, heave m/m, pitch rad/m); Q is interpolated linearly in w."""
        w = np.atleast_1d(np.asarray(omega, float))
        lo, hi = self.omega[0], self.omega[-1]
        if w.size and (w.min() < lo * (1 - 1e-9) or w.max() > hi * (1 + 1e-9)):
            raise HydroDataError(f"drift coefficients asked at {w.min():g}..{w.max():g} "
                                 f"rad/s, outside the table's {lo:g}..{hi:g} rad/s")
        flat = self.quadratic.reshape(len(self.omega), -1)
        q = np.stack([np.interp(w, self.omega, flat[:, k].real)
                      + 1j * np.interp(w, self.omega, flat[:, k].imag)
                      for k in range(flat.shape[1])], axis=-1).reshape(w.size, 4, 4)
        v = np.concatenate([np.ones((w.size, 1)), np.asarray(motion, complex)], axis=1)
        return np.einsum("ni,nij,nj->n", v.conj(), q, v).real


def depth_coefficient(omega, k, depth: float | None, rho: float, g: float) -> np.ndarray:
    """c2 of the module docstring (kg/m^4 ... the factor of the quadratic term)."""
    omega, k = np.asarray(omega, float), np.asarray(k, float)
    if depth is None or not np.isfinite(depth):
        return 2 * np.pi * rho * k ** 2
    nu = omega ** 2 * depth / g
    kh = k * depth
    return 2 * np.pi * rho * k * nu ** 2 / (depth * (kh ** 2 - nu ** 2 + nu))


def quadratic_form(omega, k, h_diff, h_rad, theta, depth, rho, g) -> np.ndarray:
    """Q (n, 4, 4) from the Kochin functions h_diff (n, n_t) and h_rad (n, 3, n_t) on the
    uniform periodic grid `theta` (n_t,) starting at 0 (the wave's heading)."""
    h = np.concatenate([np.asarray(h_diff)[:, None, :], np.asarray(h_rad)], axis=1)
    dtheta = 2 * np.pi / len(theta)
    gram = np.einsum("nat,nbt,t->nab", h.conj(), h, np.cos(theta)) * dtheta
    c1 = 2 * np.pi * rho * np.asarray(omega, float)
    c2 = depth_coefficient(omega, k, depth, rho, g)
    lin = np.zeros_like(gram)
    h0 = h[:, :, 0]  # H_a(theta = 0)
    lin[:, 0, 1:] = 0.5 * h0[:, 1:]
    lin[:, 1:, 0] = 0.5 * h0[:, 1:].conj()
    lin[:, 0, 0] = h0[:, 0].real
    return -c1[:, None, None] * lin - c2[:, None, None] * gram


def kochin_solve(body, omega, depth: float | None, rho: float, g: float,
                 n_theta: int = N_THETA, radiation: bool = True, progress: bool = False):
    """Solve diffraction (heading 0) and, with `radiation`, the radiation of `body` (a
    Capytaine FloatingBody with some of the dofs Surge, Heave, Pitch) over `omega`; returns
    (theta, k, h_diff, h_rad) with h_rad (n, 3, n_theta) zero for dofs not radiated."""
    from tether_env.hydro.bem import _capytaine

    cpt = _capytaine()
    theta = 2 * np.pi * np.arange(n_theta) / n_theta
    coords = {"omega": np.asarray(omega, float), "wave_direction": [0.0], "theta": theta,
              "water_depth": [np.inf if depth is None else depth], "rho": [rho], "g": [g]}
    dofs = [d for d in ("Surge", "Heave", "Pitch") if d in body.dofs] if radiation else []
    if dofs:
        coords["radiating_dof"] = dofs
    ds = cpt.BEMSolver().fill_dataset(xr.Dataset(coords=coords), body, hydrostatics=False,
                                      progress_bar=progress)
    h_diff = ds["kochin_diffraction"].squeeze(drop=True).transpose("omega", "theta").values
    h_rad = np.zeros((len(omega), 3, n_theta), complex)
    for j, name in enumerate(("Surge", "Heave", "Pitch")):
        if name in dofs:
            h_rad[:, j] = (ds["kochin_radiation"].sel(radiating_dof=name).squeeze(drop=True)
                           .transpose("omega", "theta").values)
    k = np.asarray(ds["wavenumber"].values, float).reshape(-1)
    h_diff = np.asarray(h_diff).reshape(len(omega), n_theta)
    if depth is not None and np.isfinite(depth):
        scale = 1.0 / np.tanh(k * depth)  # see KOCHIN_DEPTH_NOTE
        h_diff, h_rad = h_diff * scale[:, None], h_rad * scale[:, None, None]
    return theta, k, h_diff, h_rad


def build_table(cfg, omega, panel_size=None, n_theta_mesh=None, progress=False) -> DriftTable:
    """Q(w) of floater `cfg` over `omega` (rad/s) on the BEM mesh of `hydro.bem`."""
    from tether_env.hydro.bem import _capytaine, make_body

    t0 = time.perf_counter()
    body = make_body(cfg, panel_size, n_theta_mesh)
    theta, k, hd, hr = kochin_solve(body, omega, cfg.water_depth, cfg.rho, cfg.g,
                                    progress=progress)
    q = quadratic_form(omega, k, hd, hr, theta, cfg.water_depth, cfg.rho, cfg.g)
    attrs = {"source": "Capytaine Kochin functions, Maruo far-field mean drift (surge)",
             "capytaine_version": _capytaine().__version__, "floater": cfg.name,
             "panel_size": panel_size or cfg.bem.panel_size,
             "n_panels": int(body.mesh.nb_faces), "n_kochin_directions": len(theta),
             "kochin_depth_scaling": KOCHIN_DEPTH_NOTE, "water_depth": cfg.water_depth,
             "draft": cfg.draft, "build_seconds": time.perf_counter() - t0}
    return DriftTable(np.asarray(omega, float), q, attrs)


def sidecar_path(database_path: str | Path) -> Path:
    """FLOATER.drift.nc beside the database FLOATER.nc."""
    p = Path(database_path)
    return p.with_name(p.stem + ".drift.nc")


def save(table: DriftTable, path: str | Path) -> Path:
    """Write the table to NetCDF3 (complex split into re/im), atomically."""
    from tether_env.files import atomic_path, make_dir

    path = Path(path)
    make_dir(path.parent)
    q = np.stack([table.quadratic.real, table.quadratic.imag], axis=-1)
    ds = xr.Dataset({"drift_quadratic": (("omega", "row", "col", "complex"), q)},
                    coords={"omega": table.omega, "row": list(VECTOR), "col": list(VECTOR),
                            "complex": ["re", "im"]})
    ds.omega.attrs["units"] = "rad/s"
    ds.drift_quadratic.attrs["units"] = "N/m^2 per (m, m/m, m/m, rad/m)^2: D = Re(v^H Q v)"
    ds.attrs.update({kk: (vv if isinstance(vv, (int, float)) else str(vv))
                     for kk, vv in table.attrs.items()})
    ds.attrs["format"] = FORMAT_TAG
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="scipy")
    return path


def load(path: str | Path) -> DriftTable:
    """Read a sidecar; HydroDataError naming the file if missing or malformed."""
    path = Path(path)
    ds = read_netcdf(path, "mean-drift coefficients not found",
                     "make them with `tether-env hydro drift FLOATER`", "file")
    if ds.attrs.get("format") != FORMAT_TAG or "drift_quadratic" not in ds:
        raise HydroDataError(f"{path}: not a tether_env mean-drift sidecar")
    q = np.asarray(ds["drift_quadratic"].values, float)
    omega = np.asarray(ds["omega"].values, float)
    if (q.shape != (omega.size, 4, 4, 2) or omega.size < 2 or not np.all(np.isfinite(q))
            or np.any(np.diff(omega) <= 0) or omega[0] <= 0):
        raise HydroDataError(f"{path}: 'drift_quadratic' must be finite (n, 4, 4, 2) on an "
                             f"increasing positive omega grid")
    attrs = {kk: (vv.item() if hasattr(vv, "item") else vv) for kk, vv in ds.attrs.items()}
    return DriftTable(omega, q[..., 0] + 1j * q[..., 1], attrs)


def load_for(cfg) -> DriftTable:
    """The sidecar of floater `cfg` (beside its hydro database)."""
    from tether_env.hydro.database import database_path

    return load(sidecar_path(database_path(cfg)))


def coefficients(table: DriftTable, lin, omega) -> np.ndarray:
    """D(w) (N/m^2) of the floater moving with the linear model `lin`'s RAO
    (`analysis.linear.LinearModel`; rigid tether: heave held, X_heave = 0)."""
    w = np.atleast_1d(np.asarray(omega, float))
    return table.drift(w, lin.dofs(w))


def floater_coefficients(model, db, omega) -> np.ndarray:
    """D(w) (N/m^2) at `omega` (rad/s) of the simulator's floater `model` (a FloaterModel)
    with hydro database `db`: its sidecar's Q with the model's linear RAO (BEM radiation,
    or the model's constant one). Below the sidecar's band D is 0 (long waves pass the body
    without reflection); above it D keeps its value at the band's top, the short-wave
    plateau of a wall-sided hull whose motions are small there (SPM's D stays within 5 %
    of 310 N/m^2 from 20 to 40 rad/s, 0.94 x a reflecting cylinder's 2/3 rho g R; TLSPAR's
    sidecar ends at 12 rad/s, 0.93 x its wide section's 2/3 rho g R)."""
    from tether_env.analysis.linear import linear_model

    table = load_for(model.cfg)
    w = np.atleast_1d(np.asarray(omega, float))
    inside = w >= table.omega[0]
    out = np.zeros(w.shape)
    if inside.any():
        radiation = "bem" if model.radiation == "memory" else "constant"
        lin = linear_model(model=model, radiation=radiation, db=db)
        out[inside] = coefficients(table, lin, np.minimum(w[inside], table.omega[-1]))
    return out


def scale_table(table: DriftTable, factor: float) -> DriftTable:
    """`table` Froude-scaled by `factor` (`hydro.scaling`): frequencies x s^-0.5 and Q_ab x
    s^(1 + p_a + p_b), p = 1 for the pitch entry of v (rad/m scales as 1/s, so its
    coefficient as s) and 0 for the others (D is a force over a length squared: s^3/s^2)."""
    from tether_env.config.scaling import check_factor

    s = check_factor(factor)
    p = np.array([0.0, 0.0, 0.0, 1.0])  # v = (1, m/m, m/m, rad/m)
    power = 1.0 + p[:, None] + p[None, :]
    attrs = dict(table.attrs, froude_factor=s)
    return DriftTable(table.omega / np.sqrt(s), table.quadratic * s ** power, attrs)

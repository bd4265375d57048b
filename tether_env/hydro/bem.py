"""Build a floater's hydrodynamic database with Capytaine (optional dependency `bem`).

The hull (coaxial cylinders) is meshed as a body of revolution: one meridian wedge rotated
`n_theta` times, with an interior lid a little below the waterline against irregular
frequencies. Surge, heave and pitch about the CoG at the configured finite water depth.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from tether_env.config import geometry
from tether_env.config.floater import FloaterConfig
from tether_env.errors import ConfigError, TetherEnvError
from tether_env.extras import require
from tether_env.hydro.database import HydroDatabase

LOG = logging.getLogger(__name__)


def _capytaine():
    return require("capytaine", "bem", "building a BEM database")


def _segment(p0, p1, size):
    """Points from p0 to p1 (excluding p1) with spacing <= size, as (r, z) pairs."""
    n = max(1, int(np.ceil(np.hypot(p1[0] - p0[0], p1[1] - p0[1]) / size)))
    s = np.arange(n) / n
    return [(p0[0] + (p1[0] - p0[0]) * t, p0[1] + (p1[1] - p0[1]) * t) for t in s]


def lid_depth(cfg: FloaterConfig, panel_size: float) -> float:
    """Depth of the interior lid (m): shallow enough that the sloshing of the thin water
    layer above it, at about sqrt(g / depth), lies above the grid's highest frequency."""
    return float(min(panel_size, 0.5 * cfg.g / cfg.bem.omega_max**2))


def wetted_profile(cfg: FloaterConfig, panel_size: float) -> np.ndarray:
    """Meridian of the wetted hull, (r, z) from the waterline down to the keel axis, m.

    z is measured from the still-water level (keel at -draft). The second point is a vertex
    ring at the lid depth, so the lid meets the hull on a ring of vertices.
    """
    bounds = geometry.section_bounds(cfg.sections) - cfg.draft
    radii = [s.diameter / 2 for s in cfg.sections]
    top = int(np.searchsorted(bounds, 0.0, side="right") - 1)
    top = min(top, len(radii) - 1)
    pts: list[tuple[float, float]] = []
    z_hi = 0.0
    for k in range(top, -1, -1):
        r, z_lo = radii[k], bounds[k]
        if k == top:
            pts.append((r, 0.0))
            z_hi = -lid_depth(cfg, panel_size)
        pts += _segment((r, z_hi), (r, z_lo), panel_size)
        r_next = radii[k - 1] if k > 0 else 0.0
        pts += _segment((r, z_lo), (r_next, z_lo), panel_size)
        z_hi = z_lo
    pts.append((0.0, bounds[0]))
    return np.array(pts)


def _revolve(cpt, profile_rz: np.ndarray, n_theta: int):
    """RotationSymmetricMesh from a meridian polyline (order sets the normal direction)."""
    pts = np.column_stack([profile_rz[:, 0], np.zeros(len(profile_rz)), profile_rz[:, 1]])
    c, s = np.cos(2 * np.pi / n_theta), np.sin(2 * np.pi / n_theta)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    m = len(pts)
    vertices = np.concatenate([pts, pts @ rot.T])
    faces = np.array([(i, i + 1, i + m + 1, i + m) for i in range(m - 1)])
    keep = np.array([not (pts[i, 0] == 0 and pts[i + 1, 0] == 0) for i in range(m - 1)])
    wedge = cpt.Mesh(vertices=vertices, faces=faces[keep])
    return cpt.RotationSymmetricMesh(wedge=wedge, n=n_theta)


MAX_PANELS = 20_000  # hull and lid panels; the dense BEM matrices grow as their square


def estimated_panels(cfg: FloaterConfig, panel_size: float, n_theta: int) -> int:
    """An upper estimate of the hull and lid panels at `panel_size` (m), from the profile's
    length (the draft plus every radius, twice), before anything is meshed."""
    radii = sum(s.diameter / 2 for s in cfg.sections)
    return int(np.ceil((cfg.draft + 2 * radii) / panel_size + len(cfg.sections) + 2)) * n_theta


def make_body(cfg: FloaterConfig, panel_size: float | None = None, n_theta: int | None = None):
    """Capytaine FloatingBody of the wetted hull with Surge, Heave, Pitch about the CoG."""
    size = panel_size or cfg.bem.panel_size
    nth = n_theta or cfg.bem.n_theta
    n = estimated_panels(cfg, size, nth)
    if n > MAX_PANELS:
        raise ConfigError(f"panel size {size:g} m with {nth} panels around gives about {n} "
                          f"panels, more than {MAX_PANELS}: use a larger --panel-size")
    cpt = _capytaine()
    profile = wetted_profile(cfg, size)
    mesh = _revolve(cpt, profile, nth)
    r_wl = profile[0, 0]
    # The lid sits on a ring of hull vertices: a lid that cuts through the middle of a hull
    # panel made the coefficients depend on the panel size by several percent near k a ~ 1
    # (SPM surge at 15 rad/s); on a vertex ring they converge.
    z_lid = float(profile[1, 1])
    lid_profile = np.array(_segment((0.0, z_lid), (r_wl, z_lid), size) + [(r_wl, z_lid)])
    lid = _revolve(cpt, lid_profile, nth)
    cog = (0.0, 0.0, -cfg.draft + cfg.cog_height)
    dofs = cpt.rigid_body_dofs(only=["Surge", "Heave", "Pitch"], rotation_center=cog)
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=dofs, center_of_mass=cog,
                            mass=cfg.mass, name=cfg.name)


def capytaine_hydrostatics(body, cfg: FloaterConfig) -> dict:
    """Capytaine's own hydrostatics of the body, on the merged mesh (SI units)."""
    cpt = _capytaine()
    merged = cpt.FloatingBody(mesh=body.mesh.merged(), dofs=body.dofs,
                              center_of_mass=body.center_of_mass, mass=cfg.mass)
    return merged.compute_hydrostatics(rho=cfg.rho, g=cfg.g)


def build_database(cfg: FloaterConfig, omega=None, panel_size=None, n_theta=None,
                   progress: bool = False) -> HydroDatabase:
    """Solve radiation and diffraction over `omega` (default: the config's grid)."""
    cpt = _capytaine()
    import xarray as xr

    if omega is None:
        omega = np.linspace(cfg.bem.omega_min, cfg.bem.omega_max, cfg.bem.n_omega)
    body = make_body(cfg, panel_size, n_theta)
    hydrostatics = capytaine_hydrostatics(body, cfg)
    problems = xr.Dataset(coords={
        "omega": np.asarray(omega, float), "wave_direction": [0.0],
        "radiating_dof": list(body.dofs), "influenced_dof": list(body.dofs),
        "water_depth": [cfg.water_depth], "rho": [cfg.rho], "g": [cfg.g],
    })
    t0 = time.perf_counter()
    solver = cpt.BEMSolver()
    ds = solver.fill_dataset(problems, body, hydrostatics=False, progress_bar=progress)
    LOG.info("BEM solved %d frequencies in %.1f s", len(omega), time.perf_counter() - t0)
    order = ["Surge", "Heave", "Pitch"]
    sel = dict(influenced_dof=order)
    am = ds.added_mass.sel(radiating_dof=order, **sel).squeeze(drop=True).values
    rd = ds.radiation_damping.sel(radiating_dof=order, **sel).squeeze(drop=True).values
    fk = ds.Froude_Krylov_force.sel(**sel).squeeze(drop=True).values
    dif = ds.diffraction_force.sel(**sel).squeeze(drop=True).values
    bad = ~np.isfinite(am).all(axis=(1, 2)) | ~np.isfinite(fk + dif).all(axis=1)
    if bad.any():
        raise TetherEnvError(
            f"Capytaine returned non-finite coefficients at omega = {np.asarray(omega)[bad]} "
            f"rad/s (its finite-depth Green function fails at small k h); raise bem.omega_min")
    khs = np.asarray(hydrostatics["hydrostatic_stiffness"].sel(
        influenced_dof=order, radiating_dof=order).values, float)
    size = panel_size or cfg.bem.panel_size
    return HydroDatabase(
        omega=np.asarray(omega, float), added_mass=am, radiation_damping=rd,
        froude_krylov=fk, diffraction=dif, hydrostatic_stiffness=khs,
        water_depth=cfg.water_depth, draft=cfg.draft, cog_height=cfg.cog_height,
        rho=cfg.rho, g=cfg.g, floater=cfg.name,
        attrs={"capytaine_version": cpt.__version__, "panel_size": size,
               "n_theta": n_theta or cfg.bem.n_theta, "n_panels": int(body.mesh.nb_faces),
               "lid": f"interior lid at z = {-lid_depth(cfg, size):.4g} m",
               "capytaine_disp_volume": float(hydrostatics["disp_volume"])},
    )

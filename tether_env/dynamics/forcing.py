"""The wave forcing of one floater as the simulator reads it: tables sampled every dt s.

One function for every caller (regular runs, irregular runs, the environments), so that
the same sea gives the same excitation, the same water velocity at the Morison drag strips
and the same ramp wherever it is simulated; a steady current, the wind and the slow-drift
force (`waves.drift`, surge only) are added to the same tables.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.dynamics.loads import Wind, check_current, current_drag, wind_loads
from tether_env.dynamics.model import FloaterModel
from tether_env.dynamics.wetted import linear_table, wave_coefficients
from tether_env.waves.drift import check_mode, mean_force, newman_series
from tether_env.waves.excitation import elevation_series, excitation_series, kinematics_series
from tether_env.waves.synthesis import WaveComponents, harmonic_sum, ramp_factor


@dataclass(frozen=True)
class Forcing:
    """Tables on the grid t_k = k dt (s): wave force (n_t, 3) N, N, N m at the CoG (less,
    for nonlinear hydrostatics, the linearised wetted-hull pressure of `dynamics.wetted`);
    kinematics (n_t, model.kin_width): water velocity (u, w) at the drag strips' mean depths
    m/s, then the nonlinear hydrostatics' wave columns, or None without either; elevation
    at the floater (n_t,) m. All include the ramp."""

    excitation: np.ndarray
    kinematics: np.ndarray | None
    elevation: np.ndarray


def wave_forcing(model: FloaterModel, db, components: WaveComponents, duration: float,
                 ramp: float, dt: float, elevation: bool = True,
                 current: float = 0.0, wind: Wind | None = None,
                 drift: str = "off") -> Forcing:
    """Tables covering `duration` s (plus a few samples for the last step's stages) of the
    sea `components` on `model` with hydro database `db`; ramp in s; a steady `current`
    (m/s, +x) and a `wind` as `dynamics.loads` describes, under the same ramp; `drift`
    "newman" adds the slow-drift surge force (`waves.drift.newman_series`)."""
    span = duration + 4 * dt
    force = excitation_series(components, db, span, dt, ramp=ramp)
    t = np.arange(force.shape[0]) * dt
    kin = None
    if model.kin_width:
        kin = np.empty((len(t), model.kin_width))
    if model.n_strips:
        z = model.strip_heights - model.cfg.draft
        u, w, _, _ = kinematics_series(components, z, t, ramp=ramp)
        kin[:, 0:2 * model.n_strips:2], kin[:, 1:2 * model.n_strips:2] = u, w
        if current:
            kin[:, 0:2 * model.n_strips:2] += (check_current(current)
                                               * ramp_factor(t, ramp)[:, None])
    if model.fk_columns:
        cols = wave_columns(model, components, t, ramp)
        kin[:, 2 * model.n_strips:] = cols
        force -= linear_table(cols, model.fk_slices, model.fk_grid, model.cfg.rho * model.cfg.g,
                              model.cfg.draft, model.cfg.cog_height)
    elif current:
        fx, my = current_drag(model.cfg, current)
        r = ramp_factor(t, ramp)
        force[:, 0] += fx * r
        force[:, 2] += my * r
    if wind is not None and wind.speed:
        force += wind_loads(model.cfg, wind, len(t), dt) * ramp_factor(t, ramp)[:, None]
    if check_mode(drift) == "newman":
        force[:, 0] += drift_force(model, db, components, t, ramp)
    eta = elevation_series(components, span, dt, ramp) if elevation else np.zeros(0)
    return Forcing(force, kin, eta)


def wave_columns(model: FloaterModel, components: WaveComponents, t, ramp: float):
    """The nonlinear hydrostatics' wave columns (`dynamics.wetted`) at times t (s), ramped:
    (n_t, model.fk_columns)."""
    coeffs = wave_coefficients(components, model.fk_grid, model.cfg.rho, model.cfg.g)
    return harmonic_sum(components.omega, components.phase, coeffs, t) \
        * ramp_factor(t, ramp)[:, None]


def drift_force(model: FloaterModel, db, components: WaveComponents, t, ramp: float):
    """Newman slow-drift surge force (N) at times `t` (s) of the sea `components` on
    `model`, with the coefficients of its mean-drift sidecar (`hydro.drift`)."""
    from tether_env.hydro.drift import floater_coefficients

    coeff = floater_coefficients(model, db, components.omega)
    return newman_series(components, coeff, t, ramp)


def mean_drift(model: FloaterModel, db, components: WaveComponents) -> float:
    """Mean slow-drift surge force sum_i D(w_i) a_i^2 (N) of the sea `components`."""
    from tether_env.hydro.drift import floater_coefficients

    return mean_force(components, floater_coefficients(model, db, components.omega))


def spectral_mean_drift(model: FloaterModel, db, spectrum, n_grid: int = 4000) -> float:
    """The spectral sum 2 int D(w) S(w) dw (N) over the spectrum's support (D as
    `hydro.drift.floater_coefficients` extends it), with the one-sided density S
    (m^2 s/rad) of `spectrum` (trapezoid on n_grid points)."""
    from tether_env.hydro.drift import floater_coefficients

    w = np.linspace(*spectrum.support(), n_grid)
    return float(2.0 * np.trapezoid(floater_coefficients(model, db, w) * spectrum.density(w), w))

"""Loads beside the first-order waves, added to the simulator's tables: a steady current
and the wind.

A uniform current U (m/s, along +x) enters the Morison drag of the hull strips through the
relative velocity (the strips' water velocity gains U) when the floater has strips
(`damping.model: morison`). With the fitted linear damping (the paper's model, no strips) it
is the quasi-steady drag of the wetted hull at rest, 1/2 rho C_D D h U|U| per strip, as a
constant force and moment about the CoG: the linear damping stands for the viscous loads on
the motion, so the current adds only its mean load there. Both follow the waves' ramp.
The massless tethers carry no drag. The lumped line's nodes see the same current, uniform
over the depth, in their normal Morison drag (the node's velocity relative to U e_x; no
tangential drag): a parameter of the line (layout.P_CURRENT), at full strength from t = 0.

The wind (mean speed V, m/s along +x, at the floater's `windage` heights) loads the tower
and superstructure with 1/2 rho_a C_D A V|V| and a rotor, as a thrust disc, with
1/2 rho_a C_T (pi D^2 / 4) V|V|, each at its height; gusts v(t) come from the Kaimal
spectrum (IEC 61400-1) with standard deviation I V and the windage's integral length,
synthesised with random phases on the record's Fourier grid. The load is quasi-steady in
the wind speed alone: the floater's own motion (aerodynamic damping) is left out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.errors import ConfigError

MAX_CURRENT = 10.0  # m/s, the largest |U| a run takes (above any model or prototype current)
MAX_WIND = 100.0  # m/s, the largest |V| a run takes
RHO_AIR = 1.225  # kg/m^3
WIND_STREAM = 0x57494E44  # the gusts' generator is (seed, this): apart from the seed's others


@dataclass(frozen=True)
class Wind:
    """A wind: mean speed (m/s, +x), turbulence intensity (gust std over |speed|), seed."""

    speed: float
    intensity: float = 0.0
    seed: int = 0

    def __post_init__(self):
        if not (isinstance(self.speed, (int, float)) and math.isfinite(self.speed)
                and abs(self.speed) <= MAX_WIND):
            raise ConfigError(f"wind speed must be finite and within +-{MAX_WIND:g} m/s, "
                              f"got {self.speed!r}")
        if not (isinstance(self.intensity, (int, float)) and 0.0 <= self.intensity <= 1.0):
            raise ConfigError(f"wind turbulence intensity must lie within 0..1, "
                              f"got {self.intensity!r}")


def check_current(speed: float) -> float:
    """The current speed (m/s) as a float; ConfigError unless finite and |U| <= MAX_CURRENT."""
    try:
        u = float(speed)
    except (TypeError, ValueError):
        raise ConfigError(f"current must be a speed in m/s, got {speed!r}") from None
    if not (math.isfinite(u) and abs(u) <= MAX_CURRENT):
        raise ConfigError(f"current must be a finite speed within +-{MAX_CURRENT:g} m/s, "
                          f"got {speed!r}")
    return u


def current_drag(cfg: FloaterConfig, speed: float) -> tuple[float, float]:
    """(F_x N, M_y N m about the CoG) of the quasi-steady drag of a uniform current `speed`
    (m/s, +x) on the wetted hull at rest (its Morison strips, `model.hull_strips`)."""
    from tether_env.dynamics.model import hull_strips

    u = check_current(speed)
    heights, k = hull_strips(cfg)
    f = k * u * abs(u)
    return float(np.sum(f)), float(np.sum(f * (heights - cfg.cog_height)))


def kaimal_spectrum(f, speed: float, sigma: float, length: float) -> np.ndarray:
    """One-sided Kaimal spectrum of the along-wind gust (m^2/s^2 per Hz) at frequencies f
    (Hz): 4 sigma^2 (L/V) / (1 + 6 f L / V)^(5/3); it integrates to sigma^2 over f >= 0."""
    f = np.asarray(f, float)
    scale = length / abs(speed)
    return 4.0 * sigma ** 2 * scale / (1.0 + 6.0 * f * scale) ** (5.0 / 3.0)


def gust_series(wind: Wind, length: float, n: int, dt: float) -> np.ndarray:
    """n samples every dt s of a Kaimal gust (m/s) of `wind`: amplitudes sqrt(2 S df) on the
    grid f_k = k / (n dt), k = 1 .. n/2, random phases from wind.seed; its variance is the sum
    of S df over the grid (sigma^2 less the tails beyond it)."""
    sigma = wind.intensity * abs(wind.speed)
    if sigma == 0.0 or n < 2:
        return np.zeros(n)
    f = np.fft.rfftfreq(n, dt)[1:]
    amp = np.sqrt(2.0 * kaimal_spectrum(f, wind.speed, sigma, length) * (f[0]))
    phase = np.random.default_rng((wind.seed, WIND_STREAM)).uniform(0.0, 2.0 * np.pi, f.size)
    spectrum = np.zeros(n // 2 + 1, complex)
    spectrum[1:] = 0.5 * n * amp * np.exp(1j * phase)
    if n % 2 == 0:
        spectrum[-1] = spectrum[-1].real * 2.0  # the Nyquist line is its own conjugate
    return np.fft.irfft(spectrum, n)


def wind_loads(cfg: FloaterConfig, wind: Wind, n: int, dt: float) -> np.ndarray:
    """(n, 3) wind force and moment about the CoG (F_x N, 0, M_y N m) every dt s."""
    w = cfg.windage
    drag = w.drag_coefficient * w.area
    disc = w.thrust_coefficient * 0.25 * math.pi * w.rotor_diameter ** 2
    v = wind.speed + gust_series(wind, w.gust_length, n, dt)
    q = 0.5 * RHO_AIR * v * np.abs(v)
    out = np.zeros((n, 3))
    out[:, 0] = q * (drag + disc)
    out[:, 2] = q * (drag * (w.height - cfg.cog_height) + disc * (w.hub_height - cfg.cog_height))
    return out

"""Loads beside the first-order waves, added to the simulator's tables: a steady current.

A uniform current U (m/s, along +x) enters the Morison drag of the hull strips through the
relative velocity (the strips' water velocity gains U) when the floater has strips
(`damping.model: morison`). With the fitted linear damping (the paper's model, no strips) it
is the quasi-steady drag of the wetted hull at rest, 1/2 rho C_D D h U|U| per strip, as a
constant force and moment about the CoG: the linear damping stands for the viscous loads on
the motion, so the current adds only its mean load there. Both follow the waves' ramp.
The massless tethers carry no drag; the lumped line's drag stays relative to still water.
"""

from __future__ import annotations

import math

import numpy as np

from tether_env.config.floater import FloaterConfig
from tether_env.errors import ConfigError

MAX_CURRENT = 10.0  # m/s, the largest |U| a run takes (above any model or prototype current)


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

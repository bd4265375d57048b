"""Small-angle statics of a tethered floater under a steady horizontal load, the independent
prediction the current and wind tests compare the simulator with."""

from __future__ import annotations


def pendulum_offsets(cfg, force: float, moment: float) -> tuple[float, float, float]:
    """(tether angle rad, pitch rad, CoG surge m) under a horizontal force (N) and a moment
    about the CoG (N m): the tether (tension T0 at the keel pin, L2 below the CoG) carries
    the force, and the pitch balances the load's moment, the tether's and the hydrostatic
    restoring B GM0."""
    t0, l1, l2 = cfg.tether.pretension, cfg.tether.length, cfg.cog_height
    angle = force / t0
    pitch = (moment + l2 * t0 * angle) / (cfg.buoyancy * cfg.gm0 + l2 * t0)
    return angle, pitch, l1 * angle + l2 * pitch

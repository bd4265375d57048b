"""Hydrostatic force and moment on the floater in still water, batched over floaters.

Two options (physics.md section 5):
- following: total buoyancy of the instantaneous (heaved, pitched) hull, wall-sided at the
  waterline: V = V(d_axis), GZ = sin(theta) (KB + BM (1 + tan^2(theta)/2) - KG);
- frozen ("nc" ablation): the restoring at its still-water values, no heave-pitch coupling:
  buoyancy F_B0 - rho g A_w Z and moment -F_B0 GM0 sin(theta).
Heave Z is the CoG's vertical displacement from rest (m), theta the pitch (rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.config import geometry
from tether_env.config.floater import FloaterConfig


@dataclass(frozen=True)
class Hydrostatics:
    """Precomputed hull data; call `force(Z, theta)` for (F_z [N], M_y [N m]) about the CoG."""

    cfg: FloaterConfig
    following: bool = True

    def axis_draft(self, Z, theta):
        """Wetted length along the axis from the keel, m."""
        c = self.cfg
        keel_z = -c.draft + Z + c.cog_height * (1.0 - np.cos(theta))
        return -keel_z / np.cos(theta)

    def force(self, Z, theta):
        """Vertical buoyancy (N, up) and pitch moment about the CoG (N m)."""
        c = self.cfg
        if not self.following:
            fb = c.buoyancy - c.rho * c.g * c.waterplane_area * np.asarray(Z, float)
            fb = np.broadcast_to(fb, np.shape(theta)).astype(float)
            return fb, -c.buoyancy * c.gm0 * np.sin(theta)
        d = np.clip(self.axis_draft(Z, theta), 1e-9, c.height)
        vol = geometry.submerged_volume(c.sections, d)
        bm = geometry.waterplane_inertia(c.sections, d) / vol
        kb = geometry.buoyancy_centre(c.sections, d)
        gz = np.sin(theta) * (kb + bm * (1.0 + 0.5 * np.tan(theta) ** 2) - c.cog_height)
        fb = c.rho * c.g * vol
        return fb, -fb * gz

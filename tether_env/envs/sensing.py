"""What the agent's sensors give: scaled channels, optional noise, latency and a subset.

Every channel is scaled to O(1) by a fixed property of the floater (table below) and
clipped to +-OBS_LIMIT, which no channel reaches in the default seas. Noise is Gaussian with
a std per channel in the channel's own unit (settings.CHANNEL_UNITS), added before scaling;
latency delays what the agent sees by whole control steps.

| channel | scaled as |
|---|---|
| pitch | theta / pitch_scale |
| pitch_rate | theta' / (pitch_scale w1) |
| surge, surge_rate | x / (L2 pitch_scale), x' / (L2 pitch_scale w1) |
| heave | z / (0.1 r_wl) |
| tension | T / T0 - 1 (T0 the episode's pretension) |
| tether_angle | theta1 / pitch_scale |
| stroke | s / s_max (0 without a tensioner) |
| damper | c / c_max (0 without a damper) |
| elevation, elevation_rate | eta / r_wl, eta' / (r_wl w1) |
"""

from __future__ import annotations

import numpy as np

from tether_env.envs.settings import CHANNEL_UNITS, OBSERVATIONS, EnvSettings
from tether_env.envs.shell import measure

OBS_LIMIT = 100.0


class Sensors:
    """Turns the batch's physical channels (n, 11) into what the agent sees (n, k)."""

    def __init__(self, settings: EnvSettings, cfg, w1: float, n: int):
        s, act = settings, cfg.actuators
        r = float(np.sqrt(cfg.waterplane_area / np.pi))
        x_scale = cfg.cog_height * s.pitch_scale
        scale = {"pitch": s.pitch_scale, "pitch_rate": s.pitch_scale * w1,
                 "surge": x_scale, "surge_rate": x_scale * w1, "heave": 0.1 * r,
                 "tension": 1.0, "tether_angle": s.pitch_scale,
                 "stroke": act.tensioner_stroke or 1.0, "damper": act.damper_max or 1.0,
                 "elevation": r, "elevation_rate": r * w1}
        self.scale = np.array([scale[c] for c in OBSERVATIONS])
        noise = s.obs_noise or {}
        self.noise = np.array([float(noise.get(c, 0.0)) for c in OBSERVATIONS])
        self.noisy = bool(np.any(self.noise > 0))
        self.select = np.array([OBSERVATIONS.index(c) for c in settings.channels])
        self.tension = OBSERVATIONS.index("tension")
        self.latency = s.obs_latency
        self.buffer = np.zeros((self.latency + 1, n, len(self.select)), np.float32)
        self.slot = 0

    @property
    def size(self) -> int:
        return len(self.select)

    def measure(self, raw: np.ndarray, pretension: np.ndarray,
                rng: np.random.Generator | None) -> np.ndarray:
        """Scaled, noisy, selected and clipped channels (n, k) float32 of `raw` (n, 11, in
        the units of CHANNEL_UNITS), before latency."""
        if not (self.noisy and rng is not None):
            out = np.empty((raw.shape[0], self.size), np.float32)
            measure(raw, pretension, self.scale, self.select, self.tension, OBS_LIMIT, out)
            return out
        x = raw + rng.standard_normal(raw.shape) * self.noise
        x = x / self.scale
        x[:, self.tension] = x[:, self.tension] / pretension - 1.0
        x = np.nan_to_num(x[:, self.select], nan=0.0, posinf=OBS_LIMIT, neginf=-OBS_LIMIT)
        return np.clip(x, -OBS_LIMIT, OBS_LIMIT).astype(np.float32)

    def push(self, obs: np.ndarray) -> np.ndarray:
        """Store this step's measurement; return what the agent sees (latency steps old)."""
        if not self.latency:
            return obs
        self.slot = (self.slot + 1) % (self.latency + 1)
        self.buffer[self.slot] = obs
        return self.buffer[(self.slot + 1) % (self.latency + 1)].copy()

    def prime(self, idx, obs: np.ndarray) -> None:
        """Members idx start an episode: until measurements age, they see `obs` (k,)."""
        if self.latency:
            self.buffer[:, idx] = obs


__all__ = ["OBS_LIMIT", "Sensors", "CHANNEL_UNITS"]

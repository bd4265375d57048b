"""The batch behind both environment shells: episodes, observations, rewards, actions.

No physics here: the floater is a `dynamics.BatchSimulator`, the sea a sampled
`waves.SeaState` turned into an excitation table. This module decides what an episode is
(random sea state and installation pretension, small random initial pitch), what the agent
sees and commands, and what it is rewarded for.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from tether_env.config.floater import load_floater
from tether_env.dynamics import layout as L
from tether_env.dynamics.kernel import MAX_PITCH
from tether_env.dynamics.model import build_model, dividing_step
from tether_env.dynamics.simulator import BatchSimulator
from tether_env.errors import ConfigError
from tether_env.hydro import database
from tether_env.waves.excitation import elevation_series, excitation_series
from tether_env.waves.sampling import Choice, SeaStateConfig

CONTROLS = {"damper": ("damper",), "tensioner": ("tensioner",),
            "damper_tensioner": ("damper", "tensioner")}
TABLE_DT = 0.005  # s, excitation and elevation tables
OBSERVATIONS = ("pitch", "pitch_rate", "surge", "surge_rate", "heave", "tension",
                "tether_angle", "stroke", "damper", "elevation", "elevation_rate")
OBS_LIMIT = 10.0  # observations are scaled to O(1) and clipped to +-OBS_LIMIT
ACTION_LIMIT = 1.0  # actions live in [-ACTION_LIMIT, ACTION_LIMIT]; beyond, they are clipped


def check_actions(actions, shape: tuple[int, ...]) -> np.ndarray:
    """`actions` as a float64 array of exactly `shape` (the action space's), or a ValueError
    saying what was expected: that shape, real numbers (bool, int or float), all finite.

    As Gymnasium's `Box.contains`, the shape must match exactly (a bare scalar is not an
    action of a `Box` of shape (1,)); unlike it, any real dtype is accepted (float64 too).
    """
    try:
        a = np.asarray(actions)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"action must be an array of real numbers of shape {shape}; "
                         f"got {type(actions).__name__} ({exc})") from None
    if a.dtype.kind not in "biuf":
        raise ValueError(f"action must be an array of real numbers of shape {shape}; got "
                         f"{type(actions).__name__} of dtype {a.dtype}")
    if a.shape != shape:
        raise ValueError(f"action must have shape {shape} (the action space's), got shape "
                         f"{a.shape}")
    a = a.astype(np.float64, copy=False)
    if not np.isfinite(a).all():
        bad = int(np.size(a) - np.count_nonzero(np.isfinite(a)))
        raise ValueError(f"action must be finite: {bad} of its {a.size} values are NaN or "
                         f"infinite (shape {shape})")
    return a


@dataclass(frozen=True)
class EnvSettings:
    """What an environment is made of. Units SI; fractions are of the floater's nominals."""

    floater: str = "spm"  # built-in name or floater YAML path
    control: str = "damper"  # damper | tensioner | damper_tensioner
    tether: str = "elastic"  # rigid | elastic | lumped
    ablation: str = "full"
    control_dt: float = 0.05  # s between actions
    episode_duration: float = 60.0  # s (truncation)
    ramp: float = 5.0  # s, wave ramp-in at the start of an episode
    pretension_range: tuple[float, float] = (0.85, 1.15)  # fraction of the nominal T0
    sea: SeaStateConfig | None = None  # None: regular and irregular seas around 2 w1
    n_components: int = 100  # irregular-sea components
    pitch_scale: float = 0.1  # rad, pitch giving a unit cost
    action_cost: float = 0.01  # weight of the squared actuator effort (fractions of limits)
    initial_pitch: float = 0.005  # rad, std of the initial pitch-mode perturbation


def default_sea(cfg, pitch_frequency: float) -> SeaStateConfig:
    """Seas that excite the Mathieu tongue: regular waves at 1.85-2.15 w1 and JONSWAP seas
    peaking there, amplitudes scaled by the waterline radius (m)."""
    r = np.sqrt(cfg.waterplane_area / np.pi)
    tp = (2 * np.pi / (2.15 * pitch_frequency), 2 * np.pi / (1.85 * pitch_frequency))
    return SeaStateConfig(kind=Choice(("regular", "irregular")), spectrum="jonswap",
                          hs=(0.2 * r, 0.9 * r), tp=tp, gamma=(1.0, 5.0),
                          omega_ratio=(1.85, 2.15), amplitude=(0.1 * r, 0.7 * r),
                          pitch_frequency=pitch_frequency, depth=cfg.water_depth,
                          on_breaking="resample")


class FloaterBatch:
    """`n` episodes of one environment design, stepped together."""

    def __init__(self, settings: EnvSettings, n: int):
        if settings.control not in CONTROLS:
            raise ConfigError(f"unknown control {settings.control!r}: choose from "
                              f"{', '.join(CONTROLS)}")
        self.settings = settings
        self.cfg = load_floater(settings.floater)
        self.db = database.load_for(self.cfg)
        self.model = dividing_step(build_model(self.cfg, tether=settings.tether,
                                               ablation=settings.ablation),
                                   settings.control_dt)
        self.sim = BatchSimulator(self.model, n, table_dt=TABLE_DT)
        self.n = n
        self.sea = settings.sea or default_sea(self.cfg, self.model.pitch_frequency)
        self.substeps = int(round(settings.control_dt / self.model.dt))
        self.max_steps = int(round(settings.episode_duration / settings.control_dt))
        self.steps = np.zeros(n, dtype=np.int64)
        n_t = int(np.ceil((settings.episode_duration + 1.0) / TABLE_DT)) + 1
        self.elevation = np.zeros((n, n_t))
        self.pretension = np.full(n, self.cfg.tether.pretension)
        self.sea_states: list = [None] * n
        self.actuators = CONTROLS[settings.control]
        self.radius = float(np.sqrt(self.cfg.waterplane_area / np.pi))  # m, at the waterline
        self.clipped_actions = np.zeros(n, dtype=np.int64)  # per episode, steps clipped

    @property
    def action_dim(self) -> int:
        return len(self.actuators)

    # --- episodes -----------------------------------------------------------------------
    def reset(self, i: int, rng: np.random.Generator) -> None:
        """New episode for member i: sea state, pretension and initial pitch from `rng`."""
        s = self.settings
        sea = self.sea.sample(rng)
        comps = sea.components(rng, s.n_components) if sea.kind == "irregular" else \
            sea.components(rng)
        frac = rng.uniform(*s.pretension_range)
        variant = self.cfg.with_pretension(frac * self.cfg.tether.pretension)
        kick = s.initial_pitch * rng.standard_normal()
        duration = s.episode_duration + 1.0
        self.sim.reset([i], state=self.model.mode_state(kick, variant),
                       params=self.model.params_for(variant),
                       table=excitation_series(comps, self.db, duration, TABLE_DT, s.ramp))
        eta = elevation_series(comps, duration, TABLE_DT, s.ramp)
        self.elevation[i] = eta[:self.elevation.shape[1]]
        self.steps[i] = 0
        self.clipped_actions[i] = 0
        self.pretension[i] = variant.tether.pretension
        self.sea_states[i] = sea

    # --- stepping -------------------------------------------------------------------------
    def act(self, actions: np.ndarray) -> np.ndarray:
        """Command the actuators with checked (n, action_dim) actions (`check_actions`).

        Values outside [-1, 1] are clipped to it; each member's `clipped_actions` counts
        the steps of its episode with at least one clipped value. Returns the clipped
        actions (what the actuators and the reward see)."""
        out = (actions < -ACTION_LIMIT) | (actions > ACTION_LIMIT)
        self.clipped_actions += out.any(axis=1)
        a = np.clip(actions, -ACTION_LIMIT, ACTION_LIMIT)
        act = self.cfg.actuators
        for k, name in enumerate(self.actuators):
            if name == "damper":
                self.sim.command(damper=0.5 * (a[:, k] + 1) * act.damper_max)
            else:
                self.sim.command(stroke=a[:, k] * act.tensioner_stroke)
        return a

    def advance(self) -> None:
        self.sim.advance(self.substeps)
        self.steps += 1

    # --- what the agent sees and gets ------------------------------------------------------
    def observations(self) -> np.ndarray:
        """(n, len(OBSERVATIONS)) float32, scaled to O(1) and clipped."""
        s, c, y = self.settings, self.cfg, self.sim.y
        ch = self.sim.observe()
        w1 = self.model.pitch_frequency
        r = self.radius
        x_scale = c.cog_height * s.pitch_scale
        j = np.clip(np.rint(self.sim.t / TABLE_DT).astype(int), 1, self.elevation.shape[1] - 1)
        rows = np.arange(self.n)
        eta = self.elevation[rows, j]
        eta_rate = (eta - self.elevation[rows, j - 1]) / TABLE_DT
        obs = np.column_stack([
            y[:, L.Y_TH] / s.pitch_scale, y[:, L.Y_VTH] / (s.pitch_scale * w1),
            y[:, L.Y_X] / x_scale, y[:, L.Y_VX] / (x_scale * w1),
            y[:, L.Y_Z] / (0.1 * r), ch[:, L.C_TENSION] / self.pretension - 1.0,
            ch[:, L.C_ANGLE] / s.pitch_scale,
            y[:, L.Y_STROKE] / c.actuators.tensioner_stroke,
            y[:, L.Y_DAMPER] / c.actuators.damper_max,
            eta / r, eta_rate / (r * w1)])
        return np.clip(np.nan_to_num(obs), -OBS_LIMIT, OBS_LIMIT).astype(np.float32)

    def effort(self, actions: np.ndarray) -> np.ndarray:
        """(n, action_dim) actuator use as fractions of the limits: the damper coefficient
        c / c_max in [0, 1] (off costs nothing), the ram stroke s / s_max in [-1, 1], of
        checked (n, action_dim) actions."""
        a = np.clip(actions, -ACTION_LIMIT, ACTION_LIMIT)
        u = a.copy()
        for k, name in enumerate(self.actuators):
            if name == "damper":
                u[:, k] = 0.5 * (a[:, k] + 1.0)
        return u

    def rewards(self, actions: np.ndarray) -> np.ndarray:
        """-(pitch / pitch_scale)^2 - action_cost |effort|^2 per member; a member whose state
        turned non-finite (terminated) is charged the capsize pitch MAX_PITCH instead."""
        pitch = self.sim.y[:, L.Y_TH]
        pitch = np.where(np.isfinite(pitch), pitch, MAX_PITCH) / self.settings.pitch_scale
        return -(pitch**2) - self.settings.action_cost * np.sum(self.effort(actions)**2, axis=1)

    def terminated(self) -> np.ndarray:
        """Physical failure: the state diverged or the floater capsized."""
        return self.sim.events[:, L.E_NONFINITE] > 0

    def truncated(self) -> np.ndarray:
        return self.steps >= self.max_steps

    def info(self, i: int) -> dict:
        ev = self.sim.events_of(i)
        return {"pitch": float(self.sim.y[i, L.Y_TH]), "pretension": float(self.pretension[i]),
                "sea_state": dataclasses.asdict(self.sea_states[i]) if self.sea_states[i]
                else None,
                "min_tension": ev.min_tension, "max_tension": ev.max_tension,
                "slack_time": ev.slack_time, "time": float(self.sim.t[i]),
                "clipped_actions": int(self.clipped_actions[i])}

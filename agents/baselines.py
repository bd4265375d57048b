"""Baseline policies for every tether_env actuator (keel damper, anchor tensioner, both).

A policy is for one Gymnasium id (`env_id`, e.g. "SPMDamper-v1"). It maps one observation
(obs_dim,) to one action (k,), or a batch (n, obs_dim) to (n, k), float32 in [-1, 1] in the
order of the env's `control` (`tether_env.envs.settings.CONTROLS`); `reset(n)` clears its
memory for a batch of n episodes (a no-op for memoryless policies; call it at every reset).

Observations are the env's scaled channels (`tether_env.envs.sensing`): pitch / pitch_scale,
pitch rate / (pitch_scale w1), tension / T0 - 1, tether angle / pitch_scale, stroke / s_max,
elevation / r_wl, elevation rate / (r_wl w1), ... A policy reads only the channels it
`needs`; it is built for the default (all 11) observation set, or the env's own with
`observations=` (the channel names; a missing needed channel is a ValueError), and for the
env's `control_dt` (s) and `pitch_scale` (rad) where its law depends on them (defaults: the
EnvSettings defaults). Actions: damper -1 -> c = 0, +1 -> c_max; stroke -1 -> -s_max,
+1 -> +s_max (+ pays out line, lowering the tension). An actuator a policy does not command
stays passive: damper off (-1), stroke 0.

Default gains were set by a quick check (not a tuning search), each stated in its class.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from tether_env.envs.registration import ENVS
from tether_env.envs.settings import CONTROLS, OBSERVATIONS

PITCH = OBSERVATIONS.index("pitch")
PASSIVE = {"damper": -1.0, "tensioner": 0.0}  # action of an actuator left alone


def _shaped(action: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """`action` (n, k) for a batch of observations, (k,) for a single one."""
    return action if np.ndim(obs) == 2 else action[0]


def _rows(obs: np.ndarray) -> int:
    return np.shape(obs)[0] if np.ndim(obs) == 2 else 1


# ----------------------------------------------------------------------------- the plant


@dataclass(frozen=True)
class Plant:
    """The floater constants the laws use (nominal floater; SI)."""

    w1: float  # rad/s, pitch natural frequency (the observations' rate scale)
    c_max: float  # N m s/rad, damper limit
    s_max: float  # m, ram stroke limit
    s_rate: float  # m/s, ram speed limit
    pretension: float  # N, nominal T0
    k_tension: float  # N/m, quasi-static tension drop per metre of line paid out


@lru_cache(maxsize=8)
def plant(floater: str) -> Plant:
    """`Plant` of a floater (built-in name or YAML path); w1 as the env computes it (the
    coupled pitch mode), the tension stiffness as the waterplane (rho g A_w) in series
    with the line (EA / L1)."""
    from tether_env.config.floater import load_floater
    from tether_env.dynamics.modes import coupled_modes
    from tether_env.hydro import database

    cfg = load_floater(floater)
    pitch, _ = coupled_modes(cfg, database.load_for(cfg))
    k_hs = cfg.rho * cfg.g * cfg.waterplane_area
    k_line = cfg.tether.axial_stiffness / cfg.tether.length
    act = cfg.actuators
    return Plant(w1=float(pitch.omega), c_max=act.damper_max, s_max=act.tensioner_stroke,
                 s_rate=act.tensioner_rate, pretension=cfg.tether.pretension,
                 k_tension=k_hs * k_line / (k_hs + k_line))


def env_name(env_id: str) -> str:
    """`env_id` without a "tether_env:" prefix; ValueError unless it is a tether_env id."""
    name = env_id.split(":", 1)[1] if env_id.startswith("tether_env:") else env_id
    if name not in ENVS:
        raise ValueError(f"unknown env id {env_id!r} (ids: {', '.join(ENVS)})")
    return name


# ----------------------------------------------------------------------------- the base


@dataclass(kw_only=True)
class Baseline:
    """A policy for `env_id` from a control law on named channels (module docstring)."""

    env_id: str = "SPMDamper-v1"
    observations: tuple | None = None  # the env's channels; None: all of OBSERVATIONS
    control_dt: float = 0.05  # s between actions (the env's)
    pitch_scale: float = 0.1  # rad (the env's)
    actuator = None  # the actuator commanded ("damper", "tensioner"), None: as composed

    def __post_init__(self):
        self.env_id = env_name(self.env_id)
        self.observations = tuple(OBSERVATIONS if self.observations is None
                                  else self.observations)
        missing = [c for c in self.needs() if c not in self.observations]
        if missing:
            raise ValueError(f"{type(self).__name__} needs the observation channel(s) "
                             f"{', '.join(missing)}, which the env's observations "
                             f"({', '.join(self.observations)}) lack")
        if self.actuator is not None and self.actuator not in self.controls:
            raise ValueError(f"{type(self).__name__} commands the {self.actuator}, which "
                             f"{self.env_id} does not have (actions: "
                             f"{', '.join(self.controls)})")
        self._index = {c: self.observations.index(c) for c in self.needs()}
        self._memory = None

    @property
    def floater(self) -> str:
        return ENVS[self.env_id][0]

    @property
    def controls(self) -> tuple:
        return CONTROLS[ENVS[self.env_id][1]]

    @property
    def plant(self) -> Plant:
        return plant(self.floater)

    def needs(self) -> tuple:
        """The observation channels the law reads."""
        return ()

    def command(self, ch: dict, n: int) -> dict:
        """{actuator: (n,) action in [-1, 1]} from {channel: (n,) scaled observation} of
        n episodes."""
        return {}

    def reset(self, n: int = 1) -> None:
        """Forget the memory; the next calls are the first steps of n episodes."""
        self._memory = None

    def __call__(self, obs) -> np.ndarray:
        x = np.asarray(obs, np.float64)
        if x.ndim not in (1, 2) or x.shape[-1] != len(self.observations):
            raise ValueError(f"{type(self).__name__}: observations must have shape "
                             f"({len(self.observations)},) or (n, {len(self.observations)}) "
                             f"(channels {', '.join(self.observations)}), got {x.shape}")
        x = x.reshape(-1, x.shape[-1])
        commands = self.command({c: x[:, i] for c, i in self._index.items()}, x.shape[0])
        action = np.empty((x.shape[0], len(self.controls)), np.float32)
        for k, name in enumerate(self.controls):
            action[:, k] = np.clip(commands.get(name, PASSIVE[name]), -1.0, 1.0)
        return _shaped(action, obs)

    def _slewed(self, target: np.ndarray, slew: float) -> np.ndarray:
        """Stroke command (fraction of s_max) moving toward `target` by at most `slew`
        x control_dt per step (slew in s_max per s; memory: the last command, 0 after a
        reset). The ram follows a command step with a velocity step, and on a stiff line
        that rings the tension (SPM: a 0.5 mm step gives about +-1 N), so every tensioner
        law moves its command gently."""
        last = self._remember("stroke", np.zeros_like(target))
        step = slew * self.control_dt
        last[:] = np.clip(last + np.clip(target - last, -step, step), -1.0, 1.0)
        return last.copy()

    def _remember(self, key: str, initial: np.ndarray) -> np.ndarray:
        """The memory `key` of the current batch ((n,) array, `initial` after a reset)."""
        if self._memory is None:
            self._memory = {}
        value = self._memory.setdefault(key, np.array(initial, np.float64))
        if value.shape != np.shape(initial):
            raise ValueError(f"{type(self).__name__} remembers {value.shape[0]} episodes "
                             f"but got {np.shape(initial)[0]} observations: call reset(n)")
        return value


# ----------------------------------------------------------------------------- damper


@dataclass
class Passive(Baseline):
    """Every actuator passive: damper off (c = 0), stroke 0. The uncontrolled floater."""


@dataclass
class ConstantDamper(Baseline):
    """Damper held at c = fraction x c_max (fraction 1: fully on, about 20 % of critical
    pitch damping for the SPM buoy on top of its own 3.5 %)."""

    fraction: float = 1.0
    actuator = "damper"

    def command(self, ch, n):
        return {"damper": np.full(n, 2.0 * self.fraction - 1.0)}


@dataclass
class PitchScheduledDamper(Baseline):
    """c = c_max min(1, |pitch| / threshold), threshold in units of the observation's pitch
    scale (0.5: full damping from 0.05 rad at the default pitch_scale 0.1 rad)."""

    threshold: float = 0.5
    actuator = "damper"

    def needs(self):
        return ("pitch",)

    def command(self, ch, n):
        frac = np.minimum(1.0, np.abs(ch["pitch"]) / self.threshold)
        return {"damper": 2.0 * frac - 1.0}


@dataclass
class SkyhookDamper(Baseline):
    """On-off skyhook on the rotation rate across the keel damper.

    The damper's moment on the hull is -c (theta2' - theta1'), theta2' the pitch rate,
    theta1' the tether angle's rate (rad/s). A sky-hooked damper would give -c theta2';
    the semi-active damper can only dissipate, so it is on (c = c_max) while
    theta2' (theta2' - theta1') > 0, i.e. while its moment opposes the pitch rate, and off
    otherwise; also off while |theta2'| < deadband pitch_scale w1 (rad/s; 0: never).
    theta1' is the backward difference of the tether-angle channel between control steps
    (memory: call reset(n)); the first step after a reset takes theta1' = 0.
    Default deadband 0: on a quick check (SPM, 2 w1, 3.44 cm, 60 s) deadbands 0.1 and 0.3
    saved 0.6 % and 2.5 % of the energy. In these seas the tether angle's rate is small and
    in phase with the pitch rate, so the damper is on nearly always and dissipates almost
    what constant c_max does (0.02 % less on SPM and TLSPAR).
    """

    deadband: float = 0.0
    actuator = "damper"

    def needs(self):
        return ("pitch_rate", "tether_angle")

    def command(self, ch, n):
        rate, angle = ch["pitch_rate"], ch["tether_angle"]
        last = self._remember("tether_angle", angle)
        angle_rate = (angle - last) / (self.control_dt * self.plant.w1)  # pitch_scale w1
        last[:] = angle
        relative = rate - angle_rate
        on = (rate * relative > 0) & (np.abs(rate) >= self.deadband)
        return {"damper": np.where(on, 1.0, -1.0)}


# ----------------------------------------------------------------------------- tensioner


@dataclass
class TensionRegulation(Baseline):
    """Stroke against the measured dynamic tension, within the ram's stroke and rate.

    target s = clip(gain dT / k_T, +-s_max), dT = (tension channel) x T0 the measured
    dynamic tension (N), k_T the quasi-static tension drop per metre paid out
    (`Plant.k_tension`, N/m), T0 the nominal pretension (or `pretension`, N); the command
    moves toward it by at most `slew` s_max per s (`_slewed`, below the ram's own rate
    limit). Paying out (s > 0) when the tension is high: gain 1 would cancel the measured
    deviation if the ram were instantaneous; the loop closes through the tension itself, so
    gain < 1 keeps it stable against the control step and the ram's lag.
    Defaults gain 0.5, slew 0.5 /s from a quick check (SPM, regular wave at 2 w1, 3.44 cm,
    60 s, seed 0) of gain 0.25, 0.5, 1 x slew 0.5, 2 /s: the RMS dynamic tension fell
    from 0.312 N (passive) to 0.286 N; at slew 2 /s the ram rang the line slack (1.5 N).
    """

    gain: float = 0.5
    slew: float = 0.5
    pretension: float | None = None
    actuator = "tensioner"

    def needs(self):
        return ("tension",)

    def command(self, ch, n):
        p = self.plant
        t0 = self.pretension or p.pretension
        target = self.gain * ch["tension"] * t0 / (p.k_tension * p.s_max)
        return {"tensioner": self._slewed(np.clip(target, -1.0, 1.0), self.slew)}


@dataclass
class AntiPumping(Baseline):
    """Parametric anti-pumping: stroke s = -s_max clip(gain (theta/ps) (theta'/(ps w1)),
    +-1) (ps the pitch scale, rad). Pulling in (s < 0) raises the tension and with it the
    pitch stiffness while the pitch moves away from upright (theta theta' > 0) and lets it
    drop on the way back, so the stiffness modulation takes energy out of the pitch mode
    instead of pumping it. The command moves by at most `slew` s_max per s (`_slewed`).
    Defaults gain 5 (full stroke once |theta theta'| reaches 0.2 ps^2 w1) and slew 0.5 /s
    from a quick check (SPM, 2 w1, 3.44 cm, 60 s) of gain 5, 20, 80 x slew 0.5, 2 /s: at
    slew 2 /s the sub-harmonic fell by 67-85 % but the ram rang the line slack; gain 5 at
    0.5 /s removed 29 % and kept the tension above 0.4 N (weak: see the report)."""

    gain: float = 5.0
    slew: float = 0.5
    actuator = "tensioner"

    def needs(self):
        return ("pitch", "pitch_rate")

    def command(self, ch, n):
        target = -np.clip(self.gain * ch["pitch"] * ch["pitch_rate"], -1, 1)
        return {"tensioner": self._slewed(target, self.slew)}


@dataclass
class Detuning(Baseline):
    """Stroke offset that detunes the floater from the Mathieu tongue of the present wave.

    A stroke offset s changes the installation's pretension to T0 - k_T s and so its pitch
    frequency w1(s) and tongues. At construction, for `offsets` strokes across the ram's
    range, the project's Floquet map (`tether_env.analysis.stability`, linear model of the
    floater installed at T0 - k_T s) gives the critical wave amplitude a_c(w; s) on a grid
    of wave frequencies w; the offset kept for each w is the one with the largest a_c
    (stable up to `RANK_LIMIT` x the breaking limit counts as infinite), ties broken by the
    distance |w / (2 w1(s)) - 1| from the principal tongue's centre. Online, the wave
    frequency is w_hat = w1 sqrt(<eta'^2> / <eta^2>) from exponential averages (time
    constant `tau`, s) of the elevation and elevation-rate channels (memory: call
    reset(n)); in an irregular sea it is the mean frequency sqrt(m2/m0), not the peak.
    The stroke target is the kept offset at the nearest grid frequency (0 until a wave is
    seen); the command moves toward it by at most `slew` s_max per s (`_slewed`: 0.1 /s,
    full stroke in 10 s, keeps the SPM line's ringing near +-0.1 N). `pretension` (N): the
    installation's (default nominal); the policy cannot see an installation error.
    Default tau 5 s: 3 wave periods of TLSPAR at 2 w1 and 15 of SPM.
    """

    tau: float = 5.0
    slew: float = 0.1
    pretension: float | None = None
    offsets: int = 7
    actuator = "tensioner"
    table: tuple = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self):
        super().__post_init__()
        self.table = detuning_table(self.floater, self.pretension, self.offsets)

    def needs(self):
        return ("elevation", "elevation_rate")

    def wave_frequency(self, ch: dict) -> np.ndarray:
        """w_hat (rad/s, NaN before any wave) of each member, updating the averages."""
        e2 = self._remember("elevation2", np.zeros_like(ch["elevation"]))
        r2 = self._remember("rate2", np.zeros_like(ch["elevation"]))
        alpha = 1.0 - math.exp(-self.control_dt / self.tau)
        e2 += alpha * (ch["elevation"] ** 2 - e2)
        r2 += alpha * (ch["elevation_rate"] ** 2 - r2)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(e2 > 0, self.plant.w1 * np.sqrt(r2 / e2), np.nan)

    def command(self, ch, n):
        w = self.wave_frequency(ch)
        omegas, strokes = self.table
        k = np.abs(np.nan_to_num(w, nan=-1.0)[:, None] - np.asarray(omegas)[None, :]).argmin(1)
        s = np.where(np.isfinite(w), np.asarray(strokes)[k], 0.0)
        return {"tensioner": self._slewed(s / self.plant.s_max, self.slew)}


RANK_LIMIT = 4.0  # Detuning ranks offsets by a_c up to this many breaking limits
DETUNING_OMEGAS = 31  # wave-frequency grid of the detuning table
DETUNING_SEARCH = {"levels": 8, "bisections": 6}  # a_c to about 2 %: enough to rank offsets


@lru_cache(maxsize=8)
def detuning_table(floater: str, pretension: float | None, offsets: int) -> tuple:
    """(wave frequencies (rad/s), best stroke offset at each (m)) of `Detuning`: the grid
    spans 1.5 w1 of the lowest installation to 2.5 w1 of the highest (within the hydro
    database's band); computed once per floater, pretension and number of offsets."""
    tongue = _tongue_map(floater, pretension, offsets)
    strokes, w1s, omegas, crit = tongue
    distance = np.abs(omegas[None, :] / (2.0 * w1s[:, None]) - 1.0)
    margin = np.where(np.isfinite(crit), crit, np.inf)
    best = [int(np.lexsort((distance[:, i], margin[:, i]))[-1]) for i in range(omegas.size)]
    return tuple(omegas.tolist()), tuple(float(strokes[j]) for j in best)


def _tongue_map(floater: str, pretension: float | None, offsets: int) -> tuple:
    """(strokes m, w1 at each rad/s, wave frequencies rad/s, a_c (strokes, omegas) m, NaN
    where stable up to RANK_LIMIT breaking limits) of the floater at T0 - k_T s."""
    from tether_env.analysis.linear import linear_model
    from tether_env.analysis.stability import (
        floquet_critical_amplitude,
        floquet_system,
        system_modes,
    )
    from tether_env.config.floater import load_floater
    from tether_env.dynamics.model import build_model
    from tether_env.hydro import database
    from tether_env.hydro.radiation import fit_for_floater
    from tether_env.waves.limits import amplitude_limit

    p = plant(floater)
    cfg = load_floater(floater)
    t0 = pretension or p.pretension
    db = database.load_for(cfg)
    radiation = fit_for_floater(cfg, db)  # the hull's: the same at every installation
    strokes = np.linspace(-p.s_max, p.s_max, offsets)
    systems = [floquet_system(linear_model(model=build_model(
        cfg.with_pretension(t0 - p.k_tension * s), db=db, state_space=radiation), db=db))
        for s in strokes]
    w1s = np.array([system_modes(s)["pitch"]["omega"] for s in systems])
    lo = max(1.5 * w1s.min(), float(db.omega[0]))
    hi = min(2.5 * w1s.max(), float(db.omega[-1]))
    omegas = np.linspace(lo, hi, DETUNING_OMEGAS)
    limit = RANK_LIMIT * np.array([amplitude_limit(w, cfg.water_depth, cfg.g) for w in omegas])
    crit = np.array([floquet_critical_amplitude(s, omegas, limit=limit, **DETUNING_SEARCH)
                     ["critical_amplitude"] for s in systems])
    return strokes, w1s, omegas, crit


# ----------------------------------------------------------------------------- both


@dataclass
class Combined(Baseline):
    """A damper law and a tensioner law together (the both-actuator envs): each commands
    its own actuator from the same observations; reset(n) resets both."""

    damper: Baseline | None = None
    tensioner: Baseline | None = None

    def __post_init__(self):
        for name in ("damper", "tensioner"):
            part = getattr(self, name)
            if part is None or part.actuator != name or part.env_id != env_name(self.env_id):
                raise ValueError(f"Combined needs a {name} baseline for {self.env_id}, got "
                                 f"{part!r}")
        super().__post_init__()

    def needs(self):
        return tuple(dict.fromkeys(self.damper.needs() + self.tensioner.needs()))

    def command(self, ch, n):
        return {**self.damper.command({c: ch[c] for c in self.damper.needs()}, n),
                **self.tensioner.command({c: ch[c] for c in self.tensioner.needs()}, n)}

    def reset(self, n: int = 1) -> None:
        self.damper.reset(n)
        self.tensioner.reset(n)


# ----------------------------------------------------------------------------- episodes


def rollout(env, policy, seed: int, options: dict | None = None) -> dict:
    """One episode: total reward, mean squared pitch (rad^2), steps, the env's
    episode_metrics and the RMS of the dynamic tension (tension channel x T0 of the episode,
    N; None if the env does not observe the tension)."""
    obs, start = env.reset(seed=seed, options=options)
    if hasattr(policy, "reset"):
        policy.reset(1)
    channels = env.unwrapped.settings.channels
    col = channels.index("tension") if "tension" in channels else None
    total, steps, tension2 = 0.0, 0, 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        if col is not None:
            tension2 += float(obs[col]) ** 2
        if terminated or truncated:
            break
    metrics = info["episode_metrics"]
    t0 = start["pretension"]
    return {"return": total, "mean_square_pitch": metrics["rms_pitch"] ** 2, "steps": steps,
            "metrics": metrics,
            "tension_rms": None if col is None else t0 * math.sqrt(tension2 / steps)}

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
stays passive: damper off (-1), stroke 0. A law's gains may also be (n,) arrays, one value
per member of an n-episode batch (how `agents.tuning` runs a whole grid in one batch).

The class defaults are untuned starting values; `agents.load_policy` builds each baseline
with the gains the tuning search (`agents.tuning`, `tether-agents tune`) shipped in
`agents/gains.json`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tether_env.envs.metrics import BAND as METRICS_BAND
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import CONTROLS, OBSERVATIONS

PITCH = OBSERVATIONS.index("pitch")
PASSIVE = {"damper": -1.0, "tensioner": 0.0}  # action of an actuator left alone
SKYHOOK_TAU = 5.0  # s: the skyhook's wave-frequency averages
SUB_SPAN = (1.0 - METRICS_BAND, 1.0 + METRICS_BAND)  # the skyhook's band centre, fraction of w1
SUB_Q = 2.0  # quality factor of each of the two resonators isolating the sub-harmonic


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
    r_wl: float  # m, waterplane radius sqrt(A_w / pi): the elevation channels' scale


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
                 k_tension=k_hs * k_line / (k_hs + k_line),
                 r_wl=math.sqrt(cfg.waterplane_area / math.pi))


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
        self._fresh: dict = {}  # key -> (n,) bool: members whose memory `key` restarts
        self._axes: dict = {}  # key -> the members' axis of that memory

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
        self._fresh = {}

    def reset_members(self, members) -> None:
        """Forget the memory of some members of the current batch only (indices, or an (n,)
        bool mask): their next step is the first of a new episode, as after reset(n); the
        other members carry on (a vector env's autoreset)."""
        for key, value in (self._memory or {}).items():
            mask = np.zeros(value.shape[self._axes[key]], bool)
            mask[members] = True
            self._fresh[key] = self._fresh.get(key, False) | mask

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

    def _subharmonic(self, pitch: np.ndarray, rate: np.ndarray,
                     centre: np.ndarray | None = None) -> tuple:
        """(pitch, pitch rate) channels band-passed around w1, or around `centre` (rad/s,
        one per member) (memory): each through two cascaded resonators (unit gain and zero
        phase at the centre, quality factor SUB_Q) at the control rate, so the sub-harmonic
        passes and the harmonic at twice the centre is attenuated about 10x."""
        if centre is None:
            w0 = self.plant.w1 * self.control_dt
            alpha = math.sin(w0) / (2.0 * SUB_Q)
            cos = math.cos(w0)
        else:
            w0 = centre * self.control_dt
            alpha, cos = np.sin(w0) / (2.0 * SUB_Q), np.cos(w0)
        b0, a1, a2 = alpha / (1 + alpha), -2 * cos / (1 + alpha), (1 - alpha) / (1 + alpha)
        state = self._remember("subharmonic", np.zeros((2, 2, 4, pitch.size)))
        out = []
        for k, x in enumerate((pitch, rate)):
            for section in state[k]:
                x1, x2, y1, y2 = section.copy()
                y = b0 * (x - x2) - a1 * y1 - a2 * y2
                section[:] = (x, x1, y, y1)
                x = y
            out.append(x)
        return out[0], out[1]

    def subharmonic_estimate(self) -> tuple | None:
        """(y, v) of every member after the last call: the pitch (pitch_scale units) and
        pitch rate (pitch_scale w1) band-passed around the sub-harmonic (`_subharmonic`);
        None for a law that keeps no such estimate."""
        state = (self._memory or {}).get("subharmonic")
        if state is None:
            return None
        return state[0, -1, 2].copy(), state[1, -1, 2].copy()

    def _mean(self, key: str, x: np.ndarray, tau) -> np.ndarray:
        """Exponential average (time constant tau, s; a scalar or one per member) of x,
        kept in memory `key`."""
        mean = self._remember(key, np.zeros_like(x))
        mean += (1.0 - np.exp(-self.control_dt / np.asarray(tau))) * (x - mean)
        return mean

    def _wave_frequency(self, eta: np.ndarray, tau) -> tuple:
        """(w_hat (rad/s, NaN before any wave), cos(w_hat dt), (eta_{k-1}, eta_{k-2})) of each
        member from the elevation channel eta at the control steps (memory): w_hat =
        arccos(<eta_{k-1} (eta_k + eta_{k-2})> / <2 eta_{k-1}^2>) / dt, averages of time
        constant tau (s); exact for a sinusoid at any window (eta_k + eta_{k-2} =
        2 cos(w dt) eta_{k-1}), the mean frequency sqrt(m2 / m0) to O(w dt)^2 in a sea."""
        before = self._remember("elevations", np.zeros((2, eta.size)))  # eta_{k-1}, eta_{k-2}
        e2 = self._mean("elevation2", eta ** 2, tau)
        cross = self._mean("cross", before[0] * (eta + before[1]), tau)
        square = self._mean("square", 2.0 * before[0] ** 2, tau)
        with np.errstate(divide="ignore", invalid="ignore"):
            cosine = np.clip(np.nan_to_num(cross / square), -1.0, 1.0)
        previous = before.copy()
        before[1], before[0] = before[0], eta
        omega = np.where((e2 > 0) & (square > 0), np.arccos(cosine) / self.control_dt, np.nan)
        return omega, cosine, previous

    def _remember(self, key: str, initial: np.ndarray, axis: int = -1) -> np.ndarray:
        """The memory `key` of the current batch (an array with the n members along `axis`;
        `initial` after a reset, and for the members restarted by `reset_members`)."""
        if self._memory is None:
            self._memory = {}
        value = self._memory.setdefault(key, np.array(initial, np.float64))
        self._axes[key] = axis
        if value.shape != np.shape(initial):
            raise ValueError(f"{type(self).__name__} remembers {value.shape[axis]} episodes "
                             f"but got {np.shape(initial)[axis]} observations: call reset(n)")
        fresh = self._fresh.pop(key, None)
        if fresh is not None and fresh.any():
            where = [slice(None)] * value.ndim
            where[axis] = fresh
            value[tuple(where)] = np.asarray(initial, np.float64)[tuple(where)]
        return value


# ----------------------------------------------------------------------------- damper


@dataclass
class Passive(Baseline):
    """Every actuator passive: damper off (c = 0), stroke 0. The uncontrolled floater."""


@dataclass
class ConstantDamper(Baseline):
    """Damper held at c = fraction x c_max (fraction 1: fully on, about 20 % of critical
    pitch damping for the SPM buoy on top of its own 3.5 %). A fixed reference, not tuned."""

    fraction: float = 1.0
    actuator = "damper"

    def command(self, ch, n):
        return {"damper": np.full(n, 2.0 * self.fraction - 1.0)}


@dataclass
class PitchScheduledDamper(Baseline):
    """Damper scheduled on the sub-harmonic pitch amplitude.

    A = sqrt(y^2 + v^2) with y, v the pitch and pitch-rate channels band-passed around w1
    (`_subharmonic`: two resonators, Q = SUB_Q; the harmonic pitch at 2 w1, about 0.1 rad
    in tongue seas, is attenuated 10x), in pitch_scale units; c = c_max
    clip((A - deadband) / threshold, 0, 1): off while the sub-harmonic is below `deadband`,
    fully on once it exceeds deadband + threshold (both in pitch_scale units)."""

    threshold: float = 0.5
    deadband: float = 0.0
    actuator = "damper"

    def needs(self):
        return ("pitch", "pitch_rate")

    def command(self, ch, n):
        y, v = self._subharmonic(ch["pitch"], ch["pitch_rate"])
        frac = np.clip((np.hypot(y, v) - self.deadband) / self.threshold, 0.0, 1.0)
        return {"damper": 2.0 * frac - 1.0}


@dataclass
class SkyhookDamper(Baseline):
    """On-off skyhook on the sub-harmonic pitch rate, against the rotation across the damper.

    The sub-harmonic is isolated around half the wave frequency (the principal tongue's
    response is at exactly w / 2, wherever the installation puts w1): w_hat from the
    elevation channel (`_wave_frequency`, averages of SKYHOOK_TAU s), the band's centre
    w_hat / 2 held within SUB_SPAN x w1, w1 until a wave is seen (and always, if the
    env does not observe the elevation). Centred on the nominal
    w1 instead, the band's phase lag at 0.8 T0 (pitch frequency about 0.9 w1) switched
    the damper late enough to leave 13 % of the passive sub-harmonic on TLSPAR.

    The damper's moment on the hull is -c (theta2' - theta1'), theta2' the pitch rate,
    theta1' the tether angle's rate. The semi-active damper can only dissipate, so it is on
    (c = level c_max) while v (theta2' - theta1') > 0 and |v| > deadband, v the pitch rate
    band-passed around w1 (`_subharmonic`), i.e. while its moment opposes the sub-harmonic
    motion; off otherwise (deadband and v in pitch_scale w1 units). Below the deadband the
    damper stays off, so it spends nothing until a sub-harmonic appears. theta1' is the
    backward difference of the tether-angle channel between control steps (memory: call
    reset(n)); the first step after a reset takes theta1' = 0."""

    deadband: float = 0.0
    level: float = 1.0
    actuator = "damper"

    def needs(self):
        wave = ("elevation",) if "elevation" in self.observations else ()
        return ("pitch", "pitch_rate", "tether_angle") + wave

    def command(self, ch, n):
        rate, angle = ch["pitch_rate"], ch["tether_angle"]
        centre = None
        if "elevation" in ch:
            w1 = self.plant.w1
            omega, _, _ = self._wave_frequency(ch["elevation"], SKYHOOK_TAU)
            centre = np.clip(np.nan_to_num(0.5 * omega, nan=w1), SUB_SPAN[0] * w1,
                             SUB_SPAN[1] * w1)
        _, v = self._subharmonic(ch["pitch"], rate, centre)
        last = self._remember("tether_angle", angle)
        angle_rate = (angle - last) / (self.control_dt * self.plant.w1)  # pitch_scale w1
        last[:] = angle
        on = (v * (rate - angle_rate) > 0) & (np.abs(v) > self.deadband)
        return {"damper": np.where(on, 2.0 * self.level - 1.0, -1.0)}


# ----------------------------------------------------------------------------- tensioner


@dataclass
class TensionRegulation(Baseline):
    """Stroke against the measured dynamic tension, within the ram's stroke and rate.

    target s = clip(gain dT / k_T, +-s_max), dT = (tension channel) x T0 the measured
    dynamic tension (N), k_T the quasi-static tension drop per metre paid out
    (`Plant.k_tension`, N/m), T0 the nominal pretension (or `pretension`, N); the command
    moves toward it by at most `slew` s_max per s (`_slewed`; the ram's own limit is
    s_rate / s_max, 10 /s on both floaters). Paying out (s > 0) when the tension is high:
    gain 1 would cancel the measured deviation if the ram were instantaneous; the loop
    closes through the tension itself, one control step late, so a lower gain keeps it
    stable. The dynamic tension it fights is at the wave frequency (2 w1), where a stroke
    of s_max needs 2 w1 s_max of rate and the control step is 1/7 to 1/10 of a period.
    It cannot remove the sub-harmonic without ringing the line: with slews of 9-20 /s it
    removed most of it only by breaking the tether (SPM, gain 0.36, slew 20 /s: every
    tuning episode ended "breaking"); among gains that keep the line intact, the tuned ones
    remove 26 % on average on held-out SPM tongue cells (worst -51 %) and -2 % on TLSPAR."""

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
    """Parametric anti-pumping: a stiffness modulation that takes energy out of the pitch.

    With y, v the pitch and pitch rate band-passed around w1 (`_subharmonic`, pitch_scale
    units) of a sub-harmonic y = A sin(phi), v = A cos(phi): y v = A^2 sin(2 phi) / 2 and
    (v^2 - y^2) / 2 = A^2 cos(2 phi) / 2. Stroke target s = -s_max clip(gain
    (y v cos(lead) + (v^2 - y^2) sin(lead) / 2), +-1): with lead 0, pulling in (s < 0)
    raises the tension and the pitch stiffness while the pitch moves away from upright
    (y v > 0) and lowers it on the way back, so d(energy)/dt = k'(t) theta^2 / 2 < 0 on
    average; `lead` (rad of the modulation at 2 phi) advances it against the control step
    and the ram's lag. The command moves by at most `slew` s_max per s (`_slewed`).
    Tuned (line intact): removes 99 % of the held-out SPM sub-harmonic but spends 10x the
    damper's energy; on TLSPAR 48 % on average, worse than passive in some cells."""

    gain: float = 5.0
    slew: float = 0.5
    lead: float = 0.0
    actuator = "tensioner"

    def needs(self):
        return ("pitch", "pitch_rate")

    def command(self, ch, n):
        y, v = self._subharmonic(ch["pitch"], ch["pitch_rate"])
        phase = y * v * np.cos(self.lead) + 0.5 * (v * v - y * y) * np.sin(self.lead)
        target = -np.clip(self.gain * phase, -1.0, 1.0)
        return {"tensioner": self._slewed(target, self.slew)}


@dataclass
class Detuning(Baseline):
    """Stroke offset that detunes the installation from the Mathieu tongue of the wave,
    keeping the line taut.

    A stroke s (m, + pays out) changes the line tension to T - k_T s, T the installation's
    pretension, and so its pitch frequency and tongues. The project's linear model installed
    at each tension of a grid spanning 0.7 T0 - k_T s_max to 1.3 T0 + k_T s_max gives, per
    wave frequency, the Floquet critical amplitude a_c (`tether_env.analysis.stability`;
    stable up to `RANK_LIMIT` x the breaking limit counts as infinite) and the slack
    amplitude a_s at which the linear dynamic tension reaches the static tension
    (`slack_amplitude`). For the estimates w_hat, T_hat, a_hat the target is the offset, of
    `OFFSETS` across +-s_max, that keeps the line taut or nearly (a_hat < SLACK_TOLERANCE
    a_s at tension T_hat - k_T s) with the largest a_c, ties broken by the distance
    |w / (2 w1) - 1| from the principal tongue's centre; if none does, the one with the
    largest a_s. Once the offset nearest the last command is out of the tongue (taut,
    a_c > a_hat), a target's a_c counts as the smallest a_c of the offsets the stroke passes
    on its way there (a slew back through the tongue lets the pitch grow); the held target
    is kept while it stays (nearly) taut and its a_c so counted is at least `HOLD` x the
    best's, so that estimate jitter near a grid boundary does not flip it
    (`detuning_offset`). The linear tongue ends where the line goes slack: paying out deep
    into slack (TLSPAR, 9 cm at 2.08 w1: a_hat 1.3 a_s) makes the pitch larger than passive
    although a_c grows there, while a wave just above the linear a_s slackens the line for
    a small part of a cycle only: at 2.1 w1 and a = 3 a_c (a_hat 1.04 a_s at the offset
    +2/3 s_max, 0.4 s of slack a minute) that offset removes the sub-harmonic and every
    taut one pumps it.

    Online estimates (memory: call reset(n)), from exponential averages of time constant
    `tau` (s): w_hat = arccos(<eta_{k-1} (eta_k + eta_{k-2})> / <2 eta_{k-1}^2>) / dt from
    the elevation at the control steps k, dt apart (exact for a sinusoid at any averaging
    window, as eta_k + eta_{k-2} = 2 cos(w dt) eta_{k-1}; in an irregular sea the mean
    frequency sqrt(m2/m0) to O(w dt)^2); a_hat (m) the peak of the elevation's
    envelope sqrt(eta^2 + (eta' / w_hat)^2), released with time constant tau (a regular
    wave's amplitude as it ramps up; the larger waves of an irregular sea, those that slack
    the line); T_hat, in a regular wave, from the tension ripple per metre of wave
    (`ripple_pretension`: f_z / T, read against the table's linear f_z) once that can be
    read and says the installation is more than RIPPLE_DEADBAND off the nominal, otherwise
    from the tension channel's mean. The channel is T_line / T - 1: its
    average is (d - k_T s) / T, d the wave's mean tension drift, so a least-squares fit of
    <tension> = a <eta^2> + b <s> over the episode (the stroke channel gives s) yields
    T_hat = -k_T s_max / b once the stroke has moved (until then, and when the fit is
    ill-conditioned, the nominal T0 or `pretension`; clipped to 0.7-1.3 T0). Steps within
    tau s of a slack instant (tension channel <= SLACK_CHANNEL) stay out of the fit: the
    snatch loads raise the mean tension, which reads as a smaller k_T s / T. Once a fit has
    given T_hat, T_hat stays at the last good fit while the fit is ill-conditioned. The command
    moves toward the target by at most `slew` s_max per s (`_slewed`), or ESCAPE_SLEW if
    that is faster while the offset nearest the last command is in the tongue or slacks
    the line (there the pitch grows within a few periods); 0 until a wave is seen.

    Closed-loop safeguard (the map is linear and its a_c only about 2 % exact, so an
    offset just outside the mapped tongue can still pump the pitch): E (rad), the amplitude
    of the pitch's component at the sub-harmonic frequency v = w_hat / 2, is the modulus of
    the analytic signal p - i p' / v of the pitch and pitch rate band-passed around w1
    (`_subharmonic`), demodulated by exp(-i v t) (v integrated over the steps) and averaged
    exponentially over one sub-harmonic period 2 pi / v (which leaves of the harmonic pitch
    at w = 2 v, already attenuated about 10x by the band-pass, about 16 %); it is watched
    while the command sits on the held target: from DWELL sub-harmonic periods after
    the command got there, DWELL_CROSSED if the way there passed offsets in the tongue or
    slack (the average's lag and the ring of the move pass), its least
    value is kept; once E exceeds GROWTH x that least value and GROWTH_FLOOR rad, the
    sub-harmonic is growing at this offset (with GROWTH 2 and growth rates of 0.02-0.2 /s,
    after 3.5-35 s), and the offset is marked failed for the rest of the episode (memory per
    member). A failed offset counts as inside the tongue (a_c 0): it ranks below every taut
    offset that has not failed, the hold rule lets it go, and a command sitting on it
    leaves at ESCAPE_SLEW; if every offset has failed, the tie among them goes to the
    distance from the tongue's centre. A decaying or steady sub-harmonic never marks an
    offset."""

    tau: float = 5.0
    slew: float = 0.1
    pretension: float | None = None
    actuator = "tensioner"

    @property
    def table(self) -> TongueTable:
        """The floater's `TongueTable`, built (or read from the disk cache) at first use."""
        return detuning_table(self.floater)

    def needs(self):
        return ("pitch", "pitch_rate", "tension", "stroke", "elevation", "elevation_rate")

    def subharmonic_envelope(self, ch: dict, omega: np.ndarray) -> np.ndarray:
        """(E (rad), v (rad/s)) of each member (class docstring), updating the average;
        v = w1 before a wave frequency is estimated."""
        w1 = self.plant.w1
        p, r = self._subharmonic(ch["pitch"], ch["pitch_rate"])
        v = np.where(np.isfinite(omega) & (omega > 0), 0.5 * np.nan_to_num(omega), w1)
        phase = self._remember("sub_phase", np.zeros_like(v))
        phase += v * self.control_dt
        analytic = (p - 1j * r * w1 / v) * np.exp(-1j * phase)  # S e^{i psi} at v
        mean = self._remember("sub_demodulated", np.zeros((2, v.size)))
        gain = 1.0 - np.exp(-self.control_dt * v / (2.0 * math.pi))
        mean[0] += gain * (analytic.real - mean[0])
        mean[1] += gain * (analytic.imag - mean[1])
        return self.pitch_scale * np.hypot(mean[0], mean[1]), v

    def failed_offsets(self, envelope: np.ndarray, held: np.ndarray, now: np.ndarray,
                       period_rate: np.ndarray) -> np.ndarray:
        """(n, OFFSETS) bool: the offsets marked failed (class docstring), marking the held
        target (m, NaN: none) failed if E grew by GROWTH while the command `now` (m) sat
        on it; `period_rate` is v (rad/s)."""
        n = envelope.size
        failed = self._remember("failed", np.zeros((n, OFFSETS)), axis=0)
        least = self._remember("least_envelope", np.full(n, np.inf))
        dwell = self._remember("dwell", np.zeros(n))  # s the command has sat on the target
        crossed = self._remember("crossed", np.zeros(n))  # 1: the move passed the tongue
        at = np.isfinite(held) & (np.abs(now - np.nan_to_num(held)) <= 1e-6 * self.plant.s_max)
        inside = self._remember("inside", np.zeros(n))  # last step's (`command`)
        crossed[:] = np.where(at, crossed, np.maximum(inside, crossed * (dwell == 0)))
        dwell[:] = np.where(at, dwell + self.control_dt, 0.0)
        periods = np.where(crossed > 0, DWELL_CROSSED, DWELL)
        there = dwell > periods * 2.0 * math.pi / period_rate
        least[:] = np.where(there, np.minimum(least, envelope), np.inf)
        grown = there & (envelope > GROWTH * least) & (envelope > GROWTH_FLOOR)
        j = _nearest(self.table.strokes, np.nan_to_num(held))
        failed[np.flatnonzero(grown), j[grown]] = 1.0
        least[grown] = np.inf
        return failed > 0

    def wave_frequency(self, ch: dict) -> np.ndarray:
        """w_hat (rad/s, NaN before any wave) of each member, updating the averages and the
        sea's irregularity."""
        omega, cosine, before = self._wave_frequency(ch["elevation"], self.tau)
        self.sea_irregularity(ch["elevation"], before, cosine)
        return omega

    def wave_amplitude(self, ch: dict, omega: np.ndarray) -> np.ndarray:
        """a_hat (m) of each member: the envelope sqrt(eta^2 + (eta' / w_hat)^2) (a regular
        wave's amplitude at once), held at its peak and released with time constant tau."""
        r = self.plant.r_wl
        with np.errstate(divide="ignore", invalid="ignore"):
            rate = np.where(omega > 0, ch["elevation_rate"] * self.plant.w1 / omega, 0.0)
        envelope = r * np.hypot(ch["elevation"], np.nan_to_num(rate))
        peak = self._remember("amplitude", np.zeros_like(envelope))
        peak[:] = np.maximum(envelope, peak * np.exp(-self.control_dt / np.asarray(self.tau)))
        return peak.copy()

    def pretension_estimate(self, ch: dict, omega: np.ndarray,
                            envelope: np.ndarray) -> np.ndarray:
        """T_hat (N) of each member (class docstring): the tension ripple's
        (`ripple_pretension`) where it can be read and differs from the nominal by more
        than RIPPLE_DEADBAND (its own accuracy), else the fit's, updating both."""
        ripple = self.ripple_pretension(ch, omega, envelope)
        p = self.plant
        x1 = self._memory["elevation2"]  # <eta^2>, updated by wave_frequency first
        x2 = self._average("stroke_mean", ch["stroke"])
        y = self._average("tension_mean", ch["tension"])
        sums = self._remember("fit", np.zeros((6, x1.size)))
        since = self._memory["since_slack"]  # s since a slack instant (ripple_pretension's)
        taut = since > self.tau  # no slack within the averages' memory (about tau)
        sums += taut * np.array([x1 * x1, x1 * x2, x2 * x2, x1 * y, x2 * y, np.ones_like(x1)])
        s11, s12, s22, v1, v2, count = sums
        det = s11 * s22 - s12 * s12
        ok = (s22 > FIT_STROKE ** 2 * count) & (det > 1e-6 * s11 * s22)
        b = np.where(ok, (s11 * v2 - s12 * v1) / np.where(ok, det, 1.0), 0.0)
        nominal = float(self.pretension or p.pretension)
        last = self._remember("pretension_fit", np.full(x1.size, nominal))  # else the nominal
        last[:] = np.where(b < 0, -p.k_tension * p.s_max / np.where(b < 0, b, -1.0), last)
        off = np.isfinite(ripple) & (np.abs(ripple / nominal - 1.0) > RIPPLE_DEADBAND)
        return np.clip(np.where(off, ripple, last), PRETENSION_SPAN[0] * p.pretension,
                       PRETENSION_SPAN[1] * p.pretension)

    def ripple_pretension(self, ch: dict, omega: np.ndarray,
                          envelope: np.ndarray) -> np.ndarray:
        """T_hat (N; NaN while it cannot be read) from the tension ripple of a regular wave:
        the tension channel's component at the wave frequency per metre of elevation,
        |g| = 2 |<c zeta*>| / <|zeta|^2> with zeta = eta - i eta' / w_hat the elevation's
        analytic signal, is f_z / T (the line's dynamic tension per metre of wave over the
        pretension). The table's linear slack amplitude a_s(T_l) = T_l / f_z(T_l) at the line
        tension T_l = T - k_T s gives f_z, so T = f_z(T_hat - k_T s) / |g| (two fixed-point
        passes from T0). The averages (time constant RIPPLE_TAU) take the steps where the
        linear ripple holds: line taut for RIPPLE_GUARD s, sub-harmonic envelope E below
        RIPPLE_PITCH (its tension at 2 x w / 2 = w would bias |g|); the estimate is read
        once they hold RIPPLE_WEIGHT of a full average, and only while the sea is regular
        (`sea_irregularity` below IRREGULAR_LIMIT: in a spectrum f_z varies across the
        frequencies and |g| is no longer f_z(w_hat) / T); a reading beyond the table's
        PRETENSION_SPAN by more than RIPPLE_DEADBAND (no ripple, a line that does not
        follow the linear model) is not used."""
        p, table = self.plant, self.table
        with np.errstate(divide="ignore", invalid="ignore"):
            w = np.where(omega > 0, omega, np.nan)
            zeta = p.r_wl * (ch["elevation"] - 1j * ch["elevation_rate"] * p.w1 / w)
        since = self._remember("since_slack", np.full(w.size, np.inf))  # s (the fit's too)
        since[:] = np.where(ch["tension"] <= SLACK_CHANNEL, 0.0, since + self.control_dt)
        mean = self._remember("ripple_mean", np.zeros(w.size))  # the channel's recent mean
        mean += (1.0 - math.exp(-self.control_dt / RIPPLE_GUARD)) * (ch["tension"] - mean)
        c = ch["tension"] - mean
        use = np.isfinite(zeta) & (since > 2.0 * RIPPLE_GUARD) & (envelope < RIPPLE_PITCH)
        sums = self._remember("ripple", np.zeros((4, w.size)))
        z = np.nan_to_num(zeta)
        gain = (1.0 - math.exp(-self.control_dt / RIPPLE_TAU)) * use
        for k, x in enumerate((c * z.real, -c * z.imag,
                               np.abs(z) ** 2, np.ones_like(gain))):
            sums[k] += gain * (x - sums[k])
        rest = math.exp(-self.control_dt / RIPPLE_GUARD)
        lag = np.exp(-1j * np.nan_to_num(w) * self.control_dt)
        high_pass = np.abs(rest * (1.0 - lag) / (1.0 - rest * lag))  # the mean's removal at w
        with np.errstate(divide="ignore", invalid="ignore"):
            g = 2.0 * np.hypot(sums[0], sums[1]) / (sums[2] * high_pass)
        grid = np.broadcast_to(np.arange(table.tensions.size), (w.size, table.tensions.size))
        at = _interpolator(table.omegas, np.nan_to_num(w, nan=table.omegas[0]), grid)
        force = table.tensions[None, :] / at(table.slack)  # f_z (N/m) at each grid tension
        stroke = ch["stroke"] * p.s_max
        t_hat = np.full(w.size, p.pretension)
        members = np.arange(w.size)
        for _ in range(2):
            x = np.interp(t_hat - p.k_tension * stroke, table.tensions,
                          np.arange(table.tensions.size, dtype=float))  # fractional row
            k = np.minimum(np.nan_to_num(x).astype(int), table.tensions.size - 2)
            f = force[members, k] + (x - k) * (force[members, k + 1] - force[members, k])
            with np.errstate(divide="ignore", invalid="ignore"):
                t_hat = f / g
        low, high = (PRETENSION_SPAN[0] - RIPPLE_DEADBAND, PRETENSION_SPAN[1] + RIPPLE_DEADBAND)
        ready = ((sums[3] > RIPPLE_WEIGHT) & (t_hat > low * p.pretension)
                 & (t_hat < high * p.pretension)
                 & (self._memory["irregularity"] < IRREGULAR_LIMIT))
        return np.where(ready, t_hat, np.nan)

    def sea_irregularity(self, eta: np.ndarray, before: np.ndarray,
                         cosine: np.ndarray) -> np.ndarray:
        """R = <r^2> / <((2 - 2 cos(w_hat dt)) eta_{k-1})^2>, r = eta_k + eta_{k-2} -
        2 cos(w_hat dt) eta_{k-1} the residual of a sinusoid's three-term recurrence (memory):
        0 for a regular wave (also while it ramps up), about the mean of ((w^2 - w_hat^2) /
        w_hat^2)^2 over a spectrum's components (0.1-0.3 for JONSWAP seas)."""
        r = eta + before[1] - 2.0 * cosine * before[0]
        curvature = (2.0 - 2.0 * cosine) * before[0]
        residual = self._average("residual2", r ** 2)
        scale = self._average("curvature2", curvature ** 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.where(scale > 0, residual / scale, np.inf)
        self._remember("irregularity", np.full(eta.size, np.inf))[:] = out
        return out

    def command(self, ch, n):
        w = self.wave_frequency(ch)
        a = self.wave_amplitude(ch, w)
        envelope, v = self.subharmonic_envelope(ch, w)
        t_hat = self.pretension_estimate(ch, w, envelope)
        self._remember("estimates", np.zeros((4, n)))[:] = w, a, t_hat, envelope
        held = self._remember("target", np.full(n, np.nan))
        now = self._remember("stroke", np.zeros(n)) * self.plant.s_max  # the last command
        failed = self.failed_offsets(envelope, held, now, v)
        s, inside = detuning_offset(self.table, np.nan_to_num(w, nan=-1.0), t_hat, a, held,
                                    now, failed)
        s = np.where(np.isfinite(w), s, 0.0)
        held[:] = np.where(np.isfinite(w), s, np.nan)
        self._remember("inside", np.zeros(n))[:] = inside
        slew = np.where(inside, np.maximum(self.slew, ESCAPE_SLEW), self.slew)
        return {"tensioner": self._slewed(s / self.plant.s_max, slew)}

    def _average(self, key: str, x: np.ndarray) -> np.ndarray:
        """Exponential average (time constant tau, s) of x, kept in memory `key`."""
        return self._mean(key, x, self.tau)

    def offset_margins(self) -> tuple:
        """After a call: a_c / a_hat and a_s / a_hat (n, OFFSETS) of each candidate offset
        (the table's rows at the grid pretension nearest T_hat, `detuning_offset`; NaN off
        the grid and before a wave is seen, inf where stable), a_hat (m, NaN before a wave)
        and the sub-harmonic envelope E (rad)."""
        w, a, t_hat, envelope = (self._memory or {}).get("estimates", np.full((4, 0), np.nan))
        table, n = self.table, w.size
        valid, at = _offset_rows(table, np.nan_to_num(w, nan=table.omegas[0]), t_hat)
        valid &= np.isfinite(w)[:, None]
        amplitude = np.where(np.isfinite(w), a, np.nan)
        with np.errstate(divide="ignore", invalid="ignore"):
            critical = np.where(valid, at(table.critical) / amplitude[:, None], np.nan)
            slack = np.where(valid, at(table.slack) / amplitude[:, None], np.nan)
        return critical.reshape(n, -1), slack.reshape(n, -1), amplitude, envelope


SLACK_TOLERANCE = 1.1  # Detuning counts an offset as taut up to this many linear a_s
SLACK_CHANNEL = -0.95  # tension channel (T_line / T - 1) at or below which the line is slack
FIT_STROKE = 0.2  # Detuning fits the pretension once the RMS averaged stroke / s_max exceeds it
RANK_LIMIT = 4.0  # Detuning ranks offsets by a_c up to this many breaking limits
ESCAPE_SLEW = 0.3  # s_max per s: Detuning's least slew while its stroke is in the tongue
# (1 s_max per s rang the TLSPAR line slack at the start of episodes)
HOLD = 0.9  # Detuning keeps its target while its a_c is at least this fraction of the best's
GROWTH = 2.0  # Detuning marks its offset failed once the sub-harmonic envelope grows this much
DWELL_CROSSED = 4.0  # ... and after a move through the tongue or slack (its ring decays)
DWELL = 2.0  # sub-harmonic periods on a target before Detuning starts judging its growth
GROWTH_FLOOR = 0.01  # rad: ... and exceeds this (half the suites' 0.02 rad tongue mark)
RIPPLE_TAU = 10.0  # s: Detuning's averages of the tension ripple
RIPPLE_GUARD = 1.0  # s: the ripple's channel mean (high-pass); its averages wait 2x this
# after a slack instant
RIPPLE_PITCH = 0.01  # rad: the ripple's averages pause while the sub-harmonic envelope exceeds it
RIPPLE_DEADBAND = 0.08  # the ripple's pretension replaces the fit's only this far from T0
# (it reads 1-4 % off in taut regular waves, up to 6 % while the line nearly slacks)
RIPPLE_WEIGHT = 0.5  # fraction of a full average the ripple needs before T is read from it
IRREGULAR_LIMIT = 0.01  # sea_irregularity below which the sea counts as regular
DETUNING_OMEGAS = 31  # wave-frequency grid of the detuning table
DETUNING_SEARCH = {"levels": 8, "bisections": 6}  # a_c to about 2 %: enough to rank offsets
OFFSETS = 7  # stroke offsets of Detuning across +-s_max (the tension grid's step is
# k_T s_max / 3, so each offset lands on a grid tension)
PRETENSION_SPAN = (0.7, 1.3)  # installation pretensions the table covers, fraction of T0


@dataclass(frozen=True, eq=False)
class TongueTable:
    """What `Detuning` ranks its offsets by, on a grid of line tensions x wave frequencies.

    Row i - j is the tension T_i - k_T strokes[j] (the tension grid's step is k_T s_max /
    (OFFSETS // 2)); critical and slack are wave amplitudes (m): a_c (inf where stable up to
    RANK_LIMIT breaking limits) and the linear slack amplitude; distance is
    |w / (2 w1(T)) - 1|."""

    tensions: np.ndarray  # (m,) N
    omegas: np.ndarray  # (k,) rad/s
    critical: np.ndarray  # (m, k) m
    slack: np.ndarray  # (m, k) m
    distance: np.ndarray  # (m, k)
    strokes: np.ndarray  # (OFFSETS,) m, the candidate offsets


@lru_cache(maxsize=8)
def detuning_table(floater: str) -> TongueTable:
    """The `TongueTable` of a floater, computed once per floater (and machine:
    `agents.disk_cache`; the first build takes 13-16 s per floater on this machine)."""
    from agents.disk_cache import cached_arrays

    tensions, w1s, omegas, crit, slack = cached_arrays(
        "tongue_map", _tongue_map_key(floater), lambda: _tongue_map(floater))
    p = plant(floater)
    half = OFFSETS // 2
    return TongueTable(tensions=tensions, omegas=omegas,
                       critical=np.where(np.isfinite(crit), crit, np.inf), slack=slack,
                       distance=np.abs(omegas[None, :] / (2.0 * w1s[:, None]) - 1.0),
                       strokes=np.arange(-half, half + 1) * p.s_max / half)


def _tongue_map_key(floater: str) -> str:
    from tether_env.config.floater import load_floater

    return repr(load_floater(floater))


def prefetch_detuning_tables(floaters) -> object | None:
    """Start building the tongue maps of `floaters` that the disk cache lacks in a
    background process (they take 13-16 s each while the caller compiles and runs other
    work); returns the process (join it before the tables are used) or None."""
    import multiprocessing

    from agents.disk_cache import is_cached

    missing = sorted(f for f in set(floaters) if not is_cached("tongue_map", _tongue_map_key(f)))
    if not missing:
        return None
    process = multiprocessing.get_context("spawn").Process(
        target=_build_tables, args=(missing,), daemon=True)
    process.start()
    return process


def _build_tables(floaters: list[str]) -> None:
    for floater in floaters:
        detuning_table(floater)


def detuning_offset(table: TongueTable, omega: np.ndarray, pretension: np.ndarray,
                    amplitude: np.ndarray, held: np.ndarray | None = None,
                    current: np.ndarray | None = None,
                    failed: np.ndarray | None = None) -> tuple:
    """(stroke (m), whether the stroke now is inside the tongue or slacks the line) of
    each member: the stroke is `Detuning`'s choice at the grid pretension nearest
    `pretension` (N), the table interpolated linearly to `omega` (rad/s), for a wave of
    `amplitude` (m). `current` (m; None: 0) is the stroke now: while its offset is out of
    the tongue (a_c > amplitude, line taut), a target's a_c counts as the smallest a_c of
    the offsets the stroke passes on its way there (the offset now excluded, unless it is
    the target); from inside the tongue the target's own a_c counts. `held` (m, NaN: none)
    is the target kept under the HOLD rule. `failed` ((n, OFFSETS) bool; None: none) marks
    offsets seen to pump the pitch: they count as in the tongue (a_c 0) and rank below
    every taut offset that has not failed. An offset counts as taut while
    `amplitude` < SLACK_TOLERANCE a_s."""
    strokes = table.strokes
    n = omega.size
    valid, at = _offset_rows(table, omega, pretension)
    slack = at(table.slack)
    taut = valid & (amplitude[:, None] < slack)
    now = _nearest(strokes, np.zeros(n) if current is None else current)
    failed = np.zeros(valid.shape, bool) if failed is None else np.asarray(failed, bool)
    critical = np.where(valid, np.where(failed, 0.0, at(table.critical)), -np.inf)
    members = np.arange(n)
    passed = np.where(_PATHS[now], critical[:, None, :], np.inf).min(-1)  # (n, OFFSETS)
    stable = taut[members, now] & (critical[members, now] > amplitude)  # out of the tongue now
    near = valid & (amplitude[:, None] < SLACK_TOLERANCE * slack)  # taut or nearly
    margin = np.where(near, np.where(stable[:, None], passed, critical), slack)
    level = np.where(valid, near - 0.5 * failed, -1.0)  # taut, failed, slack, off the grid
    best = np.lexsort((at(table.distance), margin, level), axis=-1)[:, -1]
    if held is not None:
        j = _nearest(strokes, np.nan_to_num(held))
        keep = (np.isfinite(held) & near[members, j] & ~failed[members, j]
                & near[members, best]
                & (margin[members, j] >= HOLD * margin[members, best]))
        best = np.where(keep, j, best)
    return strokes[best], ~stable


def _offset_rows(table: TongueTable, omega: np.ndarray, pretension: np.ndarray) -> tuple:
    """(valid (n, OFFSETS): the offset's grid row exists, at: the table's rows for each
    member's offsets interpolated to `omega`, `_interpolator`) at the grid pretension nearest
    `pretension` (N)."""
    tensions = table.tensions
    i = np.abs(pretension[:, None] - tensions[None, :]).argmin(1)
    half = table.strokes.size // 2
    rows = i[:, None] - np.arange(-half, half + 1)[None, :]  # (n, OFFSETS) grid rows
    valid = (rows >= 0) & (rows < tensions.size)
    return valid, _interpolator(table.omegas, omega, np.clip(rows, 0, tensions.size - 1))


def _interpolator(omegas: np.ndarray, omega: np.ndarray, rows: np.ndarray):
    """values (m, k) -> (n, OFFSETS): linear in w between the table's frequencies (held at
    its ends) at the grid rows `rows` (n, OFFSETS); between a stable (infinite) a_c and a
    finite one, the finite one."""
    w = np.clip(omega, omegas[0], omegas[-1])
    k0 = np.clip(np.searchsorted(omegas, w) - 1, 0, max(omegas.size - 2, 0))
    k1 = np.minimum(k0 + 1, omegas.size - 1)
    span = omegas[k1] - omegas[k0]
    f = np.where(span > 0, (w - omegas[k0]) / np.where(span > 0, span, 1.0), 0.0)[:, None]

    def at(values: np.ndarray) -> np.ndarray:
        v0, v1 = values[rows, k0[:, None]], values[rows, k1[:, None]]
        with np.errstate(invalid="ignore"):
            mixed = v0 + f * (v1 - v0)
        return np.where(f == 0, v0, np.where(f == 1, v1, np.where(np.isinf(v0) | np.isinf(v1),
                                                                 np.minimum(v0, v1), mixed)))
    return at


def _nearest(strokes: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Index of the offset nearest each stroke s (m)."""
    return np.abs(s[:, None] - strokes[None, :]).argmin(1)


def _paths(m: int) -> np.ndarray:
    """(m, m, m) bool: [c, j, q] whether the stroke passes offset q going from c to j
    (q between them, c excluded; q = j = c when it stays)."""
    c, j, q = np.ogrid[:m, :m, :m]
    return ((q - c) * (q - j) <= 0) & ((q != c) | (j == c))


_PATHS = _paths(OFFSETS)


def _tongue_map(floater: str) -> tuple:
    """(tensions N, w1 at each rad/s, wave frequencies rad/s, a_c (tensions, omegas) m, NaN
    where stable up to RANK_LIMIT breaking limits, slack amplitude (tensions, omegas) m) of
    the floater installed at each tension of a grid of step k_T s_max / (OFFSETS // 2)
    around PRETENSION_SPAN x T0."""
    from tether_env.analysis.linear import linear_model
    from tether_env.analysis.stability import (
        floquet_critical_amplitude,
        floquet_system,
        slack_amplitude,
        system_modes,
    )
    from tether_env.config.floater import load_floater
    from tether_env.dynamics.model import build_model
    from tether_env.hydro import database
    from tether_env.hydro.radiation import fit_for_floater
    from tether_env.waves.limits import amplitude_limit

    p = plant(floater)
    cfg = load_floater(floater)
    db = database.load_for(cfg)
    radiation = fit_for_floater(cfg, db)  # the hull's: the same at every installation
    step = p.k_tension * p.s_max / (OFFSETS // 2)
    lo = PRETENSION_SPAN[0] * p.pretension - p.k_tension * p.s_max
    hi = PRETENSION_SPAN[1] * p.pretension + p.k_tension * p.s_max
    tensions = lo + step * np.arange(int(math.ceil((hi - lo) / step)) + 1)
    lins = [linear_model(model=build_model(cfg.with_pretension(t), db=db, state_space=radiation),
                         db=db) for t in tensions]
    systems = [floquet_system(lin) for lin in lins]
    w1s = np.array([system_modes(s)["pitch"]["omega"] for s in systems])
    lo_w = max(1.5 * w1s.min(), float(db.omega[0]))
    hi_w = min(2.5 * w1s.max(), float(db.omega[-1]))
    omegas = np.linspace(lo_w, hi_w, DETUNING_OMEGAS)
    limit = RANK_LIMIT * np.array([amplitude_limit(w, cfg.water_depth, cfg.g) for w in omegas])
    crit = np.array([floquet_critical_amplitude(s, omegas, limit=limit, **DETUNING_SEARCH)
                     ["critical_amplitude"] for s in systems])
    slack = np.array([slack_amplitude(lin, omegas) for lin in lins])
    return tensions, w1s, omegas, crit, slack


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

    def subharmonic_estimate(self) -> tuple | None:
        """The damper law's estimate, else the tensioner law's (Baseline's)."""
        own = self.damper.subharmonic_estimate()
        return own if own is not None else self.tensioner.subharmonic_estimate()

    def reset_members(self, members) -> None:
        self.damper.reset_members(members)
        self.tensioner.reset_members(members)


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

"""EnvSettings: what an environment is made of, every field JSON-serialisable.

So `gym.make(id, **kwargs)` and `env.spec.to_json()` carry the whole design: the floater,
its tether model, the seas (`tasks` describes the dict form), the episode, the reward, the
episode's end and what the sensors give. Checked on construction: a bad value raises
ValueError (a ConfigError) naming the field.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass

from tether_env.dynamics.loads import MAX_WIND, check_current
from tether_env.errors import ConfigError

CONTROLS = {"damper": ("damper",), "tensioner": ("tensioner",),
            "damper_tensioner": ("damper", "tensioner")}
# the observation channels, and the physical unit of each (noise is given in these units)
CHANNEL_UNITS = {"pitch": "rad", "pitch_rate": "rad/s", "surge": "m", "surge_rate": "m/s",
                 "heave": "m", "tension": "N", "tether_angle": "rad", "stroke": "m",
                 "damper": "N m s/rad", "elevation": "m", "elevation_rate": "m/s"}
OBSERVATIONS = tuple(CHANNEL_UNITS)
# the reward's forms (floater_env's "Rewards"): "pitch" charges the pitch and the squared
# efforts, "subharmonic" the pitch band-passed around w1 and the actuator energy
REWARDS = ("pitch", "subharmonic")
MAX_CONTROL_STEPS = 1_000_000  # per episode
MAX_LATENCY = 100  # control steps


@dataclass(frozen=True)
class EnvSettings:
    """Units SI; fractions are of the nominal floater's values."""

    floater: str = "spm"  # built-in name or floater YAML path
    control: str = "damper"  # damper | tensioner | damper_tensioner
    tether: str = "elastic"  # rigid | elastic | lumped
    ablation: str = "full"  # full | nc | lm | lmnc (physics.md section 5)
    hydrostatics: str = "pitched"  # pitched | heave | nonlinear (dynamics.wetted)
    control_dt: float = 0.05  # s between actions
    episode_duration: float = 300.0  # s before truncation
    ramp: float = 10.0  # s, wave ramp-in at the start of an episode
    sea: dict | None = None  # fixed or random sea (envs.tasks); None: seas around 2 w1
    pretension: float | None = None  # N: every episode's installation; None: drawn
    pretension_range: tuple = (0.85, 1.15)  # fraction of the nominal T0, drawn uniformly
    n_components: int = 100  # irregular-sea components
    initial_pitch: float = 0.001  # rad, std of the initial pitch-mode perturbation
    pitch_scale: float = 0.1  # rad, pitch giving a unit cost per step
    action_cost: float = 0.01  # weight of the effort term (squared efforts or energy)
    reward: str = "pitch"  # pitch | subharmonic (REWARDS)
    max_pitch: float = 0.5  # rad: beyond it the floater has capsized (terminated)
    breaking_load: float | None = None  # N; None: 10 x the nominal pretension
    observations: tuple | None = None  # channel names (OBSERVATIONS) seen; None: all
    obs_noise: dict | None = None  # channel -> noise std in its unit (CHANNEL_UNITS)
    obs_latency: int = 0  # control steps between a measurement and the agent seeing it
    failure_rate: float = 0.0  # 1/s: each episode's tether fails at an exponential time of
    # this rate, a terminal event without penalty ("tether_failure"); 0: never
    current: float = 0.0  # m/s along +x, steady (dynamics.loads: Morison strips' relative
    # velocity, else the hull's mean drag; the lumped line's drag), ramped in with the waves
    wind: float = 0.0  # m/s along +x, mean speed on the windage (dynamics.loads), ramped in
    gust_intensity: float = 0.0  # Kaimal gusts' std over |wind| (0: steady), each episode's
    # gusts seeded from its generator after its other draws

    def __post_init__(self):
        for name in ("pretension_range", "observations"):
            value = getattr(self, name)
            if isinstance(value, list):
                object.__setattr__(self, name, tuple(value))
        _check(self)

    def replace(self, **changes) -> EnvSettings:
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise ConfigError(f"unknown environment argument {unknown[0]!r} (allowed: "
                              f"{', '.join(f.name for f in dataclasses.fields(self))})")
        return dataclasses.replace(self, **changes)

    @property
    def channels(self) -> tuple:
        return OBSERVATIONS if self.observations is None else self.observations

    @property
    def senses_all(self) -> bool:
        """Whether the agent observes every channel of OBSERVATIONS, in their order."""
        return tuple(self.channels) == OBSERVATIONS

    @property
    def max_steps(self) -> int:
        """Control steps of an episode of `episode_duration`."""
        return int(round(self.episode_duration / self.control_dt))


def _positive(s, name, upper=None, allow_none=False):
    value = getattr(s, name)
    if value is None and allow_none:
        return
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or \
            not math.isfinite(value) or value <= 0:
        raise ConfigError(f"{name} must be a positive number, got {value!r}")
    if upper is not None and value > upper:
        raise ConfigError(f"{name} must be at most {upper:g}, got {value!r}")


def _choice(s, name, allowed):
    if getattr(s, name) not in allowed:
        raise ConfigError(f"{name} must be one of {', '.join(allowed)}, got "
                          f"{getattr(s, name)!r}")


def _check(s: EnvSettings) -> None:
    if not isinstance(s.floater, str) or not s.floater:
        raise ConfigError(f"floater must be a built-in name or a YAML path, got {s.floater!r}")
    _choice(s, "control", tuple(CONTROLS))
    _choice(s, "tether", ("rigid", "elastic", "lumped"))
    _choice(s, "ablation", ("full", "nc", "lm", "lmnc"))
    _choice(s, "hydrostatics", ("pitched", "heave", "nonlinear"))
    _choice(s, "reward", REWARDS)
    _positive(s, "control_dt", 10.0)
    _positive(s, "episode_duration", 1e5)
    if s.max_steps < 1 or s.max_steps > MAX_CONTROL_STEPS:
        raise ConfigError(f"episode_duration / control_dt must give 1 to {MAX_CONTROL_STEPS} "
                          f"control steps, got {s.episode_duration} / {s.control_dt}")
    if isinstance(s.ramp, bool) or not isinstance(s.ramp, numbers.Real) or \
            not (0 <= s.ramp <= 1e4):
        raise ConfigError(f"ramp must be 0-1e4 s, got {s.ramp!r}")
    if s.sea is not None:
        from tether_env.envs.tasks import check_sea

        try:
            check_sea(s.sea)
        except ValueError as exc:
            raise ConfigError(str(exc)) from None
    _positive(s, "pretension", allow_none=True)
    r = s.pretension_range
    if not (isinstance(r, tuple) and len(r) == 2 and all(
            isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)
            for v in r) and 0 < r[0] <= r[1]):
        raise ConfigError(f"pretension_range must be [low, high] fractions with "
                          f"0 < low <= high, got {r!r}")
    if isinstance(s.n_components, bool) or not isinstance(s.n_components, int) or \
            not 1 <= s.n_components <= 10_000:
        raise ConfigError(f"n_components must be an integer 1-10000, got {s.n_components!r}")
    _positive(s, "max_pitch", 1.2)
    for name, upper in (("initial_pitch", s.max_pitch), ("action_cost", 1e3)):
        v = getattr(s, name)
        if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) \
                or not 0 <= v < upper:
            raise ConfigError(f"{name} must be a number >= 0 and below {upper:g}, got {v!r}")
    _positive(s, "pitch_scale", 10.0)
    _positive(s, "breaking_load", allow_none=True)
    if isinstance(s.current, bool) or not isinstance(s.current, numbers.Real):
        raise ConfigError(f"current must be a speed in m/s, got {s.current!r}")
    check_current(s.current)
    for name, low, high in (("wind", -MAX_WIND, MAX_WIND), ("gust_intensity", 0.0, 1.0)):
        v = getattr(s, name)
        if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) \
                or not low <= v <= high:
            raise ConfigError(f"{name} must be a number within {low:g}..{high:g}"
                              f"{' m/s' if name == 'wind' else ''}, got {v!r}")
    v = s.failure_rate
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not 0 <= v <= 1.0:
        raise ConfigError(f"failure_rate must be a rate within 0..1 per s, got {v!r}")
    if s.observations is not None:
        bad = [c for c in s.observations if c not in CHANNEL_UNITS]
        if bad or not s.observations or len(set(s.observations)) != len(s.observations):
            raise ConfigError(f"observations must be distinct channels among "
                              f"{', '.join(OBSERVATIONS)}, got {list(s.observations)!r}")
    if s.obs_noise is not None:
        if not isinstance(s.obs_noise, dict):
            raise ConfigError("obs_noise must be a dict channel -> std (channel units)")
        for key, std in s.obs_noise.items():
            if key not in CHANNEL_UNITS:
                raise ConfigError(f"obs_noise: unknown channel {key!r} (channels: "
                                  f"{', '.join(OBSERVATIONS)})")
            if isinstance(std, bool) or not isinstance(std, numbers.Real) or \
                    not math.isfinite(std) or std < 0:
                raise ConfigError(f"obs_noise[{key!r}] must be a std >= 0 in "
                                  f"{CHANNEL_UNITS[key]}, got {std!r}")
    if isinstance(s.obs_latency, bool) or not isinstance(s.obs_latency, int) or \
            not 0 <= s.obs_latency <= MAX_LATENCY:
        raise ConfigError(f"obs_latency must be an integer 0-{MAX_LATENCY} control steps, "
                          f"got {s.obs_latency!r}")

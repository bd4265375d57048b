"""Upper bounds of a simulation's size, checked before anything is allocated.

Generous for real use: 2e4 s runs (10^4 s with room), 1e9 integration steps per floater
(a 10^4 s run of the lumped SPM line takes 5e8), 65,536 floaters in one batch, and 5e7
recorded samples (five channels each, 2 GB) per batch.
"""

from __future__ import annotations

import math

from tether_env.errors import ConfigError

MAX_DURATION = 2.0e4  # s, simulated length of one run
MAX_STEPS = 1_000_000_000  # integration steps per floater
MAX_FLOATERS = 65_536  # floaters (environments, cases x seeds) in one batch
MAX_RECORD = 50_000_000  # recorded samples per batch (floaters x samples per floater)


def check_duration(duration: float, what: str = "duration") -> float:
    """`duration` (s) as a float if it is positive, finite and at most MAX_DURATION."""
    if not (isinstance(duration, (int, float)) and math.isfinite(duration)
            and 0 < duration <= MAX_DURATION):
        raise ConfigError(f"{what} must be positive and at most {MAX_DURATION:g} s, "
                          f"got {duration!r}")
    return float(duration)


def check_run(duration: float, dt: float, n_floaters: int = 1, record_dt: float | None = None,
              what: str = "duration") -> int:
    """The number of steps of a run of `duration` s at step `dt` s for `n_floaters`, after
    checking every bound of this module (ConfigError naming the bound otherwise)."""
    check_duration(duration, what)
    if not (math.isfinite(dt) and dt > 0):
        raise ConfigError(f"the step --dt must be positive (s), got {dt!r}")
    if dt > duration:
        raise ConfigError(f"the {what} {duration:g} s is shorter than one integration step "
                          f"({dt:.3g} s)")
    steps = duration / dt
    if steps > MAX_STEPS:
        raise ConfigError(f"a {duration:g} s run at the step {dt:.3g} s takes {steps:.3g} "
                          f"steps, more than {MAX_STEPS:.0e}: use a larger --dt or a "
                          f"shorter {what}")
    check_floaters(n_floaters)
    if record_dt is not None:
        samples = n_floaters * duration / max(record_dt, dt)
        if samples > MAX_RECORD:
            raise ConfigError(f"{n_floaters} run(s) of {duration:g} s record {samples:.3g} "
                              f"samples, more than {MAX_RECORD:.0e}: shorten the {what} or "
                              f"run fewer cases or seeds at once")
    return int(round(steps))


def check_floaters(n: int, what: str = "floaters in one batch") -> int:
    """`n` if 1 <= n <= MAX_FLOATERS."""
    if not 1 <= n <= MAX_FLOATERS:
        raise ConfigError(f"{n} {what}: between 1 and {MAX_FLOATERS} allowed")
    return int(n)

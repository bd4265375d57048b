"""What an episode is: the JSON form of seas and reset options, checked and turned into
the wave library's samplers.

A sea is a dict (design.md, "Environment and agents interface"):

- `{"kind": "regular", "omega": W, "amplitude": A}` (rad/s, m); `"omega_ratio": r` (W over
  the nominal floater's pitch natural frequency w1) may replace `omega`;
- `{"kind": "jonswap", "hs": H, "tp": T, "gamma": G}` (m, s; gamma default 3.3);
- `{"kind": "pm", "hs": H, "tp": T}` (Pierson-Moskowitz);
- `{"kind": "mixture", "seas": [sea, ...], "weights": [w, ...]}` (weights optional).

Any number may be a `[low, high]` pair instead: drawn uniformly per episode from the
episode's generator, like the random phases of an irregular sea. A regular wave is checked
against the breaking limit and the hydro database's frequency band when it is fixed, and
redrawn (up to 100 times) when it is drawn from ranges.

Reset options: `sea` (as above), `pretension` (N) or `pretension_fraction` (of the
nominal), `initial_pitch` (rad). Unknown keys and bad values raise ValueError naming them.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from tether_env.waves import limits
from tether_env.waves.sampling import SeaStateConfig, cumulative, pick

SEA_KINDS = ("regular", "jonswap", "pm", "mixture")
_SEA_KEYS = {"regular": ("omega", "omega_ratio", "amplitude"),
             "jonswap": ("hs", "tp", "gamma"), "pm": ("hs", "tp"),
             "mixture": ("seas", "weights")}
OPTION_KEYS = ("sea", "pretension", "pretension_fraction", "initial_pitch", "failure_time")


def _number(value, where: str, positive: bool = True):
    """A finite number, or a [low, high] pair of them with low <= high (kept as a tuple)."""
    if isinstance(value, (list, tuple)):
        if len(value) != 2:
            raise ValueError(f"{where} must be a number or a [low, high] pair, got {value!r}")
        low, high = (_number(v, where, positive) for v in value)
        if low > high:
            raise ValueError(f"{where}: low {low} is above high {high}")
        return (low, high)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{where} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or (positive and value <= 0):
        raise ValueError(f"{where} must be a {'positive' if positive else 'finite'} number, "
                         f"got {value}")
    return value


@dataclass(frozen=True)
class SeaSampler:
    """Weighted mixture of `SeaStateConfig`s; `sample(rng)` draws one SeaState."""

    configs: tuple
    weights: tuple

    def sample(self, rng: np.random.Generator):
        return self.configs[self._pick(rng)].sample(rng)

    def _pick(self, rng) -> int:
        """Which config (rng.choice by the weights; no draw for one config)."""
        return 0 if len(self.configs) == 1 else pick(rng, len(self.configs), self._cdf)

    @cached_property
    def _cdf(self):
        return cumulative(self.weights)

    def sample_many(self, rngs) -> list:
        """`sample` from each of `rngs` (distinct generators), the same draws and states as
        one call each; the members of each config are drawn together
        (`SeaStateConfig.sample_many`)."""
        picks = [self._pick(rng) for rng in rngs]
        out: list = [None] * len(rngs)
        for k, config in enumerate(self.configs):
            rows = [q for q, pick in enumerate(picks) if pick == k]
            if rows:
                for q, state in zip(rows, config.sample_many([rngs[q] for q in rows]),
                                    strict=True):
                    out[q] = state
        return out


def check_sea(sea, where: str = "sea") -> None:
    """ValueError if `sea` is not a well-formed sea dict (keys, kinds, numbers, ranges);
    the floater-specific checks (breaking, database band) wait for `sea_sampler`."""
    sea_sampler(sea, 1.0, None, (0.0, math.inf), where, physical=False)


def sea_sampler(sea: dict, w1: float, depth: float | None, band: tuple[float, float],
                where: str = "sea", physical: bool = True) -> SeaSampler:
    """The sampler of the sea dict `sea` for a floater with pitch frequency w1 (rad/s) at
    `depth` (m) whose database covers `band` (rad/s); `physical=False` skips the breaking
    limit."""
    configs, weights = [], []
    for cfg, w in _configs(sea, w1, depth, band, where, physical):
        configs.append(cfg)
        weights.append(w)
    total = sum(weights)
    return SeaSampler(tuple(configs), tuple(w / total for w in weights))


def _configs(sea, w1, depth, band, where, physical=True):
    if not isinstance(sea, dict):
        raise ValueError(f"{where} must be a dict with a 'kind' ({', '.join(SEA_KINDS)}), "
                         f"got {sea!r}")
    kind = sea.get("kind")
    if kind not in SEA_KINDS:
        raise ValueError(f"{where}.kind must be one of {', '.join(SEA_KINDS)}, got {kind!r}")
    unknown = sorted(set(sea) - {"kind", *_SEA_KEYS[kind]})
    if unknown:
        raise ValueError(f"unknown key {where}.{unknown[0]} for a {kind} sea (allowed: "
                         f"{', '.join(_SEA_KEYS[kind])})")
    if kind == "mixture":
        return _mixture(sea, w1, depth, band, where, physical)
    if kind == "regular":
        return [(_regular(sea, w1, depth, band, where, physical), 1.0)]
    return [(_irregular(sea, kind, depth, band, where, physical), 1.0)]


def _mixture(sea, w1, depth, band, where, physical):
    seas = sea.get("seas")
    if not isinstance(seas, (list, tuple)) or not seas:
        raise ValueError(f"{where}.seas must be a non-empty list of seas")
    weights = sea.get("weights", [1.0] * len(seas))
    if not isinstance(weights, (list, tuple)) or len(weights) != len(seas):
        raise ValueError(f"{where}.weights must be a list of {len(seas)} numbers")
    out = []
    for k, (sub, w) in enumerate(zip(seas, weights, strict=True)):
        w = _number(w, f"{where}.weights[{k}]", positive=False)
        if isinstance(w, tuple) or w < 0:
            raise ValueError(f"{where}.weights[{k}] must be a number >= 0, got {w}")
        if isinstance(sub, dict) and sub.get("kind") == "mixture":
            raise ValueError(f"{where}.seas[{k}]: mixtures do not nest")
        out += [(cfg, w * cw) for cfg, cw in _configs(sub, w1, depth, band,
                                                      f"{where}.seas[{k}]", physical)]
    if not sum(w for _, w in out) > 0:
        raise ValueError(f"{where}.weights must not all be zero")
    return out


def _regular(sea, w1, depth, band, where, physical):
    has_omega, has_ratio = "omega" in sea, "omega_ratio" in sea
    if has_omega == has_ratio:
        raise ValueError(f"{where}: a regular sea needs exactly one of 'omega' (rad/s) and "
                         f"'omega_ratio' (of w1 = {w1:.4g} rad/s)")
    if "amplitude" not in sea:
        raise ValueError(f"{where}: a regular sea needs 'amplitude' (m)")
    ratio = (_scale(_number(sea["omega"], f"{where}.omega"), 1.0 / w1) if has_omega
             else _number(sea["omega_ratio"], f"{where}.omega_ratio"))
    amplitude = _number(sea["amplitude"], f"{where}.amplitude")
    lo, hi = _span(_scale(ratio, w1))
    if lo < band[0] or hi > band[1]:
        raise ValueError(f"{where}: wave frequency {_text(_scale(ratio, w1))} rad/s lies "
                         f"outside the hydro database's {band[0]:g}-{band[1]:g} rad/s")
    if physical and not isinstance(ratio, tuple) and not isinstance(amplitude, tuple):
        limits.check_regular(amplitude, ratio * w1, depth)  # WaveError is a ValueError
    return SeaStateConfig(kind="regular", omega_ratio=ratio, amplitude=amplitude,
                          pitch_frequency=w1, depth=depth)


def _irregular(sea, kind, depth, band, where, physical):
    for key in ("hs", "tp"):
        if key not in sea:
            raise ValueError(f"{where}: a {kind} sea needs '{key}' ({'m' if key == 'hs' else 's'})")
    hs = _number(sea["hs"], f"{where}.hs")
    tp = _number(sea["tp"], f"{where}.tp")
    lo, hi = _span(tp)
    if 2 * math.pi / hi < band[0] or 2 * math.pi / lo > band[1]:
        raise ValueError(f"{where}: peak frequency 2 pi / tp outside the hydro database's "
                         f"{band[0]:g}-{band[1]:g} rad/s")
    gamma = 3.3
    if kind == "jonswap" and "gamma" in sea:
        gamma = _number(sea["gamma"], f"{where}.gamma")
    if physical and not isinstance(hs, tuple) and not isinstance(tp, tuple):
        limits.check_sea_state(hs, tp, depth)
    return SeaStateConfig(kind="irregular", spectrum=kind, hs=hs, tp=tp, gamma=gamma,
                          depth=depth)


def _scale(value, factor):
    return tuple(v * factor for v in value) if isinstance(value, tuple) else value * factor


def _span(value):
    return value if isinstance(value, tuple) else (value, value)


def _text(value) -> str:
    return f"{value[0]:.4g}-{value[1]:.4g}" if isinstance(value, tuple) else f"{value:.4g}"


@dataclass(frozen=True)
class EpisodeOptions:
    """One member's checked reset options; None: drawn as usual."""

    sea: SeaSampler | None = None
    pretension: float | None = None  # N
    pretension_fraction: float | None = None  # of the nominal
    initial_pitch: float | None = None  # rad
    failure_time: float | None = None  # s into the episode at which the tether fails


def episode_options(options, w1: float, depth, band, max_pitch: float,
                    where: str = "options") -> EpisodeOptions:
    """Check one member's reset options dict (None: none)."""
    if options is None:
        return EpisodeOptions()
    if not isinstance(options, dict):
        raise ValueError(f"{where} must be a dict, got {type(options).__name__}")
    unknown = sorted(set(options) - set(OPTION_KEYS))
    if unknown:
        raise ValueError(f"unknown reset option {where}[{unknown[0]!r}] (allowed: "
                         f"{', '.join(OPTION_KEYS)})")
    if "pretension" in options and "pretension_fraction" in options:
        raise ValueError(f"{where}: give 'pretension' (N) or 'pretension_fraction', not both")
    sea = options.get("sea")
    out = {"sea": None if sea is None else sea_sampler(sea, w1, depth, band, f"{where}.sea")}
    for key in ("pretension", "pretension_fraction"):
        if key in options:
            out[key] = _fixed(options[key], f"{where}.{key}")
    if "initial_pitch" in options:
        pitch = _number(options["initial_pitch"], f"{where}.initial_pitch", positive=False)
        if isinstance(pitch, tuple) or abs(pitch) >= max_pitch:
            raise ValueError(f"{where}.initial_pitch must be one number of magnitude below the "
                             f"capsize limit {max_pitch} rad, got {options['initial_pitch']!r}")
        out["initial_pitch"] = pitch
    if "failure_time" in options:
        out["failure_time"] = _fixed(options["failure_time"], f"{where}.failure_time")
    return EpisodeOptions(**out)


def _fixed(value, where: str) -> float:
    number = _number(value, where)
    if isinstance(number, tuple):
        raise ValueError(f"{where} must be one number, got {value!r}")
    return number

"""Benchmark suites: named, seeded cases (seas, installation, tether model) from YAML.

`load_suite(NAME_OR_PATH)` reads a built-in suite (`agents/suites/NAME.yaml`: quick, paper,
full) or a YAML file into a validated, immutable `Suite`; unknown keys and bad values raise
ValueError (a ConfigError) naming them and the file.

A suite has `name`, `description`, `seeds` (reset seeds, each case runs with every one),
`episode_duration` (s), `initial_pitch` (rad, the default seed pitch of every case),
`cases` and optional `sweeps`. A case has `name`, `floater` (spm | tlspar), `tether`
(elastic default; lumped for model-mismatch cells), `group` (GROUPS), `sea` (the env's sea
dict; a jonswap sea may give `peak_ratio`, its peak frequency over w1, instead of `tp`),
`pretension_fraction` (1 default) and `initial_pitch`. A regular sea may give
`omega_ratio` (w over the nominal w1) or `installed_omega_ratio` (w over the w1 of the
case's own installation, at its pretension_fraction: the tongue of a mis-installed
floater) instead of `omega`. A `grid:` entry stands for the
regular-wave cells of `omega_ratios` (w / w1) x `amplitude_ratios` (a / a_c): w1 is the
env's pitch natural frequency of the nominal floater (`agents.baselines.plant`), a_c the
principal tongue's minimum critical amplitude of the project's Floquet map
(`critical_amplitude`). A cell above MAX_BREAKING of the Miche limit is capped there and
records the ratio it got. A sweep is `{policy, param, values}` (a baseline and one of its
dataclass fields).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from tether_env.config.schema import read_yaml, resolve_yaml
from tether_env.errors import ConfigError

SUITES_DIR = Path(__file__).parent / "suites"
GROUPS = ("regular_grid", "paper_table", "jonswap", "pretension", "mismatch")
FLOATERS = ("spm", "tlspar")
TETHERS = ("elastic", "lumped")
MAX_BREAKING = 0.9  # grid cells stay at or below this fraction of the breaking amplitude
TONGUE_SCAN = (1.9, 2.1, 21)  # w / w1 range and points searched for the tongue's minimum
SEED_PITCH_STREAM = 20261217  # the generator stream of the seed pitch (with the seed)
SUITE_KEYS = {"name", "description", "seeds", "episode_duration", "initial_pitch", "cases",
              "sweeps"}
CASE_KEYS = {"name", "floater", "tether", "group", "sea", "pretension_fraction",
             "initial_pitch"}
GRID_KEYS = {"name", "floater", "tether", "omega_ratios", "amplitude_ratios",
             "pretension_fraction", "initial_pitch"}


@dataclass(frozen=True)
class Case:
    """One cell's episode: reset options, constructor settings and its grid coordinates."""

    name: str
    floater: str
    tether: str
    group: str
    sea: dict  # the env's sea dict, absolute (rad/s, m, s)
    pretension_fraction: float
    initial_pitch: float  # rad
    omega_ratio: float | None = None  # w / w1 of a regular wave
    amplitude_ratio: float | None = None  # a / a_c of the grid row (the sea's amplitude
    # may be lower: capped at MAX_BREAKING of the breaking limit)
    critical_amplitude: float | None = None  # m, a_c of the floater (grid cells)

    def options(self, seed: int) -> dict:
        """The env's reset options of this case's episode of `seed`: its seed pitch is
        `initial_pitch` times a factor drawn from the seed (uniform in [0.5, 1.5], either
        sign), so that the seeds of a regular-wave cell are distinct episodes."""
        draw = np.random.default_rng([SEED_PITCH_STREAM, seed])
        pitch = self.initial_pitch * draw.uniform(0.5, 1.5) * draw.choice((-1.0, 1.0))
        return {"sea": dict(self.sea), "pretension_fraction": self.pretension_fraction,
                "initial_pitch": float(pitch)}

    @property
    def wave_ratio(self) -> float:
        """The wave frequency (a regular wave's, a spectrum's peak) over the nominal w1."""
        omega = self.sea["omega"] if self.sea["kind"] == "regular" else 2 * math.pi / \
            self.sea["tp"]
        return omega / _w1(self.floater)

    def to_dict(self) -> dict:
        return {"name": self.name, "floater": self.floater, "tether": self.tether,
                "group": self.group, "sea": dict(self.sea),
                "pretension_fraction": self.pretension_fraction,
                "initial_pitch": self.initial_pitch, "omega_ratio": self.omega_ratio,
                "amplitude_ratio": self.amplitude_ratio,
                "critical_amplitude": self.critical_amplitude, "wave_ratio": self.wave_ratio}


@dataclass(frozen=True)
class Sweep:
    """Baseline `policy` ("<env_id>/<baseline>") run at each of `values` of its `param`."""

    policy: str
    param: str
    values: tuple


@dataclass(frozen=True)
class Suite:
    name: str
    description: str
    seeds: tuple
    episode_duration: float  # s
    cases: tuple
    sweeps: tuple = field(default=())
    source: str = ""  # the YAML file

    def header(self) -> dict:
        return {"name": self.name, "description": self.description, "seeds": list(self.seeds),
                "episode_duration": self.episode_duration, "source": self.source}


def builtin_suites() -> list[str]:
    return sorted(p.stem for p in SUITES_DIR.glob("*.yaml"))


def load_suite(name_or_path: str | Path) -> Suite:
    """The suite called `name_or_path` (built-in name or YAML path), grids resolved."""
    path = resolve_yaml(str(name_or_path), SUITES_DIR, "suite")
    data = read_yaml(path, "suite")
    return parse_suite(data, str(path))


def parse_suite(data, where: str = "suite") -> Suite:
    """A `Suite` from its YAML mapping (module docstring); ConfigError naming what is bad."""
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: a suite must be a mapping")
    _keys(data, SUITE_KEYS, where, required=("name", "seeds", "episode_duration", "cases"))
    name = _text(data["name"], f"{where}: name")
    seeds = data["seeds"]
    if not (isinstance(seeds, list) and seeds and all(
            isinstance(s, int) and not isinstance(s, bool) and 0 <= s < 2**63 for s in seeds)
            and len(set(seeds)) == len(seeds)):
        raise ConfigError(f"{where}: seeds must be a non-empty list of distinct integers >= 0, "
                          f"got {seeds!r}")
    duration = _number(data["episode_duration"], f"{where}: episode_duration", 1e4)
    pitch = _number(data.get("initial_pitch", 0.01), f"{where}: initial_pitch", 0.5, zero=True)
    if not isinstance(data["cases"], list) or not data["cases"]:
        raise ConfigError(f"{where}: cases must be a non-empty list")
    cases = []
    for k, entry in enumerate(data["cases"]):
        at = f"{where}: cases[{k}]"
        if isinstance(entry, dict) and set(entry) == {"grid"}:
            cases.extend(_grid(entry["grid"], at + ".grid", pitch))
        else:
            cases.append(_case(entry, at, pitch))
    names = [c.name for c in cases]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"{where}: duplicate case name(s) {', '.join(dup)}")
    sweeps = tuple(_sweep(s, f"{where}: sweeps[{k}]")
                   for k, s in enumerate(data.get("sweeps") or []))
    return Suite(name=name, description=str(data.get("description", "")).strip(),
                 seeds=tuple(seeds), episode_duration=duration, cases=tuple(cases),
                 sweeps=sweeps, source=where)


def _case(entry, at: str, default_pitch: float) -> Case:
    if not isinstance(entry, dict):
        raise ConfigError(f"{at}: a case must be a mapping (or {{grid: ...}})")
    _keys(entry, CASE_KEYS, at, required=("name", "floater", "group", "sea"))
    floater, tether = _floater_tether(entry, at)
    group = entry["group"]
    if group not in GROUPS:
        raise ConfigError(f"{at}: group must be one of {', '.join(GROUPS)}, got {group!r}")
    fraction = _number(entry.get("pretension_fraction", 1.0), f"{at}: pretension_fraction", 3.0)
    sea = entry["sea"]
    if isinstance(sea, dict) and "installed_omega_ratio" in sea:
        sea = {k: v for k, v in sea.items() if k != "installed_omega_ratio"}
        sea["omega"] = _number(entry["sea"]["installed_omega_ratio"],
                               f"{at}.sea.installed_omega_ratio", 10.0) * \
            installed_w1(floater, fraction)
    sea = _sea(sea, floater, f"{at}.sea")
    w1 = _w1(floater)
    ratio = sea["omega"] / w1 if sea["kind"] == "regular" else None
    return Case(name=_text(entry["name"], f"{at}: name"), floater=floater, tether=tether,
                group=group, sea=sea, omega_ratio=ratio, pretension_fraction=fraction,
                initial_pitch=_number(entry.get("initial_pitch", default_pitch),
                                      f"{at}: initial_pitch", 0.5, zero=True))


def _grid(spec, at: str, default_pitch: float) -> list[Case]:
    """The regular-wave cells of a grid spec, at absolute omega and amplitude."""
    from tether_env.config.floater import load_floater
    from tether_env.waves.limits import amplitude_limit

    if not isinstance(spec, dict):
        raise ConfigError(f"{at}: a grid must be a mapping")
    _keys(spec, GRID_KEYS, at, required=("name", "floater", "omega_ratios", "amplitude_ratios"))
    floater, tether = _floater_tether(spec, at)
    ratios = {key: [_number(v, f"{at}: {key}[{i}]", 10.0) for i, v in enumerate(spec[key])]
              if isinstance(spec[key], list) and spec[key] else None
              for key in ("omega_ratios", "amplitude_ratios")}
    for key, values in ratios.items():
        if values is None:
            raise ConfigError(f"{at}: {key} must be a non-empty list of numbers")
    prefix = _text(spec["name"], f"{at}: name")
    fraction = _number(spec.get("pretension_fraction", 1.0), f"{at}: pretension_fraction", 3.0)
    pitch = _number(spec.get("initial_pitch", default_pitch), f"{at}: initial_pitch", 0.5,
                    zero=True)
    w1, a_c = _w1(floater), critical_amplitude(floater)
    depth = load_floater(floater).water_depth
    cells = []
    for r in ratios["omega_ratios"]:
        omega = r * w1
        cap = MAX_BREAKING * amplitude_limit(omega, depth)
        for q in ratios["amplitude_ratios"]:
            amplitude = min(q * a_c, cap)
            name = f"{prefix}_w{r:.3g}_a{q:.3g}"
            sea = _sea({"kind": "regular", "omega": omega, "amplitude": amplitude}, floater,
                       f"{at}: cell {name}")
            cells.append(Case(name=name, floater=floater, tether=tether, group="regular_grid",
                              sea=sea, pretension_fraction=fraction, initial_pitch=pitch,
                              omega_ratio=r, amplitude_ratio=q,
                              critical_amplitude=a_c))
    return cells


def _sea(sea, floater: str, at: str) -> dict:
    """The sea dict with a jonswap `peak_ratio` resolved to tp (s), checked by the env's own
    rules (hydro band, breaking limit)."""
    from tether_env.config.floater import load_floater
    from tether_env.envs.tasks import sea_sampler
    from tether_env.hydro import database

    if not isinstance(sea, dict):
        raise ConfigError(f"{at}: must be a sea mapping (kind regular | jonswap | pm)")
    sea = dict(sea)
    if "peak_ratio" in sea:
        if "tp" in sea:
            raise ConfigError(f"{at}: give tp or peak_ratio, not both")
        sea["tp"] = 2 * math.pi / (_number(sea.pop("peak_ratio"), f"{at}.peak_ratio", 10.0)
                                   * _w1(floater))
    if sea.get("kind") == "regular" and "omega_ratio" in sea:
        sea["omega"] = _number(sea.pop("omega_ratio"), f"{at}.omega_ratio", 10.0) * _w1(floater)
    for key, value in sea.items():
        if key != "kind" and not (isinstance(value, numbers.Real) and not isinstance(value, bool)):
            raise ConfigError(f"{at}.{key} must be one number, got {value!r}")
    cfg = load_floater(floater)
    db = database.load_for(cfg)
    try:
        sea_sampler(sea, _w1(floater), cfg.water_depth, (float(db.omega[0]), float(db.omega[-1])),
                    at)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    return {k: (float(v) if k != "kind" else v) for k, v in sea.items()}


def _sweep(entry, at: str) -> Sweep:
    if not isinstance(entry, dict):
        raise ConfigError(f"{at}: a sweep must be a mapping {{policy, param, values}}")
    _keys(entry, {"policy", "param", "values"}, at, required=("policy", "param", "values"))
    values = entry["values"]
    if not (isinstance(values, list) and values and all(
            isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)
            for v in values)):
        raise ConfigError(f"{at}: values must be a non-empty list of numbers")
    return Sweep(policy=_text(entry["policy"], f"{at}: policy"),
                 param=_text(entry["param"], f"{at}: param"), values=tuple(values))


def _floater_tether(entry: dict, at: str) -> tuple[str, str]:
    floater, tether = entry["floater"], entry.get("tether", "elastic")
    if floater not in FLOATERS:
        raise ConfigError(f"{at}: floater must be one of {', '.join(FLOATERS)}, got {floater!r}")
    if tether not in TETHERS:
        raise ConfigError(f"{at}: tether must be one of {', '.join(TETHERS)}, got {tether!r}")
    return floater, tether


def _keys(data: dict, allowed: set, at: str, required=()) -> None:
    unknown = sorted(set(map(str, data)) - allowed)
    if unknown:
        raise ConfigError(f"{at}: unknown key(s) {', '.join(unknown)} (allowed: "
                          f"{', '.join(sorted(allowed))})")
    missing = [k for k in required if k not in data]
    if missing:
        raise ConfigError(f"{at}: missing key(s) {', '.join(missing)}")


def _text(value, at: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(f"{at} must be a non-empty string, got {value!r}")
    return value


def _number(value, at: str, upper: float, zero: bool = False) -> float:
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and \
        math.isfinite(value) and (value >= 0 if zero else value > 0) and value <= upper
    if not ok:
        raise ConfigError(f"{at} must be a number in {'[0' if zero else '(0'}, {upper:g}], "
                          f"got {value!r}")
    return float(value)


def _w1(floater: str) -> float:
    from agents.baselines import plant

    return plant(floater).w1


@lru_cache(maxsize=32)
def installed_w1(floater: str, fraction: float) -> float:
    """rad/s: the coupled pitch frequency of the floater installed at `fraction` of its
    nominal pretension (as the env installs it; `agents.baselines.plant` at 1)."""
    from tether_env.config.floater import load_floater
    from tether_env.dynamics.modes import coupled_modes
    from tether_env.hydro import database

    cfg = load_floater(floater)
    pitch, _ = coupled_modes(cfg.with_pretension(fraction * cfg.tether.pretension),
                             database.load_for(cfg))
    return float(pitch.omega)


@lru_cache(maxsize=4)
def critical_amplitude(floater: str) -> float:
    """a_c (m): the minimum over w in TONGUE_SCAN x w1 of the Floquet critical amplitude of
    the nominal floater (elastic tether), i.e. the principal tongue's tip. About 3-4 s per
    floater once numba's cache is warm; computed once per process and machine
    (`agents.disk_cache`)."""
    from agents.disk_cache import cached_arrays
    from tether_env.config.floater import load_floater

    return float(cached_arrays("critical_amplitude", repr(load_floater(floater)),
                               lambda: (_critical_amplitude(floater),))[0])


def _critical_amplitude(floater: str) -> float:
    import numpy as np

    from tether_env.analysis.linear import linear_model
    from tether_env.analysis.stability import floquet_critical_amplitude, floquet_system
    from tether_env.config.floater import load_floater

    lo, hi, n = TONGUE_SCAN
    system = floquet_system(linear_model(load_floater(floater)))
    omegas = np.linspace(lo, hi, n) * _w1(floater)
    result = floquet_critical_amplitude(system, omegas)
    crit = np.where(result["label"] == "principal_pitch", result["critical_amplitude"], np.nan)
    if not np.any(np.isfinite(crit)):
        raise ConfigError(f"{floater}: no principal pitch tongue within {lo}-{hi} w1 below the "
                          f"breaking limit")
    return float(np.nanmin(crit))

"""Sea-state sampling for domain randomisation.

A frozen `SeaStateConfig` holds a distribution per parameter; `config.sample(rng)` returns
a frozen `SeaState`, reproducible from the generator's seed (draws come only from `rng`, in
a fixed order). A parameter is given as a number (fixed), a (low, high) pair (uniform), or
one of the distribution dataclasses below (`Uniform`, `LogUniform`, `Choice`).

- kind: "irregular" or "regular" (or a `Choice` of both with weights).
- irregular: spectrum ("jonswap", "pm", "bretschneider"), Hs (m), Tp (s), gamma (JONSWAP
  only) — or a `ScatterTable` of (Hs, Tp) bins with probabilities: a bin is drawn by its
  probability, then Hs and Tp uniformly within it.
- regular: frequency w = omega_ratio * w1 with w1 the pitch natural frequency (rad/s,
  `pitch_frequency`, passed in by the caller) and amplitude (m).

Every sampled sea is checked against the breaking limit (`limits`, Miche at the depth).
on_breaking="resample" (default) draws again, up to `max_tries` times, then raises
WaveError (the ranges lie essentially beyond breaking); "clip" scales Hs (or the amplitude)
down to the limit and marks the state `clipped` — note that clipping piles probability onto
the limit.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from tether_env.constants import GRAVITY
from tether_env.errors import WaveError
from tether_env.waves import dispersion, limits, spectra
from tether_env.waves.synthesis import (
    DEFAULT_COMPONENTS,
    WaveComponents,
    synthesise,
    synthesise_many,
)

IRREGULAR_SPECTRA = ("jonswap", "pm", "bretschneider")
KINDS = ("irregular", "regular")
_CLIP = 1.0 - 1e-12  # clipped states sit just inside the limit


def cumulative(p) -> np.ndarray:
    """The normalised cumulative sum of probabilities p, as `Generator.choice` forms it."""
    cdf = np.asarray(p, dtype=float).cumsum()
    cdf /= cdf[-1]
    return cdf


def pick(rng: np.random.Generator, n: int, cdf=None) -> int:
    """`rng.choice(n, p=p)` (cdf = cumulative(p); None: equal weights): the same draw from
    rng and the same index, without choice's checks of p on every call."""
    if cdf is None:
        return int(rng.integers(0, n))
    return int(cdf.searchsorted(rng.random(), side="right"))


@dataclass(frozen=True)
class Uniform:
    """Uniform on [low, high] (units of the parameter)."""

    low: float
    high: float

    def __post_init__(self):
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low <= self.high):
            raise WaveError(f"uniform range needs finite low <= high, got "
                            f"({self.low}, {self.high})")

    def sample(self, rng: np.random.Generator) -> float:
        return float(rng.uniform(self.low, self.high))

    @property
    def minimum(self) -> float:
        return float(self.low)


@dataclass(frozen=True)
class LogUniform(Uniform):
    """Log-uniform on [low, high], low > 0 (even coverage of scales)."""

    def __post_init__(self):
        super().__post_init__()
        if self.low <= 0:
            raise WaveError(f"log-uniform range needs low > 0, got {self.low}")

    def sample(self, rng: np.random.Generator) -> float:
        return float(np.exp(rng.uniform(np.log(self.low), np.log(self.high))))


@dataclass(frozen=True)
class Choice:
    """One of `values`, with optional `weights` (normalised; default equal)."""

    values: tuple
    weights: tuple | None = None

    def __post_init__(self):
        object.__setattr__(self, "values", tuple(self.values))
        if not self.values:
            raise WaveError("a choice needs at least one value")
        if self.weights is not None:
            w = tuple(float(x) for x in self.weights)
            if len(w) != len(self.values) or min(w) < 0 or not sum(w) > 0:
                raise WaveError("choice weights must be one non-negative number per value, "
                                "not all zero")
            object.__setattr__(self, "weights", w)

    def sample(self, rng: np.random.Generator):
        return self.values[pick(rng, len(self.values), self._cdf)]

    @cached_property
    def _cdf(self):
        return None if self.weights is None else cumulative(np.asarray(self.weights)
                                                            / sum(self.weights))

    def possible(self) -> tuple:
        """The values with non-zero weight."""
        if self.weights is None:
            return self.values
        return tuple(v for v, w in zip(self.values, self.weights, strict=True) if w > 0)


@dataclass(frozen=True)
class ScatterTable:
    """A wave scatter table: Hs bin edges (m), Tp bin edges (s), probability[i_hs][i_tp].

    Probabilities (or occurrence counts) are normalised; a bin is drawn by probability,
    then Hs and Tp uniformly within it.
    """

    hs_edges: tuple
    tp_edges: tuple
    probability: tuple

    def __post_init__(self):
        hs = np.asarray(self.hs_edges, dtype=float)
        tp = np.asarray(self.tp_edges, dtype=float)
        p = np.asarray(self.probability, dtype=float)
        if hs.ndim != 1 or tp.ndim != 1 or hs.size < 2 or tp.size < 2:
            raise WaveError("scatter table needs at least two Hs and two Tp bin edges")
        if np.any(np.diff(hs) <= 0) or np.any(np.diff(tp) <= 0) or hs[0] < 0 or tp[0] <= 0:
            raise WaveError("scatter table edges must increase, with Hs >= 0 and Tp > 0")
        if p.shape != (hs.size - 1, tp.size - 1):
            raise WaveError(f"scatter table probabilities must be {hs.size - 1} x "
                            f"{tp.size - 1} (Hs bins x Tp bins), got {p.shape}")
        if not np.all(np.isfinite(p)) or np.any(p < 0) or not p.sum() > 0:
            raise WaveError("scatter table probabilities must be >= 0, finite, not all zero")
        object.__setattr__(self, "hs_edges", tuple(hs.tolist()))
        object.__setattr__(self, "tp_edges", tuple(tp.tolist()))
        object.__setattr__(self, "probability", tuple(map(tuple, p.tolist())))

    def sample(self, rng: np.random.Generator) -> tuple[float, float]:
        """(Hs (m), Tp (s)): a bin by probability, then uniform within it."""
        p = np.asarray(self.probability).ravel()
        k = int(rng.choice(p.size, p=p / p.sum()))
        i, j = divmod(k, len(self.tp_edges) - 1)
        hs = rng.uniform(self.hs_edges[i], self.hs_edges[i + 1])
        tp = rng.uniform(self.tp_edges[j], self.tp_edges[j + 1])
        return float(hs), float(tp)


def as_distribution(value, name: str):
    """A number -> fixed, (low, high) -> Uniform, a distribution -> itself."""
    if isinstance(value, (Uniform, Choice)):
        return value
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return Uniform(float(value), float(value))
    if isinstance(value, (tuple, list)) and len(value) == 2:
        return Uniform(float(value[0]), float(value[1]))
    raise WaveError(f"sea-state parameter {name!r} must be a number, a (low, high) pair or a "
                    f"distribution, got {value!r}")


@dataclass(frozen=True)
class SeaState:
    """One sampled sea state. hs (m; regular: energy-equivalent 2 sqrt(2) a), tp (s),
    gamma (JONSWAP), amplitude (m) and omega (rad/s) of a regular wave, depth (m, None =
    deep), breaking_ratio (height over its Miche limit, <= 1), clipped (scaled to the limit).
    """

    kind: str
    spectrum: str
    hs: float
    tp: float
    gamma: float | None = None
    amplitude: float | None = None
    omega: float | None = None
    depth: float | None = None
    breaking_ratio: float = 0.0
    clipped: bool = False

    def to_spectrum(self):
        """The spectrum object (a RegularWave for a regular sea)."""
        if self.kind == "regular":
            return spectra.RegularWave(self.amplitude, self.omega)
        if self.spectrum == "jonswap":
            return spectra.Jonswap(self.hs, self.tp, self.gamma)
        return spectra.from_name(self.spectrum, hs=self.hs, tp=self.tp)

    def components(self, rng: np.random.Generator, n_components: int = DEFAULT_COMPONENTS,
                   g: float = GRAVITY, **options) -> WaveComponents:
        """Synthesise this sea at its depth (`synthesis.synthesise` options pass through)."""
        return synthesise(self.to_spectrum(), rng, n_components, self.depth, g=g, **options)


@dataclass(frozen=True)
class SeaStateConfig:
    """Distributions of sea states (see the module docstring). Units: m, s, rad/s."""

    kind: object = "irregular"
    spectrum: object = "jonswap"
    hs: object = (0.01, 0.05)  # m
    tp: object = (0.8, 1.6)  # s
    gamma: object = 3.3
    scatter: ScatterTable | None = None  # replaces hs, tp for irregular seas
    omega_ratio: object = (1.8, 2.2)  # regular: w / w1
    amplitude: object = (0.005, 0.03)  # m, regular
    pitch_frequency: float | None = None  # w1, rad/s
    depth: float | None = None  # m, None = deep
    g: float = GRAVITY
    on_breaking: str = "resample"
    max_tries: int = 100
    _dist: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        dist = {name: as_distribution(getattr(self, name), name)
                for name in ("hs", "tp", "gamma", "omega_ratio", "amplitude")}
        for name in ("kind", "spectrum"):
            value = getattr(self, name)
            dist[name] = value if isinstance(value, Choice) else Choice((value,))
        self._validate(dist)
        object.__setattr__(self, "_dist", dist)

    def _validate(self, dist) -> None:
        kinds = dist["kind"].possible()
        if not set(kinds) <= set(KINDS):
            raise WaveError(f"sea-state kind must be one of {KINDS}, got {kinds}")
        if not set(dist["spectrum"].possible()) <= set(IRREGULAR_SPECTRA):
            raise WaveError(f"sampled spectrum must be one of {IRREGULAR_SPECTRA}")
        if self.on_breaking not in ("resample", "clip"):
            raise WaveError(f"on_breaking must be 'resample' or 'clip', got "
                            f"{self.on_breaking!r}")
        if not (isinstance(self.max_tries, int) and self.max_tries >= 1):
            raise WaveError("max_tries must be a positive integer")
        positive = ("tp", "omega_ratio") + (("hs",) if self.scatter is None else ())
        for name in positive + ("amplitude",):
            d = dist[name]
            low = d.minimum if isinstance(d, Uniform) else min(d.possible())
            if low < 0 or (name in ("tp", "omega_ratio") and low <= 0):
                raise WaveError(f"sea-state parameter {name!r} must be positive")
        gamma = dist["gamma"]
        g_lo = gamma.minimum if isinstance(gamma, Uniform) else min(gamma.possible())
        if g_lo < spectra.GAMMA_RANGE[0]:
            raise WaveError(f"JONSWAP gamma must be >= {spectra.GAMMA_RANGE[0]}")
        if "regular" in kinds and not (self.pitch_frequency and self.pitch_frequency > 0):
            raise WaveError("regular sea states need pitch_frequency (w1, rad/s) > 0")
        if self.depth is not None:
            dispersion.is_deep(self.depth)

    def sample(self, rng: np.random.Generator) -> SeaState:
        """Draw one sea state within the breaking limit (module docstring)."""
        if not isinstance(rng, np.random.Generator):
            raise WaveError("sampling needs a numpy.random.Generator")
        for _ in range(self.max_tries):
            state = self._draw(rng)
            ratio = limits.breaking_ratio(state, self.depth, self.g)
            if ratio <= 1.0:
                return _with(state, breaking_ratio=ratio)
            if self.on_breaking == "clip":
                return self._clip(state, ratio)
        self._give_up()

    def sample_many(self, rngs) -> list[SeaState]:
        """`sample` from each generator of `rngs` (distinct objects): the same draws and
        states as one call each, with the breaking limits of a round of draws together."""
        if not all(isinstance(rng, np.random.Generator) for rng in rngs):
            raise WaveError("sampling needs a numpy.random.Generator")
        states: list = [None] * len(rngs)
        pending = list(range(len(rngs)))
        for _ in range(self.max_tries):
            if not pending:
                break
            drawn = [self._draw(rngs[q]) for q in pending]
            regular = [d.kind == "regular" for d in drawn]
            ratios = limits.breaking_ratios(
                regular, [d.amplitude if r else d.hs for d, r in zip(drawn, regular, strict=True)],
                [d.omega if r else d.tp for d, r in zip(drawn, regular, strict=True)],
                self.depth, self.g).tolist()
            retry = []
            for q, state, ratio in zip(pending, drawn, ratios, strict=True):
                if ratio <= 1.0:
                    states[q] = _rated(state, ratio)
                elif self.on_breaking == "clip":
                    states[q] = self._clip(state, ratio)
                else:
                    retry.append(q)
            pending = retry
        if pending:
            self._give_up()
        return states

    def _give_up(self):
        raise WaveError(f"no sea state within the breaking limit in {self.max_tries} draws: "
                        f"the configured Hs/Tp (or amplitude/frequency) ranges are beyond "
                        f"breaking at depth {self.depth} m")

    def _draw(self, rng) -> SeaState:
        d = self._dist
        kind = d["kind"].sample(rng)
        if kind == "regular":
            omega = d["omega_ratio"].sample(rng) * self.pitch_frequency
            amplitude = d["amplitude"].sample(rng)
            return SeaState("regular", "regular", 2.0 * math.sqrt(2.0) * amplitude,
                            2.0 * math.pi / omega, amplitude=amplitude, omega=omega,
                            depth=self.depth)
        name = d["spectrum"].sample(rng)
        hs, tp = (self.scatter.sample(rng) if self.scatter is not None
                  else (d["hs"].sample(rng), d["tp"].sample(rng)))
        gamma = d["gamma"].sample(rng) if name == "jonswap" else None
        return SeaState("irregular", name, hs, tp, gamma=gamma, depth=self.depth)

    def _clip(self, state: SeaState, ratio: float) -> SeaState:
        scale = _CLIP / ratio
        if state.kind == "regular":
            a = state.amplitude * scale
            clipped = _with(state, amplitude=a, hs=2.0 * math.sqrt(2.0) * a, clipped=True)
        else:
            clipped = _with(state, hs=state.hs * scale, clipped=True)
        return _with(clipped, breaking_ratio=limits.breaking_ratio(clipped, self.depth, self.g))


def components_many(states, rngs, n_components: int = DEFAULT_COMPONENTS):
    """What `state.components(rng, n_components)` (a regular state: `components(rng)`)
    synthesises for each of `states` from rngs[i] (distinct generators), as padded arrays:
    omega (rad/s), amplitude (m), phase (rad), each (m, W), and the counts (m,) int; W is
    n_components if any state is irregular, else 1. Spectra of one family are synthesised
    together (`synthesis.synthesise_many`); wavenumbers are left to `make_components`."""
    m = len(states)
    irregular = [q for q, st in enumerate(states) if st.kind != "regular"]
    width = n_components if irregular else 1
    omega, amplitude, phase = np.zeros((m, width)), np.zeros((m, width)), np.zeros((m, width))
    sizes = np.ones(m, np.int64)
    for q, st in enumerate(states):
        if st.kind == "regular":
            wave = spectra.RegularWave(st.amplitude, st.omega)  # validates
            omega[q, 0], amplitude[q, 0] = wave.omega, wave.amplitude
    families: dict = {}
    for q in irregular:
        spectrum = states[q].to_spectrum()
        key = (type(spectrum) is spectra.Jonswap, getattr(spectrum, "sigma_a", None),
               getattr(spectrum, "sigma_b", None))
        families.setdefault(key, []).append((q, spectrum))
    for members in families.values():
        rows = [q for q, _ in members]
        batch = spectra.SpectrumBatch.of([sp for _, sp in members])
        omega[rows], amplitude[rows], phase[rows] = synthesise_many(
            batch, [rngs[q] for q in rows], n_components)
        sizes[rows] = n_components
    return omega, amplitude, phase, sizes


def _rated(state: SeaState, ratio: float) -> SeaState:
    """`_with(state, breaking_ratio=ratio)` without `replace`'s introspection."""
    return SeaState(kind=state.kind, spectrum=state.spectrum, hs=state.hs, tp=state.tp,
                    gamma=state.gamma, amplitude=state.amplitude, omega=state.omega,
                    depth=state.depth, breaking_ratio=ratio, clipped=state.clipped)


def _with(state: SeaState, **changes) -> SeaState:
    return replace(state, **changes)


def sample(config: SeaStateConfig, rng: np.random.Generator) -> SeaState:
    """`config.sample(rng)`."""
    return config.sample(rng)

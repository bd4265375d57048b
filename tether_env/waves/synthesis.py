"""Random-phase synthesis of a sea: discrete components, their elevation and kinematics.

A sea is a frozen `WaveComponents`: circular frequencies w_i (rad/s), amplitudes a_i (m),
phases phi_i (rad) and wavenumbers k_i (rad/m) at one water depth (m, None = deep). Waves
travel along +x and

    eta(x, t) = sum_i a_i cos(w_i t - k_i x + phi_i)        (z up, z = 0 still water)

so at the floater's mean position x = 0, eta = sum a_i cos(w_i t + phi_i); a regular wave is
one component with phi = 0 (eta = a cos w t). Particle kinematics follow linear (Airy)
theory in finite depth, w^2 = g k tanh(k h).

Discretisation (`synthesise`): the band [w_lo, w_hi] that holds all but `tail` of the
spectrum's energy is split into `n_components` equal bins of width dw; each component sits
at the bin centre, or (jitter=True, the default) at a uniformly random point of its bin, so
that long records do not repeat with period 2 pi/dw. Many seas of one parametric family
are synthesised together by `synthesise_many` (the same draws and values as one
`synthesise` each; their bands from one integral of the family's shape in w / wp).
Amplitudes are deterministic, a_i = sqrt(2 S(w_i) dw), then scaled by one common factor
so that the discrete zeroth moment sum a_i^2/2 is exactly Hs^2/16 (the spectrum is
renormalised over the discretised band).
With rayleigh=True the a_i are instead Rayleigh-distributed with E[a_i^2] equal to those
renormalised values, so the realised m0 varies from seed to seed (which is the point).
Phases are uniform on [0, 2 pi). All randomness comes from the `numpy.random.Generator`
passed in; nothing touches numpy's global RNG.

Time series over long uniform grids are evaluated by rotation: from one sample t to the
next t + dt each component's phasor exp(-i w t) is multiplied by exp(-i w dt), and it is
recomputed exactly every 256 samples, so no error accumulates (compiled with numba;
about 5 ms for 100 components x 12 000 samples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from numba import njit
from scipy import integrate

from tether_env.constants import GRAVITY
from tether_env.errors import WaveError
from tether_env.waves import dispersion, spectra
from tether_env.waves.spectra import (
    Jonswap,
    PiersonMoskowitz,
    RegularWave,
    SpectrumBatch,
    read_csv_columns,
    read_netcdf,
)

DEFAULT_RAMP = 10.0  # s, half-cosine ramp of the wave at the start of a run
DEFAULT_COMPONENTS = 200
MAX_COMPONENTS = 100_000  # components of one sea (memory and time grow with it)
DEFAULT_TAIL = 2e-3  # fraction of m0 left outside the synthesis band (1/4 below, 3/4 above)
_BLOCK = 256  # samples between exact phasors of the uniform-grid evaluation
_CHUNK_ELEMENTS = 1 << 21  # bound on the size of temporary (time x component) arrays


# --------------------------------------------------------------------------- components


@dataclass(frozen=True, eq=False)
class WaveComponents:
    """Discrete linear wave components; see the module docstring for the convention.

    omega (rad/s, > 0), amplitude (m, >= 0), phase (rad), wavenumber (rad/m): equal 1-D
    arrays, stored read-only. depth: water depth h (m), None for deep water.
    """

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    wavenumber: np.ndarray
    depth: float | None = None

    def __post_init__(self):
        arrays = [np.array(getattr(self, n), dtype=float).reshape(-1)
                  for n in ("omega", "amplitude", "phase", "wavenumber")]
        if len({a.size for a in arrays}) != 1:
            raise WaveError("wave components need equal-length omega, amplitude, phase, "
                            "wavenumber")
        if not all(np.all(np.isfinite(a)) for a in arrays):
            raise WaveError("wave components hold non-finite values")
        if np.any(arrays[0] <= 0) or np.any(arrays[1] < 0) or np.any(arrays[3] <= 0):
            raise WaveError("wave components need omega > 0, amplitude >= 0, wavenumber > 0")
        dispersion.is_deep(self.depth)  # validates a finite depth
        for name, a in zip(("omega", "amplitude", "phase", "wavenumber"), arrays, strict=True):
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        if self.depth is not None:
            object.__setattr__(self, "depth", None if math.isinf(self.depth)
                               else float(self.depth))

    @property
    def n(self) -> int:
        """Number of components."""
        return int(self.omega.size)

    @property
    def m0(self) -> float:
        """Zeroth moment sum a_i^2 / 2 (m^2)."""
        return float(0.5 * np.sum(self.amplitude**2))

    @property
    def hs(self) -> float:
        """Significant wave height 4 sqrt(m0) of the components (m)."""
        return 4.0 * math.sqrt(self.m0)

    def elevation(self, t, x: float = 0.0) -> np.ndarray:
        """Surface elevation eta(x, t) (m), same shape as `t` (s); x (m) along the waves."""
        return harmonic_sum(self.omega, self.phase_at(x), self.amplitude.astype(complex),
                            t)[..., 0]

    def kinematics(self, t, z, x: float = 0.0):
        """Particle kinematics at depths `z` (m, z up, -h <= z; clipped to <= 0).

        Returns (u, w, du/dt, dw/dt), horizontal and vertical velocity (m/s) and
        acceleration (m/s^2), each of shape t.shape + (n_z,). Linear theory, no stretching
        above the still-water level.
        """
        coeffs, nz = self.kinematic_coefficients(z)
        out = harmonic_sum(self.omega, self.phase_at(x), coeffs, t)
        shape = np.shape(t) + (nz,)
        return tuple(out[..., q * nz:(q + 1) * nz].reshape(shape) for q in range(4))

    def phase_at(self, x: float) -> np.ndarray:
        """Phase at position x (m): phi_i - k_i x."""
        return self.phase if x == 0 else self.phase - self.wavenumber * float(x)

    def kinematic_coefficients(self, z):
        """Complex coefficients q with u, w, du/dt, dw/dt = Re sum q e^{-i(w t + phi)}."""
        z = np.atleast_1d(np.asarray(z, dtype=float)).reshape(-1)
        if self.depth is not None and np.any(z < -self.depth * (1.0 + 1e-9)):
            raise WaveError(f"kinematics asked below the seabed: z = {z.min():g} m < "
                            f"-h = {-self.depth:g} m")
        c, s = dispersion.depth_factors(self.wavenumber[:, None], z[None, :], self.depth)
        aw = (self.amplitude * self.omega)[:, None]
        aw2 = aw * self.omega[:, None]
        # u = aw C cos, w = -aw S sin, du/dt = -aw2 C sin, dw/dt = -aw2 S cos (theta = wt+phi)
        # with cos = Re e^{-i theta}, sin = Re(i e^{-i theta}).
        coeffs = np.concatenate([aw * c, -1j * aw * s, -1j * aw2 * c, -aw2 * s], axis=1)
        return coeffs.astype(complex), z.size


def make_components(omega, amplitude, phase, depth: float | None = None,
                    g: float = GRAVITY) -> WaveComponents:
    """Components with wavenumbers from the finite-depth dispersion relation."""
    omega = np.asarray(omega, dtype=float).reshape(-1)
    return WaveComponents(omega, amplitude, phase, dispersion.wavenumber(omega, depth, g), depth)


def regular_components(amplitude: float, omega: float, depth: float | None = None,
                       g: float = GRAVITY) -> WaveComponents:
    """A regular wave eta = amplitude cos(omega t) at x = 0: one component, phase 0.

    amplitude (m), omega (rad/s), depth (m, None = deep).
    """
    wave = RegularWave(amplitude, omega)  # validates
    return make_components([wave.omega], [wave.amplitude], [0.0], depth, g)


# --------------------------------------------------------------------------- ramp


def ramp_factor(t, ramp: float = DEFAULT_RAMP) -> np.ndarray:
    """Half-cosine ramp r(t) = (1 - cos(pi t / ramp)) / 2 for 0 <= t < ramp, 1 after, 0 before.

    t (s), ramp (s); ramp = 0 gives r = 1 for t >= 0. The excitation (and the kinematics
    used for drag) are multiplied by r(t) so that a run starts from calm water.
    """
    t = np.asarray(t, dtype=float)
    if not (math.isfinite(ramp) and ramp >= 0):
        raise WaveError(f"wave ramp must be a non-negative duration (s), got {ramp}")
    if ramp == 0:
        return np.where(t >= 0, 1.0, 0.0)
    x = np.clip(t / ramp, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * x))


# --------------------------------------------------------------------------- discretisation


def spectral_band(spectrum, tail: float = DEFAULT_TAIL, n_grid: int = 8192):
    """Frequency band (w_lo, w_hi) (rad/s) holding all but `tail` of the spectrum's energy.

    A quarter of `tail` is left below w_lo and the rest above w_hi (the high-frequency
    tail of w^-5 spectra is long). Found from the cumulative trapezoidal integral of S on
    `n_grid` points over `spectrum.support()`; for JONSWAP and PM spectra on the points
    x = w / wp of the family's common grid (`spectral_bands`).
    """
    if isinstance(spectrum, (Jonswap, PiersonMoskowitz)):
        lo, hi = spectral_bands(SpectrumBatch.of([spectrum]), tail, n_grid)
        return float(lo[0]), float(hi[0])
    if not 0 < tail < 0.5:
        raise WaveError(f"spectral tail fraction must be in (0, 0.5), got {tail}")
    lo, hi = spectrum.support()
    w = np.linspace(lo, hi, n_grid)
    w_lo, w_hi = _band_of(w, _shape(spectrum, w)[None, :], tail)
    return float(w_lo[0]), float(w_hi[0])


def _shape(spectrum, omega) -> np.ndarray:
    """The spectrum's density at omega up to a constant factor (its `shape` if it has one:
    JONSWAP without C(gamma)); synthesis and the band renormalise it."""
    shape = getattr(spectrum, "shape", None)
    return shape(omega) if shape is not None else spectrum.density(omega)


def discretise(spectrum, n_components: int = DEFAULT_COMPONENTS, rng=None, band=None,
               jitter: bool = True):
    """Component frequencies and bin widths: (omega (rad/s), d_omega (rad/s)), each (n,).

    `band` (rad/s) defaults to `spectral_band(spectrum)`; equal bins, frequencies at the bin
    centres or, with jitter, uniform within each bin (needs `rng`).
    """
    if not (isinstance(n_components, (int, np.integer)) and n_components >= 1):
        raise WaveError(f"number of wave components must be a positive integer, "
                        f"got {n_components}")
    lo, hi = spectral_band(spectrum) if band is None else (float(band[0]), float(band[1]))
    if not (0 < lo < hi and math.isfinite(hi)):
        raise WaveError(f"synthesis band must satisfy 0 < low < high (rad/s), got ({lo}, {hi})")
    if jitter and not isinstance(rng, np.random.Generator):
        raise WaveError("frequency jitter needs a numpy.random.Generator")
    dw = (hi - lo) / n_components
    offset = rng.uniform(0.0, 1.0, n_components) if jitter else np.full(n_components, 0.5)
    omega = lo + (np.arange(n_components) + offset) * dw
    return omega, np.full(n_components, dw)


def check_components(n) -> int:
    """`n` if it is an integer from 1 to MAX_COMPONENTS (WaveError naming the bound)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_COMPONENTS:
        raise WaveError(f"the number of wave components must be an integer from 1 to "
                        f"{MAX_COMPONENTS}, got {n!r}")
    return int(n)


def synthesise(spectrum, rng: np.random.Generator, n_components: int = DEFAULT_COMPONENTS,
               depth: float | None = None, *, rayleigh: bool = False, jitter: bool = True,
               band=None, g: float = GRAVITY) -> WaveComponents:
    """Random-phase components of `spectrum` (see the module docstring), depth in m.

    A `RegularWave` gives its single component (phase 0) and draws nothing from `rng`.
    Draw order from `rng`: jitter offsets (n), phases (n), then Rayleigh variates (n).
    """
    if isinstance(spectrum, RegularWave):
        return regular_components(spectrum.amplitude, spectrum.omega, depth, g)
    check_components(n_components)
    if not isinstance(rng, np.random.Generator):
        raise WaveError("synthesis needs a numpy.random.Generator (e.g. "
                        "numpy.random.default_rng(seed)), never the global RNG")
    omega, dw = discretise(spectrum, n_components, rng, band, jitter)
    phase = rng.uniform(0.0, 2.0 * np.pi, omega.size)
    variance = _shape(spectrum, omega) * dw  # a_i^2 / 2, up to the renormalisation below
    target = spectrum.hs**2 / 16.0
    total = float(np.sum(variance))
    if target > 0 and not total > 0:
        raise WaveError("the spectrum has no energy in the synthesis band")
    variance = variance * (target / total) if total > 0 else variance
    amplitude = np.sqrt(2.0 * variance)
    if rayleigh:  # Rayleigh with E[a^2] = 2 variance: a = sqrt(variance) sqrt(-2 ln U)
        amplitude = np.sqrt(variance) * np.sqrt(-2.0 * np.log1p(-rng.uniform(0, 1, omega.size)))
    return make_components(omega, amplitude, phase, depth, g)


def spectral_bands(batch, tail: float = DEFAULT_TAIL, n_grid: int = 8192,
                   chunk: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """`spectral_band` of every spectrum of a `spectra.SpectrumBatch`: (low, high) (m,)
    rad/s. The family's spectra are scaled copies in x = w / wp, so each band is wp times
    that of its shape on a common grid of x (`spectra.relative_grid`): the PM shape's
    cumulative integral is formed once, and a JONSWAP spectrum's only where its peak
    enhancement is not 1 (`peak_factors`), `chunk` spectra at a time."""
    if not 0 < tail < 0.5:
        raise WaveError(f"spectral tail fraction must be in (0, 0.5), got {tail}")
    wp = batch.wp[:, 0]
    x, pm = spectra.relative_grid(n_grid)
    window, factors = batch.peak_factors(n_grid)
    a, b = window.start, window.stop
    lo, hi = max(a - 1, 0), min(b + 1, n_grid)  # the points whose increments change
    head, steps, rest = _family_integral(n_grid, lo, hi)
    count = 1 if factors is None else wp.size  # PM: every row is the same
    if count == 1:  # one row as 1-D arrays and floats: the same operations, fewer calls
        y = pm[lo:hi].copy()
        if factors is not None:
            y[a - lo:b - lo] *= factors[0]
        inner = np.zeros(y.shape)
        inner[1:] = np.cumsum(steps * (y[1:] + y[:-1]) / 2.0)
        inner += head[-1]
        total = float(inner[-1] + rest[-1])
        x_lo, x_hi = (np.array([_crossing_one(q, head, inner, rest, x, lo, hi)])
                      for q in (0.25 * tail * total, (1.0 - 0.75 * tail) * total))
        return wp * x_lo, wp * x_hi
    x_lo, x_hi = np.empty(count), np.empty(count)
    for start in range(0, count, chunk):
        rows = slice(start, min(start + chunk, count))
        y = np.tile(pm[lo:hi], (rows.stop - rows.start, 1))
        if factors is not None:
            y[:, a - lo:b - lo] *= factors[rows]
        inner = np.zeros(y.shape)  # the integral at points lo .. hi - 1
        inner[:, 1:] = np.cumsum(steps * (y[:, 1:] + y[:, :-1]) / 2.0, axis=1)
        inner += head[-1]
        total = inner[:, -1] + rest[-1]
        both = _crossing(np.concatenate([0.25 * tail * total, (1.0 - 0.75 * tail) * total]),
                         head, np.concatenate([inner, inner]), rest, x, lo, hi)
        x_lo[rows], x_hi[rows] = both[:total.size], both[total.size:]
    return wp * x_lo, wp * x_hi


def _crossing_one(q: float, head, inner, rest, x, lo: int, hi: int) -> float:
    """`_crossing` of one row (inner (hi - lo,), nondecreasing) as a float, the same value."""
    if q <= head[-1]:
        return float(np.interp(q, head, x[:lo + 1]))
    if q > inner[-1]:
        return float(np.interp(q - inner[-1], rest, x[hi - 1:]))
    j = min(max(int(np.searchsorted(inner, q, side="right")) - 1, 0), inner.size - 2)
    xs = x[lo:hi]
    return float((xs[j + 1] - xs[j]) / (inner[j + 1] - inner[j]) * (q - inner[j]) + xs[j])


def _crossing(q, head, inner, rest, x, lo: int, hi: int) -> np.ndarray:
    """Per row, where the cumulative integral (`spectral_bands`: head at points 0 .. lo,
    inner (m, hi - lo) at lo .. hi - 1, inner[:, -1] + rest at hi - 1 ..) reaches q (m,),
    linearly interpolated on the grid x."""
    out = np.empty(q.size)
    in_head, in_rest = q <= head[-1], q > inner[:, -1]
    if in_head.any():
        out[in_head] = np.interp(q[in_head], head, x[:lo + 1])
    if in_rest.any():
        out[in_rest] = np.interp(q[in_rest] - inner[in_rest, -1], rest, x[hi - 1:])
    mid = np.flatnonzero(~in_head & ~in_rest)
    if mid.size:
        c, xs = inner[mid], x[lo:hi]
        j = np.clip(np.sum(c <= q[mid, None], axis=1) - 1, 0, c.shape[1] - 2)
        c0, c1 = c[np.arange(mid.size), j], c[np.arange(mid.size), j + 1]
        out[mid] = (xs[j + 1] - xs[j]) / (c1 - c0) * (q[mid] - c0) + xs[j]
    return out


@lru_cache(maxsize=8)
def _family_integral(n_grid: int, lo: int, hi: int):
    """The PM shape's cumulative trapezoidal integral on `spectra.relative_grid(n_grid)`
    outside the points lo .. hi - 1: its values at points 0 .. lo, the grid steps of the
    intervals between points lo .. hi - 1, and the integral from point hi - 1 on at
    points hi - 1 .. n_grid - 1 (starting from 0)."""
    x, pm = spectra.relative_grid(n_grid)
    step = np.diff(x)
    inc = step * (pm[1:] + pm[:-1]) / 2.0
    head = np.concatenate([[0.0], np.cumsum(inc[:lo])])
    tail = np.concatenate([[0.0], np.cumsum(inc[hi - 1:])])
    for a in (head, tail):
        a.setflags(write=False)
    return head, step[lo:hi - 1], tail


def _band_of(w, shapes, tail: float) -> tuple[np.ndarray, np.ndarray]:
    """Per row of shapes (m, k) on the grid w (k,): the frequencies below which a quarter
    of `tail` and above which the rest of its integral lies (the grid's ends if empty)."""
    cum = integrate.cumulative_trapezoid(shapes, w, initial=0.0, axis=-1)
    lo, hi = np.full(len(cum), w[0]), np.full(len(cum), w[-1])
    for r in np.flatnonzero(cum[:, -1] > 0):
        c = cum[r] / cum[r, -1]
        lo[r] = np.interp(0.25 * tail, c, w)
        hi[r] = np.interp(1.0 - 0.75 * tail, c, w)
    return lo, hi


def synthesise_many(batch, rngs, n_components: int = DEFAULT_COMPONENTS):
    """`synthesise` (jitter, no Rayleigh amplitudes) of every spectrum of a
    `spectra.SpectrumBatch`, spectrum i drawing from rngs[i] (distinct generators): the
    same draws and values as one call each. Returns omega (rad/s), amplitude (m) and phase
    (rad), each (m, n_components); wavenumbers are left to `make_components`."""
    check_components(n_components)
    if not all(isinstance(rng, np.random.Generator) for rng in rngs):
        raise WaveError("synthesis needs a numpy.random.Generator (e.g. "
                        "numpy.random.default_rng(seed)), never the global RNG")
    lo, hi = spectral_bands(batch)
    if lo.size == 1:
        return _synthesise_one(batch, rngs[0], n_components, float(lo[0]), float(hi[0]))
    bad = ~((0 < lo) & (lo < hi) & np.isfinite(hi))
    if bad.any():
        q = int(np.flatnonzero(bad)[0])
        raise WaveError(f"synthesis band must satisfy 0 < low < high (rad/s), got "
                        f"({lo[q]}, {hi[q]})")
    n = n_components
    offset = np.empty((lo.size, n))
    phase = np.empty((lo.size, n))
    for q, rng in enumerate(rngs):  # each generator's draws in synthesise's order
        offset[q] = rng.uniform(0.0, 1.0, n)
        phase[q] = rng.uniform(0.0, 2.0 * np.pi, n)
    dw = ((hi - lo) / n)[:, None]
    omega = lo[:, None] + (np.arange(n) + offset) * dw
    variance = batch.shape(omega) * dw
    target = np.array([h**2 / 16.0 for h in batch.hs[:, 0].tolist()])[:, None]
    total = np.array([float(np.sum(v)) for v in variance])[:, None]
    if np.any((target > 0) & ~(total > 0)):
        raise WaveError("the spectrum has no energy in the synthesis band")
    variance = np.where(total > 0, variance * (target / np.where(total > 0, total, 1.0)),
                        variance)
    return omega, np.sqrt(2.0 * variance), phase


def _synthesise_one(batch, rng, n: int, lo: float, hi: float):
    """`synthesise_many` of a batch of one spectrum with band (lo, hi) rad/s: the band's
    check, the draws and the normalisation in floats, the same values."""
    if not (0 < lo < hi and math.isfinite(hi)):
        raise WaveError(f"synthesis band must satisfy 0 < low < high (rad/s), got "
                        f"({lo}, {hi})")
    offset = rng.uniform(0.0, 1.0, n)
    phase = rng.uniform(0.0, 2.0 * np.pi, n)[None]
    dw = (hi - lo) / n
    omega = (lo + (np.arange(n) + offset) * dw)[None]
    variance = batch.shape(omega) * dw
    target, total = float(batch.hs[0, 0]) ** 2 / 16.0, float(np.sum(variance[0]))
    if target > 0 and not total > 0:
        raise WaveError("the spectrum has no energy in the synthesis band")
    if total > 0:
        variance = variance * (target / total)
    return omega, np.sqrt(2.0 * variance), phase


# --------------------------------------------------------------------------- records


def read_record(path):
    """Read a measured elevation record: (t (s), eta (m)) as float arrays.

    CSV with a header and columns `t` (s) and `eta` (m), or NetCDF (.nc) with a variable
    `eta` on a coordinate `time` (s, or datetime64). Problems are WaveErrors naming the file.
    """
    path = Path(path)
    if path.suffix.lower() in (".nc", ".nc4", ".netcdf", ".cdf"):
        return _read_record_netcdf(path)
    cols = read_csv_columns(path)
    missing = [c for c in ("t", "eta") if c not in cols]
    if missing:
        raise WaveError(f"{path}: a record CSV needs columns 't' (s) and 'eta' (m); "
                        f"missing {', '.join(missing)}")
    return cols["t"], cols["eta"]


def _read_record_netcdf(path: Path):
    ds = read_netcdf(path, "record")
    if "eta" not in ds or "time" not in ds["eta"].coords or ds["eta"].ndim != 1:
        raise WaveError(f"{path}: a record NetCDF needs a 1-D variable 'eta' (m) on a "
                        f"coordinate 'time' (s)")
    t = ds["time"].values
    if np.issubdtype(t.dtype, np.datetime64):
        t = (t - t[0]) / np.timedelta64(1, "s")
    return np.asarray(t, dtype=float), np.asarray(ds["eta"].values, dtype=float)


def components_from_record(t, eta, depth: float | None = None, *, omega_max: float | None = None,
                           g: float = GRAVITY) -> WaveComponents:
    """Replay a measured record eta(t) (m at s) by FFT decomposition into components.

    The record must be uniformly sampled (>= 8 samples); its mean is removed and its start
    becomes t = 0. The components reproduce the record exactly at the sample times and
    repeat it with period N dt beyond its end. Optional `omega_max` (rad/s) low-passes.
    The replay is not ramped here: use `ramp_factor` (the excitation and kinematics series
    apply it, default 10 s) so that the floater starts from calm water.
    """
    t = np.asarray(t, dtype=float).reshape(-1)
    eta = np.asarray(eta, dtype=float).reshape(-1)
    if t.size != eta.size or t.size < 8:
        raise WaveError("a wave record needs equal-length t and eta with at least 8 samples")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(eta))):
        raise WaveError("a wave record holds non-finite values")
    steps = np.diff(t)
    dt = (t[-1] - t[0]) / (t.size - 1)
    if not (dt > 0 and np.all(np.abs(steps - dt) <= 1e-6 * dt)):
        raise WaveError("a wave record must be uniformly sampled in increasing time")
    spec = np.fft.rfft(eta - eta.mean())
    n = eta.size
    omega = 2.0 * np.pi * np.arange(spec.size) / (n * dt)
    amplitude = 2.0 * np.abs(spec) / n
    if n % 2 == 0:
        amplitude[-1] *= 0.5  # the Nyquist term is not doubled
    keep = omega > 0
    if omega_max is not None:
        keep &= omega <= omega_max
    return make_components(omega[keep], amplitude[keep], np.angle(spec)[keep], depth, g)


# --------------------------------------------------------------------------- evaluation


def harmonic_sum(omega, phase, coeffs, t) -> np.ndarray:
    """Q(t) = Re sum_i q_i exp(-i (w_i t + phi_i)) for complex coefficients q (n, m).

    t (s) of any shape; returns t.shape + (m,) float64. Uniform 1-D grids use the rotation
    (module docstring); anything else a chunked direct evaluation.
    """
    omega = np.asarray(omega, dtype=float)
    phase = np.asarray(phase, dtype=float)
    coeffs = np.asarray(coeffs, dtype=complex).reshape(omega.size, -1)
    t_arr = np.asarray(t, dtype=float)
    flat = t_arr.reshape(-1)
    if flat.size >= 2 * _BLOCK and _is_uniform(flat):
        dt = (flat[-1] - flat[0]) / (flat.size - 1)
        out = uniform_harmonic_sum(omega, phase, coeffs, flat[0], dt, flat.size)
    else:
        out = _direct_sum(omega, phase, coeffs, flat)
    return out.reshape(t_arr.shape + (coeffs.shape[1],))


def _is_uniform(t: np.ndarray) -> bool:
    dt = (t[-1] - t[0]) / (t.size - 1)
    k = np.arange(t.size)
    return bool(dt > 0 and np.all(np.abs(t - (t[0] + k * dt)) <= 1e-12 * max(abs(t[-1]), 1.0)))


def _direct_sum(omega, phase, coeffs, t) -> np.ndarray:
    out = np.empty((t.size, coeffs.shape[1]))
    step = max(1, _CHUNK_ELEMENTS // max(omega.size, 1))
    re, im = coeffs.real, coeffs.imag
    for start in range(0, t.size, step):
        theta = np.multiply.outer(t[start:start + step], omega) + phase
        # Re(q e^{-i theta}) = Re q cos theta + Im q sin theta
        out[start:start + step] = np.cos(theta) @ re + np.sin(theta) @ im
    return out


def uniform_harmonic_sum(omega, phase, coeffs, t0: float, dt: float, n_t: int) -> np.ndarray:
    """`harmonic_sum` on the grid t_k = t0 + k dt, k < n_t; returns (n_t, m).

    Each component's phasor e^{-i (omega t_k + phase)} is advanced by the rotation
    e^{-i omega dt} from one sample to the next and recomputed exactly every
    `_BLOCK` samples, so round-off stays at the 1e-12 level of a direct sum.
    """
    omega = np.ascontiguousarray(omega, dtype=float).ravel()
    coeffs = np.asarray(coeffs, dtype=complex).reshape(omega.size, -1)
    phase = np.ascontiguousarray(np.broadcast_to(phase, omega.shape), dtype=float)
    out = np.empty((int(n_t), coeffs.shape[1]))
    _rotating_sum(omega, phase, np.ascontiguousarray(coeffs.real.T),
                  np.ascontiguousarray(coeffs.imag.T), float(t0), float(dt), _BLOCK, out)
    return out


@njit(cache=True)
def _rotating_sum(omega, phase, c_re, c_im, t0, dt, block, out):
    """out[k, j] = sum_i Re((c_re + i c_im)[j, i] e^{-i (omega_i t_k + phase_i)})."""
    n = omega.size
    zr = np.empty(n)
    zi = np.empty(n)
    wr = np.empty(n)
    wi = np.empty(n)
    for i in range(n):
        wr[i] = math.cos(omega[i] * dt)
        wi[i] = -math.sin(omega[i] * dt)
    acc = np.empty((block, out.shape[1]))
    for k in range(0, out.shape[0], block):
        for i in range(n):
            a = omega[i] * (t0 + k * dt) + phase[i]
            zr[i] = math.cos(a)
            zi[i] = -math.sin(a)
        rows = min(block, out.shape[0] - k)
        rotating_rows(zr, zi, wr, wi, c_re, c_im, rows, acc)
        out[k:k + rows] = acc[:rows]


@njit(cache=True, fastmath={"reassoc", "nsz"})
def rotating_rows(zr, zi, wr, wi, c_re, c_im, rows, out):
    """out[q, j] = sum_i Re((c_re + i c_im)[j, i] (zr + i zi)[i]) for q < rows, the phasors
    (zr + i zi) rotated by (wr + i wi) after each row (left at the row after the last).

    The sum over components runs in vector lanes (reassociated: its round-off, ~1e-16 of
    the row's scale, depends on the number of components only); a single component's row is
    exact. Every caller passes C-contiguous arrays (c_re, c_im (m, n), out (>= rows, m)), so
    one compiled loop, and so one summation order, serves the whole-episode tables and the
    environments' blocks alike. The rotation is the plain complex product, unfused."""
    n = zr.shape[0]
    m = out.shape[1]
    if m == 3:  # the force tables: three sums and the rotation in one pass
        for q in range(rows):
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            for i in range(n):
                x_r, x_i = zr[i], zi[i]
                s0 += c_re[0, i] * x_r - c_im[0, i] * x_i
                s1 += c_re[1, i] * x_r - c_im[1, i] * x_i
                s2 += c_re[2, i] * x_r - c_im[2, i] * x_i
                zr[i] = x_r * wr[i] - x_i * wi[i]
                zi[i] = x_r * wi[i] + x_i * wr[i]
            out[q, 0] = s0
            out[q, 1] = s1
            out[q, 2] = s2
        return
    if m == 1:  # elevations
        for q in range(rows):
            s0 = 0.0
            for i in range(n):
                x_r, x_i = zr[i], zi[i]
                s0 += c_re[0, i] * x_r - c_im[0, i] * x_i
                zr[i] = x_r * wr[i] - x_i * wi[i]
                zi[i] = x_r * wi[i] + x_i * wr[i]
            out[q, 0] = s0
        return
    for q in range(rows):
        for j in range(m):
            s = 0.0
            for i in range(n):
                s += c_re[j, i] * zr[i] - c_im[j, i] * zi[i]
            out[q, j] = s
        for i in range(n):
            x_r, x_i = zr[i], zi[i]
            zr[i] = x_r * wr[i] - x_i * wi[i]
            zi[i] = x_r * wi[i] + x_i * wr[i]

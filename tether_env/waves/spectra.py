"""Wave spectra S(w) in m^2 s/rad over circular frequency w (rad/s), and their estimation.

Every spectrum is a frozen dataclass with `hs` (m), `tp` (s), `density(omega)` and
`support()` (a frequency range holding essentially all its energy). The parametric forms
share the Pierson-Moskowitz shape

    S_PM(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4),   wp = 2 pi / Tp,

whose zeroth moment is exactly Hs^2/16 (Bretschneider/ISSC is this shape, also given by
its mean period T1 = 2 pi m0/m1 = Tp / 1.2957). JONSWAP multiplies it by
gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)) and a constant C(gamma) found by quadrature so
that m0 stays Hs^2/16. Tabulated spectra come from CSV (omega in rad/s with S in
m^2 s/rad, or frequency in Hz with S in m^2/Hz) or an xarray DataArray (wavespectra: freq
in Hz, density per Hz, optional dir in degrees); per-Hz densities are divided by 2 pi.
Synthesis renormalises over its discrete band, so m0 = Hs^2/16 holds exactly for the
components actually used.

Estimation from records: `welch_spectrum` and `record_peak_period` (Welch with long
segments, Gaussian smoothing of 5 % of the peak frequency, parabolic peak refinement).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
from scipy import integrate, ndimage, signal
from scipy.special import gamma as gamma_function

from tether_env.errors import WaveError

GAMMA_RANGE = (1.0, 20.0)  # allowed JONSWAP peak enhancement
TP_OVER_T1 = (5.0 / 4.0) ** 0.25 * float(gamma_function(0.75))  # = 1.2957, PM shape


@runtime_checkable
class Spectrum(Protocol):
    """What synthesis needs from a spectrum."""

    @property
    def hs(self) -> float: ...  # m, 4 sqrt(m0)

    @property
    def tp(self) -> float: ...  # s, peak period

    def density(self, omega) -> np.ndarray: ...  # m^2 s/rad

    def support(self) -> tuple[float, float]: ...  # rad/s


MAX_PERIOD = 3600.0  # s, longest wave period accepted (swell stays below ~30 s)
MAX_OMEGA = 1000.0  # rad/s, highest regular-wave frequency accepted


def _check_hs_tp(hs: float, tp: float) -> None:
    if not (math.isfinite(hs) and hs >= 0):
        raise WaveError(f"Hs must be a non-negative height in m, got {hs}")
    if not (math.isfinite(tp) and 0 < tp <= MAX_PERIOD):
        raise WaveError(f"Tp must be a positive period of at most {MAX_PERIOD:g} s, got {tp}")


def _pm_density(omega, hs: float, tp: float) -> np.ndarray:
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * np.pi / tp
    safe = np.where(w > 0, w, 1.0)
    values = 5.0 / 16.0 * hs**2 * wp**4 * safe**-5 * np.exp(-1.25 * (wp / safe) ** 4)
    return np.where(w > 0, values, 0.0)


@dataclass(frozen=True)
class PiersonMoskowitz:
    """Two-parameter Pierson-Moskowitz spectrum (fully developed sea), Hs (m), Tp (s)."""

    hs: float
    tp: float

    def __post_init__(self):
        _check_hs_tp(self.hs, self.tp)

    def density(self, omega) -> np.ndarray:
        """S(w), m^2 s/rad."""
        return _pm_density(omega, self.hs, self.tp)

    def support(self) -> tuple[float, float]:
        """0.3 wp to 10 wp: less than 0.013 % of m0 lies outside."""
        wp = 2.0 * np.pi / self.tp
        return SUPPORT[0] * wp, SUPPORT[1] * wp


@dataclass(frozen=True)
class Bretschneider(PiersonMoskowitz):
    """Bretschneider / ISSC spectrum: the PM shape given Hs (m) and Tp (s) or mean period T1."""

    @classmethod
    def from_mean_period(cls, hs: float, t1: float) -> Bretschneider:
        """From the mean period T1 = 2 pi m0/m1 (s); Tp = 1.2957 T1 for this shape."""
        _check_hs_tp(hs, t1)
        return cls(hs, t1 * TP_OVER_T1)

    @property
    def t1(self) -> float:
        """Mean period 2 pi m0 / m1 (s)."""
        return self.tp / TP_OVER_T1


def _peak_enhancement(x, gamma: float, sigma_a: float, sigma_b: float) -> np.ndarray:
    """gamma ** exp(-(x-1)^2 / (2 sigma^2)), x = w/wp, sigma_a below the peak, sigma_b above."""
    sigma = np.where(x <= 1.0, sigma_a, sigma_b)
    return gamma ** np.exp(-((x - 1.0) ** 2) / (2.0 * sigma**2))


@lru_cache(maxsize=256)
def jonswap_normalisation(gamma: float, sigma_a: float, sigma_b: float) -> float:
    """C(gamma) making the JONSWAP m0 equal Hs^2/16 (1 at gamma = 1; ~1 - 0.287 ln gamma)."""
    if gamma == 1.0:
        return 1.0

    def excess(x):  # unit-m0 PM shape times (enhancement - 1), x = w/wp
        return 5.0 * x**-5 * np.exp(-1.25 * x**-4) * (_peak_enhancement(x, gamma, sigma_a,
                                                                          sigma_b) - 1.0)

    below = integrate.quad(excess, 0.05, 1.0, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    above = integrate.quad(excess, 1.0, 4.0, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    return 1.0 / (1.0 + below + above)


@dataclass(frozen=True)
class Jonswap:
    """JONSWAP: S_PM(w) C(gamma) gamma^r, r = exp(-(w - wp)^2 / (2 sigma^2 wp^2)).

    hs (m), tp (s), gamma in [1, 20] (1 gives PM), sigma_a / sigma_b: peak widths below /
    above wp. C(gamma) is computed by quadrature so that m0 = Hs^2/16.
    """

    hs: float
    tp: float
    gamma: float = 3.3
    sigma_a: float = 0.07
    sigma_b: float = 0.09

    def __post_init__(self):
        _check_hs_tp(self.hs, self.tp)
        lo, hi = GAMMA_RANGE
        if not (lo <= self.gamma <= hi):
            raise WaveError(f"JONSWAP gamma must be in [{lo:g}, {hi:g}], got {self.gamma}")
        if not (self.sigma_a > 0 and self.sigma_b > 0):
            raise WaveError("JONSWAP sigma_a and sigma_b must be positive")

    def density(self, omega) -> np.ndarray:
        """S(w), m^2 s/rad."""
        c = jonswap_normalisation(float(self.gamma), float(self.sigma_a), float(self.sigma_b))
        return c * self.shape(omega)

    def shape(self, omega) -> np.ndarray:
        """S(w) / C(gamma), m^2 s/rad: the density up to its constant, enough where it is
        renormalised (synthesis), without the quadrature of C for every new gamma."""
        x = np.asarray(omega, dtype=float) * self.tp / (2.0 * np.pi)
        return (_pm_density(omega, self.hs, self.tp)
                * _peak_enhancement(x, self.gamma, self.sigma_a, self.sigma_b))

    def support(self) -> tuple[float, float]:
        """0.3 wp to 10 wp, as for PM (the enhancement is negligible outside 0.5-2 wp)."""
        wp = 2.0 * np.pi / self.tp
        return SUPPORT[0] * wp, SUPPORT[1] * wp


@dataclass(frozen=True, eq=False)
class SpectrumBatch:
    """m parametric spectra of one family (`of`: all Jonswap with the same peak widths, or
    all of the Pierson-Moskowitz shape), their parameters as (m, 1) arrays: `shape(omega)`
    and `support()` give, row by row, exactly what each spectrum's own methods give."""

    hs: np.ndarray  # (m, 1) m
    tp: np.ndarray  # (m, 1) s
    factor: np.ndarray  # (m, 1) 5/16 Hs^2 wp^4 of the PM shape, m^2 (rad/s)^4
    wp: np.ndarray  # (m, 1) rad/s
    gamma: np.ndarray | None = None  # (m, 1) of a JONSWAP family
    sigma: tuple = (0.07, 0.09)

    @classmethod
    def of(cls, spectra) -> SpectrumBatch:
        """The batch of `spectra` (Jonswap, or PiersonMoskowitz and Bretschneider)."""
        jonswap = isinstance(spectra[0], Jonswap)
        if not all(isinstance(sp, Jonswap if jonswap else PiersonMoskowitz) for sp in spectra):
            raise WaveError("a spectrum batch holds spectra of one family")
        sigma = (spectra[0].sigma_a, spectra[0].sigma_b) if jonswap else (0.07, 0.09)
        if jonswap and any((sp.sigma_a, sp.sigma_b) != sigma for sp in spectra):
            raise WaveError("a JONSWAP batch needs one sigma_a and one sigma_b")
        wp = [2.0 * np.pi / sp.tp for sp in spectra]  # as _pm_density and support()

        def column(values):
            return np.array(values, dtype=float)[:, None]

        return cls(column([sp.hs for sp in spectra]), column([sp.tp for sp in spectra]),
                   column([5.0 / 16.0 * sp.hs**2 * w**4 for sp, w in zip(spectra, wp,
                                                                          strict=True)]),
                   column(wp), column([sp.gamma for sp in spectra]) if jonswap else None,
                   sigma)

    def shape(self, omega) -> np.ndarray:
        """(m, k): row i the i-th spectrum's `shape` (JONSWAP) or `density` (PM) at
        omega[i] (m, k) rad/s, in m^2 s/rad."""
        w = np.asarray(omega, dtype=float)
        safe = np.where(w > 0, w, 1.0)
        pm = np.where(w > 0, self.factor * safe**-5 * np.exp(-1.25 * (self.wp / safe) ** 4),
                      0.0)
        if self.gamma is None:
            return pm
        x = w * self.tp / (2.0 * np.pi)
        return pm * _peak_enhancement(x, self.gamma, *self.sigma)

    def support(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) (m,) rad/s: 0.3 wp to 10 wp, as each spectrum's `support`."""
        return SUPPORT[0] * self.wp[:, 0], SUPPORT[1] * self.wp[:, 0]

    def peak_factors(self, n_grid: int):
        """The JONSWAP peak enhancement gamma^r(x) of every spectrum on the part of the
        relative grid `relative_grid(n_grid)` where r(x) is not negligible: (window (a
        slice of the grid), factors (m, window length)); a PM family: factors None."""
        if self.gamma is None:
            return slice(0, 0), None  # no window
        r, window = _relative_enhancement(n_grid, *self.sigma)
        return window, self.gamma ** r


SUPPORT = (0.3, 10.0)  # relative frequencies w / wp of the parametric spectra's support
_NEGLIGIBLE = 1e-18  # exponents r of gamma^r below which gamma^r rounds to 1 (gamma <= 20)


def relative_grid(n_grid: int) -> tuple[np.ndarray, np.ndarray]:
    """The parametric spectra on relative frequencies x = w / wp: n_grid points of x over
    their support and the PM shape x^-5 exp(-5/4 x^-4) there (each spectrum's density at
    w = wp x is proportional to it, times `SpectrumBatch.peak_factors` for JONSWAP)."""
    return _relative_pm(n_grid)


@lru_cache(maxsize=8)
def _relative_pm(n_grid: int) -> tuple[np.ndarray, np.ndarray]:
    x = np.linspace(*SUPPORT, n_grid)
    pm = x**-5 * np.exp(-1.25 * x**-4)
    x.setflags(write=False)
    pm.setflags(write=False)
    return x, pm


@lru_cache(maxsize=8)
def _relative_enhancement(n_grid: int, sigma_a: float, sigma_b: float):
    """The JONSWAP exponent r(x) = exp(-(x - 1)^2 / (2 sigma^2)) on `_relative_pm`'s grid
    where it exceeds _NEGLIGIBLE, and that window (a slice)."""
    x = _relative_pm(n_grid)[0]
    sigma = np.where(x <= 1.0, sigma_a, sigma_b)
    r = np.exp(-((x - 1.0) ** 2) / (2.0 * sigma**2))
    keep = np.flatnonzero(r > _NEGLIGIBLE)
    window = slice(int(keep[0]), int(keep[-1]) + 1)
    r = r[window]
    r.setflags(write=False)
    return r, window


@dataclass(frozen=True)
class RegularWave:
    """A regular wave eta = amplitude cos(omega t): one component, a Dirac-delta spectrum.

    amplitude (m), omega (rad/s). `hs` = 4 sqrt(a^2/2) is the energy-equivalent Hs.
    """

    amplitude: float
    omega: float

    def __post_init__(self):
        if not (math.isfinite(self.amplitude) and self.amplitude >= 0):
            raise WaveError(f"wave amplitude must be non-negative (m), got {self.amplitude}")
        if not (math.isfinite(self.omega) and 2 * math.pi / MAX_PERIOD <= self.omega <= MAX_OMEGA):
            raise WaveError(f"wave frequency must be from {2 * math.pi / MAX_PERIOD:.3g} to "
                            f"{MAX_OMEGA:g} rad/s, got {self.omega}")

    @classmethod
    def from_hs_tp(cls, hs: float, tp: float) -> RegularWave:
        """The regular wave with the same m0 as a sea of `hs` (m): a = Hs / (2 sqrt 2)."""
        _check_hs_tp(hs, tp)
        return cls(hs / (2.0 * math.sqrt(2.0)), 2.0 * np.pi / tp)

    @property
    def hs(self) -> float:
        return 2.0 * math.sqrt(2.0) * self.amplitude

    @property
    def tp(self) -> float:
        return 2.0 * np.pi / self.omega

    def density(self, omega) -> np.ndarray:
        """Zero everywhere: all energy a^2/2 sits at `self.omega` (use regular_components)."""
        return np.zeros_like(np.asarray(omega, dtype=float))

    def support(self) -> tuple[float, float]:
        return self.omega, self.omega


@dataclass(frozen=True, eq=False)
class TabulatedSpectrum:
    """A spectrum given as a table, linearly interpolated, zero outside the table.

    omega (rad/s, increasing, >= 3 rows), values S (m^2 s/rad, finite, >= 0, not all zero).
    """

    omega: np.ndarray
    values: np.ndarray

    def __post_init__(self):
        w = np.array(self.omega, dtype=float)
        s = np.array(self.values, dtype=float)
        if w.ndim != 1 or w.shape != s.shape or w.size < 3:
            raise WaveError("a spectrum table needs two equal 1-D columns of at least 3 rows")
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(s))):
            raise WaveError("a spectrum table holds non-finite values")
        if np.any(np.diff(w) <= 0) or w[0] < 0:
            raise WaveError("spectrum table frequencies must be non-negative and increasing")
        if np.any(s < 0) or not np.any(s > 0):
            raise WaveError("spectrum table densities must be >= 0 and not all zero")
        w.setflags(write=False)
        s.setflags(write=False)
        object.__setattr__(self, "omega", w)
        object.__setattr__(self, "values", s)

    @property
    def hs(self) -> float:
        return 4.0 * math.sqrt(float(integrate.trapezoid(self.values, self.omega)))

    @property
    def tp(self) -> float:
        return 2.0 * np.pi / float(self.omega[np.argmax(self.values)])

    def density(self, omega) -> np.ndarray:
        """S(w), m^2 s/rad, linear interpolation of the table."""
        return np.interp(omega, self.omega, self.values, left=0.0, right=0.0)

    def support(self) -> tuple[float, float]:
        return float(self.omega[0]), float(self.omega[-1])

    @classmethod
    def from_hz(cls, frequency, density) -> TabulatedSpectrum:
        """From frequency f (Hz) and S_f (m^2/Hz): w = 2 pi f, S(w) = S_f / (2 pi)."""
        return cls(2.0 * np.pi * np.asarray(frequency, dtype=float),
                   np.asarray(density, dtype=float) / (2.0 * np.pi))

    @classmethod
    def from_csv(cls, path) -> TabulatedSpectrum:
        """Read a CSV with a header row and columns `omega` (rad/s) and `S` (m^2 s/rad), or
        `frequency` / `freq` (Hz) and `S` (m^2/Hz). Lines starting with '#' are comments."""
        cols = read_csv_columns(path)
        if "S" not in cols:
            raise WaveError(f"{path}: spectrum table needs a column 'S'")
        try:
            if "omega" in cols:
                return cls(cols["omega"], cols["S"])
            for name in ("frequency", "freq"):
                if name in cols:
                    return cls.from_hz(cols[name], cols["S"])
        except WaveError as exc:
            raise WaveError(f"{path}: {exc}") from None
        raise WaveError(f"{path}: spectrum table needs a column 'omega' (rad/s) or "
                        f"'frequency' (Hz)")

    @classmethod
    def from_dataarray(cls, da) -> TabulatedSpectrum:
        """From an xarray DataArray, e.g. a `wavespectra` spectrum.

        Frequency coordinate `freq` (Hz) with density in m^2/Hz (wavespectra's convention),
        or `omega` (rad/s) with m^2 s/rad. A directional spectrum with a `dir` dimension
        (degrees, density per degree, as wavespectra's `efth`) is integrated over
        direction first (sum times the direction step 360/n_dir, as `spec.oned()` does).
        Any other dimension must have length 1.
        """
        if "dir" in da.dims:
            ndir = da.sizes["dir"]
            if ndir < 1:
                raise WaveError("directional spectrum has an empty 'dir' dimension")
            da = da.sum("dir") * (360.0 / ndir)
        extra = [d for d in da.dims if d not in ("freq", "omega") and da.sizes[d] != 1]
        if extra:
            raise WaveError(f"spectrum DataArray has extra dimension(s) {extra}: select one "
                            f"spectrum first (e.g. .isel(time=0))")
        da = da.squeeze(drop=True)
        if da.ndim != 1:
            raise WaveError(f"spectrum DataArray must be 1-D over 'freq' (Hz) or 'omega' "
                            f"(rad/s), got dims {da.dims}")
        dim = da.dims[0]
        if dim == "freq":
            return cls.from_hz(da["freq"].values, da.values)
        if dim == "omega":
            return cls(da["omega"].values, da.values)
        raise WaveError(f"spectrum DataArray needs a 'freq' (Hz) or 'omega' (rad/s) "
                        f"dimension, got {dim!r}")

    @classmethod
    def from_netcdf(cls, path, variable: str | None = None) -> TabulatedSpectrum:
        """Read a NetCDF spectrum (e.g. written by wavespectra): `variable` (default `efth`,
        else the only data variable) goes through `from_dataarray`."""
        path = Path(path)
        ds = read_netcdf(path, "spectrum")
        names = list(ds.data_vars)
        name = variable or ("efth" if "efth" in names else (names[0] if len(names) == 1
                                                              else None))
        if name is None or name not in ds:
            raise WaveError(f"{path}: name the spectrum variable (have {', '.join(names)})")
        try:
            return cls.from_dataarray(ds[name])
        except WaveError as exc:
            raise WaveError(f"{path}: {exc}") from None

    @classmethod
    def from_file(cls, path) -> TabulatedSpectrum:
        """CSV (`from_csv`) or NetCDF (`.nc`, `from_netcdf`) by file suffix."""
        if Path(path).suffix.lower() in (".nc", ".nc4", ".netcdf", ".cdf"):
            return cls.from_netcdf(path)
        return cls.from_csv(path)


def read_netcdf(path: Path, what: str):
    """The whole xarray Dataset in `path`, loaded and closed; WaveError naming `what`
    ("spectrum", "record") if the file is missing or unreadable."""
    import xarray as xr

    if not path.is_file():
        raise WaveError(f"{path}: no such {what} file")
    try:
        with xr.open_dataset(path) as handle:
            return handle.load()
    except Exception as exc:  # noqa: BLE001 - any reader failure is a malformed file
        raise WaveError(f"{path}: not a readable NetCDF {what} ({type(exc).__name__})") from None


def read_csv_columns(path) -> dict[str, np.ndarray]:
    """Read a numeric CSV with a header row into {column name: float array}.

    Any problem (missing file, no header, ragged rows, non-numbers) is a WaveError naming
    the file.
    """
    path = Path(path)
    try:
        with path.open(newline="") as handle:
            rows = [r for r in csv.reader(handle) if r and not r[0].lstrip().startswith("#")]
    except OSError as exc:
        raise WaveError(f"{path}: cannot read ({exc.strerror or exc})") from None
    except (UnicodeDecodeError, csv.Error):
        raise WaveError(f"{path}: not a text CSV file") from None
    if len(rows) < 2:
        raise WaveError(f"{path}: needs a header row and at least one data row")
    names = [c.strip() for c in rows[0]]
    if any(len(r) != len(names) for r in rows[1:]):
        raise WaveError(f"{path}: every row must have {len(names)} columns ({', '.join(names)})")
    try:
        data = np.array([[float(c) for c in r] for r in rows[1:]])
    except ValueError:
        raise WaveError(f"{path}: non-numeric value below the header") from None
    return {name: data[:, j] for j, name in enumerate(names)}


SPECTRUM_NAMES = ("jonswap", "pm", "bretschneider", "issc", "regular", "table")


def from_name(name: str, **params):
    """Build a spectrum by name.

    jonswap(hs, tp, gamma=3.3, sigma_a=0.07, sigma_b=0.09); pm(hs, tp);
    bretschneider(hs, tp) or bretschneider(hs, t1=...); issc(hs, t1) (or tp);
    regular(hs, tp) (energy-equivalent, see RegularWave.from_hs_tp) or regular(amplitude,
    omega); table(path=CSV) or table(data=DataArray).
    """
    key = name.lower()
    try:
        builder = _BUILDERS[key]
    except KeyError:
        raise WaveError(f"unknown spectrum {name!r}; valid: {', '.join(SPECTRUM_NAMES)}") from None
    try:
        return builder(**params)
    except TypeError as exc:
        raise WaveError(f"spectrum {key!r}: {exc}") from None


def _period_spectrum(hs, tp=None, t1=None):
    if (tp is None) == (t1 is None):
        raise WaveError("give exactly one of tp (peak period) and t1 (mean period)")
    return Bretschneider(hs, tp) if t1 is None else Bretschneider.from_mean_period(hs, t1)


def _regular(hs=None, tp=None, amplitude=None, omega=None):
    if amplitude is not None and omega is not None and hs is None and tp is None:
        return RegularWave(amplitude, omega)
    if hs is not None and tp is not None and amplitude is None and omega is None:
        return RegularWave.from_hs_tp(hs, tp)
    raise WaveError("a regular wave needs (hs, tp) or (amplitude, omega)")


def _table(path=None, data=None):
    if (path is None) == (data is None):
        raise WaveError("a table spectrum needs exactly one of path (CSV) and data (DataArray)")
    return TabulatedSpectrum.from_file(path) if data is None else TabulatedSpectrum.from_dataarray(
        data)


_BUILDERS = {
    "jonswap": Jonswap,
    "pm": PiersonMoskowitz,
    "bretschneider": _period_spectrum,
    "issc": _period_spectrum,
    "regular": _regular,
    "table": _table,
}


def welch_spectrum(eta, dt: float, segment_duration: float | None = None):
    """Smoothed one-sided spectrum of a record: (omega (rad/s), S (m^2 s/rad)).

    eta (m) sampled every dt (s). Welch, Hann window, 50 % overlap, mean removed; segments
    of `segment_duration` s (default: 1/8 of the record, about 15 averaged segments).
    The density is converted from per Hz to per rad/s: S(w) = S_f / (2 pi).
    """
    eta = np.asarray(eta, dtype=float)
    if eta.ndim != 1 or eta.size < 16 or not np.all(np.isfinite(eta)):
        raise WaveError("a spectrum estimate needs a finite 1-D record of at least 16 samples")
    if not (math.isfinite(dt) and dt > 0):
        raise WaveError(f"sampling interval must be positive (s), got {dt}")
    seg = segment_duration if segment_duration is not None else eta.size * dt / 8.0
    nperseg = int(min(eta.size, max(16, round(seg / dt))))
    f, s = signal.welch(eta, fs=1.0 / dt, window="hann", nperseg=nperseg, detrend="constant")
    return 2.0 * np.pi * f, s / (2.0 * np.pi)


def peak_period(omega, density) -> float:
    """Peak period (s) of a sampled spectrum, refined by a parabola through the top 3 bins.

    omega (rad/s) must be uniformly spaced; density in any unit.
    """
    density = np.asarray(density, dtype=float)
    i = int(np.argmax(density))
    if 0 < i < len(density) - 1:
        left, mid, right = density[i - 1], density[i], density[i + 1]
        curvature = left - 2.0 * mid + right
        shift = 0.5 * (left - right) / curvature if curvature < 0 else 0.0
        wp = omega[i] + shift * (omega[i + 1] - omega[i])
    else:
        wp = omega[i]
    return float(2.0 * np.pi / wp) if wp > 0 else math.inf


PEAK_SMOOTHING = 0.05  # Gaussian smoothing width relative to the peak frequency


def smooth_spectrum(omega, density, smoothing: float = PEAK_SMOOTHING) -> np.ndarray:
    """Gaussian-smoothed density on a uniform omega grid (rad/s), same unit as `density`.

    The kernel's standard deviation is `smoothing` times the peak frequency, located from
    the raw maximum and then once more from the smoothed density.
    """
    omega = np.asarray(omega, dtype=float)
    raw = np.asarray(density, dtype=float)
    smoothed = raw
    step = omega[1] - omega[0]
    for _ in range(2):
        sigma_bins = smoothing * omega[int(np.argmax(smoothed))] / step
        if sigma_bins > 0.3:
            smoothed = ndimage.gaussian_filter1d(raw, sigma_bins, mode="nearest")
    return smoothed


def smoothed_peak_period(omega, density, smoothing: float = PEAK_SMOOTHING) -> float:
    """Peak period (s) of a noisy spectrum estimate on a uniform omega grid (rad/s):
    `smooth_spectrum`, then the 3-point parabola of `peak_period`."""
    return peak_period(omega, smooth_spectrum(omega, density, smoothing))


def record_peak_period(eta, dt: float, segment_duration: float | None = None,
                       smoothing: float = PEAK_SMOOTHING) -> float:
    """Peak period (s) of a record eta (m, every dt s): `welch_spectrum` with long segments
    (default 1/8 of the record), then `smoothed_peak_period`.

    On 1800 s JONSWAP (gamma 3.3) records this is within about 2 % of Tp (bias -0.6 %,
    scatter 0.7 % over seeds); for the broader Pierson-Moskowitz peak the scatter is
    about 3 %.
    """
    omega, density = welch_spectrum(eta, dt, segment_duration)
    return smoothed_peak_period(omega, density, smoothing)


def spectral_moment(spectrum, order: int = 0, n_grid: int = 20001) -> float:
    """n-th moment int w^n S(w) dw (m^2 (rad/s)^n) by the trapezoid rule: uniform over
    `spectrum.support()`, then a geometric grid up to 1000 times its top for the tail."""
    lo, hi = spectrum.support()
    if hi <= lo:
        return math.nan
    w = np.concatenate([np.linspace(lo, hi, n_grid), np.geomspace(hi, 1e3 * hi, 4001)[1:]])
    return float(integrate.trapezoid(w**order * spectrum.density(w), w))

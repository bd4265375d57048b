"""Spectral analysis of irregular-wave records (physics.md sections 7 and 8).

- Auto- and cross-spectra by Welch's method (Hann window, 50 % overlap, mean removed),
  one-sided densities per rad/s; several realisations are pooled by averaging their
  segment estimates (equal lengths), which is Welch over all their segments.
- Response function from the cross-spectrum with the wave elevation at x = 0,
  H(w) = G_eta,x / G_eta,eta, in the package's convention: a response q(t) = Re(a Q
  e^{-i w t}) to eta = a cos(w t) has Q = conj(H_fft), so |Q| = |H_fft| and the phase is
  reported as arg Q (lag of q behind eta); coherence gamma^2 = |G_eta,x|^2 /
  (G_eta,eta G_x,x) (1 for a noise-free linear system, less where the response holds
  nonlinear or unrelated energy, e.g. sub-harmonic pitch).
- Statistics of a record: mean, standard deviation, significant amplitude 2 std (the mean
  of the highest third of the amplitudes of a narrow-band Gaussian process; the
  significant double amplitude, like Hs, is 4 std), minimum and maximum.
- Band energy: the integral of a density over [w_lo, w_hi] (trapezoid on the bins inside).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import integrate, signal

from tether_env.errors import TetherEnvError


@dataclass(frozen=True)
class CrossSpectra:
    """One-sided spectral estimates on a common grid."""

    omega: np.ndarray  # rad/s
    g_xx: np.ndarray  # input (wave) density, (units of x)^2 s/rad
    g_yy: np.ndarray  # (n_ch, n_w) response densities, (units of y)^2 s/rad
    g_xy: np.ndarray  # (n_ch, n_w) complex cross densities (scipy: conj(X) Y)
    n_segments: int  # segments averaged (all realisations)
    segment_duration: float  # s

    @property
    def transfer(self) -> np.ndarray:
        """H(w) = G_xy / G_xx in the package's e^{-i w t} convention, (n_ch, n_w)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.conj(self.g_xy / self.g_xx)

    @property
    def coherence(self) -> np.ndarray:
        """gamma^2 = |G_xy|^2 / (G_xx G_yy), (n_ch, n_w), NaN where a density is 0."""
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.abs(self.g_xy) ** 2 / (self.g_xx * self.g_yy)
        return np.where(np.isfinite(c), c, np.nan)


def segment_length(n: int, dt: float, segment_duration: float | None) -> int:
    """Samples per Welch segment (default: 1/8 of the record, at least 16)."""
    seg = segment_duration if segment_duration is not None else n * dt / 8.0
    return int(min(n, max(16, round(seg / dt))))


def cross_spectra(x, ys, dt: float, segment_duration: float | None = None) -> CrossSpectra:
    """Spectra of input records x (n_real, n_t) or (n_t,) and outputs ys (n_real, n_ch, n_t)
    or (n_ch, n_t), sampled every dt s; realisations pooled."""
    x = np.asarray(x, float)
    ys = np.asarray(ys, float)
    if x.ndim == 1:
        x, ys = x[None], ys[None]
    if ys.ndim != 3 or ys.shape[0] != x.shape[0] or ys.shape[2] != x.shape[1]:
        raise TetherEnvError("cross_spectra needs x (n_real, n_t) and ys (n_real, n_ch, n_t)")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(ys))):
        raise TetherEnvError("records for spectral analysis hold non-finite values")
    if not (math.isfinite(dt) and dt > 0):
        raise TetherEnvError(f"sampling interval must be positive (s), got {dt}")
    n = x.shape[1]
    nper = segment_length(n, dt, segment_duration)
    kw = dict(fs=1.0 / dt, window="hann", nperseg=nper, detrend="constant")
    f, gxx = signal.welch(x, axis=-1, **kw)
    _, gyy = signal.welch(ys, axis=-1, **kw)
    _, gxy = signal.csd(x[:, None, :], ys, axis=-1, **kw)
    per_rad = 1.0 / (2.0 * np.pi)
    n_seg = x.shape[0] * max(1, 1 + (n - nper) // (nper // 2))
    return CrossSpectra(2 * np.pi * f, gxx.mean(axis=0) * per_rad, gyy.mean(axis=0) * per_rad,
                        gxy.mean(axis=0) * per_rad, int(n_seg), nper * dt)


def statistics(x) -> dict:
    """mean, std, significant (2 std, significant amplitude about the mean), min, max and
    max_deviation (largest |x - mean|) of a record (units of x)."""
    x = np.asarray(x, float)
    mean = float(np.mean(x))
    std = float(np.std(x))
    return {"mean": mean, "std": std, "significant": 2.0 * std,
            "significant_double_amplitude": 4.0 * std, "min": float(np.min(x)),
            "max": float(np.max(x)), "max_deviation": float(np.max(np.abs(x - mean)))}


def band_energy(omega, density, lo: float, hi: float) -> float:
    """int_lo^hi density dw (trapezoid over the grid points inside [lo, hi]; rad/s)."""
    omega = np.asarray(omega, float)
    density = np.asarray(density, float)
    sel = (omega >= lo) & (omega <= hi)
    if sel.sum() < 2:
        return 0.0
    return float(integrate.trapezoid(density[sel], omega[sel]))


def rao_agreement(measured, coherence, reference, mask=None, coherence_min: float = 0.95):
    """Largest relative deviation |measured/reference - 1| where coherence > coherence_min
    (and `mask`), with the number of such bins; (nan, 0) if none."""
    measured, coherence, reference = (np.asarray(v, float) for v in (measured, coherence,
                                                                      reference))
    sel = (coherence > coherence_min) & (reference > 0) & np.isfinite(measured)
    if mask is not None:
        sel &= np.asarray(mask, bool)
    if not sel.any():
        return math.nan, 0
    return float(np.max(np.abs(measured[sel] / reference[sel] - 1.0))), int(sel.sum())

"""Streaming band amplitudes: the metrics of an episode kept current at every sample.

A signal x sampled every dt s is passed through causal Butterworth band-passes (order 8,
second-order sections, band centre +- a fraction); the band's amplitude is sqrt(2) times
the RMS of the filtered signal over the second half of the samples so far, so a sinusoid
inside the band reads as its amplitude. For a band of +-25 %: the gain is 1 within 0.5 %
from 0.8 to 1.2 times the centre, 0.97 at 0.8 and 1.2, 0.7 at the edges, 0.011 at 1.5 and
1e-4 at 2 times the centre. Each sample costs O(1): the squared outputs are kept (float32)
so the window's start can move forward.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

ORDER = 8  # Butterworth order of each band-pass (2 ORDER poles, ORDER sections)


def bandpass_sections(centre: float, half_width: float, dt: float) -> np.ndarray:
    """(ORDER, 6) second-order sections of the band-pass centre +- half_width (rad/s), at
    sampling step dt (s). The band must lie below the Nyquist frequency pi / dt."""
    return bandpass_sections_batch(np.array([centre]), np.array([half_width]), dt)[0]


def bandpass_sections_batch(centres: np.ndarray, half_widths: np.ndarray,
                            dt: float) -> np.ndarray:
    """(n, ORDER, 6) sections of n band-passes centres +- half_widths (rad/s) at step dt (s).

    The digital Butterworth band-pass of scipy.signal.butter(ORDER, band, "bandpass",
    output="sos") in closed form, for many bands at once: the analogue prototype's poles,
    prewarped, moved to the band and through the bilinear transform; each section holds one
    conjugate pole pair and the zeros +1 and -1, the gain sits in the first, and the poles
    nearest the unit circle come last (as scipy orders them). Equal to scipy's design to
    round-off (tests/test_env_shell.py).
    """
    centres = np.asarray(centres, float).reshape(-1)
    half_widths = np.asarray(half_widths, float).reshape(-1)
    if centres.size == 1 == half_widths.size:
        one = _sections_one(float(centres[0]), float(half_widths[0]), dt)
        if one is not None:
            return one[None]
    lo, hi = centres - half_widths, centres + half_widths
    nyquist = math.pi / dt
    bad = ~((lo > 0) & (lo < hi) & (hi < nyquist))
    if bad.any():
        j = int(np.flatnonzero(bad)[0])
        raise ValueError(f"band {lo[j]:.4g}-{hi[j]:.4g} rad/s must lie within "
                         f"0-{nyquist:.4g} rad/s (the Nyquist frequency of a {dt:g} s step)")
    w_lo = 4.0 * np.tan(0.5 * np.pi * lo / nyquist)  # prewarped, scipy's fs = 2
    w_hi = 4.0 * np.tan(0.5 * np.pi * hi / nyquist)
    wo, bw = np.sqrt(w_lo * w_hi)[:, None], (w_hi - w_lo)[:, None]
    p_lp = _PROTO[None, :] * bw / 2
    root = np.sqrt(p_lp**2 - wo**2)
    p_bp = np.concatenate([p_lp + root, p_lp - root], axis=1)  # (n, 2 ORDER)
    gain = bw[:, 0] ** ORDER
    p_z = (4.0 + p_bp) / (4.0 - p_bp)
    gain = gain * np.real(4.0**ORDER / np.prod(4.0 - p_bp, axis=1))
    upper = np.where(p_z.imag > 0, p_z, np.nan + 0j)  # one pole of each conjugate pair
    order = np.argsort(np.where(np.isnan(upper.real), np.inf, np.abs(upper)), axis=1)
    upper = np.take_along_axis(upper, order[:, :ORDER], axis=1)
    sos = np.zeros((centres.size, ORDER, 6))
    sos[:, :, 0], sos[:, :, 2] = 1.0, -1.0
    sos[:, :, 3] = 1.0
    sos[:, :, 4] = -2.0 * upper.real
    sos[:, :, 5] = np.abs(upper) ** 2
    sos[:, 0, :3] *= gain[:, None]
    return sos


_PROTO = -np.exp(1j * np.pi * np.arange(-ORDER + 1, ORDER, 2) / (2 * ORDER))  # unit poles
_PROTO_PARTS = [(float(p.real), float(p.imag)) for p in _PROTO]


def _divide(ar: float, ai: float, br: float, bi: float) -> tuple[float, float]:
    """(ar + i ai) / (br + i bi) by numpy's complex128 division (Smith's method with a
    reciprocal), for a divisor that is not zero."""
    if abs(br) >= abs(bi):
        rat = bi / br
        scl = 1.0 / (br + bi * rat)
        return (ar + ai * rat) * scl, (ai - ar * rat) * scl
    rat = br / bi
    scl = 1.0 / (bi + br * rat)
    return (ar * rat + ai) * scl, (ai * rat - ar) * scl


def _sections_one(centre: float, half_width: float, dt: float) -> np.ndarray | None:
    """`bandpass_sections_batch` of one band as (ORDER, 6), in Python floats with numpy's
    complex arithmetic spelt out (the same values, tests/test_reset_fast.py), a few numpy
    calls instead of some thirty; None for a band that the batch path must judge."""
    lo, hi = centre - half_width, centre + half_width
    nyquist = math.pi / dt
    if not (0 < lo < hi < nyquist):
        return None
    w_lo, w_hi = (4.0 * t for t in np.tan([0.5 * np.pi * lo / nyquist,
                                           0.5 * np.pi * hi / nyquist]).tolist())
    wo, bw = math.sqrt(w_lo * w_hi), w_hi - w_lo
    wo2 = wo * wo  # wo**2 of the batch path: numpy squares a float exactly
    p_lp = [_divide(pr * bw - pi * 0.0, pr * 0.0 + pi * bw, 2.0, 0.0)  # proto bw / 2
            for pr, pi in _PROTO_PARTS]
    # numpy squares complex arrays with fused multiply-adds: leave the square to it
    roots = np.sqrt(np.square(np.array([complex(r, i) for r, i in p_lp])) - wo2).tolist()
    poles = [(r + q.real, i + q.imag) for (r, i), q in zip(p_lp, roots, strict=True)] + \
        [(r - q.real, i - q.imag) for (r, i), q in zip(p_lp, roots, strict=True)]
    gain = float(np.power(bw, float(ORDER)))
    pr_, pi_ = 1.0, 0.0  # the product of 4 - p over the poles, numpy's sequential reduce
    upper = []
    for r, i in poles:
        dr, di = 4.0 - r, 0.0 - i
        pr_, pi_ = pr_ * dr - pi_ * di, pr_ * di + pi_ * dr
        zr, zi = _divide(4.0 + r, 0.0 + i, dr, di)
        if zi > 0:
            upper.append(complex(zr, zi))
    gain = gain * _divide(4.0 ** ORDER, 0.0, pr_, pi_)[0]
    if len(upper) != ORDER:
        return None
    mags = np.abs(np.array(upper)).tolist()  # numpy's complex absolute, not libm's hypot
    sos = np.zeros((ORDER, 6))
    sos[:, 0], sos[:, 2], sos[:, 3] = 1.0, -1.0, 1.0
    for k, (mag, z) in enumerate(sorted(zip(mags, upper, strict=True), key=lambda u: u[0])):
        sos[k, 4], sos[k, 5] = -2.0 * z.real, mag * mag
    sos[0, :3] *= gain
    return sos


@njit(cache=True)
def track_one(e, v, sections, state, squares, sums, counts, sum_sq, max_abs):
    """Add sample v to member e (the arrays as in `track`)."""
    n_band, n_sec = sections.shape[1], sections.shape[2]
    k = counts[e]
    sum_sq[e] += v * v
    max_abs[e] = max(max_abs[e], abs(v))
    for b in range(n_band):
        y = v
        for s in range(n_sec):
            c = sections[e, b, s]
            z = state[e, b, s]
            out = c[0] * y + z[0]
            z[0] = c[1] * y - c[4] * out + z[1]
            z[1] = c[2] * y - c[5] * out
            y = out
        squares[e, b, k] = y * y
        sums[e, b] += squares[e, b, k]  # as stored, so that removing it is exact
        if (k + 1) // 2 > k // 2:  # the window [k' // 2, k') gained a start sample
            sums[e, b] -= squares[e, b, k // 2]
    counts[e] = k + 1


@njit(cache=True)
def track(x, sections, state, squares, sums, counts, sum_sq, max_abs):
    """Add sample x[e] to every member e.

    sections (n, B, ORDER, 6): each member's B band-passes; state (n, B, ORDER, 2) their
    filter memories; squares (n, B, capacity) the squared outputs so far; sums (n, B) the
    sum of squares over the second half; counts (n,) samples so far; sum_sq (n,) and
    max_abs (n,) of x itself. The caller grows `squares` before counts reach its capacity.
    """
    for e in range(sections.shape[0]):
        track_one(e, x[e], sections, state, squares, sums, counts, sum_sq, max_abs)


def band_amplitudes(sums: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """sqrt(2) x RMS over the second half of the samples, (n, B); 0 before any sample."""
    width = counts - counts // 2
    with np.errstate(invalid="ignore", divide="ignore"):
        rms = np.sqrt(np.maximum(sums, 0.0) / width[:, None])
    return np.where(width[:, None] > 0, math.sqrt(2.0) * rms, 0.0)

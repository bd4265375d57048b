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
    from scipy.signal import butter

    lo, hi = centre - half_width, centre + half_width
    nyquist = math.pi / dt
    if not (0 < lo < hi < nyquist):
        raise ValueError(f"band {lo:.4g}-{hi:.4g} rad/s must lie within 0-{nyquist:.4g} rad/s "
                         f"(the Nyquist frequency of a {dt:g} s step)")
    return butter(ORDER, [lo / nyquist, hi / nyquist], btype="bandpass", output="sos")


@njit(cache=True)
def track(x, sections, state, squares, sums, counts, sum_sq, max_abs):
    """Add sample x[e] to every member e.

    sections (n, B, ORDER, 6): each member's B band-passes; state (n, B, ORDER, 2) their
    filter memories; squares (n, B, capacity) the squared outputs so far; sums (n, B) the
    sum of squares over the second half; counts (n,) samples so far; sum_sq (n,) and
    max_abs (n,) of x itself. The caller grows `squares` before counts reach its capacity.
    """
    n, n_band, n_sec = sections.shape[0], sections.shape[1], sections.shape[2]
    for e in range(n):
        k = counts[e]
        v = x[e]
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


def band_amplitudes(sums: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """sqrt(2) x RMS over the second half of the samples, (n, B); 0 before any sample."""
    width = counts - counts // 2
    with np.errstate(invalid="ignore", divide="ignore"):
        rms = np.sqrt(np.maximum(sums, 0.0) / width[:, None])
    return np.where(width[:, None] > 0, math.sqrt(2.0) * rms, 0.0)

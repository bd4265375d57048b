"""Harmonic extraction from steady windows (physics.md section 8) and free-decay analysis.

The analysis window spans an integer number of periods of the sub-harmonic (2 pi/(omega/2)),
so the projections onto cos/sin at omega/2, omega, 2 omega and 3 omega are orthogonal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.errors import TetherEnvError

ORDERS = {"subharmonic": 0.5, "harmonic": 1.0, "second_harmonic": 2.0, "third_harmonic": 3.0}


@dataclass(frozen=True)
class Harmonics:
    """Mean and amplitudes (units of the signal) and phases (rad) of one channel."""

    mean: float
    amplitude: dict  # order name -> amplitude
    phase: dict  # order name -> phase of a cos(k omega t - phase)


def steady_window(t: np.ndarray, omega: float, fraction: float = 0.5) -> tuple[int, int]:
    """Index range [i0, i1) of the last `fraction` of the record, trimmed to an integer
    number of sub-harmonic periods 4 pi / omega (t uniform, s; omega rad/s)."""
    dt = t[1] - t[0]
    period = 4 * np.pi / omega
    span = t[-1] - t[0] + dt
    n_periods = int(np.floor(fraction * span / period))
    if n_periods < 1:
        raise TetherEnvError(f"record of {span:.1f} s is too short for one sub-harmonic "
                             f"period {period:.2f} s in its steady window")
    n = int(round(n_periods * period / dt))
    return len(t) - n, len(t)


def harmonics(t: np.ndarray, x: np.ndarray, omega: float) -> Harmonics:
    """Least-squares mean and cos/sin amplitudes at omega/2, omega, 2 omega, 3 omega."""
    cols = [np.ones_like(t)]
    for k in ORDERS.values():
        cols += [np.cos(k * omega * t), np.sin(k * omega * t)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), x, rcond=None)
    amp, ph = {}, {}
    for i, name in enumerate(ORDERS):
        a, b = coef[1 + 2 * i], coef[2 + 2 * i]
        amp[name] = float(np.hypot(a, b))
        ph[name] = float(np.arctan2(b, a))
    return Harmonics(float(coef[0]), amp, ph)


@dataclass(frozen=True)
class Decay:
    """Free-decay result of one record."""

    frequency: float  # rad/s, damped frequency at the spectral peak
    damping_ratio: float  # fraction of critical, log decrement over the first cycles
    peak_frequency_from_periods: float  # rad/s, from the mean period of the first cycles
    cycles: int  # number of cycles in the decrement


def spectral_peak(t: np.ndarray, x: np.ndarray, pad: int = 16) -> float:
    """Frequency (rad/s) of the largest peak of |FFT| (zero-padded, parabolic refinement)."""
    dt = t[1] - t[0]
    n = len(x) * pad
    spec = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(len(x)), n))
    i = int(np.argmax(spec[1:-1])) + 1
    a, b, c = spec[i - 1], spec[i], spec[i + 1]
    shift = 0.5 * (a - c) / (a - 2 * b + c)
    return float(2 * np.pi * (i + shift) / (n * dt))


def decay_analysis(t: np.ndarray, x: np.ndarray, cycles: int = 5) -> Decay:
    """Damped frequency and log-decrement damping ratio of a free-decay record."""
    i = np.arange(1, len(x) - 1)
    peaks = i[(x[i] > x[i - 1]) & (x[i] >= x[i + 1]) & (x[i] > 0)]
    if len(peaks) < cycles + 1:
        raise TetherEnvError(f"decay record holds {len(peaks)} positive peaks; need "
                             f"{cycles + 1} for the decrement")
    # refine peak heights and times with a parabola through each peak's neighbours
    a, b, c = x[peaks - 1], x[peaks], x[peaks + 1]
    shift = 0.5 * (a - c) / (a - 2 * b + c)
    heights = b - 0.25 * (a - c) * shift
    times = t[peaks] + shift * (t[1] - t[0])
    delta = np.log(heights[0] / heights[cycles]) / cycles
    zeta = delta / np.sqrt(4 * np.pi**2 + delta**2)
    w_periods = 2 * np.pi / np.mean(np.diff(times[:cycles + 1]))
    return Decay(spectral_peak(t, x), float(zeta), float(w_periods), cycles)

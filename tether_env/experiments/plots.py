"""Report-quality PNG figures of single runs (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tether_env.errors import TetherEnvError
from tether_env.files import atomic_path


def pyplot():
    """matplotlib.pyplot on the Agg backend (files only, no display)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: str | Path, dpi: int = 130) -> Path:
    """Write `fig` as PNG atomically (a temporary file renamed onto `path`, so a run killed
    meanwhile leaves the previous file) and close it; an unwritable path is a
    TetherEnvError (exit 2)."""
    plt = pyplot()
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi, format="png")
    except ValueError as exc:
        raise TetherEnvError(f"cannot write the plot {path}: {exc}") from None
    finally:
        plt.close(fig)
    return Path(path)


def amplitude_spectrum(t: np.ndarray, x: np.ndarray):
    """One-sided amplitude spectrum (units of x) against circular frequency (rad/s)."""
    dt = t[1] - t[0]
    x = x - x.mean()
    spec = 2 * np.abs(np.fft.rfft(x)) / len(x)
    return 2 * np.pi * np.fft.rfftfreq(len(x), dt), spec


def plot_regular(result, path: str | Path, floater: str = "") -> Path:
    """Pitch time series and the spectrum of its steady window, omega and omega/2 marked."""
    plt = pyplot()
    w = result.case.omega
    t, pitch = result.time, np.degrees(result.series[:, 0])
    i0 = np.searchsorted(t, result.window[0])
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), constrained_layout=True)
    ax1.plot(t, pitch, lw=0.6, color="tab:blue")
    ax1.axvspan(result.window[0], result.window[1], color="0.9", zorder=0,
                label="analysis window")
    ax1.set(xlabel="time t (s)", ylabel="pitch θ2 (deg)",
            title=f"{floater} regular wave ω = {w:g} rad/s, a = {result.case.amplitude * 100:.3g}"
                  f" cm ({result.case.name or 'run'})")
    ax1.legend(loc="upper left")
    om, amp = amplitude_spectrum(t[i0:], pitch[i0:])
    ax2.plot(om, amp, color="tab:blue", lw=1)
    for freq, label, colour in ((w / 2, "ω/2", "tab:red"), (w, "ω", "tab:green")):
        ax2.axvline(freq, color=colour, ls="--", lw=1, label=f"{label} = {freq:.2f} rad/s")
    ax2.set(xlim=(0, 2.5 * w), xlabel="circular frequency (rad/s)",
            ylabel="pitch amplitude (deg)", title="amplitude spectrum of the analysis window")
    ax2.legend()
    return save_figure(fig, path)


def plot_decay(result, path: str | Path, floater: str = "") -> Path:
    """Pitch free decay and its spectrum."""
    plt = pyplot()
    t, pitch = result.time, np.degrees(result.series[:, 0])
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), constrained_layout=True)
    ax1.plot(t, pitch, lw=0.8)
    ax1.set(xlabel="time t (s)", ylabel="pitch θ2 (deg)",
            title=f"{floater} free decay: ω = {result.decay.frequency:.3f} rad/s, "
                  f"ζ = {result.decay.damping_ratio * 100:.2f} %")
    om, amp = amplitude_spectrum(t, pitch)
    ax2.plot(om, amp)
    ax2.axvline(result.decay.frequency, color="tab:red", ls="--", lw=1,
                label=f"peak {result.decay.frequency:.3f} rad/s")
    ax2.set(xlim=(0, 4 * result.decay.frequency), xlabel="circular frequency (rad/s)",
            ylabel="pitch amplitude (deg)")
    ax2.legend()
    return save_figure(fig, path)

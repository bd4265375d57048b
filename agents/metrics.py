"""Per-episode benchmark metrics from a recorded pitch series and the actions taken.

- `rms_pitch` (rad): RMS pitch over the episode.
- `rms_pitch_late` (rad): RMS pitch over its last half (after transients and ramp).
- `subharmonic_pitch` (rad): RMS of the last-half pitch whose frequency lies within
  +-`band` w1 of the pitch natural frequency w1 (FFT band-pass): the waves are at
  1.85-2.15 w1, so this is the sub-harmonic (Mathieu) response, plus whatever linear
  response the wave spectrum's tail drives at w1.
- `damper_effort` (fraction of c_max): mean commanded damper coefficient over c_max.
- `mean_square_action`: mean |a|^2 of the normalised action (what the reward charges).
"""

from __future__ import annotations

import numpy as np

UNITS = {"return": "reward per episode", "rms_pitch": "rad", "rms_pitch_late": "rad",
         "subharmonic_pitch": "rad", "damper_effort": "fraction of c_max",
         "mean_square_action": "normalised action squared", "max_tension": "N",
         "min_tension": "N", "slack_time": "s", "steps": "control steps",
         "time": "s", "pitch": "rad", "damper_command": "N m s/rad",
         "damper": "N m s/rad", "pitch_frequency": "rad/s", "wall_time": "s"}
METRICS = ("return", "rms_pitch", "rms_pitch_late", "subharmonic_pitch", "damper_effort",
           "mean_square_action", "max_tension", "slack_time")


def band_rms(x: np.ndarray, dt: float, centre: float, half_width: float) -> float:
    """RMS of the part of x (mean removed) within centre +- half_width (rad/s)."""
    x = np.asarray(x, float) - np.mean(x)
    if len(x) < 4:
        return 0.0
    spec = np.fft.rfft(x)
    omega = 2 * np.pi * np.fft.rfftfreq(len(x), dt)
    keep = np.abs(omega - centre) <= half_width
    return float(np.sqrt(np.mean(np.fft.irfft(spec * keep, len(x)) ** 2)))


def episode_metrics(pitch: np.ndarray, actions: np.ndarray, dt: float, w1: float,
                    band: float, damper_dims: list[int]) -> dict:
    """Metrics of one episode: pitch (steps,) rad, actions (steps, k) in [-1, 1]."""
    pitch = np.asarray(pitch, float)
    actions = np.clip(np.asarray(actions, float), -1, 1)
    late = pitch[len(pitch) // 2:]
    effort = float(np.mean((actions[:, damper_dims] + 1) / 2)) if damper_dims else 0.0
    return {"rms_pitch": float(np.sqrt(np.mean(pitch**2))),
            "rms_pitch_late": float(np.sqrt(np.mean(late**2))),
            "subharmonic_pitch": band_rms(late, dt, w1, band * w1),
            "damper_effort": effort,
            "mean_square_action": float(np.mean(np.sum(actions**2, axis=1)))}


def summarise(episodes: list[dict]) -> dict:
    """Mean and std over episodes of every metric, the terminated count and extremes."""
    out = {}
    for key in METRICS:
        values = np.array([e[key] for e in episodes], float)
        out[key] = {"mean": float(np.mean(values)), "std": float(np.std(values))}
    out["max_tension"]["max"] = float(max(e["max_tension"] for e in episodes))
    out["terminated"] = int(sum(bool(e["terminated"]) for e in episodes))
    out["episodes"] = len(episodes)
    return out

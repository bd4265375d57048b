"""Per-episode benchmark rows: the environment's `episode_metrics` plus how the policy used
its actuators.

The physics of an episode (sub-harmonic and harmonic pitch amplitudes, RMS and peak pitch,
tension extremes, slack time, actuator energy, termination) comes from the env
(`tether_env.envs.metrics`); this module only adds what the actions say:

- `damper_effort` (fraction of c_max): mean commanded damper coefficient over c_max;
- `mean_square_action`: mean |a|^2 of the normalised action (what the reward charges).
"""

from __future__ import annotations

import numpy as np

from tether_env.envs.metrics import UNITS as ENV_UNITS

UNITS = {**ENV_UNITS, "return": "reward per episode", "damper_effort": "fraction of c_max",
         "mean_square_action": "normalised action squared", "steps": "control steps",
         "time": "s", "pitch": "rad", "damper_command": "N m s/rad", "damper": "N m s/rad",
         "pitch_frequency": "rad/s", "wall_time": "s", "pretension": "N"}
METRICS = ("return", "rms_pitch", "subharmonic_pitch", "harmonic_pitch", "actuator_energy",
           "damper_effort", "mean_square_action", "max_tension", "slack_time")
ENV_KEYS = ("rms_pitch", "max_abs_pitch", "subharmonic_pitch", "harmonic_pitch",
            "actuator_energy", "damper_energy", "ram_work", "max_tension", "min_tension",
            "slack_time", "clipped_actions", "termination")


def action_metrics(actions: np.ndarray, damper_dims: list[int]) -> dict:
    """How an episode's actions (steps, k) in [-1, 1] used the actuators."""
    actions = np.clip(np.asarray(actions, float), -1, 1)
    effort = float(np.mean((actions[:, damper_dims] + 1) / 2)) if damper_dims else 0.0
    return {"damper_effort": effort,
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

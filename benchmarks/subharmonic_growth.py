"""How long the passive floater's sub-harmonic pitch takes to develop in the default seas.

Runs `--episodes` passive episodes of the default environment (default seas, pretensions
and initial pitch) for `--duration` s per floater and reports: the fraction of episodes
whose episode_metrics.subharmonic_pitch reaches 0.02 rad, and for those, the time at which
the sub-harmonic amplitude (sqrt 2 x RMS of the pitch within +-25 % of w1 over a sliding
20 s window) first reaches 90 % of its value at the end. Usage:

    python benchmarks/subharmonic_growth.py [--episodes 64] [--duration 300] [--json]
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from tether_env.envs.floater_env import TetheredFloaterVectorEnv

WINDOW = 20.0  # s


def window_amplitude(pitch: np.ndarray, dt: float, w1: float) -> np.ndarray:
    """Sub-harmonic amplitude over sliding windows ending at each 1 s mark, (n, n_windows)."""
    n_win = int(WINDOW / dt)
    stride = int(1.0 / dt)
    ends = np.arange(n_win, pitch.shape[1] + 1, stride)
    out = np.zeros((pitch.shape[0], len(ends)))
    omega = 2 * np.pi * np.fft.rfftfreq(n_win, dt)
    keep = np.abs(omega - w1) <= 0.25 * w1
    for j, e in enumerate(ends):
        x = pitch[:, e - n_win:e]
        x = x - x.mean(axis=1, keepdims=True)
        spec = np.fft.rfft(x, axis=1) * keep
        out[:, j] = np.sqrt(2 * np.mean(np.fft.irfft(spec, n_win, axis=1) ** 2, axis=1))
    return ends * dt, out


def measure(floater: str, episodes: int, duration: float) -> dict:
    env = TetheredFloaterVectorEnv(episodes, floater=floater, control="damper",
                                   episode_duration=duration)
    env.reset(seed=list(range(10_000, 10_000 + episodes)))
    dt = env.settings.control_dt
    steps = env.settings.max_steps
    pitch = np.zeros((episodes, steps))
    action = -np.ones((episodes, 1))
    for k in range(steps):
        obs, _, term, trunc, info = env.step(action)
        pitch[:, k] = env._batch.sim.y[:, 2]
    final = info["episode_metrics"]["subharmonic_pitch"]
    t, amp = window_amplitude(pitch, dt, env.pitch_frequency)
    grown = final >= 0.02
    times = [float(t[np.argmax(a >= 0.9 * a[-1])]) for a in amp[grown]]
    return {"floater": floater, "episodes": episodes, "duration": duration,
            "in_tongue_fraction": float(np.mean(grown)),
            "time_to_90_percent": {"median": float(np.median(times)) if times else None,
                                   "p90": float(np.percentile(times, 90)) if times else None,
                                   "max": float(np.max(times)) if times else None}}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=64)
    p.add_argument("--duration", type=float, default=300.0)
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    rows = [measure(f, args.episodes, args.duration) for f in ("spm", "tlspar")]
    if args.json:
        print(json.dumps({"results": rows, "units": {"duration": "s",
                                                    "time_to_90_percent": "s"}}))
    else:
        for r in rows:
            q = r["time_to_90_percent"]
            print(f"{r['floater']:7s} in tongue {100 * r['in_tongue_fraction']:5.1f} %  "
                  f"time to 90 %: median {q['median']} s, p90 {q['p90']} s, max {q['max']} s")


if __name__ == "__main__":
    main()

"""Where an environment step and reset go: timers around each phase of the native vector env.

    python benchmarks/env_profile.py [num_envs]      # default 1024; a few seconds to a minute

Prints, per env-step, the time of each phase of `FloaterBatch.step` and the observation
(the same calls the env makes, timed one by one), and per member the reset of every member
with its parts (sea draws, syntheses, installations; mode states and parameter rows;
excitation coefficients), each for all members at once as `FloaterBatch.reset_many` does.
The numbers move with the machine's load: quote them with `uptime`.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from tether_env.envs import shell
from tether_env.envs.core import RATE_DT, check_actions
from tether_env.envs.floater_env import TetheredFloaterVectorEnv
from tether_env.waves.excitation import excitation_coefficients_many

STEPS = 200


def main(n: int) -> None:
    env = TetheredFloaterVectorEnv(n, max_episode_steps=1200)
    b, s, tr = env._batch, env._batch.settings, env._batch.tracker
    spent: dict[str, float] = {}

    def lap(key: str, t0: float) -> float:
        now = time.perf_counter()
        spent[key] = spent.get(key, 0.0) + now - t0
        return now

    t0 = time.perf_counter()
    rngs = [np.random.default_rng(i) for i in range(n)]
    t0 = lap("reset: the members' generators (the env's, per member)", t0)
    seas, comps, inst, pitch = b._draw(rngs, [b.options(None)] * n)
    t0 = lap("reset: sea draws, syntheses, installations (batched)", t0)
    b.model.mode_states(pitch, inst), b.model.params_many(inst)
    t0 = lap("reset: mode states, parameter rows (batched)", t0)
    excitation_coefficients_many(comps[0], comps[1], seas[0].depth, b.db)
    t0 = lap("reset: excitation coefficients (batched)", t0)
    everyone = np.arange(n)
    b._fill_forces(everyone, np.zeros(n, np.int64))
    b._fill_elevations(everyone)
    lap("reset: first table blocks (tables.fill)", t0)
    t0 = time.perf_counter()
    env.reset(seed=0)
    print(f"reset of all {n} members: {(time.perf_counter() - t0) / n * 1e3:.3f} ms/member")
    a = np.random.default_rng(0).uniform(-1, 1, (n, 1))
    for _ in range(3):
        env.step(a)
    for _ in range(STEPS):
        t0 = time.perf_counter()
        x = check_actions(a, env._shape)
        shell.apply_actions(x, b._kinds, b._command_scale, b.sim.cmd, b._effort, b._clipped)
        t0 = lap("actions", t0)
        b._refill()
        t0 = lap("wave tables (blocks synthesised as the episode runs)", t0)
        ch = b.sim.advance_observed(b.substeps, b._channels)
        t0 = lap("kernel: one control step and the observation's stage", t0)
        out = np.empty(n), np.empty((3, n)), np.empty(n, bool), np.empty(n, bool)
        shell.finish_step(b.sim.y, b.sim.events, b._effort, b._clipped, b.steps, b.horizon,
                          b.termination, s.max_pitch, s.pitch_scale, s.action_cost,
                          b.worst_step, b.breaking_load, b._fail_step, b.reward_kind,
                          b.energy_unit, tr.energy_seen, *out, tr.sections, tr.state,
                          tr.squares, tr.sums, tr.counts, tr.sum_sq, tr.max_abs, tr.clipped,
                          tr.returns)
        t0 = lap("ends, rewards, episode metrics", t0)
        shell.raw_channels(b.sim.y, ch, b._eta, b.steps, b._k0, b.horizon + 1, RATE_DT,
                           b._raw)
        b.sensors.measure(b._raw, b.pretension, None)
        lap("observation", t0)
    total = sum(v for k, v in spent.items() if not k.startswith("reset"))
    for key, value in spent.items():
        if key.startswith("reset"):
            print(f"{key:55s} {value / n * 1e3:8.3f} ms/member")
        else:
            print(f"{key:55s} {value / STEPS / n * 1e9:8.1f} ns/env-step "
                  f"{100 * value / total:5.1f} %")
    print(f"{'step total':55s} {total / STEPS / n * 1e9:8.1f} ns/env-step")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1024)

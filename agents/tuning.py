"""Tuning the baselines' gains: a documented, reproducible grid search per baseline and id.

For each tunable baseline (`SPACES`) on each env id that has it, every point of a grid
(log-spaced over at least a decade per gain; `AntiPumping.lead` is a phase, linear) is run
on the floater's fixed TUNING cells (`CELLS`: regular waves inside the principal tongue,
w/w1 1.8-2.1 and a/a_c about 1.2-3 by the project's Floquet map, some with installation
pretension errors), one episode per cell with seed TUNING_SEED + cell index (evaluation
suites use seeds 0-99). The passive floater on the same cells and seeds is the reference.
A point's objective is the mean over the cells of `agents.score.score` (sub-harmonic left
relative to passive plus the fixed energy weight), subject to the line surviving: points
are ranked first by how many of their episodes end before the time limit (the tether
breaking or the floater capsizing ends an episode early, which would otherwise read as a
small sub-harmonic), then by the mean score; the kept gains are the first point of that
order (ties: grid order). All points of a search run as one batch of
the vector env (`agents.benchmark.run_episodes`; the baseline's gains are arrays, one value
per member), so a search is deterministic: the same grid, cells and seeds give the same result.

Episodes last DURATION s from INITIAL_PITCH rad of pitch, long enough for the passive
sub-harmonic to grow in every cell (`check` below reports the passive in_tongue per cell).
A both-actuator id runs the same floater, so a damper (tensioner) baseline on it, the
other actuator passive, is the damper (tensioner) id's episode: its gains are searched once,
on the single-actuator id (`source`), and shipped for both ids; the combined baselines use
their parts' gains. A full tune (10 searches) takes about 8 min on 2 shared cores.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import numpy as np

from agents import score as S
from agents.baselines import Passive, env_name, plant
from agents.policies import DAMPER, registry
from tether_env.envs.metrics import BAND
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import EnvSettings
from tether_env.errors import ConfigError

DURATION = 90.0  # s per tuning episode
INITIAL_PITCH = 0.01  # rad, std of the initial pitch perturbation
TUNING_SEED = 1000  # seed of cell k: TUNING_SEED + k (evaluation suites use 0-99)

# baseline -> {parameter: (low, high, points, scale)}; units as the baseline class states
SPACES = {
    "skyhook": {"deadband": (0.001, 1.0, 10, "log"), "level": (0.1, 1.0, 5, "log")},
    "pitch_scheduled": {"threshold": (0.01, 1.0, 8, "log"),
                        "deadband": (0.005, 0.5, 7, "log")},
    "detuning": {"tau": (2.0, 60.0, 8, "log"), "slew": (0.02, 2.0, 7, "log")},
    "tension_regulation": {"gain": (0.05, 5.0, 8, "log"), "slew": (0.2, 20.0, 7, "log")},
    "anti_pumping": {"gain": (10.0, 1000.0, 5, "log"), "slew": (2.0, 20.0, 3, "log"),
                     "lead": (-2.0, 0.0, 4, "linear")},
}  # a slew above the ram's own rate limit (s_rate / s_max = 10 /s on both floaters) is
# no limit: the ram's binds

# floater -> tuning cells (omega / w1, amplitude m, pretension / nominal T0); a/a_c from
# the Floquet map at the installation's pretension (nominal SPM a_c: 2.6 cm at 1.95, 2.3 cm
# at 2.0, 3.1 cm at 2.05; TLSPAR: 7.0 cm at 1.8, 4.2 at 1.9, 2.4 at 2.0, 5.3 at 2.1)
CELLS = {
    "spm": ((1.95, 0.040, 1.0), (2.0, 0.0344, 1.0), (2.0, 0.045, 1.0), (2.05, 0.042, 1.0),
            (1.9, 0.045, 0.8), (1.85, 0.040, 0.8), (1.8, 0.050, 0.7), (2.0, 0.040, 0.9)),
    "tlspar": ((1.95, 0.09, 1.0), (2.05, 0.07, 1.0), (1.95, 0.07, 1.0), (2.0, 0.05, 1.0),
               (2.0, 0.08, 1.0), (2.1, 0.09, 1.0), (1.85, 0.05, 0.7), (2.1, 0.09, 1.3),
               (2.0, 0.09, 1.15)),
}  # TLSPAR a_c at 1.3 T0: 4.7 cm at 2.1, 6.3 at 2.05. Below w/w1 1.9 the passive TLSPAR
# does not grow within DURATION even at 2.6 a_c of the linear map (1.8-1.9, 10-12 cm): left out


def grid(space: dict) -> list[dict]:
    """Every point {parameter: value} of a search space, in a fixed order."""
    axes = []
    for name, (low, high, points, scale) in space.items():
        if scale == "log":
            values = np.geomspace(low, high, points)
        elif scale == "linear":
            values = np.linspace(low, high, points)
        else:
            raise ValueError(f"{name}: scale must be log or linear, got {scale!r}")
        axes.append([(name, float(f"{v:.6g}")) for v in values])
    return [dict(point) for point in itertools.product(*axes)]


def cell_options(cells) -> list[dict]:
    """The reset options of each cell (omega ratio, amplitude m, pretension fraction)."""
    return [{"sea": {"kind": "regular", "omega_ratio": r, "amplitude": a},
             "pretension_fraction": f, "initial_pitch": INITIAL_PITCH} for r, a, f in cells]


def settings_for(env_id: str, duration: float = DURATION) -> EnvSettings:
    floater, control = ENVS[env_name(env_id)]
    return EnvSettings(floater=floater, control=control, episode_duration=duration)


def run_cells(env_id: str, policy, cells, copies: int = 1, seeds: list[int] | None = None,
              duration: float = DURATION) -> list[list[dict]]:
    """The episode rows (agents.benchmark.run_episodes) of every cell, for each of `copies`
    consecutive groups of len(cells) members (a policy whose gains are arrays gives each
    group its own values)."""
    from agents.benchmark import run_episodes

    seeds = list(range(TUNING_SEED, TUNING_SEED + len(cells))) if seeds is None else seeds
    if len(seeds) != len(cells):
        raise ValueError(f"{len(seeds)} seeds for {len(cells)} cells")
    rows, _ = run_episodes(policy, settings_for(env_id, duration), seeds * copies, BAND,
                           options=cell_options(cells) * copies)
    return [rows[j * len(cells):(j + 1) * len(cells)] for j in range(copies)]


def cell_scores(env_id: str, rows: list[dict], passive: list[dict],
                duration: float = DURATION) -> list[dict]:
    """Per cell: passive and policy sub-harmonic (rad), reduction, energy (J), score."""
    p = plant(ENVS[env_name(env_id)][0])
    ref = S.energy_reference(p.c_max, p.w1, duration)
    out = []
    for row, base in zip(rows, passive, strict=True):
        sub, ps = row["subharmonic_pitch"], base["subharmonic_pitch"]
        out.append({"passive_subharmonic": ps, "subharmonic": sub,
                    "in_tongue": S.in_tongue(ps),
                    "reduction": S.subharmonic_reduction(sub, ps),
                    "energy": row["actuator_energy"],
                    "score": S.score(sub, ps, row["actuator_energy"], ref),
                    "termination": row["termination"]})
    return out


def search(env_id: str, baseline: str, space: dict | None = None, cells=None,
           progress: Callable[[str], None] | None = None) -> dict:
    """The grid search of `baseline` on `env_id` (module docstring): {"params", "score",
    "trials", "search", "cells", "seeds", "duration", "points"} (points: every grid point
    with its mean score, energy and reduction, for gain-sweep plots)."""
    env_id = env_name(env_id)
    floater = ENVS[env_id][0]
    space = SPACES[baseline] if space is None else space
    cells = CELLS[floater] if cells is None else tuple(cells)
    name = f"{env_id}/{baseline}"
    table = registry()
    if name not in table:
        raise ValueError(f"{name} is not a baseline (see tether-agents policies)")
    _, factory, _ = table[name]
    points = grid(space)
    if len(points) < 1:
        raise ValueError(f"{name}: empty search space")
    say = progress or (lambda m: None)
    say(f"tune: {name}: {len(points)} grid points x {len(cells)} cells")
    from agents.policies import _with_params

    stacked = _with_params(factory(env_id, {}), {
        k: np.repeat([point[k] for point in points], len(cells)) for k in space}, name)
    passive = run_cells(env_id, Passive(env_id=env_id), cells)[0]
    runs = run_cells(env_id, stacked, cells, copies=len(points))
    results = []
    for point, rows in zip(points, runs, strict=True):
        per_cell = cell_scores(env_id, rows, passive)
        reductions = [c["reduction"] for c in per_cell if c["reduction"] is not None]
        results.append({"params": point,
                        "score": float(np.mean([c["score"] for c in per_cell])),
                        "terminated": sum(c["termination"] != "time_limit" for c in per_cell),
                        "energy": float(np.mean([c["energy"] for c in per_cell])),
                        "reduction": float(np.mean(reductions)) if reductions else None})
    best = min(range(len(results)),
               key=lambda j: (results[j]["terminated"], results[j]["score"], j))
    say(f"tune: {name}: best {results[best]['params']} score {results[best]['score']:.4g}")
    return {"params": results[best]["params"], "score": results[best]["score"],
            "terminated": results[best]["terminated"], "trials": len(points),
            "search": {"kind": "grid", "space": {k: list(v) for k, v in space.items()},
                       "objective": "fewest episodes ending before the time limit, then "
                                    "the mean agents.score.score over the cells"},
            "cells": [list(c) for c in cells],
            "seeds": list(range(TUNING_SEED, TUNING_SEED + len(cells))),
            "duration": DURATION, "initial_pitch": INITIAL_PITCH,
            "passive_subharmonic": [r["subharmonic_pitch"] for r in passive],
            "points": results}


def tunable(names: list[str] | None = None) -> list[str]:
    """The "<env_id>/<baseline>" names to tune: every registered baseline with a search
    space, or those of `names` (ConfigError, a ValueError, for one without)."""
    every = [n for n in registry() if n.split("/", 1)[1] in SPACES]
    if not names:
        return every
    out = []
    for name in names:
        key = name.split(":", 1)[1] if name.startswith("tether_env:") else name
        if key in every:
            out.append(key)
        elif key in SPACES:
            out += [n for n in every if n.endswith("/" + key)]
        else:
            raise ConfigError(f"cannot tune {name!r}: tunable are {', '.join(SPACES)} or "
                             f"<env_id>/<baseline> among {', '.join(every)}")
    return list(dict.fromkeys(out))


def source(name: str) -> str:
    """The "<env_id>/<baseline>" whose search gives the gains of `name`: the single-actuator
    id of the same floater for a both-actuator id, else `name` itself."""
    env_id, baseline = name.split("/", 1)
    floater, control = ENVS[env_id]
    if control != "damper_tensioner":
        return name
    actuator = "damper" if baseline in DAMPER else "tensioner"
    return next(f"{e}/{baseline}" for e, (f, c) in ENVS.items()
                if f == floater and c == actuator)


def entry(result: dict, git_revision: str | None, tuned_on: str | None = None) -> dict:
    """The gains.json entry of a search result (without the per-point table)."""
    return {**{k: v for k, v in result.items() if k != "points"},
            "tuned_on": tuned_on, "git_revision": git_revision}


def differences(result: dict, shipped: dict | None, rel: float = 1e-9) -> list[str]:
    """How a fresh search result differs from its shipped entry ([] if it reproduces it:
    the same parameters, a score within `rel`)."""
    if shipped is None:
        return ["not in gains.json"]
    out = []
    if result["params"] != shipped.get("params"):
        out.append(f"params {shipped.get('params')} -> {result['params']}")
    old = shipped.get("score")
    if not isinstance(old, (int, float)) or not math.isclose(result["score"], old,
                                                             rel_tol=rel, abs_tol=1e-12):
        out.append(f"score {old} -> {result['score']}")
    for key in ("trials", "search", "cells", "seeds", "duration"):
        if result[key] != shipped.get(key):
            out.append(f"{key} changed")
    return out


def assess(name: str, cells, seeds: list[int], duration: float = DURATION,
           passive: list[dict] | None = None) -> dict:
    """Baseline `name` (its shipped gains) against passive on `cells` and `seeds`: per cell
    (`cell_scores`) and over the tongue cells the mean and worst reduction, mean energy
    (J) and mean score. `passive`: the passive rows of these cells, if already run."""
    from agents.policies import load_policy

    env_id = name.split("/", 1)[0]
    if passive is None:
        passive = run_cells(env_id, Passive(env_id=env_id), cells, seeds=seeds,
                            duration=duration)[0]
    rows = run_cells(env_id, load_policy(name), cells, seeds=seeds, duration=duration)[0]
    per_cell = cell_scores(env_id, rows, passive, duration)
    tongue = [c for c in per_cell if c["in_tongue"]]
    return {"name": name, "cells": per_cell, "tongue_cells": len(tongue),
            "mean_reduction": float(np.mean([c["reduction"] for c in tongue])) if tongue
            else None,
            "worst_reduction": min((c["reduction"] for c in tongue), default=None),
            "mean_energy": float(np.mean([c["energy"] for c in tongue])) if tongue else None,
            "mean_score": float(np.mean([c["score"] for c in tongue])) if tongue else None}

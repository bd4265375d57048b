"""Benchmark runner: every policy on the same seeded episodes, batched through the vector env.

Episode k of every policy starts from `reset(seed=first_seed + k)`, so all policies meet the
same sea states, pretensions and initial pitch.

Results are cells keyed by (policy, case, seed), each with a fingerprint of what it depends
on (env settings, metric band, policy identity: its parameters or the model's and
statistics' file hashes, git revision, version). The results file (`benchmark.json`) is
rewritten atomically after each policy, never before the first one finishes; a rerun into
the same folder reuses the finished cells whose fingerprint matches and recomputes the
others, saying so on stderr. A killed or failing run therefore keeps every earlier result
and every policy it finished (a failure is recorded before it propagates). Cells are
computed in one batch per policy; episodes are independent of the batch they run in. The
fingerprint holds the git revision, not uncommitted changes: benchmark a dirty tree into a
fresh folder. Metrics: the env's episode_metrics (see `agents.metrics`); the pitch and
damper series of the report are read from the (float32) observations, scaled back to rad
and N m s/rad (every channel's, noise-free, when the policy senses fewer:
`run_episodes`). A config whose env senses fewer channels is refused here: its baselines
need every channel (the suite benchmark runs such a model).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from agents.baselines import ConstantDamper, Passive, PitchScheduledDamper
from agents.config import AgentConfig, env_settings
from agents.metrics import ENV_KEYS, METRICS, UNITS, action_metrics, summarise
from tether_env.config.floater import load_floater
from tether_env.envs.floater_env import TetheredFloaterVectorEnv
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import CONTROLS, OBSERVATIONS, EnvSettings
from tether_env.errors import TetherEnvError
from tether_env.files import make_dir, read_json, write_json
from tether_env.jsonable import to_jsonable
from tether_env.provenance import provenance

RESULTS = "benchmark.json"
CASE = "default"  # the config's env settings: the one case until benchmark suites exist
PITCH = OBSERVATIONS.index("pitch")
DAMPER = OBSERVATIONS.index("damper")
SERIES = {key: OBSERVATIONS.index(key) for key in ("elevation", "stroke", "tension")}

Policy = Callable[[np.ndarray], np.ndarray]


def baseline_policies() -> list[tuple[str, Policy]]:
    return [("passive", Passive()), ("constant_1.0", ConstantDamper(1.0)),
            ("constant_0.5", ConstantDamper(0.5)), ("pitch_scheduled", PitchScheduledDamper())]


def default_policies(model_path: str | Path | None = None, env_id: str | None = None,
                     settings: EnvSettings | None = None) -> list[tuple[str, Policy]]:
    """The baselines, and PPO when a model is given (with its vecnormalize.pkl beside it):
    on a damper id (or none given) `baseline_policies`, on the others passive and every
    tuned baseline of that id (`agents.policies`) on `settings`."""
    policies = baseline_policies()
    if env_id is not None and ENVS[env_id][1] != "damper":
        from agents.policies import load_policy, registry

        names = ["passive"] + [n.split("/", 1)[1] for n in registry()
                               if n.startswith(env_id + "/") and not n.endswith("/passive")]
        policies = [(n, load_policy(f"{env_id}/{n}", settings)) for n in names]
    if model_path is not None:
        from agents.ppo_policy import PPOPolicy

        policies.append(("ppo", PPOPolicy.from_path(model_path)))
    return policies


def run_episodes(policy: Policy, settings: EnvSettings, seeds: list[int], band: float,
                 keep: int | None = None, options: list[dict | None] | None = None
                 ) -> tuple[list[dict], dict | None]:
    """All `seeds` episodes of `policy` at once, episode i reset with `options[i]` (the
    env's reset options; None: none); per-episode rows (the env's episode_metrics
    and the policy's actuator use) and, for episode index `keep` (-1: the episode with the
    most sub-harmonic pitch), its time series at the control rate (time s, pitch rad,
    damper command and state N m s/rad, elevation m, stroke m, tension N: the observations
    scaled back as `tether_env.envs.sensing` scales them, every channel's noise-free when
    the policy senses fewer, and its index). `band` is fixed
    by the env's metrics (+-25 % of w1); it is kept in the fingerprint of the cells."""
    venv = TetheredFloaterVectorEnv(len(seeds), settings=settings)
    cfg = load_floater(settings.floater)
    c_max = cfg.actuators.damper_max
    scale = {"elevation": float(np.sqrt(cfg.waterplane_area / np.pi)),
             "stroke": cfg.actuators.tensioner_stroke or 1.0}
    damper_dims = [k for k, name in enumerate(CONTROLS[settings.control]) if name == "damper"]
    if options is not None and len(options) != len(seeds):
        raise ValueError(f"{len(options)} option dicts for {len(seeds)} seeds")
    sensed_all = settings.senses_all  # else the series read every channel (measure_all)
    obs, _ = venv.reset(seed=list(seeds), options=None if options is None else list(options))
    if hasattr(policy, "reset"):
        policy.reset(len(seeds))
    described = [venv.describe(i) for i in range(len(seeds))]
    n, steps = len(seeds), settings.max_steps
    pitch = np.zeros((n, steps))
    damper = np.zeros((n, steps))
    channels = {key: np.zeros((n, steps)) for key in SERIES}
    actions = np.zeros((n, steps, venv.single_action_space.shape[0]))
    length = np.zeros(n, int)
    alive, final = np.ones(n, bool), [None] * n
    for k in range(steps):
        a = np.asarray(policy(obs), np.float32)
        if a.shape != (n, actions.shape[2]) or not np.all(np.isfinite(a)):
            raise ValueError(f"policy {policy!r} returned actions of shape {a.shape} "
                             f"(expected {(n, actions.shape[2])}, finite)")
        a = np.clip(a, -1, 1)
        obs, _, terminated, truncated, _ = venv.step(a)
        actions[alive, k] = a[alive]
        seen = obs if sensed_all else venv.measure_all()
        pitch[alive, k] = seen[alive, PITCH] * settings.pitch_scale
        damper[alive, k] = seen[alive, DAMPER] * c_max
        for key, values in channels.items():
            values[alive, k] = seen[alive, SERIES[key]]
        length[alive] += 1
        for i in np.flatnonzero(alive & (terminated | truncated)):
            final[i] = venv.member_metrics(i)
        alive &= ~(terminated | truncated)
        if not alive.any():
            break
    for i in np.flatnonzero(alive):  # safety: episodes cut by the step budget
        final[i] = venv.member_metrics(i)
    venv.close()
    episodes = []
    for i, seed in enumerate(seeds):
        m = length[i]
        metrics = {key: final[i][key] for key in ENV_KEYS}
        row = {"seed": int(seed), "return": float(final[i]["episode_return"]), "steps": int(m),
               "terminated": metrics["termination"] not in ("time_limit", "running"),
               **metrics, **action_metrics(actions[i, :m], damper_dims),
               "pretension": described[i]["pretension"], "sea_state": described[i]["sea"]}
        episodes.append(row)
    series = None
    if keep is not None:
        if keep < 0:
            keep = int(np.argmax([e["subharmonic_pitch"] for e in episodes]))
        m = length[keep]
        command = 0.5 * (actions[keep, :m, damper_dims[0]] + 1) * c_max if damper_dims else \
            np.zeros(m)
        series = {"seed": int(seeds[keep]), "index": keep,
                  "time": (np.arange(1, m + 1) * settings.control_dt).tolist(),
                  "pitch": pitch[keep, :m].tolist(), "damper_command": command.tolist(),
                  "damper": damper[keep, :m].tolist(),
                  "elevation": (channels["elevation"][keep, :m] * scale["elevation"]).tolist(),
                  "stroke": (channels["stroke"][keep, :m] * scale["stroke"]).tolist(),
                  "tension": ((channels["tension"][keep, :m] + 1.0)
                              * described[keep]["pretension"]).tolist()}
    return episodes, series


def run_benchmark(config: AgentConfig, out_dir: str | Path, model_path: str | Path | None = None,
                  policies: list[tuple[str, Policy]] | None = None,
                  progress: Callable[[str], None] | None = None) -> dict:
    """Evaluate `policies` (default: the baselines, plus PPO if `model_path`) on the
    config's benchmark episodes; writes and returns the results payload.

    Finished cells of an earlier run in `out_dir` (see the module docstring) are reused when
    their fingerprint matches, recomputed (and said so) when it does not; the file is only
    rewritten, atomically, once a policy has finished, and keeps the earlier cells not (yet)
    part of this run under `kept_cells`."""
    settings = env_settings(config)
    if not settings.senses_all:
        raise TetherEnvError(
            f"{config.source or 'config'}: its env senses {', '.join(settings.channels)} "
            f"only, and this benchmark runs the baselines on the config's channels; run the "
            f"suite benchmark instead (`tether-agents benchmark quick --policies MODEL`), "
            f"which runs a model on its channels and the baselines on every channel")
    out = make_dir(out_dir)
    say = progress or (lambda message: None)
    if policies is None:
        policies = default_policies(model_path, config.env_id.split(":", 1)[-1], settings)
    seeds = config.eval_seeds
    _set_torch_threads(config.torch_threads)
    probe = TetheredFloaterVectorEnv(1, settings=settings)
    dims = (probe.single_observation_space.shape[0], probe.single_action_space.shape[0])
    payload = {"config": config.to_dict(), **provenance(),
               "env_settings": dataclasses.asdict(settings), "seeds": seeds,
               "pitch_frequency": probe.pitch_frequency,
               "model": str(model_path) if model_path is not None else None,
               "units": UNITS, "results": [], "kept_cells": [], "failed": None}
    probe.close()
    for _, policy in policies:
        if hasattr(policy, "check_spaces"):
            policy.check_spaces(*dims)
    path = out / RESULTS
    stored = stored_cells(path, say)
    keep = config.benchmark.representative
    for name, policy in policies:
        fp = fingerprint(payload, config.benchmark.band, policy, CASE)
        old = reusable(stored.get((name, CASE)), fp, name, say)
        t0 = time.perf_counter()
        try:
            episodes, series, keep = _policy_cells(policy, settings, seeds, config, old, keep,
                                                   name, say)
        except BaseException as exc:
            payload["failed"] = {"policy": name, "error": f"{type(exc).__name__}: {exc}"}
            write_results(path, payload, stored)
            raise
        payload["representative"] = keep
        payload["results"].append({
            "policy": name, "case": CASE, "description": repr(policy), "fingerprint": fp,
            "wall_time": time.perf_counter() - t0 + (old or {}).get("wall_time", 0.0),
            "reused": sum(e["seed"] in (old or {}).get("cells", {}) for e in episodes),
            "summary": summarise(episodes), "episodes": episodes, "series": series})
        stored.pop((name, CASE), None)
        extra = {seed: e for seed, e in (old or {}).get("cells", {}).items() if seed not in seeds}
        if extra:  # finished cells of seeds this run does not use: kept for a later one
            stored[(name, f"{CASE}, other seeds")] = {**old, "case": CASE, "cells": extra}
        write_results(path, payload, stored)
    return payload


def _policy_cells(policy, settings, seeds, config, old, keep, name, say):
    """Episodes of one policy on `seeds` (reused cells from `old`, the others computed in
    one batch), its representative series, and the resolved representative index."""
    done = (old or {}).get("cells", {})
    missing = [s for s in seeds if s not in done]
    say(f"benchmark: {name} on {len(seeds)} episodes"
        + (f" ({len(seeds) - len(missing)} reused)" if done else ""))
    band = config.benchmark.band
    batch_keep = None
    if missing and (keep < 0 and len(missing) == len(seeds) or
                    keep >= 0 and seeds[keep] in missing):
        batch_keep = -1 if keep < 0 else missing.index(seeds[keep])
    new, series = run_episodes(policy, settings, missing, band, keep=batch_keep) \
        if missing else ([], None)
    computed = dict(zip(missing, new, strict=True))
    episodes = [computed[s] if s in computed else done[s] for s in seeds]
    if keep < 0:
        keep = int(np.argmax([e["subharmonic_pitch"] for e in episodes]))
    if series is not None:
        series["index"] = keep
    else:
        old_series = (old or {}).get("series")
        if isinstance(old_series, dict) and old_series.get("seed") == seeds[keep]:
            series = {**old_series, "index": keep}
        else:
            series = run_episodes(policy, settings, [seeds[keep]], band, keep=0)[1]
            series["index"] = keep
    return episodes, series, keep


def fingerprint(payload: dict, band: float, policy, case: str) -> dict:
    """What a cell's result depends on, besides its seed: the env settings, the metric band,
    the policy (parameters, or the model's and statistics' bytes), the code revision."""
    identity = policy.identity() if hasattr(policy, "identity") else repr(policy)
    return {"case": case, "env_settings": content_hash(payload["env_settings"]), "band": band,
            "policy": content_hash(identity), "git_revision": payload.get("git_revision"),
            "version": payload.get("version")}


def content_hash(value) -> str:
    text = json.dumps(to_jsonable(value), sort_keys=True, allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def stored_cells(path: Path, say: Callable[[str], None]) -> dict:
    """{(policy, case): {"fingerprint", "cells": {seed: episode}, "series", ...}} of the
    results file already at `path` ({} if none); entries it cannot use are reported."""
    if not path.exists():
        return {}
    payload = read_json(path, "benchmark results (JSON)")
    entries = payload.get("results", []) + payload.get("kept_cells", []) \
        if isinstance(payload, dict) and isinstance(payload.get("results", []), list) \
        and isinstance(payload.get("kept_cells", []), list) else None
    if entries is None:
        raise TetherEnvError(f"{path}: not a benchmark results file; move it away or "
                             f"benchmark into another --out")
    stored = {}
    for entry in entries:
        cells = _entry_cells(entry)
        if cells is None:
            say(f"benchmark: {path}: an entry without a usable policy, fingerprint or "
                f"episodes is recomputed")
            continue
        key = (entry["policy"], entry.get("case", CASE))
        merged = stored.get(key)
        if merged is not None and merged["fingerprint"] == entry["fingerprint"]:
            merged["cells"].update(cells)
        elif merged is None:
            stored[key] = {**entry, "cells": cells}
    return stored


def _entry_cells(entry) -> dict | None:
    """{seed: episode} of a stored entry (a policy's episodes, or one row of a suite's
    results), None if the entry is not usable."""
    if not (isinstance(entry, dict) and isinstance(entry.get("policy"), str)
            and isinstance(entry.get("fingerprint"), dict)):
        return None
    episodes = entry.get("episodes", [entry] if "seed" in entry else None)
    if not isinstance(episodes, list):
        return None
    cells = {}
    for e in episodes:
        if not (isinstance(e, dict) and isinstance(e.get("seed"), int)
                and all(k in e for k in (*METRICS, "terminated"))):
            return None
        cells[e["seed"]] = e
    return cells


def reusable(old: dict | None, fp: dict, name: str, say) -> dict | None:
    """`old` if its fingerprint is `fp`; else None, saying what changed."""
    if old is None or old["fingerprint"] == fp:
        return old
    changed = sorted(k for k in set(fp) | set(old["fingerprint"])
                     if fp.get(k) != old["fingerprint"].get(k))
    say(f"benchmark: {name}: {len(old['cells'])} finished cell(s) recomputed: "
        f"{', '.join(changed)} changed")
    return None


def write_results(path: Path, payload: dict, stored: dict) -> None:
    """The payload with the stored cells not (yet) in its results, atomically."""
    kept = [{**{k: v for k, v in entry.items() if k not in ("cells", "summary")},
             "episodes": list(entry["cells"].values())} for entry in stored.values()]
    write_json(path, {**payload, "kept_cells": kept})


def _set_torch_threads(n: int) -> None:
    try:
        import torch
    except ImportError:
        return
    torch.set_num_threads(n)


def table(payload: dict) -> list[dict]:
    """One row per policy: the headline numbers (means over the episodes)."""
    rows = []
    for r in payload["results"]:
        s = r["summary"]
        rows.append({"policy": r["policy"], "return": s["return"]["mean"],
                     "return_std": s["return"]["std"], "rms_pitch": s["rms_pitch"]["mean"],
                     "subharmonic_pitch": s["subharmonic_pitch"]["mean"],
                     "damper_effort": s["damper_effort"]["mean"],
                     "max_tension": s["max_tension"]["max"],
                     "slack_time": s["slack_time"]["mean"], "terminated": s["terminated"]})
    return rows

"""`tether-agents benchmark SUITE`: every policy on every case and seed of a suite.

Each policy runs on the cases of its floater; the passive baseline of its env id always runs
too and is the reference of its rows (same case, same seed). A trained policy senses the
channels it was trained on (its sidecar's training settings; not its noise, latency or
pitch_scale), the baselines every channel. A policy's (case, seed) episodes that share
constructor settings (floater, control, tether, duration, channels) form one batch: one
vector env, one reset option dict per episode (`agents.benchmark.run_episodes`).
Batches are the unit of work, distributed by `agents.distribute` (in-process, process pool
or Ray: the physics is deterministic per episode, so the rows are the same either way).

Rows (one per policy, case, seed) hold the env's episode metrics and, from the passive row:
`in_tongue`, `subharmonic_reduction`, `harmonic_change` (harmonic_pitch / passive's - 1),
`passive_subharmonic_pitch`, `energy_reference` and `score` (`agents.score`). DIR/
benchmark.json is rewritten atomically after every finished batch; a rerun reuses cells whose
fingerprint matches (`agents.benchmark.stored_cells`). Passive batches run first: they pick,
per floater, the series cell (the tongue cell and seed with the largest passive
sub-harmonic), whose time series of every policy go to DIR/series.json.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from agents import score as S
from agents.baselines import Combined, Detuning, prefetch_detuning_tables
from agents.benchmark import (
    RESULTS,
    content_hash,
    fingerprint,
    reusable,
    run_episodes,
    stored_cells,
    write_results,
)
from agents.policies import TrainedPolicy
from agents.suites import Suite
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import EnvSettings
from tether_env.errors import TetherEnvError
from tether_env.files import make_dir, read_json, write_json
from tether_env.provenance import provenance

SERIES = "series.json"
BAND = 0.25  # the env's sub-harmonic band, +-25 % of w1 (kept in the fingerprints)
SERIES_KEYS = ("time", "pitch", "elevation", "damper_command", "stroke", "tension")


@dataclass(frozen=True)
class PolicySpec:
    """A policy to benchmark: its row name, env id, registry name or path, parameters."""

    name: str
    env_id: str
    base: str
    params: tuple = ()  # ((param, value),) overrides of a swept baseline
    sweep: dict | None = None  # {"of", "param", "value"}
    observations: tuple | None = None  # a trained policy's sensed channels (None: all)

    def build(self, settings: EnvSettings):
        from agents.policies import load_policy

        return load_policy(self.base, settings, **dict(self.params))


def policy_specs(suite: Suite, names: list[str] | None, say) -> list[PolicySpec]:
    """The policies of a run: `names` (default every baseline), the passive baseline of
    each of their env ids, and the suite's sweeps (a sweep of an unknown parameter is
    skipped with a warning). Only env ids whose floater has cases in the suite. An unknown
    policy is a TetherEnvError naming it."""
    try:
        return _specs(suite, names, say)
    except TetherEnvError:
        raise
    except ValueError as exc:
        raise TetherEnvError(str(exc)) from None


def _specs(suite: Suite, names: list[str] | None, say) -> list[PolicySpec]:
    from agents.policies import load_policy, policy_list

    floaters = {c.floater for c in suite.cases}
    specs = []
    for name in names if names is not None else default_policies(policy_list()):
        env_id, observations = _identity(name)
        specs.append(PolicySpec(name=name, env_id=env_id, base=name,
                                observations=observations))
    for sweep in suite.sweeps:
        env_id, _ = _identity(sweep.policy)
        fields = {f.name for f in dataclasses.fields(load_policy(sweep.policy))}
        if sweep.param not in fields:
            say(f"benchmark: sweep of {sweep.policy}: no parameter {sweep.param!r} (has "
                f"{', '.join(sorted(fields))}); skipped")
            continue
        for value in sweep.values:
            specs.append(PolicySpec(
                name=f"{sweep.policy}[{sweep.param}={value:g}]", env_id=env_id,
                base=sweep.policy, params=((sweep.param, value),),
                sweep={"of": sweep.policy, "param": sweep.param, "value": value}))
    passive = [PolicySpec(name=f"{e}/passive", env_id=e, base=f"{e}/passive")
               for e in dict.fromkeys(s.env_id for s in specs)]
    out = list({s.name: s for s in passive + specs}.values())
    return [s for s in out if ENVS[s.env_id][0] in floaters]


def default_policies(listed: list[dict]) -> list[str]:
    """The baselines run when none are named: every baseline of `listed` (the registry's list; not
    the shipped trained policies, which run when named), except the single-actuator laws on
    the both-actuator ids, whose episodes are those of the same law on the single-actuator
    id (the other actuator passive, the same floater): there only the combinations and
    passive run by default."""
    from agents.policies import COMBINED

    def kept(p: dict) -> bool:
        law = p["name"].rsplit("/", 1)[1]
        return ENVS[p["env_id"]][1] != "damper_tensioner" or law in COMBINED or \
            law == "passive"
    return [p["name"] for p in listed if p["kind"] == "baseline" and kept(p)]


def _identity(name: str) -> tuple[str, tuple | None]:
    """The env id of a registry name or a trained policy (from its sidecar), and the
    observation channels the policy sees (a trained policy's from its training settings;
    None: all, as every baseline)."""
    from agents.policies import load_policy, registry

    key = name.split(":", 1)[1] if name.startswith("tether_env:") else name
    if key in registry():
        return registry()[key][0], None
    policy = load_policy(name)
    if policy.env_id not in ENVS:
        raise TetherEnvError(f"policy {name}: cannot tell its env id (no sidecar naming one)")
    return policy.env_id, policy.observations


def settings_of(spec: PolicySpec, tether: str, suite: Suite) -> EnvSettings:
    """The env settings of a spec's episodes: the suite's duration and the cell's tether,
    with the channels the policy senses."""
    floater, control = ENVS[spec.env_id]
    return EnvSettings(floater=floater, control=control, tether=tether,
                       episode_duration=suite.episode_duration,
                       observations=spec.observations)


def run_task(task: dict) -> dict:
    """One batch (module level: runs in worker processes too): episodes and series."""
    settings = EnvSettings(**task["settings"])
    policy = PolicySpec(**task["spec"]).build(settings)
    episodes, series = run_episodes(policy, settings, task["seeds"], BAND, keep=task["keep"],
                                    options=task["options"])
    return {"episodes": episodes, "series": series}


class SuiteRun:
    """State of one suite benchmark: the policies, cells, stored results and files."""

    def __init__(self, suite: Suite, out_dir, policies: list[str] | None, say):
        self.suite, self.say = suite, say
        self.out = make_dir(out_dir)
        self.path, self.series_path = self.out / RESULTS, self.out / SERIES
        self.specs = policy_specs(suite, policies, say)
        self.payload = {"suite": suite.header(), **provenance(), "score": _score_header(),
                        "cases": [c.to_dict() for c in suite.cases], "policies": [],
                        "results": [], "failed": None, "kept_cells": []}
        self.policies, self.fps = {}, {}
        for spec in self.specs:
            for tether in self._tethers(spec):
                settings = settings_of(spec, tether, suite)
                policy = spec.build(settings)
                self.policies.setdefault(spec.name, policy)
                for case in self._cases(spec, tether):
                    self.fps[spec.name, case.name] = fingerprint(
                        {"env_settings": dataclasses.asdict(settings), **self.payload}, BAND,
                        policy, f"{case.name}:{content_hash(case.to_dict())}")
        self.payload["policies"] = [
            {"name": s.name, "env_id": s.env_id,
             "kind": "trained" if isinstance(self.policies[s.name], TrainedPolicy) else "baseline",
             "description": _description(s, self.policies[s.name]), "sweep": s.sweep}
            for s in self.specs]
        self.stored = stored_cells(self.path, say)
        self.cells = {}  # (policy, case, seed) -> episode
        for spec in self.specs:
            for case in self._cases(spec):
                key = (spec.name, case.name)
                old = reusable(self.stored.get(key), self.fps[key], spec.name, say)
                for seed, episode in (old or {}).get("cells", {}).items():
                    if seed in suite.seeds:
                        self.cells[spec.name, case.name, seed] = episode
                if old is not None:
                    self.stored.pop(key)
        self.series = self._stored_series()
        self.series_changed, self.series_written = False, None

    def _tethers(self, spec) -> list[str]:
        return list(dict.fromkeys(c.tether for c in self._cases(spec)))

    def _cases(self, spec, tether: str | None = None) -> list:
        floater = ENVS[spec.env_id][0]
        return [c for c in self.suite.cases
                if c.floater == floater and (tether is None or c.tether == tether)]

    def case(self, name: str):
        """The suite's case called `name`."""
        return next(c for c in self.suite.cases if c.name == name)

    def _stored_series(self) -> dict:
        if not self.series_path.exists():
            return {}
        data = read_json(self.series_path, "benchmark series (JSON)")
        out = {}
        for s in data.get("series", []) if isinstance(data, dict) else []:
            key = (s.get("policy"), s.get("case"))
            if isinstance(s, dict) and self.fps.get(key) == s.get("fingerprint"):
                out[key[0], key[1], s.get("seed")] = s
        return out

    def tasks(self, specs, series_cells: dict, keep_max: bool = False) -> list[dict]:
        """Batches of the cells of `specs` not yet computed, and one-episode batches for
        series cells ({floater: (case, seed)}) whose series is missing. `keep_max`: keep
        each batch's series of its largest sub-harmonic (the passive batches, before the
        series cells are known: usually the one chosen)."""
        tasks = []
        for spec in specs:
            for tether in self._tethers(spec):
                settings = dataclasses.asdict(settings_of(spec, tether, self.suite))
                cases = {c.name: c for c in self._cases(spec, tether)}
                todo = [(c, s) for c in cases for s in self.suite.seeds
                        if (spec.name, c, s) not in self.cells]
                want = series_cells.get(ENVS[spec.env_id][0])
                need_series = want is not None and want[0] in cases and \
                    (spec.name, *want) not in self.series
                keep = todo.index(want) if need_series and want in todo else \
                    -1 if keep_max else None
                batches = [(todo, keep)] if todo else []
                if need_series and keep is None:
                    batches.append(([want], 0))
                for cells, k in batches:
                    tasks.append({"spec": dataclasses.asdict(spec), "settings": settings,
                                  "cells": cells, "seeds": [s for _, s in cells], "keep": k,
                                  "options": [cases[c].options(s) for c, s in cells]})
        return tasks

    def finish(self, task: dict, result: dict) -> None:
        name = task["spec"]["name"]
        for (case, seed), episode in zip(task["cells"], result["episodes"], strict=True):
            self.cells[name, case, seed] = {**episode, "fingerprint": self.fps[name, case]}
        series = result["series"]
        if series is not None:
            case, seed = task["cells"][series["index"]]  # run_episodes resolves keep = -1
            self.series[name, case, seed] = {
                "policy": name, "env_id": task["spec"]["env_id"], "case": case, "seed": seed,
                "control_dt": task["settings"]["control_dt"],
                "fingerprint": self.fps[name, case],
                **{k: np.asarray(series[k], float) for k in SERIES_KEYS}}
            self.series_changed = True

    def write(self) -> None:
        self.payload["results"] = self.rows()
        write_results(self.path, self.payload, self.stored)
        order = {spec.name: k for k, spec in enumerate(self.specs)}
        chosen = set(self.series_cells().values())
        series = sorted((e for e in self.series.values() if (e["case"], e["seed"]) in chosen),
                        key=lambda e: (
            order.get(e["policy"], len(order)), e["policy"], e["case"], e["seed"]))
        keys = [(e["policy"], e["case"], e["seed"]) for e in series]
        if self.series_changed or keys != self.series_written:  # compact: it is arrays
            write_json(self.series_path, {"series": series}, indent=None)
            self.series_changed, self.series_written = False, keys

    def missing(self, spec: PolicySpec) -> bool:
        """Whether some cell of `spec` is still to run."""
        return any((spec.name, case.name, seed) not in self.cells
                   for case in self._cases(spec) for seed in self.suite.seeds)

    def rows(self) -> list[dict]:
        from agents.baselines import plant

        rows = []
        for spec in self.specs:
            p = plant(ENVS[spec.env_id][0])
            reference = S.energy_reference(p.c_max, p.w1, self.suite.episode_duration)
            for case in self._cases(spec):
                for seed in self.suite.seeds:
                    episode = self.cells.get((spec.name, case.name, seed))
                    if episode is None:
                        continue
                    passive = self.cells.get((f"{spec.env_id}/passive", case.name, seed))
                    rows.append(_row(spec, case, seed, episode, passive, reference))
        return rows

    def series_cells(self) -> dict:
        """{floater: (case, seed)}: the tongue cell with the largest passive sub-harmonic."""
        best = {}
        for (name, case, seed), e in self.cells.items():
            if not name.endswith("/passive") or not S.in_tongue(
                    e["subharmonic_pitch"], self.case(case).wave_ratio):
                continue
            floater = ENVS[name.split("/")[0]][0]
            if floater not in best or e["subharmonic_pitch"] > best[floater][0]:
                best[floater] = (e["subharmonic_pitch"], (case, seed))
        return {f: cell for f, (_, cell) in best.items()}


def _detuning_floaters(policies) -> set[str]:
    """Floaters whose detuning table the policies (or their parts) use."""
    out = set()
    for policy in policies:
        for law in (policy.damper, policy.tensioner) if isinstance(policy, Combined) \
                else (policy,):
            if isinstance(law, Detuning):
                out.add(law.floater)
    return out


def _description(spec: PolicySpec, policy) -> str:
    """The registry's description of a baseline (with a sweep's parameter), else repr."""
    from agents.policies import registry, shipped

    entry = registry().get(spec.base)
    if entry is None:
        key = spec.base.split(":", 1)[-1]
        return shipped()[key][2]["description"] if key in shipped() else repr(policy)
    return entry[2] + "".join(f"; {k} = {v:g}" for k, v in spec.params)


def _row(spec, case, seed, episode, passive, reference) -> dict:
    """A results row: the episode and its comparison with the passive one (None if not
    yet computed)."""
    sub = episode["subharmonic_pitch"]
    p_sub = passive["subharmonic_pitch"] if passive else None
    p_harm = passive["harmonic_pitch"] if passive else None
    row = {"policy": spec.name, "env_id": spec.env_id, "case": case.name, "seed": seed,
           **{k: v for k, v in episode.items() if k != "seed"}, "sweep": spec.sweep,
           "passive_subharmonic_pitch": p_sub, "energy_reference": reference,
           "in_tongue": None, "subharmonic_reduction": None, "harmonic_change": None,
           "score": None}
    if passive is not None:
        ratio = case.wave_ratio
        row.update(in_tongue=S.in_tongue(p_sub, ratio),
                   subharmonic_reduction=S.subharmonic_reduction(sub, p_sub, ratio),
                   harmonic_change=episode["harmonic_pitch"] / p_harm - 1 if p_harm else None,
                   score=S.score(sub, p_sub, episode["actuator_energy"], reference))
    return row


def _score_header() -> dict:
    return {"threshold": S.TONGUE_THRESHOLD, "energy_weight": S.ENERGY_WEIGHT,
            "definition": S.__doc__.strip().split("\n\n")[1].strip()}


def run_suite(suite: Suite, out_dir, policies: list[str] | None = None, workers: int = 1,
              use_ray: bool = False, ray_address: str | None = None,
              progress: Callable[[str], None] | None = None) -> dict:
    """Benchmark `policies` (default: every baseline) on `suite` into `out_dir`; returns
    the results payload (the module docstring). A failing batch is recorded under
    "failed" before the error propagates."""
    from agents.distribute import run_tasks

    say = progress or (lambda message: None)
    run = SuiteRun(suite, out_dir, policies, say)
    passive = [s for s in run.specs if s.name.endswith("/passive")]
    others = [s for s in run.specs if not s.name.endswith("/passive")]
    reused = len(run.cells)
    if reused:
        say(f"benchmark: {reused} finished cell(s) reused from {run.path}")
    t0 = time.perf_counter()
    tables = prefetch_detuning_tables(_detuning_floaters(
        run.policies[s.name] for s in others if run.missing(s)))
    for phase, specs in (("passive", passive), ("policies", None)):
        if specs is None:  # the series cells are known once the passive runs are in
            specs = others + passive
            if tables is not None:  # built beside the passive runs; else built here
                tables.join()
        tasks = run.tasks(specs, run.series_cells() if phase == "policies" else {},
                          keep_max=phase == "passive")
        say(f"benchmark: {suite.name}: {phase}: {len(tasks)} batch(es), "
            f"{sum(len(t['cells']) for t in tasks)} episode(s)")
        try:
            for i, result in run_tasks(run_task, tasks, workers, use_ray, ray_address):
                run.finish(tasks[i], result)
                run.write()
                say(f"benchmark: {tasks[i]['spec']['name']}: {len(tasks[i]['cells'])} "
                    f"episode(s) done ({time.perf_counter() - t0:.0f} s)")
        except BaseException as exc:
            index = getattr(exc, "task_index", None)
            run.payload["failed"] = {
                "policy": None if index is None else tasks[index]["spec"]["name"],
                "error": f"{type(exc).__name__}: {exc}"}
            run.write()
            raise
    run.write()
    return run.payload

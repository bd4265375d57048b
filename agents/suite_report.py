"""The benchmark suite's report: DIR/report.md and PNG figures in DIR/figures/.

Input: a suite results folder (DIR/benchmark.json, and DIR/series.json if the run kept time
series; `agents.benchmark` writes both). Per env id: a per-policy table (spread over the
cases and seeds), paired score differences against the passive floater and the best
baseline, heat maps of the sub-harmonic reduction over the tongue grid, a Pareto plot of
sub-harmonic remaining against actuator energy with the parameter sweeps as curves; per
floater: pitch spectra and time series of the series cell (`agents.plots.suite`).

Paired statistics: d = score(policy) - score(reference) on the same (case, seed); the mean
is over all shared (case, seed) pairs; the 95 % interval is a Student-t interval over the
seeds of the per-seed mean of d over the cases (the seeds are the replicates; one seed: no
interval, "n/a"); the win fraction is the number of cases (of those shared) whose seed-mean
d is below zero.
"""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from tether_env.errors import TetherEnvError
from tether_env.files import make_dir, read_json, write_text

RESULTS, SERIES, REPORT, FIGURES = "benchmark.json", "series.json", "report.md", "figures"
ENDED = ("time_limit", "running")  # terminations that are not a failure of the episode
# column names of the policy table, shared with the figures' axis labels
NAMES = {"score": "score", "reduction": "sub-harmonic reduction (tongue cells)",
         "remaining": "sub-harmonic remaining (1 − reduction, tongue cells)",
         "harmonic_change": "harmonic change (vs passive)", "energy": "actuator energy E (J)",
         "energy_ratio": "E / E_ref", "max_tension": "max tension (N)",
         "min_tension": "min tension (N)", "slack_time": "slack time (s)"}


def is_suite_folder(folder: str | Path) -> bool:
    """Whether `folder` holds a suite benchmark's results (not a config benchmark's): its
    results file names a suite."""
    path = Path(folder) / RESULTS
    if not path.is_file():
        return False
    payload = read_json(path, "benchmark results (JSON)")
    return isinstance(payload, dict) and isinstance(payload.get("suite"), dict)


def load(folder: str | Path) -> tuple[dict, list | None]:
    """(benchmark payload, series list or None) of a suite results folder; TetherEnvError
    naming the file and what is missing."""
    folder = Path(folder)
    path = folder / RESULTS
    if not path.is_file():
        raise TetherEnvError(f"{folder}: no {RESULTS} (not a benchmark results folder)")
    payload = read_json(path, "benchmark results (JSON)")
    for key, kind in (("suite", dict), ("cases", list), ("policies", list), ("results", list)):
        if not isinstance(payload, dict) or not isinstance(payload.get(key), kind):
            raise TetherEnvError(f"{path}: not a suite results file: no {key!r} "
                                 f"{kind.__name__}")
    for i, row in enumerate(payload["results"]):
        missing = [k for k in ("policy", "case", "seed", "env_id", "score") if k not in row]
        if missing:
            raise TetherEnvError(f"{path}: results[{i}] has no {missing[0]!r}")
    series = None
    if (folder / SERIES).is_file():
        data = read_json(folder / SERIES, "benchmark series (JSON)")
        if not isinstance(data, dict) or not isinstance(data.get("series"), list):
            raise TetherEnvError(f"{folder / SERIES}: no 'series' list")
        series = data["series"]
    return payload, series


# ----------------------------------------------------------------------- statistics
def _values(rows: list[dict], key: str) -> np.ndarray:
    """Finite values of `key` over `rows` (None and missing left out)."""
    out = [r.get(key) for r in rows]
    return np.array([v for v in out if v is not None and math.isfinite(v)], float)


def is_passive(name: str) -> bool:
    return name.split("[")[0].endswith("/passive")


def by_env(payload: dict) -> dict[str, dict[str, list[dict]]]:
    """{env_id: {policy: rows}} in the order the policies and rows appear."""
    out: dict = defaultdict(dict)
    for p in payload["policies"]:
        out[p["env_id"]].setdefault(p["name"], [])
    for r in payload["results"]:
        out[r["env_id"]].setdefault(r["policy"], []).append(r)
    return dict(out)


def policy_stats(rows: list[dict]) -> dict:
    """The table's numbers of one policy's rows (None where there is nothing to average)."""
    def mean(a):
        return float(np.mean(a)) if a.size else None

    def std(a):
        return float(np.std(a)) if a.size else None

    score = _values(rows, "score")
    tongue = [r for r in rows if r.get("in_tongue") and r.get("subharmonic_reduction")
              is not None]
    red = _values(tongue, "subharmonic_reduction")
    per_case = defaultdict(list)
    for r in tongue:
        per_case[r["case"]].append(r["subharmonic_reduction"])
    worst = min(per_case.items(), key=lambda kv: np.mean(kv[1]), default=None)
    energy = _values(rows, "actuator_energy")
    ratio = np.array([r["actuator_energy"] / r["energy_reference"] for r in rows
                      if r.get("actuator_energy") is not None and r.get("energy_reference")])
    maxt, mint = _values(rows, "max_tension"), _values(rows, "min_tension")
    return {"episodes": len(rows), "score": mean(score), "score_std": std(score),
            "reduction": mean(red), "reduction_std": std(red), "tongue_episodes": len(red),
            "worst": None if worst is None else float(np.mean(worst[1])),
            "worst_case": None if worst is None else worst[0],
            "harmonic_change": mean(_values(rows, "harmonic_change")),
            "energy": mean(energy), "energy_ratio": mean(ratio),
            "max_tension": float(maxt.max()) if maxt.size else None,
            "min_tension": float(mint.min()) if mint.size else None,
            "slack_time": mean(_values(rows, "slack_time")),
            "terminations": sum(r.get("termination") not in ENDED for r in rows)}


def paired(rows: list[dict], reference: list[dict]) -> dict:
    """Paired score differences of `rows` against `reference` (module docstring)."""
    ref = {(r["case"], r["seed"]): r["score"] for r in reference if r.get("score") is not None}
    pairs = [(r["case"], r["seed"], r["score"] - ref[(r["case"], r["seed"])]) for r in rows
             if r.get("score") is not None and (r["case"], r["seed"]) in ref]
    if not pairs:
        return {"n": 0, "mean": None, "low": None, "high": None, "seeds": 0, "wins": None,
                "cases": 0}
    seeds, cases = defaultdict(list), defaultdict(list)
    for case, seed, d in pairs:
        seeds[seed].append(d)
        cases[case].append(d)
    low = high = None
    if len(seeds) > 1:
        from scipy import stats

        m = np.array([np.mean(v) for v in seeds.values()])
        half = stats.t.ppf(0.975, len(m) - 1) * np.std(m, ddof=1) / math.sqrt(len(m))
        low, high = float(m.mean() - half), float(m.mean() + half)
    wins = int(sum(np.mean(v) < 0 for v in cases.values()))
    return {"n": len(pairs), "mean": float(np.mean([d for *_, d in pairs])), "low": low,
            "high": high, "seeds": len(seeds), "wins": wins, "cases": len(cases)}


def best_baseline(policies: dict[str, list[dict]], sweeps: set[str]) -> str | None:
    """The non-passive, non-sweep policy with the lowest mean score (None if none)."""
    means = {name: np.mean(_values(rows, "score")) for name, rows in policies.items()
             if not is_passive(name) and name not in sweeps and _values(rows, "score").size}
    return min(means, key=means.get) if means else None


# ----------------------------------------------------------------------- markdown
def fmt(x, digits: int = 4) -> str:
    """`digits` significant figures; n/a for None or a non-finite value."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def _pm(x, s) -> str:
    return "n/a" if x is None else f"{fmt(x)} ± {fmt(s, 3)}"


def _interval(p: dict) -> str:
    if p["n"] == 0:
        return "n/a | n/a | n/a"
    ci = "n/a (one seed)" if p["low"] is None else f"[{fmt(p['low'], 3)}, {fmt(p['high'], 3)}]"
    return f"{fmt(p['mean'])} | {ci} | {p['wins']} of {p['cases']}"


def env_section(env_id: str, policies: dict, sweeps: set, failed: dict | None,
                figures: list[str]) -> list[str]:
    """The markdown of one env id: policy table, paired statistics, sweeps, figures."""
    passive = next((n for n in policies if is_passive(n)), None)
    best = best_baseline(policies, sweeps)
    main = [n for n in policies if n not in sweeps]
    lines = [f"## {env_id}", "",
             f"| policy | episodes | {NAMES['score']} (mean ± std) | {NAMES['reduction']} "
             f"(mean ± std) | worst cell | {NAMES['harmonic_change']} | {NAMES['energy']} | "
             f"{NAMES['energy_ratio']} (all episodes) | {NAMES['max_tension']} | "
             f"{NAMES['min_tension']} | {NAMES['slack_time']} | terminations |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in main:
        rows = policies[name]
        status = " (**failed**)" if failed and failed.get("policy") == name else ""
        if not rows:
            lines.append(f"| {name}{status} | 0 | no results |" + " |" * 9)
            continue
        s = policy_stats(rows)
        worst = "n/a" if s["worst"] is None else f"{fmt(s['worst'])} ({s['worst_case']})"
        lines.append(f"| {name}{status} | {s['episodes']} | {_pm(s['score'], s['score_std'])} "
                     f"| {_pm(s['reduction'], s['reduction_std'])} | {worst} | "
                     f"{fmt(s['harmonic_change'])} | {fmt(s['energy'])} | "
                     f"{fmt(s['energy_ratio'])} | {fmt(s['max_tension'])} | "
                     f"{fmt(s['min_tension'])} | {fmt(s['slack_time'])} | "
                     f"{s['terminations']} |")
    lines += ["", f"Paired score differences (policy − reference, lower is better) on the same "
              f"(case, seed); reference passive = `{passive}`, best baseline (lowest mean "
              f"score) = `{best}`.", "",
              "| policy | vs passive: mean Δscore | 95 % interval | cells won | "
              "vs best baseline: mean Δscore | 95 % interval | cells won |",
              "|---|---|---|---|---|---|---|"]
    for name in main:
        if is_passive(name) or not policies[name]:
            continue
        vp = _interval(paired(policies[name], policies[passive])) if passive else \
            "n/a | n/a | n/a"
        vb = "— | — | —" if name == best or best is None else \
            _interval(paired(policies[name], policies[best]))
        lines.append(f"| {name} | {vp} | {vb} |")
    pareto = [n for n in policies if not is_passive(n) and tongue_points(policies[n])]
    if pareto:
        lines += ["", "Pareto points (the Pareto plot's markers and sweep curves; over the tongue "
                  "episodes: mean [min, max]):", "",
                  f"| policy | {NAMES['remaining']} | {NAMES['energy_ratio']} | "
                  f"{NAMES['score']} (mean, all cells) |", "|---|---|---|---|"]
        for name in pareto:
            p = tongue_points(policies[name])
            lines.append(f"| {name} | {fmt(p['y'])} [{fmt(p['y_lo'], 3)}, {fmt(p['y_hi'], 3)}] "
                         f"| {fmt(p['x'])} [{fmt(p['x_lo'], 3)}, {fmt(p['x_hi'], 3)}] | "
                         f"{fmt(policy_stats(policies[name])['score'])} |")
    lines += [""] + [f"![{Path(f).stem}]({f})" for f in figures] + [""]
    return lines


def tongue_points(rows: list[dict]) -> dict | None:
    """Mean, min and max over the tongue rows of 1 - reduction (y) and E / E_ref (x): the
    Pareto plot's point of a policy (None without tongue rows)."""
    tongue = [r for r in rows if r.get("in_tongue") and r.get("subharmonic_reduction")
              is not None and r.get("energy_reference")]
    if not tongue:
        return None
    y = np.array([1 - r["subharmonic_reduction"] for r in tongue])
    x = np.array([r["actuator_energy"] / r["energy_reference"] for r in tongue])
    return {"x": float(x.mean()), "x_lo": float(x.min()), "x_hi": float(x.max()),
            "y": float(y.mean()), "y_lo": float(y.min()), "y_hi": float(y.max())}


def cases_section(payload: dict) -> list[str]:
    """The cases: group, sea, grid ratios and the passive sub-harmonic per case."""
    cells = {}  # (case, seed) -> (passive sub-harmonic, in tongue), from any row
    for r in payload["results"]:
        if r.get("passive_subharmonic_pitch") is not None:
            cells[(r["case"], r["seed"])] = (r["passive_subharmonic_pitch"],
                                             bool(r.get("in_tongue")))
    passive = defaultdict(list)
    for (case, _), value in cells.items():
        passive[case].append(value)
    lines = ["## Cases", "", "| case | floater | tether | group | sea | pretension fraction | "
             "ω/ω1 | a/a_c | passive sub-harmonic pitch (rad, mean) | in tongue (seeds) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for c in payload["cases"]:
        sea = ", ".join(f"{k} {fmt(v)}" if isinstance(v, float) else f"{v}"
                        for k, v in (c.get("sea") or {}).items())
        p = passive.get(c["name"], [])
        sub = fmt(float(np.mean([v for v, _ in p]))) if p else "n/a"
        lines.append(f"| {c['name']} | {c.get('floater')} | {c.get('tether')} | "
                     f"{c.get('group')} | {sea} | {fmt(c.get('pretension_fraction'))} | "
                     f"{fmt(c.get('omega_ratio'))} | {fmt(c.get('amplitude_ratio'))} | {sub} | "
                     f"{sum(t for _, t in p)} of {len(p)} |")
    return lines + [""]


def write_suite_report(folder: str | Path, workers: int | None = None) -> dict:
    """Write DIR/report.md and DIR/figures/*.png for a suite results folder; returns
    {"report": path, "figures": [paths]}. The figures are drawn on `workers` processes
    (`agents.plots.suite.draw_all`; 1: in this process)."""
    from agents.plots import suite as plots

    folder = Path(folder)
    payload, series = load(folder)
    fig_dir = make_dir(folder / FIGURES)
    suite, score = payload["suite"], payload.get("score") or {}
    sweeps = {p["name"] for p in payload["policies"] if p.get("sweep")}
    sweeps |= {r["policy"] for r in payload["results"] if r.get("sweep")}
    envs = by_env(payload)
    cases = {c["name"]: c for c in payload["cases"]}
    figures: list[Path] = []
    lines = [f"# Benchmark report: suite `{suite.get('name')}`", "",
             f"- {suite.get('description', '')}".rstrip(),
             f"- seeds {suite.get('seeds')}, episodes of {fmt(suite.get('episode_duration'))} s; "
             f"git revision `{payload.get('git_revision')}`"
             f"{' (uncommitted changes)' if payload.get('git_dirty') else ''}, "
             f"tether_env {payload.get('version')}",
             f"- score = sub-harmonic remaining + {fmt(score.get('energy_weight'))} E / E_ref "
             f"(lower is better); tongue cells: passive sub-harmonic pitch ≥ "
             f"{fmt(score.get('threshold'))} rad; E_ref = c_max (w1 × threshold)² / 2 × "
             f"episode duration (J); definition (agents.score): "
             f"{' '.join(str(score.get('definition', '')).split())}",
             "- spread: std over all (case, seed) episodes of the policy; reduction over the "
             "tongue episodes only; worst cell = the case with the lowest seed-mean "
             "reduction; max / min tension over all episodes; slack time per episode (mean); "
             "terminations = episodes ended other than by the time limit",
             "- paired statistics: mean over the shared (case, seed) pairs; 95 % Student-t "
             "interval over the seeds of the per-seed mean difference (n/a with one seed; "
             "zero width when the seeds do not change the episodes); cells won = cases whose "
             "seed-mean difference is negative (the win fraction, as k of n)"]
    if payload.get("failed"):
        f = payload["failed"]
        lines.append(f"- **failed**: `{f.get('policy')}`: {f.get('error')} (its missing "
                     f"episodes are not in the tables)")
    if series is None:
        lines.append(f"- no {SERIES} in the folder: the pitch spectra and time series are "
                     f"skipped")
    lines.append("")
    env_cases = {env_id: [cases[c] for c in {r["case"] for rows in policies.values()
                                             for r in rows} if c in cases]
                 for env_id, policies in envs.items()}
    by_floater = plots.series_by_floater(series, cases) if series is not None else {}
    jobs = {}  # (section, index) -> (plot function, its arguments)
    for env_id, policies in envs.items():
        jobs["env", env_id, 0] = ("heatmaps", (env_id, policies, env_cases[env_id], sweeps,
                                               fig_dir))
        jobs["env", env_id, 1] = ("pareto", (env_id, policies, sweeps, fig_dir))
    for floater, entries in by_floater.items():
        jobs["series", floater, 0] = ("spectra", (floater, entries, cases, fig_dir))
        jobs["series", floater, 1] = ("time_series", (floater, entries, fig_dir))
    drawn = plots.draw_all(jobs, workers)
    for env_id, policies in envs.items():
        made = [m for m in (drawn["env", env_id, 0], drawn["env", env_id, 1]) if m is not None]
        figures += made
        section = env_section(env_id, policies, sweeps, payload.get("failed"),
                              [f"{FIGURES}/{m.name}" for m in made])
        if not any(c.get("omega_ratio") is not None for c in env_cases[env_id]):
            section.insert(2, f"No grid cells for {env_id}: no heat map.\n")
        lines += section
    if series is not None:
        lines.append("## Pitch spectra and time series (the series cell of each floater)")
        lines.append("")
        for floater in by_floater:
            made = [drawn["series", floater, 0], *drawn["series", floater, 1]]
            made = [m for m in made if m is not None]
            figures += made
            lines += [f"![{m.stem}]({FIGURES}/{m.name})" for m in made] + [""]
    lines += cases_section(payload)
    report = write_text(folder / REPORT, "\n".join(lines) + "\n")
    return {"report": str(report), "figures": [str(f) for f in figures]}

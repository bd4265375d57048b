"""The job's report: `report.md` and PNG figures from the benchmark results and training log.

Figures: `training_curve.png` (episode return vs timesteps), `metrics.png` (per-policy bars,
mean +- std over the benchmark episodes), `episode.png` (pitch and damper command of the
representative episode for Passive, the best other baseline and PPO).
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from agents.benchmark import RESULTS, table
from agents.metrics import METRICS, UNITS
from agents.train import LOG, LOG_COLUMNS, SUMMARY
from tether_env.errors import TetherEnvError
from tether_env.experiments.plots import pyplot, save_figure
from tether_env.files import read_json, read_text, write_text

REPORT = "report.md"
BARS = (("return", "episode return", "return (reward per episode)"),  # key, title, y label
        ("rms_pitch", "RMS pitch", "RMS pitch (rad)"),
        ("subharmonic_pitch", "sub-harmonic pitch amplitude", "pitch (rad)"),
        ("damper_effort", "damper effort", "mean c / c_max"),
        ("max_tension", "max tension at the anchor", "tension (N)"),
        ("slack_time", "slack time per episode", "time (s)"))


def read_log(path: str | Path) -> dict[str, np.ndarray]:
    """The training log as columns (empty cells are NaN); TetherEnvError naming the file and
    the line for a non-UTF-8, header-less, truncated or non-numeric log."""
    path = Path(path)
    rows = list(csv.reader(io.StringIO(read_text(path, "training log (CSV)"))))
    if not rows:
        return {}
    header = rows[0]
    missing = [c for c in LOG_COLUMNS if c not in header]
    if missing:
        raise TetherEnvError(f"{path}: not a training log: no column {missing[0]!r} in the "
                             f"header (expected {','.join(LOG_COLUMNS)})")
    columns = {name: [] for name in header}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise TetherEnvError(f"{path}: line {line} has {len(row)} fields, the header "
                                 f"{len(header)} (truncated or malformed)")
        for name, cell in zip(header, row, strict=True):
            columns[name].append(_cell(cell, path, line, name))
    return {k: np.array(v, float) for k, v in columns.items()}


def _cell(text: str, path: Path, line: int, column: str) -> float:
    """A finite number or NaN for an empty cell."""
    if text == "":
        return math.nan
    try:
        value = float(text)
    except ValueError:
        raise TetherEnvError(f"{path}: line {line}, column {column!r}: not a number "
                             f"({text[:30]!r})") from None
    if not math.isfinite(value):
        raise TetherEnvError(f"{path}: line {line}, column {column!r}: not finite ({text})")
    return value


def plot_training(log: dict, path: Path) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    t, r = log["timesteps"], log["mean_return"]
    ok = np.isfinite(r)
    ax.plot(t[ok], r[ok], "o", ms=3, alpha=0.5, color="tab:blue",
            label="episodes ending in the rollout")
    ok100 = np.isfinite(log["mean_return_last100"])
    ax.plot(t[ok100], log["mean_return_last100"][ok100], color="tab:red",
            label="mean of the last 100 episodes")
    ax.set(xlabel="timesteps (control steps, all envs)", ylabel="episode return (reward)",
           title="PPO training (stochastic policy)")
    ax.legend()
    return save_figure(fig, path)


def plot_metrics(payload: dict, path: Path) -> Path:
    plt = pyplot()
    names = [r["policy"] for r in payload["results"]]
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), constrained_layout=True)
    colours = ["tab:gray" if n == "passive" else "tab:red" if n == "ppo" else "tab:blue"
               for n in names]
    for ax, (key, title, ylabel) in zip(axes.flat, BARS, strict=True):
        means = [_nan(r["summary"][key]["mean"]) for r in payload["results"]]
        stds = [_nan(r["summary"][key]["std"]) for r in payload["results"]]
        ax.bar(range(len(names)), means, yerr=stds, color=colours, capsize=3)
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right")
        ax.set(ylabel=ylabel, title=title)
    fig.suptitle(f"benchmark: mean ± std over {len(payload['seeds'])} seeded episodes")
    return save_figure(fig, path)


def _nan(x) -> float:
    return math.nan if x is None else float(x)


def best_baseline(payload: dict) -> str | None:
    """The non-passive, non-PPO policy with the highest mean return."""
    rows = [r for r in table(payload) if r["policy"] not in ("passive", "ppo")]
    return max(rows, key=lambda r: _nan(r["return"]) if r["return"] is not None else -math.inf
               )["policy"] if rows else None


def plot_episode(payload: dict, path: Path) -> Path:
    plt = pyplot()
    by_name = {r["policy"]: r for r in payload["results"]}
    shown = [n for n in ("passive", best_baseline(payload), "ppo") if n in by_name]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, constrained_layout=True)
    for name in shown:
        s = by_name[name]["series"]
        ax1.plot(s["time"], s["pitch"], lw=0.7, label=name)
        ax2.plot(s["time"], s["damper_command"], lw=0.7, label=name)
    seed = by_name[shown[0]]["series"]["seed"]
    how = ", the most passive sub-harmonic" if payload["config"]["benchmark"][
        "representative"] < 0 else ""
    ax1.set(ylabel="pitch θ2 (rad)", title=f"representative episode (seed {seed}{how})")
    ax2.set(xlabel="time t (s)", ylabel="damper command c (N m s/rad)")
    ax1.legend(loc="upper left")
    ax2.legend(loc="upper left")
    return save_figure(fig, path)


def _fmt(x, digits: int = 4) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def _fixed(x, digits: int = 2) -> str:
    """Fixed-point, or n/a for a missing (null, from NaN) value."""
    return "n/a" if x is None or not math.isfinite(x) else f"{x:.{digits}f}"


def paired_difference(payload: dict, name: str, reference: str) -> tuple[float, float] | None:
    """Mean and standard error of return(name) - return(reference) over the shared seeds."""
    by_name = {r["policy"]: r for r in payload["results"]}
    if name not in by_name or reference not in by_name:
        return None
    a = np.array([e["return"] for e in by_name[name]["episodes"]])
    b = np.array([e["return"] for e in by_name[reference]["episodes"]])
    d = a - b
    se = float(np.std(d, ddof=1) / np.sqrt(len(d))) if len(d) > 1 else float("nan")
    return float(np.mean(d)), se


def _markdown(payload: dict, summary: dict | None, figures: list[str]) -> str:
    cfg, rows = payload["config"], table(payload)
    env = payload["env_settings"]
    lines = ["# PPO vs baseline dampers", "",
             f"- config: `{cfg.get('source', '')}` (env `{cfg['env_id']}`)",
             f"- git revision: `{payload.get('git_revision')}`"
             f"{' (with uncommitted changes)' if payload.get('git_dirty') else ''}, "
             f"tether_env {payload.get('version')}",
             f"- episodes: {len(payload['seeds'])} (seeds {payload['seeds'][0]}…"
             f"{payload['seeds'][-1]}), {env['episode_duration']:g} s each, control step "
             f"{env['control_dt']:g} s; w1 = {payload['pitch_frequency']:.3f} rad/s",
             f"- reward per step: −(θ2 / {env['pitch_scale']:g} rad)² − "
             f"{env['action_cost']:g} (c / c_max)² (the damper's effort; off is free)"]
    if summary:
        lines.append(f"- training: {summary['timesteps']} timesteps in "
                     f"{summary['wall_time']:.0f} s ({_fmt(summary.get('steps_per_second'))}"
                     f" steps/s), {summary['episodes']} episodes, mean return of the last "
                     f"100 {_fmt(summary.get('final_mean_return'))}")
    if payload.get("failed"):
        lines.append(f"- **failed**: {payload['failed']['policy']}: "
                     f"{payload['failed']['error']}")
    lines += ["", "## Results", "",
              "| policy | return (mean ± std) | Δ vs passive (± s.e.) | RMS pitch (rad) | "
              "sub-harmonic pitch (rad) | damper effort (c/c_max) | max tension (N) | "
              "slack time (s) | terminated |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        diff = paired_difference(payload, r["policy"], "passive")
        d = "—" if diff is None or r["policy"] == "passive" else \
            f"{diff[0]:+.2f} ± {_fmt(diff[1], 3)}"
        lines.append(f"| {r['policy']} | {_fixed(r['return'])} ± {_fixed(r['return_std'])} | {d} | "
                     f"{_fmt(r['rms_pitch'])} | {_fmt(r['subharmonic_pitch'])} | "
                     f"{_fixed(r['damper_effort'], 3)} | {_fmt(r['max_tension'])} | "
                     f"{_fmt(r['slack_time'])} | {r['terminated']} |")
    lines += ["", _comparison(payload), "",
              "Δ is the paired difference of episode returns over the same seeds (mean and "
              "its standard error). RMS pitch over the whole episode; sub-harmonic pitch = "
              "the env's episode_metrics.subharmonic_pitch: amplitude (√2 × RMS) of the "
              "last-half pitch within ±25 % of w1 (the waves are at 1.85–2.15 w1); "
              "damper effort = mean commanded c / c_max; max tension over all episodes "
              "(anchor); slack time = mean time per episode with a slack tether.", ""]
    lines += [f"![{f}]({f})" for f in figures]
    return "\n".join(lines) + "\n"


def _comparison(payload: dict) -> str:
    """Plain statements of how PPO compares (paired, no selection of favourable seeds)."""
    names = [r["policy"] for r in payload["results"]]
    if "ppo" not in names:
        return "No PPO model was benchmarked."
    parts = []
    for ref in ("passive", "constant_1.0", "constant_0.5", "pitch_scheduled"):
        diff = paired_difference(payload, "ppo", ref)
        if diff is None:
            continue
        mean, se = diff
        verdict = "better than" if mean > 2 * se else "worse than" if mean < -2 * se else \
            "indistinguishable from"
        parts.append(f"{verdict} {ref} (Δ = {mean:+.3g} ± {_fmt(se, 3)})")
    return "PPO's mean return is " + "; ".join(parts) + " (beyond 2 s.e. counts)."


def write_report(out_dir: str | Path) -> dict:
    """Write report.md and the figures into `out_dir`; returns their paths."""
    out = Path(out_dir)
    if not (out / RESULTS).is_file():
        raise TetherEnvError(f"{out}: no {RESULTS} (run `tether-agents benchmark` first)")
    payload = read_json(out / RESULTS, "benchmark results (JSON)")
    check_results(payload, out / RESULTS)
    figures = []
    if (out / LOG).is_file():
        log = read_log(out / LOG)
        if log and np.isfinite(log.get("mean_return", np.array([np.nan]))).any():
            figures.append(plot_training(log, out / "training_curve.png").name)
    figures.append(plot_metrics(payload, out / "metrics.png").name)
    figures.append(plot_episode(payload, out / "episode.png").name)
    summary = read_summary(out / SUMMARY) if (out / SUMMARY).is_file() else None
    write_text(out / REPORT, _markdown(payload, summary, figures))
    return {"report": str(out / REPORT), "figures": [str(out / f) for f in figures],
            "units": {k: UNITS[k] for k in ("return", "rms_pitch", "subharmonic_pitch")}}


def _fail(path: Path, where: str, what: str) -> None:
    raise TetherEnvError(f"{path}: '{where}' {what}")


def _need(obj: dict, key: str, kinds, path: Path, where: str, nullable: bool = False):
    """obj[key], checked to be of `kinds` (bools are not numbers)."""
    value = obj.get(key) if isinstance(obj, dict) else None
    if value is None and nullable and isinstance(obj, dict) and key in obj:
        return None
    if value is None or isinstance(value, bool) and bool not in kinds or \
            not isinstance(value, kinds):
        names = "/".join(k.__name__ for k in kinds)
        _fail(path, where, f"must be {names}, got {_describe(value)}")
    return value


def _describe(value) -> str:
    return "nothing (missing)" if value is None else f"{type(value).__name__} {str(value)[:40]}"


NUMBER = (int, float)


def check_results(payload, path: Path) -> None:
    """TetherEnvError naming `path` and the key unless `payload` has what the report reads."""
    if not isinstance(payload, dict):
        _fail(path, "(top level)", "must be a JSON object")
    cfg = _need(payload, "config", (dict,), path, "config")
    _need(cfg, "env_id", (str,), path, "config.env_id")
    bench = _need(cfg, "benchmark", (dict,), path, "config.benchmark")
    _need(bench, "representative", (int,), path, "config.benchmark.representative")
    _need(bench, "band", NUMBER, path, "config.benchmark.band")
    env = _need(payload, "env_settings", (dict,), path, "env_settings")
    for key in ("episode_duration", "control_dt", "pitch_scale", "action_cost"):
        _need(env, key, NUMBER, path, f"env_settings.{key}")
    seeds = _need(payload, "seeds", (list,), path, "seeds")
    if not seeds or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
        _fail(path, "seeds", "must be a non-empty list of integers")
    _need(payload, "pitch_frequency", NUMBER, path, "pitch_frequency")
    results = _need(payload, "results", (list,), path, "results")
    if not results:
        raise TetherEnvError(f"{path}: no finished policy to report")
    for i, r in enumerate(results):
        _check_result(r, path, f"results[{i}]")


def _check_result(r, path: Path, where: str) -> None:
    _need(r, "policy", (str,), path, f"{where}.policy")
    summary = _need(r, "summary", (dict,), path, f"{where}.summary")
    for key in METRICS:
        stats = _need(summary, key, (dict,), path, f"{where}.summary.{key}")
        for stat in ("mean", "std"):
            _need(stats, stat, NUMBER, path, f"{where}.summary.{key}.{stat}", nullable=True)
    _need(summary["max_tension"], "max", NUMBER, path, f"{where}.summary.max_tension.max",
          nullable=True)
    _need(summary, "terminated", (int,), path, f"{where}.summary.terminated")
    episodes = _need(r, "episodes", (list,), path, f"{where}.episodes")
    for k, e in enumerate(episodes):
        _need(e, "return", NUMBER, path, f"{where}.episodes[{k}].return")
    series = _need(r, "series", (dict,), path, f"{where}.series")
    _need(series, "seed", (int,), path, f"{where}.series.seed")
    lengths = {len(_need(series, key, (list,), path, f"{where}.series.{key}"))
               for key in ("time", "pitch", "damper_command")}
    if len(lengths) != 1:
        _fail(path, f"{where}.series", "time, pitch and damper_command differ in length")
    for key in ("time", "pitch", "damper_command"):
        if not all(isinstance(x, NUMBER) and not isinstance(x, bool) for x in series[key]):
            _fail(path, f"{where}.series.{key}", "must hold numbers only")


def read_summary(path: Path) -> dict:
    """train_summary.json, checked for the keys the report prints."""
    summary = read_json(path, "training summary (JSON)")
    if not isinstance(summary, dict):
        _fail(path, "(top level)", "must be a JSON object")
    _need(summary, "timesteps", (int,), path, "timesteps")
    _need(summary, "wall_time", NUMBER, path, "wall_time")
    _need(summary, "episodes", (int,), path, "episodes")
    for key in ("steps_per_second", "final_mean_return"):
        if key in summary:
            _need(summary, key, NUMBER, path, key, nullable=True)
    return summary

"""The main job (`tether-agents run CONFIG --out DIR`): train, benchmark on a suite, report.

Trains PPO from scratch as configured (`agents.train`, with its validation curve), then runs
the config's suite (`benchmark.suite`, default `quick`) restricted to the trained id's
floater: the trained model, the id's shipped trained policy (`<env_id>/ppo`, if shipped),
every tuned baseline of that id and its sweeps (`agents.suite_runner`); writes the suite
report (`agents.suite_report`) and appends a learning-curve section:
DIR/figures/learning_curve.png, the validation score against the timesteps with the tuned
baselines' scores on the same cells (the best one marked; those off the fitted axis, and
passive's 1, named in the title).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

from tether_env.envs.registration import ENVS
from tether_env.files import make_dir, read_text, write_text

FIGURE = "learning_curve.png"


def env_key(env_id: str) -> str:
    return env_id.split(":", 1)[1] if env_id.startswith("tether_env:") else env_id


def suite_for(suite, env_id: str):
    """`suite` with only the cases of `env_id`'s floater and the sweeps of `env_id`."""
    key = env_key(env_id)
    floater = ENVS[key][0]
    return dataclasses.replace(
        suite, cases=tuple(c for c in suite.cases if c.floater == floater),
        sweeps=tuple(s for s in suite.sweeps if env_key(s.policy).split("/")[0] == key))


def id_baselines(env_id: str) -> list[str]:
    """The registry's baselines of `env_id` that a suite benchmark runs by default."""
    from agents.policies import policy_list
    from agents.suite_runner import default_policies

    key = env_key(env_id)
    return [n for n in default_policies(policy_list()) if n.startswith(key + "/")]


def id_shipped(env_id: str) -> list[str]:
    """The shipped trained policy of `env_id` ([] if none is shipped)."""
    from agents.policies import shipped

    return [n for n in shipped() if n.startswith(env_key(env_id) + "/")]


def benchmark(config, out: Path, model_path: Path, progress: Callable[[str], None]) -> dict:
    """The suite benchmark of the trained model, the id's shipped policy and its baselines,
    and its report."""
    from agents.suite_report import write_suite_report
    from agents.suite_runner import run_suite
    from agents.suites import load_suite

    suite = suite_for(load_suite(config.benchmark.suite), config.env_id)
    names = [str(model_path), *id_shipped(config.env_id), *id_baselines(config.env_id)]
    payload = run_suite(suite, out, policies=names, progress=progress)
    progress("benchmark: writing the report")
    return {"payload": payload, "report": write_suite_report(out)}


def plot_curve(rows: list[dict], baselines: dict[str, dict], path: Path) -> Path:
    """Validation score against timesteps, every tuned baseline's score on the same cells
    as a horizontal line (the best one solid red), on a log axis fitted to the curve and
    the best baseline; baselines and passive's 1 outside it are named in the title."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter

    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    steps = [r["timesteps"] for r in rows]
    scores = [r["score"] for r in rows]
    ax.plot(steps, scores, "o-", color="C0", lw=2, zorder=3,
            label="PPO (deterministic, validation cells)")
    ranked = sorted(baselines.items(), key=lambda item: item[1]["score"])
    shown = [s for s in scores + [b["score"] for _, b in ranked[:1]] if s > 0] or [1.0]
    lo, hi = min(shown) / 1.5, max(shown) * 3.5
    others = iter(("C2", "C1", "C4", "C5", "C6", "C8", "C9"))  # not the curve's or the best's
    hidden = []
    for k, (name, b) in enumerate(ranked):
        label = f"{name.split('/')[-1]} ({b['score']:.4f})"
        if not lo <= b["score"] <= hi:
            hidden.append(label)
            continue
        best = k == 0
        ax.axhline(b["score"], color="C3" if best else next(others, "0.6"),
                   ls="-" if best else "--", lw=1.6 if best else 1.0,
                   label=("best tuned baseline: " if best else "") + label)
    if lo <= 1.0 <= hi:
        ax.axhline(1.0, color="0.4", ls=":", label="passive (1)")
    else:
        hidden.append("passive (1)")
    ax.set_ylim(lo, hi)
    ax.set_xlabel("training timesteps (control steps, all envs)")
    ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:,.0f}"))
    ax.set_ylabel("mean validation score (lower is better, log)")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, which="both")
    if hidden:
        ax.set_title("off the axis: " + ", ".join(hidden), fontsize=8)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def curve_section(rows: list[dict], baselines: dict, cells: int, figure: str) -> list[str]:
    """Markdown lines of the learning-curve section."""
    best = min(baselines.items(), key=lambda item: item[1]["score"]) if baselines else None
    lines = ["", "## Learning curve (validation cells)", "",
             f"The deterministic policy of each moment (observations normalised with the "
             f"statistics of that moment) on {cells} fixed validation cells (regular-wave "
             f"tongue cells, seeds not in the suite), scored like the suite rows; passive "
             f"scores 1.", "", f"![learning curve]({figure})", "",
             "| timesteps | score | reduction | energy (J) |", "|---|---|---|---|"]
    lines += [f"| {r['timesteps']:,} | {r['score']:.4f} | {r['reduction']:.4f} | "
              f"{r['energy']:.4g} |" for r in rows]
    lines += ["", "| baseline (same cells) | score | reduction | energy (J) |",
              "|---|---|---|---|"]
    lines += [f"| {name} | {b['score']:.4f} | {b['reduction']:.4f} | {b['energy']:.4g} |"
              for name, b in sorted(baselines.items(), key=lambda item: item[1]["score"])]
    if best is not None and rows:
        lines += ["", f"Final PPO score {rows[-1]['score']:.4f} against the best baseline "
                      f"{best[0]} {best[1]['score']:.4f}."]
    return lines


def append_curve(out: Path, trained) -> str | None:
    """Draw DIR/figures/learning_curve.png and append its section to DIR/report.md."""
    if not trained.validation:
        return None
    baselines = trained.validation_baselines or {}
    path = plot_curve(trained.validation, baselines, make_dir(out / "figures") / FIGURE)
    from agents.train import VALIDATION_INFO
    from tether_env.files import read_json

    cells = len(read_json(out / VALIDATION_INFO, "validation cells")["cells"])
    report = out / "report.md"
    text = read_text(report) if report.is_file() else "# Main job\n"
    write_text(report, text.rstrip("\n") + "\n" + "\n".join(
        curve_section(trained.validation, baselines, cells, f"figures/{FIGURE}")) + "\n")
    return str(path)

"""The suite report's figures: reduction heat maps, Pareto plot, pitch spectra, time series.

Every function takes the rows (or series) of one env id or floater and a figure folder, and
returns the PNG's path (None when there is nothing to draw). Quantities and their names are
those of the report's tables (`agents.suite_report.NAMES`).
"""

from __future__ import annotations

import multiprocessing
import os
import re
from collections import defaultdict
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from agents.suite_report import NAMES, is_passive, tongue_points
from tether_env.experiments.plots import amplitude_spectrum, pyplot, save_figure

# axes.titley fixed: matplotlib then does not measure each axes to place its title
FONT = {"font.size": 10, "axes.titlesize": 10, "axes.labelsize": 10, "legend.fontsize": 8,
        "axes.titley": 1.0}
DPI = 100  # the report's PNGs: 10-pt text stays readable, fewer pixels to draw
FLOOR = 1e-4  # log axes: where zeros are drawn when no positive value sets the floor


DRAWERS = ("time_series", "spectra", "heatmaps", "pareto")  # the report's figures, slowest first


def draw_all(jobs: dict, workers: int | None = None) -> dict:
    """{key: what the plot function returns} for jobs {key: (name in DRAWERS, arguments)},
    drawn on up to `workers` processes (default: min(2, CPUs); one: in this process)."""
    for name, _ in jobs.values():
        if name not in DRAWERS:
            raise ValueError(f"unknown figure {name!r}; known: {', '.join(DRAWERS)}")
    workers = workers or min(2, os.cpu_count() or 1)
    if workers <= 1 or len(jobs) <= 1:
        return {key: _draw(*job) for key, job in jobs.items()}
    order = sorted(jobs, key=lambda key: DRAWERS.index(jobs[key][0]))
    context = multiprocessing.get_context("spawn")  # no fork of a process with threads
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        futures = {key: pool.submit(_draw, *jobs[key]) for key in order}
        return {key: futures[key].result() for key in jobs}


def _draw(name: str, args: tuple):
    return globals()[name](*args)


def _wrap(text: str, width_in: float) -> list[str]:
    """A figure title's lines at the figure's width (inches): never clipped."""
    import textwrap

    return textwrap.wrap(text, max(30, int(width_in * 10)))


def _frame(ncols: int, width: float, heights: list[float], left: float, right: float,
           bottom: float, top: float, wgap: float, hgap: float) -> tuple[tuple, dict]:
    """(figsize, gridspec keywords) for panels `width` x `heights[row]` wide and high at
    fixed margins and gaps (all inches): a fixed layout, so that saving the figure does not
    measure every artist as constrained_layout does (most of the report's time)."""
    w = left + right + ncols * width + (ncols - 1) * wgap
    h = bottom + top + sum(heights) + (len(heights) - 1) * hgap
    grid = {"left": left / w, "right": 1 - right / w, "bottom": bottom / h, "top": 1 - top / h,
            "wspace": wgap / width, "hspace": hgap * len(heights) / sum(heights),
            "height_ratios": list(heights)}
    return (w, h), grid


def _suptitle(fig, lines: list[str]) -> None:
    fig.suptitle("\n".join(lines), y=1 - 0.06 / fig.get_figheight(), va="top")


def _title_space(lines: list[str]) -> float:
    """Inches the figure title's lines take (12-pt font)."""
    return 0.1 + 0.22 * len(lines)


def _plain_log_ticks(axis, lo: float, hi: float) -> None:
    """Log-axis tick labels as plain numbers; labelled minor ticks at 2 and 5 per decade when
    the range spans fewer than two decades (so a short axis still has several labels)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    plain = FuncFormatter(lambda v, _: f"{v:g}")
    axis.set_major_formatter(plain)
    if hi < 100 * lo:
        axis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
        axis.set_minor_formatter(plain)
    else:
        axis.set_minor_formatter(NullFormatter())


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_")


def _short(name: str) -> str:
    """A policy name without its env id."""
    return name.split("/", 1)[1] if "/" in name else name


def _shown(policies: dict, sweeps: set) -> list[str]:
    return [n for n, rows in policies.items() if rows and n not in sweeps and not is_passive(n)]


def heatmaps(env_id: str, policies: dict, cases: list[dict], sweeps: set, out: Path):
    """Seed-mean sub-harmonic reduction per grid cell (w/w1 x a/a_c), one panel per policy."""
    grid = {c["name"]: c for c in cases if c.get("omega_ratio") is not None
            and c.get("amplitude_ratio") is not None}
    names = _shown(policies, sweeps)
    if not grid or not names:
        return None
    xs = sorted({c["omega_ratio"] for c in grid.values()})
    ys = sorted({c["amplitude_ratio"] for c in grid.values()})
    plt = pyplot()
    from matplotlib.patches import Rectangle

    cols = min(3, len(names))
    nrows = -(-len(names) // cols)
    width = 3.3 * cols + 1.2 * (cols - 1) + 2.2
    lines = _wrap(f"{env_id}: sub-harmonic reduction per grid cell (1 = all removed; below 0 "
                  f"= more than passive, dark red; * = some seeds not in the tongue)", width)
    size, layout = _frame(cols, 3.3, [2.5] * nrows, left=1.0, right=1.2, bottom=0.55,
                        top=_title_space(lines) + 0.3, wgap=1.2, hgap=0.85)
    with plt.rc_context(FONT):
        fig, axes = plt.subplots(nrows, cols, figsize=size, squeeze=False, gridspec_kw=layout)
        image = None
        cmap = plt.get_cmap("viridis").with_extremes(under="darkred")
        for ax, name in zip(axes.flat, names, strict=False):
            value = np.full((len(ys), len(xs)), np.nan)
            state = np.full((len(ys), len(xs)), "none", object)
            cell = defaultdict(list)
            for r in policies[name]:
                if r["case"] in grid:
                    cell[r["case"]].append(r)
            for case, rows in cell.items():
                j = xs.index(grid[case]["omega_ratio"])
                i = ys.index(grid[case]["amplitude_ratio"])
                red = [r["subharmonic_reduction"] for r in rows
                       if r.get("in_tongue") and r.get("subharmonic_reduction") is not None]
                if red:
                    value[i, j] = np.mean(red)
                    state[i, j] = "in" if len(red) == len(rows) else "part"
                else:
                    state[i, j] = "out"
            image = ax.imshow(value, origin="lower", cmap=cmap, vmin=0, vmax=1,
                              aspect="auto", extent=(-0.5, len(xs) - 0.5, -0.5, len(ys) - 0.5))
            for i in range(len(ys)):
                for j in range(len(xs)):
                    if state[i, j] in ("in", "part"):
                        v = value[i, j]
                        mark = "*" if state[i, j] == "part" else ""
                        ax.text(j, i, f"{v:.3f}{mark}", ha="center", va="center", fontsize=9,
                                color="white" if v < 0.6 else "black")
                    else:
                        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, facecolor="0.85",
                                               hatch="//", edgecolor="0.6", lw=0))
                        ax.text(j, i, "not in tongue" if state[i, j] == "out" else "no case",
                                ha="center", va="center", fontsize=8, color="0.2")
            ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
            ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
            ax.set(xlabel="ω/ω1", ylabel="a/a_c", title=_short(name))
        for ax in axes.flat[len(names):]:
            ax.set_visible(False)
        w, h = size
        cax = fig.add_axes((1 - 1.0 / w, layout["bottom"], 0.18 / w,
                            layout["top"] - layout["bottom"]))
        bar = fig.colorbar(image, cax=cax, extend="min")
        bar.set_label("sub-harmonic reduction (seed mean)")
        _suptitle(fig, lines)
        return save_figure(fig, out / f"heatmap_{_slug(env_id)}.png", dpi=DPI)


def pareto(env_id: str, policies: dict, sweeps: set, out: Path):
    """Sub-harmonic remaining vs E / E_ref over the tongue episodes, sweeps as curves."""
    names = _shown(policies, sweeps)
    points = {n: tongue_points(policies[n]) for n in names}
    points = {n: p for n, p in points.items() if p is not None}
    curves = defaultdict(list)
    for n in sweeps:
        rows = policies.get(n) or []
        p = tongue_points(rows) if rows and rows[0].get("sweep") else None
        if p is not None:
            s = rows[0]["sweep"]
            curves[(s["of"], s["param"])].append((s["value"], p["y"], p["x"]))
    if not points and not curves:
        return None
    positive = [v for p in points.values() for v in (p["x_lo"], p["y_lo"]) if v > 0]
    positive += [v for pts in curves.values() for _, r, e in pts for v in (r, e) if v > 0]
    floor = 0.5 * min(positive) if positive else FLOOR
    plt = pyplot()
    with plt.rc_context(FONT):
        size, layout = _frame(1, 6.2, [4.3], left=0.95, right=3.05, bottom=0.6, top=0.6,
                            wgap=0, hgap=0)
        fig, ax = plt.subplots(figsize=size, gridspec_kw=layout)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        clipped = False
        for k, (name, p) in enumerate(points.items()):
            x, y = max(p["x"], floor), max(p["y"], floor)
            clipped |= p["x_lo"] <= 0 or p["y_lo"] <= 0
            ax.errorbar(x, y, xerr=[[x - max(p["x_lo"], floor)], [max(p["x_hi"], floor) - x]],
                        yerr=[[y - max(p["y_lo"], floor)], [max(p["y_hi"], floor) - y]],
                        fmt="o", ms=7, capsize=3, color=colours[k % len(colours)],
                        label=_short(name), zorder=3)
        for k, ((of, param), pts) in enumerate(sorted(curves.items())):
            pts.sort()
            xs = [max(e, floor) for _, _, e in pts]
            ys = [max(r, floor) for _, r, _ in pts]
            clipped |= min(xs + ys) <= floor
            ax.plot(xs, ys, "--", marker="s", ms=4, color=("0.35", "tab:brown", "tab:olive")[k % 3],
                    label=f"sweep {_short(of)}: {param}", zorder=2)
            for (v, _, _), x, y in zip(pts, xs, ys, strict=True):
                ax.annotate(f"{param}={v:g}", (x, y), textcoords="offset points", xytext=(4, 4),
                            fontsize=7, color="0.25")
        ax.axhline(1.0, color="0.5", lw=1, ls=":", label="passive (remaining 1, E = 0)")
        ax.set(xscale="log", yscale="log", xlabel=f"{NAMES['energy_ratio']} (tongue episodes)",
               ylabel="sub-harmonic remaining (1 − reduction)",
               title=f"{env_id}: sub-harmonic remaining vs actuator energy\n(tongue cells; "
                     f"marker: mean, bars: min–max over the tongue episodes)")
        if clipped:
            ax.text(0.01, 0.01, f"zero values drawn at {floor:.2g}", transform=ax.transAxes,
                    fontsize=8, color="0.3")
        ax.grid(True, which="major", alpha=0.3)
        for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            _plain_log_ticks(axis, *lim)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
        return save_figure(fig, out / f"pareto_{_slug(env_id)}.png", dpi=DPI)


# ------------------------------------------------------------------- series figures
def series_by_floater(series: list[dict], cases: dict) -> dict[str, list[dict]]:
    """{floater: series entries} (the floater of each entry's case, else of its env id)."""
    out = defaultdict(list)
    for s in series:
        case = cases.get(s.get("case"), {})
        floater = case.get("floater") or s.get("env_id", "?").split("Damper")[0].split(
            "Tensioner")[0].lower()
        if len(s.get("time", [])) > 1:
            out[floater].append(s)
    return dict(out)


def _wave_omega(case: dict) -> float | None:
    sea = case.get("sea") or {}
    if sea.get("kind") == "regular":
        return sea.get("omega")
    return 2 * np.pi / sea["tp"] if sea.get("tp") else None


def _w1(floater: str) -> float | None:
    try:
        from agents.baselines import plant

        return plant(floater).w1
    except (ValueError, OSError):
        return None


def spectra(floater: str, entries: list[dict], cases: dict, out: Path):
    """Pitch amplitude spectra (second half) of passive vs each controlled policy."""
    passive = {(s["case"], s["seed"]): s for s in entries if is_passive(s["policy"])}
    others, ids = _distinct([s for s in entries if not is_passive(s["policy"])])
    w1 = _w1(floater)
    if not others or w1 is None:
        return None
    plt = pyplot()
    cols = min(3, len(others))
    nrows = -(-len(others) // cols)

    def half(s):
        t, x = np.asarray(s["time"]), np.asarray(s["pitch"])
        k = len(t) // 2
        om, amp = amplitude_spectrum(t[k:], x[k:])
        return om / w1, np.maximum(amp, 1e-7)

    cells = sorted({f"case {s['case']}, seed {s['seed']}" for s in others})
    lines = _wrap(f"{floater}: pitch amplitude spectrum over the episode's second half, "
                  f"{'; '.join(cells)}; passive of the same cell in grey",
                  3.6 * cols + 0.3 * (cols - 1) + 1.0)
    size, layout = _frame(cols, 3.6, [2.3] * nrows, left=0.8, right=0.2, bottom=0.85,
                        top=_title_space(lines) + 0.45, wgap=0.3, hgap=0.8)
    with plt.rc_context(FONT):
        fig, axes = plt.subplots(nrows, cols, figsize=size, squeeze=False, sharex=True,
                                 sharey=True, gridspec_kw=layout)
        peak = 0.0
        for ax, s in zip(axes.flat, others, strict=False):
            ref = passive.get((s["case"], s["seed"]))  # the same cell's passive episode
            if ref is not None:
                om, amp = half(ref)
                ax.plot(om, amp, color="0.55", lw=1.6, label="passive")
                peak = max(peak, amp.max())
            om, amp = half(s)
            ax.plot(om, amp, color="tab:red", lw=1.0, label="controlled (panel's policy)")
            peak = max(peak, amp.max())
            w = _wave_omega(cases.get(s["case"], {}))
            if w:
                ax.axvline(w / w1, color="tab:blue", ls="--", lw=0.9, label="wave frequency ω")
                ax.axvline(w / (2 * w1), color="tab:green", ls="--", lw=0.9, label="ω / 2")
            ax.set(yscale="log", xlim=(0, 3))
            ax.set_title(f"{_short(s['policy'])}\n{', '.join(ids[id(s)])}", fontsize=9)
        axes.flat[0].set_ylim(1e-4 * peak, 2 * peak)
        from matplotlib.ticker import NullLocator

        axes.flat[0].yaxis.set_minor_locator(NullLocator())  # decades only: ~40 ticks fewer
        fig.legend(*axes.flat[0].get_legend_handles_labels(), loc="lower center",
                   bbox_to_anchor=(0.5, 0.05 / size[1]), ncols=4)
        for j in range(cols):  # the lowest panel of each column carries the frequency axis
            ax = axes[(len(others) - 1 - j) // cols, j]
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("frequency / ω1")
        for ax in axes[:, 0]:
            ax.set_ylabel("pitch amplitude (rad)")
        for ax in axes.flat[len(others):]:
            ax.set_visible(False)
        _suptitle(fig, lines)
        return save_figure(fig, out / f"spectra_{_slug(floater)}.png", dpi=DPI)


def _distinct(entries: list[dict]) -> tuple[list[dict], dict]:
    """Entries with a distinct (policy short name, case, seed, pitch series), and {id(entry):
    [env ids sharing it]} (a damper baseline on the damper and the both-actuator id gives
    the same episode: one panel)."""
    kept, ids, seen = [], {}, {}
    for s in entries:
        key = (_short(s["policy"]), s["case"], s["seed"], tuple(s["pitch"]))
        if key in seen:
            ids[id(seen[key])].append(s["env_id"])
        else:
            seen[key] = s
            kept.append(s)
            ids[id(s)] = [s["env_id"]]
    return kept, ids


def _actuators(s: dict, env_id: str, floater: str) -> list[tuple]:
    """(label, values, unit, axis limits) of the actuator commands an env id has; the
    limits are the actuator's range (c_max, +-s_max), else the data's."""
    try:
        from agents.baselines import plant

        p = plant(floater)
        c_max, s_max = p.c_max, 1000 * p.s_max
    except (ValueError, OSError):
        c_max = s_max = None
    out = []
    if "Damper" in env_id:
        v = np.asarray(s["damper_command"], float)
        top = 1.08 * (c_max or float(np.max(v)) or 1.0)
        out.append(("damper c", v, "N m s/rad", (-0.04 * top, top)))
    if "Tensioner" in env_id:
        v = 1000 * np.asarray(s["stroke"], float)
        top = 1.1 * (s_max or float(np.max(np.abs(v))) or 1.0)
        out.append(("stroke s", v, "mm", (-top, top)))
    return out


def time_series(floater: str, entries: list[dict], out: Path) -> list[Path]:
    """Per env id: pitch and each actuator command of each policy (one axis per trace, so
    none hides another), whole episode and a 10-s zoom in the second half (as steps)."""
    groups = defaultdict(list)
    for s in entries:
        groups[s["env_id"]].append(s)
    paths = []
    plt = pyplot()
    for env_id, group in groups.items():
        many = len({(s["case"], s["seed"]) for s in group}) > 1
        t_end = float(group[0]["time"][-1])
        z0 = max(0.0, 0.75 * t_end - 5.0)
        z1 = min(t_end, z0 + 10.0)
        per = 1 + len(_actuators(group[0], env_id, floater))  # axes rows per policy
        # inches: pitch, commands, then a spacer row (no axes) for the next policy's title
        heights = ([1.3] + [0.9] * (per - 1) + [0.24]) * len(group)
        lines = _wrap(f"{env_id}: case {group[0]['case']}, seed {group[0]['seed']} (whole "
                      f"episode: 1-s mean of the command, band = its 1-s min–max; zoom: the "
                      f"command as sent, every control step)", 12)
        size, layout = _frame(2, 5.1, heights[:-1], left=1.0, right=0.15, bottom=0.5,
                            top=_title_space(lines) + 0.3, wgap=0.65, hgap=0.1)
        with plt.rc_context(FONT):
            fig = plt.figure(figsize=size)
            spec = fig.add_gridspec(len(heights) - 1, 2, **layout)
            rows = [r for r in range(len(heights) - 1) if (r + 1) % (per + 1)]
            axes = np.empty((len(rows), 2), object)
            for col in (0, 1):
                for i, r in enumerate(rows):
                    axes[i, col] = fig.add_subplot(spec[r, col],
                                                   sharex=axes[0, col] if i else None)
                    axes[i, col].tick_params(labelbottom=i == len(rows) - 1)
            pitch_lim = max(np.max(np.abs(s["pitch"])) for s in group) * 1.1 or 1.0
            for k, s in enumerate(group):
                t = np.asarray(s["time"])
                zoom = (t >= z0) & (t <= z1)
                where = f" ({s['case']}, seed {s['seed']})" if many else ""
                for col, mask in ((0, slice(None)), (1, zoom)):
                    ax = axes[per * k, col]
                    ax.plot(t[mask], np.asarray(s["pitch"])[mask], color="tab:blue", lw=0.7)
                    ax.set_ylim(-pitch_lim, pitch_lim)
                    ax.set_title(f"{_short(s['policy'])}{where}: " + (
                        "whole episode" if col == 0 else f"zoom {z0:g}–{z1:g} s"), loc="left")
                    if col == 0:
                        ax.set_ylabel("pitch θ (rad)")
                        ax.axvspan(z0, z1, color="0.92", zorder=0)
                    for j, act in enumerate(_actuators(s, env_id, floater), start=1):
                        _command(axes[per * k + j, col], t, act, mask, col == 0,
                                 s["control_dt"], ("tab:red", "tab:purple")[(j - 1) % 2])
                    ax.set_xlim(t[mask][0], t[mask][-1])
            for col in (0, 1):
                axes[-1, col].set_xlabel("time t (s)")
            _suptitle(fig, lines)
            paths.append(save_figure(fig, out / f"series_{_slug(env_id)}.png", dpi=DPI))
    return paths


def _command(ax, t, act, mask, whole: bool, dt: float, colour: str) -> None:
    """One actuator command: 1-s mean and min-max band (whole episode) or steps (zoom)."""
    label, v, unit, lim = act
    if whole:
        w = max(1, int(round(1.0 / dt)))
        ax.fill_between(t, _running(v, np.minimum, w), _running(v, np.maximum, w),
                        color=colour, alpha=0.18, lw=0)
        ax.plot(t, _running_mean(v, w), color=colour, lw=0.9)
        ax.set_ylabel(f"{label}\n({unit})", color=colour)
    else:
        ax.step(t[mask], v[mask], where="post", color=colour, lw=0.9)
    ax.set_ylim(*lim)


def _running_mean(v: np.ndarray, width: int) -> np.ndarray:
    pad = np.pad(v, (width // 2, width - width // 2 - 1), mode="edge")
    return np.convolve(pad, np.ones(width) / width, mode="valid")


def _running(v: np.ndarray, op, width: int) -> np.ndarray:
    """Running min or max over `width` samples (op = np.minimum / np.maximum)."""
    pad = np.pad(v, (width // 2, width - width // 2 - 1), mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(pad, width)
    return op.reduce(windows, axis=1)

"""The suite report: written for folders in the runner's format (with and without series,
one seed, no grid, a failed run); its tables agree with the rows; its figures exist."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from agents.suite_report import paired, write_suite_report
from tests.suite_fixture import synthetic_folder
from tether_env.errors import TetherEnvError


def _referenced(report: Path) -> list[str]:
    return re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report.read_text())


def _policy_lines(text: str, env_id: str) -> dict[str, list[str]]:
    """{policy: cells} of the first table (the policy table) in the env id's section."""
    section = text.split(f"## {env_id}\n", 1)[1].split("\n## ", 1)[0]
    table = "| policy | episodes" + section.split("| policy | episodes", 1)[1].split("\n\n")[0]
    out = {}
    for line in table.splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        out[cells[0].split(" (")[0]] = cells
    return out


def _close(text: str, value: float) -> bool:
    """`text` is `value` printed with 4 significant figures."""
    return float(text) == pytest.approx(value, rel=5e-4, abs=1e-12)


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    folder = synthetic_folder(tmp_path_factory.mktemp("suite") / "full")
    return folder, write_suite_report(folder)


def test_every_referenced_figure_exists(full):
    folder, out = full
    names = _referenced(Path(out["report"]))
    assert {Path(f).name for f in names} == {Path(f).name for f in out["figures"]}
    kinds = {Path(f).name.split("_")[0] for f in names}
    assert kinds == {"heatmap", "pareto", "spectra", "series"}
    for f in names:
        assert (folder / f).is_file() and (folder / f).stat().st_size > 10_000


def test_table_numbers_are_the_rows_means(full):
    folder, out = full
    payload = json.loads((folder / "benchmark.json").read_text())
    text = Path(out["report"]).read_text()
    checked = 0
    for env_id in ("SPMDamper-v1", "SPMTensioner-v1", "SPMDamperTensioner-v1"):
        lines = _policy_lines(text, env_id)
        for name, cells in lines.items():
            rows = [r for r in payload["results"] if r["policy"] == name]
            score = np.array([r["score"] for r in rows])
            red = np.array([r["subharmonic_reduction"] for r in rows if r["in_tongue"]])
            assert int(cells[1]) == len(rows)
            m, s = cells[2].split(" ± ")
            assert _close(m, score.mean()) and float(s) == pytest.approx(score.std(), rel=5e-3)
            assert _close(cells[3].split(" ± ")[0], red.mean())
            assert _close(cells[5], np.mean([r["harmonic_change"] for r in rows]))
            energy = [r["actuator_energy"] for r in rows]
            if np.mean(energy) > 0:
                assert _close(cells[6], np.mean(energy))
                assert _close(cells[7], np.mean([r["actuator_energy"] / r["energy_reference"]
                                                 for r in rows]))
            assert _close(cells[8], max(r["max_tension"] for r in rows))
            assert _close(cells[9], min(r["min_tension"] for r in rows))
            assert int(cells[11]) == sum(r["termination"] != "time_limit" for r in rows)
            checked += 1
    assert checked == 7  # the sweep variants are not in the policy table


def test_paired_interval_is_a_t_interval_over_seeds():
    # two cases x two seeds; per-seed mean differences 0.1 and 0.3 -> mean 0.2,
    # half-width t(0.975, 1) * std([0.1, 0.3], ddof=1) / sqrt(2) = 12.706 * 0.1
    ref = [{"case": c, "seed": s, "score": 1.0} for c in "ab" for s in (0, 1)]
    d = {("a", 0): 0.0, ("b", 0): 0.2, ("a", 1): 0.5, ("b", 1): 0.1}
    rows = [{"case": c, "seed": s, "score": 1.0 + d[(c, s)]} for c, s in d]
    p = paired(rows, ref)
    half = stats.t.ppf(0.975, 1) * 0.1
    assert p["mean"] == pytest.approx(0.2)
    assert (p["low"], p["high"]) == pytest.approx((0.2 - half, 0.2 + half))
    assert p["wins"] == 0 and p["cases"] == 2 and p["n"] == 4
    better = [{**r, "score": 2.0 - r["score"]} for r in rows]  # mirrored: every cell won
    assert paired(better, ref)["wins"] == 2
    assert paired(better, ref)["mean"] == pytest.approx(-0.2)
    one_seed = paired([r for r in rows if r["seed"] == 0], ref)
    assert one_seed["low"] is None and one_seed["mean"] == pytest.approx(0.1)


def test_one_seed_without_series(tmp_path):
    folder = synthetic_folder(tmp_path / "one", seeds=(4,), series=False)
    out = write_suite_report(folder)
    text = Path(out["report"]).read_text()
    assert "no series.json" in text
    assert "n/a (one seed)" in text
    names = [Path(f).name for f in _referenced(Path(out["report"]))]
    assert not any(n.startswith(("spectra", "series")) for n in names)
    assert all((folder / f).is_file() for f in _referenced(Path(out["report"])))


def test_no_grid_and_a_failed_run(tmp_path):
    folder = synthetic_folder(tmp_path / "nogrid", grid=False, failed=True, series=False)
    out = write_suite_report(folder)
    text = Path(out["report"]).read_text()
    assert not any(Path(f).name.startswith("heatmap") for f in out["figures"])
    assert "No grid cells for SPMDamper-v1: no heat map" in text
    assert "**failed**" in text and "SPMTensioner-v1/detuning (**failed**)" in text
    lines = _policy_lines(text, "SPMTensioner-v1")
    payload = json.loads((folder / "benchmark.json").read_text())
    kept = [r for r in payload["results"] if r["policy"] == "SPMTensioner-v1/detuning"]
    assert int(lines["SPMTensioner-v1/detuning"][1]) == len(kept) > 0
    assert all(math.isfinite(float(c)) for c in lines["SPMTensioner-v1/detuning"][8:10])


def test_not_a_results_folder(tmp_path):
    with pytest.raises(TetherEnvError, match="no benchmark.json"):
        write_suite_report(tmp_path)
    (tmp_path / "benchmark.json").write_text(json.dumps({"results": []}))
    with pytest.raises(TetherEnvError, match="'suite'"):
        write_suite_report(tmp_path)


def test_heat_map_cells_show_the_rows_seed_means(tmp_path, monkeypatch):
    """Each grid cell of a heat-map panel reads the seed-mean reduction of its tongue rows
    (or says why it has none): the figure states the table's quantity."""
    from agents.plots import suite as plots

    folder = synthetic_folder(tmp_path / "heat")
    drawn = {}
    save = plots.save_figure

    def keep(fig, path, **kw):
        if path.name.startswith("heatmap"):
            drawn[path.name] = {ax.get_title(): sorted(t.get_text() for t in ax.texts)
                                for ax in fig.axes if ax.get_title()}
        return save(fig, path, **kw)
    monkeypatch.setattr(plots, "save_figure", keep)
    write_suite_report(folder, workers=1)  # drawn here, where the patch applies
    payload = json.loads((folder / "benchmark.json").read_text())
    grid = {c["name"] for c in payload["cases"] if c.get("omega_ratio") is not None}
    panels = drawn["heatmap_SPMDamper-v1.png"]
    assert set(panels) == {"constant", "pitch_scheduled"}  # no passive, no sweep panel
    for short, texts in panels.items():
        expected = []
        for case in sorted(grid):
            rows = [r for r in payload["results"]
                    if r["policy"] == f"SPMDamper-v1/{short}" and r["case"] == case]
            red = [r["subharmonic_reduction"] for r in rows if r["in_tongue"]]
            mark = "" if len(red) == len(rows) else "*"
            expected.append(f"{np.mean(red):.3f}{mark}" if red else "not in tongue")
        assert texts == sorted(expected)


def test_figures_drawn_in_worker_processes_match_those_drawn_here(tmp_path):
    """The report's text and figure list do not depend on where the figures are drawn."""
    from agents.plots.suite import draw_all

    here = synthetic_folder(tmp_path / "here")
    there = synthetic_folder(tmp_path / "there")
    a, b = write_suite_report(here, workers=1), write_suite_report(there, workers=2)
    assert [Path(f).name for f in a["figures"]] == [Path(f).name for f in b["figures"]]
    assert Path(a["report"]).read_text() == Path(b["report"]).read_text()
    with pytest.raises(ValueError, match="unknown figure"):
        draw_all({"x": ("savefig", ())})

"""A fresh virtual environment with the core dependencies only (`pip install REPO`, no
extras) runs every command of the README's table that needs no extra once, briefly (with
--plot where the command has it, so the matplotlib and progress-bar paths run), and the
commands of an extra exit 2 with one line naming it.

Slow: the install takes 1-2 min (pip reaches the package index) and the first runs compile
the numba kernels of the new install (about 1 min in all).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[1]
OPTIONAL = ("stable_baselines3", "torch", "capytaine", "moordyn", "hypothesis")
# Not copied into the source given to pip: VCS data, environments, build leftovers, outputs.
SKIP = shutil.ignore_patterns(".git", ".venv", "build", "dist", "*.egg-info", "__pycache__",
                              ".cache", ".pytest_cache", ".ruff_cache", "runs", "out", "*.png")

# (id, argv after the script name, files the command writes)
TETHER_ENV = [
    ("info", ["info", "spm"], []),
    ("decay", ["decay", "spm", "--duration", "10", "--plot", "decay.png"], ["decay.png"]),
    ("regular", ["regular", "spm", "--omega", "6", "--amplitude", "0.01", "--duration", "10",
                 "--plot", "regular.png"], ["regular.png"]),
    ("waves", ["waves", "--spectrum", "jonswap", "--hs", "1", "--tp", "8", "--duration", "100",
               "--seed", "1", "--plot", "waves.png"], ["waves.png"]),
    # --plot simulates the paper's test cases (the progress bar) for --duration s each
    ("stability", ["stability", "spm", "--omegas", "5:7:0.5", "--duration", "10",
                   "--plot", "stability.png"], ["stability.png"]),
    ("rao", ["rao", "spm", "--omegas", "3:9:0.5", "--plot", "rao.png"], ["rao.png"]),
    ("sweep", ["sweep", "spm", "--grid", "5:6:1", "--steepness", "0.02", "--duration", "10",
               "--plot", "sweep.png"], ["sweep.png"]),
    ("irregular", ["irregular", "spm", "--spectrum", "jonswap", "--hs", "0.05", "--tp", "1",
                   "--duration", "40", "--discard", "5", "--components", "50",
                   "--plot", "irregular.png"], ["irregular.png"]),
    ("hydro-memory", ["hydro", "memory", "spm", "--plot", "memory.png"], ["memory.png"]),
    ("envs", ["envs"], []),
    ("bench", ["bench", "--num-envs", "1,2", "--episodes", "1", "--short-episode", "0.5",
               "--episode-duration", "1", "--cartpole-envs", "8", "--memory-sizes", "1,2"], []),
    ("render", ["render", "SPMDamper-v1", "--out", "clip.gif", "--duration", "1"],
     ["clip.gif"]),
]


def strict_json(text: str) -> dict:
    """The one JSON object of `text`; NaN and Infinity are errors."""

    def refuse(token):
        raise ValueError(f"non-strict JSON constant {token}")

    payload = json.loads(text, parse_constant=refuse)
    assert isinstance(payload, dict)
    return payload


class CoreInstall:
    """A venv holding the package with its core dependencies; runs its scripts in `work`."""

    def __init__(self, venv: Path, work: Path):
        self.bin = venv / "bin"
        self.work = work
        self.env = {k: v for k, v in os.environ.items()
                    if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
        self.env["MPLBACKEND"] = "Agg"

    def run(self, script: str, *args: str, timeout: float = 180) -> subprocess.CompletedProcess:
        return subprocess.run([str(self.bin / script), *args], cwd=self.work, env=self.env,
                              capture_output=True, text=True, timeout=timeout)


def _run(cmd: list[str], cwd: Path, timeout: float) -> None:
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout[-2000:]}" \
                                 f"\n{proc.stderr[-3000:]}"


@pytest.fixture(scope="module")
def core(tmp_path_factory) -> CoreInstall:
    """`python -m venv` + `pip install <copy of the repo>` without extras."""
    root = tmp_path_factory.mktemp("fresh_install")
    source = root / "src"
    shutil.copytree(REPO, source, ignore=SKIP)
    venv = root / "venv"
    _run([sys.executable, "-m", "venv", str(venv)], root, 120)
    _run([str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", str(source)],
         root, 900)
    work = root / "work"
    work.mkdir()
    return CoreInstall(venv, work)


def test_the_install_has_no_optional_package(core):
    code = ("import importlib.util as u; "
            f"print(','.join(m for m in {OPTIONAL!r} if u.find_spec(m)))")
    proc = core.run("python", "-c", code)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == ""


@pytest.mark.parametrize("argv, files", [(a, f) for _, a, f in TETHER_ENV],
                         ids=[i for i, _, _ in TETHER_ENV])
def test_tether_env_command_runs(core, argv, files):
    proc = core.run("tether-env", *argv, "--json")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    strict_json(proc.stdout)
    for name in files:
        assert (core.work / name).stat().st_size > 0


def test_agents_benchmark_and_report_of_the_baselines(core):
    proc = core.run("tether-agents", "benchmark", "spm_damper", "--out", "bench",
                    "--episodes", "1", "--json")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    assert {"passive"} <= {r["policy"] for r in strict_json(proc.stdout)["results"]}
    proc = core.run("tether-agents", "report", "bench", "--json")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr
    assert Path(core.work / strict_json(proc.stdout)["report"]).is_file()


@pytest.mark.parametrize("script, argv, extra, package", [
    ("tether-env", ["hydro", "build", "spm", "--output", "spm.nc"], "bem", "Capytaine"),
    ("tether-env", ["render", "SPMDamper-v1", "--duration", "0.2", "--out", "clip.mp4"],
     "video", "MoviePy"),
    ("tether-agents", ["train", "spm_damper", "--out", "trained"], "train", "stable-baselines3"),
    ("tether-agents", ["run", "spm_damper", "--out", "ran"], "train", "stable-baselines3"),
], ids=["hydro-build", "render-mp4", "agents-train", "agents-run"])
def test_command_of_an_extra_names_it(core, script, argv, extra, package):
    proc = core.run(script, *argv)
    assert proc.returncode == 2
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert f"needs {package}: pip install 'tether_env[{extra}]'" in lines[0]
    assert not (core.work / argv[-1]).exists()

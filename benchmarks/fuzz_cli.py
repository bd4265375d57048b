"""Fuzz of the `tether-env` CLI with bad input: counts tracebacks, bad exit codes and hangs.

Each case runs `tether_env.cli.main.main(argv)` in a forked child of this (warm) process,
with stdout/stderr captured, an address-space limit (4 GB) and a wall-time limit
(signal.alarm; the default SIGALRM action kills the child even inside a numba loop).

    python benchmarks/fuzz_cli.py [--cases N] [--seed S] [--limit SECONDS] [--json]

Outcomes: ok (exit 0 or 2, one stderr line on 2, strict JSON on stdout for --json and 0),
traceback (an exception other than SystemExit escaped main; cause = type and innermost
tether_env frame), badexit (another exit code), hang (killed by the alarm), badjson.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import random
import resource
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from tether_env.cli.main import main
from tether_env.config.floater import BUILTIN_DIR
from tether_env.hydro.database import PACKAGED_DIR

BAD_NUMBERS = ["-1", "0", "-0", "1e9", "1e308", "nan", "inf", "-inf", "abc", "", "1e-12",
               "99999999999999999999999", "1" * 400, "0x10", "1e-6", "100000000", "3.5",
               "-1e-300", "1e400"]
BAD_NAMES = ["bogus", "", "\udcff", "FULL"]

BASE = {
    "info": ["info", "spm"],
    "decay": ["decay", "spm", "--duration", "2"],
    "regular": ["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "3"],
    "waves": ["waves", "--spectrum", "jonswap", "--hs", "0.02", "--tp", "1", "--duration",
              "20"],
    "envs": ["envs"],
    "stability": ["stability", "spm", "--omegas", "8:9:0.5"],
    "rao": ["rao", "spm", "--omegas", "5:10:1"],
    "sweep": ["sweep", "spm", "--grid", "8:9:1", "--steepness", "0.01", "--duration", "3",
              "--no-progress"],
    "irregular": ["irregular", "spm", "--spectrum", "jonswap", "--hs", "0.01", "--tp", "1",
                  "--duration", "30", "--discard", "5", "--components", "50",
                  "--no-progress"],
    "bench": ["bench", "--num-envs", "1", "--seconds", "0.2"],
    "hydro memory": ["hydro", "memory", "spm"],
    "hydro build": ["hydro", "build", "spm", "--n-omega", "-5"],
}
# options of each command that take a value, with their kind
OPTIONS = {
    "info": {"--pretension": "num"},
    "decay": {"--pretension": "num", "--pitch": "num", "--duration": "num", "--dt": "num",
              "--model": "name", "--tether": "name", "--plot": "path"},
    "regular": {"--pretension": "num", "--omega": "num", "--amplitude": "num",
                "--duration": "num", "--ramp": "num", "--seed": "num", "--dt": "num",
                "--plot": "path"},
    "waves": {"--hs": "num", "--tp": "num", "--gamma": "num", "--depth": "num",
              "--duration": "num", "--seed": "num", "--dt": "num", "--components": "num",
              "--file": "path", "--plot": "path", "--spectrum": "name"},
    "envs": {},
    "stability": {"--pretension": "num", "--omegas": "range", "--duration": "num",
                  "--seed": "num", "--dt": "num", "--onset": "range", "--plot": "path"},
    "rao": {"--pretension": "num", "--omegas": "range", "--plot": "path",
            "--radiation": "name"},
    "sweep": {"--pretension": "num", "--grid": "range", "--steepness": "num",
              "--duration": "num", "--seed": "num", "--dt": "num", "--ablations": "name",
              "--plot": "path"},
    "irregular": {"--pretension": "num", "--hs": "num", "--tp": "num", "--gamma": "num",
                  "--duration": "num", "--seed": "num", "--seeds": "num",
                  "--components": "num", "--discard": "num", "--segment": "num",
                  "--dt": "num", "--plot": "path"},
    "bench": {"--num-envs": "num", "--seconds": "num", "--seed": "num", "--envs": "name"},
    "hydro memory": {"--pretension": "num", "--band": "band", "--tol": "num",
                     "--max-order": "num", "--max-pole": "num", "--plot": "path"},
    "hydro build": {"--n-omega": "num", "--omega-max": "num", "--panel-size": "num",
                    "--output": "path"},
}
BAD_RANGES = ["0:1:0.1", "5:1:1", "1:2:0", "1:1e9:1e-9", "nan:2:1", "1,2,-3", "", ",",
              "a:b:c", "0.1:0.2:0.05", "100:200:10", "1e308:1e308:1", "1:2:3:4"]
FLOATER_FIELDS = ["draft", "mass", "pitch_inertia", "cog_height", "water_depth", "rho", "g",
                  "tether.length", "tether.pretension", "tether.axial_stiffness",
                  "tether.segments", "tether.diameter", "bem.omega_min", "bem.omega_max",
                  "bem.n_omega", "bem.database", "damping.hull_strips", "damping.model",
                  "damping.pitch_ratio", "actuators.damper_max", "sections", "name"]
BAD_VALUES = [-1, 0, 1e308, -1e308, float("nan"), float("inf"), 10**400, 10**30, "abc", None,
              [], {}, True, 1000000, 1e-300, [1, 2], "1.0"]


def bad_paths(tmp: Path) -> list[str]:
    garbage = tmp / "garbage.yaml"
    garbage.write_bytes(bytes(range(256)) * 4)
    latin = tmp / "latin1.yaml"
    latin.write_bytes((BUILTIN_DIR / "spm.yaml").read_bytes().replace(b"SPM buoy", b"SPM \xe9"))
    (tmp / "adir.png").mkdir(exist_ok=True)
    return [str(tmp / "missing.yaml"), str(tmp), str(tmp / "adir.png"), str(garbage),
            str(latin), str(tmp / "nodir" / "x.png"), os.fsdecode(b"/tmp/\xff\xfe.yaml"),
            "/dev/null", str(tmp / "ok.png")]


def mutate_yaml(rng: random.Random, tmp: Path, i: int) -> Path:
    """A floater YAML one mutation away from a built-in one."""
    base = rng.choice(["spm", "tlspar"])
    text = (BUILTIN_DIR / f"{base}.yaml").read_text()
    data = yaml.safe_load(text)
    kind = rng.choice(["drop", "value", "value", "unknown", "nest", "bytes", "bigint", "db"])
    path = tmp / f"m{i}.yaml"
    if kind == "bytes":
        raw = text.encode()
        pos = rng.randrange(len(raw))
        path.write_bytes(raw[:pos] + bytes([rng.choice([0xff, 0xc3, 0x80, 0x00])]) + raw[pos:])
        return path
    if kind == "nest":
        depth = rng.choice([50, 500, 5000])
        path.write_text(text + "\nextra: " + "[" * depth + "]" * depth + "\n")
        return path
    if kind == "bigint":
        path.write_text(text.replace("mass:", "mass: 1" + "0" * rng.choice([20, 400]) + " #", 1))
        return path
    field = rng.choice(FLOATER_FIELDS)
    node = data
    *parents, leaf = field.split(".")
    for p in parents:
        node = node[p]
    if kind == "drop":
        node.pop(leaf, None)
    elif kind == "unknown":
        node[leaf + "_x"] = 1
    elif kind == "db":
        data["bem"]["database"] = rng.choice(["tlspar.nc", "spm.nc", "missing.nc", "/dev/null",
                                              str(tmp)])
    else:
        node[leaf] = rng.choice(BAD_VALUES)
    try:
        path.write_text(yaml.safe_dump(data, allow_unicode=True))
    except (OverflowError, ValueError):
        path.write_text(text)
    return path


def mutate_db(rng: random.Random, tmp: Path, i: int) -> Path:
    """A floater YAML pointing at a mutated copy of its own database."""
    base = rng.choice(["spm", "tlspar"])
    with xr.open_dataset(PACKAGED_DIR / f"{base}.nc", engine="scipy") as h:
        ds = h.load()
    kind = rng.choice(["dropattr", "strattr", "nanattr", "rename", "nanomega", "dropvar",
                       "shortomega", "flip", "nanvalue", "dofs", "truncate", "shape"])
    attr = rng.choice(["water_depth", "draft", "cog_height", "rho", "g", "format"])
    if kind == "dropattr":
        ds.attrs.pop(attr, None)
    elif kind == "strattr":
        ds.attrs[attr] = "abc"
    elif kind == "nanattr":
        ds.attrs[attr] = float("nan")
    elif kind == "rename":
        ds = ds.rename({rng.choice(["omega", "influenced_dof", "radiating_dof", "complex"]):
                        "renamed"})
    elif kind == "nanomega":
        om = ds.omega.values.copy()
        om[rng.randrange(om.size)] = np.nan
        ds = ds.assign_coords(omega=om)
    elif kind == "dropvar":
        ds = ds.drop_vars(rng.choice(["added_mass", "radiation_damping", "diffraction_force"]))
    elif kind == "shortomega":
        ds = ds.isel(omega=slice(0, rng.choice([1, 2, 3])))
    elif kind == "flip":
        ds = ds.isel(omega=slice(None, None, -1))
    elif kind == "nanvalue":
        v = ds["added_mass"].values.copy()
        v[0, 2, 2] = np.inf
        ds["added_mass"] = (ds["added_mass"].dims, v)
    elif kind == "dofs":
        ds = ds.isel(influenced_dof=slice(0, 2))
    elif kind == "shape":
        ds["hydrostatic_stiffness"] = (("influenced_dof",), np.ones(3))
    nc = tmp / f"db{i}.nc"
    ds.to_netcdf(nc, engine="scipy")
    if kind == "truncate":
        raw = nc.read_bytes()
        nc.write_bytes(raw[: len(raw) // rng.choice([2, 10])])
    data = yaml.safe_load((BUILTIN_DIR / f"{base}.yaml").read_text())
    data["bem"]["database"] = str(nc)
    path = tmp / f"dbcfg{i}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def make_cases(rng: random.Random, tmp: Path, n: int) -> list[list[str]]:
    """`n` bad invocations: bad option values, mutated YAMLs, mutated databases."""
    paths = bad_paths(tmp)
    cases = []
    known = [
        ["regular", "spm", "--omega", "0.5", "--amplitude", "0.001", "--duration", "2"],
        ["regular", "spm", "--omega", "100", "--amplitude", "0.0001", "--duration", "2"],
        ["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--dt", "1e-12"],
        ["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "1e9"],
        ["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "1e-6"],
        ["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--seed", "-1",
         "--duration", "2"],
        ["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--pretension", "1e-6"],
        ["waves", "--spectrum", "jonswap", "--hs", "0.02", "--tp", "1", "--components",
         "100000000"],
        ["bench", "--num-envs", "100000000", "--seconds", "0.1"],
        ["hydro", "memory", "spm", "--band", "20", "1"],
        ["irregular", "spm", "--spectrum", "jonswap", "--hs", "0.01", "--tp", "1",
         "--duration", "30", "--segment", "0.001", "--components", "50", "--no-progress"],
        ["hydro", "build", "spm", "--n-omega", "-5"],
        ["decay", "spm", "--duration", "2", "--plot", str(tmp / "adir.png")],
    ]
    cases += known
    for _ in range(n // 10):
        cases.append(["info", str(mutate_yaml(rng, tmp, len(cases)))])
    for _ in range(n // 20):
        cases.append(BASE["regular"][:1] + [str(mutate_yaml(rng, tmp, len(cases)))]
                     + BASE["regular"][2:])
    for _ in range(n // 10):
        cmd = rng.choice(["info", "info", "rao", "regular", "hydro memory"])
        argv = list(BASE[cmd])
        argv[argv.index("spm")] = str(mutate_db(rng, tmp, len(cases)))
        cases.append(argv)
    while len(cases) < n:
        cmd = rng.choice(list(OPTIONS))
        argv = list(BASE[cmd])
        if not OPTIONS[cmd] or rng.random() < 0.1:
            if "spm" in argv:
                argv[argv.index("spm")] = rng.choice(paths + ["nosuch", "SPM", ""])
            else:
                argv.append(rng.choice(["--bogus", "extra", "--json=1"]))
        else:
            opt, kind = rng.choice(sorted(OPTIONS[cmd].items()))
            value = {"num": BAD_NUMBERS, "name": BAD_NAMES, "path": paths,
                     "range": BAD_RANGES, "band": BAD_NUMBERS}[kind]
            if opt in argv:
                i = argv.index(opt)
                del argv[i:i + 2]
            if kind == "band":
                argv += [opt, rng.choice(value), rng.choice(value)]
            else:
                argv += [opt, rng.choice(value)]
        if rng.random() < 0.7:
            argv.append("--json")
        cases.append(argv)
    return cases


def _cause(exc: BaseException) -> str:
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if "tether_env" in f.filename]
    where = (f"{Path(frames[-1].filename).name}:{frames[-1].name}" if frames else "?")
    return f"{type(exc).__name__} at {where}"


def run_child(argv: list[str], out_path: Path, limit: float) -> None:
    """In the forked child: run main(argv), write the outcome as JSON, exit."""
    signal.signal(signal.SIGALRM, signal.SIG_DFL)
    signal.alarm(int(max(1, limit)))
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    fd_out = os.open(out_path.with_suffix(".stdout"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    fd_err = os.open(out_path.with_suffix(".stderr"), os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    os.dup2(fd_out, 1)
    os.dup2(fd_err, 2)
    sys.stdout = open(1, "w", closefd=False)  # noqa: SIM115
    sys.stderr = open(2, "w", closefd=False, errors="backslashreplace")  # noqa: SIM115
    result = {}
    try:
        try:
            rc = main(argv)
        except SystemExit as exc:
            rc = exc.code if isinstance(exc.code, int) else 1
        result = {"rc": rc}
    except BaseException as exc:  # noqa: BLE001 - this is what is being measured
        result = {"rc": None, "cause": _cause(exc)}
        traceback.print_exc()
    sys.stdout.flush()
    sys.stderr.flush()
    out_path.write_text(json.dumps(result))
    os._exit(0)


def _strict(text: str):
    def reject(name):
        raise ValueError(name)

    return json.loads(text, parse_constant=reject)


def run_case(argv: list[str], work: Path, limit: float) -> dict:
    """Fork, run one case, classify it."""
    out = work / "result.json"
    out.unlink(missing_ok=True)
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        try:
            run_child(argv, out, limit)
        finally:
            os._exit(3)
    _, status = os.waitpid(pid, 0)
    wall = time.perf_counter() - t0
    stdout = out.with_suffix(".stdout").read_text(errors="replace")
    stderr = out.with_suffix(".stderr").read_text(errors="replace")
    row = {"argv": argv, "wall": wall, "stderr": stderr[-400:]}
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        row["outcome"] = "hang" if sig == signal.SIGALRM else "badexit"
        row["cause"] = f"signal {sig}"
        return row
    if not out.exists():
        row.update(outcome="badexit", cause="child died")
        return row
    res = json.loads(out.read_text())
    if res["rc"] is None:
        row.update(outcome="traceback", cause=res["cause"])
    elif res["rc"] not in (0, 2):
        row.update(outcome="badexit", cause=f"exit {res['rc']}")
    elif "Traceback (most recent call last)" in stderr:
        row.update(outcome="traceback", cause="traceback printed")
    elif res["rc"] == 2 and len(stderr.strip().splitlines()) != 1:
        row.update(outcome="multiline", cause="exit 2 with several stderr lines")
    elif res["rc"] == 0 and "--json" in argv:
        try:
            _strict(stdout)
            row["outcome"] = "ok"
        except ValueError:
            row.update(outcome="badjson", cause="stdout not one strict JSON object")
    else:
        row["outcome"] = "ok"
    row["rc"] = res["rc"]
    return row


def warm_up() -> None:
    """Import and load (numba cache) what the commands use, once, before forking: each
    child then starts warm. Only serial kernels run here, so no threads are forked."""
    import contextlib
    import io

    for argv in (["info", "spm"], ["rao", "spm", "--omegas", "5:6:1"],
                 ["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "1"],
                 ["waves", "--spectrum", "jonswap", "--hs", "0.02", "--tp", "1",
                  "--duration", "10"]):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            main(argv)


def main_fuzz() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--limit", type=float, default=20.0, help="seconds per case")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--show", action="store_true", help="print every failing case")
    ap.add_argument("--log", help="append one JSON line per case to this file as it runs")
    opts = ap.parse_args()
    rng = random.Random(opts.seed)
    warm_up()
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        cases = make_cases(rng, tmp, opts.cases)
        work = tmp / "work"
        work.mkdir()
        os.chdir(tmp)
        rows = []
        for i, argv in enumerate(cases):
            rows.append(run_case(argv, work, opts.limit))
            r = rows[-1]
            if opts.log:
                with open(opts.log, "a") as log:
                    log.write(json.dumps({k: r.get(k) for k in ("outcome", "cause", "wall",
                                                                "argv")}) + "\n")
            if r["outcome"] != "ok" and opts.show:
                print(f"[{i}] {r['outcome']} {r.get('cause')} :: {argv}\n   "
                      f"{r['stderr'].strip().splitlines()[-1:] }", file=sys.stderr)
    counts = collections.Counter(r["outcome"] for r in rows)
    causes = collections.Counter(r["cause"] for r in rows if r["outcome"] != "ok")
    summary = {"runs": len(rows), "outcomes": dict(counts),
               "tracebacks": counts.get("traceback", 0), "hangs": counts.get("hang", 0),
               "distinct_causes": len(causes), "causes": dict(causes.most_common()),
               "slowest": sorted(((round(r["wall"], 2), r["argv"]) for r in rows),
                                 reverse=True)[:5]}
    print(json.dumps(summary, indent=None if opts.json else 1))


if __name__ == "__main__":
    main_fuzz()

"""No traceback from bad input: a property-based fuzz of every `tether-env` command.

Each example calls `tether_env.cli.main.main(argv)` in this process and asserts: exit status
0 or 2, no traceback, one stderr line on status 2, one strict JSON object on stdout when
--json succeeded, and a bounded run time. Beside the fuzz, regression tests check that valid
input still gives the closed-form statics and finite physics.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tether_env.cli.main import main
from tether_env.config.floater import BUILTIN_DIR, load_floater
from tether_env.dynamics.budget import MAX_DURATION, check_run
from tether_env.errors import ConfigError, HydroDataError, TetherEnvError, WaveError
from tether_env.hydro import database
from tether_env.hydro.database import PACKAGED_DIR

# wall-time bound of one example: it catches hangs and unbounded runs. A valid Floquet search
# can be slow (`stability spm --omegas 8:9:0.5 --no-simulate --pretension 0.625` takes 21 s
# on an idle 2-core machine, the nominal pretension 3 s), and CI shares its cores.
SECONDS = 90.0
FUZZ = settings(max_examples=40, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])


def _reject(name):
    raise ValueError(f"{name} is not strict JSON")


def run(argv: list[str]) -> tuple[int, str, str]:
    """main(argv) in-process: (status, stdout, stderr), checked against the CLI's rules."""
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(argv)
        except SystemExit as exc:
            rc = exc.code
    wall = time.perf_counter() - t0
    stdout, stderr = out.getvalue(), err.getvalue()
    assert rc in (0, 2), f"{argv}: exit {rc}\n{stderr}"
    assert "Traceback" not in stderr, f"{argv}:\n{stderr}"
    if rc == 2:
        assert len(stderr.strip().splitlines()) == 1, f"{argv}: not one line:\n{stderr}"
    if rc == 0 and "--json" in argv:
        payload = json.loads(stdout, parse_constant=_reject)
        assert isinstance(payload, dict)
    assert wall < SECONDS, f"{argv} took {wall:.1f} s"
    return rc, stdout, stderr


def ok_json(argv: list[str]) -> dict:
    rc, out, err = run([*argv, "--json"])
    assert rc == 0, err
    return json.loads(out, parse_constant=_reject)


def error_line(argv: list[str]) -> str:
    rc, _, err = run(argv)
    assert rc == 2, f"{argv} was accepted"
    return err


# --- generated values ---------------------------------------------------------------------
NOT_NUMBERS = st.sampled_from(["nan", "inf", "-inf", "abc", "", "1e400", "0x10", "1;2", "--"])
HUGE = st.sampled_from(["1e308", "1e30", "99999999999999999999999", "1" * 400])
NEGATIVE = st.floats(max_value=0.0, allow_nan=False, allow_infinity=False).map(repr)
ANY_NUMBER = st.one_of(NOT_NUMBERS, HUGE, NEGATIVE,
                       st.floats(allow_nan=True, allow_infinity=True).map(repr),
                       st.integers(-10**30, 10**30).map(str))
BAD_DURATION = st.one_of(NOT_NUMBERS, HUGE, NEGATIVE,
                         st.floats(MAX_DURATION * 1.01, 1e300).map(repr))
BAD_COUNT = st.one_of(NOT_NUMBERS, st.sampled_from(["-1", "-5", "0", "3.5", "1e9", "1" * 400]),
                      st.integers(-10**20, -1).map(str), st.integers(10**9, 10**30).map(str))
BAD_SEED = st.one_of(NOT_NUMBERS, st.sampled_from(["-1", "3.5", "1e9", "1" * 400]),
                     st.integers(-10**20, -1).map(str), st.integers(2**63, 10**30).map(str))


@pytest.fixture(scope="module")
def paths(tmp_path_factory) -> dict:
    """Bad files and paths: missing, a directory, not UTF-8, garbage bytes, wrong suffix."""
    tmp = tmp_path_factory.mktemp("fuzz")
    garbage = tmp / "garbage.yaml"
    garbage.write_bytes(bytes(range(256)) * 8)
    latin = tmp / "latin1.yaml"
    latin.write_bytes((BUILTIN_DIR / "spm.yaml").read_bytes().replace(b"SPM buoy", b"SPM \xe9"))
    (tmp / "adir.png").mkdir()
    return {"tmp": tmp, "missing": str(tmp / "missing.yaml"), "dir": str(tmp / "adir.png"),
            "garbage": str(garbage), "latin1": str(latin), "nodir": str(tmp / "no" / "x.png"),
            "wrong_suffix": str(tmp / "plot.yaml"), "undecodable": "/tmp/\udcff\udcfe.yaml"}


PATH_KEYS = st.sampled_from(["missing", "dir", "garbage", "latin1", "nodir", "wrong_suffix",
                             "undecodable"])


# --- bad command-line arguments -----------------------------------------------------------
CHEAP = {  # command -> a quick valid invocation, and its options that take any number
    "info": (["info", "spm"], ["--pretension"]),
    "regular": (["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "3"],
                ["--omega", "--amplitude", "--pretension", "--ramp", "--pitch"]),
    "decay": (["decay", "spm", "--duration", "2"], ["--pitch", "--pretension"]),
    "waves": (["waves", "--spectrum", "jonswap", "--hs", "0.02", "--tp", "1", "--duration",
               "20", "--components", "40"], ["--hs", "--tp", "--gamma", "--depth", "--dt"]),
    "rao": (["rao", "spm", "--omegas", "5:10:1"], ["--pretension"]),
    "stability": (["stability", "spm", "--omegas", "8:9:0.5", "--no-simulate"],
                  ["--pretension"]),
    "hydro memory": (["hydro", "memory", "spm"], ["--tol", "--max-pole", "--pretension"]),
}
LONG = {  # command -> invocation, options that only take bad values here (else runs are long)
    "regular": (["regular", "spm", "--omega", "8", "--amplitude", "0.005"],
                {"--duration": BAD_DURATION, "--seed": BAD_SEED, "--dt": BAD_DURATION}),
    "decay": (["decay", "spm"], {"--duration": BAD_DURATION}),
    "sweep": (["sweep", "spm", "--grid", "8:9:1", "--steepness", "0.01", "--no-progress"],
              {"--duration": BAD_DURATION, "--seed": BAD_SEED}),
    "stability": (["stability", "spm", "--omegas", "8:9:0.5"],
                  {"--duration": BAD_DURATION, "--seed": BAD_SEED}),
    "irregular": (["irregular", "spm", "--spectrum", "jonswap", "--hs", "0.01", "--tp", "1",
                   "--no-progress"],
                  {"--duration": BAD_DURATION, "--seed": BAD_SEED, "--seeds": BAD_COUNT,
                   "--components": BAD_COUNT}),
    "waves": (["waves", "--spectrum", "jonswap", "--hs", "0.02", "--tp", "1"],
              {"--components": BAD_COUNT, "--seed": BAD_SEED, "--duration": BAD_DURATION}),
    "bench": (["bench", "--seconds", "0.1"],
              {"--num-envs": BAD_COUNT, "--seed": BAD_SEED, "--seconds": BAD_DURATION}),
    "hydro build": (["hydro", "build", "spm"],
                    {"--n-omega": BAD_COUNT, "--omega-max": st.one_of(NOT_NUMBERS, NEGATIVE),
                     "--panel-size": st.one_of(NOT_NUMBERS, NEGATIVE)}),
    "hydro drift": (["hydro", "drift", "spm"],
                    {"--n-omega": BAD_COUNT, "--omega-max": st.one_of(NOT_NUMBERS, NEGATIVE),
                     "--panel-size": st.one_of(NOT_NUMBERS, NEGATIVE)}),
    "hydro memory": (["hydro", "memory", "spm"], {"--max-order": BAD_COUNT}),
}


def _with(argv: list[str], option: str, values: list[str]) -> list[str]:
    argv = list(argv)
    if option in argv:
        i = argv.index(option)
        del argv[i:i + 2]
    return [*argv, option, *values]


@FUZZ
@given(data=st.data(), json_flag=st.booleans())
def test_any_number_in_cheap_options(data, json_flag):
    name = data.draw(st.sampled_from(sorted(CHEAP)), label="command")
    base, options = CHEAP[name]
    option = data.draw(st.sampled_from(options), label="option")
    argv = _with(base, option, [data.draw(ANY_NUMBER, label="value")])
    run(argv + (["--json"] if json_flag else []))


@FUZZ
@given(data=st.data())
def test_bad_sizes_and_counts_are_refused(data):
    name = data.draw(st.sampled_from(sorted(LONG)), label="command")
    base, options = LONG[name]
    option = data.draw(st.sampled_from(sorted(options)), label="option")
    argv = _with(base, option, [data.draw(options[option], label="value")])
    error_line([*argv, "--json"])


@settings(max_examples=15, deadline=None, derandomize=True)
@given(data=st.data())
def test_bad_ranges_and_bands(data):
    value = data.draw(st.sampled_from(["0:1:0.1", "5:1:1", "1:2:0", "1:1e9:1e-9", "nan:2:1",
                                       "1,2,-3", "", ",", "a:b:c", "0.1:0.2:0.05",
                                       "100:200:10", "1e308:1e308:1", "1:2:3:4"]))
    argv = data.draw(st.sampled_from([
        ["rao", "spm", "--omegas", value],
        ["stability", "spm", "--no-simulate", "--omegas", value],
        ["sweep", "spm", "--steepness", "0.01", "--duration", "3", "--no-progress", "--grid",
         value],
        ["hydro", "memory", "spm", "--band", *(value.split(":")[:2] + ["x", "y"])[:2]],
    ]))
    run([*argv, "--json"])


@settings(max_examples=20, deadline=None, derandomize=True)
@given(key=PATH_KEYS, where=st.sampled_from(["floater", "plot", "file"]))
def test_bad_paths(paths, key, where):
    path = paths[key]
    if where == "floater":
        argv = ["info", path]
    elif where == "plot":
        argv = ["decay", "spm", "--duration", "1", "--plot", path]
    else:
        argv = ["waves", "--spectrum", "table", "--file", path, "--duration", "10"]
    error_line(argv)


# --- mutated floater YAML -----------------------------------------------------------------
FIELDS = ["draft", "mass", "pitch_inertia", "cog_height", "water_depth", "rho", "g",
          "tether.length", "tether.pretension", "tether.axial_stiffness", "tether.segments",
          "tether.diameter", "bem.omega_min", "bem.omega_max", "bem.n_omega", "bem.database",
          "damping.hull_strips", "damping.model", "damping.pitch_ratio",
          "actuators.damper_max", "sections", "name", "tether", "bem"]
BAD_YAML_VALUES = st.one_of(
    st.sampled_from([-1, 0, 1e308, -1e308, math.nan, math.inf, 10**400, 10**30, "abc", None,
                     [], {}, True, 1_000_000, 1e-300, [1, 2], "1.0", {"a": 1}]),
    st.floats(), st.integers(-10**40, 10**40), st.text(max_size=5))


def _floater_data(base: str) -> dict:
    return yaml.safe_load((BUILTIN_DIR / f"{base}.yaml").read_text())


@FUZZ
@given(data=st.data(), base=st.sampled_from(["spm", "tlspar"]),
       kind=st.sampled_from(["drop", "value", "unknown", "nest", "bytes", "bigint", "db"]))
def test_mutated_floater_yaml(paths, data, base, kind):
    text = (BUILTIN_DIR / f"{base}.yaml").read_text()
    path = paths["tmp"] / f"mutated_{base}.yaml"
    if kind == "bytes":
        raw = text.encode()
        pos = data.draw(st.integers(0, len(raw) - 1))
        bad = data.draw(st.sampled_from([b"\xff", b"\xc3", b"\x80", b"\x00", b"\xe9\xe9"]))
        path.write_bytes(raw[:pos] + bad + raw[pos:])
    elif kind == "nest":
        depth = data.draw(st.sampled_from([20, 200, 2000, 20000]))
        path.write_text(text + "\nextra: " + "[" * depth + "]" * depth + "\n")
    elif kind == "bigint":
        digits = data.draw(st.sampled_from([20, 308, 400, 5000]))
        path.write_text(text.replace("mass:", f"mass: 1{'0' * digits} #", 1))
    else:
        cfg = _floater_data(base)
        node, (*parents, leaf) = cfg, data.draw(st.sampled_from(FIELDS)).split(".")
        for p in parents:
            node = node[p]
        if kind == "drop":
            node.pop(leaf, None)
        elif kind == "unknown":
            node[leaf + "_extra"] = 1
        elif kind == "db":
            cfg["bem"]["database"] = data.draw(st.sampled_from(
                ["tlspar.nc" if base == "spm" else "spm.nc", "missing.nc", "/dev/null",
                 str(paths["tmp"]), paths["garbage"]]))
        else:
            node[leaf] = data.draw(BAD_YAML_VALUES)
        path.write_text(yaml.safe_dump(cfg, allow_unicode=True))
    command = data.draw(st.sampled_from([["info"], ["regular", "--omega", "8", "--amplitude",
                                                    "0.003", "--duration", "2"]]))
    run([command[0], str(path), *command[1:], "--json"])


# --- mutated hydro databases ----------------------------------------------------------------
DB_KINDS = ["dropattr", "strattr", "nanattr", "negattr", "rename", "nanomega", "dropvar",
            "shortomega", "flip", "infvalue", "dofs", "shape", "truncate", "empty"]


def _mutated_db(ds: xr.Dataset, kind: str, data) -> xr.Dataset:
    attr = data.draw(st.sampled_from(["water_depth", "draft", "cog_height", "rho", "g"]))
    if kind == "dropattr":
        ds.attrs.pop(attr)
    elif kind == "strattr":
        ds.attrs[attr] = "abc"
    elif kind == "nanattr":
        ds.attrs[attr] = math.nan
    elif kind == "negattr":
        ds.attrs[attr] = -1.0
    elif kind == "rename":
        dim = data.draw(st.sampled_from(["omega", "influenced_dof", "radiating_dof", "complex"]))
        ds = ds.rename({dim: "renamed"})
    elif kind == "nanomega":
        omega = ds.omega.values.copy()
        omega[data.draw(st.integers(0, omega.size - 1))] = math.nan
        ds = ds.assign_coords(omega=omega)
    elif kind == "dropvar":
        ds = ds.drop_vars(data.draw(st.sampled_from(sorted(ds.data_vars))))
    elif kind == "shortomega":
        ds = ds.isel(omega=slice(0, data.draw(st.integers(1, 3))))
    elif kind == "flip":
        ds = ds.isel(omega=slice(None, None, -1))
    elif kind == "infvalue":
        name = data.draw(st.sampled_from(sorted(ds.data_vars)))
        values = ds[name].values.copy()
        values.flat[0] = math.inf
        ds[name] = (ds[name].dims, values)
    elif kind == "dofs":
        ds = ds.isel(influenced_dof=slice(0, 2))
    elif kind == "shape":
        ds["hydrostatic_stiffness"] = (("influenced_dof",), np.ones(3))
    return ds


@FUZZ
@given(data=st.data(), base=st.sampled_from(["spm", "tlspar"]), kind=st.sampled_from(DB_KINDS))
def test_mutated_hydro_database(paths, data, base, kind):
    with xr.open_dataset(PACKAGED_DIR / f"{base}.nc", engine="scipy") as handle:
        ds = _mutated_db(handle.load(), kind, data)
    nc = paths["tmp"] / f"mutated_{base}.nc"
    ds.to_netcdf(nc, engine="scipy")
    if kind == "truncate":
        nc.write_bytes(nc.read_bytes()[: data.draw(st.integers(0, 2000))])
    elif kind == "empty":
        nc.write_bytes(b"")
    cfg = _floater_data(base)
    cfg["bem"]["database"] = str(nc)
    path = paths["tmp"] / f"db_{base}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    argv = data.draw(st.sampled_from([["info", str(path)], ["rao", str(path)],
                                      ["hydro", "memory", str(path)]]))
    rc, _, err = run([*argv, "--json"])
    if kind not in ("flip",):  # every other mutation breaks the database
        assert rc == 2 and str(nc) in err, err


# --- the known faults of issue 10, and what valid input still gives ------------------------
@pytest.mark.parametrize("argv, words", [
    (["regular", "spm", "--omega", "0.5", "--amplitude", "0.001"], "band"),
    (["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--dt", "1e-12"], "--dt"),
    (["irregular", "spm", "--spectrum", "jonswap", "--hs", "0.01", "--tp", "1", "--duration",
      "30", "--dt", "1e-6", "--no-progress"], "default step"),
    (["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "1e9"], "20000"),
    (["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "1e-6"],
     "shorter than one"),
    (["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--seed", "-1"], "--seed"),
    (["info", "spm", "--pretension", "1e-6"], "--pretension"),
    (["waves", "--spectrum", "jonswap", "--hs", "0.02", "--tp", "1", "--components",
      "100000000"], "100000"),
    (["bench", "--num-envs", "100000000"], "65536"),
    (["hydro", "memory", "spm", "--band", "20", "1"], "LO < HI"),
    (["hydro", "build", "spm", "--n-omega", "-5"], "--n-omega"),
    (["hydro", "build", "spm", "--panel-size", "1e-6"], "panels"),
    (["hydro", "build", "spm", "--output", "/tmp"], "directory"),
    (["hydro", "memory", "spm", "--band", "1", "1.001"], "fewer than 3"),
    (["irregular", "spm", "--spectrum", "jonswap", "--hs", "0.01", "--tp", "1", "--duration",
      "40", "--discard", "5", "--components", "40", "--segment", "0.001", "--no-progress"],
     "--segment"),
    (["sweep", "spm", "--grid", "0.3:0.6:0.1", "--steepness", "0.001", "--duration", "3",
      "--no-progress"], "band"),
])
def test_known_faults_exit_2_naming_the_cause(argv, words):
    assert words in error_line(argv)


def test_plot_directory_is_refused_before_the_run(paths):
    err = error_line(["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--plot",
                      paths["dir"]])
    assert "directory" in err
    assert not Path(paths["dir"] + ".png").exists()


def test_foreign_database_names_both_values(floater_yaml):
    path = floater_yaml("spm", bem__database="tlspar.nc")
    with pytest.raises(HydroDataError, match=r"draft 1\.09 m against 0\.15 m"):
        database.load_for(load_floater(path))
    assert "tlspar.nc" in error_line(["info", str(path)])


def test_pretension_variants_keep_their_database():
    spm = load_floater("spm")
    for fraction in (0.7, 0.85, 1.15, 1.3):  # the environments draw 0.85-1.15
        variant = spm.with_pretension(fraction * spm.tether.pretension)
        database.load_for(variant)


def test_tiny_pretension_blames_the_option_not_the_yaml():
    with pytest.raises(ConfigError, match="--pretension") as info:
        load_floater("spm").with_pretension(1e-6)
    assert "spm.yaml" not in str(info.value)


def test_library_errors_are_tether_env_errors(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"name: \xff\n")
    with pytest.raises(ConfigError, match="UTF-8"):
        load_floater(bad)
    deep = tmp_path / "deep.yaml"
    deep.write_text("a: " + "[" * 20000 + "]" * 20000)
    with pytest.raises(ConfigError, match="nested"):
        load_floater(deep)
    with pytest.raises(ConfigError, match="steps"):
        check_run(150.0, 1e-12)
    from tether_env.waves.synthesis import check_components

    with pytest.raises(WaveError, match="100000"):
        check_components(10**8)
    assert issubclass(HydroDataError, TetherEnvError)


def test_regular_band_edge_agrees_with_rao():
    db = database.load_for(load_floater("spm"))
    lo = float(db.omega[0])
    assert ok_json(["rao", "spm", "--omegas", f"{lo!r},{2 * lo!r}"])["omega"][0] == lo
    out = ok_json(["regular", "spm", "--omega", repr(lo), "--amplitude", "0.001",
                   "--duration", "30", "--model", "lmnc", "--tether", "rigid"])
    assert out["channels"]["pitch"]["harmonic"] > 0
    below = repr(lo * 0.99)
    assert "band" in error_line(["rao", "spm", "--omegas", f"{below},{lo!r}"])
    assert "band" in error_line(["regular", "spm", "--omega", below, "--amplitude", "0.001"])


@pytest.mark.parametrize("name", ["spm", "tlspar"])
def test_info_still_gives_the_closed_form_statics(name):
    """A single cylinder at the waterline: V = pi D^2/4 d, KB = d/2, BM = D^2/(16 d)."""
    cfg = _floater_data(name)
    out = ok_json(["info", name])
    top = cfg["sections"][-1]["diameter"]  # the waterline section of both floaters
    draft, rho, g = cfg["draft"], cfg.get("rho", 1000.0), cfg.get("g", 9.81)
    assert out["waterplane_area"] == pytest.approx(math.pi * top**2 / 4, rel=1e-12)
    assert out["buoyancy"] == pytest.approx(rho * g * out["displacement"], rel=1e-12)
    assert out["pretension"] == cfg["tether"]["pretension"]
    assert out["water_depth"] == cfg["water_depth"]
    if len(cfg["sections"]) == 1:
        assert out["displacement"] == pytest.approx(math.pi * top**2 / 4 * draft, rel=1e-12)
        assert out["gm0"] == pytest.approx(draft / 2 + top**2 / (16 * draft)
                                           - cfg["cog_height"], rel=1e-12)
    assert all(math.isfinite(v) and v > 0 for v in out["natural_frequencies"].values())


def test_valid_commands_still_succeed_with_finite_physics():
    reg = ok_json(["regular", "spm", "--omega", "8", "--amplitude", "0.005", "--duration", "20"])
    assert all(math.isfinite(c["harmonic"]) for c in reg["channels"].values())
    assert reg["channels"]["pitch"]["harmonic"] > 0
    waves = ok_json(["waves", "--spectrum", "jonswap", "--hs", "0.02", "--tp", "1",
                     "--duration", "200", "--components", "100"])
    assert waves["hs_spectrum"] == 0.02
    assert 0.015 < waves["hs_series"] < 0.025
    assert ok_json(["envs"])["envs"]


@pytest.mark.parametrize("changes, words", [
    ({"tether__axial_stiffness": 1e308}, "out of range"),
    ({"damping__pitch_ratio": 1e3}, "fraction of critical"),
    ({"pitch_inertia": 1e30}, "pitch_inertia"),
    ({"pitch_inertia": 1e-300}, "pitch_inertia"),
    ({"tether__segments": 1_000_000}, "at most 1000"),
    ({"bem__n_omega": 10**12}, "out of range"),
])
def test_absurd_yaml_numbers_are_config_errors(floater_yaml, changes, words):
    path = floater_yaml("spm", **changes)
    with pytest.raises(ConfigError, match=words):
        load_floater(path)
    assert str(path) in error_line(["info", str(path)])

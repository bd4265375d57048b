"""`tether-env waves`: JSON contract, plot, and exit status 2 with a one-line message."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from tether_env.cli.main import main


def run_json(capsys, *argv):
    assert main(["waves", *argv, "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    return json.loads(out, parse_constant=lambda c: pytest.fail(f"non-strict JSON {c}"))


def test_jonswap_json_contract(capsys):
    out = run_json(capsys, "--spectrum", "jonswap", "--hs", "0.05", "--tp", "1.2",
                   "--gamma", "3.3", "--duration", "1800", "--seed", "3")
    for key in ("hs_series", "tp_series", "hs_spectrum", "tp_spectrum", "duration", "dt",
                "n_components", "seed", "depth", "breaking_ratio", "units"):
        assert key in out
    for key in ("hs_series", "tp_series", "hs_spectrum", "tp_spectrum", "duration", "dt",
                "depth", "breaking_ratio"):
        assert key in out["units"]
    assert out["hs_series"] == pytest.approx(0.05, rel=0.03)
    assert out["tp_series"] == pytest.approx(1.2, rel=0.05)
    assert out["hs_spectrum"] == pytest.approx(0.05) and out["tp_spectrum"] == pytest.approx(1.2)
    assert out["depth"] is None and out["seed"] == 3 and out["n_components"] == 200
    assert out["duration"] == pytest.approx(1800.0)
    # breaking ratio, by hand: deep water, 2 Hs / (0.142 g Tp^2 / 2 pi)
    assert out["breaking_ratio"] == pytest.approx(2 * 0.05 / (0.142 * 9.81 * 1.44 / 2 / np.pi))


def test_seed_changes_the_record(capsys):
    args = ("--spectrum", "pm", "--hs", "0.05", "--tp", "1.2", "--duration", "300")
    a = run_json(capsys, *args, "--seed", "1")
    b = run_json(capsys, *args, "--seed", "1")
    c = run_json(capsys, *args, "--seed", "2")
    assert a == b and a["hs_series"] != c["hs_series"]


def test_bretschneider_t1_regular_and_depth(capsys):
    br = run_json(capsys, "--spectrum", "bretschneider", "--hs", "0.04", "--t1", "1.0",
                  "--duration", "600", "--depth", "0.42")
    assert br["tp_spectrum"] == pytest.approx(1.2957, rel=1e-4)
    assert br["t1_spectrum"] == pytest.approx(1.0, rel=1e-4)
    assert br["depth"] == 0.42
    reg = run_json(capsys, "--spectrum", "regular", "--hs", "0.04", "--tp", "0.7",
                   "--duration", "100", "--depth", "0.42")
    assert reg["n_components"] == 1
    assert reg["hs_series"] == pytest.approx(0.04, rel=0.01)
    assert reg["tp_series"] == pytest.approx(0.7, rel=0.005)


def test_record_replay(capsys, tmp_path):
    dt = 0.05
    t = np.arange(4001) * dt
    eta = 0.01 * np.cos(2 * np.pi * t / 1.1) + 0.003 * np.cos(2 * np.pi * t / 0.8 + 1)
    path = tmp_path / "rec.csv"
    path.write_text("t,eta\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in
                                         zip(t, eta, strict=True)))
    out = run_json(capsys, "--spectrum", "record", "--file", str(path), "--depth", "0.42")
    assert out["hs_series"] == pytest.approx(4 * np.std(eta), rel=1e-9)
    assert out["tp_series"] == pytest.approx(1.1, rel=0.01)
    assert out["dt"] == pytest.approx(dt)


def test_table_spectrum(capsys, tmp_path):
    w = np.linspace(2.0, 30.0, 400)
    wp = 2 * np.pi / 1.2
    s = 5 / 16 * 0.05**2 * wp**4 * w**-5 * np.exp(-1.25 * (wp / w) ** 4)
    path = tmp_path / "spec.csv"
    path.write_text("omega,S\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in
                                           zip(w, s, strict=True)))
    out = run_json(capsys, "--spectrum", "table", "--file", str(path), "--duration", "900")
    assert out["hs_spectrum"] == pytest.approx(0.05, rel=1e-3)
    assert out["hs_series"] == pytest.approx(0.05, rel=0.03)


def test_plot_is_a_png(capsys, tmp_path):
    png = tmp_path / "sea.png"
    assert main(["waves", "--spectrum", "jonswap", "--hs", "0.05", "--tp", "1.2",
                 "--duration", "200", "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "Hs" in capsys.readouterr().out


def _fails(capsys, argv, words):
    try:
        code = main(["waves", *argv])
    except SystemExit as exc:  # argparse errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("tether-env: error:") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


@pytest.mark.parametrize("argv, words", [
    (["--spectrum", "jonswap", "--hs", "-0.1", "--tp", "1.2"], ["--hs"]),
    (["--spectrum", "jonswap", "--hs", "0.05", "--tp", "0"], ["--tp", "positive"]),
    (["--spectrum", "jonswap", "--hs", "0.05", "--tp", "-2"], ["--tp"]),
    (["--spectrum", "sine", "--hs", "0.05", "--tp", "1"], ["--spectrum", "sine"]),
    (["--spectrum", "table"], ["--file"]),
    (["--spectrum", "record"], ["--file"]),
    (["--spectrum", "jonswap", "--tp", "1.2"], ["--hs"]),
    (["--spectrum", "pm", "--hs", "0.05", "--tp", "1.2", "--gamma", "2"], ["--gamma"]),
    (["--spectrum", "jonswap", "--hs", "0.05", "--tp", "1.2", "--gamma", "40"], ["gamma"]),
    (["--spectrum", "jonswap", "--hs", "0.3", "--tp", "1.2", "--depth", "0.42"],
     ["exceeds the breaking limit", "0.12 m", "Tp 1.2 s", "depth 0.42 m"]),
    (["--spectrum", "regular", "--hs", "0.2", "--tp", "0.6", "--depth", "0.42"],
     ["breaking limit"]),
    (["--spectrum", "jonswap", "--hs", "0.05", "--tp", "1.2", "--dt", "0.5"], ["--dt"]),
    (["--spectrum", "jonswap", "--hs", "0.05", "--tp", "1.2", "--components", "0"],
     ["--components"]),
])
def test_bad_parameters_exit_2(capsys, argv, words):
    _fails(capsys, argv, words)


@pytest.mark.parametrize("content", ["t,eta\n0,0.1\n0.1,zz\n", "x,y\n1,2\n",
                                     "t,eta\n0,0\n0.1,0\n0.3,0\n0.4,0\n0.5,0\n0.6,0\n0.7,0\n"
                                     "0.8,0\n0.9,0\n"])
def test_malformed_record_exit_2(capsys, tmp_path, content):
    path = tmp_path / "rec.csv"
    path.write_text(content)
    _fails(capsys, ["--spectrum", "record", "--file", str(path)], [str(path)]
           if "zz" in content or "x,y" in content else ["uniformly"])


def test_missing_file_exit_2(capsys, tmp_path):
    _fails(capsys, ["--spectrum", "table", "--file", str(tmp_path / "none.csv")], ["none.csv"])


def test_console_script_stdout_is_one_json_object():
    proc = subprocess.run(
        [sys.executable, "-m", "tether_env.cli.main", "waves", "--spectrum", "jonswap",
         "--hs", "0.05", "--tp", "1.2", "--duration", "120", "--json"],
        capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert isinstance(json.loads(proc.stdout), dict)
    bad = subprocess.run(
        [sys.executable, "-m", "tether_env.cli.main", "waves", "--spectrum", "jonswap",
         "--hs", "0.3", "--tp", "1.2", "--depth", "0.42"],
        capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.count("\n") == 1 and "breaking limit" in bad.stderr

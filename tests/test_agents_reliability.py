"""Agents under faults: interrupted and resumed training, reruns of the benchmark, checkpoints
with their own statistics, corrupt pickles and malformed report inputs."""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest
import yaml

from agents.benchmark import RESULTS
from agents.cli import main
from agents.config import load_config
from tether_env.errors import ConfigError

pytest.importorskip("stable_baselines3")

TINY = {"env_id": "tether_env:SPMDamper-v1", "env": {"episode_duration": 2.0},
        "n_envs": 4, "total_timesteps": 2048, "seed": 3, "checkpoint_every": 512,
        "ppo": {"n_steps": 64, "batch_size": 128, "n_epochs": 2, "net_arch": [16, 16]},
        "benchmark": {"first_seed": 500, "episodes": 2, "representative": 1},
        "validation": {"evaluations": 0}}
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}


def _yaml(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


def _start(*args):
    return subprocess.Popen([sys.executable, "-m", "agents.cli", *args], env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _kill_when(proc, marker: str, timeout: float = 120) -> str:
    """SIGTERM `proc` once `marker` appears on its stderr; its whole stderr."""
    lines, t0 = [], time.monotonic()
    for line in proc.stderr:
        lines.append(line)
        if marker in line:
            proc.send_signal(signal.SIGTERM)
            break
        assert time.monotonic() - t0 < timeout, "".join(lines)
    rest = proc.communicate(timeout=timeout)[1]
    return "".join(lines) + rest


def _log(out):
    with open(out / "train_log.csv", newline="") as f:
        return [int(r["timesteps"]) for r in csv.DictReader(f)]


def test_sigterm_checkpoints_and_resume_continues_the_log(tmp_path):
    cfg = _yaml(tmp_path / "tiny.yaml", {**TINY, "total_timesteps": 20_000,
                                         "checkpoint_every": 100_000})
    out = tmp_path / "run"
    proc = _start("train", str(cfg), "--out", str(out))
    err = _kill_when(proc, "train:  10.0%")  # the progress line, after 2,000 steps
    assert proc.returncode == 143, err
    assert err.strip().splitlines()[-1].startswith("tether-agents: interrupted by SIGTERM")
    assert "Traceback" not in err
    (ckpt,) = (out / "checkpoints").glob("model_*.zip")
    step = int(ckpt.stem.split("_")[1])
    side = json.loads(ckpt.with_suffix(".json").read_text())
    assert side["timesteps"] == step and side["normalize"]
    assert (out / "checkpoints" / f"vecnormalize_{step}.pkl").is_file()
    before = _log(out)
    assert before and before[-1] <= step

    # without --resume an existing run is refused; with it, training continues to the end
    assert main(["train", str(cfg), "--out", str(out), "--timesteps", "2048"]) == 2
    assert main(["train", str(cfg), "--out", str(out), "--timesteps", "4096",
                 "--resume"]) == 0
    after = _log(out)
    assert after[:len(before)] == before  # the log was appended to, not truncated
    assert after == sorted(after) and len(set(after)) == len(after)
    assert after[-1] >= 4096 and after[len(before)] > step
    final = json.loads((out / "model.json").read_text())
    assert final["timesteps"] == after[-1]


def test_finished_benchmark_survives_a_rerun_killed_by_sigterm(tmp_path):
    cfg = _yaml(tmp_path / "tiny.yaml", TINY)
    out = tmp_path / "bench"
    assert main(["benchmark", str(cfg), "--out", str(out)]) == 0
    finished = json.loads((out / RESULTS).read_text())
    changed = _yaml(tmp_path / "changed.yaml", {**TINY, "env": {"episode_duration": 2.5}})
    proc = _start("benchmark", str(changed), "--out", str(out))
    err = _kill_when(proc, "benchmark: passive on")
    assert proc.returncode == -signal.SIGTERM, err
    assert "recomputed: env_settings changed" in err
    now = json.loads((out / RESULTS).read_text())
    stored = now["results"] + now["kept_cells"]
    for old in finished["results"]:  # every finished cell is still on disk
        same = [e for e in stored if e["policy"] == old["policy"]
                and e["fingerprint"] == old["fingerprint"]]
        assert same and same[0]["episodes"] == old["episodes"]


def test_rerun_reuses_matching_cells_and_gives_the_same_results(tmp_path, capsys):
    from agents.baselines import Passive, PitchScheduledDamper
    from agents.benchmark import run_benchmark

    cfg = load_config(_yaml(tmp_path / "tiny.yaml", TINY))
    policies = [("passive", Passive()), ("pitch_scheduled", PitchScheduledDamper())]
    first = run_benchmark(cfg, tmp_path / "a", policies=policies)
    again = run_benchmark(cfg, tmp_path / "a", policies=policies)
    fresh = run_benchmark(cfg.with_episodes(1), tmp_path / "b", policies=policies)
    partial = run_benchmark(cfg, tmp_path / "b", policies=policies)  # 1 reused, 1 computed
    for a, b, c in zip(first["results"], again["results"], partial["results"], strict=True):
        assert b["reused"] == 2 and c["reused"] == 1
        assert a["episodes"] == b["episodes"] == c["episodes"]
        assert a["series"] == b["series"] == c["series"]
    assert fresh["results"][0]["episodes"][0] == first["results"][0]["episodes"][0]


def _trained(tmp_path):
    out = tmp_path / "run"
    cfg = _yaml(tmp_path / "tiny.yaml", {**TINY, "total_timesteps": 1024})
    assert main(["train", str(cfg), "--out", str(out)]) == 0
    return cfg, out


def test_a_checkpoint_is_benchmarked_with_its_own_statistics(tmp_path, capsys):
    from agents.ppo_policy import PPOPolicy

    cfg, out = _trained(tmp_path)
    ckpt = out / "checkpoints" / "model_512.zip"
    policy = PPOPolicy.from_path(ckpt)
    assert policy.stats_path == out / "checkpoints" / "vecnormalize_512.pkl"
    assert PPOPolicy.from_path(out / "model.zip").stats_path == out / "vecnormalize.pkl"
    capsys.readouterr()
    assert main(["benchmark", str(cfg), "--out", str(tmp_path / "b"), "--model", str(ckpt),
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["results"][-1]["policy"] == "ppo"
    (out / "checkpoints" / "vecnormalize_512.pkl").unlink()  # trained normalised: required
    assert main(["benchmark", str(cfg), "--out", str(tmp_path / "b"), "--model",
                 str(ckpt)]) == 2
    err = capsys.readouterr().err
    assert "vecnormalize_512.pkl" in err and "missing" in err


@pytest.mark.parametrize("damage", ["truncate", "garbage", "not_zip", "foreign_pickle"])
def test_corrupt_model_files_exit_2_with_one_line(tmp_path, capsys, damage):
    import pickle

    cfg, out = _trained(tmp_path)
    stats, model = out / "vecnormalize.pkl", out / "model.zip"
    if damage == "truncate":
        stats.write_bytes(stats.read_bytes()[:200])
    elif damage == "garbage":
        stats.write_bytes(b"\x80\x04garbage" * 10)
    elif damage == "foreign_pickle":
        stats.write_bytes(pickle.dumps({"obs_rms": 1}))
    else:
        model.write_bytes(b"PK not really a zip")
    capsys.readouterr()
    assert main(["benchmark", str(cfg), "--out", str(tmp_path / "b"), "--model",
                 str(model)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err.split("tether-agents: error:")[-1]
    assert str(model if damage == "not_zip" else stats) in err


@pytest.mark.parametrize("change, names", [
    ({"seed": -1}, "'seed' must lie in [0, 4294967295]"),
    ({"n_envs": 1e9}, "'n_envs' must be an integer in [1, 65536]"),
    ({"n_envs": 10**9}, "'n_envs' must lie in [1, 65536]"),
    ({"ppo": {**TINY["ppo"], "log_std_init": 1e308}}, "'ppo.log_std_init' must lie in"),
    ({"total_timesteps": 10**30}, "'total_timesteps' = "),
    ({"ppo": {**TINY["ppo"], "learning_rate": float("nan")}}, "'ppo.learning_rate'"),
    ({"ppo": {**TINY["ppo"], "batch_size": 100}}, "must divide n_steps * n_envs = 256"),
    ({"env": {"control_dt": 1000.0}}, "env.control_dt must be at most 10"),
    ({"env": {"episode_duration": 2.0, "control_dt": 4.0}}, "control steps"),
    ({"benchmark": {"episodes": 10**6}}, "'benchmark.episodes' must lie in [1, 65536]"),
])
def test_bad_agent_values_name_the_key_the_file_and_the_bound(tmp_path, change, names):
    path = _yaml(tmp_path / "bad.yaml", {**TINY, **change})
    with pytest.raises(ConfigError) as err:
        load_config(path)
    assert names in str(err.value) and str(path) in str(err.value)


def test_large_but_real_configs_are_accepted(tmp_path):
    cfg = load_config(_yaml(tmp_path / "big.yaml", {
        **TINY, "n_envs": 4096, "ppo": {**TINY["ppo"], "n_steps": 512, "batch_size": 4096},
        "env": {"episode_duration": 1e4}}))
    assert cfg.n_envs == 4096 and cfg.env["episode_duration"] == 1e4


def test_non_utf8_config_is_a_config_error(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes("env_id: tether_env:SPMDamper-v1  # é\n".encode("latin-1"))
    with pytest.raises(ConfigError, match="not UTF-8"):
        load_config(path)


@pytest.mark.parametrize("file, content", [
    (RESULTS, b"\xff\xfe{}"), (RESULTS, b'{"results": [{"policy": "passive"'),
    (RESULTS, b'{"config": {}, "results": []}'), (RESULTS, b"[]"),
    ("train_log.csv", b"timesteps,episodes,mean_return,mean_return_last100,wall_time_s\n"
                      b"256,4,-0.2,-0.2,1.0\n512,8,-0."),
    ("train_log.csv", b"timesteps,episodes\n\xff\n"),
    ("train_summary.json", b'{"timesteps": "many"}'),
])
def test_malformed_report_inputs_exit_2_naming_the_file(one_benchmark, tmp_path, capsys, file,
                                                         content):
    out = tmp_path / "b"
    shutil.copytree(one_benchmark, out)
    (out / file).write_bytes(content)
    capsys.readouterr()
    assert main(["report", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("tether-agents: error:") and "\n" not in err and file in err


@pytest.fixture(scope="module")
def one_benchmark(tmp_path_factory):
    """A finished one-episode baseline benchmark (never modified: tests copy it)."""
    tmp = tmp_path_factory.mktemp("one")
    cfg = _yaml(tmp / "tiny.yaml", {**TINY, "benchmark": {**TINY["benchmark"], "episodes": 1,
                                                         "representative": 0}})
    assert main(["benchmark", str(cfg), "--out", str(tmp / "b")]) == 0
    return tmp / "b"

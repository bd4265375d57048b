"""Agents: config validation, batched baselines, PPO training, benchmark, report and CLI."""

import csv
import json
import math

import numpy as np
import pytest
import yaml

from agents.baselines import ConstantDamper, Passive, PitchScheduledDamper
from agents.benchmark import RESULTS, baseline_policies, run_benchmark
from agents.cli import main
from agents.config import load_config
from agents.metrics import METRICS
from tether_env.errors import ConfigError

TINY = {"env_id": "tether_env:SPMDamper-v1", "env": {"episode_duration": 2.0},
        "n_envs": 4, "total_timesteps": 2048, "seed": 3, "checkpoint_every": 1024,
        "ppo": {"n_steps": 64, "batch_size": 128, "n_epochs": 2, "net_arch": [16, 16]},
        "benchmark": {"first_seed": 500, "episodes": 2, "representative": 1},
        "validation": {"evaluations": 0}}


def _write(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def tiny_yaml(tmp_path_factory):
    return _write(tmp_path_factory.mktemp("cfg") / "tiny.yaml", TINY)


@pytest.fixture(scope="module")
def trained(tiny_yaml, tmp_path_factory):
    pytest.importorskip("stable_baselines3")
    from agents.train import train

    out = tmp_path_factory.mktemp("train")
    return train(load_config(tiny_yaml), out), out


# --- config -------------------------------------------------------------------------------
@pytest.mark.parametrize("name, env_id", [("spm_damper", "tether_env:SPMDamper-v1"),
                                           ("tlspar_damper", "tether_env:TLSPARDamper-v1")])
def test_builtin_config_loads_and_names_a_registered_env(name, env_id):
    cfg = load_config(name)
    assert cfg.env_id == env_id
    assert cfg.source.endswith(f"{name}.yaml")
    assert len(cfg.eval_seeds) == cfg.benchmark.episodes == len(set(cfg.eval_seeds))
    assert (cfg.ppo.n_steps * cfg.n_envs) % cfg.ppo.batch_size == 0


@pytest.mark.parametrize("change, names", [
    ({"learning_rat": 1e-3}, "learning_rat"),
    ({"ppo": {"n_step": 8}}, "ppo.n_step"),
    ({"ppo": {"n_steps": "many"}}, "ppo.n_steps"),
    ({"env": {"episode_durtion": 3.0}}, "env.episode_durtion"),
    ({"env": {"episode_duration": "long"}}, "env.episode_duration"),
    ({"env": {"sea": {"kind": "regular"}}}, "env.sea"),
    ({"env": {"control_dt": -0.1}}, "env.control_dt"),
    ({"n_envs": 3}, "ppo.batch_size"),  # 64 * 3 is not a multiple of 128
    ({"env_id": "tether_env:Nope-v1"}, "env_id"),
    ({"benchmark": {"episodes": 2, "representative": 2}}, "benchmark.representative"),
])
def test_bad_config_names_the_key_and_the_file(tmp_path, change, names):
    data = {**TINY, **change}
    path = _write(tmp_path / "bad.yaml", data)
    with pytest.raises(ConfigError) as err:
        load_config(path)
    assert names in str(err.value) and str(path) in str(err.value)


def test_unknown_config_name():
    with pytest.raises(ConfigError) as err:
        load_config("no_such_config")
    assert all(f"{n}," in str(err.value) or f"{n})" in str(err.value)
               for n in ("spm_damper", "tlspar_damper", "spm_tensioner"))


# --- baselines on batches -------------------------------------------------------------------
@pytest.mark.parametrize("policy", [Passive(), ConstantDamper(0.3), PitchScheduledDamper()])
def test_baselines_act_on_batches_as_on_single_observations(policy):
    obs = np.random.default_rng(0).normal(0, 0.6, (7, 11)).astype(np.float32)
    policy.reset(7)  # the pitch-scheduled damper filters the pitch: it has memory
    batch = policy(obs)
    assert batch.shape == (7, 1) and batch.dtype == np.float32
    for i in range(7):
        policy.reset(1)
        single = policy(obs[i])
        assert single.shape == (1,)
        np.testing.assert_array_equal(batch[i], single)
    assert np.all(np.abs(batch) <= 1)


# --- training ----------------------------------------------------------------------------
def test_tiny_training_writes_model_checkpoints_and_log(trained):
    result, out = trained
    assert result.model_path.is_file() and result.vecnormalize_path.is_file()
    assert result.timesteps >= 2048
    checkpoints = sorted(p.name for p in (out / "checkpoints").glob("model_*.zip"))
    assert "model_1024.zip" in checkpoints and "model_2048.zip" in checkpoints
    assert (out / "checkpoints" / "vecnormalize_1024.pkl").is_file()
    with open(result.log_path) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == result.timesteps // (4 * 64)
    assert [int(r["timesteps"]) for r in rows] == sorted(int(r["timesteps"]) for r in rows)
    returns = [float(r["mean_return"]) for r in rows if r["mean_return"]]
    assert returns and all(math.isfinite(x) and x <= 0 for x in returns)
    summary = json.loads((out / "train_summary.json").read_text())
    assert summary["timesteps"] == result.timesteps and "units" in summary


def test_training_is_reproducible_with_a_fixed_seed(trained, tiny_yaml, tmp_path):
    import torch
    from stable_baselines3 import PPO

    from agents.train import train

    again = train(load_config(tiny_yaml), tmp_path)
    a = PPO.load(trained[0].model_path, device="cpu").policy.state_dict()
    b = PPO.load(again.model_path, device="cpu").policy.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)


# --- benchmark and report ------------------------------------------------------------------
def test_benchmark_all_policies_same_episodes_finite_metrics(trained, tiny_yaml):
    result, out = trained
    payload = run_benchmark(load_config(tiny_yaml), out, model_path=result.model_path)
    on_disk = json.loads((out / RESULTS).read_text())
    assert on_disk["results"][-1]["policy"] == "ppo"
    names = [r["policy"] for r in on_disk["results"]]
    assert names == ["passive", "constant_1.0", "constant_0.5", "pitch_scheduled", "ppo"]
    seeds = [[e["seed"] for e in r["episodes"]] for r in on_disk["results"]]
    assert all(s == [500, 501] for s in seeds)
    for r in on_disk["results"]:
        for e in r["episodes"]:
            for key in METRICS:
                assert math.isfinite(e[key]), (r["policy"], key)
        assert r["series"]["seed"] == 501 and len(r["series"]["pitch"]) == 40
    efforts = {r["policy"]: r["summary"]["damper_effort"]["mean"] for r in payload["results"]}
    assert efforts["passive"] == 0 and efforts["constant_1.0"] == 1
    assert efforts["constant_0.5"] == pytest.approx(0.5)
    # same seeds, same sea: the policies' episodes differ only through the damper
    eps = {r["policy"]: r["episodes"][0] for r in on_disk["results"]}
    assert eps["passive"]["sea_state"] == eps["ppo"]["sea_state"]
    assert eps["passive"]["pretension"] == eps["ppo"]["pretension"]
    for key in ("config", "git_revision", "version", "units"):
        assert key in on_disk
    assert on_disk["units"]["rms_pitch"] == "rad"


def test_automatic_representative_is_the_passive_worst_episode(tmp_path):
    data = {**TINY, "benchmark": {"first_seed": 500, "episodes": 3, "representative": -1}}
    cfg = load_config(_write(tmp_path / "auto.yaml", data))
    payload = run_benchmark(cfg, tmp_path, policies=[("passive", Passive()),
                                                     ("constant_1.0", ConstantDamper(1.0))])
    passive = payload["results"][0]
    sub = [e["subharmonic_pitch"] for e in passive["episodes"]]
    k = payload["representative"]
    assert sub[k] == max(sub)
    for r in payload["results"]:  # every policy's series is that episode, whole
        assert r["series"]["seed"] == 500 + k and len(r["series"]["pitch"]) == 40
    rerun = passive["series"]["pitch"]  # from the float32 observations; the env's metric
    # from the float64 state
    assert np.sqrt(np.mean(np.square(rerun))) == pytest.approx(
        passive["episodes"][k]["rms_pitch"], rel=1e-6)


def test_results_of_finished_policies_survive_a_failing_policy(tiny_yaml, tmp_path):
    class Broken:
        def __call__(self, obs):
            raise RuntimeError("policy exploded")

    policies = [baseline_policies()[0], ("broken", Broken())]
    with pytest.raises(RuntimeError, match="exploded"):
        run_benchmark(load_config(tiny_yaml), tmp_path, policies=policies)
    on_disk = json.loads((tmp_path / RESULTS).read_text())
    assert [r["policy"] for r in on_disk["results"]] == ["passive"]
    assert len(on_disk["results"][0]["episodes"]) == 2
    assert on_disk["failed"]["policy"] == "broken"


def test_report_writes_markdown_and_figures(trained, tiny_yaml):
    from agents.report import write_report

    result, out = trained
    if not (out / RESULTS).is_file() or "ppo" not in (out / RESULTS).read_text():
        run_benchmark(load_config(tiny_yaml), out, model_path=result.model_path)
    written = write_report(out)
    names = {p.split("/")[-1] for p in written["figures"]}
    assert names == {"training_curve.png", "metrics.png", "episode.png"}
    for name in names:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = (out / "report.md").read_text()
    assert "| ppo |" in text and "| passive |" in text and "PPO's mean return" in text
    for name in names:
        assert f"]({name})" in text


# --- CLI -----------------------------------------------------------------------------------
def _one_line_exit_2(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("tether-agents: error:") and "\n" not in err
    return err


@pytest.mark.parametrize("argv, names", [
    (["train", "no_such_config", "--out", "x"], "no_such_config"),
    (["benchmark", "spm_damper", "--out", "x", "--model", "/nonexistent/model.zip"],
     "/nonexistent/model.zip"),
    (["report", "/nonexistent/dir"], "benchmark.json"),
])
def test_cli_bad_input_exits_2_with_one_line(capsys, tmp_path, argv, names):
    argv = [a if a != "x" else str(tmp_path / "out") for a in argv]
    err = _one_line_exit_2(capsys, argv)
    assert names in err


def test_cli_unknown_yaml_key_exits_2(capsys, tmp_path):
    path = _write(tmp_path / "bad.yaml", {**TINY, "ppo": {"n_epoch": 3}})
    err = _one_line_exit_2(capsys, ["benchmark", str(path), "--out", str(tmp_path / "o")])
    assert "ppo.n_epoch" in err and str(path) in err


def test_cli_argument_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", "spm_damper", "--out", "x", "--timesteps", "zero"])
    assert exc.value.code == 2
    assert "--timesteps" in capsys.readouterr().err


def test_cli_benchmark_and_report_json(capsys, tiny_yaml, tmp_path):
    out = tmp_path / "bench"
    assert main(["benchmark", str(tiny_yaml), "--out", str(out), "--episodes", "1",
                 "--json"]) == 0
    captured = capsys.readouterr()
    payload = json.loads(captured.out)
    assert [r["policy"] for r in payload["results"]] == [n for n, _ in baseline_policies()]
    assert payload["seeds"] == [500] and payload["units"]["rms_pitch"] == "rad"
    assert "baselines only" in captured.err
    assert main(["report", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["report"].endswith("report.md") and len(report["figures"]) == 2


def test_config_benchmark_baselines_are_those_of_the_config_id():
    """A tensioner config's benchmark runs passive and that id's tuned baselines (a damper
    config keeps the damper laws), each giving one action per actuator of the id."""
    from agents.benchmark import default_policies
    from agents.policies import registry
    from tether_env.envs.settings import EnvSettings

    settings = EnvSettings(floater="tlspar", control="tensioner")
    got = default_policies(None, "TLSPARTensioner-v1", settings)
    names = [n for n, _ in got]
    assert names[0] == "passive" and set(names[1:]) == {
        n.split("/")[1] for n in registry() if n.startswith("TLSPARTensioner-v1/")} - {"passive"}
    obs = np.zeros((3, 11), np.float32)
    for _, policy in got:
        policy.reset(3)
        assert policy(obs).shape == (3, 1)
    assert [n for n, _ in default_policies(None, "SPMDamper-v1", None)] == \
        [n for n, _ in baseline_policies()]

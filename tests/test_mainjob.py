"""The main job: progress line, validation learning curve, `tether-agents run` end to end."""

import csv
import json

import numpy as np
import pytest
import yaml

from agents import score as S
from agents.progress import ProgressLine, format_eta

# A tiny suite: two TLSPAR regular-wave cells near 2 w1 whose 12-s episodes start from a
# large seed pitch, so that the passive floater's pitch near w1 passes the tongue threshold.
SUITE = {"name": "tiny", "description": "test", "seeds": [0], "episode_duration": 12,
         "initial_pitch": 0.08,
         "cases": [{"name": "t_w2_a3", "floater": "tlspar", "group": "regular_grid",
                    "sea": {"kind": "regular", "omega_ratio": 2.0, "amplitude": 0.07}},
                   {"name": "t_w2.05_a2", "floater": "tlspar", "group": "regular_grid",
                    "sea": {"kind": "regular", "omega_ratio": 2.05, "amplitude": 0.05}}]}


def _config(suite_path):
    return {"env_id": "tether_env:TLSPARDamper-v1",
            "env": {"episode_duration": 4.0, "sea": {"kind": "regular",
                                                      "omega_ratio": [1.9, 2.1],
                                                      "amplitude": [0.03, 0.07]}},
            "n_envs": 4, "total_timesteps": 2048, "seed": 5, "checkpoint_every": 1024,
            "ppo": {"n_steps": 64, "batch_size": 128, "n_epochs": 2, "net_arch": [16, 16]},
            "validation": {"suite": str(suite_path), "seeds": [11, 12], "evaluations": 2},
            "benchmark": {"suite": str(suite_path)}}


@pytest.fixture(scope="module")
def paths(tmp_path_factory):
    d = tmp_path_factory.mktemp("mainjob")
    suite = d / "tiny_suite.yaml"
    suite.write_text(yaml.safe_dump(SUITE))
    cfg = d / "tiny.yaml"
    cfg.write_text(yaml.safe_dump(_config(suite)))
    return suite, cfg


@pytest.fixture(scope="module")
def run(paths, tmp_path_factory):
    pytest.importorskip("stable_baselines3")
    import contextlib
    import io

    from agents.cli import main

    out = tmp_path_factory.mktemp("run")
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["run", str(paths[1]), "--out", str(out), "--json"])
    return code, json.loads(stdout.getvalue()), stderr.getvalue(), out


# --- progress line -------------------------------------------------------------------------
class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_progress_lines_every_ten_percent_with_eta_from_the_rate():
    clock, text = Clock(), []
    line = ProgressLine("train", 1000, text.append, tty=False, clock=clock)
    for done in range(0, 1001, 25):  # 25 units per 0.5 s: 50 units/s
        clock.t = done / 50
        line.update(done)
    line.close()
    assert len(text) == 11 and all(t.endswith("\n") and "\r" not in t for t in text)
    assert text[0].startswith("train:   0.0% (0/1,000)") and "ETA ?" in text[0]
    # at 500 of 1000 after 10 s: 500 units left at 50 units/s
    assert text[5] == "train:  50.0% (500/1,000), ETA 10s\n"
    assert text[-1] == "train: 100.0% (1,000/1,000), ETA 0s\n"


def test_progress_on_a_tty_rewrites_one_line_and_keeps_the_note():
    clock, text = Clock(), []
    line = ProgressLine("train", 200, text.append, tty=True, clock=clock)
    clock.t = 30.0
    line.update(50, note="validation score 0.5")
    clock.t = 60.0
    line.update(100)
    line.close()
    assert all(t.startswith("\r") for t in text[:-1]) and text[-1] == "\n"
    # 100 done in 60 s, 100 left: 60 s
    assert text[1] == "\rtrain:  50.0% (100/200), validation score 0.5, ETA 1m00s\x1b[K"
    assert "\n" not in "".join(text[:-1])


@pytest.mark.parametrize("seconds, text", [(None, "ETA ?"), (59.4, "ETA 59s"),
                                           (61, "ETA 1m01s"), (3720, "ETA 1h02m")])
def test_eta_format(seconds, text):
    assert format_eta(seconds) == text


# --- validation curve and the main job -------------------------------------------------
def test_run_trains_benchmarks_and_reports_the_learning_curve(run):
    code, payload, stderr, out = run
    assert code == 0
    rows = payload["train"]["validation"]
    assert [r["timesteps"] for r in rows][0] == 0 and rows[-1]["timesteps"] == \
        payload["train"]["timesteps"]
    assert len(rows) == 3  # 0, half-way, end
    with open(out / "validation.csv") as f:
        logged = list(csv.DictReader(f))
    assert [int(r["timesteps"]) for r in logged] == [r["timesteps"] for r in rows]
    policies = {r["policy"] for r in payload["results"]}
    assert str(out / "model.zip") in policies and "TLSPARDamper-v1/passive" in policies
    assert "TLSPARDamper-v1/ppo" in policies  # the shipped policy beside the fresh one
    assert all(p.startswith("TLSPARDamper-v1/") or p.endswith("model.zip") for p in policies)
    assert (out / "figures" / "learning_curve.png").is_file()
    report = (out / "report.md").read_text()
    assert "## Learning curve" in report and "figures/learning_curve.png" in report
    # one progress line per 10 % (not a TTY), no per-rollout lines
    train_lines = [s for s in stderr.splitlines() if s.startswith("train:") and "%" in s]
    assert 5 <= len(train_lines) <= 11
    assert "episodes" not in stderr


def test_validation_score_equals_a_separate_evaluation_of_the_saved_model(run, paths):
    """The final curve point (the saved model, its statistics) scored again: the saved
    model loaded from disk, its episodes run by `run_episodes` on the same cells, the score
    computed from the passive episodes of those cells."""
    from agents.benchmark import run_episodes
    from agents.policies import load_policy
    from agents.suite_runner import BAND
    from agents.suites import load_suite
    from tether_env.envs.settings import EnvSettings

    _, payload, _, out = run
    info = json.loads((out / "validation.json").read_text())
    suite = load_suite(paths[0])
    settings = EnvSettings(floater="tlspar", control="damper", tether="elastic",
                           episode_duration=suite.episode_duration)
    cases = {c.name: c for c in suite.cases}
    cells = [(c["case"], c["seed"]) for c in info["cells"]]
    assert cells, "no validation cell in the tongue"
    seeds = [s for _, s in cells]
    options = [cases[c].options(s) for c, s in cells]
    model = load_policy(str(out / "model.zip"), settings)
    ppo, _ = run_episodes(model, settings, seeds, BAND, options=options)
    passive, _ = run_episodes(load_policy("TLSPARDamper-v1/passive", settings), settings,
                              seeds, BAND, options=options)
    reference = info["energy_reference"]
    scores = [S.score(e["subharmonic_pitch"], p["subharmonic_pitch"], e["actuator_energy"],
                      reference) for e, p in zip(ppo, passive, strict=True)]
    last = payload["train"]["validation"][-1]
    assert last["score"] == pytest.approx(float(np.mean(scores)), rel=1e-12, abs=0)
    assert last["energy"] == pytest.approx(np.mean([e["actuator_energy"] for e in ppo]),
                                           rel=1e-12, abs=0)


def test_validation_seeds_must_differ_from_the_suite_seeds(paths):
    from agents.validation import ValidationSet
    from tether_env.errors import TetherEnvError

    with pytest.raises(TetherEnvError, match="validation.seeds"):
        ValidationSet("TLSPARDamper-v1", str(paths[0]), (0, 3))


def test_resume_keeps_the_curve_up_to_the_resumed_step(paths, tmp_path):
    pytest.importorskip("stable_baselines3")
    from agents.config import load_config
    from agents.train import train

    cfg = load_config(paths[1]).with_timesteps(1024)
    first = train(cfg, tmp_path)
    assert [r["timesteps"] for r in first.validation] == [0, 512, 1024]
    again = train(cfg.with_timesteps(2048), tmp_path, resume=True)
    steps = [r["timesteps"] for r in again.validation]
    assert steps == [0, 512, 1024, 2048]
    assert again.validation[:3] == first.validation
    with open(tmp_path / "validation.csv") as f:
        assert [int(r["timesteps"]) for r in csv.DictReader(f)] == steps


def test_a_reduced_sensing_policy_is_benchmarked_on_the_channels_it_was_trained_on(
        paths, tmp_path):
    """A model trained on pitch, pitch rate and tension alone (the environments issue's
    reduced-sensing variant) is run by the suite benchmark on those three channels: the
    sensed channels come from its sidecar; the baselines keep every channel."""
    pytest.importorskip("stable_baselines3")
    import contextlib
    import io

    from agents.cli import main
    from agents.policies import load_policy

    channels = ["pitch", "pitch_rate", "tension"]
    config = _config(paths[0])
    config["env"]["observations"] = channels
    config["total_timesteps"] = 1024
    cfg = tmp_path / "reduced.yaml"
    cfg.write_text(yaml.safe_dump(config))
    out = tmp_path / "run"
    stdout = io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(io.StringIO()):
        code = main(["run", str(cfg), "--out", str(out), "--json"])
    assert code == 0
    model = str(out / "model.zip")
    assert load_policy(model).observations == tuple(channels)
    rows = [r for r in json.loads(stdout.getvalue())["results"] if r["policy"] == model]
    assert len(rows) == len(SUITE["cases"]) and all(np.isfinite(r["score"]) for r in rows)
    # the validation's baselines ran (on every channel: the skyhook needs the tether angle)
    info = json.loads((out / "validation.json").read_text())
    assert "TLSPARDamper-v1/skyhook" in info["baselines"]
    # its time series read every channel: the wave elevation it does not sense is there
    mine = [s for s in json.loads((out / "series.json").read_text())["series"]
            if s["policy"] == model]
    assert len(mine) == 1
    for key in ("pitch", "elevation", "tension"):
        values = np.asarray(mine[0][key], float)
        assert np.isfinite(values).all() and np.ptp(values) > 0, key
    # the config benchmark would run its baselines on three channels: refused, exit 2
    with contextlib.redirect_stderr(io.StringIO()) as err:
        code = main(["benchmark", str(cfg), "--out", str(tmp_path / "b"), "--episodes", "1"])
    assert code == 2 and "pitch, pitch_rate, tension only" in err.getvalue()
    assert not (tmp_path / "b" / "benchmark.json").exists()

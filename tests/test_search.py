"""`tether-agents search`: an Optuna study of the PPO settings whose trials are real training
runs scored on the validation cells; resumable, with a trainable best config and rl-zoo3's
format."""

from __future__ import annotations

import dataclasses
import json

import pytest
import yaml

from agents.cli import main
from agents.config import load_config
from agents.search import JOURNAL, SPACE, STUDY, trial_config, zoo_hyperparams

pytest.importorskip("optuna")
pytest.importorskip("stable_baselines3")

BUDGET = 8192  # one rollout of the space's longest n_steps at 16 envs


@pytest.fixture
def small_config(tmp_path):
    """spm_damper with one validation evaluation on one seed (the trials' real scoring)."""
    data = yaml.safe_load(open(load_config("spm_damper").source))
    data["validation"] = {"suite": "quick", "seeds": [7001], "evaluations": 1}
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def _search(config, out, trials, *extra):
    return main(["search", config, "--out", str(out), "--trials", str(trials), "--timesteps",
                 str(BUDGET), *extra])


@pytest.mark.parametrize("args, message", [
    (["--trials", "0", "--timesteps", "8192"], "--trials must be at least 1"),
    (["--trials", "2", "--timesteps", "100"], "less than one rollout"),
])
def test_a_search_that_cannot_run_exits_2_before_writing(tmp_path, capsys, args, message):
    out = tmp_path / "s"
    try:
        code = main(["search", "spm_damper", "--out", str(out), *args])
    except SystemExit as exc:  # argparse's own checks
        code = exc.code
    assert code == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_trials_train_score_and_resume(tmp_path, small_config, capsys):
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    out = tmp_path / "search"
    assert _search(small_config, out, 2) == 0
    summary = json.loads((out / "trials.json").read_text())
    assert [t["state"] for t in summary["trials"]] == ["COMPLETE", "COMPLETE"]
    for t in summary["trials"]:
        assert set(t["params"]) == set(SPACE)
        curve = json.loads(open(f"{t['dir']}/validation.json").read())
        assert curve["suite"] == "quick"
        # the trial's score is its own training run's last validation row
        assert t["score"] == t["curve"][-1]["score"]
        assert t["curve"][-1]["timesteps"] >= BUDGET
    best = min(summary["trials"], key=lambda t: t["score"])
    assert summary["best"]["number"] == best["number"]

    # the best config trains as it stands: the best settings at the config's own budget
    cfg = load_config(out / "best.yaml")
    base = load_config(small_config)
    expected = trial_config(base, best["params"], base.total_timesteps)
    assert dataclasses.replace(cfg, source="") == dataclasses.replace(expected, source="")
    for name, value in best["params"].items():
        assert getattr(cfg.ppo, name) == value
    assert cfg.total_timesteps == base.total_timesteps and cfg.env == base.env
    zoo = yaml.safe_load((out / "hyperparams.yml").read_text())
    assert zoo == {"SPMDamper-v1": zoo_hyperparams(cfg)}
    assert zoo["SPMDamper-v1"]["policy_kwargs"]["log_std_init"] == best["params"]["log_std_init"]

    # a trial cut short (asked, never told) is marked failed; the rerun adds one trial
    storage = JournalStorage(JournalFileBackend(str(out / JOURNAL)))
    optuna.load_study(study_name=STUDY, storage=storage).ask()
    assert _search(small_config, out, 3) == 0
    states = [t["state"] for t in json.loads((out / "trials.json").read_text())["trials"]]
    assert states == ["COMPLETE", "COMPLETE", "FAIL", "COMPLETE"]
    assert "continuing" in capsys.readouterr().err

"""The suite runner: batch independence, row identities, resumability, workers."""

import json

import pytest

from agents.benchmark import run_episodes
from agents.policies import load_policy, policy_list
from agents.suite_runner import BAND, default_policies, run_suite
from agents.suites import parse_suite
from tether_env.envs.settings import EnvSettings

ROW_KEYS = {"policy", "case", "seed", "in_tongue", "subharmonic_reduction", "harmonic_change",
            "actuator_energy", "max_tension", "min_tension", "slack_time", "score", "env_id",
            "subharmonic_pitch", "passive_subharmonic_pitch", "harmonic_pitch", "rms_pitch",
            "max_abs_pitch", "termination", "return", "energy_reference", "sweep"}


def tiny(**changes):
    """2 TLSPAR cases x 2 seeds, 12 s episodes; a large seed pitch puts cells in the tongue."""
    data = {"name": "tiny", "seeds": [3, 4], "episode_duration": 12.0, "initial_pitch": 0.1,
            "cases": [
                {"name": "tongue", "floater": "tlspar", "group": "regular_grid",
                 "sea": {"kind": "regular", "omega_ratio": 1.95, "amplitude": 0.04}},
                {"name": "calm", "floater": "tlspar", "group": "paper_table",
                 "initial_pitch": 0.0,
                 "sea": {"kind": "regular", "omega": 10.4, "amplitude": 0.012}}],
            "sweeps": [{"policy": "TLSPARDamper-v1/constant", "param": "fraction",
                        "values": [0.2]},
                       {"policy": "TLSPARDamper-v1/constant", "param": "no_such", "values": [1]}]}
    data.update(changes)
    return parse_suite(data)


POLICIES = ["TLSPARDamper-v1/pitch_scheduled", "TLSPARTensioner-v1/detuning"]


def test_an_episode_is_the_same_alone_or_in_a_batch():
    settings = EnvSettings(floater="spm", control="damper", episode_duration=4.0)
    policy = load_policy("SPMDamper-v1/skyhook", settings)
    options = [{"sea": {"kind": "regular", "omega_ratio": r, "amplitude": 0.02},
                "initial_pitch": 0.01} for r in (1.8, 1.9, 2.0)]
    batch, _ = run_episodes(policy, settings, [5, 6, 7], BAND, options=options)
    alone, _ = run_episodes(policy, settings, [6], BAND, options=[options[1]])
    assert alone[0] == batch[1]


def test_a_single_actuator_law_on_the_both_actuator_id_is_the_same_episode():
    """Why the default policies leave those out (agents.suite_runner.default_policies)."""
    options = [{"sea": {"kind": "regular", "omega_ratio": 2.0, "amplitude": 0.04},
                "initial_pitch": 0.01}]
    episodes = []
    for control, env_id in (("damper", "SPMDamper-v1"), ("damper_tensioner",
                                                         "SPMDamperTensioner-v1")):
        settings = EnvSettings(floater="spm", control=control, episode_duration=4.0)
        policy = load_policy(f"{env_id}/skyhook", settings)
        episodes.append(run_episodes(policy, settings, [2], BAND, options=options)[0][0])
    physics = ("subharmonic_pitch", "harmonic_pitch", "rms_pitch", "actuator_energy",
               "max_tension", "min_tension")
    assert all(episodes[0][k] == episodes[1][k] for k in physics)
    names = default_policies(policy_list())
    assert "SPMDamper-v1/skyhook" in names and "SPMDamperTensioner-v1/skyhook" not in names
    assert "SPMDamperTensioner-v1/skyhook_detuning" in names
    assert "SPMDamperTensioner-v1/passive" in names


def test_rows_resume_and_workers(tmp_path):
    suite = tiny()
    messages = []
    payload = run_suite(suite, tmp_path / "a", policies=POLICIES, progress=messages.append)
    assert any("no_such" in m and "skipped" in m for m in messages)
    rows = payload["results"]
    names = {r["policy"] for r in rows}
    assert names == {*POLICIES, "TLSPARDamper-v1/passive", "TLSPARTensioner-v1/passive",
                     "TLSPARDamper-v1/constant[fraction=0.2]"}
    assert len(rows) == len(names) * 2 * 2
    for r in rows:
        assert ROW_KEYS <= set(r)
        passive = next(p for p in rows if p["policy"] == f"{r['env_id']}/passive"
                       and (p["case"], p["seed"]) == (r["case"], r["seed"]))
        assert r["passive_subharmonic_pitch"] == passive["subharmonic_pitch"]
        in_band = r["case"] == "tongue"  # w/w1 1.95; "calm" is at 10.4 / 3.22 = 3.2 w1
        assert r["in_tongue"] == (passive["subharmonic_pitch"] >= 0.02 and in_band)
        if r["in_tongue"]:
            assert r["subharmonic_reduction"] == pytest.approx(
                1 - r["subharmonic_pitch"] / passive["subharmonic_pitch"])
        else:
            assert r["subharmonic_reduction"] is None
        if r["policy"].endswith("/passive"):  # compared with itself
            assert r["harmonic_change"] == 0 and r["actuator_energy"] == 0
    assert any(r["in_tongue"] for r in rows) and not all(r["in_tongue"] for r in rows)
    sweep = [r for r in rows if r["sweep"]]
    assert sweep and all(r["sweep"] == {"of": "TLSPARDamper-v1/constant", "param": "fraction",
                                        "value": 0.2} for r in sweep)
    series = json.loads((tmp_path / "a" / "series.json").read_text())["series"]
    assert {s["policy"] for s in series} == names
    assert len({(s["case"], s["seed"]) for s in series}) == 1
    for s in series:
        n = len(s["time"])
        assert n == round(12.0 / s["control_dt"])
        assert all(len(s[k]) == n for k in ("pitch", "elevation", "damper_command", "stroke",
                                            "tension"))
    stored = json.loads((tmp_path / "a" / "benchmark.json").read_text())
    assert stored["results"] == json.loads(json.dumps(rows))
    assert stored["failed"] is None and len(stored["cases"]) == 2

    again = []  # a rerun computes nothing and gives the same rows
    rerun = run_suite(suite, tmp_path / "a", policies=POLICIES, progress=again.append)
    assert rerun["results"] == rows
    assert any("reused" in m for m in again)
    assert all("0 batch(es)" in m for m in again if "batch(es)" in m)

    pooled = run_suite(suite, tmp_path / "b", policies=POLICIES, workers=2)
    assert _strip(pooled["results"]) == _strip(rows)


def _strip(rows):
    return json.loads(json.dumps(rows))


def test_ray_flag_without_ray_exits_2(tmp_path, capsys, monkeypatch):
    import sys

    from agents.cli import main

    monkeypatch.setitem(sys.modules, "ray", None)  # as if not installed: import fails
    assert main(["benchmark", "quick", "--out", str(tmp_path), "--ray"]) == 2
    assert "pip install tether_env[ray]" in capsys.readouterr().err


def test_a_failing_batch_is_recorded_and_finished_cells_are_kept(tmp_path, monkeypatch):
    import agents.suite_runner as R

    real = R.run_episodes
    bad = "TLSPARTensioner-v1/detuning"

    def failing(policy, settings, seeds, band, keep=None, options=None):
        if settings.control == "tensioner" and type(policy).__name__ == "Detuning":
            raise RuntimeError("boom")
        return real(policy, settings, seeds, band, keep=keep, options=options)

    monkeypatch.setattr(R, "run_episodes", failing)
    suite = tiny(seeds=[3], sweeps=[])
    with pytest.raises(RuntimeError, match="boom"):
        run_suite(suite, tmp_path, policies=POLICIES)
    stored = json.loads((tmp_path / "benchmark.json").read_text())
    assert stored["failed"] == {"policy": bad, "error": "RuntimeError: boom"}
    done = {r["policy"] for r in stored["results"]}
    assert "TLSPARDamper-v1/pitch_scheduled" in done and bad not in done
    monkeypatch.setattr(R, "run_episodes", real)
    messages = []
    payload = run_suite(suite, tmp_path, policies=POLICIES, progress=messages.append)
    assert payload["failed"] is None and bad in {r["policy"] for r in payload["results"]}
    assert any(f"{len(stored['results'])} finished cell(s) reused" in m for m in messages)


def test_cli_names_an_unknown_policy(tmp_path, capsys):
    from agents.cli import main

    assert main(["benchmark", "quick", "--out", str(tmp_path), "--policies", "nope"]) == 2
    assert "nope" in capsys.readouterr().err


def test_cli_rejects_suite_options_on_an_agent_config(tmp_path, capsys):
    from agents.cli import main

    assert main(["benchmark", "spm_damper", "--out", str(tmp_path), "--workers", "2"]) == 2
    assert "suite" in capsys.readouterr().err


def test_cli_json_prints_one_object_for_a_suite_yaml(tmp_path, capsys):
    import yaml

    from agents.cli import main

    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump({
        "name": "tiny", "seeds": [1], "episode_duration": 4.0, "cases": [
            {"name": "calm", "floater": "spm", "group": "paper_table",
             "sea": {"kind": "regular", "omega": 12.6, "amplitude": 0.01793}}]}))
    out = tmp_path / "out"
    assert main(["benchmark", str(path), "--out", str(out), "--json",
                 "--policies", "SPMDamper-v1/constant"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert set(payload) == {"results", "suite", "out", "report", "figures"}
    assert {r["policy"] for r in payload["results"]} == {"SPMDamper-v1/constant",
                                                         "SPMDamper-v1/passive"}
    assert payload["suite"]["name"] == "tiny" and payload["out"] == str(out)

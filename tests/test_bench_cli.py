"""`tether-env bench`: what its windows hold and report, and its input checks.

Speed is what the command measures, so no rate is asserted here: only the structure of the
report, what each window contains (whole episodes, every member's reset), that ratios are
the quotients of the reported rates, and that bad input exits 2 before anything is built.
"""

import json
import sys

import pytest
import yaml
from conftest import run_cli

import tether_env.envs.throughput as throughput
from tether_env.cli.bench import human
from tether_env.cli.main import main

TINY = ("--envs", "SPMDamper-v1", "--num-envs", "1,3", "--episodes", "2", "--short-episode",
        "0.5", "--episode-duration", "1", "--cartpole-envs", "8", "--memory-sizes", "3,1", "--json")
CONTROL_DT = 0.05  # s, the envs' default control step


def _strict(text: str) -> dict:
    """One strict JSON object (NaN and infinities are errors)."""
    def reject(name):
        raise ValueError(f"non-strict JSON constant {name}")

    assert text.count("\n") == 1
    return json.loads(text, parse_constant=reject)


def _bench(capsys, *args) -> dict:
    assert main(["bench", *args]) == 0
    return _strict(capsys.readouterr().out)


@pytest.fixture
def tiny_ppo(tmp_path):
    """An agents config of the main job's form, sized to train for a few rollouts in a
    second: 2 members, 1 s episodes, 16-step rollouts."""
    path = tmp_path / "tiny_ppo.yaml"
    path.write_text(yaml.safe_dump({
        "env_id": "tether_env:SPMDamper-v1", "env": {"episode_duration": 1.0}, "n_envs": 2,
        "total_timesteps": 64, "seed": 0, "torch_threads": 1,
        "ppo": {"n_steps": 16, "batch_size": 16, "n_epochs": 1, "net_arch": [8, 8]}}))
    return path


def test_bench_windows_hold_whole_episodes_and_every_members_reset(capsys, tiny_ppo):
    out = _bench(capsys, *TINY, "--ppo-steps", "48", "--ppo-config", str(tiny_ppo))
    assert set(out) == {"units", "settings", "machine", "results", "references", "ratios"}
    m = out["machine"]
    for key in ("cpu_count", "load_average_at_start", "load_average_at_end", "git_revision",
                "python", "numpy"):
        assert key in m
    res, refs = out["results"], out["references"]
    short = res["scalar"]["SPMDamper-v1"]["short_episodes"]
    full = res["scalar"]["SPMDamper-v1"]["default_episode"]
    assert short["episodes"] == 2 and short["episode_duration"] == 0.5
    assert 2 <= short["steps"] <= 2 * 0.5 / CONTROL_DT  # whole episodes, ended or truncated
    assert full["episodes"] == 1 and 1 <= full["steps"] <= 1 / CONTROL_DT
    for row in (short, full):
        assert row["wall"] == pytest.approx(row["step_wall"] + row["reset_wall"])
    pendulum = refs["Pendulum-v1"]
    assert pendulum["episodes"] == 2 and pendulum["steps"] == 2 * 200
    vec = res["vector"]["SPMDamper-v1"]
    assert set(vec) == {"1", "3"}
    for n, row in vec.items():
        horizon = round(1 / CONTROL_DT)
        assert row["num_envs"] == int(n) and row["horizon"] == horizon
        assert row["steps"] == horizon + 1 and row["env_steps"] == int(n) * (horizon + 1)
        assert row["member_resets"] >= int(n)  # every member reset inside the window
        assert 1 <= row["steps_without_resets"] < row["steps"]
        assert row["reset_seconds_per_member"] == pytest.approx(row["reset_seconds"] / int(n))
    cart = refs["CartPoleVectorEnv(8)"]
    assert cart["num_envs"] == 8 and cart["steps"] == 500 + 1
    assert cart["member_resets"] >= 8
    mem = res["memory"]["SPMDamper-v1"]
    assert mem["sizes"] == [1, 3] and mem["bytes_per_member"] > 0
    assert "tracemalloc" in mem["method"]
    ppo, ppo_ref = res["ppo"], refs["ppo/Pendulum-v1"]
    assert ppo["env_id"] == "tether_env:SPMDamper-v1" and ppo["n_envs"] == 2
    assert ppo["timesteps"] >= 48 and ppo_ref["timesteps"] >= 48  # whole rollouts of 32
    assert ppo_ref["n_envs"] == 2 and ppo_ref["wrapper"] == "DummyVecEnv"
    r = out["ratios"]
    assert r["ppo/Pendulum-v1"] == pytest.approx(
        ppo["timesteps_per_second"] / ppo_ref["timesteps_per_second"])
    sc = r["SPMDamper-v1"]["scalar/Pendulum-v1"]
    assert sc["with_resets"] == pytest.approx(short["steps_per_second"]
                                              / pendulum["steps_per_second"])
    assert sc["without_resets"] == pytest.approx(short["steps_per_second_without_resets"]
                                                 / pendulum["steps_per_second_without_resets"])
    for n, q in r["SPMDamper-v1"]["vector/CartPoleVectorEnv(8)"].items():
        assert q["with_resets"] == pytest.approx(vec[n]["env_steps_per_second"]
                                                 / cart["env_steps_per_second"])
    for key in ("env_steps_per_second", "steps_per_second", "bytes_per_member"):
        assert out["units"][key]
    text = human(out)
    assert f"PPO {tiny_ppo}" in text and "Pendulum-v1" in text and "n=3" in text


def test_bench_without_ppo_says_so_in_its_table(capsys):
    args = [a for a in TINY if a != "--json"]
    assert main(["bench", *args, "--num-envs", "2", "--ppo-steps", "0"]) == 0
    text = capsys.readouterr().out
    assert "CartPoleVectorEnv(8)" in text and "Pendulum-v1" in text and "n=2" in text
    assert "PPO: skipped: --ppo-steps 0" in text


def test_ppo_is_skipped_with_a_note_without_stable_baselines3(monkeypatch):
    assert throughput.ppo_missing() is None  # the dev environment has the [train] extra
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)  # as if not installed
    assert throughput.ppo_missing() == \
        "skipped: stable_baselines3 is not installed (the [train] extra)"


@pytest.mark.parametrize("args, names", [
    (("--envs", "tether_env:NoSuch-v1"), "--envs"), (("--envs", "CartPole-v1"), "--envs"),
    (("--num-envs", "0"), "--num-envs"), (("--num-envs", "65537"), "65536"),
    (("--num-envs", "a,b"), "--num-envs"), (("--episodes", "0"), "--episodes"),
    (("--episodes", "1001"), "1000"), (("--short-episode", "0"), "--short-episode"),
    (("--short-episode", "nan"), "--short-episode"), (("--episode-duration", "1e5"), "10000"),
    (("--short-episode", "0.01"), "--short-episode"),  # less than one control step
    (("--vector-episodes", "101"), "100"), (("--cartpole-envs", "0"), "--cartpole-envs"),
    (("--ppo-steps", "-1"), "--ppo-steps"), (("--ppo-steps", "10000001"), "10000000"),
    (("--ppo-config", "no_such_config"), "--ppo-config"), (("--seed", "-1"), "--seed"),
    (("--memory-sizes", "4"), "--memory-sizes"), (("--memory-sizes", "0,4"), "65536")])
def test_bench_rejects_bad_input_before_building_anything(capsys, monkeypatch, args, names):
    def never(*a, **k):
        raise AssertionError("measured despite bad input")

    monkeypatch.setattr(throughput, "measure", never)
    with pytest.raises(SystemExit) as exc:  # argparse's errors; dispatch returns the others
        raise SystemExit(main(["bench", *args]))
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err and names in err


def test_bench_bad_input_exits_2_from_the_command_line():
    proc = run_cli("bench", "--num-envs", "4097,70000", check=False)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "--num-envs" in proc.stderr

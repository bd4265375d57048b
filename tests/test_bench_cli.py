"""`tether-env bench`: environment throughput against Gymnasium's reference environments."""

import pytest
from conftest import cli_json, run_cli


def test_bench_times_the_envs_and_the_references_in_one_run():
    out = cli_json("bench", "--envs", "tether_env:SPMDamper-v1", "tether_env:TLSPARDamper-v1",
                   "--num-envs", "1,4", "--seconds", "0.3")
    cases = {(r["env_id"], r["kind"], r["num_envs"]) for r in out["results"]}
    assert cases == {(e, k, n) for e in ("tether_env:SPMDamper-v1", "tether_env:TLSPARDamper-v1")
                     for k, n in (("scalar", 1), ("vector", 1), ("vector", 4))}
    refs = {r["env_id"] for r in out["reference"]}
    assert refs == {"CartPole-v1", "Pendulum-v1"}
    for r in out["results"] + out["reference"]:
        assert r["env_steps_per_second"] > 0 and r["wall"] >= 0.3
    for r in out["results"]:  # 50 ms control steps: simulated time follows the step rate
        assert r["simulated_seconds_per_second"] == \
            pytest.approx(0.05 * r["env_steps_per_second"])
    by_case = {(r["env_id"], r["kind"], r["num_envs"]): r for r in out["reference"]}
    for q, r in zip(out["ratios"], out["results"], strict=True):
        ref = by_case[("CartPole-v1", r["kind"], r["num_envs"])]
        assert q["over"]["CartPole-v1"] == \
            pytest.approx(r["env_steps_per_second"] / ref["env_steps_per_second"])
    assert "git_revision" in out and out["units"]["env_steps_per_second"]


def test_bench_rejects_bad_input():
    for args in (("--envs", "tether_env:NoSuch-v1"), ("--num-envs", "0"),
                 ("--num-envs", "a,b"), ("--seconds", "-1")):
        proc = run_cli("bench", *args, check=False)
        assert proc.returncode == 2, args
        assert proc.stderr.strip().count("\n") == 0 and "error" in proc.stderr

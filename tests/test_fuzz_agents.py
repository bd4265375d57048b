"""In-process fuzz of `tether-agents`: bad invocations and mutated agent YAMLs end with exit
status 0 or 2 and no traceback, quickly. Nothing here trains: configs are checked by
`benchmark --episodes 1` on a 0.5 s episode, or rejected before anything runs."""

import copy
import time

import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from agents.cli import main  # noqa: E402

BASE = {"env_id": "tether_env:SPMDamper-v1", "env": {"episode_duration": 0.5},
        "n_envs": 4, "total_timesteps": 2048, "seed": 3, "checkpoint_every": 1024,
        "ppo": {"n_steps": 64, "batch_size": 128, "n_epochs": 2, "net_arch": [16, 16],
                "log_std_init": 0.0, "learning_rate": 3e-4, "gamma": 0.99},
        "benchmark": {"first_seed": 500, "episodes": 1, "representative": 0, "band": 0.25}}
KEYS = [("seed",), ("n_envs",), ("total_timesteps",), ("checkpoint_every",), ("torch_threads",),
        ("env_id",), ("ppo", "n_steps"), ("ppo", "batch_size"), ("ppo", "n_epochs"),
        ("ppo", "net_arch"), ("ppo", "log_std_init"), ("ppo", "learning_rate"),
        ("ppo", "gamma"), ("ppo", "normalize"), ("benchmark", "first_seed"),
        ("benchmark", "episodes"), ("benchmark", "representative"), ("benchmark", "band"),
        ("env", "episode_duration"), ("env", "control_dt"), ("env", "pretension_range"),
        ("env", "pitch_scale"), ("env", "initial_pitch"), ("ppo",), ("env",), ("benchmark",),
        ("no_such_key",)]
VALUES = st.one_of(
    st.integers(-2**70, 2**70), st.sampled_from([0, -1, 1, 2**31, 2**32, 10**9, 4097]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([1e308, -1e308, 1e-300, 0.0, -0.0, 1e9, 0.5]),
    st.text(max_size=8), st.booleans(), st.none(),
    st.lists(st.integers(-5, 10**6), max_size=3), st.dictionaries(st.text(max_size=3),
                                                                  st.integers(), max_size=2))


def _run(capsys, argv) -> tuple[int, str]:
    """Exit status and stderr of one in-process invocation (argparse's SystemExit too)."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


def _check(code, err, seconds):
    assert code in (0, 2), err
    assert "Traceback" not in err, err
    if code == 2:
        assert err.strip().splitlines()[-1].startswith("tether-agents"), err
    assert seconds < 20, seconds


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutations=st.lists(st.tuples(st.sampled_from(KEYS), VALUES), min_size=1, max_size=3))
def test_mutated_agent_yaml_exits_0_or_2(tmp_path, capsys, mutations):
    data = copy.deepcopy(BASE)
    for key, value in mutations:
        node = data
        for part in key[:-1]:
            node = node.setdefault(part, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node[key[-1]] = value
    env = data.get("env")
    if isinstance(env, dict):  # a valid long episode is a legitimate run, not a hang
        duration = env.get("episode_duration", 300.0)
        if isinstance(duration, (int, float)) and not isinstance(duration, bool) and \
                duration > 1.0:
            env["episode_duration"] = 0.5
    path = tmp_path / "fuzz.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    t0 = time.perf_counter()
    code, err = _run(capsys, ["benchmark", str(path), "--out", str(tmp_path / "o")])
    _check(code, err, time.perf_counter() - t0)


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.binary(max_size=64))
def test_arbitrary_bytes_as_yaml_exit_2(tmp_path, capsys, raw):
    path = tmp_path / "raw.yaml"
    path.write_bytes(raw)
    t0 = time.perf_counter()
    code, err = _run(capsys, ["train", str(path), "--out", str(tmp_path / "o")])
    _check(code, err, time.perf_counter() - t0)
    assert code == 2


ARGS = st.sampled_from(["--timesteps", "--episodes", "--model", "--out", "--json", "--resume",
                        "-1", "0", "1e9", "99999999999999999999", "nan", "", "spm_damper",
                        "/nonexistent", "x.yaml"])


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(command=st.sampled_from(["train", "benchmark", "report", "run", "nope"]),
       args=st.lists(ARGS, max_size=5))
def test_bad_invocations_exit_2(tmp_path, capsys, command, args):
    argv = [command, *[str(tmp_path / "o") if a == "x.yaml" else a for a in args]]
    if "spm_damper" in argv and "--out" in argv:  # would really train or benchmark
        argv = [a for a in argv if a != "spm_damper"]
    t0 = time.perf_counter()
    code, err = _run(capsys, argv)
    _check(code, err, time.perf_counter() - t0)


@settings(max_examples=30, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.binary(max_size=200), which=st.sampled_from(["benchmark.json",
                                                          "train_log.csv",
                                                          "train_summary.json"]))
def test_report_on_random_files_exits_2(tmp_path, capsys, raw, which):
    out = tmp_path / "r"
    out.mkdir(exist_ok=True)
    for name in ("benchmark.json", "train_log.csv", "train_summary.json"):
        (out / name).unlink(missing_ok=True)
    (out / which).write_bytes(raw)
    if which != "benchmark.json":
        (out / "benchmark.json").write_text('{"results": [{"policy": "passive"}]}')
    code, err = _run(capsys, ["report", str(out)])
    _check(code, err, 0)
    assert code == 2

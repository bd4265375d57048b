"""A suite benchmark on a local Ray instance gives the rows of the local runner."""

import json
import os
from pathlib import Path

import pytest
from test_benchmark_suite import POLICIES, tiny

from agents.suite_runner import run_suite

ray = pytest.importorskip("ray")


def test_ray_rows_equal_local_rows(tmp_path, monkeypatch):
    root = str(Path(__file__).resolve().parents[1])  # Ray's workers import this checkout
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [root, os.environ.get(
        "PYTHONPATH")])))
    suite = tiny(seeds=[3])
    local = run_suite(suite, tmp_path / "local", policies=POLICIES)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = run_suite(suite, tmp_path / "ray", policies=POLICIES, use_ray=True)
    finally:
        ray.shutdown()
    assert json.loads(json.dumps(remote["results"])) == json.loads(json.dumps(local["results"]))
    series = [json.loads((tmp_path / d / "series.json").read_text()) for d in ("local", "ray")]
    assert series[0] == series[1]

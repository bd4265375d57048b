"""Journals of long experiments: interrupted runs keep their finished cases, --resume skips
them and gives the uninterrupted run's output; mismatching and damaged journals exit 2."""

import json

import numpy as np
import pytest

from tether_env.cli.main import main
from tether_env.errors import ConfigError
from tether_env.experiments import irregular as IR
from tether_env.experiments import onset as ON
from tether_env.experiments import sweep as SW
from tether_env.experiments.journal import (
    decode,
    encode,
    open_journal,
    pack_array,
    read_journal,
    unpack_array,
)

SWEEP = ["sweep", "spm", "--grid", "4.8:9.6:2.4", "--steepness", "0.03", "--duration", "20",
         "--json", "--no-progress"]
IRREGULAR = ["irregular", "spm", "--spectrum", "jonswap", "--hs", "0.005", "--tp", "1.2",
             "--duration", "60", "--seeds", "3", "--components", "100", "--discard", "10",
             "--json", "--no-progress"]


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _interrupt_after(monkeypatch, module, name, k):
    """Make module.name raise KeyboardInterrupt on its (k+1)-th call."""
    real, calls = getattr(module, name), []

    def runner(*args, **kwargs):
        calls.append(1)
        if len(calls) > k:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(module, name, runner)
    return calls


def _finished(path):
    return len(path.read_text().splitlines()) - 1  # less the header


# ----------------------------------------------------------------------------- the format
def test_values_round_trip_exactly_as_strict_json():
    value = {"a": [1.5, float("nan"), float("inf"), -float("inf")], "b": (np.float64(0.1),
             np.int64(3), np.bool_(True)), "c": None, "d": "NaN"}
    text = json.dumps(encode(value), allow_nan=False)
    back = decode(json.loads(text))
    assert back["a"][0] == 1.5 and np.isnan(back["a"][1])
    assert back["a"][2:] == [float("inf"), -float("inf")]
    assert back["b"] == [0.1, 3, True] and back["c"] is None and back["d"] == "NaN"
    a = np.random.default_rng(0).standard_normal((7, 5))
    assert np.array_equal(unpack_array(json.loads(json.dumps(pack_array(a)))), a)


def test_records_are_synced_and_read_back(tmp_path):
    path = tmp_path / "j.jsonl"
    with open_journal(path, "demo", {"n": 2}) as j:
        j.record("case/0", {"x": 1.0})
        assert _finished(path) == 1  # on disk before the run ends
        j.record("case/1", {"x": float("nan")})
    header, done = read_journal(path)
    assert header["command"] == "demo" and header["config"] == {"n": 2}
    assert "git_revision" in header and done["case/0"] == {"x": 1.0}
    assert np.isnan(done["case/1"]["x"])
    for line in path.read_text().splitlines():
        json.loads(line, parse_constant=lambda c: pytest.fail(f"{c} in the journal"))


def test_truncated_last_line_is_dropped_with_a_note(tmp_path, capsys):
    path = tmp_path / "j.jsonl"
    with open_journal(path, "demo", {"n": 2}) as j:
        j.record("case/0", {"x": 1.0})
    with open(path, "a") as f:
        f.write('{"key": "case/1", "result": {"x"')  # killed mid-write
    j = open_journal(path, "demo", {"n": 2}, resume=True)
    assert "truncated last line" in capsys.readouterr().err
    assert set(j.done) == {"case/0"}
    j.record("case/1", {"x": 2.0})
    j.close()
    assert set(read_journal(path)[1]) == {"case/0", "case/1"}


@pytest.mark.parametrize("change, field", [({"n": 3}, "config.n"), ({"n": 2, "m": 1},
                                                                    "config.m")])
def test_a_changed_configuration_names_the_field(tmp_path, change, field):
    path = tmp_path / "j.jsonl"
    open_journal(path, "demo", {"n": 2}).close()
    with pytest.raises(ConfigError, match=rf"{field} = .*this run has"):
        open_journal(path, "demo", change, resume=True)
    with pytest.raises(ConfigError, match="command"):
        open_journal(path, "other", {"n": 2}, resume=True)


def test_journal_misuse_is_refused(tmp_path):
    path = tmp_path / "j.jsonl"
    open_journal(path, "demo", {}).close()
    with pytest.raises(ConfigError, match="already holds a journal; add --resume"):
        open_journal(path, "demo", {})
    with pytest.raises(ConfigError, match="--resume needs --out"):
        open_journal(None, "demo", {}, resume=True)
    with pytest.raises(ConfigError, match="is a directory"):
        open_journal(tmp_path, "demo", {})
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"format": "tether-env journal"}\nnot json\n{"key": "a", "result": 1}\n')
    with pytest.raises(ConfigError, match="line 2 is not a journal record"):
        open_journal(bad, "demo", {}, resume=True)


# ------------------------------------------------------------------------- the commands
def test_sweep_interrupted_then_resumed_equals_an_uninterrupted_run(tmp_path, capsys,
                                                                    monkeypatch):
    code, plain, _ = _run(capsys, *SWEEP)
    assert code == 0
    path = tmp_path / "sweep.jsonl"
    monkeypatch.setattr(SW.Journal, "batch_size", property(lambda self: 1))
    calls = _interrupt_after(monkeypatch, SW, "run_regular", 2)
    code, _, err = _run(capsys, *SWEEP, "--out", str(path))
    assert code == 130 and "2 finished case(s) kept" in err and _finished(path) == 2
    monkeypatch.undo()
    calls = _interrupt_after(monkeypatch, SW, "run_regular", 10)
    code, resumed, _ = _run(capsys, *SWEEP, "--out", str(path), "--resume")
    assert code == 0 and len(calls) == 1  # only the third case ran
    assert resumed == plain  # the same JSON, byte for byte
    code, _, err = _run(capsys, *SWEEP[:-2], "--duration", "25", "--json", "--out", str(path),
                        "--resume")
    assert code == 2 and "config.duration = 20.0, this run has 25.0" in err


def test_irregular_interrupted_then_resumed_equals_an_uninterrupted_run(tmp_path, capsys,
                                                                        monkeypatch):
    code, plain, _ = _run(capsys, *IRREGULAR)
    assert code == 0
    path = tmp_path / "irregular.jsonl"
    monkeypatch.setattr(IR.Journal, "batch_size", property(lambda self: 2))
    _interrupt_after(monkeypatch, IR, "_simulate", 1)
    code, _, err = _run(capsys, *IRREGULAR, "--out", str(path))
    assert code == 130 and _finished(path) == 2
    monkeypatch.undo()
    calls = _interrupt_after(monkeypatch, IR, "_simulate", 10)
    code, resumed, _ = _run(capsys, *IRREGULAR, "--out", str(path), "--resume")
    assert code == 0 and len(calls) == 1
    assert resumed == plain
    code, again, _ = _run(capsys, *IRREGULAR, "--out", str(path), "--resume")
    assert code == 0 and len(calls) == 1 and again == plain  # nothing left to run


def test_bisection_resumes_from_its_finished_batches(tmp_path):
    """The onset bisection (rates faked by a smooth sigma(a)) retraces the uninterrupted
    one exactly from a journal cut after two batches."""
    w = np.array([9.0, 9.5, 10.0])

    def rates(ws, amps):
        rates.calls += 1
        return np.asarray(amps) - 0.03 * np.asarray(ws) / 9.0 + 1e-4 * np.sin(np.asarray(ws))

    rates.calls = 0
    plain = ON.bisect_growth(w, np.full(3, 0.01), np.full(3, 0.1), 6, rates)
    path = tmp_path / "onset.jsonl"

    def cut(ws, amps):
        if rates.calls >= 2:
            raise KeyboardInterrupt
        return rates(ws, amps)

    rates.calls = 0
    with pytest.raises(KeyboardInterrupt), open_journal(path, "stability", {}) as j:
        ON.bisect_growth(w, np.full(3, 0.01), np.full(3, 0.1), 6, ON.journaled(cut, j, "onset"))
    assert _finished(path) == 2
    rates.calls = 0
    with open_journal(path, "stability", {}, resume=True) as j:
        resumed = ON.bisect_growth(w, np.full(3, 0.01), np.full(3, 0.1), 6,
                                   ON.journaled(rates, j, "onset"))
    assert rates.calls == 5  # two batches from the journal, the other five run
    for a, b in zip(plain, resumed, strict=True):
        assert (a.amplitude, a.bracket, a.history) == (b.amplitude, b.bracket, b.history)
    with open_journal(path, "stability", {}, resume=True) as j:  # other waves: refused
        with pytest.raises(ConfigError, match="batch onset/0 ran other waves"):
            ON.journaled(rates, j, "onset")(w + 1, np.full(3, 0.01))


def test_onset_amplitudes_resume_after_an_interruption(tmp_path, monkeypatch):
    """The real time-domain bisection (short runs) cut after its first batch and resumed
    gives the uninterrupted onset."""
    from tether_env.config.floater import load_floater

    cfg = load_floater("spm")
    kw = dict(steps=1, duration=40.0)
    plain = ON.onset_amplitudes(cfg, [9.4], 0.0175, 0.07, **kw)
    path = tmp_path / "onset.jsonl"
    _interrupt_after(monkeypatch, ON, "run_growth", 1)
    with pytest.raises(KeyboardInterrupt), open_journal(path, "stability", {}) as j:
        ON.onset_amplitudes(cfg, [9.4], 0.0175, 0.07, journal=j, **kw)
    assert _finished(path) == 1
    monkeypatch.undo()
    calls = _interrupt_after(monkeypatch, ON, "run_growth", 10)
    with open_journal(path, "stability", {}, resume=True) as j:
        resumed = ON.onset_amplitudes(cfg, [9.4], 0.0175, 0.07, journal=j, **kw)
    assert len(calls) == len(plain[0].history) - 2  # the bracket ends came from the journal
    assert (resumed[0].amplitude, resumed[0].bracket) == (plain[0].amplitude, plain[0].bracket)

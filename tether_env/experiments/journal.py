"""Journals of long experiments: each finished case streamed to a JSON Lines file.

Line 1 is a header record: the command, the run's configuration (everything that decides
the cases' results) and the source revision. Every later line is one finished case,
`{"key": ..., "result": ...}`, appended, flushed and fsynced as the case completes, so a
run killed at any moment keeps every case it finished. Resuming reads the file back,
checks that the header matches the new run's (a `ConfigError` naming the first field that
differs), and hands the finished results to the experiment, which runs only the others.

Records are strict JSON. Non-finite floats are tagged, `{"$float": "nan" | "inf" |
"-inf"}`, and large float arrays stored as base64 of their little-endian bytes
(`pack_array`), so a result read back equals the one written bit for bit.
"""

from __future__ import annotations

import base64
import dataclasses
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

from tether_env.errors import ConfigError, TetherEnvError
from tether_env.provenance import git_revision, package_version

FORMAT = "tether-env journal"
VERSION = 1


# ------------------------------------------------------------------ exact strict-JSON values
def encode(value: Any) -> Any:
    """`value` as strict-JSON data: non-finite floats tagged, numpy scalars and arrays as
    Python numbers and lists, tuples as lists, dataclasses as dicts, paths as strings."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return encode(dataclasses.asdict(value))
    if isinstance(value, dict):
        return {str(k): encode(v) for k, v in value.items()}
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, (list, tuple)):
        return [encode(v) for v in value]
    if isinstance(value, np.ndarray):
        return [encode(v) for v in value.tolist()]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        x = float(value)
        return x if math.isfinite(x) else {"$float": repr(x)}
    return value


def decode(value: Any) -> Any:
    """Inverse of `encode` (lists stay lists)."""
    if isinstance(value, dict):
        if set(value) == {"$float"}:
            return float(value["$float"])
        return {k: decode(v) for k, v in value.items()}
    if isinstance(value, list):
        return [decode(v) for v in value]
    return value


def pack_array(a: np.ndarray) -> dict:
    """A float64 array as {"shape", "float64_le_base64"} (exact, 4/3 of its bytes)."""
    a = np.ascontiguousarray(a, dtype="<f8")
    return {"shape": list(a.shape), "float64_le_base64": base64.b64encode(a.tobytes()).decode()}


def unpack_array(d: dict) -> np.ndarray:
    """Inverse of `pack_array`."""
    raw = base64.b64decode(d["float64_le_base64"])
    return np.frombuffer(raw, dtype="<f8").reshape(d["shape"]).astype(np.float64)


# ------------------------------------------------------------------------------ the journal
class Journal:
    """Finished cases of one run, and the file they are appended to (None: keep in memory
    only). Use as a context manager; `get(key)` gives a finished case's result or None,
    `record(key, result)` stores a newly finished one."""

    def __init__(self, path: Path | None, header: dict, done: dict | None = None):
        self.path = path
        self.header = header
        self.done: dict[str, Any] = dict(done or {})
        self.resumed = len(self.done)
        self._file = None

    @property
    def batch_size(self) -> int | None:
        """Cases to integrate per batch: all at once in memory (None), else one per numba
        thread, so each batch finished is soon kept on disk and the cores stay busy."""
        if self.path is None:
            return None
        import numba

        return max(1, numba.get_num_threads())

    def __enter__(self) -> Journal:
        return self

    def __exit__(self, kind, exc, tb) -> None:
        self.close()
        if kind is KeyboardInterrupt and self.path is not None:
            sys.stderr.write(f"{len(self.done)} finished case(s) kept in {self.path}; "
                             f"continue with --out {self.path} --resume\n")

    def get(self, key: str) -> Any:
        return self.done.get(key)

    def record(self, key: str, result: Any) -> None:
        """Keep `result` (JSON-able: dicts, lists, numbers, strings, numpy values) as the
        finished case `key`, appended to the file and synced to disk."""
        self.done[key] = decode(encode(result))
        if self.path is None:
            return
        line = json.dumps({"key": key, "result": encode(result)}, allow_nan=False)
        try:
            if self._file is None:
                self._file = open(self.path, "a", encoding="utf-8")  # noqa: SIM115
            self._file.write(line + "\n")
            self._file.flush()
            os.fsync(self._file.fileno())
        except OSError as exc:
            raise TetherEnvError(f"cannot append to the journal {self.path}: "
                                 f"{exc.strerror or exc}") from None

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


def make_header(command: str, config: dict) -> dict:
    """The header record of a run of `command` with `config` (JSON-able)."""
    return {"format": FORMAT, "version": VERSION, "command": command,
            "git_revision": git_revision(), "package_version": package_version(),
            "config": encode(config)}


def open_journal(path: str | Path | None, command: str, config: dict,
                 resume: bool = False) -> Journal:
    """The journal of a run: in memory only (no `path`), a new file at `path` (which must
    not hold an earlier journal), or with `resume` the finished cases of `path` after
    checking that its header matches this run's."""
    header = make_header(command, config)
    if path is None:
        if resume:
            raise ConfigError("--resume needs --out FILE (the journal to continue)")
        return Journal(None, header)
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"--out {path}: is a directory, expected a journal file (.jsonl)")
    if path.exists() and path.stat().st_size > 0:
        if not resume:
            raise ConfigError(f"--out {path}: already holds a journal; add --resume to "
                              f"continue it, or choose another file")
        old, done = read_journal(path)
        check_header(old, header, path)
        return Journal(path, header, done)
    if resume:
        sys.stderr.write(f"note: {path} does not exist yet; starting a new journal\n")
    _write_header(path, header)
    return Journal(path, header)


def _write_header(path: Path, header: dict) -> None:
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(json.dumps(header, allow_nan=False) + "\n")
            f.flush()
            os.fsync(f.fileno())
    except OSError as exc:
        raise TetherEnvError(f"cannot write the journal {path}: {exc.strerror or exc}") from None


def read_journal(path: Path) -> tuple[dict, dict]:
    """(header, {key: result}) of a journal file. A last line cut short (a run killed while
    writing it) is dropped from the file with a note on stderr; any other bad line is a
    ConfigError naming it."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise TetherEnvError(f"cannot read the journal {path}: {exc.strerror or exc}") from None
    lines = raw.split(b"\n")
    complete, tail = lines[:-1], lines[-1]  # tail: bytes after the last newline
    records, good_end = [], 0
    for n, line in enumerate(complete, 1):
        rec = _parse(line)
        if rec is None:
            raise ConfigError(f"{path}: line {n} is not a journal record (strict JSON "
                              f"object); the file is damaged")
        records.append(rec)
        good_end += len(line) + 1
    if tail.strip():
        sys.stderr.write(f"note: {path}: ignoring a truncated last line ({len(tail)} "
                         f"bytes, a run killed while writing it)\n")
        _truncate(path, good_end)
    if not records or records[0].get("format") != FORMAT:
        raise ConfigError(f"{path}: not a tether-env journal (no header record on line 1)")
    header, done = records[0], {}
    for n, rec in enumerate(records[1:], 2):
        if not isinstance(rec.get("key"), str) or "result" not in rec:
            raise ConfigError(f"{path}: line {n} has no \"key\" and \"result\"")
        done[rec["key"]] = decode(rec["result"])
    return header, done


def _parse(line: bytes) -> dict | None:
    try:
        rec = json.loads(line.decode("utf-8"), parse_constant=_no_constant)
    except (UnicodeDecodeError, ValueError, RecursionError):
        return None
    return rec if isinstance(rec, dict) else None


def _no_constant(name: str):
    raise ValueError(f"{name} is not strict JSON")


def _truncate(path: Path, size: int) -> None:
    try:
        with open(path, "r+b") as f:
            f.truncate(size)
    except OSError as exc:
        raise TetherEnvError(f"cannot repair the journal {path}: {exc.strerror or exc}") from None


def check_header(old: dict, new: dict, path: Path) -> None:
    """ConfigError naming the first field where journal header `old` differs from `new`."""
    for key in ("version", "command", "git_revision", "package_version"):
        if old.get(key) != new.get(key):
            raise ConfigError(f"--resume: {path} was written with {key} {old.get(key)!r}, "
                              f"this run has {new.get(key)!r}; its cases cannot be reused "
                              f"(choose another --out)")
    diff = _first_difference(old.get("config"), new["config"], "config")
    if diff is not None:
        field, was, now = diff
        raise ConfigError(f"--resume: {path} was written with {field} = {_short(was)}, this "
                          f"run has {_short(now)}; resume with the same options or choose "
                          f"another --out")


def _first_difference(a: Any, b: Any, where: str):
    """(dotted field, a's value, b's value) of the first difference, or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in list(a) + [k for k in b if k not in a]:
            if key not in a or key not in b:
                return f"{where}.{key}", a.get(key, "(absent)"), b.get(key, "(absent)")
            diff = _first_difference(a[key], b[key], f"{where}.{key}")
            if diff is not None:
                return diff
        return None
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            diff = _first_difference(x, y, f"{where}[{i}]")
            if diff is not None:
                return diff
        return None
    return None if a == b else (where, a, b)


def _short(value: Any) -> str:
    text = json.dumps(value)
    return text if len(text) <= 80 else text[:77] + "..."

"""Result files written atomically: a temporary file beside the target, then a rename.

A run killed midway leaves either the previous file or the new one, never half of either.
Every writer of results (JSON, CSV, PNG, NetCDF, Markdown, model archives) goes through
`atomic_path`.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from tether_env.errors import TetherEnvError


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside `path`; on success it replaces `path` in one rename.

    The temporary name keeps the target's suffix (writers such as matplotlib and SB3 look at
    it). On any exception the temporary file is removed and `path` is left untouched.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        raise TetherEnvError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink()


def write_text(path: str | Path, text: str) -> Path:
    """Write UTF-8 `text` to `path` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_json(path: str | Path, payload: dict, indent: int | None = 1) -> Path:
    """Write strict JSON (NaN and infinities -> null) atomically."""
    from tether_env.jsonable import to_jsonable

    return write_text(path, json.dumps(to_jsonable(payload), allow_nan=False,
                                       indent=indent) + "\n")


def read_text(path: str | Path, what: str = "file") -> str:
    """UTF-8 text of `path`, or a TetherEnvError naming the file and what is wrong."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise TetherEnvError(f"{path}: no such {what}") from None
    except IsADirectoryError:
        raise TetherEnvError(f"{path}: is a directory, expected a {what}") from None
    except UnicodeDecodeError as exc:
        raise TetherEnvError(f"{path}: not UTF-8 text (byte {exc.start}); expected a "
                             f"{what}") from None
    except OSError as exc:
        raise TetherEnvError(f"{path}: cannot read ({exc.strerror or exc})") from None


def read_json(path: str | Path, what: str = "JSON file") -> Any:
    """Parsed strict JSON of `path`, or a TetherEnvError naming the file."""
    text = read_text(path, what)
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except (json.JSONDecodeError, ValueError, RecursionError) as exc:
        raise TetherEnvError(f"{path}: not valid JSON ({exc})") from None


def _reject_constant(name: str):
    raise ValueError(f"{name} is not strict JSON")


def make_dir(path: str | Path) -> Path:
    """Create the output directory (TetherEnvError if impossible)."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise TetherEnvError(f"cannot create the output directory {path}: "
                             f"{exc.strerror or exc}") from None
    return path

"""Result files: strict JSON written atomically, read with clear errors, output folders."""

from __future__ import annotations

import json
import os
from pathlib import Path

from tether_env.cli.common import to_jsonable
from tether_env.errors import TetherEnvError


def write_json(path: str | Path, payload: dict) -> Path:
    """Write strict JSON (NaN -> null) atomically: a crash leaves the previous file whole."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(json.dumps(to_jsonable(payload), allow_nan=False, indent=1) + "\n")
        os.replace(tmp, path)
    except OSError as exc:
        raise TetherEnvError(f"cannot write {path}: {exc.strerror or exc}") from None
    return path


def read_json(path: str | Path) -> dict:
    path = Path(path)
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise TetherEnvError(f"{path}: not found") from None
    except (OSError, json.JSONDecodeError) as exc:
        raise TetherEnvError(f"{path}: cannot read ({exc})") from None


def make_dir(path: str | Path) -> Path:
    """Create the output directory (TetherEnvError if impossible)."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise TetherEnvError(f"cannot create the output directory {path}: "
                             f"{exc.strerror or exc}") from None
    return path

"""Arrays computed once per machine: a small cache on disk for slow, deterministic results
(the Floquet tongue maps of the baselines and suites, tens of seconds per process).

An entry is keyed by its name, the caller's key text (e.g. the floater configuration's repr)
and a digest of the code and data it may depend on: every file of the `tether_env` package
and of `agents` (so any edit there invalidates every entry). Entries live in
$TETHER_ENV_CACHE_DIR, else $XDG_CACHE_HOME/tether_env, else ~/.cache/tether_env;
TETHER_ENV_CACHE_DIR=off disables the cache. An unreadable entry is recomputed; an
unwritable folder only costs the recomputation.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path

import numpy as np


def cache_dir() -> Path | None:
    """The cache folder (None when disabled)."""
    chosen = os.environ.get("TETHER_ENV_CACHE_DIR")
    if chosen == "off":
        return None
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tether_env"


@lru_cache(maxsize=1)
def code_digest() -> str:
    """SHA-256 of the path and bytes of every source and data file of the two packages."""
    import agents
    import tether_env

    h = hashlib.sha256()
    for package in (tether_env, agents):
        root = Path(package.__file__).parent
        for path in sorted(root.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                h.update(str(path.relative_to(root.parent)).encode())
                h.update(path.read_bytes())
    return h.hexdigest()


def _entry(name: str, key: str) -> Path | None:
    """The entry's file (None when the cache is disabled)."""
    folder = cache_dir()
    if folder is None:
        return None
    digest = hashlib.sha256(f"{name}\n{key}\n{code_digest()}".encode()).hexdigest()[:32]
    return folder / f"{name}-{digest}.npz"


def is_cached(name: str, key: str) -> bool:
    """Whether an entry of this name, key and code is stored (False when disabled)."""
    path = _entry(name, key)
    return path is not None and path.is_file()


def cached_arrays(name: str, key: str, compute: Callable[[], tuple]) -> tuple:
    """compute() (a tuple of arrays), or the stored result of the same name, key and code."""
    path = _entry(name, key)
    if path is None:
        return compute()
    folder = path.parent
    try:
        with np.load(path) as stored:
            return tuple(stored[f"a{i}"] for i in range(len(stored.files)))
    except (OSError, ValueError, KeyError):
        pass
    result = tuple(np.asarray(a) for a in compute())
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, suffix=".npz", delete=False) as tmp:
            np.savez(tmp, **{f"a{i}": a for i, a in enumerate(result)})
        os.replace(tmp.name, path)  # atomic: a concurrent reader sees all or nothing
    except OSError:
        pass
    return result

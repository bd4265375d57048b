"""Where a result came from: the source revision, the package version, the machine."""

from __future__ import annotations

import os
import platform
import subprocess
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=SOURCE, capture_output=True, text=True,
                             timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def git_revision() -> str | None:
    """`git rev-parse HEAD` of the source tree, or None (not a checkout, no git)."""
    return _git("rev-parse", "HEAD") or None


def git_dirty() -> bool | None:
    """Whether tracked files have uncommitted changes (None if unknown)."""
    status = _git("status", "--porcelain", "--untracked-files=no")
    return None if status is None else bool(status)


def package_version() -> str:
    import tether_env

    return tether_env.__version__


def machine() -> dict:
    """CPU count, numba threads and library versions of this process."""
    import gymnasium
    import numba
    import numpy

    return {"cpu_count": os.cpu_count(), "numba_threads": numba.get_num_threads(),
            "python": platform.python_version(), "platform": platform.platform(),
            "numpy": numpy.__version__, "numba": numba.__version__,
            "gymnasium": gymnasium.__version__}


def provenance() -> dict:
    return {"git_revision": git_revision(), "git_dirty": git_dirty(),
            "version": package_version(), "machine": machine()}

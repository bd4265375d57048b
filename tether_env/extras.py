"""Optional dependencies: import one, or say in one line which extra installs it.

The extras are those of pyproject.toml: `[train]` (stable-baselines3, torch), `[bem]`
(Capytaine), `[moordyn]` (MoorDyn), `[dev]` (pytest, hypothesis, ruff), `[video]`
(MoviePy and pygame: MP4 clips, RecordVideo and render_mode="human"), `[search]` (Optuna:
`tether-agents search`). Everything else the
code imports is a core dependency.
"""

from __future__ import annotations

import importlib

from tether_env.errors import TetherEnvError

EXTRAS = ("train", "bem", "moordyn", "dev", "video", "search")

# import name -> the package's name as its users know it
NAMES = {"stable_baselines3": "stable-baselines3", "torch": "PyTorch",
         "capytaine": "Capytaine", "moordyn": "MoorDyn", "moviepy": "MoviePy",
         "optuna": "Optuna"}


class MissingExtraError(TetherEnvError, ImportError):
    """An optional dependency is not installed (or does not import)."""


def missing_message(module: str, extra: str, feature: str, cause: str | None = None) -> str:
    """One line: "<feature> needs <Package>: pip install 'tether_env[<extra>]'" (+ cause)."""
    name = NAMES.get(module, module)
    line = f"{feature} needs {name}: pip install 'tether_env[{extra}]'"
    return f"{line} ({cause})" if cause else line


def require(module: str, extra: str, feature: str):
    """Import and return `module` (a package of the `extra` extra) for `feature`.

    Raises MissingExtraError (a TetherEnvError: the CLI exits 2 with its one line) if the
    module is missing or fails to import; the line names the extra to install.
    """
    if extra not in EXTRAS:
        raise ValueError(f"unknown extra {extra!r}; the extras are {', '.join(EXTRAS)}")
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        cause = None
        if getattr(exc, "name", None) != module:  # installed, but something it needs is not
            text = str(exc).strip()
            cause = f"import failed: {text.splitlines()[0] if text else type(exc).__name__}"
        raise MissingExtraError(missing_message(module, extra, feature, cause)) from None

"""Exceptions that carry a user-facing, one-line message (the CLI turns them into exit 2)."""


class TetherEnvError(Exception):
    """Base class for every error caused by the user's input, not by a bug."""


class ConfigError(TetherEnvError, ValueError):
    """A configuration file or value is invalid; the message names the field and the file."""


class HydroDataError(TetherEnvError, ValueError):
    """A hydrodynamic database is missing, truncated, foreign or inconsistent."""


class WaveError(TetherEnvError, ValueError):
    """Invalid wave or sea-state parameters (including beyond the breaking limit)."""


class SimulationError(TetherEnvError, RuntimeError):
    """The simulation left its physical validity (non-finite state, explosion)."""

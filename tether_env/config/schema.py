"""Turning a YAML mapping into a frozen dataclass, with errors that name the field and the file.

Every dataclass built here has fields of type float, int, str, bool, a nested dataclass or a
tuple of a nested dataclass. Unknown keys, missing required keys and wrong types are rejected.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from pathlib import Path
from typing import Any

import yaml

from tether_env.errors import ConfigError

MAX_INT = 10**9  # largest integer field accepted before the field's own bound is checked


def _type_name(tp: Any) -> str:
    return getattr(tp, "__name__", str(tp))


def build(cls: type, data: Any, where: str, source: str) -> Any:
    """Build dataclass `cls` from mapping `data`; `where` is the dotted field path for messages."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"{source}: '{where or cls.__name__}' must be a mapping, got {_kind(data)}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        allowed = ", ".join(sorted(fields))
        raise ConfigError(
            f"{source}: unknown key '{_join(where, unknown[0])}' (allowed here: {allowed})"
        )
    kwargs = {}
    for name, field in fields.items():
        path = _join(where, name)
        if name not in data:
            required = (field.default is dataclasses.MISSING
                        and field.default_factory is dataclasses.MISSING)
            if required:
                raise ConfigError(f"{source}: missing required key '{path}'")
            continue
        kwargs[name] = _convert(hints[name], data[name], path, source)
    return cls(**kwargs)


def _join(where: str, name: str) -> str:
    return f"{where}.{name}" if where else name


def _kind(value: Any) -> str:
    return type(value).__name__


def _convert(tp: Any, value: Any, path: str, source: str) -> Any:
    origin = typing.get_origin(tp)
    if origin is tuple:
        (item_tp, _ellipsis) = typing.get_args(tp)
        if not isinstance(value, list):
            raise ConfigError(f"{source}: '{path}' must be a list, got {_kind(value)}")
        return tuple(_convert(item_tp, v, f"{path}[{i}]", source) for i, v in enumerate(value))
    if origin is typing.Union:
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if value is None:
            return None
        return _convert(args[0], value, path, source)
    if dataclasses.is_dataclass(tp):
        return build(tp, value, path, source)
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{source}: '{path}' must be a number, got {_kind(value)} {value!r}")
        try:
            number = float(value)
        except OverflowError:
            raise ConfigError(f"{source}: '{path}' is too large for a number "
                              f"(about 10^{int(value.bit_length() * 0.30103)})") from None
        if not math.isfinite(number):
            raise ConfigError(f"{source}: '{path}' must be finite, got {value!r}")
        return number
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(
                f"{source}: '{path}' must be an integer, got {_kind(value)} {value!r}")
        if abs(value) > MAX_INT:
            raise ConfigError(f"{source}: '{path}' = {value:.3g} is out of range "
                              f"(|value| <= {MAX_INT:.0e})")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{source}: '{path}' must be true or false, got {value!r}")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{source}: '{path}' must be a string, got {_kind(value)} {value!r}")
        return value
    raise TypeError(f"unsupported config field type {_type_name(tp)} at {path}")  # a bug, not input


def builtin_names(directory: Path) -> list[str]:
    """Names (file stems) of the YAML configs shipped in `directory`."""
    return sorted(p.stem for p in Path(directory).glob("*.yaml"))


def resolve_yaml(name_or_path: str, directory: Path, what: str) -> Path:
    """A built-in config name (a YAML in `directory`) or a YAML path, as a file; ConfigError
    naming `what` ("floater", "agent config") otherwise."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.is_file():
            raise ConfigError(f"{what} file not found: {name_or_path}")
        return p
    builtin = Path(directory) / f"{name_or_path}.yaml"
    if builtin.is_file():
        return builtin
    raise ConfigError(f"unknown {what} '{name_or_path}': not a built-in "
                      f"({', '.join(builtin_names(directory))}) nor a YAML file")


MAX_YAML_BYTES = 1 << 20  # a config larger than 1 MiB is not a config


def read_yaml(path: Path, what: str) -> Any:
    """Parsed YAML of the UTF-8 file `path`; ConfigError naming the file otherwise (not
    UTF-8, too large, nested too deeply, not YAML, numbers YAML cannot hold)."""
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the {what} ({exc.strerror or exc})") from None
    if size > MAX_YAML_BYTES:
        raise ConfigError(f"{path}: {size} bytes is too large for a {what} "
                          f"(at most {MAX_YAML_BYTES} bytes)")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: the {what} is not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the {what} ({exc.strerror or exc})") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    except RecursionError:
        raise ConfigError(f"{path}: the {what} is nested too deeply") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits, a bad date
        raise ConfigError(f"{path}: a value YAML cannot hold ({exc})") from None

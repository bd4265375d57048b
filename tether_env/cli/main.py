"""`tether-env` entry point: a thin dispatcher over one module per command."""

from __future__ import annotations

import argparse
import importlib
import sys

from tether_env.errors import TetherEnvError

# command name -> module under tether_env.cli; each module has register(subparsers)
COMMANDS = ("info", "hydro", "decay", "regular", "waves", "envs", "stability", "rao", "sweep",
            "irregular", "bench")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        sys.stderr.write(f"tether-env: error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="tether-env", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"tether_env.cli.{name}").register(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        args.func(args)
    except TetherEnvError as exc:
        sys.stderr.write(f"tether-env: error: {exc}\n")
        return 2
    except BrokenPipeError:
        return 0
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

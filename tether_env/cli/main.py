"""`tether-env` entry point: a thin dispatcher over one module per command."""

from __future__ import annotations

import argparse
import importlib

from tether_env.cli.common import Parser, dispatch

# command name -> module under tether_env.cli; each module has register(subparsers)
COMMANDS = ("info", "hydro", "decay", "regular", "waves", "envs", "stability", "rao", "sweep",
            "irregular", "bench", "render", "scale")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="tether-env", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name in COMMANDS:
        importlib.import_module(f"tether_env.cli.{name}").register(sub)
    return parser


def main(argv=None) -> int:
    return dispatch(build_parser(), argv)


if __name__ == "__main__":
    raise SystemExit(main())

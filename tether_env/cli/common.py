"""Shared plumbing of the CLI: strict JSON output, floater arguments, error exits."""

from __future__ import annotations

import argparse
import json
import math
import sys

from tether_env.config.floater import FloaterConfig, load_floater
from tether_env.errors import TetherEnvError
from tether_env.jsonable import to_jsonable


def emit(args, payload: dict, human: str) -> None:
    """Print `payload` as one strict JSON object if --json was given, else `human`."""
    if getattr(args, "json", False):
        sys.stdout.write(json.dumps(to_jsonable(payload), allow_nan=False) + "\n")
    else:
        text = human.rstrip("\n") + "\n"
        # file names that are not valid UTF-8 reach Python as surrogates: print them escaped
        sys.stdout.write(text.encode("utf-8", "backslashreplace").decode("utf-8"))


def add_json_flag(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def add_floater_args(parser) -> None:
    """FLOATER positional and --pretension."""
    parser.add_argument("floater", metavar="FLOATER",
                        help="built-in floater name (spm, tlspar) or path to a floater YAML")
    parser.add_argument("--pretension", type=positive("--pretension"), default=None,
                        metavar="N",
                        help="install with another pretension (N): tether length and draft "
                             "change consistently; the nominal-draft BEM database is kept")


def floater_from_args(args) -> FloaterConfig:
    """Load the floater named on the command line, with --pretension applied."""
    cfg = load_floater(args.floater)
    if args.pretension is not None:
        cfg = cfg.with_pretension(args.pretension)
    return cfg


def _number(name: str, accept, needs: str):
    """argparse type: a finite float passing `accept`, with a message naming the option."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not (math.isfinite(value) and accept(value)):
            raise argparse.ArgumentTypeError(f"{name} must be {needs}, got {text}")
        return value

    return parse


def positive(name: str):
    """argparse type: a positive float, with a message naming the option."""
    return _number(name, lambda v: v > 0, "positive")


def non_negative(name: str):
    """argparse type: a finite float >= 0, with a message naming the option."""
    return _number(name, lambda v: v >= 0, "a non-negative number")


def fraction(name: str):
    """argparse type: a float within 0..1, with a message naming the option."""
    return _number(name, lambda v: 0.0 <= v <= 1.0, "within 0..1")


def bounded(name: str, most: float, least: float = 0.0, unit: str = "s"):
    """argparse type: a finite float in (least, most], the bound stated in the message."""
    return _number(name, lambda v: least < v <= most,
                   f"above {least:g} and at most {most:g} {unit}")


def duration(name: str = "--duration"):
    """argparse type: a run length (s), positive and at most budget.MAX_DURATION."""
    from tether_env.dynamics.budget import MAX_DURATION

    return bounded(name, MAX_DURATION)


def count(name: str, least: int = 1, most: int | None = None):
    """argparse type: an integer from `least` to `most` (None: 2**63 - 1, what numpy's
    seeds and sizes take), with a message naming the option and the bounds."""
    top = 2**63 - 1 if most is None else most

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"{name} must be at least {least}, got {text}")
        if value > top:
            raise argparse.ArgumentTypeError(f"{name} must be at most {top}, got {text}")
        return value

    return parse


def seed_arg(parser) -> None:
    """--seed N: a non-negative integer (default 0)."""
    parser.add_argument("--seed", type=count("--seed", 0), default=0, metavar="N",
                        help="random seed, a non-negative integer (default 0)")


PLOT_FORMATS = (".png", ".pdf", ".svg")


def plot_file(text: str) -> str:
    """argparse type of --plot FILE: a .png/.pdf/.svg file in an existing directory, not a
    directory itself (checked before the run, so a long run does not end in an error)."""
    import os

    path = os.path.expanduser(text)
    if os.path.isdir(path):
        raise argparse.ArgumentTypeError(f"--plot {text!r} is a directory; give a file name "
                                         f"such as {os.path.join(text, 'plot.png')!r}")
    if os.path.splitext(path)[1].lower() not in PLOT_FORMATS:
        raise argparse.ArgumentTypeError(f"--plot {text!r} must end in one of "
                                         f"{', '.join(PLOT_FORMATS)}")
    parent = os.path.dirname(path) or "."
    if not os.path.isdir(parent):
        raise argparse.ArgumentTypeError(f"--plot {text!r}: no directory {parent!r}")
    return text


def add_model_args(parser) -> None:
    """--model (ablation), --tether, --hydrostatics, --radiation and --dt of the simulator."""
    parser.add_argument("--model", choices=("full", "nc", "lm", "lmnc"), default="full",
                        help="ablation of physics.md section 5 (default full)")
    parser.add_argument("--tether", choices=("rigid", "elastic", "lumped"), default="elastic",
                        help="tether model (default elastic)")
    parser.add_argument("--hydrostatics", choices=("pitched", "heave", "nonlinear"),
                        default="pitched",
                        help="restoring of full and lm: the heaved and pitched hull (default), "
                             "V and GM from the heave alone, as the paper's model, or "
                             "'nonlinear': pitched plus the hydrostatic and incident-wave "
                             "pressure over the wetted hull under the wave (a fidelity "
                             "option; docs/model.md)")
    parser.add_argument("--radiation", choices=("memory", "constant"), default="memory",
                        help="radiation: state-space memory (default) or constant A, B at the "
                             "pitch natural frequency")
    parser.add_argument("--dt", type=positive("--dt"), default=None,
                        help="integration step (s); default from the tether stiffness")


def model_from_args(cfg, args):
    """The simulator model selected by add_model_args' options."""
    from tether_env.dynamics.model import build_model

    return build_model(cfg, tether=args.tether, ablation=args.model,
                       radiation=args.radiation, dt=args.dt, hydrostatics=args.hydrostatics)


def events_payload(events) -> dict:
    """JSON form of dynamics.simulator.Events."""
    return {"min_tension": events.min_tension, "max_tension": events.max_tension,
            "slack_time": events.slack_time, "slack_events": events.slack_events,
            "snap_load": events.snap_load, "first_slack": events.first_slack,
            "diverged": events.diverged}


class Parser(argparse.ArgumentParser):
    """argparse with the project's bad-input rule: one line on stderr, exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog.split()[0]}: error: {message}\n")
        raise SystemExit(2)


def dispatch(parser: argparse.ArgumentParser, argv=None) -> int:
    """Parse argv and run the chosen command: 0, or 2 with a one-line message for a
    TetherEnvError (bad input, unreadable file), 130 with one line for Ctrl-C; a closed
    stdout pipe is not an error."""
    try:
        args = parser.parse_args(argv)
        args.func(args)
    except TetherEnvError as exc:
        sys.stderr.write(f"{parser.prog}: error: {exc}\n")
        return 2
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        sys.stderr.write(f"{parser.prog}: interrupted\n")
        return 130
    return 0


def add_drift_arg(p) -> None:
    """--drift off|newman: the slow-drift surge force from the mean-drift sidecar."""
    p.add_argument("--drift", choices=("off", "newman"), default="off",
                   help="slow-drift wave force: newman (Newman's approximation from the "
                        "mean-drift coefficients of `tether-env hydro drift`, surge only) "
                        "or off (default)")

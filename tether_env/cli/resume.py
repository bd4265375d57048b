"""`--out FILE` and `--resume` of the long experiment commands (sweep, stability, irregular):
every finished case is appended to FILE (JSON Lines, `experiments.journal`) and a rerun
with `--resume` skips the cases FILE holds."""

from __future__ import annotations

import dataclasses


def add_resume_args(parser) -> None:
    parser.add_argument("--out", default=None, metavar="FILE.jsonl",
                        help="journal: append each finished case to FILE (JSON Lines, a "
                             "header with the run's configuration first), so an interrupted "
                             "run keeps them")
    parser.add_argument("--resume", action="store_true",
                        help="continue the journal --out FILE: skip the cases it holds (its "
                             "configuration must match this run's)")


def journal_from_args(args, command: str, cfg, **config):
    """The run's journal (in memory only without --out); `config` holds the options that
    decide the cases' results, beside the floater `cfg` itself."""
    from tether_env.experiments.journal import open_journal

    return open_journal(args.out, command, {"floater": dataclasses.asdict(cfg), **config},
                        resume=args.resume)


def model_options(args) -> dict:
    """The simulator options of add_model_args, for a journal's header."""
    return {k: getattr(args, k) for k in ("model", "tether", "hydrostatics", "radiation", "dt")}

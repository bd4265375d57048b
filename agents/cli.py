"""`tether-agents`: train PPO, benchmark it against the baselines, write the report; list
the policies (`policies`).

CONFIG is a built-in agent config (see agents/configs/) or a YAML path. Progress goes to
stderr; `--json` prints one strict JSON object on stdout; bad input exits 2 with one line.
`train` and `run` stop on SIGINT / SIGTERM after saving a checkpoint (exit 130 / 143) and
continue with `--resume`; `benchmark` keeps its finished results across reruns. A model file
is a pickle: loading one runs code, so benchmark only models you trust.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from tether_env.cli.common import Parser, count, dispatch, emit
from tether_env.errors import TetherEnvError
from tether_env.extras import require

PROG = "tether-agents"


def _progress(message: str) -> None:
    sys.stderr.write(message + "\n")
    sys.stderr.flush()


def _raw_stderr(text: str) -> None:
    sys.stderr.write(text)
    sys.stderr.flush()


def _config(args):
    from agents.config import load_config

    cfg = load_config(args.config)
    if getattr(args, "timesteps", None) is not None:
        cfg = cfg.with_timesteps(args.timesteps)
    if getattr(args, "episodes", None) is not None:
        cfg = cfg.with_episodes(args.episodes)
    return cfg


def _train_payload(result) -> dict:
    from agents.train import UNITS
    from agents.validation import UNITS as CURVE_UNITS

    return {"model": str(result.model_path),
            "vecnormalize": str(result.vecnormalize_path) if result.vecnormalize_path else None,
            "log": str(result.log_path), "timesteps": result.timesteps,
            "wall_time": result.wall_time, "episodes": result.episodes,
            "final_mean_return": result.final_mean_return,
            "validation": result.validation, "validation_baselines": result.validation_baselines,
            "units": {**UNITS, "wall_time": "s", "final_mean_return": "reward per episode",
                      "validation": CURVE_UNITS}}


def _model_path(args, out: Path) -> Path | None:
    """--model, else OUT/model.zip if training left one there, else None (baselines only)."""
    from agents.train import MODEL

    if args.model is not None:
        path = Path(args.model)
        if not path.is_file():
            raise TetherEnvError(f"--model: no such file {args.model}")
        return path
    if (out / MODEL).is_file():
        _progress(f"benchmark: using the trained model {out / MODEL}")
        return out / MODEL
    _progress("benchmark: no --model and no trained model in the output directory: "
              "baselines only")
    return None


def _bench_payload(payload: dict, out: Path) -> dict:
    from agents.benchmark import RESULTS, table

    return {"results": table(payload), "file": str(out / RESULTS), "seeds": payload["seeds"],
            "git_revision": payload["git_revision"], "units": payload["units"]}


def _human_table(rows: list[dict]) -> str:
    head = f"{'policy':16s} {'return':>18s} {'RMS pitch rad':>14s} {'sub-harm rad':>13s} " \
           f"{'effort c/cmax':>13s} {'max T N':>9s} {'term':>5s}"
    lines = [head]
    for r in rows:
        lines.append(f"{r['policy']:16s} {r['return']:9.2f} ± {r['return_std']:6.2f} "
                     f"{r['rms_pitch']:14.4g} {r['subharmonic_pitch']:13.4g} "
                     f"{r['damper_effort']:13.3f} {r['max_tension']:9.4g} "
                     f"{r['terminated']:5d}")
    return "\n".join(lines)


def _train(cfg, args):
    """Train (or resume); on SIGINT / SIGTERM one line and exit 130 / 143 after the
    checkpoint is saved."""
    from agents.train import TrainingInterrupted, train

    try:
        return train(cfg, args.out, progress=_progress, resume=args.resume,
                     line_writer=_raw_stderr, tty=sys.stderr.isatty())
    except TrainingInterrupted as exc:
        sys.stderr.write(f"{PROG}: {exc}\n")
        raise SystemExit(exc.exit_code) from None


def cmd_train(args) -> None:
    cfg = _config(args)
    require("stable_baselines3", "train", "tether-agents train")
    result = _train(cfg, args)
    emit(args, _train_payload(result),
         f"model {result.model_path}; {result.timesteps} steps in {result.wall_time:.0f} s")


def _is_suite(name: str) -> bool:
    """A built-in suite name, or a YAML file with a `cases` list (else: an agent config)."""
    from agents.suites import builtin_suites

    if name in builtin_suites():
        return True
    path = Path(name)
    if not path.is_file() or path.suffix not in (".yaml", ".yml"):
        return False
    from tether_env.config.schema import read_yaml

    data = read_yaml(path, "suite or agent config")
    return isinstance(data, dict) and "cases" in data


def _suite_table(rows: list[dict]) -> str:
    """Mean over the tongue rows per policy: reduction, score, energy."""
    import numpy as np

    by = {}
    for r in rows:
        by.setdefault(r["policy"], []).append(r)
    width = max([len(p) for p in by] + [6])
    lines = [f"{'policy':{width}s} {'cells':>5s} {'tongue':>6s} {'reduction':>9s} "
             f"{'score':>7s} {'energy J':>9s}"]
    for policy, rs in by.items():
        tongue = [r for r in rs if r["in_tongue"]]
        red = np.mean([r["subharmonic_reduction"] for r in tongue]) if tongue else float("nan")
        sc = np.mean([r["score"] for r in tongue]) if tongue else float("nan")
        lines.append(f"{policy:{width}s} {len(rs):5d} {len(tongue):6d} {red:9.3f} {sc:7.3f} "
                     f"{np.mean([r['actuator_energy'] for r in rs]):9.3g}")
    return "\n".join(lines)


def cmd_suite_benchmark(args) -> None:
    from agents.suite_runner import run_suite
    from agents.suites import load_suite

    if args.model is not None or args.episodes is not None:
        raise TetherEnvError("--model and --episodes belong to an agent config's benchmark; "
                             "a suite takes --policies")
    use_ray = args.ray is not None
    if use_ray:
        from agents.distribute import require_ray

        require_ray()
    suite = load_suite(args.config)
    payload = run_suite(suite, args.out, policies=args.policies, workers=args.workers,
                        use_ray=use_ray, ray_address=args.ray or None, progress=_progress)
    report = None
    if not args.no_report:
        from agents.suite_report import write_suite_report

        _progress("benchmark: writing the report")
        report = write_suite_report(args.out)
    emit(args, {"results": payload["results"], "suite": payload["suite"], "out": args.out,
                "report": report["report"] if report else None,
                "figures": report["figures"] if report else []},
         _suite_table(payload["results"]) + (f"\nreport: {report['report']}" if report else ""))


def cmd_benchmark(args) -> None:
    from agents.benchmark import run_benchmark

    if _is_suite(args.config):
        cmd_suite_benchmark(args)
        return
    if args.policies is not None or args.workers != 1 or args.ray is not None or \
            args.no_report:
        raise TetherEnvError("--policies, --workers, --ray and --no-report belong to a suite "
                             "benchmark "
                             f"(SUITE: a built-in suite or a suite YAML); {args.config} is an "
                             "agent config")
    cfg = _config(args)
    out = Path(args.out)
    model = _model_path(args, out)
    if model is not None:
        require("stable_baselines3", "train", "tether-agents benchmark of a PPO model")
    payload = run_benchmark(cfg, out, model_path=model, progress=_progress)
    emit(args, _bench_payload(payload, out), _human_table(_bench_payload(payload, out)["results"]))


def cmd_report(args) -> None:
    from agents.report import write_report
    from agents.suite_report import is_suite_folder, write_suite_report

    result = write_suite_report(args.dir) if is_suite_folder(args.dir) else \
        write_report(args.dir)
    emit(args, result, f"wrote {result['report']}")


def cmd_run(args) -> None:
    """Train from scratch (or --resume), benchmark on the config's suite restricted to the
    trained id (the model and the id's tuned baselines), write the suite report with the
    learning curve appended (`agents.mainjob`)."""
    import time

    from agents import mainjob

    cfg = _config(args)
    require("stable_baselines3", "train", "tether-agents run")
    out = Path(args.out)
    t0 = time.perf_counter()
    trained = _train(cfg, args)
    t1 = time.perf_counter()
    bench = mainjob.benchmark(cfg, out, trained.model_path, _progress)
    t2 = time.perf_counter()
    curve = mainjob.append_curve(out, trained)
    report = bench["report"]
    figures = list(report["figures"]) + ([curve] if curve else [])
    payload = bench["payload"]
    emit(args, {"train": _train_payload(trained), "suite": payload["suite"],
                "results": payload["results"], "report": report["report"],
                "figures": figures, "git_revision": payload.get("git_revision"),
                "wall_time": {"train": t1 - t0, "benchmark_and_report": t2 - t1,
                              "total": time.perf_counter() - t0},
                "units": {"wall_time": "s"}},
         _suite_table(payload["results"]) + f"\nreport: {report['report']}")


def _policies_table(rows: list[dict]) -> str:
    width = max(len(r["name"]) for r in rows)
    lines = [f"{'name':{width}s}  {'kind':8s}  description"]
    lines += [f"{r['name']:{width}s}  {r['kind']:8s}  {r['description']}" for r in rows]
    return "\n".join(lines)


def cmd_policies(args) -> None:
    from agents.policies import policy_list
    from tether_env.envs.registration import ENVS

    rows = policy_list()
    if args.env is not None:
        env = args.env.split(":", 1)[1] if args.env.startswith("tether_env:") else args.env
        if env not in ENVS:
            raise TetherEnvError(f"--env: unknown env id {args.env!r} (ids: {', '.join(ENVS)})")
        rows = [r for r in rows if r["env_id"] == env]
    emit(args, {"policies": rows}, _policies_table(rows))


def cmd_tune(args) -> None:
    """Grid-search the baselines' gains (agents.tuning); write or --check gains.json."""
    import json

    from agents import policies, tuning
    from tether_env.files import make_dir, write_json
    from tether_env.provenance import provenance

    names = tuning.tunable(args.baseline)
    shipped = policies.shipped_gains()
    revision = provenance().get("git_revision")
    results, searched, diffs = {}, {}, {}
    for name in names:
        src = tuning.source(name)
        if src not in searched:
            searched[src] = tuning.search(*src.split("/", 1), progress=_progress)
        results[name] = searched[src]
        if args.check:
            diffs[name] = tuning.differences(results[name], shipped.get(name))
    entries = {name: tuning.entry(r, revision, tuning.source(name))
               for name, r in results.items()}
    if args.out is not None:
        out = make_dir(args.out)
        write_json(out / "gains.json", {**shipped, **entries})
        write_json(out / "points.json", {name: r["points"] for name, r in searched.items()})
    payload = {"gains": {n: {"params": e["params"], "score": e["score"],
                             "trials": e["trials"]} for n, e in entries.items()},
               "check": None if not args.check else {
                   "reproduced": not any(diffs.values()),
                   "differences": {n: d for n, d in diffs.items() if d}},
               "file": None if args.out is None else str(Path(args.out) / "gains.json")}
    lines = [f"{n}: {json.dumps(e['params'])} score {e['score']:.4g}"
             for n, e in entries.items()]
    if args.check:
        lines += [f"{n}: differs: {'; '.join(d)}" for n, d in diffs.items() if d] or \
            ["the search reproduces the shipped gains"]
    emit(args, payload, "\n".join(lines))
    if args.check and any(diffs.values()):
        raise SystemExit(1)


def cmd_search(args) -> None:
    """Optuna search of the PPO settings (agents.search)."""
    from agents.search import search
    from agents.train import TrainingInterrupted

    cfg = _config(args)
    require("stable_baselines3", "train", "tether-agents search")
    require("optuna", "search", "tether-agents search")
    try:
        summary = search(cfg, args.out, args.trials, args.trial_timesteps, seed=args.seed,
                         progress=_progress)
    except TrainingInterrupted as exc:
        sys.stderr.write(f"{PROG}: search interrupted in a trial ({exc.signum}); finished "
                         f"trials are kept in {args.out}, rerun the command to go on\n")
        raise SystemExit(exc.exit_code) from None
    best = summary["best"]
    emit(args, summary, "no trial finished" if best is None else
         f"best trial {best['number']}: score {best['score']:.4f}, "
         f"{json.dumps(best['params'])}; {Path(args.out) / 'best.yaml'}")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog=PROG, description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)

    def common(p, out=True):
        p.add_argument("config", metavar="CONFIG",
                       help="built-in agent config (spm_damper) or a YAML path")
        if out:
            p.add_argument("--out", required=True, metavar="DIR", help="output directory")
        p.add_argument("--json", action="store_true", help="print one JSON object on stdout")

    def add_resume(p):
        p.add_argument("--resume", action="store_true",
                       help="continue the run in DIR from its newest checkpoint (without it, "
                            "a DIR holding a run is an error)")

    p = sub.add_parser("train", help="train PPO; model, checkpoints and log into DIR")
    common(p)
    p.add_argument("--timesteps", type=count("--timesteps"), metavar="N",
                   help="override total_timesteps")
    add_resume(p)
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("benchmark", help="evaluate policies on a suite's cases and seeds "
                       "(SUITE: quick, paper, full or a suite YAML), or the baselines and PPO "
                       "on an agent config's seeded episodes")
    common(p)
    p.add_argument("--policies", nargs="+", metavar="NAME|PATH",
                   help="suite: policies to run (default every baseline of every env id, on the "
                        "both-actuator ids only their combinations; "
                        "the passive baseline of each env id always runs)")
    p.add_argument("--no-report", action="store_true",
                   help="a suite benchmark: do not write DIR/report.md and its figures")
    p.add_argument("--workers", type=count("--workers"), default=1, metavar="N",
                   help="suite: local worker processes (default 1: in this process)")
    p.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="suite: distribute the batches on Ray (ray.init(ADDRESS); no "
                        "address: a local instance); needs tether_env[ray]")
    p.add_argument("--model", metavar="PATH", help="PPO model .zip (default DIR/model.zip); its "
                   "statistics of the same step are read beside it. Loading runs pickle: "
                   "trusted files only")
    p.add_argument("--episodes", type=count("--episodes"), metavar="N",
                   help="override benchmark.episodes")
    p.set_defaults(func=cmd_benchmark)

    p = sub.add_parser("report", help="write DIR/report.md and its PNG figures")
    p.add_argument("dir", metavar="DIR", help="directory holding benchmark.json")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("policies", help="list the policies agents.load_policy knows")
    p.add_argument("--env", metavar="ENV_ID", help="only the policies of this env id")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.set_defaults(func=cmd_policies)

    p = sub.add_parser("tune", help="grid-search the baselines' gains on the tuning cells")
    p.add_argument("baseline", nargs="*", metavar="BASELINE",
                   help="a baseline (e.g. skyhook: on every id) or <env_id>/<baseline>; "
                        "default: every tunable one")
    p.add_argument("--out", metavar="DIR", help="write DIR/gains.json (the shipped entries "
                   "with these replaced) and DIR/points.json (every grid point's result)")
    p.add_argument("--check", action="store_true", help="exit 1, listing the differences, "
                   "unless the search reproduces the shipped agents/gains.json")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.set_defaults(func=cmd_tune)

    p = sub.add_parser("search", help="Optuna search of the PPO settings: trials trained "
                       "from scratch, scored on the validation cells; resumable")
    common(p)
    p.add_argument("--trials", type=count("--trials"), required=True, metavar="N",
                   help="finished trials wanted (a rerun continues the study in DIR)")
    p.add_argument("--timesteps", dest="trial_timesteps", type=count("--timesteps"),
                   required=True, metavar="T", help="training budget of every trial")
    p.add_argument("--seed", type=count("--seed", 0), default=0, metavar="S",
                   help="the sampler's seed (trials train with the config's seed)")
    p.set_defaults(func=cmd_search)

    p = sub.add_parser("run", help="train, benchmark on the config's suite (its id only) and "
                       "report with the learning curve: the main job")
    common(p)
    p.add_argument("--timesteps", type=count("--timesteps"), metavar="N",
                   help="override total_timesteps")
    add_resume(p)
    p.set_defaults(func=cmd_run)
    return parser


def main(argv=None) -> int:
    return dispatch(build_parser(), argv)


if __name__ == "__main__":
    raise SystemExit(main())

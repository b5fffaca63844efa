"""``tacnav batch``: every scenario x strategy x seed, each run in its own process, resumable."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

HELP = "run many scenarios x strategies x seeds in parallel; results in DIR/results.sqlite, summary.md"
DESCRIPTION = (
    "Run every combination of SCENARIO files (and --family draws) x --strategies x --seeds, each run "
    "in a fresh worker process, a few at a time (--workers) or on a Dask cluster (--scheduler). "
    "Each run is recorded as it ends in DIR/results.sqlite and DIR/results.csv; an interrupted batch "
    "loses no finished run, and the same command again makes only the runs not yet recorded. At the "
    "end, DIR/summary.md and DIR/summary.png compare the strategies (success rate with 95% CI, "
    "simulated time, distance, replans, navigations, failures by kind). Exit code 0 when every run "
    "was recorded and none ended in error, 1 when some run ended in error, 2 for bad input, "
    "130 when interrupted."
)


def _positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {v}")
    return v


def _positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, not {v:g}")
    return v


def add_arguments(p):
    p.add_argument("scenarios", nargs="*", metavar="SCENARIO", help="scenario files, e.g. scenarios/*.yaml")
    p.add_argument("--family", action="append", default=[], metavar="FILE",
                   help="a scenario family: each seed draws one concrete scenario (repeatable), "
                   "e.g. scenarios/families/irst_disturbed.yaml")
    p.add_argument("--strategies", nargs="+", metavar="FILE",
                   help="strategy .pl files to compare (a bare name is a shipped strategy, e.g. reactive.pl); "
                   "default: each scenario's own strategy")
    p.add_argument("--seeds", metavar="SEEDS",
                   help="seeds: 1-50, 3, 1,4,9 or 1-10,20-25 (default: a scenario file's own seed; "
                   "seeds 1-10 for a family)")
    p.add_argument("--workers", type=_positive_int, metavar="N",
                   help=f"runs at once on this machine (default: the number of cores, {os.cpu_count()})")
    p.add_argument("--out", metavar="DIR",
                   help="batch directory (default runs/batch-<first scenario or family>); "
                   "the same DIR resumes a batch")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="send the runs to a Dask distributed scheduler, e.g. tcp://10.0.0.5:8786 "
                   "(workers need tacnav installed and the scenario files at the same paths)")
    p.add_argument("--wall-limit", type=_positive_float, metavar="S",
                   help="each run's wall-clock limit in seconds: past it the run ends as timeout, "
                   "with its trace (default 300)")
    p.add_argument("--hard-timeout", type=_positive_float, metavar="S",
                   help="kill a run's process after S wall seconds and record it as timeout "
                   "(default: the wall limit + 30)")
    p.add_argument("--sandbox", action="store_true",
                   help="load the strategies with SWI-Prolog's library(sandbox)")
    p.add_argument("--pictures", action="store_true",
                   help="also draw each run's trajectory.png under DIR/runs/RUN_ID/ (slower)")
    p.add_argument("--retry-errors", action="store_true",
                   help="make again the recorded runs whose outcome is error")
    p.add_argument("--quiet", action="store_true", help="no progress display; print only the summary")


def default_out(args) -> Path:
    first = (args.scenarios or args.family)[0]
    return Path("runs") / f"batch-{Path(first).stem}"


def main(args) -> int:
    from planning.errors import TacnavError

    from ..batch import DEFAULT_WALL_LIMIT, parse_seeds, plan_runs, run_batch, vet_strategies
    from ..batch_store import StoreError

    if not args.scenarios and not args.family:
        print("tacnav batch: give scenario files and/or --family files", file=sys.stderr)
        return 2
    try:
        seeds = parse_seeds(args.seeds) if args.seeds else None
        specs = plan_runs(
            args.scenarios, families=args.family, strategies=args.strategies, seeds=seeds,
            sandbox=args.sandbox, wall_limit=args.wall_limit or DEFAULT_WALL_LIMIT, pictures=args.pictures,
        )
        vet_strategies(specs, sandbox=args.sandbox)
    except TacnavError as exc:
        print(f"tacnav batch: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else default_out(args)
    if args.scheduler:
        try:
            import distributed  # noqa: F401
        except ImportError:
            print("tacnav batch: --scheduler needs dask distributed: pip install 'tacnav[cluster]'",
                  file=sys.stderr)
            return 2
    print(f"batch: {len(specs)} run{'s' if len(specs) != 1 else ''} -> {out}/", file=sys.stderr)
    try:
        report = run_batch(
            specs, out, workers=args.workers, scheduler=args.scheduler, hard_timeout=args.hard_timeout,
            retry_errors=args.retry_errors, progress=not args.quiet,
            echo=lambda line: print(line, file=sys.stderr, flush=True),
        )
    except StoreError as exc:
        print(f"tacnav batch: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        if args.scheduler:
            print(f"tacnav batch: cannot reach the scheduler {args.scheduler}: {exc}", file=sys.stderr)
            return 2
        raise
    if report.summary:
        print(report.summary)
    print(f"wrote {out}/results.sqlite, results.csv, summary.md, summary.png "
          f"({report.made} runs made, {report.skipped} already done, {report.elapsed:.0f} s)", file=sys.stderr)
    if report.interrupted:
        return 130
    return 1 if report.outcomes.get("error") else 0

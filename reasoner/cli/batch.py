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
    "simulated time, distance, replans, navigations, failures by kind). A run that the cluster or the "
    "machine failed to make (a lost Dask scheduler or worker, a process that could not start) is not "
    "recorded: it is left undone, and the same command again makes it. Each run's process has a memory "
    "and a CPU-time cap (--memory-limit, --cpu-limit): a run past one ends as error, the cap as its "
    "reason, and the others go on. Exit code 0 when every run was recorded and none ended in error, "
    "1 when some run ended in error or was left undone, 2 for bad input or a results store that cannot be used (damaged, locked, full), 130 when interrupted."
)

#: The most worker processes at once on this machine.
MAX_WORKERS = 1024


def _workers(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if not 1 <= v <= MAX_WORKERS:
        raise argparse.ArgumentTypeError(f"must be from 1 to {MAX_WORKERS}, not {v}")
    return v


def _seconds(limit):
    def check(text):
        from reasoner.batch.plan import BatchError, check_seconds

        try:
            return check_seconds(text, "", limit=limit)
        except BatchError as exc:
            raise argparse.ArgumentTypeError(str(exc).lstrip(": ")) from None

    return check


def _memory(text):
    from reasoner.batch.caps import CapError, parse_size

    try:
        return parse_size(text, "")
    except CapError as exc:
        raise argparse.ArgumentTypeError(str(exc).lstrip(": ")) from None


def _cpu(text):
    from reasoner.batch.caps import CapError, parse_cpu

    try:
        return parse_cpu(text, "")
    except CapError as exc:
        raise argparse.ArgumentTypeError(str(exc).lstrip(": ")) from None


def add_cap_arguments(p, *, default_memory: str, default_cpu: str) -> None:
    """``--memory-limit`` and ``--cpu-limit``, as ``run``, ``batch`` and ``replay`` take them."""
    p.add_argument("--memory-limit", type=_memory, metavar="SIZE",
                   help="cap each run's process at SIZE of address space, e.g. 2G, 500M, 1.5GB (powers of "
                   "1024), or none: a run past it ends as error with reason memory_limit(SIZE) "
                   f"(default: {default_memory})")
    p.add_argument("--cpu-limit", type=_cpu, metavar="SECONDS",
                   help="cap each run's process at SECONDS of CPU time (whole seconds, or none): a run past "
                   f"it ends as error with reason cpu_limit(SECONDS s) (default: {default_cpu})")


def _scheduler(text):
    from reasoner.batch.pool import ClusterError, check_scheduler_address

    try:
        return check_scheduler_address(text)
    except ClusterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _one_line_errors(parser) -> None:
    """A bad option is one line on stderr and exit code 2, like every other bad input."""

    def error(message):
        parser.exit(2, f"{parser.prog}: {message} (see {parser.prog} --help)\n")

    parser.error = error


def add_arguments(p):
    from reasoner.batch.plan import MAX_SEED, MAX_SEEDS, MAX_WALL_LIMIT, HARD_TIMEOUT_GRACE

    _one_line_errors(p)
    p.add_argument("scenarios", nargs="*", metavar="SCENARIO", help="scenario files, e.g. scenarios/*.yaml")
    p.add_argument("--family", action="append", default=[], metavar="FILE",
                   help="a scenario family: each seed draws one concrete scenario (repeatable), "
                   "e.g. scenarios/families/irst_disturbed.yaml")
    p.add_argument("--strategies", nargs="+", metavar="FILE",
                   help="strategy .pl files to compare (a bare name is a shipped strategy, e.g. reactive.pl); "
                   "default: each scenario's own strategy")
    p.add_argument("--seeds", metavar="SEEDS",
                   help="seeds: 1-50, 3, 1,4,9 or 1-10,20-25 (default: a scenario file's own seed; "
                   f"seeds 1-10 for a family); each from 0 to {MAX_SEED}, at most {MAX_SEEDS} of them")
    p.add_argument("--workers", type=_workers, metavar="N",
                   help=f"runs at once on this machine, 1 to {MAX_WORKERS} "
                   f"(default: the number of cores, {os.cpu_count()})")
    p.add_argument("--out", metavar="DIR",
                   help="batch directory (default runs/batch-<first scenario or family>); "
                   "the same DIR resumes a batch")
    p.add_argument("--scheduler", type=_scheduler, metavar="ADDRESS",
                   help="send the runs to a Dask distributed scheduler, e.g. tcp://10.0.0.5:8786 "
                   "(workers need tacnav installed and the scenario files at the same paths); a task lost "
                   "with its worker is submitted again (twice at most), the runs still pending when the "
                   "scheduler is lost are left undone")
    p.add_argument("--wall-limit", type=_seconds(MAX_WALL_LIMIT), metavar="S",
                   help="each run's wall-clock limit in seconds: past it the run ends as timeout, "
                   f"with its trace (default 300, at most {MAX_WALL_LIMIT:g})")
    p.add_argument("--hard-timeout", type=_seconds(MAX_WALL_LIMIT + HARD_TIMEOUT_GRACE), metavar="S",
                   help="kill a run's process after S wall seconds and record it as timeout "
                   f"(default: the wall limit + {HARD_TIMEOUT_GRACE:g}, at most "
                   f"{MAX_WALL_LIMIT + HARD_TIMEOUT_GRACE:g})")
    add_cap_arguments(p, default_memory="the machine's memory less 1 GB, shared among the --workers; on a Dask "
                      "worker, its memory_limit shared among its threads",
                      default_cpu=f"the wall limit + {HARD_TIMEOUT_GRACE:g}")
    p.add_argument("--run-start", choices=("warm", "cold"), default="warm",
                   help="how each run's process starts on this machine: warm (the default) forks it from a "
                   "server that has the Prolog engine started, so that a run pays no start-up; cold forks it "
                   "from one with only the Python modules imported, each run starting its own engine (as "
                   "before). Either way each run has a process, an engine state and caps of its own, and the "
                   "results are the same")
    p.add_argument("--sandbox", action="store_true",
                   help="load the strategies with SWI-Prolog's library(sandbox)")
    p.add_argument("--pictures", action="store_true",
                   help="also draw each run's trajectory.png under DIR/runs/RUN_ID/ (slower)")
    p.add_argument("--retry-errors", action="store_true",
                   help="make again the recorded runs whose outcome is error")
    p.add_argument("--learn", action="store_true",
                   help="a learning batch: each strategy's seeds are run in order, each run starting from the "
                   "experience of the ones before (one store per strategy, DIR/experience/<strategy>.sqlite, "
                   "never shared); summary.md and summary.png add a learning curve per strategy")
    p.add_argument("--experience", metavar="FILE",
                   help="with --learn: an experience store every strategy's sequence starts from (copied, "
                   "never written)")
    p.add_argument("--quiet", action="store_true", help="no progress display; print only the summary")


def _check_experience(path) -> None:
    """The --experience file is an experience store that can be read (ExperienceError, one line, if not)."""
    from planning.experience import ExperienceError, ExperienceStore

    if not Path(path).is_file():
        raise ExperienceError(f"--experience {path}: no such file")
    with ExperienceStore(path) as store:
        store.map_name, store.records_known  # noqa: B018 - reading them checks the file


def default_out(args) -> Path:
    first = (args.scenarios or args.family)[0]
    return Path("runs") / f"batch-{Path(first).stem}"


def main(args) -> int:
    from planning.errors import TacnavError

    from reasoner.batch.plan import DEFAULT_WALL_LIMIT, parse_seeds, plan_runs, run_batch, vet_strategies
    from reasoner.batch.store import StoreError

    if not args.scenarios and not args.family:
        print("tacnav batch: give scenario files and/or --family files", file=sys.stderr)
        return 2
    if args.experience and not args.learn:
        print("tacnav batch: --experience needs --learn (a batch's runs share experience only in a "
              "learning batch)", file=sys.stderr)
        return 2
    if args.learn and args.scheduler:
        print("tacnav batch: --learn makes each strategy's runs one after the other on this machine; "
              "it does not take --scheduler", file=sys.stderr)
        return 2
    try:
        if args.experience:
            _check_experience(args.experience)
        seeds = parse_seeds(args.seeds) if args.seeds else None
        specs = plan_runs(
            args.scenarios, families=args.family, strategies=args.strategies, seeds=seeds,
            sandbox=args.sandbox, wall_limit=args.wall_limit or DEFAULT_WALL_LIMIT, pictures=args.pictures,
            memory_limit=args.memory_limit, cpu_limit=args.cpu_limit,
            learn=args.learn, experience=args.experience,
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
            retry_errors=args.retry_errors, progress=not args.quiet, run_start=args.run_start,
            echo=lambda line: print(line, file=sys.stderr, flush=True),
            learn=args.learn, experience=args.experience,
        )
    except (StoreError, TacnavError) as exc:
        print(f"tacnav batch: {exc}", file=sys.stderr)
        return 2
    if report.summary:
        print(report.summary)
    undone = f", {report.undone} left undone (the same command again makes them)" if report.undone else ""
    print(f"wrote {out}/results.sqlite, results.csv, summary.md, summary.png, index.html "
          f"({report.made} runs made, {report.skipped} already done{undone}, {report.elapsed:.0f} s)",
          file=sys.stderr)
    if report.interrupted:
        return 130
    return 1 if report.outcomes.get("error") or report.undone else 0

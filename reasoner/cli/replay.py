"""``tacnav replay``: make one stored run of a batch again and show its trace."""

from __future__ import annotations

import difflib
import sys
from pathlib import Path

from .run import positive_seconds

HELP = "re-run one run of a batch (same scenario, strategy, seed) and show its steps and trace"
DESCRIPTION = (
    "Look RUN_ID up in DIR/results.sqlite, make the same run again (same scenario, strategy, seed "
    "and limits, caps included) in a child process, as tacnav run does, printing one line per "
    "tactic step, then the trace tree, and say whether the new result matches the stored one (it should: runs are "
    "deterministic). Writes the run's files, trajectory.png and run.html included, to --out (default "
    "DIR/replay/RUN_ID/), checked before the run starts; DIR/index.html then links the run to its run.html. Exit code 0 for success, 1 for another "
    "outcome, 2 for bad input."
)

#: Fields that may differ between two makings of the same run.
VOLATILE = ("wall_time",)


def add_arguments(p):
    from .batch import _one_line_errors, add_cap_arguments

    _one_line_errors(p)
    p.add_argument("directory", metavar="DIR", help="a batch directory")
    p.add_argument("run_id", metavar="RUN_ID", help="a run id, as in DIR/results.csv, e.g. irst_printer-reactive-7")
    p.add_argument("--out", metavar="DIR", help="where to write the run's files (default DIR/replay/RUN_ID/)")
    p.add_argument("--gui", action="store_true", help="open a pybullet window (needs a display)")
    p.add_argument("--animate", action="store_true", help="also write run.gif")
    p.add_argument("--wall-limit", type=positive_seconds, metavar="S",
                   help="the run's wall-clock limit in seconds (default: the stored run's)")
    p.add_argument("--hard-timeout", type=positive_seconds, metavar="S",
                   help="kill the run's process after S wall seconds and record the run as timeout "
                   "(default: the wall limit + 30)")
    add_cap_arguments(p, default_memory="the stored run's, else the machine's memory less 1 GB",
                      default_cpu="the stored run's, else the wall limit + 30")
    p.add_argument("--quiet", action="store_true", help="do not print the steps as they happen")


def differences(stored: dict, new: dict) -> list[str]:
    """The result fields whose values differ (ignoring :data:`VOLATILE` ones)."""
    keys = sorted((set(stored) | set(new)) - set(VOLATILE) - {"trace_text", "out_dir", "note"})
    return [k for k in keys if stored.get(k) != new.get(k)]


def main(args) -> int:
    from planning.errors import TacnavError

    from reasoner.batch.plan import code_version, load_spec
    from reasoner.batch.store import ResultStore, StoreError
    from reasoner.batch.supervised import run_supervised
    from reasoner.run.runner import prepare_out_dir
    from reasoner.run.scenario import scenario_from_dict

    d = Path(args.directory)
    if not (d / "results.sqlite").is_file():
        print(f"tacnav replay: {d}: no results.sqlite here (not a batch directory)", file=sys.stderr)
        return 2
    try:
        with ResultStore(d) as store:
            row = store.get(args.run_id)
            ids = store.run_ids()
        if row is None:
            near = difflib.get_close_matches(args.run_id, ids, n=3, cutoff=0.5)
            hint = f" (did you mean {', '.join(near)}?)" if near else f" ({len(ids)} runs recorded, see {d}/results.csv)"
            print(f"tacnav replay: no run {args.run_id!r} in {d}{hint}", file=sys.stderr)
            return 2
        spec = load_spec(row)
        sc = scenario_from_dict(spec.data, source=spec.source, base_dir=spec.base_dir, path=spec.path)
        sc = sc.with_overrides(strategy=spec.strategy, seed=spec.seed)
        out = prepare_out_dir(Path(args.out) if args.out else d / "replay" / spec.run_id,
                              option="--out" if args.out else "output folder")
        print(f"replaying {spec.run_id} (stored outcome: {row['outcome']})", flush=True)
        run = dict(spec.to_dict(), out_dir=str(out.resolve()), gui=args.gui, animate=args.animate,
                   echo=not args.quiet, pictures=True, wall_limit=args.wall_limit or spec.wall_limit)
        for cap in ("memory_limit", "cpu_limit"):
            if getattr(args, cap) is not None:
                run[cap] = getattr(args, cap)
        result = run_supervised(run, sc, hard_timeout=args.hard_timeout)
    except (TacnavError, StoreError) as exc:
        print(f"tacnav replay: {exc}", file=sys.stderr)
        return 2
    print()
    print("trace:")
    print(result.get("trace_text", ""))
    diff = differences(row["result"], result)
    if row["outcome"] in ("error", "timeout") and not row["result"].get("sim_time"):
        print(f"\nstored run ended as {row['outcome']} ({row['reason']}); this time: {result['outcome']}")
    elif diff:
        print(f"\nthis run differs from the stored one in: {', '.join(diff)}")
        for k in diff:
            print(f"  {k}: stored {row['result'].get(k)!r}, now {result.get(k)!r}")
        now = code_version()
        if row.get("code_version") and row["code_version"] != now:
            print(f"  (the tacnav code changed since the stored run: version {row['code_version']} then, {now} now)")
    else:
        print(f"\nsame result as the stored run ({result['outcome']}; only wall_time may differ)")
    print(f"outcome {result['outcome']}" + (f": {result['reason']}" if result.get("reason") else "")
          + f"; wrote {out}/")
    _refresh_index(d)
    return 0 if result["outcome"] == "success" else 1


def _refresh_index(d: Path) -> None:
    """Write DIR/index.html again, so that it links the replayed run's run.html (a failure only says so)."""
    from reasoner.batch.store import ResultStore, StoreError
    from reasoner.batch.summary import write_index

    try:
        with ResultStore(d, readonly=True) as store:
            rows = store.rows()
        write_index(d, rows)
    except (StoreError, OSError) as exc:
        print(f"tacnav replay: could not write {d / 'index.html'} ({exc})", file=sys.stderr)

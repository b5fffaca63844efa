"""``tacnav replay``: make one stored run of a batch again and show its trace."""

from __future__ import annotations

import difflib
import shutil
import sys
from pathlib import Path

from .run import add_experience_argument, experience_path, gui_unavailable, positive_seconds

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
    p.add_argument("--plans", choices=("auto", "all", "last", "none"), default="auto",
                   help="the planned paths trajectory.png draws: auto (default: every plan up to 6, else the "
                   "first and the last 5), all, last, none")
    p.add_argument("--animate", action="store_true", help="also write run.gif")
    p.add_argument("--wall-limit", type=positive_seconds, metavar="S",
                   help="the run's wall-clock limit in seconds (default: the stored run's)")
    p.add_argument("--hard-timeout", type=positive_seconds, metavar="S",
                   help="kill the run's process after S wall seconds and record the run as timeout "
                   "(default: the wall limit + 30)")
    add_cap_arguments(p, default_memory="the stored run's, else the machine's memory less 1 GB",
                      default_cpu="the stored run's, else the wall limit + 30")
    add_experience_argument(p)
    p.add_argument("--quiet", action="store_true", help="do not print the steps as they happen")


def differences(stored: dict, new: dict) -> list[str]:
    """The result fields whose values differ (ignoring :data:`VOLATILE` ones)."""
    keys = sorted((set(stored) | set(new)) - set(VOLATILE) - {"trace_text", "out_dir", "note", "learn_index"})

    def same(k):
        a, b = stored.get(k), new.get(k)
        if k == "experience" and isinstance(a, dict) and isinstance(b, dict):  # the store's copy lives elsewhere
            return {**a, "file": None} == {**b, "file": None}
        return a == b

    return [k for k in keys if not same(k)]


def main(args) -> int:
    from planning.errors import TacnavError

    from reasoner.batch.plan import code_version, load_spec
    from reasoner.batch.store import ResultStore, StoreError
    from reasoner.batch.supervised import run_supervised
    from reasoner.run.runner import prepare_out_dir
    from reasoner.run.scenario import scenario_from_dict

    if args.gui and (why := gui_unavailable()):
        print(f"tacnav replay: {why}", file=sys.stderr)
        return 2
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
                   plans=args.plans,
                   echo=not args.quiet, pictures=True, wall_limit=args.wall_limit or spec.wall_limit)
        if args.experience is not None:
            run["experience"] = experience_path(args.experience)
        elif spec.experience:  # a learning batch's run: from a copy of the store as it was before the run
            copy = out / "experience.sqlite"
            copy.unlink(missing_ok=True)
            if Path(spec.experience).is_file():
                shutil.copyfile(spec.experience, copy)
            run["experience"] = str(copy.resolve())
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

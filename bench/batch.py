"""Benchmark of the batch runner: runs per minute with 1 and 2 worker processes, same run.

The same 40-run batch (the IRST family ``irst_disturbed``, seeds 1-40, with the
reactive strategy) is made twice in fresh directories, once with ``--workers 1``
and once with ``--workers 2``; the ratio of their rates is the parallel speed-up
(goal: at least 1.8 on 2 cores), next to the machine's own floor measured in
the same run (CPU-bound processes sharing nothing, 1 then 2 at a time), since the
machine is shared and its spare second core comes and goes. Also: the median wall time of one IRST run
(``tacnav run scenarios/irst_printer.yaml`` as a fresh process, start-up included,
and the run's own ``wall_time``). Writes the ``batch`` section of BENCHMARKS.md.

Usage: ``.venv/bin/python bench/batch.py [--runs 40]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from _record import record  # noqa: E402

FAMILY = ROOT / "scenarios" / "families" / "irst_disturbed.yaml"
IRST = ROOT / "scenarios" / "irst_printer.yaml"
GOAL = 1.8


def one_batch(out: Path, workers: int, runs: int) -> tuple[float, dict]:
    """Make the batch with ``workers`` processes; return (wall seconds, outcome counts)."""
    cmd = [sys.executable, "-m", "reasoner.cli", "batch", "--family", str(FAMILY), "--seeds", f"1-{runs}",
           "--strategies", "reactive.pl", "--workers", str(workers), "--out", str(out), "--quiet"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode not in (0, 1):
        sys.exit(f"bench/batch.py: batch failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    import sqlite3

    with sqlite3.connect(out / "results.sqlite") as db:
        counts = dict(db.execute("SELECT outcome, COUNT(*) FROM runs GROUP BY outcome").fetchall())
        n = sum(counts.values())
        walls = [w for (w,) in db.execute("SELECT wall_time FROM runs WHERE wall_time IS NOT NULL")]
    if n != runs:
        sys.exit(f"bench/batch.py: expected {runs} rows, found {n}")
    counts["_median_run_wall"] = statistics.median(walls) if walls else float("nan")
    return elapsed, counts


_SPIN = "s = 0\nfor i in range(6_000_000):\n    s += i * i\n"


def cpu_floor(n_tasks: int = 4) -> tuple[float, float]:
    """The machine's own parallel floor at this moment: ``n_tasks`` CPU-bound Python processes
    (no I/O, nothing shared) run one at a time, then two at a time; (time 1, time 2)."""
    def go(width):
        t0 = time.perf_counter()
        for i in range(0, n_tasks, width):
            procs = [subprocess.Popen([sys.executable, "-c", _SPIN]) for _ in range(width)]
            for p in procs:
                p.wait()
        return time.perf_counter() - t0

    return go(1), go(2)


def irst_run(out: Path) -> tuple[float, float, str]:
    """One ``tacnav run`` of the IRST scenario as a fresh process: (process wall, run wall_time, outcome)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "reasoner.cli", "run", str(IRST), "--out", str(out), "--quiet"],
                          cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode not in (0, 1):
        sys.exit(f"bench/batch.py: tacnav run failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    result = json.loads((out / "result.json").read_text())
    return elapsed, result["wall_time"], result["outcome"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40, help="runs per batch (default 40)")
    ap.add_argument("--irst-repeat", type=int, default=3, help="IRST runs for the median (default 3)")
    ap.add_argument("--rounds", type=int, choices=(1, 2), default=2,
                    help="1: one batch each; 2 (default): 1, 2, 2, 1 workers, mean times")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="tacnav-bench-batch-") as tmp:
        tmp = Path(tmp)
        load0 = os.getloadavg()[0]
        irst = [irst_run(tmp / f"irst{i}") for i in range(args.irst_repeat)]
        # A B B A: the machine is shared, so its load drifts; this order cancels a linear drift.
        times = {1: [], 2: []}
        floors = []
        for i, w in enumerate((1, 2, 2, 1)[: 4 if args.rounds == 2 else 2]):
            if i % 2 == 0:
                floors.append(cpu_floor())
            t, c = one_batch(tmp / f"w{w}-{i}", w, args.runs)
            times[w].append(t)
            if w == 1:
                c1 = c
            else:
                c2 = c
        load1 = os.getloadavg()[0]
    t1, t2 = statistics.fmean(times[1]), statistics.fmean(times[2])
    rpm1, rpm2 = args.runs / t1 * 60, args.runs / t2 * 60
    ratio = rpm2 / rpm1
    rounds = ", ".join(f"{a / b:.2f}x" for a, b in zip(times[1][::-1], times[2]))
    floor = statistics.fmean(a / b for a, b in floors)
    verdict = "met" if ratio >= GOAL else "NOT met"
    outcomes = ", ".join(f"{k} {v}" for k, v in sorted(c1.items()) if not k.startswith("_"))
    same = {k: v for k, v in c1.items() if not k.startswith("_")} == {
        k: v for k, v in c2.items() if not k.startswith("_")}
    body = f"""
The same {args.runs}-run batch (`--family scenarios/families/irst_disturbed.yaml --seeds 1-{args.runs}
--strategies reactive.pl`, each run in its own process) with 1 and with 2 worker processes, in this
run, in the order {"1, 2, 2, 1 workers (times: means)" if args.rounds == 2 else "1, 2 workers"};
{os.cpu_count()} cores, load average {load0:.1f} before and {load1:.1f} after (the machine is shared).

| workers | wall time | runs per minute | median wall time of a run (inside its process) |
|---|---|---|---|
| 1 | {t1:.1f} s ({", ".join(f"{t:.1f}" for t in times[1])}) | {rpm1:.1f} | {c1['_median_run_wall']:.2f} s |
| 2 | {t2:.1f} s ({", ".join(f"{t:.1f}" for t in times[2])}) | {rpm2:.1f} | {c2['_median_run_wall']:.2f} s |

Speed-up with 2 workers: **{ratio:.2f}x** (goal: at least {GOAL}x: {verdict}; per round: {rounds}).
The machine's own floor at the same time, CPU-bound Python processes sharing nothing, one then two
at a time (measured before each round): **{floor:.2f}x** ({", ".join(f"{a / b:.2f}x" for a, b in floors)});
the batch reached {100 * (ratio - 1) / max(floor - 1, 1e-9):.0f}% of the parallel gain the machine offered.
Outcomes: {outcomes} ({'the same' if same else 'NOT the same'} with 2 workers).

One IRST run (`tacnav run scenarios/irst_printer.yaml`, outcome {irst[0][2]}), median of {len(irst)}:
**{statistics.median(t for t, _, _ in irst):.2f} s** as a fresh process (start-up, engine and world
included), {statistics.median(w for _, w, _ in irst):.2f} s of it inside the run.
"""
    record("batch", body)
    print(body)
    return 0


if __name__ == "__main__":
    sys.exit(main())

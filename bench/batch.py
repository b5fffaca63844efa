"""Benchmark of the batch runner: how much of a batch's time its runs get, and the parallel speed-up.

The same batch (the IRST family ``irst_disturbed``, seeds 1-40, with the
reactive strategy) is made in fresh directories with ``tacnav batch``, in this
run, in the order cold 1, warm 1, warm 2, warm 2, warm 1, cold 1 (``--run-start``,
``--workers``; the machine is shared, and this order cancels a linear drift of
its load):

* **start-up**: runs per minute against the sum of the runs' in-run times
  (their ``wall_time``, what ``run_scenario`` measures from loading the map to
  writing the files): 1.0 would be a batch that spends nothing outside its runs.
  Warm starts (each run's process forked from a server that has the Prolog
  engine started, the default) against cold ones (each run's process starts its
  own engine: the behaviour before), with 1 worker. Goal: at least 0.9 warm.
  Two figures: over the whole command (start-up of the batch, its strategies
  vetted, the fork server, the summary and its picture included), and steady
  (from the first run's row to the last one's, over the runs between).
  Next to them, the ceiling of re-use: the same runs made one after the other
  in one process (no isolation at all), against the same in-run sum.
* **speed-up** of 2 workers over 1 (warm), next to the machine's own floor measured
  in the same run (CPU-bound processes sharing nothing, 1 then 2 at a time).
* one IRST run, ``tacnav run scenarios/irst_printer.yaml``, as a fresh process:
  median wall time, start-up and pictures included, and its in-run time.

Writes the ``batch`` section of BENCHMARKS.md.

Usage: ``.venv/bin/python bench/batch.py [--runs 40]``
"""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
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
GOAL_SPEEDUP = 1.8
GOAL_SHARE = 0.9
#: The order of the batches: (run start, workers).
ORDER = (("cold", 1), ("warm", 1), ("warm", 2), ("warm", 2), ("warm", 1), ("cold", 1))


def one_batch(out: Path, start: str, workers: int, runs: int) -> dict:
    """Make the batch; its wall time, its rows' in-run times and finishing times, its outcomes."""
    cmd = [sys.executable, "-m", "reasoner.cli", "batch", "--family", str(FAMILY), "--seeds", f"1-{runs}",
           "--strategies", "reactive.pl", "--workers", str(workers), "--run-start", start, "--out", str(out),
           "--quiet"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode not in (0, 1):
        sys.exit(f"bench/batch.py: batch failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    with sqlite3.connect(out / "results.sqlite") as db:
        rows = db.execute("SELECT run_id, outcome, wall_time, finished_at, result FROM runs").fetchall()
    if len(rows) != runs:
        sys.exit(f"bench/batch.py: expected {runs} rows, found {len(rows)}")
    rows.sort(key=lambda r: r[3])
    walls = [r[2] for r in rows]
    steady = rows[1:]  # the runs between the first row and the last one
    span = rows[-1][3] - rows[0][3]
    outcomes = {}
    for r in rows:
        outcomes[r[1]] = outcomes.get(r[1], 0) + 1
    results = {r[0]: {k: v for k, v in json.loads(r[4]).items() if k != "wall_time"} for r in rows}
    return {
        "elapsed": elapsed, "in_run": sum(walls), "median_run": statistics.median(walls),
        "span": span, "steady_in_run": sum(r[2] for r in steady), "steady_runs": len(steady),
        "outcomes": outcomes, "results": results, "workers": workers,
    }


_IN_ONE = """
import json, sys, time
from reasoner.batch.plan import plan_runs
from reasoner.batch.worker import _run
specs = plan_runs([], families=[sys.argv[1]], strategies=["reactive.pl"], seeds=range(1, int(sys.argv[2]) + 1))
walls, t0 = [], time.perf_counter()
for s in specs:
    d = dict(s.to_dict(), out_dir=sys.argv[3] + "/" + s.run_id)
    walls.append(_run(d)["wall_time"])
print(json.dumps({"elapsed": time.perf_counter() - t0, "walls": walls}))
"""


def in_one_process(out: Path, runs: int) -> dict:
    """The same runs one after the other in one process, no isolation: (elapsed from the first run, in-run sum)."""
    proc = subprocess.run([sys.executable, "-c", _IN_ONE, str(FAMILY), str(runs), str(out)], cwd=ROOT,
                          capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"bench/batch.py: runs in one process failed:\n{proc.stderr[-2000:]}")
    data = json.loads(proc.stdout.strip().splitlines()[-1])
    return {"elapsed": data["elapsed"], "in_run": sum(data["walls"]), "median_run": statistics.median(data["walls"])}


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


_PHASES = """
import json, sys, time
t = [time.perf_counter()]
def mark():
    t.append(time.perf_counter())
from reasoner.cli import build_parser
build_parser()
import reasoner.batch.supervised, reasoner.run.runner
mark()
from reasoner.run.scenario import load_scenario
sc = load_scenario(sys.argv[1])
mark()
from reasoner.bridge.engine import Engine
Engine.instance()
mark()
from reasoner.run.runner import run_scenario
r = run_scenario(sc, out_dir=sys.argv[2], pictures=False)
mark()
import reasoner.run.pictures
mark()
r = run_scenario(sc, out_dir=sys.argv[2], pictures=True)
mark()
d = [b - a for a, b in zip(t, t[1:])]
print(json.dumps({"imports": d[0], "scenario": d[1], "engine": d[2], "run": d[3], "mpl": d[4],
                  "draw": d[5] - r["wall_time"]}))
"""


def irst_phases(out: Path) -> dict:
    """Where a fresh ``tacnav run`` of the IRST scenario spends its time, phase by phase, in one process."""
    proc = subprocess.run([sys.executable, "-c", _PHASES, str(IRST), str(out)], cwd=ROOT, capture_output=True,
                          text=True)
    if proc.returncode != 0:
        sys.exit(f"bench/batch.py: the phases of a run failed:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _each(bs: list[dict]) -> str:
    return ", ".join(f"{b['elapsed']:.1f}" for b in bs)


def _share(b: dict) -> tuple[float, float]:
    """(whole command, steady): the in-run time over the batch's time and workers."""
    whole = b["in_run"] / (b["elapsed"] * b["workers"])
    steady = b["steady_in_run"] / (b["span"] * b["workers"]) if b["span"] > 0 else float("nan")
    return whole, steady


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40, help="runs per batch (default 40)")
    ap.add_argument("--irst-repeat", type=int, default=3, help="IRST runs for the median (default 3)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="tacnav-bench-batch-") as tmp:
        tmp = Path(tmp)
        load0 = os.getloadavg()[0]
        irst, phases = [], []
        for i in range(args.irst_repeat):
            irst.append(irst_run(tmp / f"irst{i}"))
            phases.append(irst_phases(tmp / f"phases{i}"))
        batches: dict[tuple[str, int], list[dict]] = {}
        floors = []
        ones = []
        for i, (start, w) in enumerate(ORDER):
            if w == 2:
                floors.append(cpu_floor())
            batches.setdefault((start, w), []).append(one_batch(tmp / f"{start}{w}-{i}", start, w, args.runs))
            if i == 2:
                ones.append(in_one_process(tmp / f"one{i}", args.runs))
        load1 = os.getloadavg()[0]
    all_batches = [b for bs in batches.values() for b in bs]
    same = all(b["results"] == all_batches[0]["results"] for b in all_batches)
    outcomes = ", ".join(f"{k} {v}" for k, v in sorted(all_batches[0]["outcomes"].items()))

    def ph(key):
        return f"{statistics.median(p[key] for p in phases):.2f} s"

    lines = []
    for start, w in (("cold", 1), ("warm", 1), ("warm", 2)):
        bs = batches[(start, w)]
        whole = statistics.median(_share(b)[0] for b in bs)
        steady = statistics.median(_share(b)[1] for b in bs)
        rpm = statistics.median(args.runs / b["elapsed"] * 60 for b in bs)
        srpm = statistics.median(b["steady_runs"] / b["span"] * 60 for b in bs)
        ideal = statistics.median(60 * w / b["median_run"] for b in bs)
        lines.append((start, w, bs, rpm, srpm, whole, steady, ideal))
    one = ones[0]
    one_share = one["in_run"] / one["elapsed"]
    warm1 = next(x for x in lines if x[:2] == ("warm", 1))
    cold1 = next(x for x in lines if x[:2] == ("cold", 1))
    warm2 = next(x for x in lines if x[:2] == ("warm", 2))
    verdict = "met" if warm1[6] >= GOAL_SHARE else "NOT met"
    speedup = statistics.median(b["elapsed"] for b in batches[("warm", 1)]) / statistics.median(
        b["elapsed"] for b in batches[("warm", 2)])
    floor = statistics.median(a / b for a, b in floors)
    sverdict = "met" if speedup >= GOAL_SPEEDUP else "NOT met"
    table = "\n".join(
        f"| {start} | {w} | {_each(bs)} s | {rpm:.1f} | {srpm:.1f} | "
        f"{statistics.median(b['median_run'] for b in bs):.2f} s | {whole:.2f} | **{steady:.2f}** |"
        for start, w, bs, rpm, srpm, whole, steady, ideal in lines
    )
    body = f"""
The same {args.runs}-run batch (`tacnav batch --family scenarios/families/irst_disturbed.yaml --seeds 1-{args.runs}
--strategies reactive.pl --quiet`), made in this run in the order cold 1, warm 1, warm 2, warm 2, warm 1,
cold 1 (`--run-start`, `--workers`); {os.cpu_count()} cores, load average {load0:.1f} before and {load1:.1f}
after (the machine is shared). Figures are medians over the batches of each kind.

**Start-up: the share of a batch's time that its runs get** (the sum of the runs' in-run times, their
`wall_time`, over the batch's time times its workers; 1.0 would be a batch that spends nothing outside its
runs). *Whole*: over the whole command (the batch's own start, the strategies vetted, the fork server
started, the summary and its picture drawn). *Steady*: from the first run's row to the last one's, over
the runs in between.

| run start | workers | wall time (each batch) | runs per minute | steady runs per minute | median in-run time | share, whole | share, steady |
|---|---|---|---|---|---|---|---|
{table}

Warm starts, 1 worker: **{warm1[6]:.2f}** of the steady time goes to the runs (goal: at least {GOAL_SHARE}:
{verdict}), against {cold1[6]:.2f} with cold starts (each run's process starting its own Prolog engine, as
before); {warm1[4] / cold1[4]:.2f}x the steady runs per minute, {warm1[3] / cold1[3]:.2f}x over the whole
command. The ceiling of re-use, the same runs one after the other in one process with no isolation
(measured once, after the third batch): {one_share:.2f} of its time in the runs (median in-run time
{one['median_run']:.2f} s). A warm batch can come close to it, or pass it: each run's fork and preparation
(its caps, its scenario) happen while the run before it goes on, and a recorded row while the next one runs.
Outcomes: {outcomes} ({'the same result, but for wall times, in every batch' if same else 'NOT the same in every batch'}).

**Speed-up** with 2 workers (warm) over 1: **{speedup:.2f}x** (goal: at least {GOAL_SPEEDUP}x: {sverdict});
the machine's own floor at the same time, CPU-bound Python processes sharing nothing, one then two at a
time (measured before each 2-worker batch): {floor:.2f}x ({", ".join(f"{a / b:.2f}x" for a, b in floors)}).

One IRST run (`tacnav run scenarios/irst_printer.yaml`, outcome {irst[0][2]}), median of {len(irst)}:
**{statistics.median(t for t, _, _ in irst):.2f} s** as a fresh process (start-up, engine, world and
trajectory.png included), {statistics.median(w for _, w, _ in irst):.2f} s of it inside the run.
Where such a process spends its time (the same steps in one process, median of {len(phases)}): the command's
imports (the planning level, numpy, networkx) {ph("imports")}, the scenario (with the navigation level it
imports, pybullet) {ph("scenario")}, the Prolog engine (pyswip, SWI-Prolog, the primitives, tacnav's Prolog files)
{ph("engine")}, a first run without pictures {ph("run")}, importing matplotlib {ph("mpl")} (only a run
that draws does), drawing trajectory.png {ph("draw")}; the rest is the interpreter's start and exit and
the fork of the run's process.
"""
    record("batch", body)
    print(body)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Warm run starts: each run's process forked from a fork server that has the Prolog engine started.

The same small batch (IRST family seeds of two strategies, one of which leaves
state behind wherever a trusted strategy can: a flag, a global variable,
clauses in ``user`` and in a library module, an operator, an exception hook)
made with warm starts and with cold ones (each run's process starting its own
engine, as before) gives the same rows and the same ``result.json`` files, but
for wall times; and the strategy that leaves state does find it when two of its
runs share one engine, so the comparison would see a leak.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from reasoner.batch.plan import BatchError, plan_runs, run_batch
from reasoner.batch.store import ResultStore
from reasoner.cli import main as cli_main

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "batch"
FAMILY = ROOT / "scenarios" / "families" / "irst_disturbed.yaml"
STAINS = DATA / "stains.pl"
PY = sys.executable
#: What differs between two makings of one run: the wall clock, the time a row was written.
VOLATILE = {"wall_time", "finished_at"}


def _comparable(row: dict) -> dict:
    out = {k: v for k, v in row.items() if k not in VOLATILE | {"spec", "result", "trace"}}
    out["trace"] = re.sub(r", wall [0-9.]+ ?[a-z]+\]", "]", row["trace"])  # wall times in the trace tree
    out["result"] = {k: v for k, v in row["result"].items() if k not in VOLATILE}
    out["spec"] = {k: v for k, v in row["spec"].items() if k != "out_dir"}
    return out


def _batch(out: Path, run_start: str):
    specs = plan_runs([], families=[FAMILY], strategies=["reactive.pl", str(STAINS)], seeds=[1, 2, 3],
                      wall_limit=60)
    report = run_batch(specs, out, workers=1, progress=False, run_start=run_start)  # one run after the other
    assert report.complete and report.made == 6
    with ResultStore(out) as store:
        rows = store.rows()
    files = {r["run_id"]: json.loads((out / "runs" / r["run_id"] / "result.json").read_text()) for r in rows}
    for f in files.values():
        f.pop("wall_time")
    return rows, files


def test_warm_and_cold_starts_give_the_same_rows_and_result_files(tmp_path):
    warm_rows, warm_files = _batch(tmp_path / "warm", "warm")
    cold_rows, cold_files = _batch(tmp_path / "cold", "cold")
    assert [_comparable(r) for r in warm_rows] == [_comparable(r) for r in cold_rows]
    assert warm_files == cold_files
    # every stains.pl run found a clean engine, though each left state behind
    stained = [r for r in warm_rows if r["strategy"] == "stains.pl"]
    assert len(stained) == 3 and not any("stained" in r["reason"] for r in stained)
    assert {r["outcome"] for r in warm_rows} <= {"success", "failure"}


def test_two_runs_sharing_one_engine_would_see_the_stains():
    # the check above can fail: in one process, the second run of stains.pl finds the first one's state
    code = (
        "import tempfile\n"
        "from reasoner.run.runner import run_scenario\n"
        "d = tempfile.mkdtemp()\n"
        "for i in range(2):\n"
        f"    r = run_scenario({str(DATA / 'short_west.yaml')!r}, strategy={str(STAINS)!r}, "
        "out_dir=f'{d}/{i}', pictures=False)\n"
        "    print(r['outcome'], r['reason'])\n"
    )
    proc = subprocess.run([PY, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.stdout.splitlines() == ["success ", "failure stained(flag)"], proc.stderr


def test_the_warm_server_module_starts_the_engine_and_the_cold_one_does_not():
    code = ("import sys, reasoner.batch.{} as m; "
            "print('pyswip' in sys.modules, getattr(m, 'started', None))")
    out = {start: subprocess.run([PY, "-c", code.format(mod)], capture_output=True, text=True, cwd=ROOT,
                                 timeout=60).stdout.split()
           for start, mod in (("warm", "warm"), ("cold", "preload"))}
    assert out == {"warm": ["True", "True"], "cold": ["False", "None"]}


def test_an_unknown_run_start_is_refused_before_anything_runs(tmp_path, capsys):
    specs = plan_runs([DATA / "short_west.yaml"])
    with pytest.raises(BatchError, match="run start 'hot' is not one of warm, cold"):
        run_batch(specs, tmp_path / "out", progress=False, run_start="hot")
    assert not (tmp_path / "out" / "results.sqlite").exists()
    with pytest.raises(SystemExit) as exit_:
        cli_main(["batch", str(DATA / "short_west.yaml"), "--run-start", "hot", "--out", str(tmp_path / "o")])
    code = exit_.value.code
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "--run-start" in err and "'hot'" in err
    assert not (tmp_path / "o").exists()


def test_matplotlib_is_imported_only_by_a_run_that_draws():
    # a batch run without --pictures (and its warm fork server) never loads matplotlib or PIL
    code = (
        "import sys, tempfile\n"
        "import reasoner.batch.warm\n"
        "from reasoner.batch.plan import plan_runs\n"
        "from reasoner.batch.worker import _run\n"
        "heavy = lambda: sorted(m for m in ('matplotlib', 'PIL') if m in sys.modules)\n"
        "print(heavy())\n"
        "for pictures in (False, True):\n"
        f"    spec = plan_runs([{str(DATA / 'short_west.yaml')!r}], pictures=pictures)[0].to_dict()\n"
        "    print(_run(dict(spec, out_dir=tempfile.mkdtemp()))['outcome'], heavy())\n"
    )
    proc = subprocess.run([PY, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.stdout.splitlines() == ["[]", "success []", "success ['PIL', 'matplotlib']"], proc.stderr


def test_the_fork_server_restarts_when_another_run_start_is_asked():
    code = (
        "from multiprocessing import forkserver\n"
        "from reasoner.batch import pool\n"
        "from reasoner.batch.plan import plan_runs\n"
        "if __name__ == '__main__':\n"
        f"    spec = dict(plan_runs([{str(DATA / 'short_west.yaml')!r}])[0].to_dict(), out_dir='/tmp/tacnav-test-rs')\n"
        "    seen = []\n"
        "    for start in ('warm', 'warm', 'cold', 'warm'):\n"
        "        [(_, r)] = pool.run_local([spec], workers=1, hard_timeout=60, start=start)\n"
        "        seen.append((forkserver._forkserver._forkserver_pid, r['outcome']))\n"
        "    pids = [p for p, _ in seen]\n"
        "    print(pids[0] == pids[1] != pids[2] != pids[3], [o for _, o in seen])\n"
    )
    out = subprocess.run([PY, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=180)
    assert out.stdout.strip() == "True ['success', 'success', 'success', 'success']", out.stderr


def test_a_result_is_taken_before_its_process_exits_and_a_lingering_process_is_killed():
    # a run process that stays on after writing its result (here: it sleeps) gives its result at once,
    # the next run starts meanwhile, and the process is killed once it lingers past EXIT_GRACE
    code = (
        "import os, time\n"
        "from reasoner.batch import pool\n"
        "from reasoner.batch.plan import plan_runs\n"
        "from reasoner.batch.worker import run_child\n"
        "def lingering(spec, ready=None, go=None):\n"
        "    open(spec['out_dir'] + '/worker.pid', 'w').write(str(os.getpid()))\n"
        "    run_child(spec, ready, go)\n"
        "    time.sleep(600)\n"
        "pool.run_child = lingering\n"
        "pool.fork_server = lambda start: pool.fork_context()  # forked from here: the patch is inherited\n"
        "pool.EXIT_GRACE = 1.0\n"
        "if __name__ == '__main__':\n"
        f"    specs = [dict(s.to_dict(), out_dir='/tmp/tacnav-test-linger/' + s.run_id) for s in "
        f"plan_runs([{str(DATA / 'short_west.yaml')!r}], seeds=[1, 2, 3])]\n"
        "    made = []\n"
        "    for spec, r in pool.run_local(specs, workers=1, hard_timeout=60):\n"
        "        pid = int(open(spec['out_dir'] + '/worker.pid').read())\n"
        "        alive = os.path.exists(f'/proc/{pid}') and open(f'/proc/{pid}/stat').read().split()[2] != 'Z'\n"
        "        made.append((pid, r['outcome'], alive))\n"
        "    time.sleep(0.5)\n"
        "    gone = [not os.path.exists(f'/proc/{p}') or open(f'/proc/{p}/stat').read().split()[2] == 'Z'\n"
        "            for p, _, _ in made]\n"
        "    print([o for _, o, _ in made], [a for _, _, a in made], gone)\n"
    )
    proc = subprocess.run([PY, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert proc.stdout.strip() == ("['success', 'success', 'success'] [True, True, True] [True, True, True]"), \
        proc.stderr

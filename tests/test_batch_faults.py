"""Batch faults: a lost cluster, bad numbers and files, a full or damaged or read-only store.

Each test is a user's check: an exit code, a one-line message, the rows that are in
``results.sqlite`` afterwards, and that the same command again finishes the batch.
The runs are real (short scenarios, one or two seconds each).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import sqlite3
import struct
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pytest

from reasoner.batch.plan import plan_runs, run_batch
from reasoner.batch.store import PRAGMAS, ResultStore, row_from_result
from reasoner.cli import main as cli_main

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "batch"
SHORT = DATA / "short_west.yaml"
PY = sys.executable


def _cli(args) -> int:
    """``tacnav ARGS`` in this process; its exit code (argparse exits through SystemExit)."""
    try:
        return cli_main([str(a) for a in args])
    except SystemExit as exc:
        return exc.code


def _rows(out):
    with ResultStore(out, readonly=True) as store:
        return store.rows()


# -- losing the Dask scheduler -----------------------------------------------------------


def _dask_scheduler(tmp_path):
    """A real ``dask scheduler`` process and one single-threaded ``dask worker``: (address, processes)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    info = tmp_path / "scheduler.json"
    sched = subprocess.Popen([PY, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
                              "--no-dashboard", "--scheduler-file", str(info)], env=env, cwd=ROOT,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not info.exists() or not info.read_text().strip():
        assert time.monotonic() < deadline and sched.poll() is None, "the scheduler did not start"
        time.sleep(0.1)
    address = json.loads(info.read_text())["address"]
    worker = subprocess.Popen([PY, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                               "--no-dashboard"], env=env, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return address, sched, worker


def test_a_lost_scheduler_leaves_the_pending_runs_undone_and_a_resume_makes_them(tmp_path, capsys):
    from distributed import LocalCluster

    out = tmp_path / "b"
    args = ["batch", SHORT, "--strategies", "plan_execute.pl", "--seeds", "1-3", "--out", out, "--quiet"]
    address, sched, worker = _dask_scheduler(tmp_path)

    def kill_the_scheduler_after_the_first_run():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            try:
                with sqlite3.connect(f"file:{out / 'results.sqlite'}?mode=ro", uri=True) as db:
                    if db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]:
                        break
            except sqlite3.Error:
                pass
            time.sleep(0.05)
        sched.kill()

    watcher = threading.Thread(target=kill_the_scheduler_after_the_first_run, daemon=True)
    watcher.start()
    try:
        code = _cli([*args, "--scheduler", address])
    finally:
        watcher.join(timeout=150)
        for p in (sched, worker):
            p.kill()
            p.wait()
    err = capsys.readouterr().err
    rows = _rows(out)
    made = len(rows)
    assert 1 <= made < 3, err
    assert {r["outcome"] for r in rows} == {"success"}  # no error row for what the cluster lost
    undone = 3 - made
    assert code == 1, err
    assert (f"{undone} run{'s' if undone > 1 else ''} left undone, not recorded (Dask task cancelled: "
            f"scheduler-connection-lost, {undone} run") in err
    assert "run the same command again to make them" in err
    assert f"{undone} left undone (the same command again makes them)" in err
    assert "Traceback" not in err
    md = (out / "summary.md").read_text()
    assert f"**Not complete:** {undone} run{'s' if undone > 1 else ''} of this batch" in md
    assert cli_main(["report", str(out)]) == 0  # report says the same, from the store's plan
    assert f"**Not complete:** {undone} run" in capsys.readouterr().out

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as again:
        code = _cli([*args, "--scheduler", again.scheduler_address])
    err = capsys.readouterr().err
    assert code == 0, err
    assert f"{made} of 3 runs already done, {undone} to make" in err
    assert [r["outcome"] for r in _rows(out)] == ["success"] * 3
    assert "Not complete" not in (out / "summary.md").read_text()


def test_a_run_whose_process_cannot_start_is_left_undone_not_an_error(tmp_path, capsys):
    out = tmp_path / "b"
    args = ["batch", SHORT, "--strategies", "plan_execute.pl", "--seeds", "1-2", "--out", out, "--quiet"]
    (out / "runs").mkdir(parents=True)
    (out / "runs" / "short_west-plan_execute-2").write_text("a file where the run's folder goes")
    assert _cli(args) == 1
    err = capsys.readouterr().err
    assert "1 run left undone, not recorded (process could not start: File exists, 1 run)" in err
    assert [r["run_id"] for r in _rows(out)] == ["short_west-plan_execute-1"]
    assert "**Not complete:** 1 run of this batch has no result yet" in (out / "summary.md").read_text()
    (out / "runs" / "short_west-plan_execute-2").unlink()
    assert _cli(args) == 0
    assert "1 of 2 runs already done, 1 to make" in capsys.readouterr().err


# -- bad input: one line, exit 2, before anything runs ----------------------------------------


RECURSIVE = "description: &a {again: *a}\n"


@pytest.mark.parametrize("args,message", [
    (["--seeds", "99999999999999999999"], "tacnav batch: --seeds: '99999999999999999999': a seed is at most "
                                          "9223372036854775807"),
    (["--seeds", "1-100000000000"], "tacnav batch: --seeds: '1-100000000000' gives more than 100000 seeds"),
    (["--wall-limit", "nan"], "tacnav batch: argument --wall-limit: must be a number of seconds above 0 and at "
                              "most 86400, not nan"),
    (["--wall-limit", "inf"], "tacnav batch: argument --wall-limit: must be a number of seconds above 0"),
    (["--wall-limit", "-5"], "tacnav batch: argument --wall-limit: must be a number of seconds above 0"),
    (["--hard-timeout", "nan"], "tacnav batch: argument --hard-timeout: must be a number of seconds above 0"),
    (["--workers", "100000"], "tacnav batch: argument --workers: must be from 1 to 1024, not 100000"),
    (["--scheduler", "notaurl!!"], "tacnav batch: argument --scheduler: 'notaurl!!' is not a Dask scheduler "
                                   "address like tcp://HOST:8786"),
    (["--scheduler", "tcp://127.0.0.1:99999"], "tacnav batch: argument --scheduler: 'tcp://127.0.0.1:99999' "
                                               "is not a Dask scheduler address"),
])
def test_bad_numbers_and_addresses_are_one_line_and_exit_2_before_anything_runs(tmp_path, args, message):
    out = tmp_path / "b"
    # a child process, with a generous guard: the old code hung a minute on a malformed address
    proc = subprocess.run([PY, "-m", "reasoner.cli", "batch", str(SHORT), *args, "--out", str(out), "--quiet"],
                          capture_output=True, text=True, cwd=ROOT, timeout=45)
    assert proc.returncode == 2
    assert proc.stderr.startswith(message) and proc.stderr.count("\n") == 1, proc.stderr
    assert not out.exists()  # nothing ran, nothing written


@pytest.mark.parametrize("kind", ["scenario", "family"])
def test_a_recursive_alias_is_one_line_and_exit_2_before_anything_runs(tmp_path, capsys, kind):
    if kind == "scenario":
        text = SHORT.read_text().replace("../../../scenarios", str(ROOT / "scenarios"))
        path = tmp_path / "recursive.yaml"
        path.write_text(text + RECURSIVE)
        args = [path]
    else:  # a family whose goal is a list holding itself
        text = (ROOT / "scenarios/families/irst_disturbed.yaml").read_text()
        text = re.sub(r"(?m)^map: .*$", f"map: {ROOT / 'scenarios/maps/irst.yaml'}", text)
        text = re.sub(r"(?m)^goal: .*$", "goal: &a [*a]", text)
        path = tmp_path / "recursive_family.yaml"
        path.write_text(text)
        args = ["--family", path, "--seeds", "1"]
    out = tmp_path / "b"
    code = _cli(["batch", *args, "--out", out, "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith(f"tacnav batch: {path}") and err.count("\n") == 1, err
    assert not out.exists()


# -- the store: durability, a full disk, damage, read-only ---------------------------------------


def test_the_store_sets_the_pragmas_that_docs_batch_md_states(tmp_path):
    doc = (ROOT / "docs" / "batch.md").read_text()
    stated = dict(re.findall(r"`PRAGMA (\w+)=(\w+)`", doc))
    assert stated == {name: value for name, value in PRAGMAS}
    assert stated["synchronous"] == "FULL" and stated["journal_mode"].lower() == "wal"
    with ResultStore(tmp_path) as store:
        got = {name: store.db.execute(f"PRAGMA {name}").fetchone()[0] for name in stated}
    assert str(got["journal_mode"]).lower() == "wal"
    assert got["synchronous"] == 2  # FULL: the WAL is synced at every commit


def _tiny_disk(monkeypatch, room_pages):
    """Every store the batch opens from now on can grow by ``room_pages`` pages only:
    SQLite's own "database or disk is full", as on a full disk."""
    opened = ResultStore.__init__

    def tiny(self, *args, **kw):
        opened(self, *args, **kw)
        if not self.readonly:
            pages = self.db.execute("PRAGMA page_count").fetchone()[0]
            self.db.execute(f"PRAGMA max_page_count={pages + room_pages}")

    monkeypatch.setattr(ResultStore, "__init__", tiny)


def test_a_full_disk_stops_the_batch_in_one_line_and_keeps_the_committed_runs(tmp_path, capsys, monkeypatch):
    out = tmp_path / "b"
    args = ["batch", SHORT, "--strategies", "plan_execute.pl", "--seeds", "1-4", "--out", out, "--quiet",
            "--workers", "1"]
    assert _cli([*args[:5], "1", *args[6:]]) == 0  # seed 1 made and committed
    first = _rows(out)
    capsys.readouterr()
    # no page more: a row (over 1 KB) fits only in the room left in the last page, two at most
    _tiny_disk(monkeypatch, 0)
    code = _cli(args)
    err = capsys.readouterr().err.splitlines()
    rows = _rows(out)
    n = len(rows)
    assert code == 2
    assert 1 <= n < 4 and rows[0] == first[0]  # what was committed is intact
    assert len(err) == 3 and "1 of 4 runs already done, 3 to make" in err[1], err  # start, resume, the error
    assert err[2].startswith(f"tacnav batch: {out / 'results.sqlite'}: cannot record run short_west-plan_execute-")
    assert (f"(database or disk is full); the batch stopped: the {n} run{'s' if n > 1 else ''} recorded "
            f"{'are' if n > 1 else 'is'} intact, {4 - n} of the 3 runs to make ") in err[2]
    assert "run the same command again to make them" in err[2]
    monkeypatch.undo()
    assert _cli(args) == 0  # room again: the same command makes the rest
    assert f"{n} of 4 runs already done, {4 - n} to make" in capsys.readouterr().err
    assert [r["seed"] for r in _rows(out)] == [1, 2, 3, 4]


def _fake_rows(directory, n):
    with ResultStore(directory) as store:
        for i in range(n):
            store.put(row_from_result(
                {"scenario": "s", "strategy": "a.pl", "seed": i, "outcome": "success" if i % 4 else "failure",
                 "sim_time": 10.0 + i, "distance": 5.0, "replans": 0, "navigations": 1, "failures": [],
                 "history": ["a"], "trace_text": f"run {i}: " + "x" * 600},
                run_id=f"s-a-{i}", spec={"seed": i}, fingerprint="f"))


def _damage_one_leaf(db_path) -> int:
    """Overwrite one leaf page of the runs table with garbage; return how many rows it held."""
    with sqlite3.connect(db_path) as db:
        root = db.execute("SELECT rootpage FROM sqlite_master WHERE name = 'runs'").fetchone()[0]
        size = db.execute("PRAGMA page_size").fetchone()[0]
    data = bytearray(Path(db_path).read_bytes())

    def page(n):
        return data[(n - 1) * size:n * size]

    top = page(root)
    assert top[0] == 0x05  # an interior table page: the table spans several leaves
    cells = struct.unpack(">H", top[3:5])[0]
    offsets = [struct.unpack(">H", top[12 + 2 * i:14 + 2 * i])[0] for i in range(cells)]
    leaves = [struct.unpack(">I", top[o:o + 4])[0] for o in offsets]
    victim = leaves[len(leaves) // 2]
    assert page(victim)[0] == 0x0D  # a table leaf
    held = struct.unpack(">H", page(victim)[3:5])[0]
    data[(victim - 1) * size:victim * size] = b"\xa5" * size
    Path(db_path).write_bytes(bytes(data))
    return held


def test_a_damaged_page_report_reads_the_intact_rows_and_a_resume_is_refused(tmp_path, capsys):
    out = tmp_path / "b"
    _fake_rows(out, 40)
    lost = _damage_one_leaf(out / "results.sqlite")
    assert 0 < lost < 40
    assert cli_main(["report", str(out)]) == 1
    cap = capsys.readouterr()
    problem = f"tacnav report: {out / 'results.sqlite'}: {lost} rows could not be read (database disk image is " \
              "malformed) and are left out"
    assert problem in cap.err.splitlines() and "Traceback" not in cap.err
    assert f"{40 - lost} runs: 1 scenario family" in cap.out  # the intact rows, summarised
    assert f"**Note:** {out / 'results.sqlite'}: {lost} rows could not be read" in cap.out
    before = (out / "results.sqlite").read_bytes()
    code = _cli(["batch", SHORT, "--out", out, "--quiet"])
    err = capsys.readouterr().err.splitlines()
    assert code == 2
    assert err[-1].startswith(f"tacnav batch: {out / 'results.sqlite'}: the results store is damaged ("), err
    assert "nothing was written to it" in err[-1] and len(err) == 2
    assert (out / "results.sqlite").read_bytes() == before
    assert not (out / "runs").exists()  # nothing ran


def test_a_row_that_does_not_decode_is_counted_and_made_again(tmp_path, capsys):
    out = tmp_path / "b"
    args = ["batch", SHORT, "--strategies", "plan_execute.pl", "--seeds", "1-2", "--out", out, "--quiet"]
    assert _cli(args) == 0
    with sqlite3.connect(out / "results.sqlite") as db:
        db.execute("UPDATE runs SET result = '{not json' WHERE seed = 2")
    capsys.readouterr()
    assert cli_main(["report", str(out)]) == 1
    cap = capsys.readouterr()
    assert f"{out / 'results.sqlite'}: 1 row could not be read (a row that does not decode: " in cap.err
    assert "1 runs: 1 scenario family" in cap.out and "Traceback" not in cap.err
    assert _cli(args) == 0  # the damaged row is made again
    assert "1 of 2 runs already done, 1 to make" in capsys.readouterr().err
    assert [r["seed"] for r in _rows(out)] == [1, 2]


def _as_reader(cmd, **kw):
    """Run ``cmd`` as a user who cannot write the batch directory (nobody, when we are root)."""
    if os.geteuid() == 0:  # root writes anywhere: read as nobody, with no capabilities
        cmd = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "--inh-caps=-all", *cmd]
    return subprocess.run(cmd, capture_output=True, text=True, cwd="/", timeout=120,
                          env=dict(os.environ, PYTHONPATH=str(ROOT), MPLCONFIGDIR=tempfile.gettempdir()), **kw)


@pytest.mark.parametrize("leave_wal", [False, True], ids=["closed", "killed-mid-batch"])
def test_report_works_on_a_read_only_store(leave_wal):
    top = Path(tempfile.mkdtemp(prefix="tacnav-ro-"))  # not under pytest's private tmp: another user reads it
    out = top / "b"
    try:
        _fake_rows(out, 6)
        if leave_wal:  # one more row committed by a writer that then died: it is in the WAL only
            code = (f"import os; from reasoner.batch.store import ResultStore, row_from_result\n"
                    f"s = ResultStore({str(out)!r})\n"
                    "s.put(row_from_result({'scenario': 's', 'strategy': 'a.pl', 'seed': 6, 'outcome': 'success'}, "
                    "run_id='s-a-6'))\nos._exit(0)\n")
            subprocess.run([PY, "-c", code], check=True, cwd=ROOT, timeout=60)
            assert (out / "results.sqlite-wal").stat().st_size > 0
        for f in out.iterdir():
            f.chmod(0o444)
        out.chmod(0o555)
        top.chmod(0o755)
        before = {f.name: f.read_bytes() for f in out.iterdir()}
        proc = _as_reader([PY, "-m", "reasoner.cli", "report", str(out)])
        assert proc.returncode == 0, proc.stderr
        assert f"{7 if leave_wal else 6} runs: 1 scenario family" in proc.stdout
        assert "could not write summary.md, summary.png" in proc.stderr and "Traceback" not in proc.stderr
        assert {f.name: f.read_bytes() for f in out.iterdir()} == before  # nothing written, no WAL change
    finally:
        out.chmod(0o755)
        shutil.rmtree(top, ignore_errors=True)

"""The caps of a run's process: a run past its memory or CPU cap is that run's error, never the machine's.

Every run here is real (a ``tacnav`` process, the simulator, the Prolog engine), with a
generous timeout only to keep a cap that does not hold from hanging the suite. numpy's
OpenBLAS gets one thread, so that the address space a run needs (about 350 MB) does not
grow with the machine's cores and the small caps below mean the same everywhere.
"""

from __future__ import annotations

import json
import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

import reasoner.batch.caps
from reasoner.cli import main as cli_main

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "batch"
SHORT = DATA / "short_west.yaml"
PLAIN = ROOT / "scenarios" / "plain.yaml"
GUARD = 240  # seconds: only to keep a cap that fails from hanging the suite
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1")


def tacnav(*args):
    return subprocess.run([sys.executable, "-m", "reasoner.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=ROOT, timeout=GUARD, stdin=subprocess.DEVNULL, env=ENV)


def rows(batch: Path) -> dict:
    with sqlite3.connect(batch / "results.sqlite") as db:
        return {r[0]: (r[1], r[2]) for r in db.execute("SELECT run_id, outcome, reason FROM runs")}


def result(out: Path) -> dict:
    return json.loads((out / "result.json").read_text())


def test_a_batch_run_past_the_memory_cap_is_an_error_and_the_others_succeed(tmp_path):
    out = tmp_path / "b"
    proc = tacnav("batch", SHORT, "--strategies", DATA / "hogs.pl", "plan_execute.pl", "reactive.pl",
                  "--memory-limit", "1G", "--workers", 2, "--out", out, "--quiet")
    assert proc.returncode == 1, proc.stderr  # a run ended in error; the batch itself is fine
    assert rows(out) == {
        "short_west-hogs-1": ("error", "memory_limit(1.0 GB)"),
        "short_west-plan_execute-1": ("success", ""),
        "short_west-reactive-1": ("success", ""),
    }
    trace = (out / "runs" / "short_west-hogs-1" / "trace.txt").read_text()
    assert trace.startswith("navigate_to(west_n1): error (error(resource_error(")  # the Prolog overflow, kept
    summary = (out / "summary.md").read_text()
    assert "error 1 (of the errors: 1 killed by the memory cap)." in summary
    assert "| hogs | `killed by the memory cap` | 1 | memory_limit(1.0 GB) |" in summary  # the table of issue 14
    report = tacnav("report", out)
    assert report.returncode == 0 and "1 killed by the memory cap" in report.stdout

    again = tacnav("replay", out, "short_west-hogs-1", "--out", tmp_path / "again", "--quiet")
    assert again.returncode == 1, again.stderr  # the stored cap comes with the stored run
    assert result(tmp_path / "again")["reason"] == "memory_limit(1.0 GB)"
    assert "stored run ended as error (memory_limit(1.0 GB)); this time: error" in again.stdout


def test_a_primitive_that_outgrows_the_memory_cap_ends_the_run_as_error(tmp_path):
    out = tmp_path / "run"
    proc = tacnav("run", PLAIN, "--strategy", DATA / "hoards.pl", "--memory-limit", "600M", "--out", out, "--quiet")
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"]) == ("error", "memory_limit(600 MB)")
    assert "ERROR - memory_limit(600 MB)" in proc.stdout
    trace = (out / "trace.txt").read_text()
    # where the allocation fails decides who tells: Python's MemoryError in the primitive (the run's own
    # trace), or SWI-Prolog's failed malloc (fatal: the process that started the run reads its message)
    assert ("resource_error(memory), context(arc_add_failure_description/3" in trace
            or "at its cap memory_limit(600 MB)" in trace and "Could not allocate memory" in trace), trace


def test_a_memory_cap_too_small_to_start_is_a_clean_error_with_its_result(tmp_path):
    out = tmp_path / "run"
    proc = tacnav("run", PLAIN, "--memory-limit", "50M", "--out", out)
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"], r["scenario"]) == ("error", "memory_limit(50 MB)", "plain")
    assert "ERROR - memory_limit(50 MB)" in proc.stdout
    assert "its run cannot start under a memory cap of 50 MB" in (out / "trace.txt").read_text()
    assert "Traceback" not in proc.stderr


def test_a_batch_run_past_the_cpu_cap_is_an_error_with_its_trace_and_the_other_succeeds(tmp_path):
    out = tmp_path / "b"
    proc = tacnav("batch", SHORT, "--strategies", DATA / "powers.pl", "plan_execute.pl", "--cpu-limit", 3,
                  "--workers", 2, "--out", out, "--quiet")
    assert proc.returncode == 1, proc.stderr
    assert rows(out) == {
        "short_west-plan_execute-1": ("success", ""),
        "short_west-powers-1": ("error", "cpu_limit(3 s)"),
    }
    trace = (out / "runs" / "short_west-powers-1" / "trace.txt").read_text()
    assert trace.startswith("navigate_to(west_n1): error (tacnav_cap('cpu_limit(3 s)'))")  # aborted in the engine
    assert "error 1 (of the errors: 1 killed by the CPU cap)." in (out / "summary.md").read_text()


def test_a_run_the_cpu_signal_cannot_reach_is_killed_at_the_hard_limit_and_named(tmp_path):
    out = tmp_path / "run"
    proc = tacnav("run", PLAIN, "--strategy", DATA / "burns.pl", "--cpu-limit", 1, "--out", out, "--quiet")
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"]) == ("error", "cpu_limit(1 s)")
    assert "killed by SIGKILL at its cap cpu_limit(1 s)" in (out / "trace.txt").read_text()


def test_the_dask_path_caps_each_run_at_the_workers_share_of_its_memory_limit(tmp_path):
    from distributed import LocalCluster

    from reasoner.batch.plan import plan_runs, run_batch

    specs = plan_runs([SHORT], strategies=[str(DATA / "hogs.pl"), "plan_execute.pl"], seeds=[1], wall_limit=60)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                      memory_limit="2GiB") as cluster:
        report = run_batch(specs, tmp_path / "b", scheduler=cluster.scheduler_address, progress=False)
    assert report.complete
    # no --memory-limit: the worker's memory_limit (2 GiB) for its one thread is each run's cap
    assert rows(tmp_path / "b") == {
        "short_west-hogs-1": ("error", "memory_limit(2.0 GB)"),
        "short_west-plan_execute-1": ("success", ""),
    }


@pytest.mark.parametrize("option, value, message", [
    ("--memory-limit", "2000", "'2000' has no unit: write a size like 2G, 500M or 1.5GB (or none)"),
    ("--memory-limit", "lots", "'lots' is not a size like 2G, 500M or 1.5GB (or none)"),
    ("--memory-limit", "-1G", "'-1G' is not a size like 2G, 500M or 1.5GB (or none)"),
    ("--memory-limit", "0.5K", "'0.5K' must be from 1M to 1024T"),
    ("--cpu-limit", "2.5", "must be a whole number of seconds from 1 to 86400 (or none), not '2.5'"),
    ("--cpu-limit", "0", "must be a whole number of seconds from 1 to 86400 (or none), not '0'"),
    ("--cpu-limit", "nan", "must be a whole number of seconds from 1 to 86400 (or none), not 'nan'"),
])
@pytest.mark.parametrize("command", ["run", "batch", "replay"])
def test_bad_caps_are_one_line_and_exit_2_before_anything_runs(tmp_path, capsys, command, option, value, message):
    args = {"run": [str(PLAIN)], "batch": [str(SHORT)], "replay": [str(tmp_path), "some-run"]}[command]
    with pytest.raises(SystemExit) as exc:
        cli_main([command, *args, f"{option}={value}", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert err == f"tacnav {command}: argument {option}: {message} (see tacnav {command} --help)\n"
    assert not (tmp_path / "out").exists()


def test_the_default_caps_come_from_the_machine_and_the_wall_limit():
    spec = {"wall_limit": 60.0}
    one, two = reasoner.batch.caps.resolve(spec, workers=1), reasoner.batch.caps.resolve(spec, workers=2)
    total = reasoner.batch.caps.machine_memory()
    assert one["memory"] == max(1 << 30, total - (1 << 30)) >> 20 << 20
    assert two["memory"] == max(1 << 30, (total - (1 << 30)) // 2) >> 20 << 20
    assert one["cpu"] == 90  # the wall limit + the hard timeout's 30 s of grace
    assert reasoner.batch.caps.resolve({"memory_limit": 0, "cpu_limit": 0}) == {"memory": None, "cpu": None}

"""Limits a strategy cannot escape, halt in a strategy, and the run's output folder checked first.

Every run here is a ``tacnav run`` (or ``replay``) process, or a script in a process of its
own, with a generous timeout: a limit that does not hold would otherwise hang the suite.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PLAIN = ROOT / "scenarios" / "plain.yaml"
DATA = ROOT / "tests" / "data" / "batch"
TACNAV = [sys.executable, "-m", "reasoner.cli"]
GUARD = 180  # seconds: only to keep a limit that fails from hanging the suite


def tacnav(*args, cwd=ROOT):
    return subprocess.run(TACNAV + [str(a) for a in args], capture_output=True, text=True, cwd=cwd,
                          timeout=GUARD, stdin=subprocess.DEVNULL)


def strategy(tmp_path, name, body):
    f = tmp_path / f"{name}.pl"
    f.write_text(f':- strategy(navigate_to/1, "Test data: {name}.").\n' + textwrap.dedent(body))
    return f


def result(out: Path) -> dict:
    return json.loads((out / "result.json").read_text())


SWALLOW = """
    navigate_to(G) :- catch(loop(G), _, true), navigate_to(G).
    loop(_) :- loop1.
    loop1 :- loop1.
"""


def test_a_strategy_that_catches_everything_ends_at_the_wall_clock_limit(tmp_path):
    out = tmp_path / "run"
    proc = tacnav("run", PLAIN, "--strategy", strategy(tmp_path, "swallow", SWALLOW),
                  "--wall-limit", 2, "--out", out)
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"]) == ("timeout", "wall-clock limit of 2.0 s exceeded")
    assert "TIMEOUT - wall-clock limit of 2.0 s exceeded" in proc.stdout
    trace = (out / "trace.txt").read_text()
    assert trace.startswith("navigate_to(printer_ux): error (tacnav_timeout(wall_time(2.0)))")
    assert "running" not in trace  # the nodes left open are closed
    assert {"trace.dot", "steps.txt", "trajectory.png"} <= {p.name for p in out.iterdir()}


@pytest.mark.parametrize("limits, reason, node_reason", [
    ("inferences=2_000_000, wall=120", "inference limit of 2,000,000 exceeded", "inferences(2000000)"),
    # no inference limit in reach: which limit comes first must not depend on the machine's speed
    ("inferences=10**15, wall=2", "wall-clock limit of 2.0 s exceeded", "wall_time(2.0)"),
], ids=["inferences", "wall"])
def test_run_scenario_in_process_ends_a_strategy_that_catches_everything(tmp_path, limits, reason, node_reason):
    script = textwrap.dedent(f"""
        import json
        from reasoner.run.runner import Limits, run_scenario
        r = run_scenario({str(PLAIN)!r}, strategy={str(strategy(tmp_path, "swallow", SWALLOW))!r},
                         out_dir={str(tmp_path / "run")!r}, pictures=False, limits=Limits({limits}))
        print(json.dumps([r["outcome"], r["reason"], r["trace_text"]]))
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=GUARD)
    assert proc.returncode == 0, proc.stderr
    outcome, got, trace = json.loads(proc.stdout.splitlines()[-1])
    assert (outcome, got) == ("timeout", reason)
    assert trace.startswith(f"navigate_to(printer_ux): error (tacnav_timeout({node_reason}))")


def test_the_wall_clock_limit_stops_a_wait_in_progress_and_every_wait_after_it(tmp_path):
    # one wait of a million simulated seconds; its error caught, the strategy waits again, forever
    waits = strategy(tmp_path, "waits", "navigate_to(G) :- catch(wait(1000000), _, true), navigate_to(G).\n")
    out = tmp_path / "run"
    proc = tacnav("run", DATA / "stall.yaml", "--strategy", waits, "--wall-limit", 2, "--out", out, "--quiet")
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"]) == ("timeout", "wall-clock limit of 2.0 s exceeded")
    assert 0 < r["sim_time"] < 1000000  # simulated time passed, and stopped at the wall-clock limit


def test_a_run_its_limits_cannot_reach_is_killed_at_the_hard_timeout(tmp_path):
    out = tmp_path / "run"
    proc = tacnav("run", PLAIN, "--strategy", DATA / "stalls.pl", "--wall-limit", 2, "--hard-timeout", 6,
                  "--out", out)
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert r["outcome"] == "timeout"
    assert r["reason"] == "killed 6 s into the run: it did not stop at its wall-clock limit of 2 s (hard timeout)"
    assert (r["scenario"], r["strategy"], r["goal"]) == ("plain", "stalls.pl", "printer_ux")
    assert "the trace was in the run's process" in (out / "trace.txt").read_text()
    assert "TIMEOUT - killed 6 s into the run" in proc.stdout
    assert "[    0.0s] scenario plain" in proc.stdout  # the steps were shown as they happened


@pytest.mark.parametrize("call, status", [("halt", 0), ("halt(0)", 0), ("halt(3)", 3)])
def test_halt_in_a_strategy_is_an_error_outcome_with_its_files(tmp_path, call, status):
    out = tmp_path / "run"
    halts = strategy(tmp_path, "halts", f"navigate_to(_) :- {call}.\n")
    proc = tacnav("run", PLAIN, "--strategy", halts, "--out", out)
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"]) == ("error", f"the strategy called halt({status})")
    assert f"ERROR - the strategy called halt({status})" in proc.stdout
    assert {"trace.txt", "trace.dot", "steps.txt", "trajectory.png"} <= {p.name for p in out.iterdir()}


def test_a_halt_in_the_middle_of_a_run_stops_it_before_it_acts(tmp_path):
    out = tmp_path / "run"
    halts = strategy(tmp_path, "halts_midway", """
        navigate_to(G) :-
            query_position(P)
            then (halt(0) ; true)          % halt fails, cancelled; the run stops at the next step
            then shortest_path(P, G, Path)
            then start_navigation(Path)
            then wait_navigation(_).
    """)
    proc = tacnav("run", PLAIN, "--strategy", halts, "--out", out, "--quiet")
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"], r["navigations"]) == ("error", "the strategy called halt(0)", 0)
    trace = (out / "trace.txt").read_text()
    assert "shortest_path" not in trace and "then: error (tacnav_halt(0))" in trace


def test_a_process_that_dies_without_a_result_still_gets_one(tmp_path):
    # halt(abort) calls C's abort(): nothing in the engine can stop it; the parent writes the result
    out = tmp_path / "run"
    proc = tacnav("run", PLAIN, "--strategy", strategy(tmp_path, "aborts", "navigate_to(_) :- halt(abort).\n"),
                  "--out", out, "--quiet")
    assert proc.returncode == 1, proc.stderr
    r = result(out)
    assert (r["outcome"], r["reason"]) == ("error", "the run's process was killed by signal 6 without a result")


def test_replay_of_a_run_that_halts_is_an_error_outcome(tmp_path):
    from reasoner.batch.plan import plan_runs, run_batch

    specs = plan_runs([DATA / "short_west.yaml"], strategies=[str(DATA / "halts.pl")], seeds=[1], wall_limit=30)
    run_batch(specs, tmp_path / "b", workers=1, progress=False)
    proc = tacnav("replay", tmp_path / "b", specs[0].run_id, "--out", tmp_path / "again", "--quiet")
    assert proc.returncode == 1, proc.stderr
    assert "outcome error: the strategy called halt(3)" in proc.stdout
    assert result(tmp_path / "again")["reason"] == "the strategy called halt(3)"


@pytest.mark.parametrize("command", ["run", "replay"])
def test_an_unusable_out_path_is_refused_before_the_run(tmp_path, command):
    taken = tmp_path / "taken.txt"
    taken.write_text("keep me\n")
    if command == "run":
        args = ["run", PLAIN]
    else:
        from reasoner.batch.plan import plan_runs, run_batch

        specs = plan_runs([DATA / "short_west.yaml"], strategies=[str(DATA / "halts.pl")], seeds=[1])
        run_batch(specs, tmp_path / "b", workers=1, progress=False)
        args = ["replay", tmp_path / "b", specs[0].run_id]
    for out, why in ((taken, "exists and is not a directory"), (taken / "sub", "cannot write there")):
        proc = tacnav(*args, "--out", out)
        assert proc.returncode == 2
        assert proc.stderr.strip() == f"tacnav {command}: --out {out}: {why}" + (
            " (Not a directory)" if why == "cannot write there" else "")
        assert "scenario plain" not in proc.stdout  # nothing ran
    assert taken.read_text() == "keep me\n"

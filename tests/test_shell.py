"""`tacnav shell`, driven as a person would through a pseudo-terminal (pexpect)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pexpect
import pytest

ROOT = Path(__file__).resolve().parent.parent
TACNAV = [sys.executable, "-m", "reasoner.cli"]
PROMPT = r"\?- "


def spawn(*args, timeout=20):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    child = pexpect.spawn(TACNAV[0], TACNAV[1:] + ["shell", *args], cwd=str(ROOT), encoding="utf-8",
                          timeout=timeout, env=env, dimensions=(40, 200))
    child.expect(PROMPT)
    return child


def ask(child, line):
    """Type a query; return everything printed up to the next prompt."""
    child.sendline(line)
    child.expect(PROMPT)
    return child.before


def finish(child):
    child.expect(pexpect.EOF)
    child.close()
    return child.exitstatus


@pytest.fixture
def strategy(tmp_path):
    f = tmp_path / "go.pl"
    f.write_text(':- strategy(go/1, "Plan from the reception.").\n'
                 "go(To) :- shortest_path(reception, To, P), length(P, N), format('~w nodes~n', [N]).\n")
    return f


def test_map_session_planner_answers_help_and_halt(strategy):
    child = spawn("--map", "scenarios/maps/irst.yaml", "--strategy", str(strategy))
    banner = child.before
    assert "map irst: 18 nodes" in banner and "strategy go.pl: entries go/1" in banner
    out = ask(child, "shortest_path(reception, printer_room, P).")
    assert "P = [reception, west_s, x_wc, west_n1, west_n2, printer_room]." in out
    assert "% plan shortest_path reception -> printer_room:" in out
    # ';' asks for more answers
    child.sendline("all_paths(reception, west_n2, [max_paths(2)], Ps), member(P, Ps).")
    child.expect(r"P = \[reception, west_s, x_wc, west_n1, west_n2\]")
    child.send(";")
    child.expect(r"P = \[reception, west_s, x_wc, central, [a-z_, ]+, west_n2\]\.")
    child.expect(PROMPT)
    out = ask(child, "help(shortest_path).")
    assert "shortest_path(+From, +To, -Path) is semidet." in out and "geometrically shortest" in out
    assert "4 nodes" in ask(child, "go(west_n1).")
    # line editing and history: Ctrl-A goes to the start of the line, the up arrow recalls the last query
    child.send("X = 2.")
    child.send("\x01")
    child.send("Y = 1, ")
    child.sendline("")
    child.expect(r"Y = 1,\s+X = 2\.")
    child.expect(PROMPT)
    child.send("\x1b[A")
    time.sleep(0.2)
    child.sendline("")
    child.expect(r"Y = 1,\s+X = 2\.")
    child.expect(PROMPT)
    # interface primitives say clearly that there is no simulation
    assert "no navigation level" in ask(child, "query_position(P).")
    child.sendline("halt.")
    assert finish(child) == 0


def test_errors_print_one_readable_line():
    child = spawn("--map", "scenarios/maps/irst.yaml", "--quiet")
    out = ask(child, "node_get_type(west_n9, T).")
    errors = [ln for ln in out.splitlines() if "ERROR" in ln]
    assert len(errors) == 1 and "unknown node 'west_n9' (known: central" in errors[0]
    assert "Traceback" not in out
    # halt reached inside a goal does not end the session: it is cancelled, with a warning, and fails
    out = ask(child, "X = 1, halt(4).")
    assert "halt(4) inside a goal is cancelled" in out and "false." in out
    child.sendline("halt(4).")  # halt(N) typed as the query leaves, with its status
    assert finish(child) == 4


def test_ctrl_c_interrupts_a_running_goal():
    child = spawn("--map", "scenarios/maps/irst.yaml")
    child.sendline("repeat, fail.")
    time.sleep(0.5)
    child.sendintr()
    child.expect("Action")
    child.send("a")  # abort back to the prompt
    child.expect(PROMPT)
    out = ask(child, "X = still_alive.")
    assert "X = still_alive." in out
    child.sendeof()  # Ctrl-D leaves too
    assert finish(child) == 0


def test_scenario_session_drives_the_simulated_robot():
    child = spawn("--scenario", "scenarios/plain.yaml", timeout=60)
    assert "scenario plain: robot in reception" in child.before
    assert "strategy plan_execute.pl: entries navigate_to/1" in child.before  # the scenario's own strategy
    out = ask(child, "query_position(P), shortest_path(P, printer_room, Path), start_navigation(Path),"
                     " wait_navigation(S), query_position(Q).")
    assert "% [    0.0s] navigation started along [reception, west_s, x_wc, west_n1, west_n2, printer_room]" in out
    assert "S = success" in out and "Q = printer_room." in out
    # Ctrl-C inside a long simulator call stops it at once, and the session goes on
    child.sendline("wait(100000).")
    time.sleep(1.0)
    child.sendintr()
    child.expect(PROMPT)
    assert "interrupted by the user" in child.before
    assert "T = " in ask(child, "query_time(T).")
    child.sendline("halt(3).")
    assert finish(child) == 3


def test_a_halt_inside_a_strategy_does_not_end_the_session(tmp_path):
    halts = tmp_path / "halts.pl"
    halts.write_text(':- strategy(halts/1, "Halt, then say so.").\n'
                     "halts(X) :- ( halt(0) -> X = halted ; X = still_here ).\n")
    child = spawn("--scenario", "scenarios/plain.yaml", "--strategy", str(halts), "--quiet", timeout=60)
    out = ask(child, "halts(X).")
    assert "halt(0) inside a goal is cancelled" in out and "X = still_here." in out
    assert "Q = reception." in ask(child, "query_position(Q).")  # the simulation is still there
    child.sendline("halt.")
    assert finish(child) == 0


def test_bad_input_exits_2_with_one_line():
    out = subprocess.run(TACNAV + ["shell", "--map", "no/such/map.yaml"], cwd=ROOT, capture_output=True,
                         text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == [out.stderr.strip()]
    assert "no/such/map.yaml" in out.stderr


def test_a_failed_query_says_why_and_a_typo_is_one_error_line():
    child = spawn("--map", "scenarios/maps/irst.yaml", "--quiet")
    out = ask(child, "shortest_path(reception, lab, P) then tactic_fail(gave_up(P)).")
    assert "false." in out
    assert "% why: gave_up([reception,west_s,x_wc,central,lab])" in out
    out = ask(child, "fail.")  # a query without a tactic's reason: no stale "why"
    assert "false." in out and "why" not in out
    # a mistyped predicate: one error line naming the likely one, no "Correct to:" question, no tracer
    out = ask(child, "shortest_pth(reception, lab, P).")
    errors = [ln for ln in out.splitlines() if "ERROR" in ln]
    assert len(errors) == 1 and "unknown procedure shortest_pth/3 (did you mean shortest_path/3?)" in errors[0]
    assert "Correct to" not in out and "Exception" not in out and "false." not in out
    assert "X = fine." in ask(child, "X = fine.")
    child.sendline("halt.")
    assert finish(child) == 0


def test_trace_show_and_trajectory_draw_the_run_so_far(tmp_path):
    from PIL import Image

    child = spawn("--scenario", "scenarios/plain.yaml", "--quiet", timeout=60)
    banner = child.before
    assert "trace_show." in banner and "trajectory('run.png')." in banner
    assert "Ctrl-C stops wait/1 and wait_navigation/1 at once" in banner and "Action menu (a = abort" in banner
    out = ask(child, "query_position(P) then shortest_path(P, lab, Path) then start_navigation(Path)"
                     " then wait_navigation(S).")
    assert "S = success." in out
    out = ask(child, "trace_show.")
    lines = [ln.strip() for ln in out.splitlines()]
    assert any(ln.startswith("then: success") for ln in lines)
    assert any("wait_navigation(success): success" in ln for ln in lines)
    png = tmp_path / "so_far.png"
    out = ask(child, f"trajectory('{png}').")
    assert f"% wrote {png}" in out
    assert Image.open(png).size == (1200, 900)
    out = ask(child, f"trajectory('{tmp_path / 'run.txt'}').")
    assert "ERROR" in out and "does not end in .png" in out
    child.sendline("halt.")
    assert finish(child) == 0


def test_a_second_strategy_with_the_same_entry_warns_and_help_shows_entry_docs(tmp_path):
    one, two = tmp_path / "one.pl", tmp_path / "two.pl"
    one.write_text(':- strategy(go/1, "Go the first way.").\ngo(_).\n')
    two.write_text(':- strategy(go/1, "Go the second way.").\ngo(_).\n')
    child = spawn("--map", "scenarios/maps/irst.yaml", "--strategy", str(one), "--strategy", str(two))
    assert "warning: two.pl defines go/1 again (one.pl did)" in child.before
    out = ask(child, "help(go).")
    assert "go/1: strategy entry point" in out and "Go the second way." in out
    child.sendline("halt.")
    assert finish(child) == 0

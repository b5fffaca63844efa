"""The tactic language inside the embedded engine, over the real primitives.

The plunit tests (tests/prolog/test_tactics.pl) cover the tacticals with
scripted leaves; these check what only the real bridge shows: committed choice
with a real navigation command, failure descriptions reaching on_failure/3,
program errors of primitives ending a run as ``error``, the operators seen by
user code, and the trace's simulated times from the navigation level's clock.
"""

from __future__ import annotations

import pytest

from reasoner.bridge.engine import PrologError
from reasoner.run.strategy import run_entry
from scripted_nav import obstacle_on


@pytest.fixture
def eng(engine, scripted):
    """Every navigation fails on its first arc with an obstacle after 4 simulated seconds; the
    obstacle is fixed."""
    nav = scripted(then=obstacle_on(0), seconds=4.0, fixed=True)
    return engine, nav


NAVIGATE = ("query_position(P) then shortest_path(P, x_wc, Path) then start_navigation(Path) "
            "then wait_navigation(S) then S == success")


def test_a_navigation_command_runs_once_when_a_later_goal_fails(eng):
    e, nav = eng
    # Prolog backtracks into the `then` chain after `fail`; the command is not repeated.
    start = "query_position(P) then shortest_path(P, x_wc, Path) then start_navigation(Path)"
    assert e.query_once(f"({start}), member(_, [1, 2, 3]), fail ; true") is not None
    assert nav.started == [["reception", "west_s", "x_wc"]]


def test_orelse_second_branch_only_after_failure(eng):
    e, nav = eng
    res = e.query_once(f"({NAVIGATE}) orelse (query_position(Q), Alt = Q)")
    assert res["Alt"] == "reception"
    assert len(nav.started) == 1
    res = e.query_once("query_position(Q) orelse start_navigation([reception, west_s])")
    assert res["Q"] == "reception" and len(nav.started) == 1


def test_on_failure_receives_the_failure_description(eng):
    e, _ = eng
    goal = (f"on_failure(({NAVIGATE}) orelse (query_failure_description(D) then tactic_fail(D)), "
            "obstacle(A, B), (perceive_fixed_obstacle, set_arc_inaccessible(A, B)))")
    res = e.query_once(goal + ", (arc_accessible(A, B) -> Acc = yes ; Acc = no)")
    assert (res["A"], res["B"], res["Acc"]) == ("reception", "west_s", "no")


def test_failure_reason_of_a_run(eng):
    e, _ = eng
    out = run_entry(e, f"({NAVIGATE}) orelse (query_failure_description(D) then tactic_fail(D))")
    assert (out.outcome, out.reason) == ("failure", "obstacle(reception, west_s)")
    ends = {n.name: n.sim_end for n in out.trace}
    assert ends["wait_navigation"] == 4.0                 # the trace uses the navigation level's clock


def test_an_unknown_node_is_an_error_not_a_failure(eng):
    e, nav = eng
    # orelse / on_failure do not swallow a program error
    with pytest.raises(PrologError, match="unknown node 'west_n9'"):
        e.query_once("on_failure(shortest_path(reception, west_n9, _), _, true) orelse true")
    out = run_entry(e, "try(shortest_path(reception, west_n9, P)) then start_navigation(P)")
    assert out.outcome == "error"
    assert "shortest_path/3: unknown node 'west_n9'" in out.reason
    assert nav.started == []
    assert [n.outcome for n in out.trace] == ["error", "error", "error"]


def test_no_map_error(eng):
    e, _ = eng
    e.set_context()
    out = run_entry(e, "shortest_path(reception, x_wc, _)")
    assert out.outcome == "error" and "no map loaded" in out.reason


def test_operators_in_user_code(eng):
    e, _ = eng
    assert e.query_once("X = (a then b orelse c), X == orelse(then(a, b), c)") is not None
    assert e.query_once("X = try(a then b), X == try(then(a, b))") is not None


def test_tacticals_are_documented_for_help():
    """The PlDoc headers of the Prolog files feed help/1 (the bridge reads the %! blocks): every export of
    tactics.pl, what a strategy sees, has one."""
    from reasoner.bridge.docs import doc_blocks

    docs = doc_blocks()
    for key in [("then", 2), ("orelse", 2), ("try", 1), ("repeat", 2), ("until", 2), ("until", 3),
                ("if_then_else", 3), ("on_failure", 3), ("tactic_fail", 1), ("tactic", 1), ("strategy", 2),
                ("last_failure", 1), ("sim_now", 1), ("trace_reset", 0), ("trace_node", 10), ("trace_elided", 1),
                ("trace_bounds", 3), ("set_trace_bounds", 3)]:
        assert key in docs, key

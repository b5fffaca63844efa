"""Strategy files: loading errors with file:line before anything runs, entry points, and runs under limits.

The engine is the real embedded SWI-Prolog with every primitive; the map is the
IRST map; the navigation level is the scripted one of tests/scripted_nav.py (navigations succeed
after 10 simulated seconds; ``wait`` advances the clock).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from reasoner.run.strategy import Outcome, StrategyError, load_strategy, run_entry, vet_strategy
from scripted_nav import obstacle_on

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "strategies"


@pytest.fixture
def world(scripted):
    """A navigation level that reaches the end of every path after 10 simulated seconds."""
    return scripted()


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


# -- loading ------------------------------------------------------------------------------


def test_good_file_lists_its_entries(engine):
    info = load_strategy(engine, DATA / "good.pl", exclusive=True)
    assert info.entries == {
        "navigate_to/1": "Plan the shortest path and follow it once.",
        "plan_only/2": "Plan the shortest path from where the robot is.",
    }
    assert info.lines == {"navigate_to/1": 2, "plan_only/2": 3}
    assert info.warnings == ()


def test_syntax_error_names_file_and_line(engine):
    with pytest.raises(StrategyError) as exc:
        load_strategy(engine, DATA / "syntax_error.pl", exclusive=True)
    [problem] = exc.value.problems
    assert (Path(problem.file).name, problem.line, problem.kind) == ("syntax_error.pl", 6, "error")
    assert "Syntax error" in problem.message
    assert "syntax_error.pl:6: error: Syntax error" in str(exc.value)


def test_undefined_predicate_names_file_and_line(engine):
    with pytest.raises(StrategyError) as exc:
        load_strategy(engine, DATA / "undefined.pl", exclusive=True)
    [problem] = exc.value.problems
    assert (Path(problem.file).name, problem.line) == ("undefined.pl", 7)
    assert problem.message == "call to undefined procedure plan_route/3"


def test_undefined_calls_found_inside_tacticals_and_helpers(engine, tmp_path):
    p = write(tmp_path, "deep.pl", """\
:- strategy(go/1, "Doc.").

go(T) :-
    on_failure(query_position(P) then shortest_path(P, T, _),
               _,
               recover(T)).

recover(T) :-
    try(replan_from(T))
    orelse shortest_path(T, T).
""")
    _, problems = vet_strategy(engine, p, exclusive=True)
    found = [(pr.line, pr.message) for pr in problems]
    assert found == [
        (9, "call to undefined procedure replan_from/1"),
        (10, "call to undefined procedure shortest_path/2"),   # the primitive is shortest_path/3
    ]


def test_primitives_tacticals_and_library_count_as_defined(engine, tmp_path):
    p = write(tmp_path, "fine.pl", """\
:- strategy(go/1, "Doc.").
go(T) :-
    query_position(P),
    shortest_path(P, T, Path),
    last(Path, T),
    repeat(2, try(wait(1.0))),
    if_then_else(P == T, true, tactic_fail(far)).
""")
    info, problems = vet_strategy(engine, p, exclusive=True)
    assert problems == []
    assert list(info.entries) == ["go/1"]


def test_a_strategy_sees_the_tactic_language_not_the_engines_plumbing(engine, tmp_path):
    p = write(tmp_path, "plumbing.pl", """\
:- strategy(go/0, "Doc.").
go :-
    sim_now(T0), trace_elided(_), last_failure(_) orelse true,
    message_line(foo, _),
    run_entry_text("true", user, [], _, _),
    load_strategy('x.pl', [], _, _),
    check_sim_limit,
    T0 >= 0.
""")
    _, problems = vet_strategy(engine, p, exclusive=True)
    assert [(pr.line, pr.message) for pr in problems] == [
        (4, "call to undefined procedure message_line/2"),
        (5, "call to undefined procedure run_entry_text/5"),
        (6, "call to undefined procedure load_strategy/4"),
        (7, "call to undefined procedure check_sim_limit/0"),
    ]


def test_message_hook_is_defined_once_by_tacnav(engine):
    got = engine.query_once(
        "findall(F, (clause(user:message_hook(_, _, _), _, R), clause_property(R, file(F))), Fs)")
    ours = {Path(f).name for f in got["Fs"] if "/reasoner/" in f}
    assert ours == {"messages.pl"}


def test_entry_declared_but_not_defined(engine, tmp_path):
    p = write(tmp_path, "nodef.pl", ':- strategy(go/1, "Doc.").\n:- strategy(stay/0, "Doc.").\nstay.\n')
    with pytest.raises(StrategyError) as exc:
        load_strategy(engine, p, exclusive=True)
    assert [(pr.line, pr.message) for pr in exc.value.problems] == [
        (1, "entry point go/1 is declared but not defined")]


def test_no_entry_point_is_an_error(engine, tmp_path):
    p = write(tmp_path, "noentry.pl", "go(_).\n")
    with pytest.raises(StrategyError, match="no entry point declared"):
        load_strategy(engine, p, exclusive=True)


def test_error_in_directive_names_the_line(engine, tmp_path):
    p = write(tmp_path, "directive.pl", ':- strategy(go/0, "Doc.").\ngo.\n:- atom_length(X, X).\n')
    with pytest.raises(StrategyError) as exc:
        load_strategy(engine, p, exclusive=True)
    [problem] = exc.value.problems
    assert problem.line == 3
    assert "atom_length" in problem.message or "instantiated" in problem.message


def test_bad_declaration(engine, tmp_path):
    p = write(tmp_path, "baddecl.pl", ':- strategy(go, "Doc.").\ngo.\n')
    with pytest.raises(StrategyError) as exc:
        load_strategy(engine, p, exclusive=True)
    assert exc.value.problems[0].line == 1
    assert "predicate_indicator" in exc.value.problems[0].message


def test_warnings_do_not_stop_loading(engine, tmp_path):
    p = write(tmp_path, "singleton.pl", ':- strategy(go/1, "Doc.").\ngo(X) :- true.\n')
    info = load_strategy(engine, p, exclusive=True)
    [w] = info.warnings
    assert (w.kind, w.line) == ("warning", 2)
    assert "Singleton" in w.message


def test_an_earlier_strategy_does_not_linger(engine, tmp_path):
    a = write(tmp_path, "a.pl", ':- strategy(go/0, "A.").\ngo :- helper.\nhelper.\n')
    b = write(tmp_path, "b.pl", ':- strategy(go/0, "B.").\ngo :- helper.\n')
    load_strategy(engine, a, exclusive=True)
    with pytest.raises(StrategyError, match=r"b\.pl:2: error: call to undefined procedure helper/0"):
        load_strategy(engine, b, exclusive=True)


def test_missing_file(engine, tmp_path):
    with pytest.raises(StrategyError, match="no such strategy file"):
        load_strategy(engine, tmp_path / "nope.pl", exclusive=True)


def test_reload_after_fix(engine, tmp_path):
    p = write(tmp_path, "fixme.pl", ':- strategy(go/0, "Doc.").\ngo :- nothing_here.\n')
    with pytest.raises(StrategyError):
        load_strategy(engine, p, exclusive=True)
    p.write_text(':- strategy(go/0, "Doc.").\ngo :- true.\n')
    assert list(load_strategy(engine, p, exclusive=True).entries) == ["go/0"]


# -- running ------------------------------------------------------------------------------


def test_run_success_with_trace(engine, world):
    load_strategy(engine, DATA / "good.pl", exclusive=True)
    out = run_entry(engine, "navigate_to(printer_room)")
    assert (out.outcome, out.reason) == ("success", "")
    assert world.started == [["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]]
    root = out.trace[0]
    assert (root.name, root.parent, root.outcome) == ("navigate_to", 0, "success")
    assert (root.sim_start, root.sim_end) == (0.0, 10.0)
    steps = [n.name for n in out.trace if n.parent == 2]
    assert steps == ["query_position", "shortest_path", "start_navigation", "wait_navigation", "arrived"]


def test_run_failure_reason(engine, world):
    load_strategy(engine, DATA / "good.pl", exclusive=True)
    world.position = "printer_room"
    out = run_entry(engine, "navigate_to(printer_room)")
    # shortest_path(printer_room, printer_room, [printer_room]) then the navigation succeeds at once
    assert out.outcome == "success"
    out = run_entry(engine, "plan_only(printer_room, [a])")
    assert out.outcome == "failure"
    assert out.reason.startswith("failed(shortest_path(printer_room, printer_room, [a]))")


def test_unknown_node_ends_as_error_with_message(engine, world):
    load_strategy(engine, DATA / "good.pl", exclusive=True)
    out = run_entry(engine, "navigate_to(west_n9)")
    assert out.outcome == "error"
    assert "unknown node 'west_n9'" in out.reason
    assert {n.outcome for n in out.trace if n.name in ("navigate_to", "then", "shortest_path")} == {"error"}
    assert world.started == []


def test_goal_that_does_not_parse(engine):
    out = run_entry(engine, "navigate_to(")
    assert out.outcome == "error"
    assert out.trace == []


def test_infinite_loop_times_out_on_the_wall_limit(engine, tmp_path):
    p = write(tmp_path, "spin.pl", ':- strategy(spin/0, "Never ends.").\nspin :- spin.\n')
    load_strategy(engine, p, exclusive=True)
    out = run_entry(engine, "spin", wall_limit=0.5)
    assert out.outcome == "timeout"
    assert out.reason == "wall-clock limit of 0.5 s exceeded"
    assert [(n.name, n.outcome) for n in out.trace] == [("spin", "error")]


def test_inference_limit(engine, tmp_path):
    p = write(tmp_path, "count.pl", ':- strategy(count/0, "Counts.").\ncount :- between(1, inf, _), fail.\n')
    load_strategy(engine, p, exclusive=True)
    out = run_entry(engine, "count", inference_limit=50_000)
    assert (out.outcome, out.reason) == ("timeout", "inference limit of 50,000 exceeded")


def test_sim_time_overrun_times_out_with_the_trace_so_far(engine, world, tmp_path):
    p = write(tmp_path, "dawdle.pl", ':- strategy(dawdle/0, "Waits forever.").\n'
                                     'dawdle :- until(wait(5), fail, 1000).\n')
    load_strategy(engine, p, exclusive=True)
    out = run_entry(engine, "dawdle", sim_time_limit=22.0)
    assert out.outcome == "timeout"
    assert out.reason.startswith("simulated-time limit of 22.0 s exceeded")
    waits = [n for n in out.trace if n.name == "wait"]
    assert [n.outcome for n in waits] == ["success"] * 5
    assert world.sim_time == 25.0
    assert out.trace[0].outcome == "error"


def test_sim_clock_callable_drives_the_trace_times(engine, tmp_path):
    p = write(tmp_path, "ticks.pl", ':- strategy(ticks/0, "Three steps.").\nticks :- true then true then true.\n')
    load_strategy(engine, p, exclusive=True)
    clock = iter(range(100))
    out = run_entry(engine, "ticks", sim_clock=lambda: float(next(clock)))
    assert out.outcome == "success"
    starts = [n.sim_start for n in out.trace]
    assert starts == sorted(starts) and starts[0] > 0
    # without a clock (and no navigation level) the trace is at 0.0
    out = run_entry(engine, "ticks")
    assert {n.sim_start for n in out.trace} == {0.0}


def test_one_clock_the_trace_and_query_time_read_the_same(engine, tmp_path):
    """The run's clock is the context's: the hook tacnav:sim_time/1 keeps one clause, query_time/1 reads it too."""
    p = write(tmp_path, "clock.pl", ':- strategy(clock/1, "Reads the clock.").\n'
                                    'clock(T) :- query_time(T), T > 40.0.\n')
    load_strategy(engine, p, exclusive=True)
    ticks = iter(range(40, 100))
    out = run_entry(engine, "clock(_)", sim_clock=lambda: float(next(ticks)))
    assert out.outcome == "success"
    assert 40.0 <= out.trace[0].sim_start < out.trace[0].sim_end    # the trace's times, from the same clock
    assert engine.query_once("aggregate_all(count, clause(tacnav:sim_time(_), _), N)") == {"N": 1}
    assert engine.context.clock is None                    # the run's clock ends with the run


def test_sim_clock_limit_without_navigation(engine, tmp_path):
    p = write(tmp_path, "steps.pl", ':- strategy(steps/0, "Many steps.").\nsteps :- repeat(1000, true).\n')
    load_strategy(engine, p, exclusive=True)
    t = iter(range(10_000))
    out = run_entry(engine, "steps", sim_time_limit=50, sim_clock=lambda: float(next(t)))
    assert out.outcome == "timeout"
    assert "simulated-time limit of 50.0 s" in out.reason


@pytest.mark.parametrize("kwargs", [{"inference_limit": 0}, {"wall_limit": -1}, {"sim_time_limit": "x"}],
                         ids=["inferences", "wall", "sim"])
def test_bad_limits(engine, kwargs):
    with pytest.raises(ValueError, match="must be a positive"):
        run_entry(engine, "true", **kwargs)


def test_outcome_names():
    with pytest.raises(ValueError, match="unknown outcome 'ok'"):
        Outcome("ok", "", [])


# -- the reference page -------------------------------------------------------------------


def test_reference_page_lists_every_registered_primitive():
    from reasoner import primitives
    from reasoner.bridge.docs import DOCS_PAGE, primitives_markdown

    text = DOCS_PAGE.read_text()
    assert primitives_markdown() in text, "regenerate with: python -m reasoner.bridge.docs"
    for prim in primitives.PRIMITIVES:
        assert f"| `{prim.head}` | {prim.det} |" in text, prim.key
    for tactical in ["then(T1, T2)", "orelse(T1, T2)", "try(T)", "repeat(N, T)", "until(T, Cond)",
                     "if_then_else(C, T, E)", "on_failure(T, Reason, H)", "tactic_fail(Reason)"]:
        assert f"`{tactical}`" in text, tactical
    for term in ["obstacle(From, To)", "bumper(From, To)", "emergency_stop(From, To)", "lost(Expected, Actual)"]:
        assert f"`{term}`" in text, term


def worked_example(tmp_path) -> Path:
    from reasoner.bridge.docs import DOCS_PAGE

    text = DOCS_PAGE.read_text()
    section = text[text.index("## A worked strategy"):]
    code = section[section.index("```prolog\n") + len("```prolog\n"):]
    p = tmp_path / "worked.pl"
    p.write_text(code[:code.index("```")])
    return p


def test_worked_example_is_valid_and_safe(engine, tmp_path):
    info = load_strategy(engine, worked_example(tmp_path), sandbox=True, exclusive=True)
    assert list(info.entries) == ["navigate_to/1"]


def test_worked_example_runs(engine, world, tmp_path):
    load_strategy(engine, worked_example(tmp_path), exclusive=True)
    out = run_entry(engine, "navigate_to(printer_room)")
    assert (out.outcome, world.position) == ("success", "printer_room")
    out = run_entry(engine, "navigate_to(west_n9)")
    assert out.outcome == "error" and "west_n9" in out.reason


@pytest.mark.parametrize("fixed", [False, True], ids=["crowd", "fixed"])
def test_worked_example_reacts_to_an_obstacle(engine, scripted, tmp_path, fixed):
    # the first navigation stops on its second arc, an obstacle there (fixed or not), after 3 s
    nav = scripted(outcomes=[(obstacle_on(1), 3.0)], fixed=fixed)
    load_strategy(engine, worked_example(tmp_path), exclusive=True)
    out = run_entry(engine, "navigate_to(printer_room)")
    # a fixed obstacle is recorded where it stands: inside west_s, between reception and x_wc
    # (record_obstacle/3); the arc itself stays accessible
    cut = engine.query_once("transit_blocked(west_s, reception, x_wc)") is not None
    assert cut == fixed
    assert engine.query_once("arc_accessible(west_s, x_wc)") is not None
    if fixed:   # the only way on is blocked: no path is left from the robot's side
        assert (out.outcome, out.reason) == ("failure", "failed(shortest_path(west_s, printer_room, _))")
        assert len(nav.started) == 1
    else:       # a crowd: beep, wait 5 s, and go on along a new plan from west_s
        assert out.outcome == "success"
        assert nav.count("signal_robot_presence") == 1
        assert nav.started[1][0] == "west_s" and nav.started[1][-1] == "printer_room"
        assert nav.sim_time == 3.0 + 5.0 + 10.0


def test_a_module_strategy_file(engine, world, tmp_path):
    p = write(tmp_path, "modnav.pl", """\
:- module(modnav, [navigate_to/1]).
:- strategy(navigate_to/1, "A module strategy.").
navigate_to(T) :- query_position(P) then shortest_path(P, T, Path) then start_navigation(Path)
    then wait_navigation(success).
""")
    info = load_strategy(engine, p, exclusive=True)
    assert list(info.entries) == ["navigate_to/1"]
    assert run_entry(engine, "navigate_to(x_wc)").outcome == "success"
    p.write_text(p.read_text().replace("start_navigation(Path)", "start_navigaton(Path)"))
    with pytest.raises(StrategyError, match=r"modnav\.pl:3: error: call to undefined procedure start_navigaton/1"):
        load_strategy(engine, p, exclusive=True)


def test_the_navigation_levels_time_limit_is_a_timeout(engine, world, tmp_path):
    """A primitive raising a TacnavError of kind time_limit (the runner's deadline) ends the run as timeout."""
    from planning.errors import TacnavError

    class Deadline(TacnavError):
        kind = "time_limit"

    def wait(seconds):
        raise Deadline("simulated time limit of 30 s reached while waiting")

    world.wait = wait
    p = write(tmp_path, "waits.pl", ':- strategy(waits/0, "Waits.").\nwaits :- wait(100).\n')
    load_strategy(engine, p, exclusive=True)
    out = run_entry(engine, "waits")
    assert (out.outcome, out.reason) == ("timeout", "simulated time limit of 30 s reached while waiting")


def test_loading_is_additive_by_default(engine, tmp_path):
    """Like consult/1 (the shell loads several files): a redefinition is a warning naming the earlier file."""
    a = write(tmp_path, "first.pl", ':- strategy(go/0, "A.").\ngo.\nhelper.\n')
    b = write(tmp_path, "second.pl", ':- strategy(go/0, "B.").\n:- strategy(other/0, "B.").\ngo :- helper.\n'
                                     'other.\n')
    load_strategy(engine, a, exclusive=True)
    info = load_strategy(engine, b)
    assert [w.line for w in info.warnings] == [3]
    assert "first.pl" in info.warnings[0].message
    assert run_entry(engine, "go").outcome == "success"       # helper/0 of first.pl is still there

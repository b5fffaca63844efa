"""The bridge: every primitive callable from Prolog with its documented modes, every error case.

The navigation level is the scripted one of tests/conftest.py: commands are
recorded, ``wait_navigation`` plays back a queue of outcomes. The map is the
real IRST map; planners are checked against networkx on the same graph.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import networkx as nx
import pytest

from planning import load_map
from planning.interface import FailureDescription
from reasoner import primitives
from reasoner.bridge.docs import doc_blocks
from reasoner.bridge.engine import Engine, PrologError

ROOT = Path(__file__).resolve().parent.parent
IRST = ROOT / "scenarios" / "maps" / "irst.yaml"

def _test_predicate(name, spec, fn):
    """A foreign predicate made for one test (neither a registry entry nor a declared engine predicate)."""
    reg = primitives.registry
    return reg.Primitive(name, reg._params(spec), fn, "det", "", reg.ENGINE)



@pytest.fixture
def eng(engine):
    return engine


@pytest.fixture
def world(engine, scripted):
    lines = []
    nav = scripted(log=lines.append)
    return engine, nav.map, nav, lines


def _graph(m):
    g = nx.Graph()
    for a, b, e in m.graph.edges(data=True):
        if e["accessible"]:
            g.add_edge(a, b, weight=e["geometric"])
    return g


def err(eng, goal):
    with pytest.raises(PrologError) as info:
        eng.query_once(goal)
    return info.value


# -- the engine itself ---------------------------------------------------------------


def test_engine_is_one_per_process(eng):
    assert Engine.instance() is eng


def test_query_conversion(eng):
    got = eng.query_once("X = 1, Y = 2.5, A = foo, L = [a, 'B c'], T = f(x, 'A b'), S = \"str\", _Hidden = 1")
    assert got == {"X": 1, "Y": 2.5, "A": "foo", "L": ["a", "B c"], "T": "f(x,'A b')", "S": "str"}
    assert eng.query_once("fail") is None
    assert eng.query_once("true") == {}
    assert eng.query_all("member(X, [c, b, a])") == [{"X": "c"}, {"X": "b"}, {"X": "a"}]
    assert eng.query_all("between(1, 100, X)", limit=3) == [{"X": 1}, {"X": 2}, {"X": 3}]
    assert eng.query_once("length(L, 2)") == {"L": [None, None]}


def test_query_errors_carry_term_and_message(eng):
    e = err(eng, "X is 1/0")
    assert "evaluation_error(zero_divisor)" in e.term
    assert "zero_divisor" in e.message
    e = err(eng, "this is not prolog(")
    assert "syntax_error" in e.term
    e = err(eng, "no_such_predicate_anywhere(1)")
    assert "no_such_predicate_anywhere/1" in e.message


def test_consult_reports_file_and_line(eng, tmp_path):
    good = tmp_path / "good.pl"
    good.write_text("bridge_test_fact(42).\n")
    eng.consult(good)
    assert eng.query_once("bridge_test_fact(X)") == {"X": 42}
    bad = tmp_path / "bad.pl"
    bad.write_text("ok(1).\n\nbroken(X :- .\n")
    with pytest.raises(PrologError) as info:
        eng.consult(bad)
    assert f"{bad}:3" in str(info.value)
    with pytest.raises(PrologError, match="no such file"):
        eng.consult(tmp_path / "missing.pl")


# -- every primitive with its documented modes ------------------------------------------------

REF_PATH = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]

# name/arity -> (goal, check(bindings, m, nav)) ; every registered primitive must appear here
CALLS = {
    "node_get_type/2": ("node_get_type(x_wc, T)", lambda b, m, n: b["T"] == "cross"),
    "node_get_objects/2": ("node_get_objects(printer_room, O)", lambda b, m, n: "printer_ux" in b["O"]),
    "node_get_landmarks/2": (
        "node_get_landmarks(x_wc, L)", lambda b, m, n: b["L"] == list(m.graph.nodes["x_wc"]["landmarks"])),
    "node_get_accessible_nodes/2": (
        "node_get_accessible_nodes(x_wc, N)", lambda b, m, n: b["N"] == sorted(m.graph.adj["x_wc"])),
    "arc_get_type/3": ("arc_get_type(west_n2, printer_room, T)", lambda b, m, n: b["T"] == "door"),
    "arc_get_cost/4": (
        "arc_get_cost(x_wc, west_n1, geometric, C)",
        lambda b, m, n: b["C"] == pytest.approx(m.graph.edges["x_wc", "west_n1"]["geometric"])),
    "arc_get_crowding/3": (
        "arc_get_crowding(x_wc, central, C)",
        lambda b, m, n: b["C"] == pytest.approx(m.graph.edges["x_wc", "central"]["crowding"])),
    "arc_add_failure_description/3": (
        "arc_add_failure_description(x_wc, west_n1, crowding(6))",
        lambda b, m, n: m.graph.edges["x_wc", "west_n1"]["failures"][-1].term == "crowding(6)"),
    "arc_get_failure_descriptions/3": (
        "arc_add_failure_description(x_wc, west_n1, fixed_obstacle(box)),"
        " arc_get_failure_descriptions(x_wc, west_n1, [T-D])",
        lambda b, m, n: b["T"] == 0.0 and b["D"] == "fixed_obstacle(box)"),
    "set_arc_inaccessible/2": (
        "set_arc_inaccessible(x_wc, west_n1)", lambda b, m, n: not m.graph.edges["x_wc", "west_n1"]["accessible"]),
    "set_arc_accessible/2": (
        "set_arc_inaccessible(x_wc, west_n1), set_arc_accessible(west_n1, x_wc)",
        lambda b, m, n: m.graph.edges["x_wc", "west_n1"]["accessible"]),
    "arc_accessible/2": (
        "arc_accessible(x_wc, west_n1), set_arc_inaccessible(x_wc, west_n1),"
        " ( arc_accessible(x_wc, west_n1) -> R = yes ; R = no )", lambda b, m, n: b["R"] == "no"),
    "revise_arcs_accessibility/0": (
        "arc_add_failure_description(x_wc, west_n1, fixed_obstacle), revise_arcs_accessibility,"
        " node_get_accessible_nodes(x_wc, N)", lambda b, m, n: b["N"] == ["central", "west_s"]),
    "revise_arcs_accessibility/1": (
        "arc_add_failure_description(x_wc, west_n1, fixed_obstacle), revise_arcs_accessibility(R)",
        lambda b, m, n: b["R"] == ["arc(west_n1,x_wc,inaccessible)"]),
    "block_transit/3": (
        "block_transit(central, x_wc, lab), shortest_path(x_wc, lab, P)",
        lambda b, m, n: b["P"] == ["x_wc", "west_n1", "west_n2", "x_nw", "north", "x_ne", "east_n", "x_ec",
                                   "central", "lab"] and m.graph.edges["central", "lab"]["accessible"]),
    "block_transit/4": (
        "block_transit(central, x_wc, lab, crowding(3))",
        lambda b, m, n: [o.term for o in m.obstacles] == ["crowding(3)"] and "central" in m.blocked),
    "unblock_transit/3": (
        "block_transit(central, x_wc, lab), unblock_transit(central, lab, x_wc)", lambda b, m, n: m.blocked == {}),
    "transit_blocked/3": (
        "block_transit(central, x_wc, lab), transit_blocked(central, x_ec, x_wc), "
        "( transit_blocked(central, lab, x_ec) -> Open = no ; Open = yes )", lambda b, m, n: b["Open"] == "yes"),
    "area_get_blocked_transits/2": (
        "block_transit(north, x_nw, office_n1), area_get_blocked_transits(north, T)",
        lambda b, m, n: b["T"] is not None and len(b["T"]) == 3),
    "object_location/2": ("object_location(printer_ux, N)", lambda b, m, n: b["N"] == "printer_room"),
    "node_get_geometry/2": ("node_get_geometry(west_s, G)", lambda b, m, n: b["G"] == "area(0.0,6.5,2.0,7.0)"),
    "object_get_position/2": (  # the IRST map gives its objects no position
        "( object_get_position(printer_ux, P) -> true ; P = none )", lambda b, m, n: b["P"] == "none"),
    "start_navigation/2": (
        "start_navigation([reception], reception_desk)",
        lambda b, m, n: n.commands[-1] == ("start_navigation", ["reception"], (0.0, 0.0))),
    "query_experience/3": (
        "query_experience(x_wc, west_n1, S), memberchk(passes-P, S)", lambda b, m, n: b["P"] == 0),
    "arc_get_failure_probability/3": (
        "arc_get_failure_probability(x_wc, west_n1, P)", lambda b, m, n: b["P"] == 0.5),
    "arc_get_expected_crowding/5": (
        "arc_get_expected_crowding(x_wc, central, 9, C, N)", lambda b, m, n: (b["C"], b["N"]) == (1.0, 0)),
    "arc_get_expected_crowding/4": (
        "arc_get_expected_crowding(x_wc, central, C, N)", lambda b, m, n: (b["C"], b["N"]) == (1.0, 0)),
    "start_navigation/1": (
        "start_navigation([reception, west_s])",
        lambda b, m, n: n.commands[-1] == ("start_navigation", ["reception", "west_s"])),
    "suspend_navigation/0": (
        "start_navigation([reception, west_s]), suspend_navigation, query_state(S)",
        lambda b, m, n: b["S"] == "suspended"),
    "restart_navigation/0": (
        "start_navigation([reception, west_s]), suspend_navigation, restart_navigation, query_state(S)",
        lambda b, m, n: b["S"] == "navigating"),
    "kill_navigation/0": (
        "start_navigation([reception, west_s]), kill_navigation, query_state(S)", lambda b, m, n: b["S"] == "idle"),
    "signal_robot_presence/0": (
        "signal_robot_presence", lambda b, m, n: n.commands[-1] == ("signal_robot_presence",)),
    "perceive_fixed_obstacle/0": (
        "( perceive_fixed_obstacle -> R = yes ; R = no )", lambda b, m, n: b["R"] == "no"),
    "perceive_crowding/0": ("( perceive_crowding -> R = yes ; R = no )", lambda b, m, n: b["R"] == "no"),
    "perceive_arc/3": (
        "perceive_arc(x_wc, west_n1, W)",
        lambda b, m, n: b["W"] == "clear" and n.commands[-1] == ("perceive_arc", "x_wc", "west_n1")),
    "wait/1": ("wait(2.5), wait(1)", lambda b, m, n: n.sim_time == 3.5),
    "wait_navigation/1": (
        "start_navigation([reception, west_s]), wait_navigation(S), query_position(P)",
        lambda b, m, n: b == {"S": "success", "P": "west_s"}),
    "query_position/1": ("query_position(P)", lambda b, m, n: b["P"] == "reception"),
    "query_state/1": ("query_state(S)", lambda b, m, n: b["S"] == "idle"),
    "query_failure_description/1": (
        "( query_failure_description(F) -> true ; F = none )", lambda b, m, n: b["F"] == "none"),
    "query_time/1": ("wait(4), query_time(T)", lambda b, m, n: b["T"] == 4.0),
    "query_navigation_history/1": (
        "start_navigation([reception, west_s, x_wc]), wait_navigation(_), query_navigation_history(H)",
        lambda b, m, n: b["H"] == ["reception", "west_s", "x_wc"]),
}

PLANNER_CALLS = {
    "shortest_path/3": ("shortest_path(reception, printer_room, P)", lambda b, m, n: b["P"] == REF_PATH),
    "shortest_path_avoiding/4": (
        "shortest_path_avoiding(reception, printer_room, [west_n1], P)",
        lambda b, m, n: b["P"] == ["reception", "west_s", "x_wc", "central", "x_ec", "east_n", "x_ne", "north",
                                   "x_nw", "west_n2", "printer_room"]),
    "least_crowded_path/3": (
        "least_crowded_path(reception, printer_room, P)", lambda b, m, n: b["P"][0] == "reception"),
    "easiest_path/3": ("easiest_path(reception, printer_room, P)", lambda b, m, n: b["P"][-1] == "printer_room"),
    "least_cost_path/4": (
        "least_cost_path(reception, printer_room, [geometric-1.0], P)", lambda b, m, n: b["P"] == REF_PATH),
    "plan/4": ("plan(shortest_path, reception, printer_room, P)", lambda b, m, n: b["P"] == REF_PATH),
    "all_paths/3": ("all_paths(reception, west_s, Ps)", lambda b, m, n: b["Ps"][0] == ["reception", "west_s"]),
    "all_paths/4": (
        "all_paths(reception, printer_room, [max_cost_ratio(1.5), max_paths(3)], Ps)",
        lambda b, m, n: b["Ps"][0] == REF_PATH and len(b["Ps"]) <= 3),
    "ord_constrained_paths/4": (
        "ord_constrained_paths(reception, printer_room, [west_n1], Ps)", lambda b, m, n: b["Ps"][0] == REF_PATH),
    "ord_constrained_paths/5": (
        "ord_constrained_paths(reception, printer_room, [west_n1], [max_paths(1)], Ps)",
        lambda b, m, n: b["Ps"] == [REF_PATH]),
    "unord_constrained_paths/4": (
        "unord_constrained_paths(reception, printer_room, [west_n1, west_s], Ps)",
        lambda b, m, n: b["Ps"][0] == REF_PATH),
    "unord_constrained_paths/5": (
        "unord_constrained_paths(reception, printer_room, [west_n1, west_s], [max_paths(1)], Ps)",
        lambda b, m, n: b["Ps"] == [REF_PATH]),
    "shortest_ord_constrained_path/4": (
        "shortest_ord_constrained_path(reception, printer_room, [west_n1], P)", lambda b, m, n: b["P"] == REF_PATH),
    "shortest_unord_constrained_path/4": (
        "shortest_unord_constrained_path(reception, printer_room, [west_n2, west_s], P)",
        lambda b, m, n: b["P"] == REF_PATH),
    "path_cost/3": (
        "shortest_path(reception, printer_room, P), path_cost(P, geometric, C), path_cost(P, [geometric-2], C2)",
        lambda b, m, n: b["C"] == pytest.approx(nx.path_weight(_graph(m), REF_PATH, "weight"))
        and b["C2"] == pytest.approx(2 * b["C"])),
    "common_subpath/2": (
        "common_subpath([[a, b, c], [a, b, d]], S)", lambda b, m, n: b["S"] == ["a", "b"]),
    "rectify_path/2": (
        "shortest_path(reception, printer_room, P), rectify_path(P, Ss)",
        lambda b, m, n: Ss_ok(b["Ss"], b["P"])),
    "path_to_end/3": (
        "path_to_end([reception, west_s, x_wc, west_n1], x_wc, R)", lambda b, m, n: b["R"] == ["x_wc", "west_n1"]),
    "path_to_moves/2": (
        "shortest_path(reception, printer_room, P), path_to_moves(P, Ms), Ms = [_|_]",
        lambda b, m, n: isinstance(b["Ms"], list)),
    "describe_moves/2": (
        "describe_moves([follow_to(2, corridor, left), turn_to(left), follow_to(1, door, any)], T)",
        lambda b, m, n: b["T"] == "Follow the corridor to the second corridor on the left, turn left, "
                                  "follow it to the first door."),
    "moves_to_path/4": (
        "shortest_path(reception, printer_room, P), P = [S, F|_], path_to_moves(P, Ms), moves_to_path(S, F, Ms, P2)",
        lambda b, m, n: b["P2"] == b["P"]),
}


def Ss_ok(subpaths, path):
    joined = subpaths[0] + [x for s in subpaths[1:] for x in s[1:]]
    return joined == path and all(a[-1] == b[0] for a, b in zip(subpaths, subpaths[1:]))


def test_every_primitive_has_a_call_here():
    assert set(CALLS) | set(PLANNER_CALLS) == set(primitives.BY_KEY)


@pytest.mark.parametrize("key", sorted(CALLS))
def test_primitive_callable_with_documented_modes(world, key):
    eng, m, nav, _ = world
    goal, check = CALLS[key]
    got = eng.query_once(goal)
    assert got is not None, goal
    assert check(got, m, nav), (goal, got)


@pytest.mark.parametrize("key", sorted(PLANNER_CALLS))
def test_planner_primitive_callable(world, key):
    eng, m, nav, _ = world
    goal, check = PLANNER_CALLS[key]
    got = eng.query_once(goal)
    assert got is not None, goal
    assert check(got, m, nav), (goal, got)


# -- failure descriptions, counters, log, clock ---------------------------------------------------


def test_failure_description_is_a_compound_term(world):
    eng, m, nav, lines = world
    nav.outcomes = [FailureDescription("obstacle", "x_wc", "west_n1")]
    got = eng.query_once(
        "start_navigation([reception, west_s, x_wc, west_n1]), wait_navigation(S),"
        " query_failure_description(F), F = obstacle(A, B), functor(F, Name, Arity)")
    assert got["S"] == "failure"
    assert (got["A"], got["B"], got["Name"], got["Arity"]) == ("x_wc", "west_n1", "obstacle", 2)
    assert got["F"] == "obstacle(x_wc,west_n1)"
    # the runner's record: one entry per distinct failure, however often it is queried
    eng.query_once("query_failure_description(_), query_failure_description(_)")
    assert eng.context.counters["failures"] == [{"kind": "obstacle", "at": 10.0, "arc": ["x_wc", "west_n1"]}]
    assert "failure: obstacle(x_wc,west_n1)" in lines


def test_lost_failure_names_expected_and_actual(world):
    eng, m, nav, _ = world
    nav.outcomes = [FailureDescription("lost", "west_s", "reception")]
    got = eng.query_once("start_navigation([reception, west_s]), wait_navigation(_),"
                         " query_failure_description(lost(E, A))")
    assert got == {"E": "west_s", "A": "reception"}
    assert eng.context.counters["failures"][0]["node"] == "reception"


def test_semidet_primitives_fail_cleanly(world, capfd):
    eng, m, nav, _ = world
    assert eng.query_once("perceive_fixed_obstacle") is None
    assert eng.query_once("perceive_crowding") is None
    assert eng.query_once("query_failure_description(_)") is None
    eng.query_once("set_arc_inaccessible(x_wc, west_n1)")
    assert eng.query_once("arc_accessible(x_wc, west_n1)") is None
    nav.fixed = nav.crowd = True
    assert eng.query_once("perceive_fixed_obstacle, perceive_crowding") == {}
    out = capfd.readouterr()
    assert "Traceback" not in out.err + out.out


def test_map_clock_follows_the_simulation(world):
    eng, m, nav, _ = world
    nav.sim_time = 42.0
    eng.query_once("arc_add_failure_description(x_wc, west_n1, crowding(6))")
    assert m.graph.edges["x_wc", "west_n1"]["failures"][-1].time == 42.0
    assert m.now == 42.0


def test_log_lines_and_counters(world):
    eng, m, nav, lines = world
    eng.query_once("set_arc_inaccessible(x_wc, west_n1), start_navigation([reception, west_s]), wait_navigation(_)")
    assert lines == [
        "map: arc x_wc-west_n1 set inaccessible",
        "navigation started along [reception, west_s]",
        "navigation ended: success",
    ]
    assert eng.context.counters["navigations"] == 1
    eng.set_context(map=m, nav=nav, log=lines.append)
    assert eng.context.counters["navigations"] == 0


def test_a_broken_log_does_not_undo_a_command(world, capfd):
    eng, m, nav, _ = world

    def broken(line):
        raise OSError("disk full")

    eng.set_context(map=m, nav=nav, log=broken)
    assert eng.query_once("start_navigation([reception, west_s]), start_navigation([reception, west_s])") == {}
    assert eng.context.counters["navigations"] == 2
    assert capfd.readouterr().err.count("the step log failed (OSError: disk full)") == 1


def test_planner_log_and_counters(world):
    eng, m, nav, lines = world
    eng.query_once("shortest_path(reception, printer_room, _), set_arc_inaccessible(x_wc, west_n1),"
                   " shortest_path(x_wc, printer_room, _)")
    assert lines[0] == "plan shortest_path reception -> printer_room: [" + ", ".join(REF_PATH) + "]"
    assert lines[1] == "map: arc x_wc-west_n1 set inaccessible"
    second = nx.dijkstra_path(_graph(m), "x_wc", "printer_room")
    # no navigation failed in between: a plan, not a replan (issue 14: replans count replanning after a failure)
    assert lines[2] == "plan shortest_path x_wc -> printer_room: [" + ", ".join(second) + "]"
    assert (eng.context.counters["planner_calls"], eng.context.counters["replans"]) == (2, 0)
    assert eng.context.counters["planned_paths"] == [REF_PATH, second]


def test_planner_fails_when_no_path_and_says_so(world):
    eng, m, nav, lines = world
    for nb in list(m.graph.adj["printer_room"]):
        m.graph.edges["printer_room", nb]["accessible"] = False
    assert eng.query_once("shortest_path(reception, printer_room, _)") is None
    assert lines[-1].startswith("plan shortest_path reception -> printer_room: no path")
    assert eng.query_once("all_paths(reception, printer_room, [max_paths(3)], Ps)") == {"Ps": []}


# -- errors -------------------------------------------------------------------------------------

ERRORS = [
    ("node_get_type(west_n9, _)", r"error\(existence_error\(node,west_n9\),context\(node_get_type/2,",
     r"^node_get_type/2: unknown node 'west_n9' \(known: central, .*\)$"),
    ("arc_get_type(x_wc, printer_room, _)", r"error\(existence_error\(arc,x_wc-printer_room\),",
     r"^arc_get_type/3: no arc between 'x_wc' and 'printer_room'$"),
    ("object_location(espresso, _)", r"error\(existence_error\(object,espresso\),",
     r"^object_location/2: unknown object 'espresso' \(known: .*printer_ux.*\)$"),
    ("arc_get_cost(x_wc, west_n1, fastness, _)", r"error\(domain_error\(cost_kind,fastness\),",
     r"^arc_get_cost/4: argument 3 \(Kind\): unknown cost kind 'fastness' \(known: geometric, navigation, crowding\)$"),
    ("node_get_type(3, _)", r"error\(type_error\(atom,3\),context\(node_get_type/2,",
     r"^node_get_type/2: argument 1 \(Node\): expected atom, got 3$"),
    ("node_get_type(\"x_wc\", _)", r"error\(type_error\(atom,\"x_wc\"\),", r"expected atom, got \"x_wc\""),
    ("start_navigation([reception|_])", r"error\(instantiation_error,context\(start_navigation/1,",
     r"^start_navigation/1: argument 1 \(Path\) is not sufficiently instantiated \(expected list\(atom\), got "
     r"\[reception\|_"),
    ("start_navigation([reception, 7])", r"error\(type_error\(atom,7\),",
     r"^start_navigation/1: argument 1 \(Path\): expected list\(atom\), got \[reception,7\] \(7 is not an atom\)$"),
    ("arc_get_type(x_wc, _, _)", r"error\(instantiation_error,context\(arc_get_type/3,",
     r"^arc_get_type/3: argument 2 \(To\) is not sufficiently instantiated"),
    ("least_cost_path(reception, x_wc, [geometric-high], _)", r"error\(type_error\(number,high\),",
     r"argument 3 \(Pairs\): expected list\(Kind-Weight\), got \[geometric-high\]"),
    ("start_navigation([x_wc, central])", r"error\(tacnav_error\(navigation,\"the path starts in x_wc",
     r"^start_navigation/1: the path starts in x_wc, but the robot is in reception$"),
    ("restart_navigation", r"error\(tacnav_error\(navigation,", r"^restart_navigation/0: nothing to restart"),
    ("perceive_arc(x_wc, printer_room, _)", r"error\(existence_error\(arc,x_wc-printer_room\),",
     r"^perceive_arc/3: no arc between 'x_wc' and 'printer_room'$"),
    ("wait(-1)", r"error\(domain_error\(not_less_than_zero,-1\),", r"cannot wait -1 s"),
    ("wait(soon)", r"error\(type_error\(number,soon\),", r"^wait/1: argument 1 \(Seconds\): expected number, got soon$"),
]


@pytest.mark.parametrize("goal,term,message", ERRORS, ids=[e[0] for e in ERRORS])
def test_errors_are_standard_terms_with_one_line_messages(world, capfd, goal, term, message):
    eng, *_ = world
    e = err(eng, goal)
    assert re.match(term, e.term), e.term
    assert re.search(message, e.message), e.message
    assert "\n" not in e.message
    out = capfd.readouterr()
    assert "Traceback" not in out.err and "Exception ignored" not in out.err


def test_unknown_planner_is_a_domain_error(world):
    eng, *_ = world
    e = err(eng, "plan(fastest, reception, printer_room, _)")
    assert e.term.startswith("error(domain_error(planner,fastest),context(plan/4,")
    assert e.message.startswith("plan/4: unknown planner 'fastest' (known: ")
    e = err(eng, "plan(all_paths, reception, printer_room, _)")
    assert e.term.startswith("error(domain_error(planner,all_paths),")
    assert "call all_paths/3/4 instead (plan/4 takes: easiest_path, least_crowded_path, shortest_path" in e.message
    e = err(eng, "all_paths(reception, printer_room, [max_speed(3)], _)")
    assert e.term.startswith("error(domain_error(planner_option,max_speed(3)),")


def test_errors_without_map_or_navigation(eng):
    eng.set_context()
    e = err(eng, "shortest_path(reception, x_wc, _)")
    assert e.term.startswith("error(tacnav_error(no_map,")
    assert e.message.startswith("shortest_path/3: no map loaded")
    e = err(eng, "query_position(_)")
    assert e.term.startswith("error(tacnav_error(no_navigation,")
    assert eng.query_once("query_time(_)") is None


def test_any_python_exception_becomes_a_tacnav_error(world, capfd):
    eng, m, nav, _ = world
    nav.raise_on = {"signal_robot_presence": RuntimeError("speaker broken"), "kill_navigation": KeyError("k")}
    e = err(eng, "signal_robot_presence")
    assert e.term.startswith('error(tacnav_error(internal,"RuntimeError: speaker broken"),'
                             "context(signal_robot_presence/0,")
    assert e.message == "signal_robot_presence/0: RuntimeError: speaker broken"
    e = err(eng, "kill_navigation")
    assert "tacnav_error(internal" in e.term
    out = capfd.readouterr()
    assert "Traceback" not in out.err and "Exception ignored" not in out.err


def test_prolog_catches_the_error_term_and_print_message_shows_one_line(world, capfd):
    eng, *_ = world
    got = eng.query_once("catch(node_get_type(west_n9, _), error(existence_error(node, N), _), true)")
    assert got == {"N": "west_n9"}
    capfd.readouterr()
    eng.query_once("catch(node_get_type(west_n9, _), E, (print_message(error, E)))")
    err_lines = capfd.readouterr().err.strip().splitlines()
    assert len(err_lines) == 1
    assert err_lines[0].startswith("ERROR: node_get_type/2: unknown node 'west_n9' (known: ")
    # the same terms thrown by hand render readably too
    capfd.readouterr()
    eng.query_once("print_message(error, error(existence_error(node, foo), _)),"
                   " print_message(error, tacnav_error(custom, 'it broke'))")
    assert capfd.readouterr().err.splitlines() == ["ERROR: unknown node foo", "ERROR: it broke"]


def test_quoting_of_odd_atoms_in_error_terms(world):
    eng, *_ = world
    e = err(eng, "node_get_type('it''s \"odd\"\\\\', _)")
    got = eng.query_once(f"catch(node_get_type('it''s \"odd\"\\\\', _), error(existence_error(node, N), _), true)")
    assert got == {"N": "it's \"odd\"\\"}
    assert "existence_error(node," in e.term


# -- documentation ------------------------------------------------------------------------------


def test_primitives_pl_documents_every_registered_primitive():
    blocks = doc_blocks([ROOT / "reasoner" / "prolog" / "primitives.pl"])
    text = (ROOT / "reasoner" / "prolog" / "primitives.pl").read_text()
    for p in primitives.PRIMITIVES:
        assert (p.name, p.arity) in blocks, p.key
        assert blocks[(p.name, p.arity)].startswith(f"{p.head} is {p.det}."), p.key
        assert p.doc in blocks[(p.name, p.arity)]
        args = ",".join("_" * p.arity)
        assert f"sandbox:safe_primitive(user:{p.name}({args}))." in text or (
            p.arity == 0 and f"sandbox:safe_primitive(user:{p.name})." in text), p.key


def test_help_shows_the_primitive_doc(eng, capfd):
    capfd.readouterr()
    eng.query_once("help(shortest_path)")
    out = capfd.readouterr().out
    assert out.startswith("shortest_path(+From, +To, -Path) is semidet.")
    assert "geometrically shortest" in out
    eng.query_once("help(all_paths/4)")
    out = capfd.readouterr().out
    assert "all_paths(+From, +To, +Options, -Paths) is det." in out and "all_paths(+From, +To, -Paths)" not in out
    assert eng.query_once("tacnav_help(no_such_thing)") is None


def test_help_documents_tacnav_and_leaves_the_rest_to_swi_prolog(eng, capfd):
    """help/1: a primitive, an idiom, a tactical get tacnav's doc; any other name SWI-Prolog's own help."""
    capfd.readouterr()
    for what, start in [("shortest_path", "shortest_path(+From, +To, -Path) is semidet."),
                        ("resolve_goal", "resolve_goal(+Goal, -Node) is det."),
                        ("handle_failure/0", "handle_failure is det."),
                        ("then", "then(:T1, :T2) is semidet.")]:
        eng.query_once(f"help({what})")
        assert capfd.readouterr().out.startswith(start), what
    eng.query_once("help(append/3), flush_output")        # library(lists)' PlDoc, through SWI-Prolog's help
    out = capfd.readouterr().out
    assert "lists.pl" in out and "append(?List1, ?List2, ?List1AndList2)" in out
    eng.query_once("help(no_such_topic_anywhere), flush_output")   # SWI-Prolog's own answer
    cap = capfd.readouterr()
    assert "No help for no_such_topic_anywhere" in cap.out + cap.err
    assert eng.query_once("help, flush_output") == {}     # help/0 is SWI-Prolog's, untouched
    assert "library/help.pl" in capfd.readouterr().out


def test_tacnav_primitives_command_lists_every_primitive():
    out = subprocess.run([sys.executable, "-m", "reasoner.cli", "primitives"], capture_output=True, text=True,
                         cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr
    for p in primitives.PRIMITIVES:
        assert re.search(rf"^  {re.escape(p.head)}\s+{p.det}\s+{re.escape(p.doc)}$", out.stdout, re.M), p.key


def test_tacnav_primitives_lists_the_idioms_from_their_pldoc():
    from reasoner.bridge.docs import idioms

    out = subprocess.run([sys.executable, "-m", "reasoner.cli", "primitives"], capture_output=True, text=True,
                         cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr
    text = out.stdout.split("\nidiom ", 1)[1]
    for head, det in [("resolve_goal(+Goal, -Node)", "det"), ("plan_or_fail(+Planner, +From, +To, -Path)", "semidet"),
                      ("handle_failure", "det")]:
        assert re.search(rf"^  {re.escape(head)}\s+{det}\s+\S", text, re.M), head
    src = (ROOT / "reasoner" / "prolog" / "idioms.pl").read_text()
    exported = re.findall(r"([a-z]\w*/\d+)", src[src.index(":- module("):src.index("])")])
    assert [i.key for i in idioms()] == exported  # every exported idiom, from its PlDoc block
    names = subprocess.run([sys.executable, "-m", "reasoner.cli", "primitives", "--category", "idiom", "--names"],
                           capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert names.stdout.split() == exported
    assert "handle_failure" in (ROOT / "docs" / "strategies.md").read_text().split("<!-- idioms:")[1]


def test_a_reader_that_goes_away_ends_the_listing_without_a_traceback():
    # `tacnav primitives | head -c 10`: here the reader is gone before the first write
    r, w = os.pipe()
    os.close(r)
    proc = subprocess.run([sys.executable, "-m", "reasoner.cli", "primitives"], cwd=ROOT, stdout=w,
                          stderr=subprocess.PIPE, text=True, timeout=60)
    os.close(w)
    assert proc.returncode == 141
    assert "Traceback" not in proc.stderr and "BrokenPipeError" not in proc.stderr, proc.stderr


# a plausible value per parameter type, for calling a primitive with one input made wrong
_SAMPLE = {"node": "x_wc", "nodes": "[]", "atom": "printer_ux", "cost_kind": "geometric",
           "path": "[x_wc, west_n1]", "number": "1", "pairs": "[geometric-1]", "kind_or_pairs": "geometric",
           "options": "[]", "term": "foo", "moves": "[]", "value": "1"}


def _call(prim, wrong=None, value=None):
    args = []
    for p in prim.params:
        if p.mode != "+":
            args.append("_")
        elif p.name == wrong:
            args.append(value)
        elif p.name == "Planner":
            args.append("shortest_path")
        elif p.name == "To" and prim.params[0].name == "From":
            args.append("west_n1")  # From-To: an arc of the map
        else:
            args.append(_SAMPLE[p.type])
    return f"{prim.name}({', '.join(args)})" if args else prim.name


@pytest.fixture(scope="module")
def real_world(engine):
    """The engine on the IRST map and a real simulation, the robot in reception."""
    from navlevel.sim import Simulation

    m = load_map(ROOT / "scenarios" / "maps" / "irst.yaml")
    sim = Simulation(m, "reception", seed=1)
    engine.set_context(map=m, nav=sim)
    yield engine
    engine.set_context()
    sim.close()


@pytest.mark.parametrize("prim", [p for p in primitives.PRIMITIVES if p.inputs], ids=lambda p: p.key)
def test_every_existence_error_a_header_names_is_the_one_the_primitive_raises(real_world, prim):
    from reasoner.bridge.docs import errors_of

    eng = real_world
    documented = " ".join(errors_of(prim))
    first_node = next((p for p in prim.params if p.mode == "+" and p.type == "node"), None)
    if first_node is not None and prim.errors is None:
        assert "existence_error(node, N)" in documented
        e = err(eng, _call(prim, first_node.name, "no_such_node"))
        assert e.term.startswith("error(existence_error(node,no_such_node)"), e.term
    if any(p.name == "Object" for p in prim.params):
        e = err(eng, _call(prim, "Object", "no_such_object"))
        assert e.term.startswith("error(existence_error(object,no_such_object)"), e.term
    if "existence_error(arc, From-To)" in documented:
        e = err(eng, _call(prim, "To", "north"))  # x_wc and north: two nodes no arc joins
        assert e.term.startswith("error(existence_error(arc,"), e.term
    if "existence_error(arc, A-B)" in documented:
        path = next(p for p in prim.params if p.type == "path")
        # a command's path starts where the (scripted) robot is, in reception; office_w1 holds desk_w1
        bad = "[reception, office_w1]" if prim.category == "command" else "[x_wc, north]"
        e = err(eng, _call(prim, path.name, bad).replace("printer_ux", "desk_w1"))
        assert e.term.startswith("error(existence_error(arc,"), e.term


def test_text_round_trips_unicode_and_odd_atoms(world):
    eng, *_ = world
    got = eng.query_once("common_subpath([['é', 'A b', c, '[]x'], ['é', 'A b', c, d]], S)")
    assert got == {"S": ["é", "A b", "c"]}
    assert eng.query_once("X = 'ünïcödé'") == {"X": "ünïcödé"}


def test_paths_are_read_whatever_their_atoms(world):
    eng, *_ = world
    assert eng.query_once("path_to_end([a, b, c, d], c, R)") == {"R": ["c", "d"]}
    assert eng.query_once("path_to_end(['A b', 'it''s', c, 'é'], c, R)") == {"R": ["c", "é"]}
    assert eng.query_once("path_to_end([a], a, R)") == {"R": ["a"]}


def test_failure_descriptions_stored_from_python_come_back_as_terms(world):
    eng, m, *_ = world
    from planning.map import arc_add_failure_description

    arc_add_failure_description(m, "x_wc", "west_n1", "crowding(6)", time=3.0)
    arc_add_failure_description(m, "x_wc", "west_n1", "not a term (", time=4.0)
    got = eng.query_once("arc_get_failure_descriptions(x_wc, west_n1, [3.0-crowding(N), 4.0-Odd])")
    assert got == {"N": 6, "Odd": "not a term ("}


def test_move_errors_name_the_move(world):
    eng, *_ = world
    e = err(eng, "moves_to_path(x_wc, west_s, [follow_to(9, corridor, left)], _)")
    assert e.term.startswith('error(tacnav_error(move,"move 1 follow_to(9,corridor,left): no 9th corridor')
    assert e.message.startswith("moves_to_path/4: move 1 follow_to(9,corridor,left): no 9th corridor on the left")
    e = err(eng, "moves_to_path(x_wc, west_s, [jump], _)")
    assert e.term.startswith("error(type_error(move,jump),")


def test_primitives_are_declared_safe_for_the_sandbox(world):
    eng, *_ = world
    assert eng.query_once("use_module(library(sandbox)), safe_goal(shortest_path(a, b, _)),"
                          " safe_goal((query_position(P), start_navigation([P]), wait_navigation(_)))") == {"P": None}
    with pytest.raises(PrologError, match="shell"):
        eng.query_once("safe_goal((shortest_path(a, b, _), shell(ls)))")


def test_help_reaches_the_tacticals_docs(eng, capfd):
    if not (ROOT / "reasoner" / "prolog" / "tactics.pl").exists():
        pytest.fail("reasoner/prolog/tactics.pl is not there yet")
    capfd.readouterr()
    eng.query_once("help(on_failure/3)")
    assert capfd.readouterr().out.startswith("on_failure(:T, ?Reason, :Handler) is")


def test_a_primitive_may_query_prolog_itself(eng):
    eng.register(_test_predicate(
        "bridge_test_nested", "+L:path, -N:number",
        lambda ctx, items: eng.query_once(f"length([{','.join(items)}], N)")["N"]))
    assert eng.query_all("member(X, [1, 2]), bridge_test_nested([a, b, c], N)") == [
        {"X": 1, "N": 3}, {"X": 2, "N": 3}]


# -- the one registry ------------------------------------------------------------------------------


def test_each_primitive_is_a_python_function_of_its_own_name():
    assert [p.key for p in primitives.PRIMITIVES if p.fn.__name__ != p.name] == []


def test_the_generated_docs_are_up_to_date():
    from reasoner.bridge.docs import rewrite

    assert rewrite(check=True) == [], "regenerate with: python -m reasoner.bridge.docs"


def test_plan_runs_the_planners_whose_registry_entry_reads_from_to_path(world):
    from reasoner.primitives.planners import single_path_planners

    eng, *_ = world
    assert single_path_planners() == ["easiest_path", "least_crowded_path", "shortest_path"]
    with pytest.raises(PrologError, match=r"planner 'least_cost_path' does not take just \(From, To\) to return one "
                                          r"path; call least_cost_path/4 instead \(plan/4 takes: easiest_path, "
                                          r"least_crowded_path, shortest_path\)"):
        eng.query_once("plan(least_cost_path, reception, x_wc, _)")


def test_a_parameter_type_the_bridge_does_not_know_is_refused_when_registered(eng):
    bad = _test_predicate("bridge_test_bad_type", "+X:nodez", lambda ctx, x: None)
    with pytest.raises(ValueError, match=r"bridge_test_bad_type/1: parameter X has the unknown type 'nodez'"):
        eng.register(bad)
    out = _test_predicate("bridge_test_bad_mode", "+X:timed_terms", lambda ctx, x: None)
    with pytest.raises(ValueError, match=r"the type timed_terms cannot be an input"):
        eng.register(out)
    assert eng.query_once("catch(bridge_test_bad_type(a), error(existence_error(procedure, _), _), true)") == {}


def test_the_engines_own_predicates_are_registered_the_same_way(eng):
    eng.register(_test_predicate("bridge_test_raises", "+X:node, -Y:atom", lambda ctx, x: 1 / 0))
    got = eng.query_once("catch(bridge_test_raises(a, _), error(F, context(C, M)), true)")
    assert got == {"F": 'tacnav_error(internal,"ZeroDivisionError: division by zero")', "C": "bridge_test_raises/2",
                   "M": "ZeroDivisionError: division by zero"}
    assert "bridge_test_raises" not in {p.name for p in primitives.PRIMITIVES}


def test_every_engine_predicate_is_declared_once_and_documented_in_prolog():
    reg = primitives.registry
    with pytest.raises(ValueError, match="not an engine predicate declared in ENGINE_PREDICATES"):
        reg.foreign("$tacnav_undeclared", lambda ctx: None)
    text = (ROOT / "reasoner" / "prolog" / "primitives.pl").read_text()
    for prim in reg.engine_predicates():
        head = prim.head.replace(prim.name, repr(prim.name), 1) if prim.name.startswith("$") else prim.head
        assert f"%!  {head} is {prim.det}." in text, prim.key
    # and no module registers a foreign predicate of its own making
    for path in (ROOT / "reasoner").rglob("*.py"):
        for call in re.findall(r'\bforeign\("([^"]+)"', path.read_text()):
            assert call in reg.ENGINE_PREDICATES, (path, call)


def test_the_scripted_navigation_level_keeps_the_interfaces_contract(world):
    from planning.interface import NavigationInterface

    _, m, nav, _ = world
    assert isinstance(nav, NavigationInterface)
    # every navigation primitive reaches a method of the interface
    methods = {n for n in dir(NavigationInterface) if not n.startswith("_")}
    navigation = {p.name for p in primitives.PRIMITIVES if p.category in ("command", "query")}
    assert navigation - {"query_time"} <= methods


# -- quoting Python text into Prolog source: one pair of helpers ---------------------------


@pytest.mark.parametrize("text", ["west_n1", "Hello world", "it's", "back\\slash", 'say "hi"', "two\nlines",
                                  "tab\there", "[]", "", "città"],
                         ids=["plain", "space", "quote", "backslash", "dquote", "newline", "tab", "nil", "empty",
                              "unicode"])
def test_quoted_text_reads_back_as_itself(engine, text):
    from reasoner.bridge.terms import quote_atom, quote_string

    res = engine.query_once(f"A = {quote_atom(text)}, atom(A), atom_string(A, S1), "
                            f"B = {quote_string(text)}, string(B), string_concat(B, '', S2)")
    assert (res["S1"], res["S2"]) == (text, text)


def test_no_other_module_quotes_prolog_text_by_hand():
    """reasoner.bridge.terms.quote_atom / quote_string are the only quoting of text into Prolog source."""
    root = Path(__file__).resolve().parent.parent / "reasoner"
    hand = ("""replace("'", "\\\\'")""", """replace('"', '\\\\"')""")   # escaping a quote for Prolog
    found = [f"{p.relative_to(root)}:{i}" for p in sorted(root.rglob("*.py")) if p.name != "terms.py"
             and p.name != "display.py"   # DOT strings, not Prolog
             for i, line in enumerate(p.read_text().splitlines(), 1) if any(h in line for h in hand)]
    assert found == []

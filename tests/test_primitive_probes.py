"""Conformance probes: every registered primitive, called as a careless or hostile strategy would.

Each primitive of ``reasoner.primitives.PRIMITIVES`` is called with a real map and a
real, seeded pybullet ``Simulation`` (DIRECT mode) as its navigation level:

* with valid inputs (the baseline: it succeeds or fails, no error);
* with every argument unbound;
* with each input unbound alone, the others valid;
* with each input of the wrong type (an integer, an atom, a string, a compound
  where something else is expected; a list with a bad element, a partial list).

Every call must either succeed, fail, or raise an ISO error term a Prolog
programmer can catch: ``instantiation_error``, ``type_error(Type, Culprit)``,
``domain_error(Domain, Culprit)`` or ``existence_error(Kind, Culprit)`` with a
ground ``Type`` and a non-variable ``Culprit``; never ``tacnav_error(internal, _)``,
never a traceback. Primitives without inputs (commands in the wrong state, such
as ``suspend_navigation`` while idle) may also raise ``tacnav_error(navigation, _)``.
No primitive is left out.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from navlevel.sim import Simulation
from planning import load_map
from reasoner import primitives
from reasoner.bridge.engine import Engine

ROOT = Path(__file__).resolve().parent.parent
IRST = ROOT / "scenarios" / "maps" / "irst.yaml"

CLASSIFY = r"""
tacnav_test_probe(G, P, K, C, Same, Text) :-
    (   catch(G, E, true) -> ( var(E) -> K = succeeded ; true ) ; K = failed ),
    (   nonvar(K) -> C = none, Same = false, Text = ''
    ;   format(atom(Text), '~q', [E]),
        (   E = error(F, _), nonvar(F), F == instantiation_error
        ->  K = instantiation_error, C = none, Same = false
        ;   E = error(F, _), nonvar(F), F =.. [K, T, C0],
            memberchk(K, [type_error, domain_error, existence_error]), ground(T), nonvar(C0)
        ->  format(atom(C), '~q', [C0]), ( C0 == P -> Same = true ; Same = false )
        ;   K = other, C = none, Same = false
        )
    ).
"""

ISO = {"instantiation_error", "type_error", "domain_error", "existence_error"}


@pytest.fixture(scope="module")
def eng(tmp_path_factory):
    engine = Engine.instance()
    helper = tmp_path_factory.mktemp("probes") / "classify.pl"
    helper.write_text(CLASSIFY)
    engine.consult(helper)
    return engine


@pytest.fixture
def world(eng):
    m = load_map(IRST)
    with Simulation(m, "reception", seed=11) as sim:
        eng.set_context(map=m, nav=sim)
        yield eng
    eng.set_context()


# -- valid inputs, by parameter name first, then by type --------------------------------------

VALID_BY_NAME = {"Planner": "shortest_path", "Object": "printer_ux", "Facing": "north", "To": "west_s",
                 "End": "west_s",  # start_navigation/2: the last node of the valid path
                 "Area": "west_s", "Entry": "reception", "Exit": "x_wc"}
VALID_BY_TYPE = {
    "node": "reception",
    "atom": "reception",
    "cost_kind": "geometric",
    "path": "[reception, west_s]",
    "nodes": "[]",
    "paths": "[[reception, west_s], [reception, x_wc]]",
    "number": "1",
    "pairs": "[geometric-1, crowding-2]",
    "kind_or_pairs": "geometric",
    "options": "[max_paths(2)]",
    "term": "fixed_obstacle(box)",
    "moves": "[]",
    "value": "[]",
}

# wrong inputs by parameter type: (probe text, the error expected, the culprit expected: None = the probe itself)
ATOMIC = [("7", "type_error", None), ("2.5", "type_error", None), ('"reception"', "type_error", None),
          ("f(x)", "type_error", None), ("[reception]", "type_error", None), ("[]", "type_error", None)]
LISTS = [("7", "type_error", None), ("reception", "type_error", None), ('"txt"', "type_error", None),
         ("f(x)", "type_error", None), ("[reception|foo]", "type_error", None),
         ("[reception|_]", "instantiation_error", None), ("[_]", "instantiation_error", None),
         ("[7]", "type_error", "7")]
WRONG = {
    "node": ATOMIC,
    "atom": ATOMIC,
    "cost_kind": ATOMIC,
    "path": LISTS,
    "nodes": LISTS,
    "paths": LISTS + [("[[reception, 7]]", "type_error", "7"), ("[[reception|_]]", "instantiation_error", None)],
    "pairs": LISTS + [("[geometric-high]", "type_error", "high"), ("[7-1]", "type_error", "7"),
                      ("[geometric-_]", "instantiation_error", None)],
    "options": LISTS + [("[max_paths(_)]", "instantiation_error", None)],
    "moves": LISTS + [("[follow_to(_, corridor, left)]", "instantiation_error", None)],
    "kind_or_pairs": [("7", "type_error", None), ('"txt"', "type_error", None), ("f(x)", "type_error", None),
                      ("[geometric|foo]", "type_error", None), ("[7]", "type_error", "7"),
                      ("[geometric-1|_]", "instantiation_error", None)],
    "number": [("soon", "type_error", None), ('"1"', "type_error", None), ("f(1)", "type_error", None),
               ("[1]", "type_error", None)],
    "term": [("7", "type_error", None), ("2.5", "type_error", None), ('"txt"', "type_error", None),
             ("[a]", "type_error", None), ("crowding(_)", "instantiation_error", None)],
}


def _valid(prim, i):
    p = prim.params[i]
    if p.mode == "-":
        return "_"
    if p.type == "node" and p.name in VALID_BY_NAME:
        return VALID_BY_NAME[p.name]
    return VALID_BY_NAME.get(p.name) if p.type == "atom" and p.name in VALID_BY_NAME else VALID_BY_TYPE[p.type]


def _goal(prim, args):
    return f"{prim.name}({', '.join(args)})" if args else prim.name


def _call(eng, goal, probe="none"):
    got = eng.query_once(f"tacnav_test_probe(({goal}), ({probe}), K, C, Same, Text)")
    assert got is not None, goal
    return got


def _probes(prim):
    """(label, goal, probe, expected kind or None, expected culprit) for every probe of ``prim``."""
    out = []
    valid = [_valid(prim, i) for i in range(prim.arity)]
    out.append(("all arguments unbound" if prim.arity else "no arguments", _goal(prim, ["_"] * prim.arity), "none",
                "instantiation_error" if prim.inputs else None, None))
    for i in prim.inputs:
        args = list(valid)
        args[i] = "_"
        out.append((f"{prim.params[i].name} unbound", _goal(prim, args), "none", "instantiation_error", None))
        for text, kind, culprit in WRONG[prim.params[i].type]:
            args = list(valid)
            args[i] = text
            out.append((f"{prim.params[i].name} = {text}", _goal(prim, args), text, kind, culprit))
    return out


def _check(prim, label, goal, got, want, culprit):
    kind = got["K"]
    where = f"{prim.key} with {label}: {goal} gave {kind} {got['Text']}"
    assert "tacnav_error(internal" not in got["Text"], where
    if want is None:
        allowed = {"succeeded", "failed"} | ISO
        if kind == "other" and not prim.inputs and prim.category in ("command", "query"):
            assert got["Text"].startswith("error(tacnav_error(navigation,"), where
        else:
            assert kind in allowed, where
        return
    assert kind == want, where
    if want != "instantiation_error":
        if culprit is None:
            assert got["Same"] == "true", where + " (the culprit must be the argument itself)"
        else:
            assert got["C"] == culprit, where


@pytest.mark.parametrize("key", [p.key for p in primitives.PRIMITIVES])
def test_every_primitive_answers_bad_arguments_with_iso_errors(world, capfd, key):
    eng = world
    prim = primitives.BY_KEY[key]
    if prim.inputs:  # the baseline: with valid inputs the call succeeds or fails
        goal = _goal(prim, [_valid(prim, i) for i in range(prim.arity)])
        got = _call(eng, goal)
        assert got["K"] in ("succeeded", "failed"), (goal, got)
    probes = _probes(prim)
    for label, goal, probe, want, culprit in probes:
        _check(prim, label, goal, _call(eng, goal, probe), want, culprit)
    out = capfd.readouterr()
    assert "Traceback" not in out.err and "Exception ignored" not in out.err


def test_the_probes_cover_every_input_type():
    types = {prim.params[i].type for prim in primitives.PRIMITIVES for i in prim.inputs}
    assert types <= set(WRONG), types - set(WRONG)


# -- the cases found by the attack run, by name ----------------------------------------------------

NAMED = [
    ("common_subpath(foo, _)", "type_error(list(list(atom)),foo)",
     "argument 1 (Paths): expected list(list(atom)), got foo"),
    ("common_subpath(_, _)", "instantiation_error", "argument 1 (Paths) is not sufficiently instantiated"),
    ("common_subpath([], _)", "domain_error(non_empty_list,[])", "argument 1 (Paths): at least one path is needed"),
    ("plan('__import__', reception, x_wc, _)", "domain_error(planner,'__import__')", "unknown planner '__import__'"),
    ("plan('Foo', reception, x_wc, _)", "domain_error(planner,'Foo')", "unknown planner 'Foo'"),
    ("arc_get_cost(x_wc, west_n1, 'Geo', _)", "domain_error(cost_kind,'Geo')", "unknown cost kind 'Geo'"),
    ("rectify_path([reception, lab], _)", "existence_error(arc,reception-lab)",
     "no arc between 'reception' and 'lab'"),
    ("rectify_path([], _)", "domain_error(non_empty_list,[])", "argument 1 (Path): a path has at least one node"),
    ("least_cost_path(reception, x_wc, [geometric-(-1)], _)", "domain_error(not_less_than_zero,-1)",
     "argument 3 (Pairs): the weight of geometric must be >= 0, not -1"),
    ("X is inf, least_cost_path(reception, x_wc, [geometric-X], _)", "domain_error(finite_number,inf)",
     "the weight of geometric must be a finite number"),
    ("least_cost_path(reception, x_wc, [], _)", "domain_error(non_empty_list,[])",
     "a cost combination needs at least one Kind-Weight pair"),
    ("path_cost([], geometric, _)", "domain_error(non_empty_list,[])", "a path has at least one node"),
    ("path_to_end([a, b], c, _)", "domain_error(oneof([a,b]),c)", "node 'c' is not on the path a, b"),
    ("ord_constrained_paths(reception, printer_room, [west_n1, west_n1], _)",
     "domain_error(via,[west_n1,west_n1])", "waypoint 'west_n1' is listed twice"),
    ("arc_add_failure_description(x_wc, west_n1, crowding(-5))", "domain_error(description,crowding(-5))",
     "a crowding observation is a finite number >= 0"),
    ("arc_add_failure_description(x_wc, west_n1, 'Foo'(1))", "domain_error(description,'Foo'(1))",
     "has no functor"),
    ("arc_add_failure_description(x_wc, west_n1, _)", "instantiation_error",
     "argument 3 (Description) is not sufficiently instantiated"),
    ("all_paths(reception, x_wc, [max_paths(_)], _)", "instantiation_error",
     "argument 3 (Options) is not sufficiently instantiated"),
    ("all_paths(reception, x_wc, [fast], _)", "type_error(option,fast)",
     "argument 3 (Options): expected list(option), got [fast] (fast is not an option)"),
    ("moves_to_path(x_wc, west_s, [follow_to(0, corridor, left)], _)", "domain_error(move,follow_to(0,corridor,left))",
     "the ordinal must be a positive integer"),
    ("moves_to_path(x_wc, up, [], _)", "domain_error(facing,up)", "facing 'up' is neither a neighbour"),
    ("X is inf, wait(X)", "domain_error(finite_number,inf)", "cannot wait inf s"),
    ("X is nan, wait(X)", "domain_error(finite_number,nan)", "cannot wait nan s"),
    ("node_get_type([], _)", "type_error(atom,[])", "argument 1 (Node): expected atom, got []"),
    ("start_navigation([])", "domain_error(non_empty_list,[])", "a path has at least one node"),
]


@pytest.mark.parametrize("goal,formal,message", NAMED, ids=[n[0] for n in NAMED])
def test_named_probes_give_the_expected_iso_error(world, goal, formal, message):
    eng = world
    got = eng.query_once(f"catch(({goal}), error(F, context(_, M)), true), format(atom(T), '~q', [F])")
    assert got is not None, goal
    assert got["T"] == formal, (goal, got)
    assert message in got["M"] and "\n" not in got["M"], (goal, got["M"])
    # and a Prolog programmer can match the culprit
    if formal != "instantiation_error":
        name = formal.split("(", 1)[0]
        assert eng.query_once(f"catch(({goal}), error({formal}, _), true)") is not None, goal
        assert eng.query_once(f"catch(({goal}), error({name}(_, C), _), true), nonvar(C)") is not None, goal


def test_navigation_commands_in_every_state_with_the_simulation(world):
    eng = world
    # idle: nothing to suspend or restart; a plain navigation error, not a Python one
    for goal in ("suspend_navigation", "restart_navigation"):
        got = _call(eng, goal)
        assert got["K"] == "other" and got["Text"].startswith("error(tacnav_error(navigation,"), got
    got = eng.query_once("start_navigation([reception, west_s]), query_state(S0), suspend_navigation, query_state(S1),"
                         " restart_navigation, wait_navigation(S2), query_position(P), kill_navigation, query_state(S3)")
    assert got == {"S0": "navigating", "S1": "suspended", "S2": "success", "P": "west_s", "S3": "idle"}


def test_an_error_about_a_huge_argument_keeps_its_message_short(world):
    eng = world
    got = eng.query_once("numlist(1, 100000, L), catch(start_navigation([reception|L]), error(F, context(_, M)), true),"
                         " format(atom(T), '~q', [F])")
    assert got["T"] == "type_error(atom,1)"
    assert got["M"].startswith("argument 1 (Path): expected list(atom), got [reception,1,2,3,")
    assert len(got["M"]) < 300 and got["M"].endswith("... (1 is not an atom)")


CYCLIC = {"path": "Cyc = [reception|Cyc]", "nodes": "Cyc = [reception|Cyc]", "paths": "Cyc = [[reception]|Cyc]",
          "pairs": "Cyc = [geometric-1|Cyc]", "options": "Cyc = [max_paths(1)|Cyc]", "moves": "Cyc = [turn_to(left)|Cyc]",
          "kind_or_pairs": "Cyc = [geometric-1|Cyc]", "term": "Cyc = f(Cyc)"}
RUN_CYCLIC = f"""
import json, sys
from navlevel.sim import Simulation
from planning import load_map
from reasoner.bridge.engine import Engine
eng = Engine.instance()
with Simulation(load_map({str(IRST)!r}), "reception", seed=11) as sim:
    eng.set_context(map=sim.map, nav=sim)
    out = []
    for goal in json.load(sys.stdin):
        got = eng.query_once(f"catch(({{goal}}), E, true), (var(E) -> T = none ; format(atom(T), '~q', [E]))")
        out.append(got["T"] if got else "failed")
print(json.dumps(out))
"""


def test_a_cyclic_argument_is_an_error_not_an_endless_loop():
    goals = []
    for prim in primitives.PRIMITIVES:
        for i in prim.inputs:
            if prim.params[i].type in CYCLIC:
                args = [_valid(prim, j) for j in range(prim.arity)]
                args[i] = "Cyc"
                goals.append(f"{CYCLIC[prim.params[i].type]}, {_goal(prim, args)}")
    assert len(goals) >= 15
    # a child process, so that an endless loop (the old list walk) cannot hang the test run
    done = subprocess.run([sys.executable, "-c", RUN_CYCLIC], input=json.dumps(goals), capture_output=True,
                          text=True, cwd=ROOT, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    for goal, term in zip(goals, json.loads(done.stdout.splitlines()[-1])):
        want = "error(domain_error(acyclic_term," if goal.startswith("Cyc = f(") else "error(type_error("
        assert term.startswith(want), (goal, term)

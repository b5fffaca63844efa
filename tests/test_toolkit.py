"""The strategy writer's toolkit (issue 14) and objects with positions (issue 11, part 2).

Objects with positions in a map; node_get_geometry/2 and object_get_position/2; goal lists,
``args`` and the ``--entry``/``--goal``/``--start`` options; tour.pl and rounds.pl; within/2;
say/1,2; whole failure reasons (text and structure) in result.json, results.sqlite and
summary.md; replans counted after a failure only. The runs are real pybullet DIRECT simulations
of the ward map (scenarios/maps/ward.yaml).
"""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from planning import load_map, map_from_dict
from planning.errors import MapFormatError
from reasoner.batch.family import FamilyError, load_family
from reasoner.batch.store import ResultStore, row_from_result
from reasoner.batch.summary import summary_markdown
from reasoner.run.runner import OBJECT_REACH, run_scenario
from reasoner.run.scenario import ScenarioError, load_scenario, scenario_from_dict
from reasoner.run.strategy import StrategyError

ROOT = Path(__file__).resolve().parent.parent
SC = ROOT / "scenarios"
WARD = SC / "maps" / "ward.yaml"


def room(objects):
    return {"nodes": {"a": {"type": "room", "x": 0, "y": 0, "size": [4, 4], "objects": objects}}}


def ward_scenario(tmp_path, name="t", **keys):
    """A scenario file on the ward map, written into tmp_path."""
    data = {"name": name, "map": str(WARD), "start": "lobby", "seed": 1, "time_limit": 600, **keys}
    path = tmp_path / f"{name}.yaml"
    path.write_text(json.dumps(data))  # JSON is YAML
    return path


def run(path, tmp_path, **kw):
    out = tmp_path / "out"
    result = run_scenario(path, out_dir=out, pictures=False, **kw)
    on_disk = json.loads((out / "result.json").read_text())
    return on_disk, (out / "steps.txt").read_text(), (out / "trace.txt").read_text()


# -- objects with positions ----------------------------------------------------------------------


def test_objects_with_positions_in_three_spellings():
    m = map_from_dict(room({"printer": [1.5, -1], "plant": None}), "m.yaml")
    assert m.object_positions == {"printer": (1.5, -1.0)} and m.objects == {"printer": "a", "plant": "a"}
    m = map_from_dict(room(["desk", {"bed": [-1, 1.5]}]), "m.yaml")
    assert m.object_positions == {"bed": (-1.0, 1.5)} and m.graph.nodes["a"]["objects"] == ("desk", "bed")
    m = map_from_dict(room(["desk", "bin"]), "m.yaml")  # bare names as before
    assert m.object_positions == {} and m.objects == {"desk": "a", "bin": "a"}


@pytest.mark.parametrize("objects, message", [
    ({"printer": [3, 0]}, "m.yaml: node a: objects: printer: position [3, 0] is outside the area of a "
                          "(x -2 to 2, y -2 to 2)"),
    ({"printer": [1]}, "m.yaml: node a: objects: printer: a position is [x, y], not [1]"),
    ({"printer": [1, "y"]}, "m.yaml: node a: objects: printer: y must be a number, not 'y'"),
    ([{"printer": [1, 1], "plant": [0, 0]}], "an object with a position is written {name: [x, y]}"),
    ({"Printer": [1, 1]}, "m.yaml: node a: objects: 'Printer' is not an identifier"),
])
def test_a_bad_object_position_is_one_line_naming_the_object(objects, message):
    with pytest.raises(MapFormatError) as exc:
        map_from_dict(room(objects), "m.yaml")
    assert message in str(exc.value) and "\n" not in str(exc.value)


def test_a_bad_position_in_a_map_file_names_the_file_and_line(tmp_path):
    bad = WARD.read_text().replace("{bed_102: [20.0, 4.8]}", "{bed_102: [25.0, 4.8]}")
    (tmp_path / "bad.yaml").write_text(bad)
    with pytest.raises(MapFormatError, match=r"bad\.yaml:\d+: node ward_102: objects: bed_102: position "
                                             r"\[25, 4.8\] is outside the area of ward_102"):
        load_map(tmp_path / "bad.yaml")


def test_geometry_and_position_primitives(engine):
    engine.set_context(map=load_map(WARD))
    try:
        got = engine.query_once("node_get_geometry(pharmacy, G), object_get_position(medicine_cabinet, P), "
                                "(object_get_position(desk, _) -> D = has ; D = none)")
        assert got == {"G": "area(8.0,13.5,4.0,5.0)", "P": "point(9.4,15.4)", "D": "none"}
        err = engine.query_once("catch(object_get_position(nothing, _), error(E, _), true)")["E"]
        assert "existence_error" in str(err) and "nothing" in str(err)
    finally:
        engine.set_context()


# -- goals, args and the options of tacnav run --------------------------------------------------


def test_goal_lists_and_args_make_the_entry_goal(tmp_path):
    sc = load_scenario(ward_scenario(tmp_path, goal=["bed_101", "office"], args=[2, "Ward B", [1.5, "x"]],
                                     entry="rounds"))
    assert sc.goal_node == ["ward_101", "office"] and sc.entry_key == "rounds/4"
    assert sc.entry_goal() == "rounds([bed_101, office], 2, 'Ward B', [1.5, x])"


@pytest.mark.parametrize("keys, message", [
    ({"goal": []}, "goal: a goal list needs at least one stop"),
    ({"goal": ["bed_101", "nowhere"]}, "goal[1]: 'nowhere' is neither a node nor an object of map ward"),
    ({"goal": "lobby", "args": "x"}, "args: must be a list of arguments, not 'x'"),
    ({"goal": "lobby", "args": [{"a": 1}]}, "args[0]: must be a number, a text or a list of them"),
])
def test_bad_goal_lists_and_args_are_one_line_errors(tmp_path, keys, message):
    with pytest.raises(ScenarioError) as exc:
        load_scenario(ward_scenario(tmp_path, **keys))
    assert message in str(exc.value) and "t.yaml:" in str(exc.value)


def test_the_declared_arity_is_checked_before_the_robot_moves(tmp_path):
    path = ward_scenario(tmp_path, goal=["bed_101"], strategy="tour.pl", args=["lobby"])
    with pytest.raises(StrategyError, match=r"entry point navigate_to/2 is not declared \(called as "
                                            r"navigate_to\(Goal, Arg1\): the goal and the 1 argument of args\) "
                                            r"\(declared: navigate_to/1\)"):
        run_scenario(path, out_dir=tmp_path / "out", pictures=False)
    assert not (tmp_path / "out" / "result.json").exists()


def tacnav(*argv, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "reasoner.cli", *argv], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def test_run_options_override_entry_goal_and_start(tmp_path):
    res = tacnav("run", str(SC / "tour.yaml"), "--goal", "desk", "--goal", "bed_101", "--start", "corridor_s",
                 "--out", str(tmp_path / "o"), "--quiet")
    assert res.returncode == 0, res.stderr
    r = json.loads((tmp_path / "o" / "result.json").read_text())
    assert r["goal"] == ["desk", "bed_101"] and r["history"][0] == "corridor_s"
    assert [s["reached"] for s in r["stops"]] == [True, True]
    res = tacnav("run", str(SC / "tour.yaml"), "--goal", "bed_101,pharmacy", "--entry", "rounds",
                 "--out", str(tmp_path / "p"))
    assert res.returncode == 2 and res.stderr.count("\n") == 1
    assert "entry point rounds/1 is not declared (declared: navigate_to/1)" in res.stderr


@pytest.mark.parametrize("option, message", [
    (["--goal", "bed_101,nowhere"], "--goal: goal[1]: 'nowhere' is neither a node nor an object of map ward"),
    (["--start", "attic"], "--start: start: unknown node 'attic'"),
    (["--entry", "Tour"], "--entry: entry: 'Tour' is not a predicate name"),
])
def test_bad_run_options_exit_2_with_one_line(tmp_path, option, message):
    res = tacnav("run", str(SC / "tour.yaml"), *option, "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and message in res.stderr, res.stderr
    assert not (tmp_path / "o" / "result.json").exists()


# -- tours, rounds, objects reached ---------------------------------------------------------------


def test_tour_visits_in_order_replans_after_the_obstacle_and_ends_at_each_object(tmp_path):
    r, steps, trace = run(SC / "tour.yaml", tmp_path)
    assert r["outcome"] == "success", r["reason"]
    assert [s["goal"] for s in r["stops"]] == ["medicine_cabinet", "bed_102", "desk", "bed_101"]
    assert all(s["reached"] for s in r["stops"])
    # each leg ends at the object's position (the desk has none: the office's centre), inside the room
    assert all(s["distance"] <= OBJECT_REACH for s in r["stops"])
    assert [f["kind"] for f in r["failures"]] == ["obstacle"]
    # five legs planned, one of them again after the failure: one replan, five planner calls
    assert (r["planner_calls"], r["replans"], r["navigations"]) == (5, 1, 5)
    # the replan starts in corridor_n on the robot's side of the obstacle recorded there
    assert "plan shortest_path pharmacy -> ward_102" in steps and "replan shortest_path corridor_n (entered from pharmacy) -> ward_102" in steps
    assert steps.count("replan ") == 1
    # say/2 lines, with the simulated time, in the story and in the trace
    said = [line for line in steps.splitlines() if "say: reached" in line]
    assert len(said) == 4 and all(line.startswith("[") and "s] say: reached" in line for line in said)
    assert "say('reached medicine_cabinet')" in trace


def test_rounds_skip_a_blocked_stop_and_report_it(tmp_path):
    r, steps, _ = run(SC / "rounds.yaml", tmp_path)
    assert r["outcome"] == "failure" and r["reason"] == "skipped_stops([desk])"
    assert r["reason_term"] == {"functor": "skipped_stops", "args": [["desk"]]}
    assert {s["goal"]: s["reached"] for s in r["stops"]} == {
        "bed_101": True, "linen_shelf": True, "bed_102": True, "desk": False, "medicine_cabinet": True}
    assert r["final_node"] == "lobby"  # args: [lobby], the end of the rounds
    # one failed navigation, one replan (the plans of the order and of the way back are plans)
    # the obstacle by the office's door is recorded where it stands: the office is tried from the
    # corridor's other side too, then skipped
    assert (r["replans"], [f["kind"] for f in r["failures"]]) == (2, ["obstacle", "obstacle"])
    assert "say: skipping desk: no_path(corridor_s,office)" in steps
    # the order came from the Held-Karp planner, asked again before each leg
    assert steps.count("plan shortest_unord_constrained_path") == 5


def test_a_goal_object_must_be_reached_within_1_m(tmp_path):
    # plan_execute.pl ends its navigation at the room's centre, 1.56 m from the bed: not reached
    r, _, _ = run(ward_scenario(tmp_path, "centre", goal="bed_102", strategy="plan_execute.pl"), tmp_path)
    assert r["final_node"] == "ward_102" and r["goal_distance"] > OBJECT_REACH
    assert r["outcome"] == "failure" and r["reason_term"]["functor"] == "not_near_goal_object"
    # reach_stop/1 (start_navigation/2) ends the navigation at the bed
    (tmp_path / "reach.pl").write_text(':- strategy(navigate_to/1, "Go to the object.").\n'
                                       'navigate_to(Goal) :- reach_stop(Goal).\n')
    r, steps, _ = run(ward_scenario(tmp_path, "bed", goal="bed_102", strategy=str(tmp_path / "reach.pl")), tmp_path)
    assert r["outcome"] == "success" and r["goal_distance"] <= OBJECT_REACH and r["stops"] is None
    assert "to bed_102 (20.00, 4.80)" in steps


# -- within/2 and whole reasons -------------------------------------------------------------------

WITHIN = """\
:- strategy(navigate_to/1, "Give up after 12 s.").

navigate_to(Goal) :-
    resolve_goal(Goal, Node),
    query_position(Here)
    then shortest_path(Here, Node, Path)
    then within(12, (start_navigation(Path) then wait_navigation(S) then S == success))
    orelse (say("gave up at ~w", [Goal]) then tactic_fail(gave_up(Goal, 'a reason long enough to be cut at 120 characters before: it names the goal, the time and the whole story of the run')))
    .
"""


@pytest.mark.parametrize("sandbox", [False, True])
def test_within_kills_the_navigation_and_fails_with_its_reason(tmp_path, sandbox):
    (tmp_path / "within.pl").write_text(WITHIN)
    path = ward_scenario(tmp_path, goal="bed_102", strategy=str(tmp_path / "within.pl"))
    r, steps, trace = run(path, tmp_path, sandbox=sandbox)
    assert "navigation killed: the time of within/2 is up" in steps
    assert "within_timeout(12)" in trace
    assert 12.0 <= float(steps.split("say: gave up")[0].splitlines()[-1][1:8]) < 13.0
    # the whole reason, as text and as a term
    assert r["outcome"] == "failure" and len(r["reason"]) > 120 and r["reason"].endswith("story of the run')")
    assert r["reason_term"] == {"functor": "gave_up", "args": [
        "bed_102", "a reason long enough to be cut at 120 characters before: it names the goal, the time and the "
        "whole story of the run"]}
    assert r["final_node"] != "ward_102" and r["distance"] < 10.0  # killed on the way


def test_whole_reasons_in_the_store_and_summary_groups_them_by_functor(tmp_path):
    rows = []
    for i, t in enumerate((12.3, 45.6)):
        result = {"scenario": "s", "strategy": "a.pl", "seed": i, "outcome": "failure",
                  "reason": f"obstacle(south_e, server_room, {t}, '{'x' * 150}')",
                  "reason_term": {"functor": "obstacle", "args": ["south_e", "server_room", t, "x" * 150]},
                  "goal": ["a", "b"], "planner_calls": 3, "replans": 1, "trace_text": ""}
        rows.append(row_from_result(result, run_id=f"s-a-{i}"))
    with ResultStore(tmp_path) as store:
        for row in rows:
            store.put(row)
        got = store.get("s-a-1")
    assert got["reason"] == rows[1]["reason"] and len(got["reason"]) > 150
    assert got["reason_term"]["args"][2] == 45.6 and got["planner_calls"] == 3 and got["goal"] == "[a, b]"
    md = summary_markdown([store_row for store_row in ResultStore(tmp_path, readonly=True).rows()])
    assert "| a | `obstacle/4` | 2 | obstacle(south_e, server_room, 12.3, 'xxx" in md


def test_an_old_store_is_read_and_migrated(tmp_path):
    with ResultStore(tmp_path) as store:
        store.put(row_from_result({"scenario": "s", "strategy": "a.pl", "seed": 1, "outcome": "failure",
                                   "reason": "no_path(a,b)", "trace_text": ""}, run_id="s-a-1"))
    db = sqlite3.connect(tmp_path / "results.sqlite")  # as an earlier version wrote it: no new columns
    for col in ("reason_term", "planner_calls"):
        db.execute(f"ALTER TABLE runs DROP COLUMN {col}")
    db.commit()
    db.close()
    rows = ResultStore(tmp_path, readonly=True).rows()
    assert rows[0]["reason"] == "no_path(a,b)" and rows[0]["reason_term"] is None
    assert "| a | `no_path` | 1 | no_path(a,b) |" in summary_markdown(rows)
    res = tacnav("report", str(tmp_path))  # read-only: the old store is left as it is
    assert res.returncode == 0 and "no_path" in res.stdout, res.stderr
    assert "planner_calls" not in {r[1] for r in sqlite3.connect(tmp_path / "results.sqlite").execute(
        "PRAGMA table_info(runs)")}
    with ResultStore(tmp_path) as store:  # written to: the columns are added
        store.put(row_from_result({"scenario": "s", "strategy": "a.pl", "seed": 2, "outcome": "success",
                                   "planner_calls": 4, "trace_text": ""}, run_id="s-a-2"))
        assert store.get("s-a-2")["planner_calls"] == 4 and store.get("s-a-1")["planner_calls"] is None
    res = tacnav("report", str(tmp_path))
    assert res.returncode == 0, res.stderr


# -- families --------------------------------------------------------------------------------------


def test_a_family_draws_a_list_of_goals(tmp_path):
    fam = tmp_path / "fam.yaml"
    fam.write_text(json.dumps({
        "name": "ward_rounds", "map": str(WARD), "strategy": "rounds.pl", "args": ["lobby"], "start": "lobby",
        "goal": {"stops": {"from": ["bed_101", "bed_102", "desk", "medicine_cabinet", "linen_shelf"],
                           "count": {"integers": [2, 4]}}},
        "disturbances": {"fixed_obstacle": {"count": 1, "arcs": {"on_route": ["corridor", "cross"]}, "at": 0}},
    }))
    f = load_family(fam)
    drawn = [f.scenario(seed) for seed in range(1, 9)]
    assert all(2 <= len(sc.goal) <= 4 and len(set(sc.goal)) == len(sc.goal) for sc in drawn)
    assert len({tuple(sc.goal) for sc in drawn}) > 1 and f.draw(3) == f.draw(3)
    assert all(sc.entry_goal().endswith(", lobby)") for sc in drawn)
    fam.write_text(fam.read_text().replace('"count"', '"cnt"'))
    with pytest.raises(FamilyError, match=r"goal\.stops: must be \{from: \[stops\], count: N\}"):
        load_family(fam)

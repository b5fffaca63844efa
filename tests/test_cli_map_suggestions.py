"""Unknown names get suggestions, wherever an unknown node is reported: the map file's validation
(and ``tacnav map check``), a scenario's start, goal and events, a family, the primitives' errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from planning.errors import MapFormatError, UnknownNode, UnknownObject
from planning.map import load_map, node_get_type, object_location
from reasoner.bridge.engine import PrologError
from reasoner.cli import main
from reasoner.run.scenario import ScenarioError, load_scenario

CHURCH = """\
name: church
nodes:
  nave:    {type: corridor, x: 0, y: 0, size: [10, 2]}
  wing_ww: {type: corridor, x: -6, y: 0, size: [2, 2]}
  chapel:  {type: room, x: 0, y: 3, size: [4, 4], objects: [altar]}
arcs:
  - {from: nave, to: wing_ww, type: open}
  - {from: nave, to: chapel, type: door}
"""


@pytest.fixture
def church(tmp_path):
    path = tmp_path / "church.yaml"
    path.write_text(CHURCH)
    return path


def test_an_unknown_node_says_the_close_one(church):
    m = load_map(church)
    with pytest.raises(UnknownNode, match=r"^unknown node 'wing_w' \(known: chapel, nave, wing_ww; "
                                          r"did you mean 'wing_ww'\?\)$"):
        node_get_type(m, "wing_w")
    with pytest.raises(UnknownNode, match=r"^unknown node 'steeple' \(known: chapel, nave, wing_ww\)$"):
        node_get_type(m, "steeple")  # nothing close: no suggestion


def test_a_node_that_is_an_object_says_so(church):
    with pytest.raises(UnknownNode, match=r"^unknown node 'altar' \('altar' is an object, in 'chapel'\)$"):
        node_get_type(load_map(church), "altar")


def test_an_unknown_object_says_the_close_one_or_that_it_is_a_node(church):
    m = load_map(church)
    with pytest.raises(UnknownObject, match=r"did you mean 'altar'\?"):
        object_location(m, "altar_")
    with pytest.raises(UnknownObject, match=r"^unknown object 'chapel' \('chapel' is a node\)$"):
        object_location(m, "chapel")


def test_map_validation_suggests_for_an_arc_to_a_missing_node(tmp_path, church, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(CHURCH + "  - {from: chapel, to: wing_w, type: open}\n  - {from: nave, to: altar, type: open}\n")
    with pytest.raises(MapFormatError, match=r"bad.yaml:9: arc chapel-wing_w: node 'wing_w' does not exist "
                                             r"\(did you mean 'wing_ww'\?\)$"):
        load_map(bad)
    assert main(["map", "check", str(bad)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[:2] == [f"{bad}:9: arc chapel-wing_w: node 'wing_w' does not exist (did you mean 'wing_ww'?)",
                       f"{bad}:10: arc nave-altar: node 'altar' does not exist ('altar' is an object, in 'chapel')"]


@pytest.mark.parametrize("change, message", [
    ("start: wing_w", r"start: unknown node 'wing_w' \(known: chapel, nave, wing_ww; did you mean 'wing_ww'\?\)$"),
    ("start: altar", r"start: unknown node 'altar' \('altar' is an object, in 'chapel'\)$"),
    ("goal: altr", r"goal: 'altr' is neither a node nor an object of map church \(did you mean 'altar'\?\)$"),
    ("events: [{at: 1, crowd: {node: chapl, people: 2, duration: 5}}]",
     r"events\[0\]\.crowd\.node: unknown node 'chapl' \(known: .*; did you mean 'chapel'\?\)$"),
])
def test_a_scenario_suggests_for_its_start_goal_and_events(tmp_path, church, change, message):
    sc = tmp_path / "sc.yaml"
    lines = {"map": "church.yaml", "start": "nave", "goal": "altar", "time_limit": 100}
    key = change.split(":")[0]
    text = "".join(f"{k}: {v}\n" for k, v in lines.items() if k != key) + change + "\n"
    sc.write_text(text)
    with pytest.raises(ScenarioError, match=message):
        load_scenario(sc)


def test_a_family_suggests_for_its_places(tmp_path, church, capsys):
    fam = tmp_path / "fam.yaml"
    fam.write_text("map: church.yaml\nstart: nave\ngoal: altar\n"
                   "disturbances:\n  crowd:\n    nodes: [wing_w]\n    people: 2\n    duration: 5\n")
    assert main(["family", "show", str(fam)]) == 2
    assert "disturbances.crowd.nodes: unknown node 'wing_w' (known: chapel, nave, wing_ww; did you mean " \
           "'wing_ww'?)" in capsys.readouterr().err


def test_a_primitive_error_suggests_too(engine, church):
    m = load_map(church)
    engine.set_context(map=m, nav=None, log=None)
    try:
        with pytest.raises(PrologError) as info:
            engine.query_once("node_get_type(wing_w, _)")
        assert info.value.message == ("node_get_type/2: unknown node 'wing_w' (known: chapel, nave, wing_ww; "
                                      "did you mean 'wing_ww'?)")
        with pytest.raises(PrologError) as info:
            engine.query_once("node_get_accessible_nodes(altar, _)")
        assert info.value.message == ("node_get_accessible_nodes/2: unknown node 'altar' "
                                      "('altar' is an object, in 'chapel')")
    finally:
        engine.set_context(map=None, nav=None, log=None)

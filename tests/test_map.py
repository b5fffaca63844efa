"""The map database: every primitive, belief revision over time, cost learning, every validation error."""

from __future__ import annotations

import math
from pathlib import Path

import networkx as nx
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from planning.errors import MapFormatError, UnknownArc, UnknownNode, UnknownObject
from planning.map import (
    COST_KINDS,
    DEFAULT_DOOR_WIDTH,
    Failure,
    arc_accessible,
    arc_add_failure_description,
    arc_get_cost,
    arc_get_crowding,
    arc_get_failure_descriptions,
    arc_get_passage,
    arc_get_type,
    description_kind,
    load_map,
    map_from_dict,
    node_at,
    node_get_accessible_nodes,
    node_get_geometry,
    node_get_landmarks,
    node_get_objects,
    node_get_type,
    object_location,
    revise_arcs_accessibility,
    set_arc_accessible,
    set_arc_inaccessible,
    shared_boundary,
)

IRST = Path(__file__).resolve().parent.parent / "scenarios" / "maps" / "irst.yaml"
RAW = yaml.safe_load(IRST.read_text())


@pytest.fixture
def m():
    return load_map(IRST)


def accessible_graph(m, weight):
    """The subgraph of arcs believed accessible (the reference planners below run on it)."""
    g = nx.Graph()
    g.add_nodes_from(m.graph.nodes)
    g.add_edges_from((a, b, {weight: e[weight]}) for a, b, e in m.graph.edges(data=True) if e["accessible"])
    return g


def least_crowded(m, a, b):
    return nx.dijkstra_path(accessible_graph(m, "crowding"), a, b, weight="crowding")


# -- primitives ----------------------------------------------------------------


def test_node_get_type_matches_the_file_for_every_node(m):
    for nid, attrs in RAW["nodes"].items():
        assert node_get_type(m, nid) == attrs["type"]


def test_unknown_node_is_named_with_the_known_ones(m):
    with pytest.raises(UnknownNode, match=r"unknown node 'west_n9' \(known: central, east_n, "):
        node_get_type(m, "west_n9")
    for prim in (node_get_objects, node_get_landmarks, node_get_geometry, node_get_accessible_nodes):
        with pytest.raises(UnknownNode, match="west_n9"):
            prim(m, "west_n9")


def test_node_get_objects_and_landmarks(m):
    assert node_get_objects(m, "printer_room") == ["printer_ux"]
    assert node_get_objects(m, "reception") == ["reception_desk"]
    assert node_get_landmarks(m, "reception") == ["desk"]
    assert node_get_landmarks(m, "x_wc") == ["sign_wc"]
    assert node_get_objects(m, "west_s") == [] and node_get_landmarks(m, "west_s") == []
    node_get_objects(m, "printer_room").append("junk")  # a copy: the map is unchanged
    assert node_get_objects(m, "printer_room") == ["printer_ux"]


def test_node_get_geometry_is_baricenter_and_size(m):
    for nid, attrs in RAW["nodes"].items():
        (x, y), (dx, dy) = node_get_geometry(m, nid)
        assert (x, y, dx, dy) == (attrs["x"], attrs["y"], *attrs["size"])


def test_node_get_accessible_nodes_follows_beliefs_in_both_directions(m):
    for nid in m.graph:
        assert node_get_accessible_nodes(m, nid) == sorted(nx.neighbors(m.graph, nid))
    set_arc_inaccessible(m, "west_n1", "x_wc")  # given the other way round
    assert node_get_accessible_nodes(m, "x_wc") == ["central", "west_s"]
    assert "x_wc" not in node_get_accessible_nodes(m, "west_n1")
    set_arc_accessible(m, "x_wc", "west_n1")
    assert node_get_accessible_nodes(m, "x_wc") == ["central", "west_n1", "west_s"]


def test_arc_get_type_either_direction(m):
    for arc in RAW["arcs"]:
        assert arc_get_type(m, arc["from"], arc["to"]) == arc["type"]
        assert arc_get_type(m, arc["to"], arc["from"]) == arc["type"]


def test_arc_primitives_reject_unknown_arcs_and_nodes(m):
    for prim in (arc_get_type, arc_get_crowding, arc_get_failure_descriptions, arc_accessible,
                 set_arc_inaccessible, set_arc_accessible):
        with pytest.raises(UnknownArc, match="no arc between 'reception' and 'printer_room'"):
            prim(m, "reception", "printer_room")
        with pytest.raises(UnknownNode, match="'nowhere'"):
            prim(m, "reception", "nowhere")
    with pytest.raises(UnknownArc):
        arc_add_failure_description(m, "reception", "x_wc", "fixed_obstacle")
    with pytest.raises(UnknownArc):
        arc_get_cost(m, "reception", "x_wc", "geometric")


def test_arc_get_cost_defaults_and_overrides(m):
    for arc in RAW["arcs"]:
        a, b = arc["from"], arc["to"]
        na, nb = RAW["nodes"][a], RAW["nodes"][b]
        dist = math.dist((na["x"], na["y"]), (nb["x"], nb["y"]))
        given_costs = arc.get("costs", {})
        assert arc_get_cost(m, a, b, "geometric") == pytest.approx(given_costs.get("geometric", dist))
        assert arc_get_cost(m, b, a, "navigation") == pytest.approx(given_costs.get("navigation", dist))
        assert arc_get_cost(m, a, b, "crowding") == given_costs.get("crowding", 0.0)
    assert arc_get_cost(m, "x_ec", "east_n", "crowding") == 2.5
    with pytest.raises(ValueError, match="unknown cost kind 'beauty'"):
        arc_get_cost(m, "x_ec", "east_n", "beauty")


def test_costs_given_in_the_file_override_the_defaults():
    m = map_from_dict({
        "name": "two",
        "nodes": {"a": {"type": "room", "x": 0, "y": 0, "size": [2, 2]},
                  "b": {"type": "corridor", "x": 3, "y": 0, "size": [4, 2]}},
        "arcs": [{"from": "a", "to": "b", "type": "open", "costs": {"geometric": 7, "navigation": 9.5}}],
    })
    assert [arc_get_cost(m, "a", "b", k) for k in COST_KINDS] == [7.0, 9.5, 0.0]
    m2 = map_from_dict({
        "name": "two",
        "nodes": {"a": {"type": "room", "x": 0, "y": 0, "size": [2, 2]},
                  "b": {"type": "corridor", "x": 3, "y": 0, "size": [4, 2]}},
        "arcs": [{"from": "a", "to": "b", "type": "open", "costs": {"geometric": 7}}],
    })
    assert arc_get_cost(m2, "a", "b", "navigation") == 7.0  # navigation defaults to the geometric cost


def test_arc_get_crowding_is_prior_plus_learned(m):
    assert arc_get_crowding(m, "central", "x_wc") == 1.0
    arc_add_failure_description(m, "central", "x_wc", "crowding(3)")
    e = m.graph.edges["central", "x_wc"]
    assert e["learned_crowding"] == pytest.approx(1.5)
    assert arc_get_crowding(m, "x_wc", "central") == pytest.approx(2.5) == arc_get_cost(m, "central", "x_wc", "crowding")


def test_failure_descriptions_are_time_stamped_and_kept_in_order(m):
    m.now = 12.5
    r1 = arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle(box)")
    r2 = arc_add_failure_description(m, "west_n1", "x_wc", ("crowding", 4), time=20.0)
    r3 = arc_add_failure_description(m, "x_wc", "west_n1", Failure("cleared", 30.0, "cleared"))
    assert (r1.kind, r1.time, r1.term) == ("fixed_obstacle", 12.5, "fixed_obstacle(box)")
    assert (r2.kind, r2.time, r2.term, r2.details) == ("crowding", 20.0, "crowding(4)", (4,))
    assert (r3.kind, r3.time) == ("cleared", 30.0)
    assert arc_get_failure_descriptions(m, "west_n1", "x_wc") == [r1, r2, r3]
    assert arc_get_failure_descriptions(m, "x_wc", "west_s") == []
    arc_get_failure_descriptions(m, "x_wc", "west_n1").clear()  # a copy
    assert len(arc_get_failure_descriptions(m, "x_wc", "west_n1")) == 3


def test_description_kind_is_the_functor():
    assert description_kind("fixed_obstacle") == "fixed_obstacle"
    assert description_kind(" crowding(6) ") == "crowding"
    assert description_kind(("bumper", "x", "y")) == "bumper"
    with pytest.raises(ValueError, match="has no functor"):
        description_kind("(6)")


def test_set_arc_accessibility_and_arc_accessible(m):
    assert all(arc_accessible(m, a, b) for a, b in m.graph.edges)
    set_arc_inaccessible(m, "x_wc", "west_n1")
    assert not arc_accessible(m, "west_n1", "x_wc")
    assert sum(not arc_accessible(m, a, b) for a, b in m.graph.edges) == 1
    set_arc_accessible(m, "west_n1", "x_wc")
    assert arc_accessible(m, "x_wc", "west_n1")


def test_object_location_for_every_object(m):
    for nid, attrs in RAW["nodes"].items():
        for obj in attrs.get("objects", []):
            assert object_location(m, obj) == nid
    with pytest.raises(UnknownObject, match=r"unknown object 'printer_zz' \(known: coffee_machine, "):
        object_location(m, "printer_zz")


def test_node_at_finds_the_area_of_a_point(m):
    for nid, attrs in RAW["nodes"].items():
        assert node_at(m, attrs["x"], attrs["y"]) == nid
    assert node_at(m, 0.0, 3.0) == "west_s"  # boundary with the larger reception: the smaller area
    assert node_at(m, 3.0, 2.0) == "reception"
    assert node_at(m, -3.0, 22.0) == "printer_room"
    assert node_at(m, 50.0, 50.0) is None
    assert node_at(m, 5.0, 6.5) is None  # between the reception and the central corridor: a wall


def test_arc_passage_of_door_is_centred_with_its_width(m):
    (x1, y1), (x2, y2) = arc_get_passage(m, "west_n2", "printer_room")
    assert x1 == x2 == -1.0 and sorted((y1, y2)) == [21.5, 22.5]
    (x1, y1), (x2, y2) = arc_get_passage(m, "reception", "west_s")  # open: the whole shared boundary
    assert y1 == y2 == 3.0 and sorted((x1, x2)) == [-1.0, 1.0]


# -- belief revision over time --------------------------------------------------


def test_crowding_expires_after_crowding_expiry(m):
    assert m.crowding_expiry == 120.0
    arc_add_failure_description(m, "central", "x_wc", "crowding", time=10.0)
    assert arc_accessible(m, "central", "x_wc")  # recording alone does not change the belief
    assert revise_arcs_accessibility(m, 10.0) == [("central", "x_wc")]
    assert not arc_accessible(m, "central", "x_wc")
    assert revise_arcs_accessibility(m, 129.9) == []
    assert not arc_accessible(m, "central", "x_wc")
    assert revise_arcs_accessibility(m, 130.0) == [("central", "x_wc")]
    assert arc_accessible(m, "central", "x_wc") and m.now == 130.0


def test_crowding_expiry_comes_from_the_map_file(tmp_path):
    text = IRST.read_text().replace("crowding_expiry: 120", "crowding_expiry: 30")
    (tmp_path / "irst.yaml").write_text(text)
    m = load_map(tmp_path / "irst.yaml")
    arc_add_failure_description(m, "central", "x_wc", "crowding", time=0.0)
    revise_arcs_accessibility(m, 29.0)
    assert not arc_accessible(m, "central", "x_wc")
    revise_arcs_accessibility(m, 30.0)
    assert arc_accessible(m, "central", "x_wc")


def test_repeated_crowding_extends_the_block(m):
    arc_add_failure_description(m, "central", "x_wc", "crowding", time=0.0)
    arc_add_failure_description(m, "central", "x_wc", "crowding", time=100.0)
    revise_arcs_accessibility(m, 150.0)
    assert not arc_accessible(m, "central", "x_wc")
    revise_arcs_accessibility(m, 220.0)
    assert arc_accessible(m, "central", "x_wc")


def test_fixed_obstacle_persists_until_set_arc_accessible(m):
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle", time=5.0)
    assert revise_arcs_accessibility(m, 6.0) == [("west_n1", "x_wc")]
    assert revise_arcs_accessibility(m, 1e6) == []
    assert not arc_accessible(m, "x_wc", "west_n1")
    m.now = 2e6
    set_arc_accessible(m, "x_wc", "west_n1")
    assert revise_arcs_accessibility(m) == [] and arc_accessible(m, "x_wc", "west_n1")
    assert revise_arcs_accessibility(m, 3e6) == [] and arc_accessible(m, "x_wc", "west_n1")


def test_fixed_obstacle_persists_until_a_later_cleared(m):
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle", time=5.0)
    arc_add_failure_description(m, "x_wc", "west_n1", "cleared", time=50.0)
    revise_arcs_accessibility(m, 49.0)
    assert not arc_accessible(m, "x_wc", "west_n1")
    assert revise_arcs_accessibility(m, 50.0) == [("west_n1", "x_wc")]
    # an earlier 'cleared' does not lift a later obstacle
    arc_add_failure_description(m, "x_wc", "central", "cleared", time=1.0)
    arc_add_failure_description(m, "x_wc", "central", "fixed_obstacle", time=2.0)
    revise_arcs_accessibility(m, 60.0)
    assert not arc_accessible(m, "x_wc", "central")


def test_set_arc_inaccessible_survives_revision_and_crowding_expiry(m):
    m.now = 10.0
    set_arc_inaccessible(m, "north", "x_ne")
    arc_add_failure_description(m, "north", "x_ne", "crowding", time=11.0)
    assert revise_arcs_accessibility(m, 500.0) == []
    assert not arc_accessible(m, "north", "x_ne")
    arc_add_failure_description(m, "north", "x_ne", "cleared", time=600.0)
    assert revise_arcs_accessibility(m, 600.0) == [("north", "x_ne")]


def test_records_in_the_future_are_ignored_and_other_kinds_do_nothing(m):
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle", time=100.0)
    arc_add_failure_description(m, "x_wc", "west_s", "bumper(x_wc, west_s)", time=1.0)
    arc_add_failure_description(m, "x_wc", "west_s", "lost", time=2.0)
    assert revise_arcs_accessibility(m, 50.0) == []
    assert revise_arcs_accessibility(m, 100.0) == [("west_n1", "x_wc")]
    assert arc_accessible(m, "x_wc", "west_s")


def test_records_at_the_same_time_apply_in_the_order_they_were_added(m):
    m.now = 10.0
    set_arc_accessible(m, "x_wc", "west_n1")
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle")
    set_arc_inaccessible(m, "x_wc", "west_s")
    arc_add_failure_description(m, "x_wc", "west_s", "cleared")
    revise_arcs_accessibility(m)
    assert not arc_accessible(m, "x_wc", "west_n1")
    assert arc_accessible(m, "x_wc", "west_s")


def test_revise_returns_only_changed_arcs_sorted(m):
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle", time=0.0)
    arc_add_failure_description(m, "east_n", "x_ec", "crowding", time=0.0)
    arc_add_failure_description(m, "central", "x_wc", "crowding", time=0.0)
    assert revise_arcs_accessibility(m, 1.0) == [("central", "x_wc"), ("east_n", "x_ec"), ("west_n1", "x_wc")]
    assert revise_arcs_accessibility(m, 2.0) == []
    assert revise_arcs_accessibility(m, 200.0) == [("central", "x_wc"), ("east_n", "x_ec")]


_KINDS = ["fixed_obstacle", "crowding", "cleared", "set_inaccessible", "set_accessible", "bumper"]


def _reference_accessible(records, now, expiry):
    """The rule table, stated with quantifiers: blocked iff some blocking record still holds."""
    past = [(t, i, k) for i, (t, k) in enumerate(records) if t <= now]

    def lifted(t, i):
        return any((t2, i2) > (t, i) and k2 in ("cleared", "set_accessible") for t2, i2, k2 in past)

    for t, i, k in past:
        if k in ("fixed_obstacle", "set_inaccessible") and not lifted(t, i):
            return False
        if k == "crowding" and now < t + expiry and not lifted(t, i):
            return False
    return True


@settings(max_examples=150, deadline=None)
@given(
    records=st.lists(st.tuples(st.integers(0, 300), st.sampled_from(_KINDS)), max_size=8),
    now=st.integers(0, 400),
)
def test_revision_agrees_with_the_rule_table(records, now):
    m = load_map(IRST)
    for t, kind in records:
        if kind == "set_inaccessible":
            set_arc_inaccessible(m, "x_wc", "west_n1", time=t)
        elif kind == "set_accessible":
            set_arc_accessible(m, "x_wc", "west_n1", time=t)
        else:
            arc_add_failure_description(m, "x_wc", "west_n1", kind, time=t)
    revise_arcs_accessibility(m, now)
    assert arc_accessible(m, "x_wc", "west_n1") == _reference_accessible(records, now, m.crowding_expiry)


# -- cost learning ----------------------------------------------------------------


def test_learned_crowding_is_a_moving_average_of_observations(m):
    values = []
    for _ in range(6):
        arc_add_failure_description(m, "east_n", "x_ec", "crowding")
        values.append(m.graph.edges["east_n", "x_ec"]["learned_crowding"])
    assert values == sorted(values) and len(set(values)) == 6  # rises with every failure
    assert values[0] == pytest.approx(0.5 * m.default_crowd_observation)
    assert values[-1] == pytest.approx(m.default_crowd_observation * (1 - 0.5**6))
    arc_add_failure_description(m, "west_s", "x_wc", "crowding(8)")
    assert arc_get_crowding(m, "west_s", "x_wc") == pytest.approx(4.0)
    arc_add_failure_description(m, "west_s", "x_wc", "fixed_obstacle")  # not a crowding observation
    assert arc_get_crowding(m, "west_s", "x_wc") == pytest.approx(4.0)


def test_learning_rate_comes_from_the_map_file(tmp_path):
    (tmp_path / "irst.yaml").write_text(IRST.read_text() + "learning_rate: 0.25\n")
    m = load_map(tmp_path / "irst.yaml")
    arc_add_failure_description(m, "east_n", "x_ec", "crowding(4)")
    assert arc_get_crowding(m, "east_n", "x_ec") == pytest.approx(2.5 + 1.0)


def test_repeated_crowding_failures_change_the_least_crowded_route(m):
    via_central = ["x_wc", "central", "x_ec"]
    via_north = ["x_wc", "west_n1", "west_n2", "x_nw", "north", "x_ne", "east_n", "x_ec"]
    assert least_crowded(m, "x_wc", "x_ec") == via_central  # crowding 1.0 against 2.5
    arc_add_failure_description(m, "central", "x_wc", "crowding(2)", time=0.0)
    assert least_crowded(m, "x_wc", "x_ec") == via_central  # 1.0 + 1.0 learned
    for t in (200.0, 400.0):
        arc_add_failure_description(m, "x_wc", "central", "crowding(2)", time=t)
    revise_arcs_accessibility(m, 1000.0)  # every crowding has expired: the arc is open again
    assert arc_accessible(m, "x_wc", "central")
    assert arc_get_crowding(m, "x_wc", "central") == pytest.approx(1.0 + 1.75)
    assert least_crowded(m, "x_wc", "x_ec") == via_north


# -- validation ----------------------------------------------------------------------

HEAD = """name: t
nodes:
  a: {type: room, x: 0, y: 0, size: [2, 2]}
  b: {type: corridor, x: 2, y: 0, size: [2, 2]}
  c: {type: cross, x: 2, y: 2, size: [2, 2]}
"""
ARCS = "arcs:\n  - {from: a, to: b, type: open}\n"

BAD = {
    "unknown node type": (HEAD.replace("type: cross", "type: hall"), 5, "node c: unknown node type 'hall'"),
    "unknown arc type": (HEAD + "arcs:\n  - {from: a, to: b, type: window}\n", 7, "arc a-b: unknown arc type 'window'"),
    "arc to a missing node": (HEAD + "arcs:\n  - {from: a, to: zz, type: open}\n", 7, "arc a-zz: node 'zz' does not exist"),
    "duplicate node id": (HEAD + "  a: {type: room, x: 9, y: 9, size: [1, 1]}\n", 6,
                          "node id 'a' is written twice (first at line 3)"),
    "duplicate arc": (HEAD + ARCS + "  - {from: a, to: b, type: door}\n", 8,
                      "arc a-b: duplicate arc (already declared at line 7)"),
    "duplicate arc reversed": (HEAD + ARCS + "  - {from: b, to: a, type: open}\n", 8,
                               "arc b-a: duplicate arc (already declared at line 7)"),
    "zero size": (HEAD.replace("size: [2, 2]}\n  b", "size: [0, 2]}\n  b"), 3, "node a: size dx must be positive, not 0"),
    "negative size": (HEAD.replace("[2, 2]}\n  c", "[2, -2]}\n  c"), 4, "node b: size dy must be positive, not -2"),
    "negative cost": (HEAD + "arcs:\n  - {from: a, to: b, type: open, costs: {crowding: -1}}\n", 7,
                      "arc a-b: cost crowding must not be negative, not -1"),
    "door with zero width": (HEAD + "arcs:\n  - {from: a, to: b, type: door, width: 0}\n", 7,
                             "arc a-b: a door needs a positive width, not 0"),
    "door with negative width": (HEAD + "arcs:\n  - {from: a, to: b, type: door, width: -0.5}\n", 7,
                                 "arc a-b: a door needs a positive width, not -0.5"),
    "door with null width": (HEAD + "arcs:\n  - {from: a, to: b, type: door, width: null}\n", 7,
                             "arc a-b: a door needs a positive width, not None"),
    "areas apart": (HEAD.replace("x: 2, y: 0", "x: 5, y: 0") + ARCS, 7,
                    "arc a-b: the areas of a and b must share a boundary of at least 0.6 m, but they do not touch"),
    "areas touching at a corner": (HEAD + "arcs:\n  - {from: a, to: c, type: open}\n", 7,
                                   "arc a-c: the areas of a and c must share a boundary of at least 0.6 m, but they do not touch"),
    "boundary shorter than the door": (HEAD + "arcs:\n  - {from: a, to: b, type: door, width: 2.5}\n", 7,
                                       "arc a-b: the areas of a and b must share a boundary of at least 2.5 m, but they share only 2.00 m"),
    "overlapping areas": (HEAD.replace("x: 2, y: 0", "x: 1, y: 0") + ARCS, 7,
                          "arc a-b: the areas of a and b must share a boundary of at least 0.6 m, but they do not touch"),
    "non-identifier node id": (HEAD.replace("  c:", "  West_C:"), 5, "node id 'West_C' is not an identifier"),
    "node id with a dash": (HEAD.replace("  c:", "  x-c:"), 5, "node id 'x-c' is not an identifier"),
    "non-identifier object": (HEAD.replace("size: [2, 2]}\n  b", "size: [2, 2], objects: [Printer]}\n  b"), 3,
                              "node a: objects: 'Printer' is not an identifier"),
    "non-identifier landmark": (HEAD.replace("size: [2, 2]}\n  b", "size: [2, 2], landmarks: [2sign]}\n  b"), 3,
                                "node a: landmarks: '2sign' is not an identifier"),
    "non-identifier map name": ("name: My Map\n" + HEAD[len("name: t\n"):], 1, "map name 'My Map' is not an identifier"),
    "YAML does not parse": (HEAD + "arcs:\n  - {from: a, to: b, type: open\n", 8, ("YAML does not parse: ", "expected ',' or '}'")),
    "YAML bad indentation": ("name: t\nnodes:\n  a: {type: room}\n b: 1\n", 4, "YAML does not parse"),
    "unknown top-level key": (HEAD + "colour: red\n", 6, "unknown top-level key 'colour'"),
    "unknown node key": (HEAD.replace("size: [2, 2]}\n  b", "size: [2, 2], colour: red}\n  b"), 3,
                         "node a: unknown key 'colour'"),
    "unknown arc key": (HEAD + "arcs:\n  - {from: a, to: b, type: open, speed: 3}\n", 7, "arc a-b: unknown key 'speed'"),
    "arc without to": (HEAD + "arcs:\n  - {from: a, type: open}\n", 7, "arc 1: missing key 'to'"),
    "arc to itself": (HEAD + "arcs:\n  - {from: a, to: a, type: open}\n", 7, "arc a-a: an arc must join two different nodes"),
    "width on an open arc": (HEAD + "arcs:\n  - {from: a, to: b, type: open, width: 1}\n", 7,
                             "arc a-b: only a door has a width"),
    "unknown cost kind": (HEAD + "arcs:\n  - {from: a, to: b, type: open, costs: {beauty: 1}}\n", 7,
                          "arc a-b: unknown cost kind 'beauty'"),
    "cost not a number": (HEAD + "arcs:\n  - {from: a, to: b, type: open, costs: {geometric: far}}\n", 7,
                          "arc a-b: cost geometric must be a number, not 'far'"),
    "size not a pair": (HEAD.replace("size: [2, 2]}\n  b", "size: 2}\n  b"), 3, "node a: size must be [dx, dy], not 2"),
    "missing coordinate": (HEAD.replace("x: 0, y: 0, ", "y: 0, "), 3, "node a: x must be a number, not None"),
    "object in two nodes": (HEAD.replace("[2, 2]}\n  b", "[2, 2], objects: [pc]}\n  b")
                            .replace("[2, 2]}\n  c", "[2, 2], objects: [pc]}\n  c"), 4,
                            "node b: object 'pc' is already in node a"),
    "duplicate attribute": ("name: t\nnodes:\n  a:\n    type: room\n    x: 0\n    x: 1\n    y: 0\n    size: [2, 2]\n", 6,
                            "node a: key 'x' is written twice (first at line 5)"),
    "no nodes": ("name: t\nnodes: {}\n", 2, "nodes: must be a non-empty mapping"),
    "not a mapping": ("- a\n- b\n", None, "a map file is a mapping"),
    "crowding_expiry not positive": (HEAD + "crowding_expiry: 0\n", 6, "crowding_expiry must be positive, not 0"),
    "learning_rate above one": (HEAD + "learning_rate: 1.5\n", 6, "learning_rate must be in (0, 1], not 1.5"),
    "arcs not a list": (HEAD + "arcs: {a: b}\n", 6, "arcs: must be a list"),
}


@pytest.mark.parametrize("text, line, message", list(BAD.values()), ids=list(BAD))
def test_validation_error_is_one_line_naming_file_line_and_element(tmp_path, text, line, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(MapFormatError) as err:
        load_map(path)
    msg = str(err.value)
    assert "\n" not in msg
    prefix = f"{path}:{line}: " if line else f"{path}: "
    assert msg.startswith(prefix), msg
    for part in (message,) if isinstance(message, str) else message:
        assert part in msg, msg


def test_the_bad_maps_are_good_without_their_defect(tmp_path):
    """The fixtures above fail for their defect alone: the base map loads."""
    path = tmp_path / "good.yaml"
    path.write_text(HEAD + ARCS + "  - {from: b, to: c, type: door}\n")
    m = load_map(path)
    assert m.name == "t" and m.graph.edges["b", "c"]["width"] == DEFAULT_DOOR_WIDTH
    assert sorted(m.graph.edges) == [("a", "b"), ("b", "c")]


def test_a_missing_name_defaults_to_the_file_stem(tmp_path):
    (tmp_path / "wing_b.yaml").write_text(HEAD[len("name: t\n"):])
    assert load_map(tmp_path / "wing_b.yaml").name == "wing_b"
    (tmp_path / "Wing-B.yaml").write_text(HEAD[len("name: t\n"):])
    with pytest.raises(MapFormatError, match=r"Wing-B\.yaml: map name missing, and the file's stem 'Wing-B'"):
        load_map(tmp_path / "Wing-B.yaml")


def test_missing_file_is_named(tmp_path):
    with pytest.raises(MapFormatError, match=r"nothere\.yaml: cannot read map file"):
        load_map(tmp_path / "nothere.yaml")


def test_a_late_error_returns_nothing(tmp_path):
    """Loading never half-succeeds: an error in the last arc raises instead of returning a partial map."""
    path = tmp_path / "late.yaml"
    path.write_text(HEAD + ARCS + "  - {from: b, to: c, type: door, width: 9}\n")
    with pytest.raises(MapFormatError, match=r"late\.yaml:8: arc b-c"):
        load_map(path)


def test_block_and_flow_styles_load_the_same_map(tmp_path):
    block = """name: t
nodes:
  a:
    type: room
    x: 0
    y: 0
    size: [2, 2]
    objects: [pc]
  b:
    type: corridor
    x: 2
    y: 0
    size: [2, 2]
arcs:
  - from: a
    to: b
    type: door
    width: 1.0
"""
    flow = HEAD.replace("[2, 2]}\n  b", "[2, 2], objects: [pc]}\n  b").split("  c:")[0]
    flow += "arcs:\n  - {from: a, to: b, type: door, width: 1.0}\n"
    (tmp_path / "block.yaml").write_text(block)
    (tmp_path / "flow.yaml").write_text(flow)
    g1, g2 = load_map(tmp_path / "block.yaml").graph, load_map(tmp_path / "flow.yaml").graph
    assert dict(g1.nodes(data=True)) == dict(g2.nodes(data=True))
    assert list(g1.edges(data=True)) == list(g2.edges(data=True))
    bad = block.replace("    size: [2, 2]\n    objects", "    size: [-2, 2]\n    objects")
    (tmp_path / "block.yaml").write_text(bad)
    with pytest.raises(MapFormatError, match=r"block\.yaml:7: node a: size dx must be positive"):
        load_map(tmp_path / "block.yaml")


def test_yaml_merge_keys_are_not_duplicates(tmp_path):
    path = tmp_path / "merge.yaml"
    path.write_text(
        "name: t\nnodes:\n  a: &room {type: room, x: 0, y: 0, size: [2, 2]}\n  b: {<<: *room, x: 2}\n"
        "arcs:\n  - {from: a, to: b, type: door}\n"
    )
    m = load_map(path)
    assert node_get_geometry(m, "b") == ((2.0, 0.0), (2.0, 2.0)) and node_get_type(m, "b") == "room"
    path.write_text(path.read_text().replace("x: 2}", "x: 2, x: 3}"))
    with pytest.raises(MapFormatError, match=r"merge\.yaml:4: node b: key 'x' is written twice"):
        load_map(path)


def test_a_negative_crowding_observation_is_refused_and_not_stored(m):
    with pytest.raises(ValueError, match=r"arc central-x_wc: a crowding observation is a finite number >= 0, not -3"):
        arc_add_failure_description(m, "central", "x_wc", "crowding(-3)")
    assert arc_get_failure_descriptions(m, "central", "x_wc") == []
    assert arc_get_crowding(m, "central", "x_wc") == 1.0
    with pytest.raises(ValueError, match="a failure's time is a finite number"):
        arc_add_failure_description(m, "central", "x_wc", "crowding", time=float("nan"))


def _unit_boundary(x0, y0, x1, y1):
    """The unit segments on the boundary of an integer rectangle."""
    edges = {((x, y0), (x + 1, y0)) for x in range(x0, x1)} | {((x, y1), (x + 1, y1)) for x in range(x0, x1)}
    return edges | {((x0, y), (x0, y + 1)) for y in range(y0, y1)} | {((x1, y), (x1, y + 1)) for y in range(y0, y1)}


_rects = st.tuples(st.integers(0, 6), st.integers(0, 6), st.integers(1, 4), st.integers(1, 4)).map(
    lambda r: (r[0], r[1], r[0] + r[2], r[1] + r[3])
)


@settings(max_examples=300, deadline=None)
@given(ra=_rects, rb=_rects)
def test_shared_boundary_agrees_with_counting_unit_segments(ra, rb):
    seg = shared_boundary(ra, rb)
    overlap = min(ra[2], rb[2]) > max(ra[0], rb[0]) and min(ra[3], rb[3]) > max(ra[1], rb[1])
    common = _unit_boundary(*ra) & _unit_boundary(*rb)
    if overlap or not common:
        assert seg is None
    else:
        (x1, y1), (x2, y2) = seg
        assert math.hypot(x2 - x1, y2 - y1) == len(common)
        assert {p for e in common for p in e} >= {(x1, y1), (x2, y2)}

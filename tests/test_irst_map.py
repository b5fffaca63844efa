"""The IRST map (scenarios/maps/irst.yaml): the building of the paper's figure 3, simplified."""

from __future__ import annotations

import itertools
from pathlib import Path

import networkx as nx
import pytest

from planning.map import (
    arc_get_type,
    load_map,
    node_get_geometry,
    node_get_type,
    object_location,
    rect,
)

IRST = Path(__file__).resolve().parent.parent / "scenarios" / "maps" / "irst.yaml"

ISSUE_NODES = {
    "reception": "open_space",
    "west_s": "corridor",
    "x_wc": "cross",
    "west_n1": "corridor",
    "west_n2": "corridor",
    "x_nw": "cross",
    "north": "corridor",
    "x_ne": "cross",
    "east_n": "corridor",
    "x_ec": "cross",
    "central": "corridor",
    "printer_room": "room",
}
RING = ["x_wc", "west_n1", "west_n2", "x_nw", "north", "x_ne", "east_n", "x_ec", "central", "x_wc"]
WEST = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
AROUND = ["reception", "west_s", "x_wc", "central", "x_ec", "east_n", "x_ne", "north", "x_nw", "west_n2", "printer_room"]


@pytest.fixture(scope="module")
def m():
    return load_map(IRST)


def geometric_graph(m, without=()):
    g = nx.Graph()
    for a, b, e in m.graph.edges(data=True):
        if {a, b} not in [set(arc) for arc in without]:
            g.add_edge(a, b, geometric=e["geometric"])
    return g


def test_the_nodes_of_the_issue_with_their_types(m):
    assert m.name == "irst"
    for nid, ntype in ISSUE_NODES.items():
        assert node_get_type(m, nid) == ntype


def test_the_corridors_form_the_papers_ring_fed_from_the_reception(m):
    for a, b in itertools.pairwise(["reception", "west_s", "x_wc"] + RING[1:]):
        assert arc_get_type(m, a, b) == "open", (a, b)
    assert nx.is_connected(m.graph)


def test_printer_room_opens_by_a_door_onto_west_n2_and_holds_the_printer(m):
    assert arc_get_type(m, "west_n2", "printer_room") == "door"
    assert list(m.graph.adj["printer_room"]) == ["west_n2"]
    assert object_location(m, "printer_ux") == "printer_room"


def test_at_least_four_offices_with_doors_onto_corridors(m):
    offices = [n for n, t in m.graph.nodes(data="type") if t == "room" and n != "printer_room"]
    assert len(offices) >= 4
    for room in offices + ["printer_room"]:
        arcs = list(m.graph.edges(room, data=True))
        assert arcs and all(e["type"] == "door" for *_, e in arcs), room
        assert all(node_get_type(m, other) == "corridor" for _, other, _ in arcs), room


def test_corridors_are_two_metres_wide_and_crosses_two_by_two(m):
    for nid, t in m.graph.nodes(data="type"):
        _, (dx, dy) = node_get_geometry(m, nid)
        if t == "corridor":
            assert min(dx, dy) == 2.0 and max(dx, dy) >= 4.0, nid
        elif t == "cross":
            assert (dx, dy) == (2.0, 2.0), nid
        else:
            assert 3.0 <= min(dx, dy) and max(dx, dy) <= 12.0, nid


def test_areas_do_not_overlap(m):
    for (a, ra), (b, rb) in itertools.combinations(((n, rect(d)) for n, d in m.graph.nodes(data=True)), 2):
        ox = min(ra[2], rb[2]) - max(ra[0], rb[0])
        oy = min(ra[3], rb[3]) - max(ra[1], rb[1])
        assert ox <= 1e-9 or oy <= 1e-9, (a, b)


def test_doors_are_narrower_than_the_corridor_and_lie_on_both_boundaries(m):
    for a, b, e in m.graph.edges(data=True):
        (x1, y1), (x2, y2) = e["passage"]
        for node in (a, b):
            x0, y0, x3, y3 = rect(m.graph.nodes[node])
            on_x = x1 == x2 and x1 in (x0, x3) and min(y1, y2) >= y0 and max(y1, y2) <= y3
            on_y = y1 == y2 and y1 in (y0, y3) and min(x1, x2) >= x0 and max(x1, x2) <= x3
            assert on_x or on_y, (a, b, node)
        if e["type"] == "door":
            assert 0.8 <= e["width"] <= 1.5, (a, b)


def test_shortest_path_to_the_printer_runs_along_the_west_corridor(m):
    g = geometric_graph(m)
    assert nx.dijkstra_path(g, "reception", object_location(m, "printer_ux"), weight="geometric") == WEST
    assert len(list(nx.all_shortest_paths(g, "reception", "printer_room", weight="geometric"))) == 1


def test_with_the_west_corridor_cut_the_path_goes_around_as_in_the_paper(m):
    g = geometric_graph(m, without=[("x_wc", "west_n1")])
    assert nx.dijkstra_path(g, "reception", "printer_room", weight="geometric") == AROUND
    assert len(list(nx.all_shortest_paths(g, "reception", "printer_room", weight="geometric"))) == 1


def test_summary_names_the_map_and_its_objects(m):
    text = m.summary()
    assert text.startswith(f"map irst: {m.graph.number_of_nodes()} nodes")
    assert "printer_ux in printer_room" in text

"""planning.formats: tacnav maps as Nav2 route graphs, tmap2 and pyrobosim worlds, and back.

The samples in tests/data/formats/ are written by hand after each format's
published structure (Nav2's route graph GeoJSON, LCAS topological_navigation's
tmap-schema.yaml, pyrobosim's world_schema), not by tacnav's exporters.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest
import yaml

from planning.errors import MapFormatError
from planning.formats import FORMATS, export_text, import_map, import_text, map_problems, map_to_dict
from planning.formats import nav2_route, pyrobosim, tmap2
from planning.map import load_map
from planning.yamlio import load_text

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).parent / "data" / "formats"
MAPS = [ROOT / "scenarios/maps/irst.yaml", ROOT / "scenarios/maps/building300.yaml"]


def _arcs(m):
    """Arcs as {frozenset(ends): (type, width, geometric, navigation, crowding)}, rounded."""
    return {frozenset((u, v)): (e["type"], round(e["width"], 9), round(e["geometric"], 9),
                                round(e["navigation"], 9), round(e["prior_crowding"], 9))
            for u, v, e in m.graph.edges(data=True)}


def _nodes(m):
    return {n: (a["type"], a["x"], a["y"], tuple(a["size"]), a["objects"], a["landmarks"])
            for n, a in m.graph.nodes(data=True)}


# -- round trips ------------------------------------------------------------------------


@pytest.mark.parametrize("fmt", list(FORMATS))
@pytest.mark.parametrize("path", MAPS, ids=lambda p: p.stem)
def test_round_trip_keeps_everything_the_map_file_holds(fmt, path):
    m = load_map(path)
    m.crowding_expiry, m.learning_rate = 90.0, 0.25
    back, notes = import_text(export_text(m, fmt), fmt, source=f"x{FORMATS[fmt].SUFFIX}")
    assert notes == []
    assert back.name == m.name
    assert _nodes(back) == _nodes(m)
    assert _arcs(back) == _arcs(m)
    assert (back.crowding_expiry, back.learning_rate) == (90.0, 0.25)
    assert map_to_dict(back) == map_to_dict(m)


def test_tmap2_without_tacnav_properties_keeps_topology_and_geometry(irst_map):
    data = tmap2.export_map(irst_map)
    for item in data["nodes"]:
        del item["node"]["properties"]["tacnav"]
        for e in item["node"]["edges"]:
            del e["properties"]
    back, _ = import_text(yaml.safe_dump(data), "tmap2", source="plain.tmap2")
    assert {n: (a["x"], a["y"], tuple(a["size"])) for n, a in back.graph.nodes(data=True)} == \
        {n: (a["x"], a["y"], tuple(a["size"])) for n, a in irst_map.graph.nodes(data=True)}
    assert set(map(frozenset, back.graph.edges)) == set(map(frozenset, irst_map.graph.edges))
    # lost: types come from the number of neighbours, every arc is open
    assert back.graph.nodes["printer_room"]["type"] == "room" and back.graph.nodes["x_wc"]["type"] == "cross"
    assert {e["type"] for *_, e in back.graph.edges(data=True)} == {"open"}


def test_pyrobosim_without_tacnav_key_keeps_topology_geometry_and_door_widths(irst_map):
    data = pyrobosim.export_map(irst_map)
    del data["tacnav"]
    back, _ = import_text(yaml.safe_dump(data), "pyrobosim", source="plain_world.yaml")
    assert {n: (a["x"], a["y"], tuple(a["size"]), a["objects"]) for n, a in back.graph.nodes(data=True)} == \
        {n: (a["x"], a["y"], tuple(a["size"]), a["objects"]) for n, a in irst_map.graph.nodes(data=True)}
    kept = {k: v[:2] for k, v in _arcs(back).items()}
    assert kept == {k: v[:2] for k, v in _arcs(irst_map).items()}  # types and widths: hallway widths say them
    assert back.graph.nodes["reception"]["landmarks"] == ()  # lost without the tacnav key
    assert back.graph.edges["east_n", "x_ec"]["crowding"] == 0.0  # costs lost too


# -- what the exports hold ----------------------------------------------------------------


def test_nav2_export_is_a_route_graph_with_integer_ids_and_two_edges_per_arc(irst_map):
    g = json.loads(export_text(irst_map, "nav2-route"))
    assert g["type"] == "FeatureCollection"
    points = [f for f in g["features"] if f["geometry"]["type"] == "Point"]
    edges = [f for f in g["features"] if f["geometry"]["type"] == "MultiLineString"]
    assert len(points) == 18 and len(edges) == 2 * 18
    ids = [f["properties"]["id"] for f in g["features"]]
    assert all(type(i) is int for i in ids) and len(set(ids)) == len(ids)  # unique across nodes and edges
    by_id = {f["properties"]["id"]: f for f in points}
    for f in points:
        assert f["properties"]["frame"] == "map"
        name = f["properties"]["metadata"]["name"]
        assert f["geometry"]["coordinates"] == [irst_map.graph.nodes[name]["x"], irst_map.graph.nodes[name]["y"]]
    directed = set()
    for f in edges:
        p = f["properties"]
        a = by_id[p["startid"]]["properties"]["metadata"]["name"]
        b = by_id[p["endid"]]["properties"]["metadata"]["name"]
        directed.add((a, b))
        assert p["cost"] == irst_map.graph.edges[a, b]["navigation"]
        assert set(p["metadata"]) >= {"type", "width", "geometric", "navigation", "crowding"}
        line = f["geometry"]["coordinates"][0]
        assert line[0] == by_id[p["startid"]]["geometry"]["coordinates"]
        assert line[-1] == by_id[p["endid"]]["geometry"]["coordinates"]
    assert directed == {(a, b) for u, v in irst_map.graph.edges for a, b in ((u, v), (v, u))}


def test_tmap2_export_meets_the_schema_and_verts_are_the_rectangle_about_the_pose(irst_map):
    t = load_text(export_text(irst_map, "tmap2"), "irst.tmap2")
    for key in ("meta", "metric_map", "name", "nodes", "pointset"):  # tmap-schema.yaml's required keys
        assert key in t
    assert re.match(r"^[0-9]{4}-[0-9]{2}-[0-9]{2}_[0-9]{2}-[0-9]{2}-[0-9]{2}$", t["meta"]["last_updated"])
    names = {item["node"]["name"] for item in t["nodes"]}
    assert names == set(irst_map.graph.nodes)
    for item in t["nodes"]:
        node = item["node"]
        assert item["meta"] == {"map": t["metric_map"], "node": node["name"], "pointset": t["pointset"]}
        assert node["parent_frame"] == "map"
        a = irst_map.graph.nodes[node["name"]]
        xs = [v["x"] + node["pose"]["position"]["x"] for v in node["verts"]]
        ys = [v["y"] + node["pose"]["position"]["y"] for v in node["verts"]]
        assert (min(xs), min(ys), max(xs), max(ys)) == (a["x"] - a["size"][0] / 2, a["y"] - a["size"][1] / 2,
                                                        a["x"] + a["size"][0] / 2, a["y"] + a["size"][1] / 2)
        for e in node["edges"]:
            assert e["edge_id"] == f"{node['name']}_{e['node']}" and e["node"] in names
            assert {"action", "fail_policy"} <= set(e)
        assert sorted(e["node"] for e in node["edges"]) == sorted(irst_map.graph.adj[node["name"]])


def test_pyrobosim_export_has_box_rooms_hallways_and_locations(irst_map):
    w = load_text(export_text(irst_map, "pyrobosim"), "irst_world.yaml")
    rooms = {r["name"]: r for r in w["rooms"]}
    assert set(rooms) == set(irst_map.graph.nodes)
    assert rooms["lab"]["footprint"] == {"type": "box", "dims": [8.0, 8.0]}
    assert rooms["lab"]["pose"]["position"] == {"x": 10.0, "y": 16.0}
    halls = {frozenset((h["room_start"], h["room_end"])): h for h in w["hallways"]}
    assert set(halls) == set(map(frozenset, irst_map.graph.edges))
    assert halls[frozenset(("central", "lab"))]["width"] == 1.2
    assert {(loc["name"], loc["parent"]) for loc in w["locations"]} == set(irst_map.objects.items())


# -- reading the hand-written samples -------------------------------------------------------


def test_nav2_sample_grid_without_metadata_is_read_as_touching_squares():
    m, notes = import_map(DATA / "nav2_grid.geojson", "nav2-route")
    assert m.name == "nav2_grid"  # Nav2's default name "graph" gives way to the file's
    assert _nodes(m)["n1"] == ("cross", 2.0, 0.0, (2.0, 2.0), (), ())
    assert m.graph.nodes["dock"]["type"] == "room"  # metadata.name names it; one neighbour
    assert set(map(frozenset, m.graph.edges)) == {frozenset(("n0", "n1")), frozenset(("n1", "n2")),
                                                   frozenset(("n1", "dock"))}
    assert m.graph.edges["n0", "n1"]["navigation"] == 4.0  # the dearer of the two directions
    assert m.graph.edges["n1", "n2"]["navigation"] == 2.0  # cost 0: the default (the geometric cost)
    assert any("one way" in n and "edge 14" in n for n in notes)
    assert any("Polygon" in n for n in notes)


def test_nav2_sample_with_metadata_keeps_names_types_sizes_doors_and_costs():
    m, notes = import_map(DATA / "nav2_annotated.geojson", "nav2-route")
    assert m.name == "ward"
    assert _nodes(m)["hall"] == ("corridor", 5.0, 1.0, (10.0, 2.0), (), ("exit_sign",))
    assert m.objects == {"bed_a": "bed_101", "cabinet": "pharmacy"}
    assert _arcs(m)[frozenset(("hall", "bed_101"))] == ("door", 1.2, round(math.hypot(3, 3), 9), 6.0, 0.0)
    assert _arcs(m)[frozenset(("hall", "pharmacy"))][0::4] == ("door", 2.0)


def test_tmap2_sample_is_read_with_identifiers_for_its_names():
    m, notes = import_map(DATA / "ward.tmap2", "tmap2")
    assert m.name == "ward" and notes == []
    assert _nodes(m) == {
        "corridor": ("corridor", 5.0, 1.0, (10.0, 2.0), (), ()),
        "room_101": ("room", 2.0, 4.0, (4.0, 4.0), (), ()),
        "store": ("room", 8.5, 3.5, (3.0, 3.0), (), ()),
    }
    assert set(map(frozenset, m.graph.edges)) == {frozenset(("corridor", "room_101")),
                                                   frozenset(("corridor", "store"))}


def test_pyrobosim_sample_world_gives_rooms_a_hallway_corridor_and_objects():
    m, notes = import_map(DATA / "house_world.yaml", "pyrobosim")
    assert m.name == "small_house"
    nodes = _nodes(m)
    assert nodes["kitchen"][:4] == ("room", 2.0, 1.5, (4.0, 3.0))
    assert nodes["bedroom"][:4] == ("room", 5.5, 2.0, (3.0, 4.0))  # the box's offset
    assert nodes["bathroom"][:4] == ("room", 1.5, 6.0, (3.0, 2.0))  # the polygon's bounding box
    assert nodes["closet"][:4] == ("room", 6.0, 5.0, (2.0, 2.0))  # turned by 90 degrees
    assert nodes["hall_kitchen_bathroom"][:4] == ("corridor", 1.5, 4.0, (1.0, 2.0))  # across the gap
    assert _arcs(m)[frozenset(("kitchen", "bedroom"))][:2] == ("door", 0.9)
    assert m.objects == {"table0": "kitchen", "banana1": "kitchen", "gala": "kitchen", "my_desk": "bedroom",
                         "banana2": "bedroom", "counter2": "bathroom"}
    assert notes == ["object 3 ('water'): its parent is a choice of locations, left out"]


@pytest.mark.parametrize("name, fmt, message", [
    ("nav2_diagonal.geojson", "nav2-route",
     r"nav2_diagonal.geojson: arc n0-n1: the areas of n0 and n1 must share a boundary .* do not touch$"),
    ("nav2_bad_endid.geojson", "nav2-route", r"nav2_bad_endid.geojson: feature 2 \(edge 2\): endid 7 is no node's id$"),
    ("waypoints.tmap2", "tmap2", r"waypoints.tmap2:27: arc wayPoint1-wayPoint2: .* do not touch$"),
    ("no_pose.tmap2", "tmap2", r"no_pose.tmap2:8: node 'a': missing key 'pose'"),
    ("apart_world.yaml", "pyrobosim",
     r"apart_world.yaml:10: hallway west_room-far_room: the rooms neither touch nor face each other"),
])
def test_samples_that_are_not_maps_give_one_line_naming_the_element(name, fmt, message):
    with pytest.raises(MapFormatError) as info:
        import_map(DATA / name, fmt)
    text = str(info.value)
    assert "\n" not in text and re.search(message, text), text


@pytest.mark.parametrize("text, message", [
    ("{", r"x.geojson:1: not JSON"),
    ('{"type": "Feature"}', r"x.geojson: a Nav2 route graph is a GeoJSON FeatureCollection"),
    ('{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Point", '
     '"coordinates": [0, 0]}, "properties": {"id": 1.5}}]}', r"feature 0: properties.id must be an integer"),
    ('{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Point", '
     '"coordinates": [0, 0]}, "properties": {"id": 1, "frame": "utm"}}]}', r"frame 'utm' is not 'map'"),
    ('{"type": "FeatureCollection", "features": [' + ", ".join(
        '{"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}, "properties": {"id": 3}}'
        for _ in range(2)) + "]}", r"feature 1: id 3 is also the id of feature 0"),
])
def test_nav2_structural_errors_are_one_line(text, message):
    with pytest.raises(MapFormatError, match=message):
        import_text(text, "nav2-route", source="x.geojson")


def test_a_tmap2_missing_a_required_key_is_refused():
    with pytest.raises(MapFormatError, match=r"t.tmap2: missing key 'pointset' \(a tmap2 has meta"):
        import_text("meta: {}\nname: a\nmetric_map: m\nnodes: []\n", "tmap2", source="t.tmap2")


def test_an_imported_area_type_is_validated_like_a_map_file():
    data = tmap2.export_map(load_map(MAPS[0]))
    data["nodes"][0]["node"]["properties"]["tacnav"]["type"] = "hall"
    with pytest.raises(MapFormatError, match=r"^t.tmap2:\d+: node reception: unknown node type 'hall'"):
        import_text(yaml.safe_dump(data, sort_keys=False), "tmap2", source="t.tmap2")


def test_an_unknown_format_is_refused_by_name(irst_map):
    with pytest.raises(ValueError, match=r"unknown map format 'osm' \(known: nav2-route, tmap2, pyrobosim\)"):
        export_text(irst_map, "osm")


# -- every problem of a map file ---------------------------------------------------------------


def test_map_problems_lists_every_problem_of_nodes_arcs_and_keys():
    text = """\
name: many
colour: red
learning_rate: 2
nodes:
  a: {type: room, x: 0, y: 0, size: [2, 2], objects: [pc]}
  b: {type: hall, x: 2, y: 0, size: [2, 2]}
  c: {type: corridor, x: 0, y: 2, size: [2, 2], objects: [pc]}
  d: {type: corridor, x: 2, y: 2, size: [2, 0]}
arcs:
  - {from: a, to: c, type: open}
  - {from: a, to: zz, type: open}
  - {from: a, to: c, type: window}
  - {from: c, to: a, type: open}
  - {from: a, to: b, type: open}
  - {from: a}
"""
    data = load_text(text, "many.yaml", duplicates="keep")
    problems = map_problems(data, "many.yaml")
    assert problems == [
        "many.yaml:2: unknown top-level key 'colour' (known: arcs, crowding_expiry, learning_rate, name, nodes)",
        "many.yaml:3: learning_rate must be in (0, 1], not 2",
        "many.yaml:6: node b: unknown node type 'hall' (known: corridor, open_space, room, cross)",
        "many.yaml:8: node d: size dy must be positive, not 0",
        "many.yaml:7: node c: object 'pc' is already in node a",
        "many.yaml:11: arc a-zz: node 'zz' does not exist",
        "many.yaml:12: arc a-c: unknown arc type 'window' (known: open, door)",
        "many.yaml:15: arc 6: missing key 'to'",
        "many.yaml:13: arc c-a: duplicate arc (already declared at line 10)",
    ]


def test_map_problems_of_a_valid_map_is_empty():
    assert map_problems(load_text(MAPS[0].read_text(), str(MAPS[0]), duplicates="keep"), str(MAPS[0])) == []


@pytest.mark.parametrize("text, message", [
    ('{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Point", '
     '"coordinates": [1' + "0" * 400 + ', 0]}, "properties": {"id": 0}}]}', r"feature 0 \(node 0\): x must be a number"),
    ('{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Point", '
     '"coordinates": [0, 0]}, "properties": {"id": 1' + "0" * 5000 + '}}]}', r"not JSON tacnav reads: Exceeds the limit"),
    ("[" * 100_000 + "]" * 100_000, r"not JSON: nested too deep"),
    ('{"type": "FeatureCollection", "features": [null]}', r"feature 0: a feature is a mapping with a geometry"),
])
def test_hostile_route_graphs_get_one_line_not_a_traceback(text, message):
    with pytest.raises(MapFormatError, match=message):
        import_text(text, "nav2-route", source="h.geojson")


@pytest.mark.parametrize("text, message", [
    ("rooms: [{name: a, footprint: {type: circle, radius: 1}}]\n",
     r"h_world.yaml:1: room 'a': footprint type 'circle' is not read \(known: box, polygon\)"),
    ("rooms: [{name: a, footprint: {type: box, dims: [1, 1]}, pose: {position: {x: 0, y: 0}, "
     "rotation_eul: {yaw: 0.3}}}]\n", r"room 'a': turned by 17.1887 degrees; a tacnav area is an axis-aligned"),
    ("rooms: [{name: a, footprint: {type: box, dims: [1, 1]}}]\nhallways: [{room_start: a, room_end: b, width: 1}]\n",
     r"h_world.yaml:2: hallways\[0\]: room_end 'b' is not a room of the world"),
    ("rooms: [{name: a, footprint: {type: box, dims: [1, 1]}}]\nlocations: [{name: t, parent: kitchen}]\n",
     r"location 't': parent 'kitchen' is not a room of the world"),
])
def test_bad_pyrobosim_worlds_get_one_line_naming_the_room_or_hallway(text, message):
    with pytest.raises(MapFormatError, match=message):
        import_text(text, "pyrobosim", source="h_world.yaml")


def test_map_problems_when_nodes_is_not_a_mapping_names_its_line_and_the_other_keys():
    data = load_text("name: Bad Name\nnodes: [a, b]\narcs: []\n", "n.yaml", duplicates="keep")
    assert map_problems(data, "n.yaml") == [
        "n.yaml:1: map name 'Bad Name' is not an identifier",
        "n.yaml:2: nodes: must be a non-empty mapping of node id to attributes",
    ]


def test_map_problems_an_arc_to_a_node_named_like_the_checks_stub_is_still_missing():
    data = load_text("name: s\nnodes:\n  a: {type: room, x: 0, y: 0, size: [2, 2]}\n  b: {type: hall, x: 2, y: 0, "
                     "size: [2, 2]}\narcs:\n  - {from: stub0, to: stub1, type: open}\n", "s.yaml", duplicates="keep")
    problems = map_problems(data, "s.yaml")
    assert problems[1] == "s.yaml:6: arc stub0-stub1: node 'stub0' does not exist"

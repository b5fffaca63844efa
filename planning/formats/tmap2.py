"""LCAS topological navigation maps (tmap2 YAML): a map written as a tmap2, and a tmap2 read as a map.

A tmap2 (LCAS ``topological_navigation``'s ``tmap-schema.yaml``) holds ``meta``
(``last_updated``), ``name``, ``metric_map``, ``pointset`` and ``nodes``: a list
of ``{meta: {map, node, pointset}, node: {name, parent_frame, pose: {position,
orientation}, properties, verts: [{x, y}], edges: [{edge_id: "A_B", node, action,
fail_policy, ...}]}}``. Edges are directed and listed by the node they leave: a
tacnav arc is two edges, ``A_B`` under A and ``B_A`` under B.

A node's rectangle becomes its ``verts``, its four corners relative to its pose
(the baricenter). What tacnav knows beyond that travels in the schema's free
``properties`` mappings: ``properties.tacnav`` of a node holds its ``type``,
``objects`` and ``landmarks``, of an edge its ``type``, ``width`` and the three
costs; the map's settings are a top-level ``tacnav`` key.

Reading a tmap2 written elsewhere: names that are not identifiers are made ones
(``WayPoint1`` -> ``wayPoint1``); the area is the bounding box of the verts (taken
as they are, not turned by the pose's orientation), so the octagons
``topological_navigation`` draws around its waypoints become squares that rarely
touch, and the map's validation then names the first arc whose areas do not; a
node without ``properties.tacnav.type`` gets one from its number of neighbours, an
edge without ``properties.tacnav`` is an open arc with the default costs; the two
directions of an edge make one arc (a one-way edge becomes two-way).

Examples
--------
>>> from planning.map import load_map
>>> t = export_map(load_map("scenarios/maps/irst.yaml"))
>>> t["nodes"][1]["node"]["verts"]
[{'x': 1.0, 'y': 3.5}, {'x': -1.0, 'y': 3.5}, {'x': -1.0, 'y': -3.5}, {'x': 1.0, 'y': -3.5}]
>>> [e["edge_id"] for e in t["nodes"][1]["node"]["edges"]]
['west_s_reception', 'west_s_x_wc', 'west_s_office_w1']
"""

from __future__ import annotations

import yaml

from ..yamlio import shown
from .common import Draft, arc_entry, arc_metadata, default_type, fail, identifier, number

__all__ = ["NAME", "SUFFIX", "export_map", "export_text", "import_data"]

NAME = "tmap2"
SUFFIX = ".tmap2"
#: ``meta.last_updated`` of a written map (the schema's pattern; a fixed time keeps exports reproducible).
LAST_UPDATED = "1970-01-01_00-00-00"
_GOAL = {"target_pose": {"header": {"frame_id": "$node.parent_frame"}, "pose": "$node.pose"}}


def export_map(m) -> dict:
    """The map as a tmap2 mapping; see the module docstring."""
    g = m.graph
    nodes = []
    for nid, a in g.nodes(data=True):
        hx, hy = a["size"][0] / 2, a["size"][1] / 2
        edges = []
        for other in g.adj[nid]:
            edges.append({
                "edge_id": f"{nid}_{other}",
                "node": other,
                "action": "NavigateToPose",
                "action_type": "geometry_msgs/PoseStamped",
                "fail_policy": "fail",
                "fluid_navigation": True,
                "goal": _GOAL,
                "recovery_behaviours_config": "",
                "restrictions_planning": "True",
                "restrictions_runtime": "True",
                "config": [],
                "properties": {"tacnav": arc_metadata(m, nid, other)},
            })
        nodes.append({
            "meta": {"map": m.name, "node": nid, "pointset": m.name},
            "node": {
                "name": nid,
                "parent_frame": "map",
                "pose": {"position": {"x": a["x"], "y": a["y"], "z": 0.0},
                         "orientation": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}},
                "properties": {"xy_goal_tolerance": 0.3, "yaw_goal_tolerance": 0.1,
                               "tacnav": {"type": a["type"], "objects": list(a["objects"]),
                                          "landmarks": list(a["landmarks"])}},
                "restrictions_planning": "True",
                "restrictions_runtime": "True",
                "localise_by_topic": "",
                "verts": [{"x": hx, "y": hy}, {"x": -hx, "y": hy}, {"x": -hx, "y": -hy}, {"x": hx, "y": -hy}],
                "edges": edges,
            },
        })
    return {
        "meta": {"last_updated": LAST_UPDATED},
        "name": m.name,
        "metric_map": m.name,
        "pointset": m.name,
        "transformation": {"parent": "map", "child": "topo_map",
                           "rotation": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0},
                           "translation": {"x": 0.0, "y": 0.0, "z": 0.0}},
        "tacnav": {"crowding_expiry": m.crowding_expiry, "learning_rate": m.learning_rate},
        "nodes": nodes,
    }


class _Dumper(yaml.SafeDumper):
    def ignore_aliases(self, data):  # the shared goal written out each time, as the samples do
        return True


def export_text(m) -> str:
    """:func:`export_map` as YAML text."""
    return yaml.dump(export_map(m), Dumper=_Dumper, sort_keys=False, default_flow_style=False)


def _line(mapping, fallback=None):
    return getattr(mapping, "line", None) or fallback


def _get(source, mapping, key, where, kind, line):
    value = mapping.get(key)
    if not isinstance(value, kind):
        what = {str: "a string", list: "a list", dict: "a mapping"}[kind]
        if value is None:
            fail(source, f"{where}: missing key {shown(key)} ({what})", line)
        fail(source, f"{where}: {key} must be {what}, not {shown(value)}", line)
    return value


def import_data(data, source: str, *, name: str) -> Draft:
    """Read a parsed tmap2 (from :func:`planning.yamlio.load_yaml`) into a
    :class:`~planning.formats.common.Draft` (not yet validated); structural errors are one line
    naming the file, line and node: ``FILE:12: node 'WayPoint1': pose.position.x must be a number ...``.
    """
    if not isinstance(data, dict):
        fail(source, "a tmap2 is a mapping with meta, metric_map, name, nodes, pointset")
    for key in ("meta", "metric_map", "name", "nodes", "pointset"):
        if key not in data:
            fail(source, f"missing key {shown(key)} (a tmap2 has meta, metric_map, name, nodes, pointset)")
    tname = _get(source, data, "name", "tmap2", str, _line(data))
    items = _get(source, data, "nodes", "tmap2", list, _line(data))
    draft = Draft(source, identifier(tname) if tname else name)
    settings = data.get("tacnav")
    if isinstance(settings, dict):
        draft.settings = {k: settings[k] for k in ("crowding_expiry", "learning_rate") if k in settings}
    read = []
    for i, item in enumerate(items):
        line = _line(item, _line(data))
        if not isinstance(item, dict):
            fail(source, f"nodes[{i}]: must be a mapping with meta and node, not {shown(item)}", line)
        node = _get(source, item, "node", f"nodes[{i}]", dict, line)
        line = _line(node, line)
        foreign = _get(source, node, "name", f"nodes[{i}].node", str, line)
        where = f"node {shown(foreign)}"
        _get(source, node, "parent_frame", where, str, line)
        edges = _get(source, node, "edges", where, list, line)
        pose = _get(source, node, "pose", where, dict, line)
        position = _get(source, pose, "position", f"{where}: pose", dict, _line(pose, line))
        x = number(source, f"{where}: pose.position.x", position.get("x"), _line(position, line))
        y = number(source, f"{where}: pose.position.y", position.get("y"), _line(position, line))
        verts = node.get("verts")
        if not isinstance(verts, list) or len(verts) < 3:
            fail(source, f"{where}: verts must list at least 3 points {{x, y}} (the area), not {shown(verts)}", line)
        xs, ys = [], []
        for k, v in enumerate(verts):
            if not isinstance(v, dict):
                fail(source, f"{where}: verts[{k}] must be {{x, y}}, not {shown(v)}", _line(v, line))
            xs.append(number(source, f"{where}: verts[{k}].x", v.get("x"), _line(v, line)))
            ys.append(number(source, f"{where}: verts[{k}].y", v.get("y"), _line(v, line)))
        props = node.get("properties") if isinstance(node.get("properties"), dict) else {}
        extra = props.get("tacnav") if isinstance(props.get("tacnav"), dict) else {}
        nid = draft.node_id(foreign, line)
        attrs = {"x": x + (max(xs) + min(xs)) / 2, "y": y + (max(ys) + min(ys)) / 2,
                 "size": [max(xs) - min(xs), max(ys) - min(ys)]}
        for key in ("type", "objects", "landmarks"):
            if key in extra and (key == "type" or extra[key]):
                attrs[key] = extra[key]
        read.append((nid, attrs, line))
        for k, e in enumerate(edges):
            eline = _line(e, line)
            if not isinstance(e, dict):
                fail(source, f"{where}: edges[{k}] must be a mapping with edge_id and node, not {shown(e)}", eline)
            eid = _get(source, e, "edge_id", f"{where}: edges[{k}]", str, eline)
            target = _get(source, e, "node", f"{where}: edge {eid}", str, eline)
            eprops = e.get("properties") if isinstance(e.get("properties"), dict) else {}
            draft.add_arc(arc_entry(nid, draft.node_id(target, eline), eprops.get("tacnav")), eline)
    # the two directions of an edge are one arc: keep the first
    seen, arcs = set(), []
    for arc in draft.arcs:
        key = frozenset((arc["from"], arc["to"]))
        if key not in seen:
            seen.add(key)
            arcs.append(arc)
    draft.arcs = arcs
    counts: dict = {}
    for arc in arcs:
        for end in (arc["from"], arc["to"]):
            counts[end] = counts.get(end, 0) + 1
    for nid, attrs, line in read:
        attrs = {"type": attrs.pop("type", default_type(counts.get(nid, 0))), **attrs}
        draft.add_node(nid, attrs, line)
    return draft

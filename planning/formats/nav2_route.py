"""Nav2 Route Server graphs (GeoJSON): a map written as a route graph, and a route graph read as a map.

A route graph is a GeoJSON ``FeatureCollection``. Each node is a ``Point`` feature
with ``properties {id: int, frame: "map", metadata: {...}}`` and coordinates
``[x, y]``; each edge is a ``MultiLineString`` (or ``LineString``) feature with
``properties {id, startid, endid, cost, metadata: {...}}``; ids are integers,
unique across nodes and edges. Edges are directed: a tacnav arc is written as two
edges, one each way, whose line runs from one baricenter through the middle of
the passage to the other.

What tacnav knows beyond the graph travels in the metadata: a node's ``name``,
``type``, ``size``, ``objects`` and ``landmarks``; an edge's ``type``, ``width``
and the three costs ``geometric``, ``navigation``, ``crowding`` (``cost`` is the
navigation cost). The map's name is the collection's ``name``, its settings a
foreign member ``tacnav: {crowding_expiry, learning_rate}``.

Reading a graph written elsewhere: a node without ``metadata.name`` is named
``n<id>``; without ``metadata.size`` its area is a square as wide as the distance
to its nearest neighbour in the graph (so that the areas of an axis-aligned grid
touch; any other layout is refused by the map's validation, naming the arc);
without ``metadata.type`` a dead end is a room, two neighbours a corridor, more a
cross; an edge without ``metadata.type`` is an open arc, and its positive
``cost`` is the arc's navigation cost. The two directions of an edge make one
arc (a one-way edge becomes a two-way arc); features that are neither points nor
lines are ignored, as Nav2 ignores them.

Examples
--------
>>> from planning.map import load_map
>>> g = export_map(load_map("scenarios/maps/irst.yaml"))
>>> g["type"], len(g["features"])
('FeatureCollection', 54)
>>> g["features"][0]["properties"]["metadata"]["name"], g["features"][18]["properties"]["startid"]
('reception', 0)
"""

from __future__ import annotations

import json
import math

from ..yamlio import MAX_BYTES, shown
from .common import Draft, arc_entry, arc_metadata, default_type, fail, node_metadata, number

__all__ = ["NAME", "SUFFIX", "export_map", "export_text", "import_text"]

NAME = "nav2-route"
SUFFIX = ".geojson"


def export_map(m) -> dict:
    """The map as a Nav2 route graph (a GeoJSON mapping); see the module docstring."""
    g = m.graph
    ids = {nid: i for i, nid in enumerate(g.nodes)}
    features = []
    for nid, a in g.nodes(data=True):
        features.append({
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": [a["x"], a["y"]]},
            "properties": {"id": ids[nid], "frame": "map", "metadata": node_metadata(m, nid)},
        })
    next_id = len(ids)
    for u, v, e in g.edges(data=True):
        (x1, y1), (x2, y2) = e["passage"]
        middle = [(x1 + x2) / 2, (y1 + y2) / 2]
        for s, t in ((u, v), (v, u)):
            line = [[g.nodes[s]["x"], g.nodes[s]["y"]], middle, [g.nodes[t]["x"], g.nodes[t]["y"]]]
            features.append({
                "type": "Feature",
                "geometry": {"type": "MultiLineString", "coordinates": [line]},
                "properties": {"id": next_id, "startid": ids[s], "endid": ids[t], "cost": e["navigation"],
                               "overridable": True, "metadata": {"from": s, "to": t, **arc_metadata(m, s, t)}},
            })
            next_id += 1
    return {
        "type": "FeatureCollection",
        "name": m.name,
        "tacnav": {"crowding_expiry": m.crowding_expiry, "learning_rate": m.learning_rate},
        "features": features,
    }


def export_text(m) -> str:
    """:func:`export_map` as JSON text."""
    return json.dumps(export_map(m), indent=2) + "\n"


def _int_id(source, where, value):
    if isinstance(value, bool) or not isinstance(value, int):
        fail(source, f"{where} must be an integer, not {shown(value)}")
    return value


def import_text(text: str, source: str, *, name: str) -> Draft:
    """Read a route graph's JSON text into a :class:`~planning.formats.common.Draft` (not yet validated).

    Structural errors are one line naming the feature: ``FILE: feature 3 (node 7): coordinates must be
    [x, y], not [1]``.
    """
    if len(text) > MAX_BYTES:
        fail(source, f"the file is longer than {MAX_BYTES} characters")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        fail(source, f"not JSON: {exc.msg} (column {exc.colno})", exc.lineno)
    except RecursionError:
        fail(source, "not JSON: nested too deep")
    except ValueError as exc:  # an integer of more than 4300 digits
        fail(source, f"not JSON tacnav reads: {str(exc).split(';')[0]}")
    if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
        fail(source, "a Nav2 route graph is a GeoJSON FeatureCollection (\"type\": \"FeatureCollection\")")
    features = data.get("features")
    if not isinstance(features, list):
        fail(source, f"features must be a list, not {shown(features)}")
    graph_name = data.get("name")
    draft = Draft(source, name if not isinstance(graph_name, str) or graph_name == "graph" else graph_name)
    if graph_name not in (None, "graph") and not isinstance(graph_name, str):
        fail(source, f"name must be a string, not {shown(graph_name)}")
    settings = data.get("tacnav")
    if isinstance(settings, dict):
        draft.settings = {k: settings[k] for k in ("crowding_expiry", "learning_rate") if k in settings}
    points, edges, used = {}, [], {}
    for i, f in enumerate(features):
        where = f"feature {i}"
        if not isinstance(f, dict) or not isinstance(f.get("geometry"), dict):
            fail(source, f"{where}: a feature is a mapping with a geometry, not {shown(f)}")
        props = f.get("properties")
        if not isinstance(props, dict):
            fail(source, f"{where}: properties must be a mapping, not {shown(props)}")
        kind = f["geometry"].get("type")
        if kind not in ("Point", "MultiLineString", "LineString"):
            draft.notes.append(f"{where}: a {shown(kind)} feature, not a node or an edge: left out")
            continue
        fid = _int_id(source, f"{where}: properties.id", props.get("id"))
        if fid in used:
            fail(source, f"{where}: id {fid} is also the id of feature {used[fid]} "
                         "(ids are unique across nodes and edges)")
        used[fid] = i
        if kind == "Point":
            where = f"{where} (node {fid})"
            xy = f["geometry"].get("coordinates")
            if not isinstance(xy, list) or len(xy) < 2:
                fail(source, f"{where}: coordinates must be [x, y], not {shown(xy)}")
            frame = props.get("frame", "map")
            if frame != "map":
                fail(source, f"{where}: frame {shown(frame)} is not 'map' (a tacnav map has one metric frame)")
            meta = props.get("metadata") if isinstance(props.get("metadata"), dict) else {}
            points[fid] = (where, number(source, f"{where}: x", xy[0]), number(source, f"{where}: y", xy[1]), meta)
        else:
            where = f"{where} (edge {fid})"
            ends = [_int_id(source, f"{where}: properties.{k}", props.get(k)) for k in ("startid", "endid")]
            edges.append((where, ends, props))
    names = {}
    for fid, (where, x, y, meta) in points.items():
        foreign = meta.get("name", f"n{fid}")
        if not isinstance(foreign, str):
            fail(source, f"{where}: metadata.name must be a string, not {shown(foreign)}")
        names[fid] = draft.node_id(foreign)
    pairs: dict[frozenset, int] = {}
    directed = {(s, t) for _, (s, t), _ in edges}
    for where, (s, t), _ in edges:
        if (t, s) not in directed:
            draft.notes.append(f"{where}: one way, from node {s} to node {t}: the arc is two-way")
    nearest = {fid: math.inf for fid in points}
    for where, (s, t), props in edges:
        for end in (s, t):
            if end not in points:
                fail(source, f"{where}: {'startid' if end == s else 'endid'} {end} is no node's id")
        if s == t:
            fail(source, f"{where}: an edge from node {s} to itself")
        _, xs, ys, _ = points[s]
        _, xt, yt, _ = points[t]
        d = math.hypot(xs - xt, ys - yt)
        nearest[s], nearest[t] = min(nearest[s], d), min(nearest[t], d)
        key = frozenset((s, t))
        meta = props.get("metadata") if isinstance(props.get("metadata"), dict) else {}
        cost = props.get("cost")
        if "navigation" not in meta and isinstance(cost, (int, float)) and not isinstance(cost, bool) and cost > 0:
            meta = {**meta, "navigation": cost}
        if key in pairs:
            arc = draft.arcs[pairs[key]]
            given = arc.get("costs", {}).get("navigation")
            if "navigation" in meta and isinstance(given, (int, float)) and isinstance(meta["navigation"], (int, float)) \
                    and meta["navigation"] > given:
                arc["costs"]["navigation"] = meta["navigation"]  # the dearer direction
            continue
        pairs[key] = len(draft.arcs)
        draft.add_arc(arc_entry(names[s], names[t], meta))
    degree = {fid: 0 for fid in points}
    for key in pairs:
        for fid in key:
            degree[fid] += 1
    for fid, (where, x, y, meta) in points.items():
        node = {"type": meta.get("type", default_type(degree[fid])), "x": x, "y": y}
        size = meta.get("size")
        if size is None:
            side = nearest[fid] if math.isfinite(nearest[fid]) and nearest[fid] > 0 else 1.0
            size = [side, side]
        node["size"] = size
        for key in ("objects", "landmarks"):
            if meta.get(key):
                node[key] = meta[key]
        draft.add_node(names[fid], node)
    return draft

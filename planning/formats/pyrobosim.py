"""pyrobosim worlds (YAML): a map written as a world, and a world read as a map.

A pyrobosim world file (its ``world_schema``) holds ``params`` (``name``),
``rooms`` (``name``, ``footprint: {type: box, dims: [dx, dy]}`` or ``{type:
polygon, coords: [[x, y], ...]}``, ``pose: {position: {x, y}}``), ``hallways``
(``room_start``, ``room_end``, ``width``, ``conn_method``), ``locations``
(``name``, ``category``, ``parent``: a room) and ``objects`` (``category``,
``name``, ``parent``: a location).

Written: every area is a room (a box of its size posed at its baricenter),
every arc a hallway between its two rooms, as wide as the passage (a door's
width, an open arc's shared boundary), every object a location of category
``table`` in its area (pyrobosim places it). pyrobosim has no word for area
types, landmarks, door or open arcs, nor costs: they travel in a top-level
``tacnav`` key that pyrobosim does not read (``nodes: {id: {type, landmarks}}``,
``arcs: {"a-b": {type, width, geometric, navigation, crowding}}``, the settings).

Read: a room's area is its box (``dims`` about ``offset``, posed by ``pose``; a
rotation by a multiple of 90 degrees turns the box, any other is refused), or the
bounding box of its polygon; a room without a name is ``room<i>``. A hallway
between rooms that touch is an arc (from ``tacnav`` when it has one, else a door
of the hallway's width, or an open arc if the hallway is as wide as the shared
boundary); between rooms that face each other across a straight gap it becomes a
corridor area ``hall_<a>_<b>`` of the hallway's width spanning the gap, with a
door of that width at each end; any other hallway is refused, naming it. Its
``conn_method`` and points are not read. A location is an object of its room; an
object is an object of its location's room (named by its ``name``, else its
category and a number); an object whose parent is a choice is left out, with a note.

Examples
--------
>>> from planning.map import load_map
>>> w = export_map(load_map("scenarios/maps/irst.yaml"))
>>> w["rooms"][0]["footprint"], w["rooms"][0]["pose"]
({'type': 'box', 'dims': [8.0, 6.0]}, {'position': {'x': 0.0, 'y': 0.0}})
>>> w["hallways"][0]
{'room_start': 'reception', 'room_end': 'west_s', 'width': 2.0, 'conn_method': 'auto', 'is_open': True, 'is_locked': False}
"""

from __future__ import annotations

import math

import yaml

from ..map import rect, shared_boundary
from ..yamlio import shown
from .common import Draft, arc_entry, arc_metadata, fail, identifier, number

__all__ = ["NAME", "SUFFIX", "export_map", "export_text", "import_data"]

NAME = "pyrobosim"
SUFFIX = ".yaml"
_EPS = 1e-6


def export_map(m) -> dict:
    """The map as a pyrobosim world mapping; see the module docstring."""
    g = m.graph
    rooms, hallways, locations = [], [], []
    for nid, a in g.nodes(data=True):
        rooms.append({"name": nid, "footprint": {"type": "box", "dims": list(a["size"])},
                      "pose": {"position": {"x": a["x"], "y": a["y"]}},
                      "nav_poses": [{"position": {"x": a["x"], "y": a["y"]}}]})
        for obj in a["objects"]:
            locations.append({"name": obj, "category": "table", "parent": nid, "is_open": True, "is_locked": False})
    arcs = {}
    for u, v, e in g.edges(data=True):
        hallways.append({"room_start": u, "room_end": v, "width": e["width"], "conn_method": "auto",
                         "is_open": True, "is_locked": False})
        arcs[f"{u}-{v}"] = arc_metadata(m, u, v)
    return {
        "params": {"name": m.name},
        "metadata": {"locations": "$DATA/example_location_data.yaml", "objects": "$DATA/example_object_data.yaml"},
        "rooms": rooms,
        "hallways": hallways,
        "locations": locations,
        "tacnav": {
            "crowding_expiry": m.crowding_expiry,
            "learning_rate": m.learning_rate,
            "nodes": {nid: {"type": a["type"], "landmarks": list(a["landmarks"])} for nid, a in g.nodes(data=True)},
            "arcs": arcs,
        },
    }


def export_text(m) -> str:
    """:func:`export_map` as YAML text."""
    return yaml.safe_dump(export_map(m), sort_keys=False, default_flow_style=None)


def _line(mapping, fallback=None):
    return getattr(mapping, "line", None) or fallback


def _pose(source, where, pose, line):
    """(x, y, yaw in radians) of a pyrobosim pose: a mapping, or a list [x, y, z, yaw]."""
    if pose is None:
        return None
    if isinstance(pose, list):
        vals = [number(source, f"{where}: pose[{i}]", v, line) for i, v in enumerate(pose)]
        if len(vals) < 2:
            fail(source, f"{where}: pose must be [x, y, ...], not {shown(pose)}", line)
        return vals[0], vals[1], vals[3] if len(vals) > 3 else 0.0
    if not isinstance(pose, dict):
        fail(source, f"{where}: pose must be a mapping with position, not {shown(pose)}", line)
    pos = pose.get("position", {})
    if not isinstance(pos, dict):
        fail(source, f"{where}: pose.position must be {{x, y}}, not {shown(pos)}", line)
    x = number(source, f"{where}: pose.position.x", pos.get("x", 0.0), line)
    y = number(source, f"{where}: pose.position.y", pos.get("y", 0.0), line)
    yaw = 0.0
    if isinstance(pose.get("rotation_eul"), dict):
        r = pose["rotation_eul"]
        yaw = number(source, f"{where}: pose.rotation_eul.yaw", r.get("yaw", 0.0), line)
        if r.get("angle_units") == "degrees":
            yaw = math.radians(yaw)
    elif isinstance(pose.get("rotation_quat"), dict):
        q = pose["rotation_quat"]
        w = number(source, f"{where}: pose.rotation_quat.w", q.get("w", 1.0), line)
        z = number(source, f"{where}: pose.rotation_quat.z", q.get("z", 0.0), line)
        yaw = 2 * math.atan2(z, w)
    if pose.get("relative_to") is not None:
        fail(source, f"{where}: a pose relative_to another entity is not read; give it in the world frame", line)
    return x, y, yaw


def _room_box(source, where, room, line):
    """The room's axis-aligned rectangle (xmin, ymin, xmax, ymax)."""
    fp = room.get("footprint")
    if not isinstance(fp, dict):
        fail(source, f"{where}: footprint must be a mapping with a type (box or polygon), not {shown(fp)}", line)
    pose = _pose(source, where, room.get("pose"), line)
    x, y, yaw = pose if pose else (0.0, 0.0, 0.0)
    kind = fp.get("type")
    offset = fp.get("offset", [0.0, 0.0])
    if not isinstance(offset, list) or len(offset) < 2:
        fail(source, f"{where}: footprint.offset must be [x, y], not {shown(offset)}", line)
    ox, oy = (number(source, f"{where}: footprint.offset", v, line) for v in offset[:2])
    if kind == "box":
        dims = fp.get("dims")
        if not isinstance(dims, list) or len(dims) < 2:
            fail(source, f"{where}: footprint.dims must be [dx, dy], not {shown(dims)}", line)
        dx, dy = (number(source, f"{where}: footprint.dims", v, line) for v in dims[:2])
        corners = [(ox + sx * dx / 2, oy + sy * dy / 2) for sx in (-1, 1) for sy in (-1, 1)]
    elif kind == "polygon":
        coords = fp.get("coords")
        if not isinstance(coords, list) or len(coords) < 3 or not all(isinstance(c, list) and len(c) >= 2
                                                                         for c in coords):
            fail(source, f"{where}: footprint.coords must list at least 3 points [x, y], not {shown(coords)}", line)
        corners = [(ox + number(source, f"{where}: footprint.coords", c[0], line),
                    oy + number(source, f"{where}: footprint.coords", c[1], line)) for c in coords]
        if pose is None:  # pyrobosim: without a pose the polygon is where it is written
            x = y = yaw = 0.0
    else:
        fail(source, f"{where}: footprint type {shown(kind)} is not read (known: box, polygon)", line)
    if abs(math.sin(2 * yaw)) > _EPS:
        fail(source, f"{where}: turned by {math.degrees(yaw):g} degrees; a tacnav area is an axis-aligned rectangle",
             line)
    c, s = round(math.cos(yaw)), round(math.sin(yaw))
    pts = [(x + c * px - s * py, y + s * px + c * py) for px, py in corners]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return min(xs), min(ys), max(xs), max(ys)


def _facing(ra, rb, width):
    """The corridor (xmin, ymin, xmax, ymax) of ``width`` across the straight gap between two
    rectangles that face each other, or None."""
    ax0, ay0, ax1, ay1 = ra
    bx0, by0, bx1, by1 = rb
    for horizontal in (False, True):
        lo, hi = max(ax0, bx0), min(ax1, bx1)  # overlap along x: a vertical gap
        g0, g1 = (ay1, by0) if ay1 < by0 else (by1, ay0)
        if horizontal:
            lo, hi = max(ay0, by0), min(ay1, by1)
            g0, g1 = (ax1, bx0) if ax1 < bx0 else (bx1, ax0)
        if hi - lo + _EPS >= width and g1 - g0 > _EPS:
            mid = (lo + hi) / 2
            if horizontal:
                return (g0, mid - width / 2, g1, mid + width / 2)
            return (mid - width / 2, g0, mid + width / 2, g1)
    return None


def _centred(box):
    x0, y0, x1, y1 = box
    return {"x": (x0 + x1) / 2, "y": (y0 + y1) / 2, "size": [x1 - x0, y1 - y0]}


def import_data(data, source: str, *, name: str) -> Draft:
    """Read a parsed pyrobosim world into a :class:`~planning.formats.common.Draft` (not yet
    validated); structural errors are one line naming the file, line and room, hallway or location."""
    if not isinstance(data, dict):
        fail(source, "a pyrobosim world is a mapping with rooms, hallways, locations, objects")
    params = data.get("params") if isinstance(data.get("params"), dict) else {}
    wname = params.get("name")
    draft = Draft(source, identifier(wname) if isinstance(wname, str) and wname else name)
    extra = data.get("tacnav") if isinstance(data.get("tacnav"), dict) else {}
    draft.settings = {k: extra[k] for k in ("crowding_expiry", "learning_rate") if k in extra}
    known_nodes = extra.get("nodes") if isinstance(extra.get("nodes"), dict) else {}
    known_arcs = extra.get("arcs") if isinstance(extra.get("arcs"), dict) else {}
    rooms = data.get("rooms")
    if not isinstance(rooms, list) or not rooms:
        fail(source, f"rooms must be a non-empty list, not {shown(rooms)}", _line(data))
    boxes, lines, objects = {}, {}, {}
    for i, room in enumerate(rooms):
        line = _line(room, _line(data))
        if not isinstance(room, dict):
            fail(source, f"rooms[{i}]: must be a mapping with name and footprint, not {shown(room)}", line)
        foreign = room.get("name", f"room{i}")
        if not isinstance(foreign, str):
            fail(source, f"rooms[{i}]: name must be a string, not {shown(foreign)}", line)
        nid = draft.node_id(foreign, line)
        if nid in boxes:
            fail(source, f"room {shown(foreign)} is given twice (first at line {lines[nid]})", line)
        boxes[nid] = _room_box(source, f"room {shown(foreign)}", room, line)
        lines[nid] = line
        objects[nid] = []
    halls = data.get("hallways") or []
    if not isinstance(halls, list):
        fail(source, f"hallways must be a list, not {shown(halls)}", _line(data))
    extra_nodes = []
    for i, h in enumerate(halls):
        line = _line(h, _line(data))
        if not isinstance(h, dict):
            fail(source, f"hallways[{i}]: must be a mapping with room_start, room_end, width", line)
        ends = []
        for key in ("room_start", "room_end"):
            r = h.get(key)
            if not isinstance(r, str) or identifier(r) not in boxes:
                fail(source, f"hallways[{i}]: {key} {shown(r)} is not a room of the world", line)
            ends.append(identifier(r))
        a, b = ends
        where = f"hallway {a}-{b}"
        width = number(source, f"{where}: width", h.get("width"), line)
        meta = known_arcs.get(f"{a}-{b}", known_arcs.get(f"{b}-{a}"))
        seg = shared_boundary(boxes[a], boxes[b])
        if seg is not None:
            shared = math.dist(*seg)
            kind = "open" if width + _EPS >= shared else "door"
            draft.add_arc(arc_entry(a, b, meta, kind=kind, width=width), line)
            continue
        hall = _facing(boxes[a], boxes[b], width)
        if hall is None:
            fail(source, f"{where}: the rooms neither touch nor face each other across a straight gap "
                         f"at least {width:g} m wide", line)
        hid = identifier(f"hall_{a}_{b}")
        extra_nodes.append((hid, {"type": "corridor", **_centred(hall)}, line))
        draft.add_arc(arc_entry(a, hid, None, kind="door", width=width), line)
        draft.add_arc(arc_entry(hid, b, None, kind="door", width=width), line)
    loc_room = {}
    for i, loc in enumerate(data.get("locations") or []):
        line = _line(loc, _line(data))
        if not isinstance(loc, dict):
            fail(source, f"locations[{i}]: must be a mapping with name, category, parent", line)
        parent = loc.get("parent")
        lname = loc.get("name", f"{loc.get('category', 'location')}{i}")
        if not isinstance(parent, str) or identifier(parent) not in boxes:
            fail(source, f"location {shown(lname)}: parent {shown(parent)} is not a room of the world", line)
        oid = identifier(lname)
        loc_room[lname] = identifier(parent)
        objects[identifier(parent)].append(oid)
    counts: dict = {}
    for i, obj in enumerate(data.get("objects") or []):
        line = _line(obj, _line(data))
        if not isinstance(obj, dict):
            fail(source, f"objects[{i}]: must be a mapping with category and parent", line)
        parent = obj.get("parent")
        if not isinstance(parent, str):
            draft.notes.append(f"object {i} ({shown(obj.get('name', obj.get('category')))}): its parent is a "
                               "choice of locations, left out")
            continue
        if parent not in loc_room:
            fail(source, f"objects[{i}]: parent {shown(parent)} is not a location of the world", line)
        cat = str(obj.get("category", "object"))
        if "name" in obj:
            oname = identifier(obj["name"])
        else:
            counts[cat] = counts.get(cat, 0) + 1
            oname = identifier(f"{cat}{counts[cat]}")
        objects[loc_room[parent]].append(oname)
    for nid, box in boxes.items():
        info = known_nodes.get(nid) if isinstance(known_nodes.get(nid), dict) else {}
        attrs = {"type": info.get("type", "room"), **_centred(box)}
        if objects[nid]:
            attrs["objects"] = objects[nid]
        if info.get("landmarks"):
            attrs["landmarks"] = info["landmarks"]
        draft.add_node(nid, attrs, lines[nid])
    for hid, attrs, line in extra_nodes:
        draft.add_node(hid, attrs, line)
    return draft

"""What the converters share: a loaded map as tacnav's own YAML, the builder of an imported map, names.

An importer reads a foreign file into a :class:`Draft` (nodes and arcs in tacnav's
terms, each remembering the line of the foreign file it came from), and
:meth:`Draft.build` validates it with :func:`planning.map.map_from_dict`, exactly
as a map file is validated: the errors are one line, ``FILE:LINE: node a: ...``,
the line being the foreign file's.
"""

from __future__ import annotations

import math
import re

from ..errors import MapFormatError
from ..map import COST_KINDS, TopoMap, map_from_dict
from ..yamlio import _Located, shown

__all__ = ["map_to_dict", "dump_map_yaml", "identifier", "Draft", "fail", "number", "default_type", "arc_costs",
           "arc_metadata", "node_metadata", "arc_entry"]

_IDENT = re.compile(r"^[a-z][a-zA-Z0-9_]*$")
#: Costs equal to their defaults within this are left out of a written map.
_SAME = 1e-9


def fail(source, message, line=None):
    """Raise :class:`MapFormatError` ``source[:line]: message``."""
    raise MapFormatError(f"{source}:{line}: {message}" if line else f"{source}: {message}")


def number(source, where, value, line=None) -> float:
    """A finite number (not a boolean), as a float; else a one-line error naming ``where``."""
    try:
        ok = not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)
    except OverflowError:  # an int too large for a float
        ok = False
    if not ok:
        fail(source, f"{where} must be a number, not {shown(value)}", line)
    return float(value)


def map_to_dict(m: TopoMap) -> dict:
    """The map as the mapping of its YAML file (``docs/map-format.md``): what was loaded, no records.

    Costs equal to their defaults (geometric: the distance between the
    baricenters; navigation: the geometric cost; crowding: 0) are left out, and a
    door's width is always written.

    >>> from planning.map import load_map
    >>> d = map_to_dict(load_map("scenarios/maps/irst.yaml"))
    >>> d["nodes"]["printer_room"]
    {'type': 'room', 'x': -3.0, 'y': 22.0, 'size': [4.0, 4.0], 'objects': ['printer_ux']}
    >>> [a for a in d["arcs"] if "costs" in a][0]
    {'from': 'x_wc', 'to': 'central', 'type': 'open', 'costs': {'crowding': 1.0}}
    """
    g = m.graph
    nodes = {}
    for nid, a in g.nodes(data=True):
        node = {"type": a["type"], "x": a["x"], "y": a["y"], "size": list(a["size"])}
        if a["objects"]:
            node["objects"] = list(a["objects"])
        if a["landmarks"]:
            node["landmarks"] = list(a["landmarks"])
        nodes[nid] = node
    arcs = []
    for u, v, e in g.edges(data=True):
        arc = {"from": u, "to": v, "type": e["type"]}
        if e["type"] == "door":
            arc["width"] = e["width"]
        costs = {}
        distance = math.hypot(g.nodes[u]["x"] - g.nodes[v]["x"], g.nodes[u]["y"] - g.nodes[v]["y"])
        if abs(e["geometric"] - distance) > _SAME:
            costs["geometric"] = e["geometric"]
        if abs(e["navigation"] - e["geometric"]) > _SAME:
            costs["navigation"] = e["navigation"]
        if e["prior_crowding"]:
            costs["crowding"] = e["prior_crowding"]
        if costs:
            arc["costs"] = costs
        arcs.append(arc)
    out = {"name": m.name}
    if m.crowding_expiry != 120.0:
        out["crowding_expiry"] = m.crowding_expiry
    if m.learning_rate != 0.5:
        out["learning_rate"] = m.learning_rate
    out["nodes"] = nodes
    out["arcs"] = arcs
    return out


def node_metadata(m: TopoMap, nid: str) -> dict:
    """What tacnav knows of a node beyond its position: name, type, size, objects, landmarks."""
    a = m.graph.nodes[nid]
    return {"name": nid, "type": a["type"], "size": list(a["size"]), "objects": list(a["objects"]),
            "landmarks": list(a["landmarks"])}


def arc_metadata(m: TopoMap, u: str, v: str) -> dict:
    """What tacnav knows of an arc: its type, width (the door's; an open arc's shared boundary) and three costs."""
    e = m.graph.edges[u, v]
    return {"type": e["type"], "width": e["width"], "geometric": e["geometric"], "navigation": e["navigation"],
            "crowding": e["prior_crowding"]}


def _scalar(v) -> str:
    if isinstance(v, bool) or v is None:
        raise TypeError(f"not a map value: {v!r}")
    if isinstance(v, float):
        return repr(v)  # 1e-05 reads back as a number (YAML 1.2 floats, planning.yamlio)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str) and _IDENT.match(v):
        return v
    raise TypeError(f"not a map value: {v!r}")


def _flow(v) -> str:
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_flow(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_flow(x) for x in v) + "]"
    return _scalar(v)


def dump_map_yaml(d: dict, comment: str = "") -> str:
    """A map mapping (:func:`map_to_dict`'s form) as YAML text: one line a node, one line an arc.

    >>> print(dump_map_yaml({"name": "two", "nodes": {"a": {"type": "room", "x": 0.0, "y": 0.0,
    ...     "size": [2.0, 2.0]}}, "arcs": []}), end="")
    name: two
    nodes:
      a: {type: room, x: 0.0, y: 0.0, size: [2.0, 2.0]}
    arcs: []
    """
    lines = [f"# {c}" if c else "#" for c in comment.splitlines()]
    for key, value in d.items():
        if key == "nodes":
            lines.append("nodes:")
            width = max((len(n) for n in value), default=0) + 1
            lines += [f"  {(n + ':').ljust(width)} {_flow(a)}" for n, a in value.items()]
        elif key == "arcs":
            lines.append("arcs:" if value else "arcs: []")
            lines += [f"  - {_flow(a)}" for a in value]
        else:
            lines.append(f"{key}: {_flow(value)}")
    return "\n".join(lines) + "\n"


def identifier(name, used: set | None = None) -> str:
    """A tacnav identifier for a foreign name: kept when it is one, else lowercased first letter,
    other characters as ``_``, ``n_`` before a leading digit or underscore.

    >>> identifier("WayPoint1"), identifier("room-2 east"), identifier("12"), identifier("kitchen")
    ('wayPoint1', 'room_2_east', 'n_12', 'kitchen')
    """
    text = str(name)
    if _IDENT.match(text):
        return text
    text = re.sub(r"[^a-zA-Z0-9_]", "_", text) or "n"
    text = text[0].lower() + text[1:]
    if not text[0].isalpha() or not text[0].islower():
        text = "n_" + text
    return text


def default_type(degree: int) -> str:
    """The node type an area gets when the file does not say: a dead end is a room, an area with two
    neighbours a corridor, more a cross (an area with none: open space)."""
    return {0: "open_space", 1: "room", 2: "corridor"}.get(degree, "cross")


class Draft:
    """An imported map before validation: nodes and arcs in tacnav's YAML form, with their lines.

    ``names`` maps each node id to the name it had in the foreign file (for messages); ``notes``
    says what the reading left out.
    """

    def __init__(self, source: str, name: str):
        self.source = str(source)
        self.name = name
        self.nodes = _Located()
        self.arcs: list = []
        self.settings: dict = {}
        self.names: dict = {}
        self.notes: list = []

    def node_id(self, foreign, line=None) -> str:
        """The tacnav id of a foreign node name; two names that give one id are an error."""
        nid = identifier(foreign)
        if nid in self.names and self.names[nid] != foreign:
            fail(self.source, f"node {shown(foreign)}: its identifier {nid} is already the one of node "
                              f"{shown(self.names[nid])}", line)
        self.names[nid] = foreign
        return nid

    def add_node(self, nid: str, attrs: dict, line=None):
        if nid in self.nodes:
            fail(self.source, f"node {shown(self.names.get(nid, nid))} is given twice "
                              f"(first at line {self.nodes.key_lines.get(nid)})", line)
        node = _Located(attrs)
        node.line = line
        self.nodes[nid] = node
        self.nodes.key_lines[nid] = line

    def add_arc(self, attrs: dict, line=None):
        arc = _Located(attrs)
        arc.line = line
        self.arcs.append(arc)

    def data(self) -> dict:
        """The map mapping, as :func:`planning.map.map_from_dict` takes it."""
        return {"name": self.name, **self.settings, "nodes": self.nodes, "arcs": self.arcs}

    def build(self) -> TopoMap:
        """Validate as a map file is validated; :class:`MapFormatError` naming the element and line."""
        return map_from_dict(self.data(), source=self.source)


def arc_costs(meta: dict) -> dict:
    """The costs a converter's metadata gives (``geometric``, ``navigation``, ``crowding``), as given:
    :func:`planning.map.map_from_dict` checks them."""
    return {kind: meta[kind] for kind in COST_KINDS if kind in meta}


def arc_entry(a: str, b: str, meta: dict | None, *, kind: str = "open", width=None) -> dict:
    """An arc in the map file's form from a converter's metadata (:func:`arc_metadata`'s keys, any
    missing): its type (else ``kind``), a door's width (else ``width``, else the default), its costs."""
    meta = meta if isinstance(meta, dict) else {}
    arc = {"from": a, "to": b, "type": meta.get("type", kind)}
    if arc["type"] == "door":
        w = meta.get("width", width)
        if w is not None:
            arc["width"] = w
    costs = arc_costs(meta)
    if costs:
        arc["costs"] = costs
    return arc

"""The map: a database of the building, held as a networkx graph.

Nodes are areas (axis-aligned rectangles) typed ``corridor``, ``open_space``,
``room`` or ``cross``; arcs join two areas that share a boundary and are typed
``open`` (the whole shared boundary is passable) or ``door`` (an opening of the
door's width centred on the shared boundary). The graph is undirected.

Node attributes: ``type``, ``x``, ``y`` (baricenter, metres), ``size`` (dx, dy),
``objects``, ``landmarks`` (tuples of identifiers).

Arc attributes: ``type``, ``width`` (door width, or the shared boundary's length
for an open arc), ``passage`` (the opening, a pair of end points), the costs
``geometric``, ``navigation``, ``prior_crowding``, ``learned_crowding`` and
``crowding`` (prior plus learned: the one planners use), ``accessible`` (the
current belief), ``failures`` (time-stamped :class:`Failure` records) and
``overrides`` (explicit ``set_arc_(in)accessible`` calls, also time-stamped).

Belief revision (:func:`revise_arcs_accessibility`) folds each arc's records in
time order with this rule table:

==================================  ============================================
record                              effect on the arc's accessibility
==================================  ============================================
``fixed_obstacle`` failure          inaccessible until a later ``cleared``
                                    failure or an explicit ``set_arc_accessible``
``crowding`` failure at time t      inaccessible while ``now < t + crowding_expiry``
                                    (default 120 s of simulated time)
``set_arc_inaccessible`` at time t  inaccessible until a later ``cleared`` or
                                    ``set_arc_accessible``
``cleared`` failure, or             accessible again: forgets every earlier
``set_arc_accessible``              blocking record (fixed, crowding, manual)
any other description               recorded, no effect on accessibility
==================================  ============================================

The kind of a description is its functor: ``fixed_obstacle``,
``fixed_obstacle(box)`` and ``('fixed_obstacle', ...)`` all have kind
``fixed_obstacle``.

Cost learning: every ``crowding`` failure on an arc updates its learned
crowding cost with an exponential moving average,
``learned <- learned + alpha * (observed - learned)`` with ``alpha =
m.learning_rate`` (default 0.5) and ``observed`` the description's first numeric
argument (e.g. ``crowding(6)``, six people) or ``m.default_crowd_observation``
(default 5.0). The arc's ``crowding`` cost is ``prior_crowding + learned_crowding``.

Examples
--------
>>> from planning import load_map, node_get_type, arc_get_type
>>> m = load_map("scenarios/maps/irst.yaml")
>>> node_get_type(m, "x_wc")
'cross'
>>> arc_get_type(m, "west_n2", "printer_room")
'door'
>>> object_location(m, "printer_ux")
'printer_room'
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import networkx as nx
import yaml

from .errors import MapFormatError, UnknownArc, UnknownNode, UnknownObject

__all__ = [
    "NODE_TYPES",
    "ARC_TYPES",
    "COST_KINDS",
    "DEFAULT_DOOR_WIDTH",
    "MIN_OPEN_WIDTH",
    "Failure",
    "TopoMap",
    "load_map",
    "map_from_dict",
    "description_kind",
    "node_get_type",
    "node_get_objects",
    "node_get_landmarks",
    "node_get_geometry",
    "node_get_accessible_nodes",
    "arc_get_type",
    "arc_get_cost",
    "arc_get_crowding",
    "arc_get_passage",
    "arc_add_failure_description",
    "arc_get_failure_descriptions",
    "set_arc_inaccessible",
    "set_arc_accessible",
    "arc_accessible",
    "object_location",
    "revise_arcs_accessibility",
    "node_at",
]

NODE_TYPES = ("corridor", "open_space", "room", "cross")
ARC_TYPES = ("open", "door")
COST_KINDS = ("geometric", "navigation", "crowding")
DEFAULT_DOOR_WIDTH = 0.9
#: An open arc's shared boundary must be at least this long (metres): the robot's diameter plus margin.
MIN_OPEN_WIDTH = 0.6
EPS = 1e-6

_IDENT = re.compile(r"^[a-z][a-zA-Z0-9_]*$")
_FUNCTOR = re.compile(r"^\s*([a-z][a-zA-Z0-9_]*)")
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")

_NODE_KEYS = {"type", "x", "y", "size", "objects", "landmarks"}
_ARC_KEYS = {"from", "to", "type", "width", "costs"}
_TOP_KEYS = {"name", "nodes", "arcs", "crowding_expiry"}


@dataclass(frozen=True)
class Failure:
    """A time-stamped failure description stored on an arc.

    ``term`` is the description as given (a Prolog term's text, e.g.
    ``"fixed_obstacle"`` or ``"crowding(6)"``); ``kind`` is its functor.
    """

    kind: str
    time: float
    term: str
    details: tuple = ()


def description_kind(description: Any) -> str:
    """The kind (functor) of a failure description.

    >>> description_kind("crowding(6)"), description_kind(("fixed_obstacle", 1)), description_kind("cleared")
    ('crowding', 'fixed_obstacle', 'cleared')
    """
    if isinstance(description, Failure):
        return description.kind
    if isinstance(description, (tuple, list)) and description:
        return str(description[0])
    m = _FUNCTOR.match(str(description))
    if not m:
        raise ValueError(f"failure description {description!r} has no functor")
    return m.group(1)


def _observed_crowding(term: str, default: float) -> float:
    inner = term[term.find("(") + 1 :] if "(" in term else ""
    m = _NUMBER.search(inner)
    return float(m.group(0)) if m else default


@dataclass
class TopoMap:
    """The map database. Build it with :func:`load_map`; query it with the primitives."""

    name: str
    graph: nx.Graph
    source: str = "<dict>"
    objects: dict = field(default_factory=dict)  # object -> node
    crowding_expiry: float = 120.0
    learning_rate: float = 0.5
    default_crowd_observation: float = 5.0
    now: float = 0.0  # the simulated clock, advanced by whoever drives the map

    def __repr__(self):
        return (
            f"TopoMap({self.name!r}, {self.graph.number_of_nodes()} nodes, "
            f"{self.graph.number_of_edges()} arcs)"
        )

    # -- guards ---------------------------------------------------------------
    def check_node(self, node: str) -> dict:
        try:
            return self.graph.nodes[node]
        except (KeyError, TypeError):
            raise UnknownNode(node, self.graph.nodes) from None

    def check_arc(self, a: str, b: str) -> dict:
        self.check_node(a)
        self.check_node(b)
        try:
            return self.graph.edges[a, b]
        except KeyError:
            raise UnknownArc(a, b) from None

    def summary(self) -> str:
        """A few lines describing the map, for people."""
        g = self.graph
        by_type = {}
        for _, t in g.nodes(data="type"):
            by_type[t] = by_type.get(t, 0) + 1
        doors = sum(1 for *_, t in g.edges(data="type") if t == "door")
        kinds = ", ".join(f"{n} {t}" for t, n in sorted(by_type.items()))
        lines = [
            f"map {self.name}: {g.number_of_nodes()} nodes ({kinds}), "
            f"{g.number_of_edges()} arcs ({doors} doors)",
        ]
        if self.objects:
            objs = ", ".join(f"{o} in {n}" for o, n in sorted(self.objects.items()))
            lines.append(f"objects: {objs}")
        return "\n".join(lines)


# -- loading and validation ----------------------------------------------------


def load_map(path) -> TopoMap:
    """Load and validate a YAML map file; raise :class:`MapFormatError` naming the element."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise MapFormatError(f"{path}: cannot read map file ({exc.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise MapFormatError(f"{path}:{where.strip() and mark.line + 1}: YAML does not parse: {problem}") from None
    return map_from_dict(data, source=str(path))


def _fail(source, msg):
    raise MapFormatError(f"{source}: {msg}")


def _number(source, where, value, *, positive=False, nonneg=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(source, f"{where} must be a number, not {value!r}")
    if positive and value <= 0:
        _fail(source, f"{where} must be positive, not {value!r}")
    if nonneg and value < 0:
        _fail(source, f"{where} must not be negative, not {value!r}")
    return float(value)


def _ident_list(source, where, value):
    if value is None:
        return ()
    if not isinstance(value, list):
        _fail(source, f"{where} must be a list of identifiers, not {value!r}")
    for v in value:
        if not isinstance(v, str) or not _IDENT.match(v):
            _fail(source, f"{where}: {v!r} is not an identifier (lowercase letter, then letters, digits, _)")
    return tuple(value)


def rect(attrs) -> tuple[float, float, float, float]:
    """A node's rectangle as (xmin, ymin, xmax, ymax)."""
    dx, dy = attrs["size"]
    return (attrs["x"] - dx / 2, attrs["y"] - dy / 2, attrs["x"] + dx / 2, attrs["y"] + dy / 2)


def shared_boundary(ra, rb):
    """The segment two touching rectangles share, as ((x1, y1), (x2, y2)), or None.

    None when they are apart, touch at a corner only, or overlap.
    """
    ax0, ay0, ax1, ay1 = ra
    bx0, by0, bx1, by1 = rb
    ox = min(ax1, bx1) - max(ax0, bx0)
    oy = min(ay1, by1) - max(ay0, by0)
    if ox > EPS and oy > EPS:
        return None  # interiors overlap
    if abs(ox) <= EPS and oy > EPS:  # vertical boundary
        x = ax1 if abs(ax1 - bx0) <= EPS else ax0
        return ((x, max(ay0, by0)), (x, min(ay1, by1)))
    if abs(oy) <= EPS and ox > EPS:  # horizontal boundary
        y = ay1 if abs(ay1 - by0) <= EPS else ay0
        return ((max(ax0, bx0), y), (min(ax1, bx1), y))
    return None


def _seg_len(seg):
    (x1, y1), (x2, y2) = seg
    return math.hypot(x2 - x1, y2 - y1)


def _centred(seg, width):
    (x1, y1), (x2, y2) = seg
    cx, cy = (x1 + x2) / 2, (y1 + y2) / 2
    length = _seg_len(seg)
    ux, uy = (x2 - x1) / length, (y2 - y1) / length
    h = width / 2
    return ((cx - ux * h, cy - uy * h), (cx + ux * h, cy + uy * h))


def map_from_dict(data, source="<dict>") -> TopoMap:
    """Build and validate a map from its parsed YAML structure (see :func:`load_map`)."""
    if not isinstance(data, dict):
        _fail(source, "a map file is a mapping with keys name, nodes, arcs")
    for key in data:
        if key not in _TOP_KEYS:
            _fail(source, f"unknown key {key!r} (known: {', '.join(sorted(_TOP_KEYS))})")
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str) or not _IDENT.match(name):
        _fail(source, f"map name {name!r} is not an identifier")
    nodes = data.get("nodes")
    if not isinstance(nodes, dict) or not nodes:
        _fail(source, "nodes: must be a non-empty mapping of node id to attributes")
    g = nx.Graph()
    objects: dict[str, str] = {}
    for nid, attrs in nodes.items():
        if not isinstance(nid, str) or not _IDENT.match(nid):
            _fail(source, f"node id {nid!r} is not an identifier (lowercase letter, then letters, digits, _)")
        if not isinstance(attrs, dict):
            _fail(source, f"node {nid}: attributes must be a mapping")
        for key in attrs:
            if key not in _NODE_KEYS:
                _fail(source, f"node {nid}: unknown key {key!r} (known: {', '.join(sorted(_NODE_KEYS))})")
        ntype = attrs.get("type")
        if ntype not in NODE_TYPES:
            _fail(source, f"node {nid}: unknown node type {ntype!r} (known: {', '.join(NODE_TYPES)})")
        x = _number(source, f"node {nid}: x", attrs.get("x"))
        y = _number(source, f"node {nid}: y", attrs.get("y"))
        size = attrs.get("size")
        if not isinstance(size, list) or len(size) != 2:
            _fail(source, f"node {nid}: size must be [dx, dy], not {size!r}")
        dx = _number(source, f"node {nid}: size dx", size[0], positive=True)
        dy = _number(source, f"node {nid}: size dy", size[1], positive=True)
        objs = _ident_list(source, f"node {nid}: objects", attrs.get("objects"))
        lms = _ident_list(source, f"node {nid}: landmarks", attrs.get("landmarks"))
        for o in objs:
            if o in objects:
                _fail(source, f"node {nid}: object {o!r} is already in node {objects[o]!r}")
            objects[o] = nid
        g.add_node(nid, type=ntype, x=x, y=y, size=(dx, dy), objects=objs, landmarks=lms)
    # yaml.safe_load keeps the last of two equal keys: look for duplicates in the source.
    _check_duplicate_nodes(source, nodes)
    arcs = data.get("arcs") or []
    if not isinstance(arcs, list):
        _fail(source, "arcs: must be a list")
    for i, arc in enumerate(arcs):
        where = f"arc {i + 1}"
        if not isinstance(arc, dict):
            _fail(source, f"{where}: must be a mapping with from, to, type")
        a, b = arc.get("from"), arc.get("to")
        where = f"arc {a}-{b}"
        for key in arc:
            if key not in _ARC_KEYS:
                _fail(source, f"{where}: unknown key {key!r} (known: {', '.join(sorted(_ARC_KEYS))})")
        for end in (a, b):
            if end not in g:
                _fail(source, f"{where}: node {end!r} does not exist")
        if a == b:
            _fail(source, f"{where}: an arc must join two different nodes")
        if g.has_edge(a, b):
            _fail(source, f"{where}: duplicate arc (already declared)")
        atype = arc.get("type")
        if atype not in ARC_TYPES:
            _fail(source, f"{where}: unknown arc type {atype!r} (known: {', '.join(ARC_TYPES)})")
        seg = shared_boundary(rect(g.nodes[a]), rect(g.nodes[b]))
        if atype == "door":
            width = _number(source, f"{where}: door width", arc.get("width", DEFAULT_DOOR_WIDTH))
            if width <= 0:
                _fail(source, f"{where}: a door needs a positive width, not {width!r}")
            need = width
        else:
            if "width" in arc:
                _fail(source, f"{where}: only a door has a width")
            need = MIN_OPEN_WIDTH
        if seg is None or _seg_len(seg) + EPS < need:
            got = "they do not touch" if seg is None else f"they share only {_seg_len(seg):.2f} m"
            _fail(source, f"{where}: the areas of {a} and {b} must share a boundary of at least {need:g} m, but {got}")
        if atype == "door":
            passage = _centred(seg, width)
        else:
            width, passage = _seg_len(seg), seg
        na, nb = g.nodes[a], g.nodes[b]
        geometric = math.hypot(na["x"] - nb["x"], na["y"] - nb["y"])
        costs = arc.get("costs") or {}
        if not isinstance(costs, dict):
            _fail(source, f"{where}: costs must be a mapping")
        values = {"geometric": geometric, "navigation": None, "crowding": 0.0}
        for kind, value in costs.items():
            if kind not in COST_KINDS:
                _fail(source, f"{where}: unknown cost kind {kind!r} (known: {', '.join(COST_KINDS)})")
            values[kind] = _number(source, f"{where}: cost {kind}", value, nonneg=True)
        if values["navigation"] is None:
            values["navigation"] = values["geometric"]
        g.add_edge(
            a,
            b,
            type=atype,
            width=width,
            passage=passage,
            geometric=values["geometric"],
            navigation=values["navigation"],
            prior_crowding=values["crowding"],
            learned_crowding=0.0,
            crowding=values["crowding"],
            accessible=True,
            failures=[],
            overrides=[],
        )
    expiry = _number(source, "crowding_expiry", data.get("crowding_expiry", 120.0), positive=True)
    return TopoMap(name=name, graph=g, source=source, objects=objects, crowding_expiry=expiry)


def _check_duplicate_nodes(source, nodes):
    """Detect a node id written twice, which YAML silently collapses."""
    if not Path(str(source)).is_file():
        return
    seen = {}
    for line_no, line in enumerate(Path(source).read_text().splitlines(), 1):
        m = re.match(r"^\s{2,4}([a-z][a-zA-Z0-9_]*)\s*:\s*\{", line)
        if m:
            nid = m.group(1)
            if nid in seen:
                _fail(f"{source}:{line_no}", f"duplicate node id {nid!r} (first at line {seen[nid]})")
            seen[nid] = line_no


# -- primitives of the paper -----------------------------------------------------


def node_get_type(m: TopoMap, node: str) -> str:
    """The node's type: corridor, open_space, room or cross."""
    return m.check_node(node)["type"]


def node_get_objects(m: TopoMap, node: str) -> list[str]:
    """The objects the node holds."""
    return list(m.check_node(node)["objects"])


def node_get_landmarks(m: TopoMap, node: str) -> list[str]:
    """The landmarks of the node."""
    return list(m.check_node(node)["landmarks"])


def node_get_geometry(m: TopoMap, node: str) -> tuple[tuple[float, float], tuple[float, float]]:
    """((x, y), (dx, dy)): the baricenter and the size of the node's rectangle."""
    n = m.check_node(node)
    return (n["x"], n["y"]), n["size"]


def node_get_accessible_nodes(m: TopoMap, node: str) -> list[str]:
    """The neighbours reached through arcs believed accessible, sorted by id."""
    m.check_node(node)
    return sorted(v for v, e in m.graph.adj[node].items() if e["accessible"])


def arc_get_type(m: TopoMap, a: str, b: str) -> str:
    """The arc's type: open or door."""
    return m.check_arc(a, b)["type"]


def arc_get_cost(m: TopoMap, a: str, b: str, kind: str) -> float:
    """One of the arc's costs: geometric, navigation or crowding (learned included)."""
    e = m.check_arc(a, b)
    if kind not in COST_KINDS:
        raise ValueError(f"unknown cost kind {kind!r} (known: {', '.join(COST_KINDS)})")
    return e[kind]


def arc_get_crowding(m: TopoMap, a: str, b: str) -> float:
    """The arc's crowding cost: the map's prior plus what was learned."""
    return m.check_arc(a, b)["crowding"]


def arc_get_passage(m: TopoMap, a: str, b: str):
    """The opening between the two areas, ((x1, y1), (x2, y2))."""
    return m.check_arc(a, b)["passage"]


def arc_add_failure_description(m: TopoMap, a: str, b: str, description, *, time: float | None = None) -> Failure:
    """Store a time-stamped failure description on the arc (and learn from a crowding one)."""
    e = m.check_arc(a, b)
    t = m.now if time is None else float(time)
    if isinstance(description, Failure):
        rec = description
    else:
        kind = description_kind(description)
        if isinstance(description, (tuple, list)):
            rec = Failure(kind, t, str(description), tuple(description[1:]))
        else:
            rec = Failure(kind, t, str(description).strip())
    e["failures"].append(rec)
    if rec.kind == "crowding":
        observed = _observed_crowding(rec.term, m.default_crowd_observation)
        e["learned_crowding"] += m.learning_rate * (observed - e["learned_crowding"])
        e["crowding"] = e["prior_crowding"] + e["learned_crowding"]
    return rec


def arc_get_failure_descriptions(m: TopoMap, a: str, b: str) -> list[Failure]:
    """The failure records stored on the arc, oldest first."""
    return list(m.check_arc(a, b)["failures"])


def set_arc_inaccessible(m: TopoMap, a: str, b: str, *, time: float | None = None) -> None:
    """Believe the arc inaccessible (recorded, so belief revision keeps it)."""
    e = m.check_arc(a, b)
    e["overrides"].append(("set_inaccessible", m.now if time is None else float(time)))
    e["accessible"] = False


def set_arc_accessible(m: TopoMap, a: str, b: str, *, time: float | None = None) -> None:
    """Believe the arc accessible again, forgetting earlier blocking records."""
    e = m.check_arc(a, b)
    e["overrides"].append(("set_accessible", m.now if time is None else float(time)))
    e["accessible"] = True


def arc_accessible(m: TopoMap, a: str, b: str) -> bool:
    """Whether the arc is currently believed accessible."""
    return m.check_arc(a, b)["accessible"]


def object_location(m: TopoMap, obj: str) -> str:
    """The node that holds the object."""
    try:
        return m.objects[obj]
    except (KeyError, TypeError):
        raise UnknownObject(obj, m.objects) from None


def _fold_accessibility(e: dict, now: float, expiry: float) -> bool:
    events = [(f.time, f.kind) for f in e["failures"]] + [(t, k) for k, t in e["overrides"]]
    events.sort(key=lambda ev: ev[0])  # stable: same-time records keep insertion order
    blocked_until = -math.inf  # fixed/manual blocks are +inf
    for t, kind in events:
        if t > now:
            break
        if kind in ("fixed_obstacle", "set_inaccessible"):
            blocked_until = math.inf
        elif kind == "crowding":
            blocked_until = max(blocked_until, t + expiry)
        elif kind in ("cleared", "set_accessible"):
            blocked_until = -math.inf
    return now >= blocked_until


def revise_arcs_accessibility(m: TopoMap, now: float | None = None) -> list[tuple[str, str]]:
    """Recompute every arc's accessibility from its records (rule table in the module doc).

    Returns the arcs whose belief changed, as sorted (a, b) pairs.
    """
    if now is not None:
        m.now = float(now)
    changed = []
    for a, b, e in m.graph.edges(data=True):
        acc = _fold_accessibility(e, m.now, m.crowding_expiry)
        if acc != e["accessible"]:
            e["accessible"] = acc
            changed.append(tuple(sorted((a, b))))
    return sorted(changed)


def node_at(m: TopoMap, x: float, y: float) -> str | None:
    """The node whose rectangle contains the point (the smallest, on a shared boundary), or None."""
    best, best_area = None, math.inf
    for nid, attrs in m.graph.nodes(data=True):
        x0, y0, x1, y1 = rect(attrs)
        if x0 - EPS <= x <= x1 + EPS and y0 - EPS <= y <= y1 + EPS:
            area = (x1 - x0) * (y1 - y0)
            if area < best_area or (area == best_area and nid < best):
                best, best_area = nid, area
    return best

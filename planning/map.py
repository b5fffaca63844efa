"""The map: a database of the building, held as a networkx graph.

Nodes are areas (axis-aligned rectangles) typed ``corridor``, ``open_space``,
``room`` or ``cross``; arcs join two areas that share a boundary and are typed
``open`` (the whole shared boundary is passable) or ``door`` (an opening of the
door's width centred on the shared boundary). The graph is undirected.

Node attributes: ``type``, ``x``, ``y`` (baricenter, metres), ``size`` (dx, dy),
``objects``, ``landmarks`` (tuples of identifiers). An object may have a
position, a point inside its node's area (``TopoMap.object_positions``).

Arc attributes: ``type``, ``width`` (door width, or the shared boundary's length
for an open arc), ``passage`` (the opening, a pair of end points), the costs
``geometric``, ``navigation``, ``prior_crowding``, ``learned_crowding`` and
``crowding`` (prior plus learned: the one planners use), ``accessible`` (the
current belief), ``failures`` (time-stamped :class:`Failure` records) and
``overrides`` (explicit ``set_arc_(in)accessible`` calls, time-stamped
:class:`Override` records).

Belief revision (:func:`revise_arcs_accessibility`) folds each arc's records
(failures and overrides together, ordered by time, then by order of addition)
up to ``now``, with this rule table:

==================================  ============================================
record                              effect on the arc's accessibility
==================================  ============================================
``fixed_obstacle`` failure          inaccessible until a later ``cleared``
                                    failure or an explicit ``set_arc_accessible``
``crowding`` failure at time t      inaccessible while ``now < t + crowding_expiry``
                                    (default 120 s of simulated time), unless
                                    a later record says otherwise
``set_arc_inaccessible`` at time t  inaccessible until a later ``cleared`` or
                                    ``set_arc_accessible``
``cleared`` failure, or             accessible again: forgets every earlier
``set_arc_accessible``              blocking record (fixed, crowding, manual)
any other description               recorded, no effect on accessibility
record later than ``now``           ignored (not yet happened)
==================================  ============================================

An arc without records is accessible. ``set_arc_(in)accessible`` change the
belief at once; :func:`arc_add_failure_description` only records, and the
belief follows at the next revision.

The kind of a description is its functor: ``fixed_obstacle``,
``fixed_obstacle(box)`` and ``('fixed_obstacle', 'box')`` all have kind
``fixed_obstacle``.

Located obstacles (:func:`block_transit`): an obstacle recorded inside an
area, between two of its passages, does not make an arc inaccessible; it
blocks the *transits* through the area that cross it (pairs of the area's
neighbours, :func:`transits_crossing`), which ``TopoMap.blocked`` holds and the
planners respect. Its records (:class:`Obstacle`, in ``TopoMap.obstacles``)
follow the rule table above, folded per transit (a ``crowding`` one expires,
any other blocks until ``cleared``); :func:`revise_arcs_accessibility` revises
them with the arcs (``docs/map-format.md``, "Located obstacles").

Cost learning (the paper's "future developments"): every ``crowding`` failure
on an arc updates its learned crowding cost with an exponential moving average
(:func:`learn_crowding`), ``learned <- learned + alpha * (observed - learned)``
with ``alpha = m.learning_rate`` (default 0.5, key ``learning_rate`` of the map
file) and ``observed`` the description's first numeric argument (e.g.
``crowding(6)``, six people) or ``m.default_crowd_observation`` (default 5.0).
The arc's ``crowding`` cost is ``prior_crowding + learned_crowding``, so an
area that keeps failing grows dearer for ``least_crowded_path``; the learned
cost never expires (it persists through :mod:`planning.experience`).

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

import gc
import math
import re
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import networkx as nx

from .errors import MapFormatError, MapValueError, UnknownArc, UnknownNode, UnknownObject, suggestion
from . import validate
from .yamlio import _Located, load_text, load_yaml, shown

__all__ = [
    "NODE_TYPES",
    "ARC_TYPES",
    "COST_KINDS",
    "DEFAULT_DOOR_WIDTH",
    "MAX_METRES",
    "MAX_COST",
    "MAX_SECONDS",
    "MIN_OPEN_WIDTH",
    "Failure",
    "Override",
    "OVERRIDE_KINDS",
    "TopoMap",
    "load_map",
    "copy_map",
    "map_from_dict",
    "parse_yaml",
    "rect",
    "shared_boundary",
    "learn_crowding",
    "crowding_observation",
    "arc_records",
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
    "object_get_position",
    "object_target",
    "revise_arcs_accessibility",
    "node_at",
    "Obstacle",
    "TRANSIT_TOLERANCE",
    "transits_crossing",
    "block_transit",
    "unblock_transit",
    "transit_blocked",
    "blocked_transits",
    "located_obstacles",
    "revise_transits",
]

NODE_TYPES = ("corridor", "open_space", "room", "cross")
ARC_TYPES = ("open", "door")
COST_KINDS = ("geometric", "navigation", "crowding")
DEFAULT_DOOR_WIDTH = 0.9
#: The largest coordinate, size or width in a map or a scenario, in metres (100 km).
MAX_METRES = 1e5
#: The largest cost an arc may be given.
MAX_COST = 1e9
#: The longest time in a map or a scenario (crowding expiry, time limit, event times): 1e8 simulated seconds (3 years).
MAX_SECONDS = 1e8
#: An open arc's shared boundary must be at least this long (metres): the robot's diameter plus margin.
MIN_OPEN_WIDTH = 0.6
EPS = 1e-6

_IDENT = re.compile(r"^[a-z][a-zA-Z0-9_]*$")
_FUNCTOR = re.compile(r"^\s*([a-z][a-zA-Z0-9_]*)")
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")

_NODE_KEYS = {"type", "x", "y", "size", "objects", "landmarks"}
_ARC_KEYS = {"from", "to", "type", "width", "costs"}
_TOP_KEYS = {"name", "nodes", "arcs", "crowding_expiry", "learning_rate"}


@dataclass(frozen=True)
class Failure:
    """A time-stamped failure description stored on an arc.

    ``term`` is the description as given (a Prolog term's text, e.g.
    ``"fixed_obstacle"`` or ``"crowding(6)"``); ``kind`` is its functor;
    ``time`` is in the map's simulated clock (:attr:`TopoMap.now`); ``details``
    holds the arguments when the description was given as a tuple. ``seq``
    orders records added at the same time (it does not take part in equality).
    """

    kind: str
    time: float
    term: str
    details: tuple = ()
    seq: int = field(default=-1, compare=False, repr=False)


@dataclass(frozen=True)
class Override:
    """An explicit belief set on an arc: ``kind`` is ``set_inaccessible`` or ``set_accessible``."""

    kind: str
    time: float
    seq: int = field(default=-1, compare=False, repr=False)


OVERRIDE_KINDS = ("set_inaccessible", "set_accessible")

#: Two passages of an area whose midpoints lie within this distance (metres) of each other along
#: the area's axis are on the same side of an obstacle between them (see :func:`transits_crossing`).
TRANSIT_TOLERANCE = 0.05


@dataclass(frozen=True)
class Obstacle:
    """A located obstacle: inside ``area``, between its passage to ``entry`` and its passage to ``exit``.

    The record of a navigation that, having entered ``area`` from ``entry``,
    could not get through it to ``exit`` (or of a perception saying so).
    ``kind`` is the functor of ``term``, the description (``fixed_obstacle``,
    ``crowding(4)``, ``cleared``, ...), which decides how long the belief holds,
    with the rules of an arc's records; ``time`` is on the map's clock; ``seq``
    orders records of the same time (shared with the arcs' records).
    """

    area: str
    entry: str
    exit: str
    kind: str
    time: float
    term: str
    seq: int = field(default=-1, compare=False, repr=False)

    @property
    def transit(self) -> tuple[str, frozenset]:
        """``(area, {entry, exit})``: which belief the record is about (either direction)."""
        return (self.area, frozenset((self.entry, self.exit)))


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
        raise MapValueError(f"failure description {description!r} has no functor")
    return m.group(1)


@dataclass
class TopoMap:
    """The map database. Build it with :func:`load_map`; query it with the primitives.

    Attributes
    ----------
    name : str
        The map's name (an identifier; experience stores check it).
    graph : networkx.Graph
        Nodes and arcs with the attributes listed in the module docstring.
    source : str
        Where the map came from (a file path), for messages.
    objects : dict
        Object name -> the node that holds it.
    object_positions : dict
        Object name -> its position ``(x, y)`` in metres, for the objects the
        map file gives one (a point inside the object's node).
    crowding_expiry : float
        Simulated seconds a ``crowding`` failure keeps its arc inaccessible.
    learning_rate : float
        The weight of a new crowding observation (see :func:`learn_crowding`).
    default_crowd_observation : float
        The crowding a ``crowding`` description without a number reports.
    now : float
        The simulated clock: the default time of new records and of revision.
    record_count : int
        How many failure and override records were ever added (their ``seq``).
    store_marks : dict
        For each experience store this map was loaded from or saved to: the
        time offset and the records the store already holds.
    """

    name: str
    graph: nx.Graph
    source: str = "<dict>"
    objects: dict = field(default_factory=dict)  # object -> node
    object_positions: dict = field(default_factory=dict)  # object -> (x, y), when the file gives one
    crowding_expiry: float = 120.0
    learning_rate: float = 0.5
    default_crowd_observation: float = 5.0
    now: float = 0.0  # the simulated clock, advanced by whoever drives the map
    #: the order in which records were added (ties between equal times)
    record_count: int = field(default=0, repr=False, compare=False)
    #: experience stores this map was loaded from or saved to: key -> (offset, record mark)
    store_marks: dict = field(default_factory=dict, repr=False, compare=False)
    #: the located obstacles recorded (:class:`Obstacle`), in the order they were added
    obstacles: list = field(default_factory=list, repr=False, compare=False)
    #: the current belief about transits: area -> the frozenset of the pairs {p, q} of its
    #: neighbours between whose passages the area cannot be crossed; only areas with some
    blocked: dict = field(default_factory=dict, repr=False, compare=False)

    def next_seq(self) -> int:
        """A fresh sequence number for a failure or override record."""
        self.record_count += 1
        return self.record_count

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
            raise UnknownNode(node, self.graph.nodes, objects=self.objects) from None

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


def parse_yaml(text: str, source: str = "<string>"):
    r"""Parse map YAML text with line tracking; raise :class:`MapFormatError` ``source:LINE: ...``.

    The limits of :mod:`planning.yamlio` hold (size, nesting, aliases); keys
    written twice are left for :func:`map_from_dict` to report per element.

    >>> parse_yaml("a: 1\nb: [1, 2\n", "bad.yaml")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    planning.errors.MapFormatError: bad.yaml:3: YAML does not parse: ...expected ',' or ']'...
    """
    return load_text(text, source, error=MapFormatError, duplicates="keep")


def load_map(path) -> TopoMap:
    """Load and validate a YAML map file.

    Parameters
    ----------
    path : str or os.PathLike
        The map file; its format is described in ``docs/map-format.md``.

    Returns
    -------
    TopoMap
        The map, every arc believed accessible, no failure recorded.

    Raises
    ------
    MapFormatError
        One line, ``FILE:LINE: element: problem``, for the first problem found;
        nothing is returned half-built.

    Examples
    --------
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> m.name, node_get_type(m, "reception")
    ('irst', 'open_space')
    """
    with _gc_paused():
        data = load_yaml(path, error=MapFormatError, what="map", duplicates="keep")
        return map_from_dict(data, source=str(path))


@contextmanager
def _gc_paused():
    """The garbage collector off for a while: parsing a map makes objects by the hundred thousand
    and no cycles, and the collections they trigger cost more than the parse (70 % of a bare
    libyaml parse of a 10,000-area map)."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def copy_map(m: TopoMap) -> TopoMap:
    """An independent copy of a map: what a run changes in one (beliefs, records, learned
    crowding) the other does not see. Much cheaper than loading the file again.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> c = copy_map(m)
    >>> set_arc_inaccessible(c, "x_wc", "west_n1")
    >>> arc_accessible(c, "x_wc", "west_n1"), arc_accessible(m, "x_wc", "west_n1")
    (False, True)
    """

    def attrs(d):
        return {k: list(v) if isinstance(v, list) else v for k, v in d.items()}

    with _gc_paused():
        g = m.graph.__class__()
        g.graph.update(m.graph.graph)
        g.add_nodes_from((n, attrs(d)) for n, d in m.graph.nodes(data=True))
        g.add_edges_from((u, v, attrs(d)) for u, v, d in m.graph.edges(data=True))
        return replace(m, graph=g, objects=dict(m.objects),
                       object_positions=dict(m.object_positions), store_marks=dict(m.store_marks),
                       obstacles=list(m.obstacles), blocked=dict(m.blocked))


class _Where:
    """Builds ``source:line: element: problem`` messages."""

    def __init__(self, source):
        self.source = source

    def fail(self, msg, line=None):
        loc = f"{self.source}:{line}" if line else str(self.source)
        raise MapFormatError(f"{loc}: {msg}")


def _line(mapping, key=None):
    """The line of ``mapping[key]`` (or of the mapping itself), when known."""
    if key is not None:
        line = getattr(mapping, "key_lines", {}).get(key)
        if line:
            return line
    return getattr(mapping, "line", None)


def _no_duplicates(w: _Where, mapping, what: str):
    for key, line, first in getattr(mapping, "duplicates", ()):
        w.fail(f"{what} {shown(key)} is written twice (first at line {first})", line)


def _number(w, where, value, line, *, positive=False, nonneg=False, high, bound=None):
    """A finite number with ``abs(value) <= high`` (and > 0 or >= 0 if asked), as a float."""
    return validate.number(value, where, positive=positive, nonneg=nonneg, high=high, bound=bound, sep=" ",
                           error=lambda msg: w.fail(msg, line))


def _ident_list(w, where, value, line):
    if value is None:
        return ()
    if not isinstance(value, list):
        w.fail(f"{where} must be a list of identifiers, not {shown(value)}", line)
    for v in value:
        if not isinstance(v, str) or not _IDENT.match(v):
            w.fail(f"{where}: {shown(v)} is not an identifier (lowercase letter, then letters, digits, _)", line)
    seen = set()
    for v in value:  # not value.count(v) for each: quadratic in a long list
        if v in seen:
            w.fail(f"{where}: {shown(v)} is listed twice", line)
        seen.add(v)
    return tuple(value)


def _objects(w, nid, value, line, area):
    """A node's ``objects``: the names in file order and the positions given.

    ``value`` is a list whose items are bare names or one-key mappings
    ``{name: [x, y]}``, or a mapping of name to ``[x, y]`` (or null: no
    position). A position must lie inside the node's area.
    """
    where = f"node {nid}: objects"
    if value is None:
        return (), {}
    if isinstance(value, dict):
        _no_duplicates(w, value, f"{where}: object")
        items = list(value.items())
    elif isinstance(value, list):
        items = []
        for v in value:
            if isinstance(v, dict):
                if len(v) != 1:
                    w.fail(f"{where}: an object with a position is written {{name: [x, y]}}, not {shown(v)}",
                           _line(v) or line)
                items.extend(v.items())
            else:
                items.append((v, None))
    else:
        w.fail(f"{where} must be a list of identifiers (or {{name: [x, y]}} entries), not {shown(value)}", line)
    names = _ident_list(w, where, [k for k, _ in items], line)
    x, y, dx, dy = area
    x0, y0, x1, y1 = x - dx / 2, y - dy / 2, x + dx / 2, y + dy / 2
    positions = {}
    for name, pos in items:
        if pos is None:
            continue
        here = f"{where}: {name}"
        if not isinstance(pos, list) or len(pos) != 2:
            w.fail(f"{here}: a position is [x, y], not {shown(pos)}", line)
        px = _number(w, f"{here}: x", pos[0], line, high=MAX_METRES)
        py = _number(w, f"{here}: y", pos[1], line, high=MAX_METRES)
        if not (x0 - EPS <= px <= x1 + EPS and y0 - EPS <= py <= y1 + EPS):
            w.fail(f"{here}: position [{px:g}, {py:g}] is outside the area of {nid} "
                   f"(x {x0:g} to {x1:g}, y {y0:g} to {y1:g})", line)
        positions[name] = (px, py)
    return names, positions


def rect(attrs) -> tuple[float, float, float, float]:
    """A node's rectangle as (xmin, ymin, xmax, ymax).

    >>> rect({"x": 0.0, "y": 6.5, "size": (2.0, 7.0)})
    (-1.0, 3.0, 1.0, 10.0)
    """
    dx, dy = attrs["size"]
    return (attrs["x"] - dx / 2, attrs["y"] - dy / 2, attrs["x"] + dx / 2, attrs["y"] + dy / 2)


def shared_boundary(ra, rb):
    """The segment two touching rectangles share, as ((x1, y1), (x2, y2)), or None.

    None when they are apart, touch at a corner only, or overlap.

    >>> shared_boundary((0, 0, 2, 2), (2, 1, 4, 5))
    ((2, 1), (2, 2))
    >>> shared_boundary((0, 0, 2, 2), (2, 2, 4, 4)) is None  # a corner only
    True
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


def _brief(name):
    """An arc's end as written in messages: itself, or a short repr of a long or odd one."""
    return name if isinstance(name, str) and len(name) <= 60 else shown(name)


def _known(names):
    return ", ".join(sorted(names))


def map_from_dict(data, source="<dict>") -> TopoMap:
    """Build and validate a map from its parsed YAML structure.

    ``data`` is what :func:`parse_yaml` (or ``yaml.safe_load``) returns for a
    map file; ``source`` names it in error messages. Line numbers appear in the
    messages when ``data`` came from :func:`parse_yaml`.

    Raises
    ------
    MapFormatError
        The first problem found, as one line naming ``source`` and the element.

    Examples
    --------
    >>> m = map_from_dict({"name": "two", "nodes": {
    ...     "a": {"type": "room", "x": 0, "y": 0, "size": [2, 2]},
    ...     "b": {"type": "corridor", "x": 2, "y": 0, "size": [2, 2]}},
    ...     "arcs": [{"from": "a", "to": "b", "type": "door"}]})
    >>> arc_get_cost(m, "a", "b", "geometric"), m.graph.edges["a", "b"]["width"]
    (2.0, 0.9)
    >>> map_from_dict({"nodes": {"a": {"type": "hall", "x": 0, "y": 0, "size": [1, 1]}}}, "m.yaml")
    Traceback (most recent call last):
    ...
    planning.errors.MapFormatError: m.yaml: node a: unknown node type 'hall' (known: corridor, open_space, room, cross)
    """
    w = _Where(source)
    if not isinstance(data, dict):
        w.fail("a map file is a mapping with keys name, nodes, arcs")
    _no_duplicates(w, data, "top-level key")
    for key in data:
        if key not in _TOP_KEYS:
            w.fail(f"unknown top-level key {shown(key)} (known: {_known(_TOP_KEYS)})", _line(data, key))
    if "name" in data:
        name = data["name"]
        if not isinstance(name, str) or not _IDENT.match(name):
            w.fail(f"map name {shown(name)} is not an identifier", _line(data, "name"))
    else:
        name = Path(str(source)).stem
        if not _IDENT.match(name):
            w.fail(f"map name missing, and the file's stem {shown(name)} is not an identifier to default to")
    nodes = data.get("nodes")
    if not isinstance(nodes, dict) or not nodes:
        w.fail("nodes: must be a non-empty mapping of node id to attributes", _line(data, "nodes"))
    _no_duplicates(w, nodes, "node id")
    g = nx.Graph()
    objects: dict[str, str] = {}
    object_positions: dict[str, tuple[float, float]] = {}
    for nid, attrs in nodes.items():
        line = _line(nodes, nid)
        if not isinstance(nid, str) or not _IDENT.match(nid):
            w.fail(f"node id {shown(nid)} is not an identifier (lowercase letter, then letters, digits, _)", line)
        if not isinstance(attrs, dict):
            w.fail(f"node {nid}: attributes must be a mapping with type, x, y, size", line)
        _no_duplicates(w, attrs, f"node {nid}: key")

        def at(key, attrs=attrs, line=line):
            return attrs.key_lines.get(key, line) if isinstance(attrs, _Located) else line

        for key in attrs:
            if key not in _NODE_KEYS:
                w.fail(f"node {nid}: unknown key {shown(key)} (known: {_known(_NODE_KEYS)})", at(key))
        ntype = attrs.get("type")
        if ntype not in NODE_TYPES:
            w.fail(f"node {nid}: unknown node type {shown(ntype)} (known: {', '.join(NODE_TYPES)})", at("type"))
        x = _number(w, f"node {nid}: x", attrs.get("x"), at("x"), high=MAX_METRES)
        y = _number(w, f"node {nid}: y", attrs.get("y"), at("y"), high=MAX_METRES)
        size = attrs.get("size")
        if not isinstance(size, list) or len(size) != 2:
            w.fail(f"node {nid}: size must be [dx, dy], not {shown(size)}", at("size"))
        dx = _number(w, f"node {nid}: size dx", size[0], at("size"), positive=True, high=MAX_METRES)
        dy = _number(w, f"node {nid}: size dy", size[1], at("size"), positive=True, high=MAX_METRES)
        objs, positions = _objects(w, nid, attrs.get("objects"), at("objects"), (x, y, dx, dy))
        lms = _ident_list(w, f"node {nid}: landmarks", attrs.get("landmarks"), at("landmarks"))
        for o in objs:
            if o in objects:
                w.fail(f"node {nid}: object {shown(o)} is already in node {objects[o]}", at("objects"))
            objects[o] = nid
        object_positions.update(positions)
        g.add_node(nid, type=ntype, x=x, y=y, size=(dx, dy), objects=objs, landmarks=lms)
    arcs = data.get("arcs")
    if arcs is None:
        arcs = []
    if not isinstance(arcs, list):
        w.fail("arcs: must be a list of {from, to, type} mappings", _line(data, "arcs"))
    arc_lines: dict[frozenset, int | None] = {}
    for i, arc in enumerate(arcs, 1):
        line = _line(arc) or _line(data, "arcs")
        if not isinstance(arc, dict):
            w.fail(f"arc {i}: must be a mapping with from, to, type, not {shown(arc)}", line)
        _no_duplicates(w, arc, f"arc {i}: key")
        for end in ("from", "to"):
            if end not in arc:
                w.fail(f"arc {i}: missing key {shown(end)}", line)
        a, b = arc["from"], arc["to"]
        where = f"arc {_brief(a)}-{_brief(b)}"
        for key in arc:
            if key not in _ARC_KEYS:
                w.fail(f"{where}: unknown key {shown(key)} (known: {_known(_ARC_KEYS)})", line)
        for end in (a, b):
            if not isinstance(end, str) or end not in g:
                hint = suggestion(end, g, objects=objects)
                w.fail(f"{where}: node {shown(end)} does not exist{f' ({hint})' if hint else ''}", line)
        if a == b:
            w.fail(f"{where}: an arc must join two different nodes", line)
        if g.has_edge(a, b):
            first = arc_lines.get(frozenset((a, b)))
            w.fail(f"{where}: duplicate arc (already declared{f' at line {first}' if first else ''})", line)
        atype = arc.get("type")
        if atype not in ARC_TYPES:
            w.fail(f"{where}: unknown arc type {shown(atype)} (known: {', '.join(ARC_TYPES)})", line)
        seg = shared_boundary(rect(g.nodes[a]), rect(g.nodes[b]))
        if atype == "door":
            width = arc.get("width", DEFAULT_DOOR_WIDTH)
            if isinstance(width, bool) or not isinstance(width, (int, float)) or not width > 0:
                w.fail(f"{where}: a door needs a positive width, not {shown(width)}", line)
            width = _number(w, f"{where}: door width", width, line, positive=True, high=MAX_METRES)
            need = width
        else:
            if "width" in arc:
                w.fail(f"{where}: only a door has a width (this arc is {atype})", line)
            need = MIN_OPEN_WIDTH
        if seg is None or _seg_len(seg) + EPS < need:
            got = "they do not touch" if seg is None else f"they share only {_seg_len(seg):.2f} m"
            w.fail(f"{where}: the areas of {a} and {b} must share a boundary of at least {need:g} m, but {got}", line)
        if atype == "door":
            passage = _centred(seg, width)
        else:
            width, passage = _seg_len(seg), seg
        na, nb = g.nodes[a], g.nodes[b]
        geometric = math.hypot(na["x"] - nb["x"], na["y"] - nb["y"])
        costs = arc.get("costs")
        if costs is None:
            costs = {}
        if not isinstance(costs, dict):
            w.fail(f"{where}: costs must be a mapping of cost kind to number, not {shown(costs)}", line)
        _no_duplicates(w, costs, f"{where}: cost")
        values = {"geometric": geometric, "navigation": None, "crowding": 0.0}
        for kind, value in costs.items():
            if kind not in COST_KINDS:
                w.fail(f"{where}: unknown cost kind {shown(kind)} (known: {', '.join(COST_KINDS)})", line)
            values[kind] = _number(w, f"{where}: cost {kind}", value, line, nonneg=True, high=MAX_COST)
        if values["navigation"] is None:
            values["navigation"] = values["geometric"]
        arc_lines[frozenset((a, b))] = line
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
    expiry = _number(w, "crowding_expiry", data.get("crowding_expiry", 120.0), _line(data, "crowding_expiry"),
                     positive=True, high=MAX_SECONDS)
    rate = _number(w, "learning_rate", data.get("learning_rate", 0.5), _line(data, "learning_rate"),
                   positive=True, high=1.0, bound="in (0, 1]")
    return TopoMap(name=name, graph=g, source=str(source), objects=objects, object_positions=object_positions,
                   crowding_expiry=expiry, learning_rate=rate)


# -- primitives of the paper -----------------------------------------------------


def node_get_type(m: TopoMap, node: str) -> str:
    """The node's type: ``corridor``, ``open_space``, ``room`` or ``cross``.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> node_get_type(m, "west_s"), node_get_type(m, "printer_room")
    ('corridor', 'room')
    """
    return m.check_node(node)["type"]


def node_get_objects(m: TopoMap, node: str) -> list[str]:
    """The objects the node holds, in file order.

    >>> node_get_objects(load_map("scenarios/maps/irst.yaml"), "printer_room")
    ['printer_ux']
    """
    return list(m.check_node(node)["objects"])


def node_get_landmarks(m: TopoMap, node: str) -> list[str]:
    """The landmarks of the node, in file order.

    >>> node_get_landmarks(load_map("scenarios/maps/irst.yaml"), "reception")
    ['desk']
    """
    return list(m.check_node(node)["landmarks"])


def node_get_geometry(m: TopoMap, node: str) -> tuple[tuple[float, float], tuple[float, float]]:
    """``((x, y), (dx, dy))``: the baricenter and the size of the node's rectangle, in metres.

    >>> node_get_geometry(load_map("scenarios/maps/irst.yaml"), "west_s")
    ((0.0, 6.5), (2.0, 7.0))
    """
    n = m.check_node(node)
    return (n["x"], n["y"]), n["size"]


def object_get_position(m: TopoMap, obj: str) -> tuple[float, float] | None:
    """The object's position ``(x, y)``, or None when the map gives it none; :class:`UnknownObject` if no node holds it.

    >>> m = map_from_dict({"nodes": {"a": {"type": "room", "x": 0, "y": 0, "size": [4, 4],
    ...                                    "objects": [{"printer": [1.5, -1]}, "plant"]}}}, "m.yaml")
    >>> object_get_position(m, "printer"), object_get_position(m, "plant")
    ((1.5, -1.0), None)
    """
    object_location(m, obj)
    return m.object_positions.get(obj)


def object_target(m: TopoMap, obj: str, margin: float = 0.35) -> tuple[float, float]:
    """Where a navigation to ``obj`` ends: its position (or its node's centre, without one), moved
    inside its area so that it is at least ``margin`` metres from the area's walls.

    >>> m = map_from_dict({"nodes": {"a": {"type": "room", "x": 0, "y": 0, "size": [4, 4],
    ...                                    "objects": {"printer": [2, 0.5], "plant": None}}}}, "m.yaml")
    >>> object_target(m, "printer"), object_target(m, "plant")
    ((1.65, 0.5), (0.0, 0.0))
    """
    node = object_location(m, obj)
    attrs = m.graph.nodes[node]
    px, py = m.object_positions.get(obj, (attrs["x"], attrs["y"]))
    x0, y0, x1, y1 = rect(attrs)
    mx, my = min(margin, (x1 - x0) / 2), min(margin, (y1 - y0) / 2)
    return (min(max(px, x0 + mx), x1 - mx), min(max(py, y0 + my), y1 - my))


def node_get_accessible_nodes(m: TopoMap, node: str) -> list[str]:
    """The neighbours reached through arcs believed accessible, sorted by id.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> set_arc_inaccessible(m, "x_wc", "west_n1")
    >>> node_get_accessible_nodes(m, "x_wc")
    ['central', 'west_s']
    """
    m.check_node(node)
    return sorted(v for v, e in m.graph.adj[node].items() if e["accessible"])


def arc_get_type(m: TopoMap, a: str, b: str) -> str:
    """The arc's type, ``open`` or ``door`` (either direction)."""
    return m.check_arc(a, b)["type"]


def arc_get_cost(m: TopoMap, a: str, b: str, kind: str) -> float:
    """One of the arc's costs: ``geometric``, ``navigation`` or ``crowding`` (learned included).

    Raises ``ValueError`` for another kind.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> arc_get_cost(m, "reception", "west_s", "geometric"), arc_get_cost(m, "east_n", "x_ec", "crowding")
    (6.5, 2.5)
    """
    e = m.check_arc(a, b)
    if kind not in COST_KINDS:
        raise MapValueError(f"unknown cost kind {kind!r} (known: {', '.join(COST_KINDS)})")
    return e[kind]


def arc_get_crowding(m: TopoMap, a: str, b: str) -> float:
    """The arc's crowding cost: the map's prior plus what was learned."""
    return m.check_arc(a, b)["crowding"]


def arc_get_passage(m: TopoMap, a: str, b: str):
    """The opening between the two areas, ``((x1, y1), (x2, y2))``: a door's centred span or the shared boundary."""
    return m.check_arc(a, b)["passage"]


def crowding_observation(m: TopoMap, term: str) -> float:
    """The crowding a ``crowding`` description reports: its first numeric argument, else the map's default.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> crowding_observation(m, "crowding(6)"), crowding_observation(m, "crowding")
    (6.0, 5.0)
    """
    inner = term[term.find("(") + 1 :] if "(" in term else ""
    found = _NUMBER.search(inner)
    return float(found.group(0)) if found else m.default_crowd_observation


def learn_crowding(m: TopoMap, a: str, b: str, observed: float) -> float:
    """Fold one crowding observation into the arc's learned cost; return the new learned cost.

    The update is the exponential moving average
    ``learned <- learned + m.learning_rate * (observed - learned)``, and the
    arc's ``crowding`` cost becomes ``prior_crowding + learned_crowding``.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> learn_crowding(m, "central", "x_wc", 4.0), learn_crowding(m, "central", "x_wc", 4.0)
    (2.0, 3.0)
    >>> arc_get_crowding(m, "central", "x_wc")  # prior 1.0 + learned 3.0
    4.0
    """
    e = m.check_arc(a, b)
    observed = float(observed)
    if not observed >= 0 or math.isinf(observed):
        raise MapValueError(f"arc {a}-{b}: a crowding observation is a finite number >= 0, not {observed!r}")
    e["learned_crowding"] += m.learning_rate * (observed - e["learned_crowding"])
    e["crowding"] = e["prior_crowding"] + e["learned_crowding"]
    return e["learned_crowding"]


def arc_add_failure_description(m: TopoMap, a: str, b: str, description, *, time: float | None = None) -> Failure:
    """Store a time-stamped failure description on the arc, and learn from a ``crowding`` one.

    Parameters
    ----------
    description : str, tuple or Failure
        A term's text (``"fixed_obstacle"``, ``"crowding(6)"``), a tuple whose
        first item is the kind, or a ready :class:`Failure` (its time is kept).
    time : float, optional
        When it happened; default ``m.now``.

    Returns
    -------
    Failure
        The stored record. Accessibility does not change until
        :func:`revise_arcs_accessibility` (or an explicit ``set_arc_*``).

    Examples
    --------
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle(box)", time=12.0)
    Failure(kind='fixed_obstacle', time=12.0, term='fixed_obstacle(box)', details=())
    """
    e = m.check_arc(a, b)
    if isinstance(description, Failure):
        rec = replace(description, seq=m.next_seq())
    elif time is not None and (isinstance(time, bool) or not math.isfinite(float(time))):
        raise MapValueError(f"arc {a}-{b}: a failure's time is a finite number of seconds, not {time!r}")
    else:
        kind = description_kind(description)
        t = m.now if time is None else float(time)
        if isinstance(description, (tuple, list)):
            args = tuple(description[1:])
            term = f"{kind}({','.join(map(str, args))})" if args else kind
            rec = Failure(kind, t, term, args, seq=m.next_seq())
        else:
            rec = Failure(kind, t, str(description).strip(), seq=m.next_seq())
    if rec.kind == "crowding":
        learn_crowding(m, a, b, crowding_observation(m, rec.term))  # raises before anything is stored
    e["failures"].append(rec)
    return rec


def arc_get_failure_descriptions(m: TopoMap, a: str, b: str) -> list[Failure]:
    """The failure records stored on the arc, in the order they were added."""
    return list(m.check_arc(a, b)["failures"])


def set_arc_inaccessible(m: TopoMap, a: str, b: str, *, time: float | None = None) -> None:
    """Believe the arc inaccessible now; the record keeps it so through belief revision."""
    e = m.check_arc(a, b)
    e["overrides"].append(Override("set_inaccessible", m.now if time is None else float(time), m.next_seq()))
    e["accessible"] = False


def set_arc_accessible(m: TopoMap, a: str, b: str, *, time: float | None = None) -> None:
    """Believe the arc accessible now, forgetting every earlier blocking record."""
    e = m.check_arc(a, b)
    e["overrides"].append(Override("set_accessible", m.now if time is None else float(time), m.next_seq()))
    e["accessible"] = True


def arc_accessible(m: TopoMap, a: str, b: str) -> bool:
    """Whether the arc is currently believed accessible."""
    return m.check_arc(a, b)["accessible"]


def object_location(m: TopoMap, obj: str) -> str:
    """The node that holds the object; :class:`UnknownObject` if none does.

    >>> object_location(load_map("scenarios/maps/irst.yaml"), "printer_ux")
    'printer_room'
    """
    try:
        return m.objects[obj]
    except (KeyError, TypeError):
        raise UnknownObject(obj, m.objects, nodes=m.graph) from None


def arc_records(e: dict) -> list:
    """An arc's failures and overrides merged in (time, order of addition) order."""
    return sorted([*e["failures"], *e["overrides"]], key=lambda r: (r.time, r.seq))


def _fold_accessibility(e: dict, now: float, expiry: float) -> bool:
    return _fold(arc_records(e), now, expiry)


def _fold(records, now: float, expiry: float) -> bool:
    """Whether the records (in time order) leave their arc or transit passable at ``now``."""
    blocked_until = -math.inf  # fixed/manual blocks are +inf
    for rec in records:
        if rec.time > now:
            break
        if rec.kind in ("fixed_obstacle", "set_inaccessible"):
            blocked_until = math.inf
        elif rec.kind == "crowding":
            blocked_until = max(blocked_until, rec.time + expiry)
        elif rec.kind in ("cleared", "set_accessible"):
            blocked_until = -math.inf
    return now >= blocked_until


def revise_arcs_accessibility(m: TopoMap, now: float | None = None) -> list[tuple[str, str]]:
    """Recompute every arc's accessibility from its records (rule table in the module docstring).

    Parameters
    ----------
    now : float, optional
        The simulated time to revise at; it becomes ``m.now``. Default ``m.now``.
        Records later than ``now`` are ignored.

    Returns
    -------
    list of (str, str)
        The arcs whose belief changed, each as a sorted pair, sorted.

    Examples
    --------
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> _ = arc_add_failure_description(m, "central", "x_wc", "crowding", time=10.0)
    >>> revise_arcs_accessibility(m, 20.0), arc_accessible(m, "central", "x_wc")
    ([('central', 'x_wc')], False)
    >>> revise_arcs_accessibility(m, 130.0), arc_accessible(m, "central", "x_wc")
    ([('central', 'x_wc')], True)
    """
    if now is not None:
        m.now = float(now)
    changed = []
    for a, b, e in m.graph.edges(data=True):
        acc = _fold_accessibility(e, m.now, m.crowding_expiry)
        if acc != e["accessible"]:
            e["accessible"] = acc
            changed.append(tuple(sorted((a, b))))
    revise_transits(m)
    return sorted(changed)


def node_at(m: TopoMap, x: float, y: float) -> str | None:
    """The node whose rectangle contains the point (the smallest, on a shared boundary), or None.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> node_at(m, 0.0, 6.0), node_at(m, 0.0, 3.0), node_at(m, 100.0, 0.0)
    ('west_s', 'west_s', None)
    """
    best, best_area = None, math.inf
    for nid, attrs in m.graph.nodes(data=True):
        x0, y0, x1, y1 = rect(attrs)
        if x0 - EPS <= x <= x1 + EPS and y0 - EPS <= y <= y1 + EPS:
            area = (x1 - x0) * (y1 - y0)
            if area < best_area or (area == best_area and nid < best):
                best, best_area = nid, area
    return best


# -- located obstacles: transits through an area ------------------------------------------
#
# A located obstacle stands inside an area, between two of its passages: the robot entered the
# area by one and could not reach the other. It does not make an arc inaccessible (the passages
# on either side of it stay usable); it blocks the *transits* through the area that cross it: a
# pair {p, q} of the area's neighbours is blocked when a robot entering by the passage to p cannot
# leave by the passage to q (nor the other way round). The planners search over (area, arrived-by)
# states where an area has blocked transits (planning.planners.core.TransitStates).


def _passage_midpoint(m: TopoMap, area: str, n: str) -> tuple[float, float]:
    (x1, y1), (x2, y2) = m.graph.edges[area, n]["passage"]
    return ((x1 + x2) / 2, (y1 + y2) / 2)


def _transit_axis(m: TopoMap, area: str, entry: str, exit: str) -> int:
    """0 (x) or 1 (y): the area's long axis, or for a square one the axis entry and exit lie along."""
    dx, dy = m.graph.nodes[area]["size"]
    if abs(dx - dy) > EPS:
        return 0 if dx > dy else 1
    pe, px = _passage_midpoint(m, area, entry), _passage_midpoint(m, area, exit)
    return 0 if abs(pe[0] - px[0]) >= abs(pe[1] - px[1]) else 1


def transits_crossing(m: TopoMap, area: str, entry: str, exit: str) -> frozenset:
    """The transits through ``area`` that an obstacle between its passages to ``entry`` and ``exit`` blocks.

    Along the area's long axis (for a square area, the axis along which the two
    passages lie apart), the obstacle stands somewhere between the midpoint of
    the passage to ``entry`` and that of the passage to ``exit``. It surely cuts
    every transit from a passage at or beyond ``entry``'s (on ``entry``'s side)
    to a passage at or beyond ``exit``'s: those pairs are returned, each as a
    ``frozenset({p, q})``. Passages between the two may lie on either side of
    the obstacle: their transits stay open (the map believes what it has not
    seen fail). When the two passages face each other (their midpoints less
    than :data:`TRANSIT_TOLERANCE` apart along the axis), only that transit.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> sorted(sorted(p) for p in transits_crossing(m, "central", "x_wc", "lab"))
    [['lab', 'x_wc'], ['office_c1', 'x_wc'], ['x_ec', 'x_wc']]
    """
    m.check_arc(area, entry)
    m.check_arc(area, exit)
    if entry == exit:
        raise MapValueError(f"area {area}: a transit joins two different passages, not {entry} to itself",
                            domain="transit")
    axis = _transit_axis(m, area, entry, exit)
    pos = {n: _passage_midpoint(m, area, n)[axis] for n in m.graph.adj[area]}
    pe, px = pos[entry], pos[exit]
    if abs(pe - px) < TRANSIT_TOLERANCE:
        return frozenset((frozenset((entry, exit)),))
    sign = 1.0 if px > pe else -1.0  # the direction from entry to exit along the axis
    near = [n for n, p in pos.items() if sign * (p - pe) <= TRANSIT_TOLERANCE]
    far = [n for n, p in pos.items() if sign * (p - px) >= -TRANSIT_TOLERANCE]
    return frozenset(frozenset((p, q)) for p in near for q in far if p != q)


def _check_transit(m: TopoMap, area: str, frm: str, to: str) -> None:
    m.check_arc(area, frm)
    m.check_arc(area, to)
    if frm == to:
        raise MapValueError(f"area {area}: a transit joins two different passages, not {frm} to itself",
                            domain="transit")


def block_transit(m: TopoMap, area: str, frm: str, to: str, description="fixed_obstacle", *,
                  time: float | None = None) -> Obstacle:
    """Record a located obstacle inside ``area``, between its passages to ``frm`` and ``to``, and believe it.

    The belief changes at once (the transits :func:`transits_crossing` gives
    are blocked) and follows the revision rules of an arc's records: a
    ``fixed_obstacle`` (or any blocking description) holds until
    :func:`unblock_transit`; a ``crowding`` one expires after
    ``m.crowding_expiry`` seconds (at the next :func:`revise_arcs_accessibility`);
    ``cleared`` unblocks. No arc changes: the area's passages stay accessible.

    Parameters
    ----------
    area, frm, to : str
        The area, and two of its neighbours: the robot came from ``frm`` and
        could not reach the passage to ``to``.
    description : str or tuple
        The description's text or a tuple whose first item is its kind
        (``"fixed_obstacle(obstacle)"``, ``("crowding", 4)``).
    time : float, optional
        When; default ``m.now``.

    Raises
    ------
    UnknownNode, UnknownArc
        When ``frm`` or ``to`` is not a neighbour of ``area``.
    MapValueError
        When ``frm == to``, or the time is not finite.

    Examples
    --------
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> m.now = 30.0
    >>> block_transit(m, "north", "x_nw", "office_n1")
    Obstacle(area='north', entry='x_nw', exit='office_n1', kind='fixed_obstacle', time=30.0, term='fixed_obstacle')
    >>> transit_blocked(m, "north", "x_nw", "x_ne"), transit_blocked(m, "north", "x_ne", "office_n1")
    (True, False)
    """
    _check_transit(m, area, frm, to)
    if time is not None and (isinstance(time, bool) or not math.isfinite(float(time))):
        raise MapValueError(f"area {area}: an obstacle's time is a finite number of seconds, not {time!r}")
    t = m.now if time is None else float(time)
    kind = description_kind(description)
    if isinstance(description, (tuple, list)):
        args = tuple(description[1:])
        term = f"{kind}({','.join(map(str, args))})" if args else kind
    else:
        term = str(description).strip()
    rec = Obstacle(area, frm, to, kind, t, term, seq=m.next_seq())
    m.obstacles.append(rec)
    _revise_area(m, area, m.now)
    return rec


def unblock_transit(m: TopoMap, area: str, frm: str, to: str, *, time: float | None = None) -> Obstacle:
    """Believe the transit through ``area`` between ``frm`` and ``to`` clear again (a ``cleared`` record).

    It forgets the earlier records of the same transit (either direction), as
    ``set_arc_accessible`` does for an arc.

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> _ = block_transit(m, "central", "x_wc", "lab")
    >>> _ = unblock_transit(m, "central", "lab", "x_wc")
    >>> transit_blocked(m, "central", "x_wc", "lab"), m.blocked
    (False, {})
    """
    return block_transit(m, area, frm, to, "cleared", time=time)


def transit_blocked(m: TopoMap, area: str, frm: str, to: str) -> bool:
    """Whether the map believes ``area`` cannot be crossed from its passage to ``frm`` to its passage to ``to``."""
    _check_transit(m, area, frm, to)
    return frozenset((frm, to)) in m.blocked.get(area, ())


def blocked_transits(m: TopoMap, area: str | None = None) -> list[tuple[str, str, str]]:
    """The transits believed blocked, as sorted ``(area, p, q)`` triples with ``p < q`` (of one area if given).

    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> _ = block_transit(m, "west_n1", "x_wc", "west_n2")
    >>> blocked_transits(m)
    [('west_n1', 'west_n2', 'x_wc')]
    """
    if area is not None:
        m.check_node(area)
    areas = [area] if area is not None else sorted(m.blocked)
    return sorted((a, *sorted(pair)) for a in areas for pair in m.blocked.get(a, ()))


def located_obstacles(m: TopoMap, area: str | None = None) -> list[Obstacle]:
    """The located-obstacle records, in the order they were added (of one area if given)."""
    if area is not None:
        m.check_node(area)
    return [r for r in m.obstacles if area is None or r.area == area]


def _revise_area(m: TopoMap, area: str, now: float) -> None:
    by_transit: dict = {}
    for rec in sorted((r for r in m.obstacles if r.area == area), key=lambda r: (r.time, r.seq)):
        by_transit.setdefault(rec.transit, []).append(rec)
    pairs = set()
    for recs in by_transit.values():
        if _transit_blocked_at(recs, now, m.crowding_expiry):
            first = recs[-1]
            pairs |= transits_crossing(m, area, first.entry, first.exit)
    if pairs:
        m.blocked[area] = frozenset(pairs)
    else:
        m.blocked.pop(area, None)


def _transit_blocked_at(records, now: float, expiry: float) -> bool:
    """The fold of one transit's records (in time order): an arc's rules, every description but
    ``crowding`` (temporary) and ``cleared`` blocking for good (recording one is believing it)."""
    until = -math.inf
    for rec in records:
        if rec.time > now:
            break
        if rec.kind == "crowding":
            until = max(until, rec.time + expiry)
        elif rec.kind in ("cleared", "set_accessible"):
            until = -math.inf
        else:
            until = math.inf
    return now < until


def revise_transits(m: TopoMap, now: float | None = None) -> list[tuple[str, str, str]]:
    """Recompute the blocked transits from the located-obstacle records, at ``now`` (default ``m.now``).

    Each transit's records (by area and pair of passages, either direction) are
    folded with the rules of an arc's (the module docstring's table).

    Returns
    -------
    list of (str, str, str)
        The transits whose belief changed, as sorted ``(area, p, q)`` triples.
    """
    if now is not None:
        m.now = float(now)
    before = set(blocked_transits(m))
    for area in {r.area for r in m.obstacles} | set(m.blocked):
        _revise_area(m, area, m.now)
    return sorted(before ^ set(blocked_transits(m)))

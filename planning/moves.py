"""Move operations (the paper, section 7): describe a path as a person would.

Two operations, with the paper's vocabulary:

``follow_to(Nth, Kind, Side)``
    walk straight ahead, counting what you pass, and stop at the ``Nth`` thing of
    kind ``Kind`` on side ``Side``: "follow the corridor to the 2nd corridor on the
    left" is ``follow_to(2, corridor, left)``.
``turn_to(Side)``
    turn on the spot, a quarter turn to the ``left`` or to the ``right``.

Semantics
---------
The map's areas are axis-aligned rectangles and every arc is an *opening* (the
passage segment of the arc) on one side of each of its two rectangles. The robot's
state is the node it is in, a point ``P`` in it and a heading, one of
north/east/south/west. Relative to the heading, an opening of the current node is
*ahead*, *left*, *right* or *behind* according to the side of the rectangle it lies
on (a cross's corridor "on the left" is the one through the cross's left side).

Walking straight (``follow_to``) is the ray from ``P`` along the heading. In each
node it passes the node's left and right openings in order of their midpoints'
distance along the heading (left before right at equal distance), counting only
those strictly ahead of ``P``; then it reaches the side ahead, and goes on into the
next node if the ray hits an opening there (the one whose passage contains the ray,
the nearest midpoint and then the smaller id if two touch); otherwise the way ahead
ends. Each opening passed is an *event* on side left/right, entering the next node
is an event on side ``ahead``; an event has two kinds, the type of the node beyond
the opening (``corridor``, ``open_space``, ``room``, ``cross``) and the arc's type
(``open``, ``door``). ``follow_to(N, Kind, Side)`` counts the events of kind
``Kind`` on side ``Side`` (``any``: on every side), ordinals from 1, and stops at the
``N``-th:

* a left or right opening: the robot stays in that node, beside the opening (``P``
  moves along the heading to the opening's midpoint), so that ``turn_to`` that side
  faces it;
* an ``ahead`` event: the robot is in the node it entered, at the point where it
  entered (in a cross, a junction, at the cross's middle on the ray).

If the way ahead ends first, the move is impossible and :func:`moves_to_path` raises
:class:`~planning.errors.MoveError` saying which move and why, e.g. ``move 2
follow_to(2,corridor,left): no 2nd corridor on the left after x_wc``. Behind
openings and openings of the side ahead that the ray misses are never counted.

At the start (:func:`moves_to_path`) the robot is at ``start``'s baricenter facing
a compass direction, or, facing a neighbour, on the line that meets the middle of
the opening to it, at the baricenter's depth. :func:`path_to_moves` finds, by a
breadth-first search over the robot's states that simulates the moves exactly as
:func:`moves_to_path` does, a shortest sequence of moves that yields the path
(starting at ``path[0]`` facing ``path[1]``), so that
``moves_to_path(m, p[0], p[1], path_to_moves(m, p)) == p``. Among equally short
sequences it returns the first found, trying follows (nearest stop first; for one
stop, ``left``/``right`` before ``ahead`` before ``any``, then node type before arc
type) before turns (left, then right).

Move operations describe the building, so they see every arc, whether or not it
is believed accessible.

Examples
--------
The shape of the paper's figure 4 (the map of the tests,
``tests/data/maps/figure4.yaml``): the corridor ``c1`` runs north to the cross
``x1``, where a corridor leaves on the left; ``c2`` goes on to ``x2``, where ``c3``
leaves on the left; ``c3`` has doors. The paper's moves give the path
⟨c1, x1, c2, x2, c3⟩ (the paper prints the last node as x3; its figure is lost):

>>> from planning.map import load_map
>>> m = load_map("tests/data/maps/figure4.yaml")
>>> moves = [follow_to(2, "corridor", "left"), turn_to("left"), follow_to(1, "door", "any")]
>>> moves_to_path(m, "c1", "x1", moves)
['c1', 'x1', 'c2', 'x2', 'c3']
>>> print(describe_moves(moves))
Follow the corridor to the second corridor on the left, turn left, follow it to the first door.
>>> [str(mv) for mv in path_to_moves(m, ['c1', 'x1', 'c2', 'x2', 'c3'])]
['follow_to(2,corridor,left)', 'turn_to(left)', 'follow_to(1,corridor,ahead)']
>>> moves_to_path(m, "c1", "x1", [follow_to(3, "corridor", "left")])
Traceback (most recent call last):
...
planning.errors.MoveError: move 1 follow_to(3,corridor,left): no 3rd corridor on the left after c1 (found 2 before the way ahead ends at x2)
"""

from __future__ import annotations

import re
from collections import deque
from dataclasses import dataclass
from typing import Iterator, NamedTuple, Sequence, Union

from .errors import MoveError
from .map import ARC_TYPES, NODE_TYPES, TopoMap, rect

__all__ = [
    "SIDES",
    "TURN_SIDES",
    "MOVE_KINDS",
    "COMPASS",
    "FollowTo",
    "TurnTo",
    "follow_to",
    "turn_to",
    "parse_move",
    "moves_to_path",
    "path_to_moves",
    "describe_moves",
]

SIDES = ("left", "right", "ahead", "any")
TURN_SIDES = ("left", "right")
MOVE_KINDS = NODE_TYPES + ARC_TYPES
COMPASS = ("north", "east", "south", "west")
_DIRS = ((0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0))  # by heading index, as COMPASS
_EPS = 1e-6
_MAX_STATES = 200_000


@dataclass(frozen=True)
class FollowTo:
    """``follow_to(nth, kind, side)``: walk ahead to the nth ``kind`` on ``side`` (see the module doc)."""

    nth: int
    kind: str
    side: str = "any"

    def __post_init__(self):
        if isinstance(self.nth, bool) or not isinstance(self.nth, int) or self.nth < 1:
            raise MoveError(f"follow_to: the ordinal must be a positive integer, not {self.nth!r}")
        if self.kind not in MOVE_KINDS:
            raise MoveError(f"follow_to: unknown kind {self.kind!r} (known: {', '.join(MOVE_KINDS)})")
        if self.side not in SIDES:
            raise MoveError(f"follow_to: unknown side {self.side!r} (known: {', '.join(SIDES)})")

    def __str__(self):
        return f"follow_to({self.nth},{self.kind},{self.side})"


@dataclass(frozen=True)
class TurnTo:
    """``turn_to(side)``: a quarter turn on the spot to the ``left`` or ``right``."""

    side: str

    def __post_init__(self):
        if self.side not in TURN_SIDES:
            raise MoveError(f"turn_to: the side must be left or right, not {self.side!r}")

    def __str__(self):
        return f"turn_to({self.side})"


Move = Union[FollowTo, TurnTo]


def follow_to(nth: int, kind: str, side: str = "any") -> FollowTo:
    """The move ``follow_to(nth, kind, side)``."""
    return FollowTo(nth, kind, side)


def turn_to(side: str) -> TurnTo:
    """The move ``turn_to(side)``."""
    return TurnTo(side)


_TEXT = re.compile(r"^\s*(follow_to|turn_to)\s*\((.*)\)\s*$")


def parse_move(move) -> Move:
    """A move from a move object, a tuple ``("follow_to", 2, "corridor", "left")`` or text ``"turn_to(left)"``.

    >>> parse_move("follow_to(2, corridor, left)"), parse_move(("turn_to", "right"))
    (FollowTo(nth=2, kind='corridor', side='left'), TurnTo(side='right'))
    """
    if isinstance(move, (FollowTo, TurnTo)):
        return move
    if isinstance(move, str):
        mt = _TEXT.match(move)
        if not mt:
            raise MoveError(f"{move!r} is not a move (follow_to(Nth, Kind, Side) or turn_to(Side))")
        args = [a.strip() for a in mt.group(2).split(",")] if mt.group(2).strip() else []
        name = mt.group(1)
        if name == "follow_to" and args:
            try:
                args[0] = int(args[0])
            except ValueError:
                raise MoveError(f"{move!r}: the ordinal {args[0]!r} is not an integer") from None
        move = (name, *args)
    if isinstance(move, (tuple, list)) and move:
        name, *args = move
        if name == "follow_to" and len(args) in (2, 3):
            return FollowTo(*args)
        if name == "turn_to" and len(args) == 1:
            return TurnTo(*args)
    raise MoveError(f"{move!r} is not a move (follow_to(Nth, Kind, Side) or turn_to(Side))")


# -- geometry of openings ------------------------------------------------------------


class _Opening(NamedTuple):
    nbr: str
    side: int  # heading index of the rectangle side it lies on
    lo: float  # extent along the side (x for north/south sides, y for east/west)
    hi: float
    mid: tuple  # passage midpoint
    node_type: str
    arc_type: str


class _Geometry:
    """Per-node openings, computed once per map (cached on the map object)."""

    def __init__(self, m: TopoMap):
        g = m.graph
        self.rects = {n: rect(d) for n, d in g.nodes(data=True)}
        self.types = {n: d["type"] for n, d in g.nodes(data=True)}
        self.centre = {n: (d["x"], d["y"]) for n, d in g.nodes(data=True)}
        self.openings: dict[str, list[_Opening]] = {n: [] for n in g}
        for a, b, e in g.edges(data=True):
            for u, v in ((a, b), (b, a)):
                self.openings[u].append(self._opening(u, v, e))
        for ops in self.openings.values():
            ops.sort(key=lambda o: o.nbr)

    def _opening(self, u, v, e):
        (x1, y1), (x2, y2) = e["passage"]
        x0, y0, xa, ya = self.rects[u]
        mid = ((x1 + x2) / 2, (y1 + y2) / 2)
        if abs(y1 - y2) <= _EPS:  # horizontal passage: north or south side
            side = 0 if abs(y1 - ya) <= abs(y1 - y0) else 2
            lo, hi = sorted((x1, x2))
        else:
            side = 1 if abs(x1 - xa) <= abs(x1 - x0) else 3
            lo, hi = sorted((y1, y2))
        return _Opening(v, side, lo, hi, mid, self.types[v], e["type"])

    def opening(self, u, v):
        for o in self.openings[u]:
            if o.nbr == v:
                return o
        raise MoveError(f"no arc between {u!r} and {v!r}")


def _geometry(m: TopoMap) -> _Geometry:
    key = (id(m.graph), m.graph.number_of_nodes(), m.graph.number_of_edges())
    cached = getattr(m, "_moves_geometry", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    geo = _Geometry(m)
    try:
        m._moves_geometry = (key, geo)
    except AttributeError:  # pragma: no cover - a map type without a __dict__
        pass
    return geo


class _State(NamedTuple):
    node: str
    x: float
    y: float
    h: int  # heading index into COMPASS


def _depth_axis(h):
    return 1 if h in (0, 2) else 0  # north/south: y is the depth, x the lateral coordinate


class _Event(NamedTuple):
    side: str  # left, right, ahead
    opening: _Opening
    stop: _State  # the robot's state if the move stops here


def _walk(geo: _Geometry, st: _State) -> Iterator[_Event]:
    """The events of walking straight ahead from ``st``, in order (see the module doc)."""
    node, x, y, h = st
    dx, dy = _DIRS[h]
    left, right = (h + 3) % 4, (h + 1) % 4
    axis = _depth_axis(h)
    seen = {node}
    while True:
        d0 = x * dx + y * dy
        beside = []
        for o in geo.openings[node]:
            if o.side == left or o.side == right:
                d = o.mid[0] * dx + o.mid[1] * dy
                if d > d0 + _EPS:
                    beside.append((d, 0 if o.side == left else 1, o))
        beside.sort(key=lambda t: (t[0], t[1], t[2].nbr))
        for d, s, o in beside:
            stop = _State(node, o.mid[0], y, h) if axis == 0 else _State(node, x, o.mid[1], h)
            yield _Event("left" if s == 0 else "right", o, stop)
        lat = y if axis == 0 else x
        hit = None
        for o in geo.openings[node]:
            if o.side == h and o.lo - _EPS <= lat <= o.hi + _EPS:
                key = (abs((o.mid[1] if axis == 0 else o.mid[0]) - lat), o.nbr)
                if hit is None or key < hit[0]:
                    hit = (key, o)
        if hit is None:
            return
        o = hit[1]
        if o.nbr in seen:  # cannot happen on valid maps (a ray enters a rectangle once)
            return
        seen.add(o.nbr)
        x0, y0, x1, y1 = geo.rects[node]
        boundary = (y1, x1, y0, x0)[h]
        if axis == 0:
            x = boundary
        else:
            y = boundary
        node = o.nbr
        stop = _State(node, x, y, h)
        if geo.types[node] == "cross":  # a cross is a junction: the robot stops at its middle
            c = geo.centre[node]
            stop = stop._replace(x=c[0]) if axis == 0 else stop._replace(y=c[1])
        yield _Event("ahead", o, stop)


def _matches(ev: _Event, kind: str, side: str) -> bool:
    return (side == "any" or side == ev.side) and (kind == ev.opening.node_type or kind == ev.opening.arc_type)


def _start_state(m: TopoMap, geo: _Geometry, start: str, facing) -> _State:
    m.check_node(start)
    cx, cy = geo.centre[start]
    if isinstance(facing, str) and m.graph.has_edge(start, facing):
        o = geo.opening(start, facing)
        if _depth_axis(o.side) == 1:
            return _State(start, o.mid[0], cy, o.side)
        return _State(start, cx, o.mid[1], o.side)
    if facing in COMPASS:
        return _State(start, cx, cy, COMPASS.index(facing))
    raise MoveError(
        f"facing {facing!r} is neither a neighbour of {start!r} nor a compass direction ({', '.join(COMPASS)})"
    )


# -- words ----------------------------------------------------------------------------

_ORDINAL_WORDS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth")
_KIND_WORDS = {"open_space": "open space", "open": "opening"}


def _ordinal(n: int) -> str:
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def _ordinal_word(n: int) -> str:
    return _ORDINAL_WORDS[n - 1] if n <= len(_ORDINAL_WORDS) else _ordinal(n)


def _side_phrase(side: str) -> str:
    return {"left": " on the left", "right": " on the right", "ahead": " ahead", "any": ""}[side]


def _what(mv: FollowTo, ordinal) -> str:
    return f"{ordinal(mv.nth)} {_KIND_WORDS.get(mv.kind, mv.kind)}{_side_phrase(mv.side)}"


def describe_moves(moves: Sequence) -> str:
    """An English route description of a sequence of moves.

    The first follow reads "Follow the corridor to ...", a follow after a turn
    "follow it to ...", a follow after a follow "continue to ..."; a turn reads
    "turn left" / "turn right".

    >>> describe_moves([follow_to(1, "cross", "ahead"), follow_to(2, "door", "right")])
    'Follow the corridor to the first cross ahead, continue to the second door on the right.'
    >>> describe_moves([])
    'Stay where you are.'
    """
    moves = [parse_move(mv) for mv in moves]
    if not moves:
        return "Stay where you are."
    parts = []
    prev = None
    for mv in moves:
        if isinstance(mv, TurnTo):
            parts.append(f"turn {mv.side}")
        else:
            lead = "follow the corridor to" if prev is None else ("follow it to" if isinstance(prev, TurnTo) else "continue to")
            parts.append(f"{lead} the {_what(mv, _ordinal_word)}")
        prev = mv
    text = ", ".join(parts) + "."
    return text[0].upper() + text[1:]


# -- simulation ---------------------------------------------------------------------------


def moves_to_path(m: TopoMap, start: str, facing, moves: Sequence) -> list[str]:
    """Simulate the moves on the map from ``start`` and return the node path.

    Parameters
    ----------
    start
        The node the robot is in.
    facing
        A neighbour of ``start`` (the robot faces the opening to it) or a compass
        direction ``north``, ``east``, ``south``, ``west`` (a neighbour whose id is a
        compass name, such as IRST's ``north`` corridor, is taken as the neighbour).
    moves
        Move objects (:func:`follow_to`, :func:`turn_to`), tuples or texts
        (:func:`parse_move`).

    Raises
    ------
    UnknownNode
        When ``start`` is not a node.
    MoveError
        On a bad move or facing, or an impossible move: the message names the move
        (its position, from 1, and its text) and says why.
    """
    geo = _geometry(m)
    st = _start_state(m, geo, start, facing)
    path = [start]
    for i, raw in enumerate(moves, 1):
        mv = parse_move(raw)
        if isinstance(mv, TurnTo):
            st = st._replace(h=(st.h + (3 if mv.side == "left" else 1)) % 4)
            continue
        count = 0
        entered = []
        last = st.node
        for ev in _walk(geo, st):
            if ev.side == "ahead":
                entered.append(ev.opening.nbr)
                last = ev.opening.nbr
            if _matches(ev, mv.kind, mv.side):
                count += 1
                if count == mv.nth:
                    st = ev.stop
                    path.extend(entered)
                    break
        else:
            raise MoveError(
                f"move {i} {mv}: no {_what(mv, _ordinal)} after {st.node} "
                f"(found {count} before the way ahead ends at {last})"
            )
    return path


def _key(i, st):
    return (i, st.node, round(st.x, 6), round(st.y, 6), st.h)


def path_to_moves(m: TopoMap, path: Sequence[str]) -> list[Move]:
    """A shortest sequence of moves that describes ``path``, starting at ``path[0]`` facing ``path[1]``.

    ``moves_to_path(m, path[0], path[1], path_to_moves(m, path)) == path``. A
    one-node path needs no moves. See the module doc for the search and its
    tie-breaking.

    Raises
    ------
    UnknownNode, UnknownArc
        When a node is unknown or two consecutive nodes are not joined by an arc.
    MoveError
        When no sequence of moves describes the path.
    """
    path = list(path)
    if not path:
        raise MoveError("path_to_moves: the path is empty")
    for u, v in zip(path, path[1:]):
        m.check_arc(u, v)
    m.check_node(path[0])
    if len(path) == 1:
        return []
    geo = _geometry(m)
    last = len(path) - 1
    st0 = _start_state(m, geo, path[0], path[1])
    start = (0, st0)
    parents = {_key(0, st0): None}
    queue = deque([start])
    while queue:
        i, st = queue.popleft()
        here = _key(i, st)
        for j, nst, mv in _successors(geo, path, i, st):
            k = _key(j, nst)
            if k in parents:
                continue
            parents[k] = (here, mv)
            if j == last:
                moves = []
                while parents[k] is not None:
                    k, mv = parents[k]
                    moves.append(mv)
                moves.reverse()
                return moves
            if len(parents) > _MAX_STATES:
                raise MoveError(f"path_to_moves: gave up after {_MAX_STATES} robot states on {path}")
            queue.append((j, nst))
    raise MoveError(f"no sequence of moves describes the path {', '.join(path)}")


def _successors(geo, path, i, st):
    """(path index, state, move) reachable by one move: follows (nearest stop first), then turns."""
    counts: dict[tuple, int] = {}
    best: dict[tuple, tuple] = {}  # state key -> (preference, j, state, move), in order of first stop
    j = i
    for ev in _walk(geo, st):
        if ev.side == "ahead":
            if j + 1 < len(path) and ev.opening.nbr == path[j + 1]:
                j += 1
            else:
                break
        o = ev.opening
        k = _key(j, ev.stop)
        for kind, side in ((o.node_type, ev.side), (o.node_type, "any"), (o.arc_type, ev.side), (o.arc_type, "any")):
            n = counts[kind, side] = counts.get((kind, side), 0) + 1
            pref = (0 if side in TURN_SIDES else 1 if side == "ahead" else 2, 0 if kind in NODE_TYPES else 1)
            if k not in best or pref < best[k][0]:
                best[k] = (pref, j, ev.stop, FollowTo(n, kind, side))
    for _, j2, nst, mv in best.values():
        yield j2, nst, mv
    for side in TURN_SIDES:
        yield i, st._replace(h=(st.h + (3 if side == "left" else 1)) % 4), TurnTo(side)

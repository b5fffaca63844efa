"""Weight functions: what an arc costs a planner, and whether the planner may use it.

A weight is a function ``weight(u, v, e) -> cost | None`` of an arc from ``u`` to
``v`` and its attribute dict ``e``; ``None`` hides the arc from the search (the
contract of networkx's weight functions). This is how every planner sees only
the arcs believed accessible, how :func:`~planning.planners.shortest_path_avoiding`
keeps out of some areas and how Yen's spur searches leave the arcs already
taken: weights wrapping weights, one search (:mod:`planning.planners.core`).

* :class:`ArcCost` -- one cost kind of an accessible arc (the core reads it
  inline: the fast path);
* :class:`GivenCost` -- the cost an adjacency's arcs already carry (inline too);
* :func:`cost_weight` -- a cost specification (a kind or a weighted combination,
  see :func:`cost_terms`) over accessible arcs;
* :func:`lexicographic` -- a pair of weights compared lexicographically (the
  least crowded path, ties broken by length);
* :func:`avoiding` -- a weight that also hides the arcs into some nodes and some
  directed arcs;
* :class:`TurnStates` and :func:`turn_weight` -- the (node, previous node) state
  space in which a turn's penalty is the cost of an arc;
* :class:`TransitStates` and :func:`on_states` -- the (node, arrived-by) state
  space in which the transits through an area that a located obstacle blocks
  are missing (:func:`planning.map.block_transit`).

Costs are floats, unless the weight says otherwise: a weight may carry
``zero`` (the distance of a source) and ``add(distance, cost)`` (how its cost
adds to a distance), as :func:`lexicographic` (pairs) and :func:`turn_weight`
(an arc's cost, then a turn's penalty) do.

Examples
--------
>>> from planning import load_map, set_arc_inaccessible
>>> m = load_map("scenarios/maps/irst.yaml")
>>> e = m.graph.edges["x_wc", "central"]
>>> geometric = ArcCost("geometric")
>>> geometric("x_wc", "central", e) == e["geometric"]
True
>>> avoiding(geometric, nodes={"central"})("x_wc", "central", e) is None
True
>>> set_arc_inaccessible(m, "x_wc", "central")
>>> geometric("x_wc", "central", e) is None
True
"""

from __future__ import annotations

import math
from typing import Callable, Collection, Mapping, Sequence

from .. import validate
from ..errors import PlanningValueError
from ..map import COST_KINDS, TopoMap
from ..transforms import turn_angle

__all__ = [
    "TURN_PENALTY",
    "Weight",
    "ArcCost",
    "GivenCost",
    "TurnStates",
    "TransitStates",
    "on_states",
    "cost_terms",
    "arc_cost",
    "cost_weight",
    "lexicographic",
    "avoiding",
    "turn_weight",
    "turn_start",
    "path_cost",
    "turn_cost",
]

#: Cost of a right-angle turn in :func:`~planning.planners.easiest_path` (linear in the angle).
TURN_PENALTY = 5.0

#: The type of a weight function: ``weight(u, v, e) -> cost | None``, ``None`` hiding the arc.
Weight = Callable[[object, object, dict], object]


# -- cost specifications -----------------------------------------------------------


def cost_terms(cost) -> list[tuple[str, float]]:
    """Normalise a cost specification to a list of (kind, weight) pairs.

    ``cost`` is a kind (``"geometric"``), a ``{kind: weight}`` mapping or a
    sequence of ``(kind, weight)`` pairs; weights are finite and non-negative.

    >>> cost_terms({"geometric": 1, "crowding": 4.0})
    [('geometric', 1.0), ('crowding', 4.0)]
    >>> cost_terms([("speed", 1.0)])
    Traceback (most recent call last):
    ...
    planning.errors.PlanningValueError: unknown cost kind 'speed' (known: geometric, navigation, crowding)
    """
    if isinstance(cost, str):
        items = [(cost, 1.0)]
    elif isinstance(cost, Mapping):
        items = list(cost.items())
    else:
        try:
            items = [tuple(t) for t in cost]
        except TypeError:
            raise PlanningValueError(f"cost {cost!r} is neither a cost kind nor a {{kind: weight}} mapping") from None
    if not items:
        raise PlanningValueError("a cost combination needs at least one kind")
    terms = []
    for item in items:
        if len(item) != 2:
            raise PlanningValueError(f"cost term {item!r} is not a (kind, weight) pair")
        kind, w = item
        if kind not in COST_KINDS:
            raise PlanningValueError(f"unknown cost kind {kind!r} (known: {', '.join(COST_KINDS)})")
        w = validate.number(w, f"cost weight for {kind}", low=0, what="a non-negative number",
                            bound="a non-negative number", sep=" ", error=PlanningValueError)
        terms.append((kind, w))
    return terms


def _single_kind(terms):
    """The kind when ``terms`` is one kind of weight 1, else None."""
    return terms[0][0] if len(terms) == 1 and terms[0][1] == 1.0 else None


def arc_cost(cost) -> Callable[[dict], float]:
    """The cost of an arc's attribute dict under a cost specification, whatever its accessibility."""
    terms = cost_terms(cost)
    kind = _single_kind(terms)
    if kind is not None:
        return lambda e: e[kind]
    return lambda e: sum(w * e[k] for k, w in terms)


# -- weights -----------------------------------------------------------------------


class ArcCost:
    """The weight ``e[kind]`` of an arc believed accessible; ``None`` (hidden) otherwise.

    With ``nodes`` and ``arcs``, also hidden: every arc into a node of ``nodes``
    and the directed arcs ``(u, v)`` of ``arcs`` (see :func:`avoiding`).

    The search core recognises this class and reads the attribute inline, without
    a call per arc; the result is the one calling the weight would give.
    """

    __slots__ = ("kind", "nodes", "arcs")

    def __init__(self, kind: str, *, nodes: Collection = frozenset(), arcs: Collection = frozenset()):
        if kind not in COST_KINDS:
            raise PlanningValueError(f"unknown cost kind {kind!r} (known: {', '.join(COST_KINDS)})")
        self.kind = kind
        self.nodes = nodes
        self.arcs = arcs

    def __call__(self, u, v, e):
        if not e["accessible"] or v in self.nodes or (u, v) in self.arcs:
            return None
        return e[self.kind]

    def __repr__(self):
        extra = "".join(f", {k}={sorted(getattr(self, k))!r}" for k in ("nodes", "arcs") if getattr(self, k))
        return f"ArcCost({self.kind!r}{extra})"


class GivenCost:
    """The weight of an adjacency whose arcs carry their cost (a :class:`~planning.planners.core.WeightedAdjacency`).

    ``e`` is then the cost itself, a weight having priced the arcs and hidden
    what it hides; ``nodes`` and ``arcs`` hide more, as :class:`ArcCost`'s do.
    The core reads it inline too: searches repeated over the same arcs (Yen's
    spur searches) price each arc once.
    """

    __slots__ = ("nodes", "arcs")

    def __init__(self, *, nodes: Collection = frozenset(), arcs: Collection = frozenset()):
        self.nodes = nodes
        self.arcs = arcs

    def __call__(self, u, v, e):
        if v in self.nodes or (u, v) in self.arcs:
            return None
        return e


def cost_weight(cost) -> Weight:
    """The weight of a cost specification over the arcs believed accessible.

    One kind of weight 1 is an :class:`ArcCost`; a combination is the weighted
    sum of the kinds.

    >>> cost_weight("navigation")
    ArcCost('navigation')
    >>> w = cost_weight({"geometric": 1.0, "crowding": 4.0})
    >>> w("a", "b", {"accessible": True, "geometric": 2.0, "crowding": 0.5})
    4.0
    """
    terms = cost_terms(cost)
    kind = _single_kind(terms)
    if kind is not None:
        return ArcCost(kind)

    def combined(u, v, e):
        return sum(w * e[k] for k, w in terms) if e["accessible"] else None

    return combined


def _add_pair(d, w):
    return (d[0] + w[0], d[1] + w[1])


def lexicographic(first: Weight, second: Weight) -> Weight:
    """The weight ``(first, second)``, pairs compared lexicographically: ``first`` decides, ``second`` breaks ties.

    The arc is hidden when either weight hides it. The weight carries its
    algebra for the core: ``zero == (0.0, 0.0)`` and ``add`` adding term by term.

    >>> w = lexicographic(ArcCost("crowding"), ArcCost("geometric"))
    >>> w("a", "b", {"accessible": True, "geometric": 2.0, "crowding": 0.5}), w.add((1.0, 1.0), (0.5, 2.0))
    ((0.5, 2.0), (1.5, 3.0))
    """
    if type(first) is ArcCost and type(second) is ArcCost and not (first.nodes or first.arcs or second.nodes
                                                                    or second.arcs):
        k1, k2 = first.kind, second.kind

        def lex(u, v, e):  # one call per arc
            return (e[k1], e[k2]) if e["accessible"] else None
    else:
        def lex(u, v, e):
            a = first(u, v, e)
            if a is None:
                return None
            b = second(u, v, e)
            return None if b is None else (a, b)

    lex.zero = (0.0, 0.0)
    lex.add = _add_pair
    return lex


def avoiding(weight: Weight, nodes: Collection = (), arcs: Collection = ()) -> Weight:
    """``weight``, hiding also every arc into a node of ``nodes`` and the directed arcs ``(u, v)`` of ``arcs``.

    The map's beliefs are not touched: the arcs are hidden from this search only.
    An :class:`ArcCost` or a :class:`GivenCost` stays one (the core's fast path).
    """
    if type(weight) is ArcCost:
        return ArcCost(weight.kind, nodes=_union(weight.nodes, nodes), arcs=_union(weight.arcs, arcs))
    if type(weight) is GivenCost:
        return GivenCost(nodes=_union(weight.nodes, nodes), arcs=_union(weight.arcs, arcs))

    def avoid(u, v, e):
        if v in nodes or (u, v) in arcs:
            return None
        return weight(u, v, e)

    for name in ("zero", "add"):
        if hasattr(weight, name):
            setattr(avoid, name, getattr(weight, name))
    return avoid


def _union(a, b):
    if not a:
        return b
    if not b:
        return a
    return frozenset(a) | frozenset(b)


# -- turns: the (node, previous node) state space ------------------------------------


class TurnStates:
    """The map's adjacency seen as states ``(node, previous node)``: the adjacency of a turn-aware search.

    The state ``(v, p)`` is "at ``v``, having come from ``p``" (``p`` is ``""`` at
    the start); its successors are ``(u, v)`` for every neighbour ``u`` of ``v``,
    with the arc ``v -> u``'s attribute dict. :func:`turn_weight` prices them
    (and hides going straight back). Every state at ``v`` has the same
    successors: they are listed once per node.
    """

    __slots__ = ("_adj", "_rows")

    def __init__(self, adj: Mapping):
        self._adj = adj
        self._rows = {}

    def __getitem__(self, state):
        v = state[0]
        row = self._rows.get(v)
        if row is None:
            row = self._rows[v] = {(u, v): e for u, e in self._adj[v].items()}
        return row


# -- transits: the (node, arrived-by) state space ---------------------------------------------


class TransitStates:
    """The map's adjacency seen as states ``(node, arrived-by)``, without the blocked transits.

    ``blocked`` maps an area to the pairs ``frozenset({p, q})`` of its
    neighbours between which it cannot be crossed (``TopoMap.blocked``). The
    state ``(v, p)`` is "at ``v``, having come from ``p``" when ``v`` has
    blocked transits, and ``(v, "")`` elsewhere (where one came from does not
    matter): so only the areas with a located obstacle are split, and a search
    over these states costs about what it costs over the nodes. The successors
    of ``(v, p)`` are the neighbours ``u`` of ``v`` but those with ``{p, u}``
    blocked, each as ``(u, v)`` or ``(u, "")``, with the arc's attribute dict
    (or cost, over a :class:`~planning.planners.core.WeightedAdjacency`). Going
    back through the passage one came by is always possible. ``p == ""`` at an
    area with blocked transits (a start whose side is not known) leaves every
    passage open. A dead end (a node with one neighbour: a room with one door)
    entered from an area with blocked transits keeps the side one entered that
    area by, ``(u, p)``: coming back out of it one is where one was, so a walk
    never "crosses" an obstacle by popping in and out of a room whose door lies
    between the passages the obstacle separates.

    >>> adj = {"a": {"c": 1}, "b": {"c": 1, "d": 1}, "c": {"a": 1, "b": 1, "d": 1}, "d": {"b": 1, "c": 1}}
    >>> states = TransitStates(adj, {"c": frozenset({frozenset({"a", "d"})})})
    >>> sorted(states[("c", "a")]), sorted(states[("b", "")])
    ([('a', 'a'), ('b', '')], [('c', 'b'), ('d', '')])
    >>> sorted(states[("a", "a")])  # back from the dead end a: on a's side of c
    [('c', 'a')]
    """

    __slots__ = ("_adj", "_blocked", "_rows")

    def __init__(self, adj: Mapping, blocked: Mapping):
        self._adj = adj
        self._blocked = blocked
        self._rows = {}

    def start(self, node, came_from=None):
        """The state a search from ``node`` starts in (``came_from``: the neighbour the robot entered it from)."""
        return (node, came_from or "") if node in self._blocked else (node, "")

    def __getitem__(self, state):
        rows = self._rows
        row = rows.get(state)
        if row is None:
            v, p = state
            adj, blocked = self._adj, self._blocked
            if v in blocked:
                cut = blocked[v] if p else ()
                row = {}
                for u, e in adj[v].items():
                    if cut and frozenset((p, u)) in cut:
                        continue
                    # a dead end (a room with one door) keeps the side: back from it, one is where one was
                    row[(u, v) if u in blocked else (u, p) if p and len(adj[u]) == 1 else (u, "")] = e
            elif p:  # a dead end entered from an area with blocked transits, on its side p
                row = {((u, p) if u in blocked else (u, "")): e for u, e in adj[v].items()}
            else:
                row = {((u, v) if u in blocked else (u, "")): e for u, e in adj[v].items()}
            rows[state] = row
        return row


def on_states(weight: Weight) -> Weight:
    """``weight`` over :class:`TransitStates`: the weight of the arc between the states' nodes.

    An :class:`ArcCost` or :class:`GivenCost` that hides nothing reads only the
    arc's attributes, so it stays as it is (the core's fast path); otherwise a
    wrapper passes the nodes on, with the weight's algebra.
    """
    if (type(weight) is ArcCost or type(weight) is GivenCost) and not (weight.nodes or weight.arcs):
        return weight

    def states(s, t, e):
        return weight(s[0], t[0], e)

    for name in ("zero", "add"):
        if hasattr(weight, name):
            setattr(states, name, getattr(weight, name))
    return states


class _Start(str):
    """The previous node of a turn search's start state: where the robot came from, no turn to price."""

    __slots__ = ()


def turn_weight(m: TopoMap, weight: Weight, turn_penalty: float = TURN_PENALTY) -> Weight:
    """A weight over :class:`TurnStates`: ``weight`` of the arc plus the penalty of the turn before it.

    At an intermediate node ``v`` reached from ``p`` and left towards ``u`` the
    penalty is ``turn_penalty * angle / 90``, the angle (degrees) between the
    baricenter-to-baricenter directions ``p -> v`` and ``v -> u``; going straight
    back (``u == p``) is hidden, and the first step has no penalty. The weight
    is the pair (arc's cost, penalty); its ``add`` adds the arc's cost to the
    distance, then the penalty.

    The transits the map believes blocked (``m.blocked``) are hidden too: from
    ``(v, p)`` to ``u`` when ``{p, u}`` is blocked at ``v``. A start state
    ``(a, turn_start(came_from))`` starts on the ``came_from`` side of ``a``
    (going back there is allowed, and the first step has no penalty).
    """
    xy = {n: (d["x"], d["y"]) for n, d in m.graph.nodes(data=True)}
    k = turn_penalty / 90.0
    blocked = m.blocked

    def penalty(p, v, u):
        (px, py), (vx, vy), (ux, uy) = xy[p], xy[v], xy[u]
        x1, y1, x2, y2 = vx - px, vy - py, ux - vx, uy - vy
        if (x1 == 0 and y1 == 0) or (x2 == 0 and y2 == 0):
            return 0.0
        return k * abs(math.degrees(math.atan2(x1 * y2 - y1 * x2, x1 * x2 + y1 * y2)))

    if blocked:
        def turned(s, t, e):
            v, p = s
            u = t[0]
            start = type(p) is _Start
            if (u == p and not start) or (p and v in blocked and frozenset((p, u)) in blocked[v]):
                return None
            c = weight(v, u, e)
            if c is None:
                return None
            return (c, penalty(p, v, u) if p and not start else 0.0)
    elif type(weight) is ArcCost and not (weight.nodes or weight.arcs):
        kind = weight.kind

        def turned(s, t, e):  # one call per arc, and one per turn
            v, p = s
            u = t[0]
            if u == p or not e["accessible"]:
                return None
            return (e[kind], penalty(p, v, u) if p else 0.0)
    else:
        def turned(s, t, e):
            v, p = s
            u = t[0]
            if u == p:
                return None
            c = weight(v, u, e)
            if c is None:
                return None
            return (c, penalty(p, v, u) if p else 0.0)

    turned.add = _add_turn
    return turned


def turn_start(came_from) -> str:
    """The previous node of a :func:`turn_weight` search's start state (``""`` when not known)."""
    return _Start(came_from) if came_from else ""


def _add_turn(d, w):
    return d + w[0] + w[1]  # the arc's cost, then the turn's


# -- the cost of a given path --------------------------------------------------------


def path_cost(m: TopoMap, path: Sequence[str], kind="geometric") -> float:
    """The cost of a path: the sum of its arcs' costs of ``kind`` (a kind or a combination).

    Arcs are summed whether or not they are believed accessible. A one-node path
    costs 0.

    Raises
    ------
    ValueError
        On an empty path or a bad cost specification.
    UnknownNode, UnknownArc
        When a node is unknown or two consecutive nodes are not joined by an arc.
    """
    path = list(path)
    if not path:
        raise PlanningValueError("path_cost: the path is empty")
    fn = arc_cost(kind)
    m.check_node(path[0])
    total = 0.0
    for u, v in zip(path, path[1:]):
        total += fn(m.check_arc(u, v))
    return total


def turn_cost(m: TopoMap, path: Sequence[str], *, turn_penalty: float = TURN_PENALTY) -> float:
    """The turn penalties :func:`~planning.planners.easiest_path` adds along the path (see the package doc)."""
    path = list(path)
    return sum(
        turn_penalty * abs(turn_angle(m, a, v, b)) / 90.0 for a, v, b in zip(path, path[1:], path[2:])
    )

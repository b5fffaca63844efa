"""Best-path planners: one path of least cost, each a weight given to the one search core.

=======================  ===============================================================
planner                  weight (:mod:`planning.planners.weights`)
=======================  ===============================================================
shortest_path            ``ArcCost("geometric")``
shortest_path_avoiding   ``avoiding(ArcCost("geometric"), nodes)``
least_crowded_path       ``lexicographic(ArcCost("crowding"), ArcCost("geometric"))``
least_cost_path          ``cost_weight(cost)``
easiest_path             ``turn_weight(m, ArcCost("navigation"))`` over ``TurnStates``
=======================  ===============================================================

Every weight hides the arcs believed inaccessible. Where the map believes some
transits blocked (``m.blocked``, located obstacles), the search runs over
(node, arrived-by) states (:func:`~planning.planners.core.best_walk`) and the
answer is a walk that crosses none of them; ``came_from`` (every planner takes
it) is the neighbour the robot entered ``a`` from, i.e. the side of ``a``'s
obstacles it stands on (None: any side). Without blocked transits it changes
nothing.
"""

from __future__ import annotations

from typing import Sequence

from ..errors import NoPath
from ..map import TopoMap
from .core import adjacency, best_walk, check_came_from, check_ends, dijkstra, search, transit_distances, walk_back
from .weights import (TURN_PENALTY, ArcCost, TurnStates, avoiding, cost_terms, cost_weight, lexicographic,
                      turn_start, turn_weight)

__all__ = ["shortest_path", "shortest_path_avoiding", "least_crowded_path", "least_cost_path", "easiest_path"]

_GEOMETRIC = ArcCost("geometric")
_LEAST_CROWDED = lexicographic(ArcCost("crowding"), _GEOMETRIC)
_NAVIGATION = ArcCost("navigation")


def _best_path(m, a, b, weight, detail="", came_from=None):
    check_came_from(m, a, came_from)
    if m.blocked:
        if a == b:
            return [a]
        found = best_walk(adjacency(m), m.blocked, a, b, weight, came_from=came_from)
        if found is None:
            raise NoPath(a, b, detail)
        return found[1]
    dist, pred = dijkstra(adjacency(m), (a,), weight, target=b)
    if b not in dist:
        raise NoPath(a, b, detail)
    return walk_back(pred, b)


def distances_from(m: TopoMap, source: str, cost) -> tuple[dict, dict]:
    """Least costs from ``source`` to every reachable node over accessible arcs, and the predecessors.

    The transits believed blocked are not looked at: the costs are lower bounds
    of the walks that respect them (see :func:`transit_distances_from`).
    """
    return dijkstra(adjacency(m), (source,), cost_weight(cost))


def transit_distances_from(m: TopoMap, source: str, cost, came_from=None) -> dict:
    """Least costs from ``source`` over accessible arcs and transits believed open (``came_from``: its side)."""
    if not m.blocked:
        return distances_from(m, source, cost)[0]
    return transit_distances(adjacency(m), m.blocked, source, cost_weight(cost), came_from=came_from)


def shortest_path(m: TopoMap, a: str, b: str, *, came_from: str | None = None) -> list[str]:
    """The geometrically shortest path from ``a`` to ``b`` over accessible arcs.

    With blocked transits (see the module doc) it is the shortest walk that
    crosses none, starting on the ``came_from`` side of ``a``:

    >>> from planning import load_map, block_transit
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> _ = block_transit(m, "central", "x_wc", "lab")
    >>> shortest_path(m, "central", "lab", came_from="x_wc")
    ['central', 'x_wc', 'west_n1', 'west_n2', 'x_nw', 'north', 'x_ne', 'east_n', 'x_ec', 'central', 'lab']

    Raises
    ------
    UnknownNode
        When ``a`` or ``b`` is not a node of the map.
    UnknownArc
        When ``came_from`` is not a neighbour of ``a``.
    NoPath
        When no accessible path joins them.
    """
    check_ends(m, a, b)
    return _best_path(m, a, b, _GEOMETRIC, came_from=came_from)


def shortest_path_avoiding(m: TopoMap, a: str, b: str, avoid: Sequence[str], *,
                           came_from: str | None = None) -> list[str]:
    """The geometrically shortest accessible path from ``a`` to ``b`` through none of the nodes ``avoid``.

    A strategy uses it to go round an area without changing what it believes
    of the map's arcs (e.g. a detour that leaves an area and comes back into it
    from another side).

    >>> from planning import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> shortest_path_avoiding(m, "x_wc", "x_ec", ["central"])
    ['x_wc', 'west_n1', 'west_n2', 'x_nw', 'north', 'x_ne', 'east_n', 'x_ec']

    Raises
    ------
    UnknownNode
        When ``a``, ``b`` or a node of ``avoid`` is not a node of the map.
    NoPath
        When no such path exists (also when ``a`` or ``b`` is to be avoided).
    """
    check_ends(m, a, b)
    blocked = set()
    for n in avoid:
        m.check_node(n)
        blocked.add(n)
    if a in blocked or b in blocked:
        raise NoPath(a, b, "an end is among the nodes to avoid")
    return _best_path(m, a, b, avoiding(_GEOMETRIC, nodes=blocked), detail=f"avoiding {', '.join(sorted(blocked))}",
                      came_from=came_from)


def least_crowded_path(m: TopoMap, a: str, b: str, *, came_from: str | None = None) -> list[str]:
    """The path of least total crowding cost (learned costs included), ties broken by geometric length.

    Raises ``UnknownNode`` and ``NoPath`` as :func:`shortest_path` does.
    """
    check_ends(m, a, b)
    return _best_path(m, a, b, _LEAST_CROWDED, came_from=came_from)


def least_cost_path(m: TopoMap, a: str, b: str, cost, *, came_from: str | None = None) -> list[str]:
    """The path of least combined cost, e.g. ``cost={"geometric": 1.0, "crowding": 4.0}``.

    ``cost`` is a cost kind, a ``{kind: weight}`` mapping or a list of
    ``(kind, weight)`` pairs; weights are non-negative. Raises ``ValueError`` on a
    bad specification, and ``UnknownNode`` / ``NoPath`` as :func:`shortest_path`.
    """
    weight = cost_weight(cost_terms(cost))
    check_ends(m, a, b)
    return _best_path(m, a, b, weight, came_from=came_from)


def _cut_loops(path, keep=()):
    """The walk without its loops, but those that come back to a node of ``keep`` (it may be passed twice)."""
    out, where = [], {}
    for v in path:
        if v in where and v not in keep:
            i = where[v]
            for w in out[i + 1 :]:
                del where[w]
            del out[i + 1 :]
        else:
            where[v] = len(out)
            out.append(v)
    return out


def easiest_path(m: TopoMap, a: str, b: str, *, turn_penalty: float = TURN_PENALTY,
                 came_from: str | None = None) -> list[str]:
    """The path of least navigation cost: the arcs' navigation costs plus a penalty per turn.

    The penalty at an intermediate node is ``turn_penalty * angle / 90``, the
    angle (degrees) between the incoming and outgoing baricenter-to-baricenter
    directions. The search is a Dijkstra over (node, previous node) states
    (:class:`~planning.planners.weights.TurnStates`), so the penalty is part of
    the optimisation, not a filter applied afterwards; ties are broken on (cost,
    node id, previous node id). The cost of the result is
    ``path_cost(m, p, "navigation") + turn_cost(m, p)``. With blocked transits
    the search hides them too (:func:`~planning.planners.weights.turn_weight`)
    and starts on the ``came_from`` side of ``a``.

    Raises ``UnknownNode`` and ``NoPath`` as :func:`shortest_path` does.
    """
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
    if a == b:
        return [a]
    pred = {}
    weight = turn_weight(m, _NAVIGATION, turn_penalty)
    start = (a, turn_start(came_from) if m.blocked else "")
    for state, _ in search(TurnStates(adjacency(m)), (start,), weight, pred=pred):
        if state[0] == b:
            break
    else:
        raise NoPath(a, b)
    return _cut_loops([v for v, _ in walk_back(pred, state)], keep=m.blocked)

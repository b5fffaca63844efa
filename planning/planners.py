"""The library of planners (the paper, section 3.2): best paths and bounded path enumeration.

Every planner is a free function over the map, ``planner(m, source, target, ...)``,
and returns node ids from ``source`` to ``target``. All of them

* see only arcs believed accessible (``accessible`` is True on the arc);
* check their nodes first, raising :class:`~planning.errors.UnknownNode`, and raise
  :class:`~planning.errors.NoPath`, naming both nodes, when nothing joins them;
* are deterministic, with this tie-breaking rule:

  **Tie-breaking.** The Dijkstra searches settle nodes in order of (cost, node id),
  so among equal-cost nodes the lexicographically smaller id goes first; a node's
  predecessor is the first settled neighbour that reaches it at its least cost,
  i.e. the one with the least cost so far, then the smallest id. The result does
  not depend on the order of nodes or arcs in the map file. The enumerators
  (:func:`all_paths` and the constrained ones) return paths sorted by (cost, list of
  node ids), so equal-cost paths come in lexicographic order.

Cost specifications (``cost=``): a cost kind ``"geometric"``, ``"navigation"`` or
``"crowding"`` (the learned crowding included), or a combination
``{kind: weight}`` such as ``{"geometric": 1.0, "crowding": 4.0}`` (also as a list of
``(kind, weight)`` pairs, which is how the reasoner passes Prolog's
``[geometric-1.0, crowding-4.0]``); the arc's cost is then the weighted sum.

The navigation cost of :func:`easiest_path` prices curves: at every intermediate
node it adds ``turn_penalty * angle / 90`` (angle in degrees, between the incoming
and the outgoing directions, baricenter to baricenter; see
:func:`planning.transforms.turn_angle`), so a right-angle turn costs
:data:`TURN_PENALTY` (5.0, in the units of the navigation cost, metres by default)
and a U-turn twice that. The penalty is linear in the angle on purpose: angles obey
the triangle inequality, so cutting a loop out of a walk never adds turn cost, and
the cheapest walk is a simple path.

The registry :data:`PLANNERS` maps each planner's name to its function;
:func:`get_planner` looks one up and raises :class:`~planning.errors.UnknownPlanner`
on an unknown name. Three signature shapes:

* best path: ``shortest_path``, ``least_crowded_path``, ``easiest_path`` take
  ``(m, a, b)``; ``least_cost_path`` takes ``(m, a, b, cost)``;
* enumeration: ``all_paths(m, a, b, *, max_cost_ratio=None, max_paths=None)``, and
  ``ord_constrained_paths`` / ``unord_constrained_paths`` with a ``via`` list after
  ``b``, return a list of paths, cheapest first;
* constrained best path: ``shortest_ord_constrained_path(m, a, b, via)`` and
  ``shortest_unord_constrained_path(m, a, b, via)``.

Examples
--------
>>> from planning import load_map, set_arc_inaccessible
>>> m = load_map("scenarios/maps/irst.yaml")
>>> shortest_path(m, "reception", "printer_room")
['reception', 'west_s', 'x_wc', 'west_n1', 'west_n2', 'printer_room']
>>> set_arc_inaccessible(m, "x_wc", "west_n1")
>>> shortest_path(m, "reception", "printer_room")[2:]
['x_wc', 'central', 'x_ec', 'east_n', 'x_ne', 'north', 'x_nw', 'west_n2', 'printer_room']
>>> get_planner("shortest_path") is shortest_path
True
>>> round(path_cost(m, ["x_wc", "central", "x_ec"], {"geometric": 1.0, "crowding": 4.0}), 1)
24.0
"""

from __future__ import annotations

import logging
import math
import warnings
from heapq import heappop, heappush
from typing import Callable, Mapping, Sequence

import numpy as np

from .errors import NoPath, TooManyPaths, UnknownPlanner
from .map import COST_KINDS, TopoMap
from .transforms import turn_angle

__all__ = [
    "TURN_PENALTY",
    "EXACT_WAYPOINT_LIMIT",
    "MAX_PATHS",
    "HeuristicWarning",
    "PLANNERS",
    "get_planner",
    "shortest_path",
    "shortest_path_avoiding",
    "least_crowded_path",
    "easiest_path",
    "least_cost_path",
    "all_paths",
    "ord_constrained_paths",
    "unord_constrained_paths",
    "shortest_ord_constrained_path",
    "shortest_unord_constrained_path",
    "path_cost",
    "turn_cost",
]

log = logging.getLogger(__name__)

#: Cost of a right-angle turn in :func:`easiest_path` (linear in the angle).
TURN_PENALTY = 5.0
#: :func:`shortest_unord_constrained_path` is exact (Held-Karp) up to this many waypoints.
EXACT_WAYPOINT_LIMIT = 16
#: :func:`all_paths` without ``max_paths`` returns at most this many paths: when more qualify it
#: raises :class:`~planning.errors.TooManyPaths` (instead of filling the memory).
MAX_PATHS = 10_000
_REL_EPS = 1e-9


class HeuristicWarning(UserWarning):
    """A planner fell back to a heuristic: its answer may not be optimal."""


# -- cost specifications ----------------------------------------------------------


def _cost_terms(cost) -> list[tuple[str, float]]:
    """Normalise a cost specification to a list of (kind, weight) pairs."""
    if isinstance(cost, str):
        items = [(cost, 1.0)]
    elif isinstance(cost, Mapping):
        items = list(cost.items())
    else:
        try:
            items = [tuple(t) for t in cost]
        except TypeError:
            raise ValueError(f"cost {cost!r} is neither a cost kind nor a {{kind: weight}} mapping") from None
    if not items:
        raise ValueError("a cost combination needs at least one kind")
    terms = []
    for item in items:
        if len(item) != 2:
            raise ValueError(f"cost term {item!r} is not a (kind, weight) pair")
        kind, w = item
        if kind not in COST_KINDS:
            raise ValueError(f"unknown cost kind {kind!r} (known: {', '.join(COST_KINDS)})")
        if isinstance(w, bool) or not isinstance(w, (int, float)) or not math.isfinite(w) or w < 0:
            raise ValueError(f"cost weight for {kind} must be a non-negative number, not {w!r}")
        terms.append((kind, float(w)))
    return terms


def _edge_cost_fn(cost) -> Callable[[dict], float]:
    terms = _cost_terms(cost)
    if len(terms) == 1 and terms[0][1] == 1.0:
        kind = terms[0][0]
        return lambda e: e[kind]
    return lambda e: sum(w * e[k] for k, w in terms)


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
        raise ValueError("path_cost: the path is empty")
    fn = _edge_cost_fn(kind)
    m.check_node(path[0])
    total = 0.0
    for u, v in zip(path, path[1:]):
        total += fn(m.check_arc(u, v))
    return total


def turn_cost(m: TopoMap, path: Sequence[str], *, turn_penalty: float = TURN_PENALTY) -> float:
    """The turn penalties :func:`easiest_path` adds along the path (see the module doc)."""
    path = list(path)
    return sum(
        turn_penalty * abs(turn_angle(m, a, v, b)) / 90.0 for a, v, b in zip(path, path[1:], path[2:])
    )


# -- Dijkstra ---------------------------------------------------------------------


def _dijkstra_attr(adj, source, target, kind):
    """Dijkstra on one arc attribute, accessible arcs only; (settled distances, predecessors).

    ``adj`` is the graph's adjacency dict (``G._adj``, as networkx's own algorithms
    use it): reading the attribute inline, without a weight function per arc, is
    what keeps this at or below the cost of ``networkx.dijkstra_path``.
    """
    dist = {}
    seen = {source: 0.0}
    pred = {source: None}
    heap = [(0.0, source)]
    while heap:
        d, v = heappop(heap)
        if v in dist:
            continue
        dist[v] = d
        if v == target:
            break
        for u, e in adj[v].items():
            if e["accessible"] and u not in dist:
                nd = d + e[kind]
                if u not in seen or nd < seen[u]:
                    seen[u] = nd
                    pred[u] = v
                    heappush(heap, (nd, u))
    return dist, pred


def _dijkstra_fn(adj, source, target, weight, zero, add):
    """Dijkstra with a weight function ``weight(edge_attrs)``; costs may be tuples (``add``)."""
    dist = {}
    seen = {source: zero}
    pred = {source: None}
    heap = [(zero, source)]
    while heap:
        d, v = heappop(heap)
        if v in dist:
            continue
        dist[v] = d
        if v == target:
            break
        for u, e in adj[v].items():
            if e["accessible"] and u not in dist:
                nd = add(d, weight(e))
                if u not in seen or nd < seen[u]:
                    seen[u] = nd
                    pred[u] = v
                    heappush(heap, (nd, u))
    return dist, pred


def _walk_back(pred, target):
    path = []
    v = target
    while v is not None:
        path.append(v)
        v = pred[v]
    path.reverse()
    return path


def _check_ends(m, a, b):
    m.check_node(a)
    m.check_node(b)


def _distances_from(m, source, cost):
    """Least costs from ``source`` to every reachable node, over accessible arcs."""
    terms = _cost_terms(cost)
    adj = m.graph._adj
    if len(terms) == 1 and terms[0][1] == 1.0:
        return _dijkstra_attr(adj, source, None, terms[0][0])
    fn = _edge_cost_fn(terms)
    return _dijkstra_fn(adj, source, None, fn, 0.0, float.__add__)


# -- best-path planners -------------------------------------------------------------


def shortest_path(m: TopoMap, a: str, b: str) -> list[str]:
    """The geometrically shortest path from ``a`` to ``b`` over accessible arcs.

    Raises
    ------
    UnknownNode
        When ``a`` or ``b`` is not a node of the map.
    NoPath
        When no accessible path joins them.
    """
    _check_ends(m, a, b)
    dist, pred = _dijkstra_attr(m.graph._adj, a, b, "geometric")
    if b not in dist:
        raise NoPath(a, b)
    return _walk_back(pred, b)


def shortest_path_avoiding(m: TopoMap, a: str, b: str, avoid: Sequence[str]) -> list[str]:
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
    _check_ends(m, a, b)
    blocked = set()
    for n in avoid:
        m.check_node(n)
        blocked.add(n)
    if a in blocked or b in blocked:
        raise NoPath(a, b, "an end is among the nodes to avoid")
    found = _dijkstra_avoiding(_weighted_adjacency(m, "geometric"), a, b, blocked, set())
    if found is None:
        raise NoPath(a, b, f"avoiding {', '.join(sorted(blocked))}")
    return found[1]


def _add_pair(x, y):
    return (x[0] + y[0], x[1] + y[1])


def least_crowded_path(m: TopoMap, a: str, b: str) -> list[str]:
    """The path of least total crowding cost (learned costs included), ties broken by geometric length.

    Raises ``UnknownNode`` and ``NoPath`` as :func:`shortest_path` does.
    """
    _check_ends(m, a, b)
    dist, pred = _dijkstra_fn(
        m.graph._adj, a, b, lambda e: (e["crowding"], e["geometric"]), (0.0, 0.0), _add_pair
    )
    if b not in dist:
        raise NoPath(a, b)
    return _walk_back(pred, b)


def least_cost_path(m: TopoMap, a: str, b: str, cost) -> list[str]:
    """The path of least combined cost, e.g. ``cost={"geometric": 1.0, "crowding": 4.0}``.

    ``cost`` is a cost kind, a ``{kind: weight}`` mapping or a list of
    ``(kind, weight)`` pairs; weights are non-negative. Raises ``ValueError`` on a
    bad specification, and ``UnknownNode`` / ``NoPath`` as :func:`shortest_path`.
    """
    terms = _cost_terms(cost)
    _check_ends(m, a, b)
    dist, pred = _dijkstra_fn(m.graph._adj, a, b, _edge_cost_fn(terms), 0.0, float.__add__)
    if b not in dist:
        raise NoPath(a, b)
    return _walk_back(pred, b)


def _cut_loops(path):
    out, where = [], {}
    for v in path:
        if v in where:
            i = where[v]
            for w in out[i + 1 :]:
                del where[w]
            del out[i + 1 :]
        else:
            where[v] = len(out)
            out.append(v)
    return out


def easiest_path(m: TopoMap, a: str, b: str, *, turn_penalty: float = TURN_PENALTY) -> list[str]:
    """The path of least navigation cost: the arcs' navigation costs plus a penalty per turn.

    The penalty at an intermediate node is ``turn_penalty * angle / 90``, the
    angle (degrees) between the incoming and outgoing baricenter-to-baricenter
    directions. The search is a Dijkstra over (node, incoming arc) states, so the
    penalty is part of the optimisation, not a filter applied afterwards; ties are
    broken on (cost, node id, previous node id). The cost of the result is
    ``path_cost(m, p, "navigation") + turn_cost(m, p)``.

    Raises ``UnknownNode`` and ``NoPath`` as :func:`shortest_path` does.
    """
    _check_ends(m, a, b)
    if a == b:
        return [a]
    g = m.graph
    adj = g._adj
    xy = {n: (d["x"], d["y"]) for n, d in g.nodes(data=True)}
    k = turn_penalty / 90.0

    def penalty(p, v, u):
        (px, py), (vx, vy), (ux, uy) = xy[p], xy[v], xy[u]
        x1, y1, x2, y2 = vx - px, vy - py, ux - vx, uy - vy
        if (x1 == 0 and y1 == 0) or (x2 == 0 and y2 == 0):
            return 0.0
        return k * abs(math.degrees(math.atan2(x1 * y2 - y1 * x2, x1 * x2 + y1 * y2)))

    start = (a, "")
    done = set()
    best = {start: 0.0}
    pred = {start: None}
    heap = [(0.0, a, "")]
    goal = None
    while heap:
        d, v, p = heappop(heap)
        state = (v, p)
        if state in done:
            continue
        done.add(state)
        if v == b:
            goal = state
            break
        for u, e in adj[v].items():
            if not e["accessible"] or u == p:
                continue
            nd = d + e["navigation"] + (penalty(p, v, u) if p else 0.0)
            nxt = (u, v)
            if nxt not in done and (nxt not in best or nd < best[nxt]):
                best[nxt] = nd
                pred[nxt] = state
                heappush(heap, (nd, u, v))
    if goal is None:
        raise NoPath(a, b)
    path = []
    s = goal
    while s is not None:
        path.append(s[0])
        s = pred[s]
    path.reverse()
    return _cut_loops(path)


# -- bounded enumeration --------------------------------------------------------------


def _check_bounds(max_cost_ratio, max_paths):
    if max_cost_ratio is not None:
        if isinstance(max_cost_ratio, bool) or not isinstance(max_cost_ratio, (int, float)) or not max_cost_ratio >= 1:
            raise ValueError(f"max_cost_ratio must be a number >= 1, not {max_cost_ratio!r}")
    if max_paths is not None:
        if isinstance(max_paths, bool) or not isinstance(max_paths, int) or max_paths < 1:
            raise ValueError(f"max_paths must be a positive integer, not {max_paths!r}")


def _weighted_adjacency(m, cost):
    """Accessible neighbours with their arc costs, sorted by neighbour id: {v: [(u, w), ...]}."""
    fn = _edge_cost_fn(cost)
    return {
        v: sorted((u, fn(e)) for u, e in nbrs.items() if e["accessible"]) for v, nbrs in m.graph._adj.items()
    }


def _limit(bound):
    return bound * (1 + _REL_EPS) + 1e-12


def all_paths(
    m: TopoMap,
    a: str,
    b: str,
    *,
    max_cost_ratio: float | None = None,
    max_paths: int | None = None,
    cost="geometric",
) -> list[list[str]]:
    """The simple paths from ``a`` to ``b``, cheapest first (ties: lexicographic on node ids).

    Parameters
    ----------
    max_cost_ratio
        Keep only paths whose cost is at most this many times the least cost
        (>= 1).
    max_paths
        At most this many paths: the first ones in the order above, i.e. the
        cheapest. The search is then Yen's k-shortest simple paths, cut at the cost
        bound: each spur search is an A* guided by the exact distance to ``b`` (one
        reverse Dijkstra from ``b``, which stops past the bound), so it costs about
        what ``max_paths`` shortest-path searches cost, however many paths lie
        within the ratio. Yen's paths come out in order of cost; those tied with
        the last one kept are all found, so the order is the one above.
    cost
        The cost specification (default geometric), see the module doc.

    Without ``max_paths`` the search is a depth-first enumeration pruned by the
    same distances (a branch is cut as soon as its cost so far plus the distance
    left exceeds the bound); it stops at :data:`MAX_PATHS` paths and raises
    :class:`~planning.errors.TooManyPaths` when more qualify (a building of 300
    areas has over a million simple paths within 1.3 times the shortest between
    far corners).

    Raises ``UnknownNode``, ``NoPath`` (no accessible path), ``TooManyPaths`` and
    ``ValueError`` (bad bounds).
    """
    _check_bounds(max_cost_ratio, max_paths)
    _check_ends(m, a, b)
    terms = _cost_terms(cost)
    if a == b:
        return [[a]]
    adj = m.graph._adj
    attr = terms[0][0] if len(terms) == 1 and terms[0][1] == 1.0 else None
    fn = None if attr else _edge_cost_fn(terms)
    h = _reverse_within(adj, b, a, attr, fn, max_cost_ratio)
    if a not in h:
        raise NoPath(a, b)
    bound = math.inf if max_cost_ratio is None else _limit(max_cost_ratio * h[a])
    if max_paths is not None:
        return _k_cheapest(_weighted_adjacency(m, terms), a, b, h, max_paths, bound)
    found = []
    path = [a]
    on_path = {a}

    # Iterative DFS over (node, cost so far, neighbour iterator). The exploration
    # order does not matter: the result is sorted at the end.
    stack = [(a, 0.0, iter(adj[a].items()))]
    while stack:
        v, g, it = stack[-1]
        for u, e in it:
            if u in on_path or not e["accessible"]:
                continue
            hu = h.get(u)
            if hu is None:
                continue
            gu = g + (e[attr] if attr else fn(e))
            if gu + hu > bound:
                continue
            if u == b:
                found.append((gu, path + [b]))
                if len(found) > MAX_PATHS:
                    raise TooManyPaths(a, b, MAX_PATHS, max_cost_ratio)
                continue
            path.append(u)
            on_path.add(u)
            stack.append((u, gu, iter(adj[u].items())))
            break
        else:
            stack.pop()
            on_path.discard(path.pop())
    found.sort(key=lambda t: (t[0], t[1]))
    return [p for _, p in found]


def _reverse_within(adj, b, a, attr, fn, ratio):
    """Least costs to ``b`` (undirected: from ``b``), for the nodes that can lie on a path within the bound.

    Dijkstra from ``b``; once ``a`` is settled the bound ``ratio * d(a, b)`` is
    known and the search stops past it (a node farther than the bound from ``b``
    cannot be on a path within it). Without a ratio, every reachable node.
    """
    dist, seen = {}, {b: 0.0}
    heap = [(0.0, b)]
    cutoff = math.inf
    while heap:
        d, v = heappop(heap)
        if v in dist:
            continue
        if d > cutoff:
            break
        dist[v] = d
        if v == a and ratio is not None:
            cutoff = _limit(ratio * d)
        for u, e in adj[v].items():
            if e["accessible"] and u not in dist:
                nd = d + (e[attr] if attr else fn(e))
                if u not in seen or nd < seen[u]:
                    seen[u] = nd
                    heappush(heap, (nd, u))
    return dist


def _dijkstra_avoiding(wadj, source, target, blocked_nodes, blocked_arcs):
    """(cost, path) of the cheapest path avoiding some nodes and directed arcs, or None."""
    dist, seen, pred = {}, {source: 0.0}, {source: None}
    heap = [(0.0, source)]
    while heap:
        d, v = heappop(heap)
        if v in dist:
            continue
        dist[v] = d
        if v == target:
            return d, _walk_back(pred, target)
        for u, w in wadj[v]:
            if u in dist or u in blocked_nodes or (v, u) in blocked_arcs:
                continue
            nd = d + w
            if u not in seen or nd < seen[u]:
                seen[u] = nd
                pred[u] = v
                heappush(heap, (nd, u))
    return None


def _astar_avoiding(wadj, source, target, h, blocked_nodes, blocked_arcs, budget):
    """The cheapest path from ``source`` to ``target`` avoiding some nodes and directed arcs, of cost
    at most ``budget``, or None: A* with ``h``, the exact distances to ``target`` over the whole
    graph (admissible and consistent with nodes and arcs removed; a node without one is out of reach)."""
    best, pred = {source: 0.0}, {source: None}
    done = set()
    heap = [(h[source], 0.0, source)]
    while heap:
        _, d, v = heappop(heap)
        if v in done:
            continue
        if v == target:
            return _walk_back(pred, target)
        done.add(v)
        for u, w in wadj[v]:
            if u in done or u in blocked_nodes or (v, u) in blocked_arcs:
                continue
            hu = h.get(u)
            if hu is None:
                continue
            nd = d + w
            if nd + hu > budget:
                continue
            if u not in best or nd < best[u]:
                best[u] = nd
                pred[u] = v
                heappush(heap, (nd + hu, nd, u))
    return None


def _k_cheapest(wadj, a, b, h, k, bound):
    """The first ``k`` simple paths within ``bound`` in (cost, node ids) order: Yen's algorithm.

    Yen's paths come out in order of cost (each is the cheapest simple path not found yet);
    the search goes on while the next one costs no more than the ``k``-th, so that every path
    tied with it is found, then sorts. Spur searches are cut at the bound (see :func:`all_paths`).
    """
    weight = {(v, u): w for v, nbrs in wadj.items() for u, w in nbrs}

    def cost(p):
        return sum(weight[e] for e in zip(p, p[1:]))

    slack = 1e-9 * bound if bound != math.inf else math.inf  # the spur budgets are rounded sums
    first = _astar_avoiding(wadj, a, b, h, (), (), bound + slack)
    if first is None or cost(first) > bound:
        return []
    found = []
    nexts: dict[tuple, set] = {}  # a prefix of found paths -> the nodes they go on to

    def add(c, p):
        found.append((c, p))
        for i in range(len(p) - 1):
            nexts.setdefault(tuple(p[: i + 1]), set()).add(p[i + 1])

    add(cost(first), first)
    known = {tuple(first)}
    heap = []
    while True:
        prev = found[-1][1]
        g = 0.0  # the cost of the root prev[: i + 1]
        for i in range(len(prev) - 1):
            if i:
                g += weight[prev[i - 1], prev[i]]
            root = prev[: i + 1]
            v = prev[i]
            blocked_arcs = {(v, u) for u in nexts[tuple(root)]}
            spur = _astar_avoiding(wadj, v, b, h, set(root[:-1]), blocked_arcs, bound - g + slack)
            if spur is None:
                continue
            cand = root[:-1] + spur
            t = tuple(cand)
            if t not in known:
                known.add(t)
                c = cost(cand)
                if c <= bound:
                    heappush(heap, (c, cand))
        if not heap or (len(found) >= k and heap[0][0] > found[k - 1][0]):
            break
        add(*heappop(heap))
    found.sort(key=lambda t: (t[0], t[1]))
    return [p for _, p in found[:k]]


def _can_finish(wadj, u, on_path, targets):
    """Whether every node of ``targets`` is reachable from ``u`` without touching ``on_path``."""
    need = set(targets)
    need.discard(u)
    if not need:
        return True
    seen = {u}
    stack = [u]
    while stack:
        v = stack.pop()
        for x, _ in wadj[v]:
            if x in seen or x in on_path:
                continue
            seen.add(x)
            if x in need:
                need.discard(x)
                if not need:
                    return True
            stack.append(x)
    return False


def _enumerate_constrained(wadj, a, b, h_fn, step, stage0, left_fn, bound, max_paths):
    """Bounded enumeration of simple paths with a stage (progress through the waypoints).

    ``step(stage, u)`` returns the new stage after entering ``u`` or None when
    entering ``u`` breaks the constraint; ``h_fn(u, stage)`` is an admissible
    estimate of the cost left (None: the target cannot be reached);
    ``left_fn(stage)`` lists the waypoints still to meet, and ``b``. Without a cost
    bound, the best-first search also drops a partial path as soon as one of those
    can no longer be reached without passing through the path again (so that
    dead ends do not make it explore every partial path of the building).
    """
    found = []
    if bound == math.inf and max_paths is not None:
        # best-first: complete paths come out cheapest first
        heap = [(h_fn(a, stage0), (a,), 0.0, stage0)]
        while heap and len(found) < max_paths:
            f, path, g, st = heappop(heap)
            if path[-1] == b:
                found.append((g, list(path)))
                continue
            for u, w in wadj[path[-1]]:
                if u in path:
                    continue
                su = step(st, u)
                if su is None:
                    continue
                hu = h_fn(u, su)
                if hu is None or (u != b and not _can_finish(wadj, u, path, left_fn(su))):
                    continue
                gu = g + w
                heappush(heap, (gu + hu, path + (u,), gu, su))
        return [p for _, p in found]
    path, on_path = [a], {a}
    stack = [(a, 0.0, stage0, iter(wadj[a]))]
    while stack:
        v, g, st, it = stack[-1]
        for u, w in it:
            if u in on_path:
                continue
            su = step(st, u)
            if su is None:
                continue
            gu = g + w
            hu = h_fn(u, su)
            if hu is None or gu + hu > bound:
                continue
            if u == b:
                found.append((gu, path + [b]))
                continue
            path.append(u)
            on_path.add(u)
            stack.append((u, gu, su, iter(wadj[u])))
            break
        else:
            stack.pop()
            on_path.discard(path.pop())
    found.sort(key=lambda t: (t[0], t[1]))
    paths = [p for _, p in found]
    return paths[:max_paths] if max_paths is not None else paths


def _check_via(m, via):
    via = list(via)
    for n in via:
        m.check_node(n)
    seen = set()
    for n in via:
        if n in seen:
            raise ValueError(f"waypoint {n!r} is listed twice in {via}")
        seen.add(n)
    return via


def ord_constrained_paths(
    m: TopoMap,
    a: str,
    b: str,
    via: Sequence[str],
    *,
    max_cost_ratio: float | None = None,
    max_paths: int | None = None,
    cost="geometric",
) -> list[list[str]]:
    """The simple paths from ``a`` to ``b`` through every node of ``via`` in the given order.

    Cheapest first (ties lexicographic). ``max_cost_ratio`` is relative to the
    cheapest *walk* through ``via`` in order (the concatenation of shortest legs,
    :func:`shortest_ord_constrained_path`), a lower bound on every such simple path;
    ``max_paths`` as in :func:`all_paths`. A waypoint equal to ``a`` (first) or
    ``b`` (last) is met by the path's ends.

    Raises ``UnknownNode``, ``ValueError`` (a waypoint listed twice, bad bounds), and
    ``NoPath`` when no simple path meets the constraint within the bounds.
    """
    _check_bounds(max_cost_ratio, max_paths)
    _check_ends(m, a, b)
    via = _check_via(m, via)
    if via and via[0] == a:
        via = via[1:]
    if via and via[-1] == b:
        via = via[:-1]
    if a in via or b in via or (a == b and via):
        raise NoPath(a, b, "a simple path meets its ends only at its ends")
    targets = via + [b]
    if a == b:
        return [[a]]
    dists = [_distances_from(m, t, cost)[0] for t in targets]
    rest = [0.0] * len(targets)
    for k in range(len(targets) - 2, -1, -1):
        d = dists[k + 1].get(targets[k])
        rest[k] = math.inf if d is None else d + rest[k + 1]
    index = {t: i for i, t in enumerate(targets)}

    def h_fn(u, st):
        if st == len(targets):
            return 0.0
        d = dists[st].get(u)
        if d is None or rest[st] == math.inf:
            return None
        return d + rest[st]

    def step(st, u):
        i = index.get(u)
        if i is None:
            return st
        return st + 1 if i == st else None

    h0 = h_fn(a, 0)
    if h0 is None:
        raise NoPath(a, b, f"through {', '.join(via)} in order")
    bound = math.inf if max_cost_ratio is None else _limit(max_cost_ratio * h0)
    paths = _enumerate_constrained(
        _weighted_adjacency(m, cost), a, b, h_fn, step, 0, lambda st: targets[st:], bound, max_paths
    )
    if not paths:
        raise NoPath(a, b, f"no simple path through {', '.join(via)} in order within the bounds")
    return paths


def unord_constrained_paths(
    m: TopoMap,
    a: str,
    b: str,
    via: Sequence[str],
    *,
    max_cost_ratio: float | None = None,
    max_paths: int | None = None,
    cost="geometric",
) -> list[list[str]]:
    """The simple paths from ``a`` to ``b`` through every node of ``via``, in any order, cheapest first.

    All orders are considered together; the result is sorted by cost (ties
    lexicographic), so the first path uses the most convenient order.
    ``max_cost_ratio`` is relative to the cheapest walk through ``via`` in any
    order (:func:`shortest_unord_constrained_path`); ``max_paths`` as in
    :func:`all_paths`. The pruning estimate at a node is the largest, over the
    waypoints not met yet, of the distance to the waypoint plus the waypoint's
    distance to ``b``.

    Raises as :func:`ord_constrained_paths` does.
    """
    _check_bounds(max_cost_ratio, max_paths)
    _check_ends(m, a, b)
    via = [n for n in _check_via(m, via) if n not in (a, b)]
    if a == b:
        if via:
            raise NoPath(a, b, "a simple path from a node to itself has no waypoints")
        return [[a]]
    k = len(via)
    full = (1 << k) - 1
    dist_b = _distances_from(m, b, cost)[0]
    dist_w = [_distances_from(m, w, cost)[0] for w in via]
    bit = {w: 1 << i for i, w in enumerate(via)}

    def h_fn(u, mask):
        hb = dist_b.get(u)
        if hb is None:
            return None
        best = hb
        for i in range(k):
            if not mask >> i & 1:
                d = dist_w[i].get(u)
                wb = dist_b.get(via[i])
                if d is None or wb is None:
                    return None
                best = max(best, d + wb)
        return best

    def step(mask, u):
        if u == b:
            return mask if mask == full else None
        return mask | bit.get(u, 0)

    if h_fn(a, 0) is None:
        raise NoPath(a, b, f"through {', '.join(via)}")
    if max_cost_ratio is None:
        bound = math.inf
    else:
        walk = shortest_unord_constrained_path(m, a, b, via, cost=cost)
        bound = _limit(max_cost_ratio * path_cost(m, walk, cost))
    def left_fn(mask):
        return [w for i, w in enumerate(via) if not mask >> i & 1] + [b]

    paths = _enumerate_constrained(_weighted_adjacency(m, cost), a, b, h_fn, step, 0, left_fn, bound, max_paths)
    if not paths:
        raise NoPath(a, b, f"no simple path through {', '.join(via)} within the bounds")
    return paths


# -- constrained best paths ---------------------------------------------------------------


def _leg(m, a, b, cost):
    terms = _cost_terms(cost)
    if terms == [("geometric", 1.0)]:
        return shortest_path(m, a, b)
    return least_cost_path(m, a, b, terms)


def shortest_ord_constrained_path(m: TopoMap, a: str, b: str, via: Sequence[str], *, cost="geometric") -> list[str]:
    """The shortest walk from ``a`` to ``b`` through the nodes of ``via`` in the given order.

    The concatenation of the shortest legs ``a -> via[0] -> ... -> b``. It is a
    walk, not always a simple path: reaching a room off a corridor and going on
    passes the corridor twice, which is what the robot must do.

    Raises ``UnknownNode`` and ``NoPath`` (naming the leg that has no path).
    """
    _check_ends(m, a, b)
    stops = [a] + list(via) + [b]
    for n in stops:
        m.check_node(n)
    path = [a]
    for u, v in zip(stops, stops[1:]):
        if u != v:
            path.extend(_leg(m, u, v, cost)[1:])
    return path


def shortest_unord_constrained_path(
    m: TopoMap, a: str, b: str, via: Sequence[str], *, cost="geometric"
) -> list[str]:
    """The shortest walk from ``a`` to ``b`` that passes through every node of ``via``, in any order.

    Exact up to :data:`EXACT_WAYPOINT_LIMIT` (16) distinct waypoints: Held-Karp
    dynamic programming over the pairwise least costs (one Dijkstra per waypoint),
    vectorised with numpy, O(2^k k^2). Beyond the limit it falls back to a
    heuristic order (nearest neighbour, then 2-opt until no improvement) and says
    so with a :class:`HeuristicWarning` (and a log record). Equal-cost orders are
    broken by the waypoints' ids (the smaller first). The legs are shortest paths,
    so the result is a walk (see :func:`shortest_ord_constrained_path`).

    Raises ``UnknownNode`` and ``NoPath`` (naming a waypoint that cannot be reached).
    """
    _check_ends(m, a, b)
    for n in via:
        m.check_node(n)
    pts = sorted(set(via) - {a, b})
    k = len(pts)
    if k == 0:
        return _leg(m, a, b, cost) if a != b else [a]
    sources = [a] + pts
    trees = {s: _distances_from(m, s, cost) for s in sources}
    dist_a = trees[a][0]
    for p in pts + [b]:
        if p not in dist_a:
            raise NoPath(a, p, "a waypoint that cannot be reached")
    D = np.array([[trees[p][0][q] for q in pts] for p in pts], dtype=float)
    start = np.array([dist_a[p] for p in pts], dtype=float)
    end = np.array([trees[p][0][b] for p in pts], dtype=float)
    if k <= EXACT_WAYPOINT_LIMIT:
        order = _held_karp(D, start, end)
    else:
        msg = (
            f"shortest_unord_constrained_path: {k} waypoints exceed the exact limit of "
            f"{EXACT_WAYPOINT_LIMIT}; the order is heuristic (nearest neighbour + 2-opt) and may not be optimal"
        )
        warnings.warn(msg, HeuristicWarning, stacklevel=2)
        log.warning(msg)
        order = _two_opt(D, start, end)
    stops = [a] + [pts[i] for i in order] + [b]
    path = [a]
    for u, v in zip(stops, stops[1:]):
        if u != v:
            path.extend(_walk_back(trees[u][1], v)[1:])
    return path


def _held_karp(D, start, end):
    """The visiting order minimising start[i0] + sum D[i, j] + end[i_last] (exact)."""
    k = len(start)
    n = 1 << k
    dp = np.full((n, k), np.inf)
    parent = np.full((n, k), -1, dtype=np.int64)
    bits = 1 << np.arange(k)
    dp[bits, np.arange(k)] = start
    masks = np.arange(n)
    pop = np.zeros(n, dtype=np.int64)
    for j in range(k):
        pop += (masks >> j) & 1
    for size in range(1, k):
        layer = masks[pop == size]
        cand = dp[layer][:, :, None] + D[None, :, :]  # (masks, from i, to j)
        best_i = cand.argmin(axis=1)  # first (smallest) i on ties
        best = np.take_along_axis(cand, best_i[:, None, :], axis=1)[:, 0, :]
        for j in range(k):
            ok = (layer & bits[j]) == 0
            tgt = layer[ok] | bits[j]
            dp[tgt, j] = best[ok, j]
            parent[tgt, j] = best_i[ok, j]
    total = dp[n - 1] + end
    j = int(total.argmin())
    order = []
    mask = n - 1
    while j >= 0:
        order.append(j)
        pj = int(parent[mask, j])
        mask ^= 1 << j
        j = pj
    order.reverse()
    return order


def _order_cost(D, start, end, order):
    return start[order[0]] + sum(D[i, j] for i, j in zip(order, order[1:])) + end[order[-1]]


def _two_opt(D, start, end):
    k = len(start)
    left = set(range(k))
    cur = min(left, key=lambda i: (start[i], i))
    order = [cur]
    left.discard(cur)
    while left:
        cur = min(left, key=lambda i: (D[cur, i], i))
        order.append(cur)
        left.discard(cur)
    best = _order_cost(D, start, end, order)
    improved = True
    while improved:
        improved = False
        for i in range(k - 1):
            for j in range(i + 1, k):
                cand = order[:i] + order[i : j + 1][::-1] + order[j + 1 :]
                c = _order_cost(D, start, end, cand)
                if c < best - 1e-12:
                    order, best, improved = cand, c, True
    return order


# -- the registry ---------------------------------------------------------------------

#: Every planner, by name (the names the strategies use).
PLANNERS: dict[str, Callable] = {
    f.__name__: f
    for f in (
        shortest_path,
        shortest_path_avoiding,
        least_crowded_path,
        easiest_path,
        least_cost_path,
        all_paths,
        ord_constrained_paths,
        unord_constrained_paths,
        shortest_ord_constrained_path,
        shortest_unord_constrained_path,
    )
}


def get_planner(name: str) -> Callable:
    """The planner registered under ``name``; :class:`UnknownPlanner` (naming the known ones) otherwise.

    >>> get_planner("fastest_path")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    planning.errors.UnknownPlanner: unknown planner 'fastest_path' (known: all_paths, easiest_path, ...)
    """
    try:
        return PLANNERS[name]
    except (KeyError, TypeError):
        raise UnknownPlanner(name, PLANNERS) from None

"""Bounded path enumeration: :func:`all_paths`, the simple paths cheapest first (Yen's algorithm with a bound).

The distances that bound the enumeration, and Yen's spur searches (A* towards
the target over the arcs priced once, some nodes and arcs hidden by a
:class:`~planning.planners.weights.GivenCost`), go through the one search core;
the depth-first enumeration walks the arcs the weight leaves, within the bound.
"""

from __future__ import annotations

import math
from heapq import heappop, heappush

from ..errors import NoPath, PlanningValueError, TooManyPaths
from ..map import TopoMap
from .core import WeightedAdjacency, adjacency, check_ends, dijkstra, search, walk_back
from .weights import GivenCost, avoiding, cost_weight

__all__ = ["MAX_PATHS", "all_paths"]

#: :func:`all_paths` without ``max_paths`` returns at most this many paths: when more qualify it
#: raises :class:`~planning.errors.TooManyPaths` (instead of filling the memory).
MAX_PATHS = 10_000
_REL_EPS = 1e-9


def check_bounds(max_cost_ratio, max_paths) -> None:
    """Raise ``ValueError`` unless ``max_cost_ratio`` is None or >= 1 and ``max_paths`` None or a positive int."""
    if max_cost_ratio is not None:
        if isinstance(max_cost_ratio, bool) or not isinstance(max_cost_ratio, (int, float)) or not max_cost_ratio >= 1:
            raise PlanningValueError(f"max_cost_ratio must be a number >= 1, not {max_cost_ratio!r}")
    if max_paths is not None:
        if isinstance(max_paths, bool) or not isinstance(max_paths, int) or max_paths < 1:
            raise PlanningValueError(f"max_paths must be a positive integer, not {max_paths!r}")


def limit(bound: float) -> float:
    """A cost bound widened by the rounding of sums of arc costs."""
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
        The cost specification (default geometric), see the package doc.

    Without ``max_paths`` the search is a depth-first enumeration pruned by the
    same distances (a branch is cut as soon as its cost so far plus the distance
    left exceeds the bound); it stops at :data:`MAX_PATHS` paths and raises
    :class:`~planning.errors.TooManyPaths` when more qualify (a building of 300
    areas has over a million simple paths within 1.3 times the shortest between
    far corners).

    Raises ``UnknownNode``, ``NoPath`` (no accessible path), ``TooManyPaths`` and
    ``ValueError`` (bad bounds).
    """
    check_bounds(max_cost_ratio, max_paths)
    check_ends(m, a, b)
    weight = cost_weight(cost)
    if a == b:
        return [[a]]
    adj = adjacency(m)
    h = _reverse_within(adj, b, a, weight, max_cost_ratio)
    if a not in h:
        raise NoPath(a, b)
    bound = math.inf if max_cost_ratio is None else limit(max_cost_ratio * h[a])
    if max_paths is not None:
        return _k_cheapest(adj, weight, a, b, h, max_paths, bound)
    # the arcs a path within the bound can use: between nodes that have a distance to b
    wadj = WeightedAdjacency(adj, weight, h)
    found = []
    path = [a]
    on_path = {a}

    # Iterative DFS over (node, cost so far, neighbour iterator). The exploration
    # order does not matter: the result is sorted at the end.
    stack = [(a, 0.0, iter(wadj[a].items()))]
    while stack:
        v, g, it = stack[-1]
        for u, w in it:
            if u in on_path:
                continue
            gu = g + w
            if gu + h[u] > bound:
                continue
            if u == b:
                found.append((gu, path + [b]))
                if len(found) > MAX_PATHS:
                    raise TooManyPaths(a, b, MAX_PATHS, max_cost_ratio)
                continue
            path.append(u)
            on_path.add(u)
            stack.append((u, gu, iter(wadj[u].items())))
            break
        else:
            stack.pop()
            on_path.discard(path.pop())
    found.sort(key=lambda t: (t[0], t[1]))
    return [p for _, p in found]


def _reverse_within(adj, b, a, weight, ratio):
    """Least costs to ``b`` (undirected: from ``b``), for the nodes that can lie on a path within the bound.

    Dijkstra from ``b``; once ``a`` is settled the bound ``ratio * d(a, b)`` is
    known and the search stops past it (a node farther than the bound from ``b``
    cannot be on a path within it). Without a ratio, every reachable node.
    """
    if ratio is None:
        return dijkstra(adj, (b,), weight)[0]
    return dijkstra(adj, (b,), weight, target=a, cutoff=lambda d: limit(ratio * d))[0]


def _spur(adj, weight, source, target, h, budget):
    """The cheapest path from ``source`` to ``target`` under ``weight`` of cost at most ``budget``, or None.

    A* with ``h``, the exact distances to ``target`` over the whole graph
    (admissible and consistent with nodes and arcs hidden; a node without one is
    out of reach).
    """
    pred = {}
    for _ in search(adj, (source,), weight, heuristic=h.get, budget=budget, target=target, pred=pred):
        return walk_back(pred, target)
    return None


def _k_cheapest(adj, weight, a, b, h, k, bound):
    """The first ``k`` simple paths within ``bound`` in (cost, node ids) order: Yen's algorithm.

    Yen's paths come out in order of cost (each is the cheapest simple path not found yet);
    the search goes on while the next one costs no more than the ``k``-th, so that every path
    tied with it is found, then sorts. Spur searches are cut at the bound (see :func:`all_paths`);
    each hides the nodes of its root and the arcs the paths found with that root go on by. The
    arcs are priced once, between the nodes that have a distance to ``b`` (the others are out of
    every spur's reach).
    """
    wadj = WeightedAdjacency(adj, weight, h)
    given = GivenCost()

    def cost(p):
        return sum(wadj[u][v] for u, v in zip(p, p[1:]))

    slack = 1e-9 * bound if bound != math.inf else math.inf  # the spur budgets are rounded sums
    first = _spur(wadj, given, a, b, h, bound + slack)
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
                g += wadj[prev[i - 1]][prev[i]]
            root = prev[: i + 1]
            v = prev[i]
            blocked_arcs = {(v, u) for u in nexts[tuple(root)]}
            spur_weight = avoiding(given, nodes=set(root[:-1]), arcs=blocked_arcs)
            spur = _spur(wadj, spur_weight, v, b, h, bound - g + slack)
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

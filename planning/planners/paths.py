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
from .core import WeightedAdjacency, adjacency, best_walk, check_came_from, check_ends, dijkstra, search, walk_back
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
    came_from: str | None = None,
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

    With blocked transits (located obstacles, ``m.blocked``) the paths are the
    simple paths that cross none, the first step starting on the ``came_from``
    side of ``a`` (see :mod:`planning.planners.shortest`); a simple path then
    never passes an area twice, so the way out of a corridor and back into it
    by its other end is not among them (the best-path planners give that walk).
    The ratio is then relative to the cheapest such path, and ``max_paths``
    is met by Yen's algorithm over them (:func:`_transit_k_cheapest`).

    Raises ``UnknownNode``, ``NoPath`` (no accessible path), ``TooManyPaths`` and
    ``ValueError`` (bad bounds).
    """
    check_bounds(max_cost_ratio, max_paths)
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
    weight = cost_weight(cost)
    if a == b:
        return [[a]]
    adj = adjacency(m)
    h = _reverse_within(adj, b, a, weight, None if m.blocked else max_cost_ratio)
    if a not in h:
        raise NoPath(a, b)
    if m.blocked:
        return _transit_k_cheapest(m, adj, weight, a, b, h, max_cost_ratio, max_paths, came_from)
    bound = math.inf if max_cost_ratio is None else limit(max_cost_ratio * h[a])
    if max_paths is not None:
        return _k_cheapest(adj, weight, a, b, h, max_paths, bound)
    return _within(WeightedAdjacency(adj, weight, h), a, b, h, bound, max_cost_ratio)


def _within(wadj, a, b, h, bound, max_cost_ratio, *, blocked=None, came_from=None, cap=MAX_PATHS):
    """Every simple path from ``a`` to ``b`` of cost within ``bound``, sorted by (cost, node ids).

    A depth-first enumeration over the arcs of ``wadj``, a branch cut as soon as
    its cost so far plus ``h`` (a lower bound of the cost left) exceeds the
    bound; with ``blocked``, no step leaves an area by a passage its arrival
    makes blocked (the first from the ``came_from`` side of ``a``). More than
    ``cap`` paths raise :class:`~planning.errors.TooManyPaths`.
    """
    if blocked:
        return _within_transits(wadj, a, b, h, bound, max_cost_ratio, blocked, came_from, cap)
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
                if len(found) > cap:
                    raise TooManyPaths(a, b, cap, max_cost_ratio)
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


def _within_transits(wadj, a, b, h, bound, max_cost_ratio, blocked, came_from, cap):
    """:func:`_within` where some transits are blocked: the same enumeration, each step checked."""
    found = []
    path = [a]
    on_path = {a}
    prev = {a: came_from}  # the node each node of the path was entered from
    stack = [(a, 0.0, iter(wadj[a].items()))]
    while stack:
        v, g, it = stack[-1]
        cut = blocked.get(v)
        p = prev[v] if cut else None
        for u, w in it:
            if u in on_path or (p and frozenset((p, u)) in cut):
                continue
            gu = g + w
            if gu + h[u] > bound:
                continue
            if u == b:
                found.append((gu, path + [b]))
                if len(found) > cap:
                    raise TooManyPaths(a, b, cap, max_cost_ratio)
                continue
            path.append(u)
            on_path.add(u)
            prev[u] = v
            stack.append((u, gu, iter(wadj[u].items())))
            break
        else:
            stack.pop()
            on_path.discard(path.pop())
    found.sort(key=lambda t: (t[0], t[1]))
    return [q for _, q in found]


def _transit_k_cheapest(m, adj, weight, a, b, h, ratio, k, came_from):
    """:func:`all_paths` with blocked transits: the simple paths that cross none, within the bounds.

    ``h`` (the distances to ``b``, blocked transits ignored) is a lower bound of the cost left.
    Yen's algorithm as without them (:func:`_k_cheapest`), each spur starting on the side its
    root came in by (:func:`_transit_spur`); the least cost of the ratio is that of Yen's
    first path, the cheapest simple path that crosses no blocked transit. Without
    ``max_paths``, the depth-first enumeration within the ratio's bound, each step checked.
    """
    wadj = WeightedAdjacency(adj, weight, h)
    bound = math.inf
    if ratio is not None or k is not None:
        first = _k_cheapest(adj, weight, a, b, h, 1, math.inf, m.blocked, came_from)
        if not first:
            raise NoPath(a, b, "no simple path crosses no blocked transit")
        if ratio is not None:
            bound = limit(ratio * path_cost_of(wadj, first[0]))
        if k is not None:
            return _k_cheapest(adj, weight, a, b, h, k, bound, m.blocked, came_from)
    paths = _within(wadj, a, b, h, bound, ratio, blocked=m.blocked, came_from=came_from)
    if not paths:
        raise NoPath(a, b, "no simple path crosses no blocked transit")
    return paths


def path_cost_of(wadj, path) -> float:
    """The cost of a path over a :class:`~planning.planners.core.WeightedAdjacency`."""
    return sum(wadj[u][v] for u, v in zip(path, path[1:]))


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


def _transit_spur(wadj, blocked, source, side, target, h, budget, nodes, arcs, *, cap=200_000):
    """:func:`_spur` where some transits are blocked: the cheapest *simple* path that crosses none.

    ``side``: the node ``source`` was entered from; ``nodes`` and ``arcs``: hidden as by
    :func:`~planning.planners.weights.avoiding`. First the state search
    (:func:`~planning.planners.core.best_walk`): its walk is the answer when it is simple
    (a simple path is a walk, so none is cheaper). When it passes an area twice, a best-first
    search over simple partial paths, guided by ``h`` (admissible: the distances to ``target``
    with no transit blocked), gives the cheapest simple one; it expands at most ``cap``
    partial paths (then it gives up: None).
    """
    found = best_walk(wadj, blocked, source, target, GivenCost(nodes=nodes, arcs=arcs), came_from=side,
                      heuristic=h.get, budget=budget)
    if found is None:
        return None
    walk = found[1]
    if len(set(walk)) == len(walk):
        return walk
    heap = [(h[source], 0.0, (source,))]
    for _ in range(cap):
        if not heap:
            return None
        _, g, path = heappop(heap)
        x = path[-1]
        if x == target:
            return list(path)
        cut = blocked.get(x)
        p = path[-2] if len(path) > 1 else side
        for u, w in wadj[x].items():
            if u in path or u in nodes or (x, u) in arcs or (cut and p and frozenset((p, u)) in cut):
                continue
            hu = h.get(u)
            if hu is None or g + w + hu > budget:
                continue
            heappush(heap, (g + w + hu, g + w, path + (u,)))
    return None


def _k_cheapest(adj, weight, a, b, h, k, bound, blocked=None, came_from=None):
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

    if blocked:  # the spur from the root's last node starts on the side its root came in by
        def spur_from(root, nodes, arcs, budget):
            side = root[-2] if len(root) > 1 else came_from
            return _transit_spur(wadj, blocked, root[-1], side, b, h, budget, nodes, arcs)
    else:
        def spur_from(root, nodes, arcs, budget):
            return _spur(wadj, avoiding(given, nodes=nodes, arcs=arcs) if nodes or arcs else given, root[-1], b, h,
                         budget)

    slack = 1e-9 * bound if bound != math.inf else math.inf  # the spur budgets are rounded sums
    first = spur_from([a], frozenset(), frozenset(), bound + slack)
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
            taken = {(v, u) for u in nexts[tuple(root)]}
            spur = spur_from(root, set(root[:-1]), taken, bound - g + slack)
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

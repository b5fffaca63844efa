"""Constrained planners: paths from ``a`` to ``b`` through waypoints, in a given order or in any.

* enumeration: :func:`ord_constrained_paths`, :func:`unord_constrained_paths`, the
  walks that meet the waypoints (one simple path per leg between stops, so a
  walk may enter a waypoint and leave it the way it came), cheapest first,
  within bounds: a best-first search over the legs' paths, each leg's found as
  needed by :mod:`~planning.planners.paths` (Yen's algorithm), pruned by
  distances from the one search core; the first walk is the ``shortest_*`` one;
* best walks: :func:`shortest_ord_constrained_path` (the shortest legs end to
  end) and :func:`shortest_unord_constrained_path` (Held-Karp over the pairwise
  distances, one Dijkstra per waypoint).
"""

from __future__ import annotations

import logging
import math
import warnings
from heapq import heappop, heappush
from typing import Sequence

import numpy as np

from ..errors import NoPath, PlanningValueError, TooManyPaths
from ..map import TopoMap
from .core import adjacency, check_came_from, check_ends, walk_back, WeightedAdjacency
from .paths import MAX_PATHS, _k_cheapest, check_bounds, limit
from .shortest import distances_from, least_cost_path, shortest_path, transit_distances_from
from .weights import cost_terms, cost_weight, path_cost

__all__ = [
    "EXACT_WAYPOINT_LIMIT",
    "HeuristicWarning",
    "ord_constrained_paths",
    "unord_constrained_paths",
    "shortest_ord_constrained_path",
    "shortest_unord_constrained_path",
]

log = logging.getLogger("planning.planners")  # the package's logger, as before it was split

#: :func:`shortest_unord_constrained_path` is exact (Held-Karp) up to this many waypoints.
EXACT_WAYPOINT_LIMIT = 16


class HeuristicWarning(UserWarning):
    """A planner fell back to a heuristic: its answer may not be optimal."""


class _Leg:
    """The simple paths of one leg ``u -> v`` of cost at most ``budget``, cheapest first, found as needed.

    ``costs[r]``, ``paths[r]``: the ``r``-th cheapest (ties: node ids); a cost is
    never below the one before it (so that the search over legs below stays
    monotone whatever the rounding): Yen's algorithm (:func:`paths._k_cheapest`),
    asked for twice as many paths each time more are needed. (Not a depth-first
    enumeration within the budget: between far nodes of a large building that
    does not end in reasonable time, while the walks asked for need few paths
    of each leg.)
    """

    __slots__ = ("adj", "weight", "u", "v", "h", "budget", "costs", "paths", "asked", "done")

    def __init__(self, adj, weight, u, v, h, budget):
        self.adj, self.weight, self.u, self.v, self.h, self.budget = adj, weight, u, v, h, budget
        self.costs, self.paths, self.asked, self.done = [], [], 0, False

    def _keep(self, pairs):
        self.costs, self.paths = [], []
        for c, p in pairs:
            self.costs.append(max(c, self.costs[-1]) if self.costs else c)
            self.paths.append(p)

    def cost(self, r):
        """The cost of the ``r``-th path, or None when the leg has fewer paths."""
        while r >= len(self.paths) and not self.done:
            self.asked = max(4, 2 * self.asked)
            wadj = WeightedAdjacency(self.adj, self.weight)
            got = _k_cheapest(self.adj, self.weight, self.u, self.v, self.h, self.asked, self.budget)
            self.done = len(got) < self.asked
            self._keep((sum(wadj[x][y] for x, y in zip(p, p[1:])), p) for p in got)
        return self.costs[r] if r < len(self.paths) else None


def _walks(a, stops_of, h_fn, legs, done, bound, cap):
    """The walks from ``a`` made of one simple path per leg, cheapest first: a best-first search over legs.

    A state is a sequence of stops ``(a, s1, ..., sj)`` and the rank of the path
    chosen for each leg; its children are the same sequence with the last leg's
    next path ("bump"), and, unless ``done(stops)``, the sequence with one more
    stop among ``stops_of(stops)`` by that leg's cheapest path ("extend"), so that
    every sequence of (stop, rank) is made once. The priority is the cost so far
    plus ``h_fn(stops)``, a consistent estimate of the cost left (None: the end
    cannot be reached), so finished walks come out in order of cost.

    Returns the distinct walks found, as ``(cost, walk)``: at least ``cap`` of
    them when there are (with every walk tied with the ``cap``-th), all of those
    within ``bound`` otherwise; stops at ``cap`` walks exactly when ``cap`` is
    MAX_PATHS + 1 (the caller raises TooManyPaths).
    """
    out, seen = [], set()
    heap = []
    tie = 0
    h0 = h_fn((a,))
    if h0 is None:
        return out
    heap.append((h0, 0, (a,), (), 0.0, 0.0))
    last = math.inf
    while heap:
        f, _, stops, ranks, g, g_prev = heappop(heap)
        if f > bound or f > last:
            break
        if ranks:  # bump: the last leg's next path
            c = legs(stops[-2], stops[-1]).cost(ranks[-1] + 1)
            if c is not None:
                tie += 1
                heappush(heap, (g_prev + c + (f - g), tie, stops, ranks[:-1] + (ranks[-1] + 1,), g_prev + c, g_prev))
        if done(stops):
            walk = [a]
            for (u, v), r in zip(zip(stops, stops[1:]), ranks):
                walk.extend(legs(u, v).paths[r][1:])
            t = tuple(walk)
            if t not in seen:
                seen.add(t)
                out.append((g, walk))
                if len(out) == cap:
                    if cap == MAX_PATHS + 1:
                        return out
                    last = limit(g)
            continue
        for t in stops_of(stops):
            c = legs(stops[-1], t).cost(0)
            if c is None:
                continue
            nxt = stops + (t,)
            h = h_fn(nxt)
            if h is None:
                continue
            tie += 1
            heappush(heap, (g + c + h, tie, nxt, ranks + (0,), g + c, g))
    return out


def _leg_table(m, cost, budget_fn):
    """The legs of one planner call, made when first asked for, keyed by their ends."""
    adj, weight = adjacency(m), cost_weight(cost)
    table, dists = {}, {}

    def dist_to(v):
        if v not in dists:
            dists[v] = distances_from(m, v, cost)[0]
        return dists[v]

    def legs(u, v):
        leg = table.get((u, v))
        if leg is None:
            leg = table[u, v] = _Leg(adj, weight, u, v, dist_to(v), budget_fn(u, v))
        return leg

    return legs, dist_to


def _finish(m, a, b, found, best, max_paths, max_cost_ratio, cost, what):
    """Sort the walks found (cost, then the ``shortest_*`` walk ``best``, then node ids) and cut them."""
    if max_paths is None and len(found) > MAX_PATHS:
        raise TooManyPaths(a, b, MAX_PATHS, max_cost_ratio, what="walks")
    if not found:
        raise NoPath(a, b, " ".join(["no walk", *([what] if what else []), "within the bounds"]))
    c_best = path_cost(m, best, cost)
    keyed = sorted((max(path_cost(m, w, cost), c_best), w != best, w) for _, w in found)
    walks = [w for _, _, w in keyed]
    return walks[:max_paths] if max_paths is not None else walks


def _crosses(m, walk, came_from) -> bool:
    """Whether ``walk`` crosses a blocked transit (a located obstacle, ``m.blocked``): it enters an
    area by one passage and leaves by one its arrival makes blocked (at ``walk[0]``, arriving from
    ``came_from``)."""
    for i, v in enumerate(walk[:-1]):
        cut = m.blocked.get(v)
        p = walk[i - 1] if i else came_from
        if cut and p and frozenset((p, walk[i + 1])) in cut:
            return True
    return False


def _search(m, run, cap, came_from):
    """``run(cap)`` (:func:`_walks`), without the walks that cross a blocked transit: asked for more
    while the ones kept are fewer than ``cap`` and the search had more to give."""
    if not m.blocked:
        return run(cap)
    ask = cap
    for _ in range(8):
        found = run(ask)
        kept = [(g, w) for g, w in found if not _crosses(m, w, came_from)]
        if len(kept) >= cap or len(found) < ask:
            return kept
        ask *= 2
    return kept


def _check_via(m, via):
    via = list(via)
    for n in via:
        m.check_node(n)
    seen = set()
    for n in via:
        if n in seen:
            raise PlanningValueError(f"waypoint {n!r} is listed twice in {via}")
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
    came_from: str | None = None,
) -> list[list[str]]:
    """The walks from ``a`` to ``b`` through every node of ``via`` in the given order, cheapest first.

    A walk is one simple path per leg ``a -> via[0] -> ... -> b`` end to end, so
    it may enter a waypoint and leave it the way it came (a room with one door
    is a waypoint like any other) and pass a node more than once; the first one
    is :func:`shortest_ord_constrained_path`'s walk. Order: cost, then
    that walk first among equal costs, then node ids.

    ``max_cost_ratio`` is relative to that shortest walk; ``max_paths`` as in
    :func:`all_paths`. Without ``max_paths``, more than :data:`MAX_PATHS` walks
    raise :class:`~planning.errors.TooManyPaths`. A waypoint equal to ``a``
    (first) or ``b`` (last) is met by the walk's ends. With blocked transits
    (located obstacles, ``m.blocked``) no walk crosses one (``came_from``: the side
    of ``a`` the robot came in by), and the bounds are relative to the shortest
    walk that crosses none.

    Raises ``UnknownNode``, ``ValueError`` (a waypoint listed twice, bad bounds),
    ``TooManyPaths`` and ``NoPath`` when no walk meets the constraint within the bounds.

    Examples
    --------
    >>> from planning.map import load_map
    >>> irst = load_map("scenarios/maps/irst.yaml")
    >>> ord_constrained_paths(irst, "west_n1", "x_wc", ["printer_room"], max_paths=2)[0]
    ['west_n1', 'west_n2', 'printer_room', 'west_n2', 'west_n1', 'x_wc']
    """
    check_bounds(max_cost_ratio, max_paths)
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
    via = _check_via(m, via)
    if via and via[0] == a:
        via = via[1:]
    if via and via[-1] == b:
        via = via[:-1]
    if a == b and not via:
        return [[a]]
    targets = via + [b]
    what = f"through {', '.join(via)} in order" if via else ""
    best = shortest_ord_constrained_path(m, a, b, via, cost=cost, came_from=came_from)  # NoPath: a leg has none
    stops = [a] + targets
    dist = [distances_from(m, t, cost)[0] for t in targets]
    leg_min = [dist[i][stops[i]] for i in range(len(targets))]
    pre = [0.0]
    for d in leg_min:
        pre.append(pre[-1] + d)
    total = pre[-1]
    bound = math.inf if max_cost_ratio is None else limit(max_cost_ratio * path_cost(m, best, cost))
    slack = 1e-9 * bound if bound != math.inf else 0.0
    position = {}

    def budget(u, v):  # the leg is the i-th: the others cost at least their shortest legs
        i = position[u, v]
        return bound - (total - leg_min[i]) + slack

    legs, _ = _leg_table(m, cost, budget)
    for i in range(len(targets)):
        position[stops[i], stops[i + 1]] = i
    n = len(targets)
    found = _search(m, lambda cap: _walks(
        a,
        lambda st: [stops[len(st)]],
        lambda st: total - pre[len(st) - 1],
        legs,
        lambda st: len(st) == n + 1,
        bound, cap,
    ), MAX_PATHS + 1 if max_paths is None else max_paths, came_from)
    return _finish(m, a, b, found, best, max_paths, max_cost_ratio, cost, what)


def unord_constrained_paths(
    m: TopoMap,
    a: str,
    b: str,
    via: Sequence[str],
    *,
    max_cost_ratio: float | None = None,
    max_paths: int | None = None,
    cost="geometric",
    came_from: str | None = None,
) -> list[list[str]]:
    """The walks from ``a`` to ``b`` through every node of ``via``, in any order, cheapest first.

    The walks of :func:`ord_constrained_paths` for every order of ``via`` at
    once, each walk once; the first is :func:`shortest_unord_constrained_path`'s
    (exact up to :data:`EXACT_WAYPOINT_LIMIT` waypoints). Order, bounds and
    errors as :func:`ord_constrained_paths`, ``max_cost_ratio`` relative to that
    shortest walk. Waypoints equal to ``a`` or ``b`` are met by the ends. The
    search's estimate of the cost left at a stop is the largest, over the
    waypoints not met yet, of the distance to the waypoint plus the waypoint's
    distance to ``b`` (at least the distance to ``b``).
    """
    check_bounds(max_cost_ratio, max_paths)
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
    via = [n for n in _check_via(m, via) if n not in (a, b)]
    if a == b and not via:
        return [[a]]
    what = f"through {', '.join(via)}" if via else ""
    best = shortest_unord_constrained_path(m, a, b, via, cost=cost, came_from=came_from)
    bound = math.inf if max_cost_ratio is None else limit(max_cost_ratio * path_cost(m, best, cost))
    slack = 1e-9 * bound if bound != math.inf else 0.0
    dist_b = distances_from(m, b, cost)[0]

    def budget(u, v):  # a walk reaches u from a, and goes on from v to b
        return bound - dist_to(u)[a] - dist_b[v] + slack

    legs, dist_to = _leg_table(m, cost, budget)
    k = len(via)
    full = frozenset(via)

    def left(stops):
        return full.difference(stops[1:])

    def h_fn(stops):
        s = stops[-1]
        if len(stops) == k + 2:
            return 0.0
        est = dist_b.get(s)
        if est is None:
            return None
        for w in left(stops):
            d = dist_to(w).get(s)
            if d is None:
                return None
            est = max(est, d + dist_b[w])
        return est

    def stops_of(stops):
        rest = left(stops)
        return sorted(rest) if rest else [b]

    found = _search(m, lambda cap: _walks(
        a, stops_of, h_fn, legs, lambda st: len(st) == k + 2, bound, cap,
    ), MAX_PATHS + 1 if max_paths is None else max_paths, came_from)
    return _finish(m, a, b, found, best, max_paths, max_cost_ratio, cost, what)


# -- constrained best paths ---------------------------------------------------------------


def _leg(m, a, b, cost, came_from=None):
    terms = cost_terms(cost)
    if terms == [("geometric", 1.0)]:
        return shortest_path(m, a, b, came_from=came_from)
    return least_cost_path(m, a, b, terms, came_from=came_from)


def _legs(m, stops, cost, came_from):
    """The walk through ``stops`` in order, leg by leg, each leg starting on the side the last one arrived by."""
    path = [stops[0]]
    for u, v in zip(stops, stops[1:]):
        if u != v:
            path.extend(_leg(m, u, v, cost, came_from if len(path) == 1 else path[-2])[1:])
    return path


def _unord_walk_ignoring_transits(m, a, b, via, cost):
    """The best walk through ``via`` over the arcs alone (a lower bound of the simple paths' costs)."""
    return shortest_unord_constrained_path(replace(m, blocked={}), a, b, via, cost=cost)


def shortest_ord_constrained_path(m: TopoMap, a: str, b: str, via: Sequence[str], *, cost="geometric",
                                  came_from: str | None = None) -> list[str]:
    """The shortest walk from ``a`` to ``b`` through the nodes of ``via`` in the given order.

    The concatenation of the shortest legs ``a -> via[0] -> ... -> b``. It is a
    walk, not always a simple path: reaching a room off a corridor and going on
    passes the corridor twice, which is what the robot must do. With blocked
    transits each leg is the best walk that crosses none, starting on the side
    the previous leg arrived by (the first on the ``came_from`` side of ``a``).

    Raises ``UnknownNode`` and ``NoPath`` (naming the leg that has no path).
    """
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
    stops = [a] + list(via) + [b]
    for n in stops:
        m.check_node(n)
    return _legs(m, stops, cost, came_from)


def shortest_unord_constrained_path(
    m: TopoMap, a: str, b: str, via: Sequence[str], *, cost="geometric", came_from: str | None = None
) -> list[str]:
    """The shortest walk from ``a`` to ``b`` that passes through every node of ``via``, in any order.

    Exact up to :data:`EXACT_WAYPOINT_LIMIT` (16) distinct waypoints: Held-Karp
    dynamic programming over the pairwise least costs (one Dijkstra per waypoint),
    vectorised with numpy, O(2^k k^2). Beyond the limit it falls back to a
    heuristic order (nearest neighbour, then 2-opt until no improvement) and says
    so with a :class:`HeuristicWarning` (and a log record). Equal-cost orders are
    broken by the waypoints' ids (the smaller first). The legs are shortest paths,
    so the result is a walk (see :func:`shortest_ord_constrained_path`).

    With blocked transits the order is chosen on the least costs from each stop
    that cross none (from ``a`` on its ``came_from`` side, from a waypoint on
    any side), and the walk is made of the legs of
    :func:`shortest_ord_constrained_path` in that order: it crosses none.

    Raises ``UnknownNode`` and ``NoPath`` (naming a waypoint that cannot be reached).
    """
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
    for n in via:
        m.check_node(n)
    pts = sorted(set(via) - {a, b})
    k = len(pts)
    if k == 0:
        return _leg(m, a, b, cost, came_from) if a != b else [a]
    sources = [a] + pts
    if m.blocked:
        trees = {s: (transit_distances_from(m, s, cost, came_from if s == a else None), None) for s in sources}
    else:
        trees = {s: distances_from(m, s, cost) for s in sources}
    dist_a = trees[a][0]
    for p in pts + [b]:
        if p not in dist_a:
            raise NoPath(a, p, "a waypoint that cannot be reached")
    D = np.array([[trees[p][0].get(q, np.inf) for q in pts] for p in pts], dtype=float)
    start = np.array([dist_a[p] for p in pts], dtype=float)
    end = np.array([trees[p][0].get(b, np.inf) for p in pts], dtype=float)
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
    if m.blocked:
        return _legs(m, stops, cost, came_from)
    path = [a]
    for u, v in zip(stops, stops[1:]):
        if u != v:
            path.extend(walk_back(trees[u][1], v)[1:])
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


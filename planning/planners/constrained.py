"""Constrained planners: paths from ``a`` to ``b`` through waypoints, in a given order or in any.

* enumeration: :func:`ord_constrained_paths`, :func:`unord_constrained_paths`, the
  simple paths that meet the waypoints, cheapest first, within bounds (a
  best-first or depth-first search over partial paths, pruned by distances from
  the one search core);
* best walks: :func:`shortest_ord_constrained_path` (the shortest legs end to
  end) and :func:`shortest_unord_constrained_path` (Held-Karp over the pairwise
  distances, one Dijkstra per waypoint).
"""

from __future__ import annotations

import logging
import math
import warnings
from dataclasses import replace
from heapq import heappop, heappush
from typing import Sequence

import numpy as np

from ..errors import NoPath, PlanningValueError
from ..map import TopoMap
from .core import adjacency, check_came_from, check_ends, walk_back, WeightedAdjacency
from .paths import check_bounds, limit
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
        for x in wadj[v]:
            if x in seen or x in on_path:
                continue
            seen.add(x)
            if x in need:
                need.discard(x)
                if not need:
                    return True
            stack.append(x)
    return False


def _enumerate_constrained(wadj, a, b, h_fn, step, stage0, left_fn, bound, max_paths, blocked=None, came_from=None):
    """Bounded enumeration of simple paths with a stage (progress through the waypoints).

    ``step(stage, u)`` returns the new stage after entering ``u`` or None when
    entering ``u`` breaks the constraint; ``h_fn(u, stage)`` is an admissible
    estimate of the cost left (None: the target cannot be reached);
    ``left_fn(stage)`` lists the waypoints still to meet, and ``b``. Without a cost
    bound, the best-first search also drops a partial path as soon as one of those
    can no longer be reached without passing through the path again (so that
    dead ends do not make it explore every partial path of the building).
    With ``blocked`` (``TopoMap.blocked``), no step leaves an area by a passage
    its arrival makes blocked (the first from the ``came_from`` side of ``a``).
    """
    blocked = blocked or {}

    def crosses(path, u):  # whether going on from path[-1] to u crosses a blocked transit
        v = path[-1]
        cut = blocked.get(v)
        if not cut:
            return False
        p = path[-2] if len(path) > 1 else came_from
        return bool(p) and frozenset((p, u)) in cut

    found = []
    if bound == math.inf and max_paths is not None:
        # best-first: complete paths come out cheapest first
        heap = [(h_fn(a, stage0), (a,), 0.0, stage0)]
        while heap and len(found) < max_paths:
            f, path, g, st = heappop(heap)
            if path[-1] == b:
                found.append((g, list(path)))
                continue
            for u, w in wadj[path[-1]].items():
                if u in path or (blocked and crosses(path, u)):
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
    stack = [(a, 0.0, stage0, iter(wadj[a].items()))]
    while stack:
        v, g, st, it = stack[-1]
        for u, w in it:
            if u in on_path or (blocked and crosses(path, u)):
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
            stack.append((u, gu, su, iter(wadj[u].items())))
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
    """The simple paths from ``a`` to ``b`` through every node of ``via`` in the given order.

    Cheapest first (ties lexicographic). ``max_cost_ratio`` is relative to the
    cheapest *walk* through ``via`` in order (the concatenation of shortest legs,
    :func:`shortest_ord_constrained_path`), a lower bound on every such simple path;
    ``max_paths`` as in :func:`all_paths`. A waypoint equal to ``a`` (first) or
    ``b`` (last) is met by the path's ends. With blocked transits (located
    obstacles) the paths cross none, as :func:`~planning.planners.all_paths`'s
    do (``came_from``: the side of ``a``); the bounds are then relative to the
    walk that ignores them.

    Raises ``UnknownNode``, ``ValueError`` (a waypoint listed twice, bad bounds), and
    ``NoPath`` when no simple path meets the constraint within the bounds.
    """
    check_bounds(max_cost_ratio, max_paths)
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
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
    dists = [distances_from(m, t, cost)[0] for t in targets]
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
    bound = math.inf if max_cost_ratio is None else limit(max_cost_ratio * h0)
    paths = _enumerate_constrained(
        WeightedAdjacency(adjacency(m), cost_weight(cost)), a, b, h_fn, step, 0, lambda st: targets[st:], bound, max_paths,
        m.blocked, came_from,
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
    came_from: str | None = None,
) -> list[list[str]]:
    """The simple paths from ``a`` to ``b`` through every node of ``via``, in any order, cheapest first.

    All orders are considered together; the result is sorted by cost (ties
    lexicographic), so the first path uses the most convenient order.
    ``max_cost_ratio`` is relative to the cheapest walk through ``via`` in any
    order (:func:`shortest_unord_constrained_path`); ``max_paths`` as in
    :func:`all_paths`. The pruning estimate at a node is the largest, over the
    waypoints not met yet, of the distance to the waypoint plus the waypoint's
    distance to ``b``.

    Blocked transits as in :func:`ord_constrained_paths`. Raises as it does.
    """
    check_bounds(max_cost_ratio, max_paths)
    check_ends(m, a, b)
    check_came_from(m, a, came_from)
    via = [n for n in _check_via(m, via) if n not in (a, b)]
    if a == b:
        if via:
            raise NoPath(a, b, "a simple path from a node to itself has no waypoints")
        return [[a]]
    k = len(via)
    full = (1 << k) - 1
    dist_b = distances_from(m, b, cost)[0]
    dist_w = [distances_from(m, w, cost)[0] for w in via]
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
        walk = _unord_walk_ignoring_transits(m, a, b, via, cost)
        bound = limit(max_cost_ratio * path_cost(m, walk, cost))
    def left_fn(mask):
        return [w for i, w in enumerate(via) if not mask >> i & 1] + [b]

    paths = _enumerate_constrained(WeightedAdjacency(adjacency(m), cost_weight(cost)), a, b, h_fn, step, 0, left_fn,
                                   bound, max_paths, m.blocked, came_from)
    if not paths:
        raise NoPath(a, b, f"no simple path through {', '.join(via)} within the bounds")
    return paths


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


"""The one search core of the planners: Dijkstra, or A* with a heuristic, fed by a weight function.

Every planner of :mod:`planning.planners` searches through :func:`search`, as
every weighted shortest path of networkx goes through its
``_dijkstra_multisource``. What an arc costs, and whether it may be used at all,
is the weight's business (:mod:`planning.planners.weights`):
``weight(u, v, e) -> cost | None``, ``None`` hiding the arc. Arcs believed
inaccessible, avoided nodes, the arcs a Yen spur must leave, turn penalties:
weights, not copies of the loop.

**Order and tie-breaking.** Nodes are settled in order of (estimate, cost,
node), the estimate being cost plus heuristic (the cost itself without one), so
among equal ones the smaller node goes first; a node's predecessor is the first
settled neighbour that reaches it at its least cost. The order in which a node's
arcs are listed does not matter.

**Costs** are whatever adds to a distance with ``+`` and compares with ``<``
(floats, :class:`~planning.planners.weights.LexCost` pairs, ...); sources start
at ``zero``.

**The fast path.** A weight of type :class:`~planning.planners.weights.ArcCost`
(one arc attribute over the arcs believed accessible, the weight of
:func:`~planning.planners.shortest_path`) is read inline, without a call per arc;
it gives what calling the weight would. This keeps ``shortest_path`` below the
time of ``networkx.dijkstra_path`` (BENCHMARKS.md).

Examples
--------
>>> adj = {"a": {"b": {"len": 1.0}, "c": {"len": 5.0}}, "b": {"a": {"len": 1.0}, "c": {"len": 1.0}},
...        "c": {"a": {"len": 5.0}, "b": {"len": 1.0}}}
>>> dist, pred = dijkstra(adj, ["a"], lambda u, v, e: e["len"], target="c")
>>> dist["c"], walk_back(pred, "c")
(2.0, ['a', 'b', 'c'])
>>> hide_b = lambda u, v, e: None if v == "b" else e["len"]
>>> dist, pred = dijkstra(adj, ["a"], hide_b, target="c")
>>> dist["c"], walk_back(pred, "c")
(5.0, ['a', 'c'])
>>> [v for v, d in search(adj, ["a"], lambda u, v, e: e["len"])]
['a', 'b', 'c']
"""

from __future__ import annotations

from heapq import heapify, heappop, heappush
from typing import Callable, Collection, Hashable, Iterable, Iterator, Mapping

from .weights import ArcCost, Weight

__all__ = ["search", "dijkstra", "walk_back", "WeightedAdjacency", "adjacency", "check_ends"]


def search(
    adj: Mapping,
    sources: Iterable[Hashable],
    weight: Weight,
    *,
    heuristic: Callable[[Hashable], object] | None = None,
    budget=None,
    zero=0.0,
    dist: dict | None = None,
    pred: dict | None = None,
) -> Iterator[tuple[Hashable, object]]:
    """Settle the nodes reachable from ``sources``, cheapest first, yielding ``(node, cost)`` for each.

    Parameters
    ----------
    adj
        The adjacency: ``adj[v]`` maps each neighbour ``u`` of ``v`` to the arc's
        attribute dict (a networkx graph's ``_adj``, or a state space such as
        :class:`~planning.planners.weights.TurnStates`).
    sources
        Where the search starts, each at cost ``zero`` (multi-source).
    weight
        ``weight(v, u, e) -> cost | None`` for the arc from ``v`` to ``u``;
        ``None`` hides it.
    heuristic
        A* when given: ``heuristic(u)`` is an admissible, consistent estimate of
        the cost left from ``u`` (``None``: the goal cannot be reached from
        ``u``, which is then never entered); nodes are settled in order of
        (cost + estimate, cost, node).
    budget
        Never enter a node whose cost (plus estimate) exceeds this.
    dist, pred
        Dicts to fill with the settled costs and with the predecessors (``None``
        for a source; entries also for nodes reached but not settled yet). The
        caller keeps what has been filled when it stops iterating.

    The caller stops the search by leaving the loop (at its target, past a
    cost bound): nothing more is computed.
    """
    if dist is None:
        dist = {}
    if pred is None:
        pred = {}
    kind = weight.kind if type(weight) is ArcCost else None
    seen = {}
    heap = []
    for s in sources:
        if s in seen:
            continue
        if heuristic is None:
            f = zero
        else:
            hs = heuristic(s)
            if hs is None:
                continue
            f = zero + hs
        seen[s] = zero
        pred[s] = None
        heap.append((f, zero, s))
    heapify(heap)
    while heap:
        _, d, v = heappop(heap)
        if v in dist:
            continue
        dist[v] = d
        yield v, d
        for u, e in adj[v].items():
            if u in dist:
                continue
            if kind is not None:  # ArcCost, inline
                if not e["accessible"]:
                    continue
                nd = d + e[kind]
            else:
                w = weight(v, u, e)
                if w is None:
                    continue
                nd = d + w
            if heuristic is None:
                f = nd
            else:
                hu = heuristic(u)
                if hu is None:
                    continue
                f = nd + hu
            if budget is not None and f > budget:
                continue
            if u not in seen or nd < seen[u]:
                seen[u] = nd
                pred[u] = v
                heappush(heap, (f, nd, u))


def dijkstra(adj: Mapping, sources: Iterable[Hashable], weight: Weight, *, target=None, zero=0.0,
             heuristic=None, budget=None) -> tuple[dict, dict]:
    """``(dist, pred)``: the settled costs and the predecessors, up to ``target`` (every node without one).

    ``target in dist`` tells whether it was reached; :func:`walk_back` gives the
    path. Parameters as :func:`search`.
    """
    dist, pred = {}, {}
    for v, _ in search(adj, sources, weight, heuristic=heuristic, budget=budget, zero=zero, dist=dist, pred=pred):
        if v == target:
            break
    return dist, pred


def walk_back(pred: Mapping, target) -> list:
    """The path from a source to ``target`` along the predecessors ``pred`` (from :func:`search`)."""
    path = []
    v = target
    while v is not None:
        path.append(v)
        v = pred[v]
    path.reverse()
    return path


class WeightedAdjacency(dict):
    """``rows[v]``: the arcs from ``v`` that ``weight`` does not hide, ``[(u, cost), ...]`` sorted by neighbour.

    For the enumerators, which walk the same arcs many times (a depth-first
    enumeration of paths is not a shortest-path search: it does not go through
    :func:`search`). A row is computed when first read, then kept. With
    ``nodes``, only the arcs between nodes of ``nodes``.

    >>> adj = {"a": {"b": {"len": 1.0}, "c": {"len": 5.0}}, "b": {"a": {"len": 1.0}}, "c": {"a": {"len": 5.0}}}
    >>> rows = WeightedAdjacency(adj, lambda u, v, e: None if v == "c" else e["len"])
    >>> rows["a"], rows["c"]
    ([('b', 1.0)], [('a', 5.0)])
    """

    __slots__ = ("_adj", "_weight", "_nodes")

    def __init__(self, adj: Mapping, weight: Weight, nodes: Collection | None = None):
        super().__init__()
        self._adj = adj
        self._weight = weight
        self._nodes = nodes

    def __missing__(self, v):
        weight, nodes = self._weight, self._nodes
        row = []
        for u, e in self._adj[v].items():
            if nodes is not None and u not in nodes:
                continue
            w = weight(v, u, e)
            if w is not None:
                row.append((u, w))
        row.sort()
        self[v] = row
        return row


def adjacency(m) -> Mapping:
    """The adjacency of a map's graph, as the searches read it (networkx's own algorithms read ``G._adj``)."""
    return m.graph._adj


def check_ends(m, a, b) -> None:
    """Raise :class:`~planning.errors.UnknownNode` unless ``a`` and ``b`` are nodes of the map."""
    m.check_node(a)
    m.check_node(b)

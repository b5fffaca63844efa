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

**Costs** are floats added with ``+``, unless the weight carries its own
algebra: an attribute ``zero`` (the cost of a source) and ``add(distance,
cost)``; costs compare with ``<`` (pairs of
:func:`~planning.planners.weights.lexicographic` compare lexicographically).

**The fast path.** A weight of type :class:`~planning.planners.weights.ArcCost`
(one arc attribute over the arcs believed accessible, maybe hiding some nodes
and arcs: the weight of :func:`~planning.planners.shortest_path`) or
:class:`~planning.planners.weights.GivenCost` (the cost a
:class:`WeightedAdjacency` already holds: Yen's spur searches) is read inline,
without a call per arc; it gives what calling the weight would. This keeps ``shortest_path`` below the
time of ``networkx.dijkstra_path`` (BENCHMARKS.md).

**Blocked transits.** Where the map believes an area cannot be crossed between
two of its passages (a located obstacle, ``TopoMap.blocked``), whether an arc
may be taken depends on the arc one arrived by: :func:`best_walk` searches over
(node, arrived-by) states (:class:`~planning.planners.weights.TransitStates`),
splitting only the areas that have blocked transits. Its answer is a walk that
may pass such an area twice (once on each side of the obstacle: out of a
corridor and back into it by its other end). Without blocked transits the
planners search the nodes, as before (the fast path).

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
>>> dijkstra(adj, ["a"], lambda u, v, e: e["len"], cutoff=1.5)[0]
{'a': 0.0, 'b': 1.0}
>>> dijkstra(adj, ["a"], lambda u, v, e: e["len"], target="b", cutoff=lambda d: 2 * d)[0]
{'a': 0.0, 'b': 1.0, 'c': 2.0}
"""

from __future__ import annotations

import math
from heapq import heapify, heappop, heappush
from typing import Callable, Collection, Hashable, Iterable, Iterator, Mapping

from .weights import ArcCost, GivenCost, TransitStates, Weight, on_states

__all__ = ["search", "dijkstra", "walk_back", "best_walk", "transit_distances", "WeightedAdjacency", "adjacency",
           "check_ends", "check_came_from"]


def search(
    adj: Mapping,
    sources: Iterable[Hashable],
    weight: Weight,
    *,
    heuristic: Callable[[Hashable], object] | None = None,
    budget=None,
    target=None,
    cutoff=None,
    dist: dict | None = None,
    pred: dict | None = None,
) -> Iterator[tuple[Hashable, object]]:
    """Settle the nodes reachable from ``sources``, cheapest first, yielding ``(node, cost)`` for each.

    With a ``target``, only the target is yielded, when it is settled, and the
    search ends there (a loop over the search then costs nothing per node).

    Parameters
    ----------
    adj
        The adjacency: ``adj[v]`` maps each neighbour ``u`` of ``v`` to the arc's
        attribute dict (a networkx graph's ``_adj``, or a state space such as
        :class:`~planning.planners.weights.TurnStates`), or to its cost (a
        :class:`WeightedAdjacency`, searched with
        :class:`~planning.planners.weights.GivenCost`).
    sources
        Where the search starts, each at cost ``weight.zero`` (0.0 without one):
        multi-source.
    weight
        ``weight(v, u, e) -> cost | None`` for the arc from ``v`` to ``u``;
        ``None`` hides it. Its ``add(d, cost)``, if it has one, gives the cost
        of a path of cost ``d`` extended by the arc (``d + cost`` otherwise).
    heuristic
        A* when given: ``heuristic(u)`` is an admissible, consistent estimate of
        the cost left from ``u`` (``None``: the goal cannot be reached from
        ``u``, which is then never entered); nodes are settled in order of
        (cost + estimate, cost, node).
    budget
        Never enter a node whose cost (plus estimate) exceeds this.
    cutoff
        Settle no node whose cost exceeds this: a cost, or a function of the
        cost of ``target``; the search then goes on past the target, up to
        ``cutoff(cost of target)``, yielding nothing (the nodes that can lie on
        a path from the target within a ratio of its cost, for instance).
    dist, pred
        Dicts to fill with the settled costs and with the predecessors (``None``
        for a source; entries also for nodes reached but not settled yet). The
        caller keeps what has been filled when it stops iterating.

    The caller stops the search by leaving the loop (past a cost bound, at a
    goal other than a single node): nothing more is computed.
    """
    if dist is None:
        dist = {}
    if pred is None:
        pred = {}
    # the fast paths: the weight is read inline (kind: e[kind]; given: e is the cost)
    kind, given, hiding = None, False, False
    heads = {}  # the arcs the weight hides, {u: {v, ...}}
    if type(weight) is ArcCost or type(weight) is GivenCost:
        kind = weight.kind if type(weight) is ArcCost else None
        given = kind is None
        hidden_nodes = weight.nodes
        for u, v in weight.arcs:
            heads.setdefault(u, set()).add(v)
        hiding = bool(hidden_nodes or heads)
        zero, add = 0.0, None
    else:
        zero = getattr(weight, "zero", 0.0)
        add = getattr(weight, "add", None)
    plain = heuristic is None and budget is None
    bound = math.inf if budget is None else budget
    every = target is None
    relative = callable(cutoff)
    limited = cutoff is not None and not relative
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
        if limited and d > cutoff:
            return
        dist[v] = d
        if every:
            yield v, d
        elif v == target:
            if relative:
                cutoff, limited, relative = cutoff(d), True, False
            else:
                yield v, d
                return
        out = heads.get(v, ()) if heads else ()  # the heads of the hidden arcs from v
        for u, e in adj[v].items():
            if u in dist:
                continue
            if kind is not None:  # ArcCost, inline
                if not e["accessible"] or hiding and (u in hidden_nodes or u in out):
                    continue
                nd = d + e[kind]
            elif given:  # GivenCost, inline: e is the cost
                if hiding and (u in hidden_nodes or u in out):
                    continue
                nd = d + e
            else:
                w = weight(v, u, e)
                if w is None:
                    continue
                nd = d + w if add is None else add(d, w)
            if plain:
                f = nd
            else:
                if heuristic is None:
                    f = nd
                else:
                    hu = heuristic(u)
                    if hu is None:
                        continue
                    f = nd + hu
                if f > bound:
                    continue
            if u not in seen or nd < seen[u]:
                seen[u] = nd
                pred[u] = v
                heappush(heap, (f, nd, u))


def dijkstra(adj: Mapping, sources: Iterable[Hashable], weight: Weight, *, target=None, cutoff=None,
             heuristic=None, budget=None) -> tuple[dict, dict]:
    """``(dist, pred)``: the settled costs and the predecessors, up to ``target`` (every node without one).

    ``target in dist`` tells whether it was reached; :func:`walk_back` gives the
    path. Parameters as :func:`search`.
    """
    dist, pred = {}, {}
    for _ in search(adj, sources, weight, heuristic=heuristic, budget=budget, target=target, cutoff=cutoff,
                    dist=dist, pred=pred):
        pass
    return dist, pred


def best_walk(adj: Mapping, blocked: Mapping, source, target, weight: Weight, *, came_from=None,
              heuristic=None, budget=None) -> tuple[object, list] | None:
    """``(cost, walk)``: the cheapest walk from ``source`` to ``target`` that crosses no blocked transit; None if none.

    The search is :func:`search` over :class:`~planning.planners.weights.TransitStates`
    (``blocked``: area -> blocked pairs of its neighbours), starting at ``source``
    on the ``came_from`` side (the neighbour it was entered from; None: any side).
    ``heuristic`` and ``budget`` as for :func:`search`, the heuristic a function
    of a node.

    A corridor ``c`` between ``a`` and ``e``, with a room ``r`` off it, and a
    longer way round by ``d``; an obstacle in ``c`` between ``a`` and ``e``:

    >>> adj = {"a": {"c": 1.0, "d": 3.0}, "c": {"a": 1.0, "e": 1.0, "r": 1.0}, "r": {"c": 1.0},
    ...        "d": {"a": 3.0, "e": 3.0}, "e": {"c": 1.0, "d": 3.0}}
    >>> w = lambda u, v, cost: cost
    >>> best_walk(adj, {}, "a", "e", w)
    (2.0, ['a', 'c', 'e'])
    >>> best_walk(adj, {"c": frozenset({frozenset({"a", "e"})})}, "a", "e", w)
    (6.0, ['a', 'd', 'e'])
    >>> best_walk(adj, {"c": frozenset({frozenset({"a", "e"})})}, "c", "e", w, came_from="a")
    (7.0, ['c', 'a', 'd', 'e'])
    """
    states = TransitStates(adj, blocked)
    h = None if heuristic is None else (lambda s: heuristic(s[0]))
    pred = {}
    for state, cost in search(states, (states.start(source, came_from),), on_states(weight), heuristic=h,
                              budget=budget, pred=pred):
        if state[0] == target:
            return cost, [v for v, _ in walk_back(pred, state)]
    return None


def transit_distances(adj: Mapping, blocked: Mapping, source, weight: Weight, *, came_from=None) -> dict:
    """The least cost from ``source`` to every node it can reach without crossing a blocked transit.

    The least over the node's states (:func:`best_walk`'s search, to every node).
    """
    states = TransitStates(adj, blocked)
    dist = {}
    for state, cost in search(states, (states.start(source, came_from),), on_states(weight)):
        dist.setdefault(state[0], cost)
    return dist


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
    """``rows[v]``: the arcs from ``v`` that ``weight`` does not hide, ``{u: cost}`` (in the adjacency's order).

    An adjacency priced once for searches and enumerations that walk the same
    arcs many times (search it with :class:`~planning.planners.weights.GivenCost`).
    A row is computed when first read, then kept: build one per planner call, the
    map's beliefs may change between calls. With ``nodes``, only the arcs between
    nodes of ``nodes``. Its users do not depend on the order of a row (the
    searches' tie-breaking does not; the enumerators sort what they find).

    >>> adj = {"a": {"b": {"len": 1.0}, "c": {"len": 5.0}}, "b": {"a": {"len": 1.0}}, "c": {"a": {"len": 5.0}}}
    >>> rows = WeightedAdjacency(adj, lambda u, v, e: None if v == "c" else e["len"])
    >>> rows["a"], rows["c"]
    ({'b': 1.0}, {'a': 5.0})
    """

    __slots__ = ("_adj", "_weight", "_nodes")

    def __init__(self, adj: Mapping, weight: Weight, nodes: Collection | None = None):
        super().__init__()
        self._adj = adj
        self._weight = weight
        self._nodes = nodes

    def __missing__(self, v):
        weight, nodes = self._weight, self._nodes
        if type(weight) is ArcCost and not (weight.nodes or weight.arcs):  # inline, as in search
            k = weight.kind
            row = {u: e[k] for u, e in self._adj[v].items() if e["accessible"] and (nodes is None or u in nodes)}
        elif nodes is None:
            row = {u: w for u, e in self._adj[v].items() if (w := weight(v, u, e)) is not None}
        else:
            row = {u: w for u, e in self._adj[v].items() if u in nodes and (w := weight(v, u, e)) is not None}
        self[v] = row
        return row


def adjacency(m) -> Mapping:
    """The adjacency of a map's graph, as the searches read it (networkx's own algorithms read ``G._adj``)."""
    return m.graph._adj


def check_ends(m, a, b) -> None:
    """Raise :class:`~planning.errors.UnknownNode` unless ``a`` and ``b`` are nodes of the map."""
    m.check_node(a)
    m.check_node(b)


def check_came_from(m, a, came_from) -> None:
    """Raise :class:`~planning.errors.UnknownArc` unless ``came_from`` is None or a neighbour of ``a``."""
    if came_from is not None:
        m.check_arc(a, came_from)

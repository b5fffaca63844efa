"""The library of planners (the paper, section 3.2): best paths and bounded path enumeration.

Every planner is a free function over the map, ``planner(m, source, target, ...)``,
and returns node ids from ``source`` to ``target``. One file per family, as
networkx's ``algorithms/shortest_paths/``, everything re-exported here:

========================================  ==========================================================
module                                    holds
========================================  ==========================================================
:mod:`planning.planners.core`             the one search (Dijkstra, A* with a heuristic) of every
                                          planner
:mod:`planning.planners.weights`          weight functions ``weight(u, v, e) -> cost | None``
                                          (``None`` hides the arc), cost specifications,
                                          :func:`path_cost`
:mod:`planning.planners.shortest`         best paths: shortest, avoiding, least crowded, least
                                          cost, easiest
:mod:`planning.planners.paths`            :func:`all_paths`, bounded (Yen's algorithm with
                                          ``max_paths``)
:mod:`planning.planners.constrained`      through waypoints: enumerations, best walks (Held-Karp)
:mod:`planning.planners.registry`         :data:`PLANNERS` and :func:`get_planner`
========================================  ==========================================================

A new planner is a function in the file of its family, a weight (or a search
the core already runs) and one entry in :data:`PLANNERS`. All of them

* see only arcs believed accessible (``accessible`` is True on the arc): their
  weights hide the others;
* cross no transit the map believes blocked (a located obstacle inside an area,
  ``m.blocked``): the searches then run over (node, arrived-by) states, the
  best paths may be walks that pass such an area twice, and ``came_from=`` says
  which side of ``a`` a plan starts on (:mod:`planning.planners.core`);
* check their nodes first, raising :class:`~planning.errors.UnknownNode`, and raise
  :class:`~planning.errors.NoPath`, naming both nodes, when nothing joins them;
* are deterministic, with this tie-breaking rule:

  **Tie-breaking.** The searches (:mod:`~planning.planners.core`) settle nodes in order of (cost, node id),
  so among equal-cost nodes the lexicographically smaller id goes first; a node's
  predecessor is the first settled neighbour that reaches it at its least cost,
  i.e. the one with the least cost so far, then the smallest id. The result does
  not depend on the order of nodes or arcs in the map file. The enumerators
  (:func:`all_paths` and the constrained ones) return paths sorted by (cost, list of
  node ids), so equal-cost paths come in lexicographic order; the constrained
  enumerators put the walk of their ``shortest_*`` planner first among equal costs,
  so that their first walk is that planner's.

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

from .constrained import (
    EXACT_WAYPOINT_LIMIT,
    HeuristicWarning,
    ord_constrained_paths,
    shortest_ord_constrained_path,
    shortest_unord_constrained_path,
    unord_constrained_paths,
)
from .paths import MAX_PATHS, all_paths
from .registry import PLANNERS, get_planner
from .shortest import easiest_path, least_cost_path, least_crowded_path, shortest_path, shortest_path_avoiding
from .weights import TURN_PENALTY, path_cost, turn_cost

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

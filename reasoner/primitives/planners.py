"""The planner primitives: the library of planners of :mod:`planning.planners`, on the context's map.

Each single-path planner is counted (``planner_calls``), logged as a step
(``replan`` for the first call after a navigation failed, or ended with the
robot elsewhere than where it was sent, counted as ``replans`` too; ``plan`` for any other, a probe or a tour's next leg included) and its path remembered
(``planned_paths``); it fails (semidet) when the map has no accessible path.
The path enumerators return a list, empty when nothing qualifies.

Located obstacles: when the map believes some transits through the area a
plan starts from blocked (``block_transit/3``) and that area is where the robot
is, the plan starts on the robot's side of them: the planners' ``came_from``
is the area the robot entered it from (its navigation history; see
:func:`came_from`). A strategy plans from ``query_position/1`` as before.
"""

from __future__ import annotations

import math
import re
import warnings

from planning import planners
from planning.errors import NoPath, UnknownPlanner

from .context import fmt_path, need_map
from .registry import BY_KEY, FAIL, PRIMITIVES, DomainError, Raw, primitive


def _verb(ctx) -> str:
    """``replan`` for the first planner call after a navigation failed or ended elsewhere (counted as
    ``replans``), else ``plan``."""
    if ctx.counters.get("failed_since_plan"):
        ctx.counters["failed_since_plan"] = False
        ctx.counters["replans"] = ctx.counters.get("replans", 0) + 1
        return "replan"
    return "plan"


def came_from(ctx, m, a: str) -> str | None:
    """The side of ``a`` a plan from it starts on: where the robot entered ``a`` from, if it is in ``a``.

    None (any side) unless ``a`` has blocked transits, a navigation level is
    set, the robot is in ``a`` and its history shows the area it came from (a
    neighbour of ``a``). The history is read from the navigation level
    itself, without the tick a strategy's query takes (``Context.query``).
    """
    if a not in m.blocked or ctx.nav is None:
        return None
    try:
        history = list(ctx.nav.query_navigation_history())
    except (AttributeError, ValueError):
        return None
    if len(history) < 2 or history[-1] != a:
        return None
    prev = history[-2]
    return prev if m.graph.has_edge(a, prev) else None


def _plan(ctx, planner: str, a: str, b: str, call, *, detail: str = ""):
    """Run a single-path planner: count it, log it, remember the path; FAIL (logged) on NoPath."""
    m = need_map(ctx)
    ctx.counters["planner_calls"] += 1
    side = came_from(ctx, m, a)
    what = f"{_verb(ctx)} {planner}{detail} {a}{f' (entered from {side})' if side else ''} -> {b}"
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            path = list(call(m, side))
    except NoPath as exc:
        ctx.emit(f"{what}: no path ({exc})")
        return FAIL
    for w in caught:
        ctx.emit(f"{what}: warning: {w.message}")
    ctx.counters["planned_paths"].append(path)
    ctx.emit(f"{what}: {fmt_path(path)}")
    return path


def _plan_many(ctx, planner: str, a: str, b: str, call, *, detail: str = ""):
    """Run a multi-path planner: count and log it; an empty list when nothing qualifies."""
    m = need_map(ctx)
    ctx.counters["planner_calls"] += 1
    side = came_from(ctx, m, a)
    try:
        paths = [list(p) for p in call(m, side)]
    except NoPath as exc:
        paths = []
        ctx.emit(f"{_verb(ctx)} {planner}{detail} {a} -> {b}: no path ({exc})")
        return paths
    first = f", first {fmt_path(paths[0])}" if paths else ""
    ctx.emit(f"{_verb(ctx)} {planner}{detail} {a} -> {b}: {len(paths)} path{'s' * (len(paths) != 1)}{first}")
    return paths


_OPTION = re.compile(r"^\s*(max_cost_ratio|max_paths)\(\s*([-+]?[0-9.eE+-]+)\s*\)\s*$")


def _options(opts: list) -> dict:
    """``[max_cost_ratio(1.3), max_paths(5)]`` (as texts) -> keyword arguments."""
    out = {}
    for o in opts:
        m = _OPTION.match(str(o))
        if not m:
            raise DomainError(
                "planner_option", Raw(o),
                f"unknown planner option {o} (known: max_cost_ratio(R), max_paths(N))",
            )
        key, raw = m.group(1), m.group(2)
        try:
            value = float(raw) if key == "max_cost_ratio" else int(raw)
        except ValueError:
            raise DomainError("planner_option", Raw(o), f"bad value in planner option {o}") from None
        if not math.isfinite(value) or value <= 0 or (key == "max_cost_ratio" and value < 1):
            raise DomainError("planner_option", Raw(o), f"planner option {o} out of range")
        out[key] = value
    return out


@primitive("shortest_path", "+From:node, +To:node, -Path:path", "semidet", "planner",
           "The geometrically shortest accessible path; fails if there is none.")
def shortest_path(ctx, a, b):
    return _plan(ctx, "shortest_path", a, b, lambda m, cf: planners.shortest_path(m, a, b, came_from=cf))


@primitive("shortest_path_avoiding", "+From:node, +To:node, +Avoid:nodes, -Path:path", "semidet", "planner",
           "The geometrically shortest accessible path through none of the nodes Avoid; fails if there is none.")
def shortest_path_avoiding(ctx, a, b, avoid):
    return _plan(ctx, "shortest_path_avoiding", a, b,
                 lambda m, cf: planners.shortest_path_avoiding(m, a, b, avoid, came_from=cf), detail=f"({fmt_path(avoid)})")


@primitive("least_crowded_path", "+From:node, +To:node, -Path:path", "semidet", "planner",
           "The accessible path of least crowding cost (ties: geometric length); fails if there is none.")
def least_crowded_path(ctx, a, b):
    return _plan(ctx, "least_crowded_path", a, b, lambda m, cf: planners.least_crowded_path(m, a, b, came_from=cf))


@primitive("easiest_path", "+From:node, +To:node, -Path:path", "semidet", "planner",
           "The accessible path of least navigation cost, turns included; fails if there is none.")
def easiest_path(ctx, a, b):
    return _plan(ctx, "easiest_path", a, b, lambda m, cf: planners.easiest_path(m, a, b, came_from=cf))


@primitive("least_cost_path", "+From:node, +To:node, +Pairs:pairs, -Path:path", "semidet", "planner",
           "The accessible path of least combined cost, Weights like [geometric-1.0, crowding-4.0].")
def least_cost_path(ctx, a, b, weights):
    return _plan(ctx, "least_cost_path", a, b, lambda m, cf: planners.least_cost_path(m, a, b, weights, came_from=cf))


@primitive("plan", "+Planner:atom, +From:node, +To:node, -Path:path", "semidet", "planner",
           "Run the single-path planner named Planner (e.g. shortest_path); domain_error for an unknown name.")
def plan(ctx, planner, a, b):
    try:
        planners.get_planner(planner)
    except UnknownPlanner as exc:
        raise DomainError("planner", planner, str(exc)) from None
    usable = single_path_planners()
    if planner not in usable:
        raise DomainError(
            "planner", planner,
            f"planner {planner!r} does not take just (From, To) to return one path; call {planner}/"
            f"{_arity_hint(planner)} instead (plan/4 takes: {', '.join(usable)})",
        )
    return BY_KEY[f"{planner}/3"].fn(ctx, a, b)


#: the shape of the planners plan/4 runs: their registry entry reads (+From:node, +To:node, -Path:path)
_FROM_TO = (("+", "node"), ("+", "node"), ("-", "path"))


def single_path_planners() -> list[str]:
    """The planners ``plan/4`` runs by name: those of :data:`planning.planners.PLANNERS` whose
    registry entry here has the shape ``(+From:node, +To:node, -Path:path)``."""
    return sorted(p.name for p in PRIMITIVES
                  if p.category == "planner" and p.name in planners.PLANNERS
                  and tuple((q.mode, q.type) for q in p.params) == _FROM_TO)


def _arity_hint(name: str) -> str:
    arities = sorted(p.arity for p in PRIMITIVES if p.name == name)
    return "/".join(str(a) for a in arities) or "?"


# A predicate with two arities is one function whose last argument is optional; its registry
# entries are stacked, the shorter one (registered first) right above the function.


@primitive("all_paths", "+From:node, +To:node, +Options:options, -Paths:paths", "det", "planner",
           "The simple accessible paths within the bounds [max_cost_ratio(R), max_paths(N)], cheapest first.")
@primitive("all_paths", "+From:node, +To:node, -Paths:paths", "det", "planner",
           "Every simple accessible path, cheapest first ([] if none); more than 10,000 is an error (too_many_paths): prefer all_paths/4 with max_paths(N).")
def all_paths(ctx, a, b, opts=()):
    kw = _options(opts)
    return _plan_many(ctx, "all_paths", a, b, lambda m, cf: planners.all_paths(m, a, b, **kw, came_from=cf), detail=_kw(kw))


def _kw(kw):
    return "" if not kw else "(" + ", ".join(f"{k}={v}" for k, v in kw.items()) + ")"


@primitive("ord_constrained_paths", "+From:node, +To:node, +Via:nodes, +Options:options, -Paths:paths", "det",
           "planner", "ord_constrained_paths/4 within the bounds [max_cost_ratio(R), max_paths(N)].")
@primitive("ord_constrained_paths", "+From:node, +To:node, +Via:nodes, -Paths:paths", "det", "planner",
           "The accessible walks through every node of Via in list order (one simple path per leg, so a room can be a stop), cheapest first, the first the shortest; more than 10,000 is an error (too_many_paths).")
def ord_constrained_paths(ctx, a, b, via, opts=()):
    kw = _options(opts)
    return _plan_many(ctx, "ord_constrained_paths", a, b,
                      lambda m, cf: planners.ord_constrained_paths(m, a, b, via, **kw, came_from=cf),
                      detail=f" via {fmt_path(via)}{_kw(kw)}")


@primitive("unord_constrained_paths", "+From:node, +To:node, +Via:nodes, +Options:options, -Paths:paths", "det",
           "planner", "unord_constrained_paths/4 within the bounds [max_cost_ratio(R), max_paths(N)].")
@primitive("unord_constrained_paths", "+From:node, +To:node, +Via:nodes, -Paths:paths", "det", "planner",
           "The accessible walks through every node of Via in any order (one simple path per leg), cheapest first, the first the shortest; more than 10,000 is an error (too_many_paths).")
def unord_constrained_paths(ctx, a, b, via, opts=()):
    kw = _options(opts)
    return _plan_many(ctx, "unord_constrained_paths", a, b,
                      lambda m, cf: planners.unord_constrained_paths(m, a, b, via, **kw, came_from=cf),
                      detail=f" via {fmt_path(via)}{_kw(kw)}")


@primitive("shortest_ord_constrained_path", "+From:node, +To:node, +Via:nodes, -Path:path", "semidet", "planner",
           "The shortest accessible walk through every node of Via in list order; fails if there is none.")
def shortest_ord_constrained_path(ctx, a, b, via):
    return _plan(ctx, "shortest_ord_constrained_path", a, b,
                 lambda m, cf: planners.shortest_ord_constrained_path(m, a, b, via, came_from=cf), detail=f" via {fmt_path(via)}")


@primitive("shortest_unord_constrained_path", "+From:node, +To:node, +Via:nodes, -Path:path", "semidet", "planner",
           "The shortest accessible walk through every node of Via in any order; fails if there is none.")
def shortest_unord_constrained_path(ctx, a, b, via):
    return _plan(ctx, "shortest_unord_constrained_path", a, b,
                 lambda m, cf: planners.shortest_unord_constrained_path(m, a, b, via, came_from=cf),
                 detail=f" via {fmt_path(via)}")


@primitive("path_cost", "+Path:path, +KindOrPairs:kind_or_pairs, -Cost:number", "det", "planner",
           "The cost of the path for a cost kind (geometric, ...) or a list of Kind-Weight pairs.")
def path_cost(ctx, path, kind):
    return planners.path_cost(need_map(ctx), path, kind)

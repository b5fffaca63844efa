"""The ONE registry of foreign predicates: every primitive a strategy can call.

Each :class:`Primitive` names the Prolog predicate (the paper's vocabulary in
snake_case), its parameters with their modes and types, the Python function that
implements it, its determinism, a one-line doc and a category (``map``,
``planner``, ``transform``, ``command``, ``query``). The engine
(:mod:`reasoner.engine`) registers every entry of :data:`PRIMITIVES`;
``tacnav primitives`` and the reference docs are generated from the same table;
``reasoner/primitives.pl`` carries the PlDoc header of each (a test checks the
two agree).

Parameter types say how an argument is read from Prolog (mode ``+``) or built
for it (mode ``-``), and what an input must be; the bridge checks every input
before the implementation runs, with the ISO error a Prolog programmer expects
(``must_be/2``'s): ``instantiation_error`` for an unbound argument, element or
list tail, ``type_error(Type, Culprit)``, ``domain_error(Domain, Culprit)``:

``node``, ``atom``   an atom (a node id, a planner name, ...)
``cost_kind``        an atom among ``geometric``, ``navigation``, ``crowding`` (``domain_error(cost_kind, K)``)
``path``             a non-empty proper list of atoms (``domain_error(non_empty_list, [])``)
``nodes``            a proper list of atoms, possibly empty (waypoints, nodes to avoid)
``paths``            a non-empty list of paths (lists of atoms)
``number``           an integer or a float
``pairs``            a non-empty list of ``Kind-Weight`` pairs (a cost combination), each
                     ``Kind`` a cost kind, each ``Weight`` a finite number >= 0
                     (``domain_error(not_less_than_zero, W)``, ``domain_error(finite_number, W)``)
``kind_or_pairs``    a cost kind or a list of pairs
``options``          a list of ``max_cost_ratio(R)`` / ``max_paths(N)`` terms (``domain_error(planner_option, O)``)
``term``             a ground atom or compound term (read as its text; built from text)
``moves``            a list of move terms ``follow_to(N,Kind,Side)`` / ``turn_to(Side)`` (``domain_error(move, M)``)
``value``            any term (read as a Python value); an output built from any Python value

Implementation functions take the :class:`~reasoner.engine.Context` first, then
the input arguments in order, and return the output (a tuple when there are
several); a ``semidet`` predicate without outputs returns a bool, and any
``semidet`` predicate returns :data:`FAIL` to fail. Planners fail (semidet) when
no accessible path exists, and log it; every other Python error becomes a Prolog
error term (see :func:`reasoner.engine.error_term_text`): a ``ValueError`` from a
map, planner or transform primitive is a ``domain_error`` on its input (see
:func:`reasoner.engine.make_callback`), one from a command or query a
``tacnav_error(navigation, Msg)``.
"""

from __future__ import annotations

import importlib
import math
import re
import warnings
from dataclasses import dataclass
from typing import Callable

from planning import map as pmap
from planning.errors import NoPath, TacnavError

__all__ = [
    "CATEGORIES",
    "PARAM_TYPES",
    "FAIL",
    "Param",
    "Primitive",
    "PRIMITIVES",
    "BY_KEY",
    "DomainError",
    "NoContext",
    "primitive",
    "planning_module",
]

CATEGORIES = ("map", "planner", "transform", "command", "query")
PARAM_TYPES = (
    "node", "atom", "cost_kind", "path", "nodes", "paths", "number", "pairs", "kind_or_pairs", "options", "term",
    "moves", "value",
)


class _Fail:
    def __repr__(self):
        return "FAIL"


#: returned by an implementation to make its (semidet) predicate fail
FAIL = _Fail()


class DomainError(ValueError):
    """An argument of the right type but outside the accepted set: ``domain_error(Domain, Culprit)``.

    ``domain`` is Prolog text (``cost_kind``, ``non_empty_list``, ...);
    ``culprit`` a Python value (a ``str`` is an atom, see
    :func:`reasoner.convert.value_text`) or a :class:`_Raw` term text.
    ``where`` (set by the bridge for an input it checked) names the argument.
    """

    def __init__(self, domain: str, culprit, message: str):
        self.domain = domain
        self.culprit = culprit
        self.where = ""
        super().__init__(message)

    def __str__(self):
        msg = super().__str__()
        return f"{self.where}: {msg}" if self.where else msg


class NoContext(TacnavError):
    """A primitive needs a map (``no_map``) or a navigation level (``no_navigation``) that is not set."""

    def __init__(self, kind: str, message: str):
        self.kind = kind
        super().__init__(message)


@dataclass(frozen=True)
class Param:
    mode: str  # "+" or "-"
    name: str
    type: str

    def __post_init__(self):
        if self.mode not in "+-" or self.type not in PARAM_TYPES:
            raise ValueError(f"bad parameter {self}")


@dataclass(frozen=True)
class Primitive:
    """One foreign predicate."""

    name: str
    params: tuple[Param, ...]
    fn: Callable
    det: str  # "det" or "semidet"
    doc: str
    category: str

    @property
    def arity(self) -> int:
        return len(self.params)

    @property
    def key(self) -> str:
        """``name/arity``."""
        return f"{self.name}/{self.arity}"

    @property
    def head(self) -> str:
        """The PlDoc head: ``shortest_path(+From, +To, -Path)``."""
        if not self.params:
            return self.name
        return f"{self.name}({', '.join(p.mode + p.name for p in self.params)})"

    @property
    def modes(self) -> str:
        return ", ".join(p.mode + p.name for p in self.params)

    @property
    def inputs(self) -> tuple[int, ...]:
        return tuple(i for i, p in enumerate(self.params) if p.mode == "+")

    @property
    def outputs(self) -> tuple[int, ...]:
        return tuple(i for i, p in enumerate(self.params) if p.mode == "-")


def _params(spec: str) -> tuple[Param, ...]:
    """``"+From:node, -Path:path"`` -> Params."""
    out = []
    for item in filter(None, (s.strip() for s in spec.split(","))):
        m = re.fullmatch(r"([+-])([A-Z]\w*):(\w+)", item)
        if not m:
            raise ValueError(f"bad parameter spec {item!r}")
        out.append(Param(m.group(1), m.group(2), m.group(3)))
    return tuple(out)


PRIMITIVES: list[Primitive] = []


def primitive(name: str, spec: str, det: str, category: str, doc: str):
    """Decorator: register the function as the primitive ``name`` with parameters ``spec``."""
    if det not in ("det", "semidet") or category not in CATEGORIES:
        raise ValueError(f"{name}: bad det {det!r} or category {category!r}")

    def deco(fn):
        PRIMITIVES.append(Primitive(name, _params(spec), fn, det, doc, category))
        return fn

    return deco


_MODULES: dict = {}


def planning_module(name: str):
    """Import ``planning.<name>`` lazily (the planners are written in parallel); a clear error if absent."""
    mod = _MODULES.get(name)
    if mod is not None:
        return mod
    try:
        mod = _MODULES[name] = importlib.import_module(f"planning.{name}")
        return mod
    except ModuleNotFoundError as exc:
        if exc.name != f"planning.{name}":
            raise
        raise NoContext("not_available", f"planning.{name} is not available yet (module missing)") from None


# -- context helpers -------------------------------------------------------------


def _map(ctx):
    m = ctx.map
    if m is None:
        raise NoContext("no_map", "no map loaded: set one with Engine.set_context(map=...) or tacnav shell --map")
    if ctx.nav is not None:
        try:
            m.now = float(ctx.nav.sim_time)
        except AttributeError:  # a navigation level without a clock: the map keeps its own
            pass
    return m


def _nav(ctx):
    nav = ctx.nav
    if nav is None:
        raise NoContext(
            "no_navigation",
            "no navigation level: set one with Engine.set_context(nav=...) or tacnav shell --scenario",
        )
    return nav


def check_kind(kind: str) -> str:
    """A cost kind (``cost_kind`` parameters): ``domain_error(cost_kind, K)`` for another atom."""
    if kind not in pmap.COST_KINDS:
        raise DomainError("cost_kind", kind, f"unknown cost kind {kind!r} (known: {', '.join(pmap.COST_KINDS)})")
    return kind


def check_weights(pairs: dict) -> dict:
    """A cost combination (``pairs`` parameters): known kinds, finite weights >= 0, at least one."""
    if not pairs:
        raise DomainError("non_empty_list", [], "a cost combination needs at least one Kind-Weight pair")
    for k, w in pairs.items():
        check_kind(k)
        if not math.isfinite(w):
            raise DomainError("finite_number", w, f"the weight of {k} must be a finite number, not {w}")
        if w < 0:
            raise DomainError("not_less_than_zero", w, f"the weight of {k} must be >= 0, not {w}")
    return pairs


def check_path(path: list) -> list:
    """A path (``path`` parameters): at least one node."""
    if not path:
        raise DomainError("non_empty_list", [], "a path has at least one node, not []")
    return path


def _fmt_path(path) -> str:
    return "[" + ", ".join(path) + "]"


def _verb(ctx) -> str:
    """``plan`` for a run's first planner call, ``replan`` for the later ones."""
    return "plan" if ctx.counters["planner_calls"] <= 1 else "replan"


def _plan(ctx, planner: str, a: str, b: str, call, *, detail: str = ""):
    """Run a single-path planner: count it, log it, remember the path; FAIL (logged) on NoPath."""
    m = _map(ctx)
    ctx.counters["planner_calls"] += 1
    what = f"{_verb(ctx)} {planner}{detail} {a} -> {b}"
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            path = list(call(m))
    except NoPath as exc:
        ctx.emit(f"{what}: no path ({exc})")
        return FAIL
    for w in caught:
        ctx.emit(f"{what}: warning: {w.message}")
    ctx.counters["planned_paths"].append(path)
    ctx.emit(f"{what}: {_fmt_path(path)}")
    return path


def _plan_many(ctx, planner: str, a: str, b: str, call, *, detail: str = ""):
    """Run a multi-path planner: count and log it; an empty list when nothing qualifies."""
    m = _map(ctx)
    ctx.counters["planner_calls"] += 1
    try:
        paths = [list(p) for p in call(m)]
    except NoPath as exc:
        paths = []
        ctx.emit(f"{_verb(ctx)} {planner}{detail} {a} -> {b}: no path ({exc})")
        return paths
    first = f", first {_fmt_path(paths[0])}" if paths else ""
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
                "planner_option", _Raw(o),
                f"unknown planner option {o} (known: max_cost_ratio(R), max_paths(N))",
            )
        key, raw = m.group(1), m.group(2)
        try:
            value = float(raw) if key == "max_cost_ratio" else int(raw)
        except ValueError:
            raise DomainError("planner_option", _Raw(o), f"bad value in planner option {o}") from None
        if not math.isfinite(value) or value <= 0 or (key == "max_cost_ratio" and value < 1):
            raise DomainError("planner_option", _Raw(o), f"planner option {o} out of range")
        out[key] = value
    return out


# -- map -----------------------------------------------------------------------------


@primitive("node_get_type", "+Node:node, -Type:atom", "det", "map",
           "The node's type: corridor, open_space, room or cross.")
def node_get_type(ctx, node):
    return pmap.node_get_type(_map(ctx), node)


@primitive("node_get_objects", "+Node:node, -Objects:nodes", "det", "map", "The objects the node holds.")
def node_get_objects(ctx, node):
    return pmap.node_get_objects(_map(ctx), node)


@primitive("node_get_landmarks", "+Node:node, -Landmarks:nodes", "det", "map", "The landmarks of the node.")
def node_get_landmarks(ctx, node):
    return pmap.node_get_landmarks(_map(ctx), node)


@primitive("node_get_accessible_nodes", "+Node:node, -Nodes:nodes", "det", "map",
           "The neighbours reached through arcs believed accessible, sorted by id.")
def node_get_accessible_nodes(ctx, node):
    return pmap.node_get_accessible_nodes(_map(ctx), node)


@primitive("arc_get_type", "+From:node, +To:node, -Type:atom", "det", "map", "The arc's type: open or door.")
def arc_get_type(ctx, a, b):
    return pmap.arc_get_type(_map(ctx), a, b)


@primitive("arc_get_cost", "+From:node, +To:node, +Kind:cost_kind, -Cost:number", "det", "map",
           "One of the arc's costs: geometric, navigation or crowding (learned included).")
def arc_get_cost(ctx, a, b, kind):
    return pmap.arc_get_cost(_map(ctx), a, b, kind)


@primitive("arc_get_crowding", "+From:node, +To:node, -Cost:number", "det", "map",
           "The arc's crowding cost: the map's prior plus what was learned.")
def arc_get_crowding(ctx, a, b):
    return pmap.arc_get_crowding(_map(ctx), a, b)


@primitive("arc_add_failure_description", "+From:node, +To:node, +Description:term", "det", "map",
           "Store a time-stamped failure description (any term) on the arc; crowding ones teach its cost.")
def arc_add_failure_description(ctx, a, b, description):
    m = _map(ctx)
    rec = pmap.arc_add_failure_description(m, a, b, description)
    ctx.emit(f"map: arc {a}-{b} failure {rec.term} recorded at {rec.time:.1f}s")


@primitive("arc_get_failure_descriptions", "+From:node, +To:node, -Descriptions:value", "det", "map",
           "The failure descriptions stored on the arc, oldest first, as Time-Description pairs.")
def arc_get_failure_descriptions(ctx, a, b):
    from .engine import _parses

    recs = pmap.arc_get_failure_descriptions(_map(ctx), a, b)
    terms = [r.term if _parses(r.term) else _q(r.term) for r in recs]
    return _Raw("[" + ",".join(f"{float(r.time)!r}-({t})" for r, t in zip(recs, terms)) + "]")


@primitive("set_arc_inaccessible", "+From:node, +To:node", "det", "map",
           "Believe the arc inaccessible (recorded, so belief revision keeps it).")
def set_arc_inaccessible(ctx, a, b):
    pmap.set_arc_inaccessible(_map(ctx), a, b)
    ctx.emit(f"map: arc {a}-{b} set inaccessible")


@primitive("set_arc_accessible", "+From:node, +To:node", "det", "map",
           "Believe the arc accessible again, forgetting earlier blocking records.")
def set_arc_accessible(ctx, a, b):
    pmap.set_arc_accessible(_map(ctx), a, b)
    ctx.emit(f"map: arc {a}-{b} set accessible")


@primitive("arc_accessible", "+From:node, +To:node", "semidet", "map",
           "Succeeds if the arc is currently believed accessible, fails otherwise.")
def arc_accessible(ctx, a, b):
    return pmap.arc_accessible(_map(ctx), a, b)


@primitive("revise_arcs_accessibility", "", "det", "map",
           "Recompute every arc's accessibility from its time-stamped records (belief revision).")
def revise_arcs_accessibility(ctx):
    changed = pmap.revise_arcs_accessibility(_map(ctx))
    for a, b in changed:
        state = "accessible" if ctx.map.graph.edges[a, b]["accessible"] else "inaccessible"
        ctx.emit(f"map: revision made arc {a}-{b} {state}")


@primitive("object_location", "+Object:atom, -Node:node", "det", "map", "The node that holds the object.")
def object_location(ctx, obj):
    return pmap.object_location(_map(ctx), obj)


# -- planners ----------------------------------------------------------------------


def _planners():
    return planning_module("planners")


@primitive("shortest_path", "+From:node, +To:node, -Path:path", "semidet", "planner",
           "The geometrically shortest accessible path; fails if there is none.")
def shortest_path(ctx, a, b):
    return _plan(ctx, "shortest_path", a, b, lambda m: _planners().shortest_path(m, a, b))


@primitive("shortest_path_avoiding", "+From:node, +To:node, +Avoid:nodes, -Path:path", "semidet", "planner",
           "The geometrically shortest accessible path through none of the nodes Avoid; fails if there is none.")
def shortest_path_avoiding(ctx, a, b, avoid):
    return _plan(ctx, "shortest_path_avoiding", a, b,
                 lambda m: _planners().shortest_path_avoiding(m, a, b, avoid), detail=f"({_fmt_path(avoid)})")


@primitive("least_crowded_path", "+From:node, +To:node, -Path:path", "semidet", "planner",
           "The accessible path of least crowding cost (ties: geometric length); fails if there is none.")
def least_crowded_path(ctx, a, b):
    return _plan(ctx, "least_crowded_path", a, b, lambda m: _planners().least_crowded_path(m, a, b))


@primitive("easiest_path", "+From:node, +To:node, -Path:path", "semidet", "planner",
           "The accessible path of least navigation cost, turns included; fails if there is none.")
def easiest_path(ctx, a, b):
    return _plan(ctx, "easiest_path", a, b, lambda m: _planners().easiest_path(m, a, b))


@primitive("least_cost_path", "+From:node, +To:node, +Pairs:pairs, -Path:path", "semidet", "planner",
           "The accessible path of least combined cost, Weights like [geometric-1.0, crowding-4.0].")
def least_cost_path(ctx, a, b, weights):
    return _plan(ctx, "least_cost_path", a, b, lambda m: _planners().least_cost_path(m, a, b, weights))


@primitive("plan", "+Planner:atom, +From:node, +To:node, -Path:path", "semidet", "planner",
           "Run the single-path planner named Planner (e.g. shortest_path); domain_error for an unknown name.")
def plan(ctx, planner, a, b):
    from planning.errors import UnknownPlanner

    mod = _planners()
    try:
        fn = mod.get_planner(planner)
    except UnknownPlanner as exc:
        raise DomainError("planner", planner, str(exc)) from None
    usable = _from_to_planners(mod)
    if planner not in usable:
        raise DomainError(
            "planner", planner,
            f"planner {planner!r} does not take just (From, To) to return one path; call {planner}/"
            f"{_arity_hint(planner)} instead (plan/4 takes: {', '.join(usable)})",
        )
    return _plan(ctx, planner, a, b, lambda m: fn(m, a, b))


def _from_to_planners(mod) -> list[str]:
    """The registered planners that take (map, From, To) and return one path."""
    import inspect

    out = []
    for name, fn in mod.PLANNERS.items():
        if name.startswith("all_") or name.endswith("_paths"):
            continue  # these return lists of paths
        params = [p for p in inspect.signature(fn).parameters.values()
                  if p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
        if len(params) == 3:
            out.append(name)
    return sorted(out)


def _arity_hint(name: str) -> str:
    arities = sorted(p.arity for p in PRIMITIVES if p.name == name)
    return "/".join(str(a) for a in arities) or "?"


@primitive("all_paths", "+From:node, +To:node, -Paths:paths", "det", "planner",
           "Every simple accessible path, cheapest first ([] if none); more than 10,000 is an error (too_many_paths): prefer all_paths/4 with max_paths(N).")
def all_paths3(ctx, a, b):
    return all_paths4(ctx, a, b, [])


@primitive("all_paths", "+From:node, +To:node, +Options:options, -Paths:paths", "det", "planner",
           "The simple accessible paths within the bounds [max_cost_ratio(R), max_paths(N)], cheapest first.")
def all_paths4(ctx, a, b, opts):
    kw = _options(opts)
    return _plan_many(ctx, "all_paths", a, b, lambda m: _planners().all_paths(m, a, b, **kw), detail=_kw(kw))


def _kw(kw):
    return "" if not kw else "(" + ", ".join(f"{k}={v}" for k, v in kw.items()) + ")"


@primitive("ord_constrained_paths", "+From:node, +To:node, +Via:nodes, -Paths:paths", "det", "planner",
           "The simple accessible paths through every node of Via in order, cheapest first.")
def ord_constrained_paths4(ctx, a, b, via):
    return ord_constrained_paths5(ctx, a, b, via, [])


@primitive("ord_constrained_paths", "+From:node, +To:node, +Via:nodes, +Options:options, -Paths:paths", "det",
           "planner", "ord_constrained_paths/4 within the bounds [max_cost_ratio(R), max_paths(N)].")
def ord_constrained_paths5(ctx, a, b, via, opts):
    kw = _options(opts)
    return _plan_many(ctx, "ord_constrained_paths", a, b,
                      lambda m: _planners().ord_constrained_paths(m, a, b, via, **kw),
                      detail=f" via {_fmt_path(via)}{_kw(kw)}")


@primitive("unord_constrained_paths", "+From:node, +To:node, +Via:nodes, -Paths:paths", "det", "planner",
           "The accessible paths through every node of Via in any order, cheapest first.")
def unord_constrained_paths4(ctx, a, b, via):
    return unord_constrained_paths5(ctx, a, b, via, [])


@primitive("unord_constrained_paths", "+From:node, +To:node, +Via:nodes, +Options:options, -Paths:paths", "det",
           "planner", "unord_constrained_paths/4 within the bounds [max_cost_ratio(R), max_paths(N)].")
def unord_constrained_paths5(ctx, a, b, via, opts):
    kw = _options(opts)
    return _plan_many(ctx, "unord_constrained_paths", a, b,
                      lambda m: _planners().unord_constrained_paths(m, a, b, via, **kw),
                      detail=f" via {_fmt_path(via)}{_kw(kw)}")


@primitive("shortest_ord_constrained_path", "+From:node, +To:node, +Via:nodes, -Path:path", "semidet", "planner",
           "The shortest accessible path through every node of Via in order; fails if there is none.")
def shortest_ord_constrained_path(ctx, a, b, via):
    return _plan(ctx, "shortest_ord_constrained_path", a, b,
                 lambda m: _planners().shortest_ord_constrained_path(m, a, b, via), detail=f" via {_fmt_path(via)}")


@primitive("shortest_unord_constrained_path", "+From:node, +To:node, +Via:nodes, -Path:path", "semidet", "planner",
           "The shortest accessible path through every node of Via in any order; fails if there is none.")
def shortest_unord_constrained_path(ctx, a, b, via):
    return _plan(ctx, "shortest_unord_constrained_path", a, b,
                 lambda m: _planners().shortest_unord_constrained_path(m, a, b, via),
                 detail=f" via {_fmt_path(via)}")


@primitive("path_cost", "+Path:path, +KindOrPairs:kind_or_pairs, -Cost:number", "det", "planner",
           "The cost of the path for a cost kind (geometric, ...) or a list of Kind-Weight pairs.")
def path_cost(ctx, path, kind):
    return _planners().path_cost(_map(ctx), path, kind)


# -- transforms and moves ---------------------------------------------------------


def _transforms():
    return planning_module("transforms")


def _moves():
    return planning_module("moves")


@primitive("common_subpath", "+Paths:paths, -Subpath:nodes", "det", "transform",
           "The longest initial subpath common to all the paths given.")
def common_subpath(ctx, paths):
    return list(_transforms().common_subpath(paths))


@primitive("rectify_path", "+Path:path, -Subpaths:paths", "det", "transform",
           "Split the path into straight subpaths (no turns); consecutive ones share their end/start node.")
def rectify_path(ctx, path):
    return [list(p) for p in _transforms().rectify_path(_map(ctx), path)]


@primitive("path_to_end", "+Path:path, +Node:node, -Rest:path", "det", "transform",
           "The part of the path from Node (which must be on it) to its end.")
def path_to_end(ctx, path, node):
    return list(_transforms().path_to_end(path, node))


@primitive("path_to_moves", "+Path:path, -Moves:moves", "det", "transform",
           "The shortest list of move operations (follow_to/3, turn_to/1) that describes the path.")
def path_to_moves(ctx, path):
    return _moves().path_to_moves(_map(ctx), path)


@primitive("moves_to_path", "+Start:node, +Facing:atom, +Moves:moves, -Path:path", "det", "transform",
           "Carry out the move operations from Start facing Facing (a neighbour or north/east/south/west).")
def moves_to_path(ctx, start, facing, moves):
    m = _map(ctx)
    mod = _moves()
    m.check_node(start)
    if facing not in mod.COMPASS and not m.graph.has_edge(start, facing):
        raise DomainError("facing", facing, f"facing {facing!r} is neither a neighbour of {start!r} nor a compass "
                                            f"direction ({', '.join(mod.COMPASS)})")
    return list(mod.moves_to_path(m, start, facing, moves))


# -- interface: commands ---------------------------------------------------------------


@primitive("start_navigation", "+Path:path", "det", "command",
           "Start navigating along Path (its first node is where the robot is); returns at once.")
def start_navigation(ctx, path):
    nav = _nav(ctx)
    nav.start_navigation(path)
    ctx.counters["navigations"] += 1
    ctx.emit(f"navigation started along {_fmt_path(path)}")


@primitive("suspend_navigation", "", "det", "command", "Stop the robot where it is; the navigation can be restarted.")
def suspend_navigation(ctx):
    _nav(ctx).suspend_navigation()
    ctx.emit("navigation suspended")


@primitive("restart_navigation", "", "det", "command",
           "Go on with a suspended navigation, or retry a failed one along its remaining path.")
def restart_navigation(ctx):
    _nav(ctx).restart_navigation()
    ctx.counters["restarts"] += 1
    ctx.emit("navigation restarted")


@primitive("kill_navigation", "", "det", "command", "End the current navigation; the state becomes idle.")
def kill_navigation(ctx):
    _nav(ctx).kill_navigation()
    ctx.emit("navigation killed")


@primitive("signal_robot_presence", "", "det", "command",
           "Beep: people near the robot step out of its way for a while.")
def signal_robot_presence(ctx):
    _nav(ctx).signal_robot_presence()
    ctx.emit("robot presence signalled")


@primitive("perceive_fixed_obstacle", "", "semidet", "command",
           "Succeeds if the sonar shows, ahead, an obstacle that is not a wall and does not move.")
def perceive_fixed_obstacle(ctx):
    seen = bool(_nav(ctx).perceive_fixed_obstacle())
    ctx.emit(f"perceive fixed obstacle: {'yes' if seen else 'no'}")
    return seen


@primitive("perceive_crowding", "", "semidet", "command",
           "Succeeds if the sonar shows several distinct moving obstacles near the robot.")
def perceive_crowding(ctx):
    seen = bool(_nav(ctx).perceive_crowding())
    ctx.emit(f"perceive crowding: {'yes' if seen else 'no'}")
    return seen


@primitive("wait", "+Seconds:number", "det", "command", "Let Seconds of simulated time pass.")
def wait(ctx, seconds):
    try:
        secs = float(seconds)
    except OverflowError:  # a big integer
        secs = math.copysign(math.inf, seconds)
    if not math.isfinite(secs):
        raise DomainError("finite_number", seconds, f"wait/1: cannot wait {seconds} s (not a finite number)")
    if secs < 0:
        raise DomainError("not_less_than_zero", seconds, f"wait/1: cannot wait {seconds} s (negative)")
    _nav(ctx).wait(secs)


@primitive("wait_navigation", "-State:atom", "det", "command",
           "Block (in simulated time) until the navigation is no longer navigating; State is its final state.")
def wait_navigation(ctx):
    state = str(_nav(ctx).wait_navigation())
    ctx.emit(f"navigation ended: {state}")
    return state


# -- interface: queries -----------------------------------------------------------------


@primitive("query_position", "-Node:node", "det", "query", "The node whose area contains the robot.")
def query_position(ctx):
    return _nav(ctx).query_position()


@primitive("query_state", "-State:atom", "det", "query",
           "The navigation's state: idle, navigating, suspended, success or failure.")
def query_state(ctx):
    return str(_nav(ctx).query_state())


@primitive("query_failure_description", "-Description:term", "semidet", "query",
           "Why the last navigation failed: obstacle(A,B), bumper(A,B), emergency_stop(A,B) or lost(Expected,Actual);"
           " fails if it did not.")
def query_failure_description(ctx):
    nav = _nav(ctx)
    fd = nav.query_failure_description()
    if fd is None:
        return FAIL
    key = (ctx.counters["navigations"], ctx.counters["restarts"], str(fd))
    if ctx._last_failure != key:
        ctx._last_failure = key
        rec = {"kind": fd.kind, "at": float(nav.sim_time)}
        if fd.kind == "lost":
            rec.update(node=fd.b, expected=fd.a)
        else:
            rec["arc"] = [fd.a, fd.b]
        ctx.counters["failures"].append(rec)
        ctx.emit(f"failure: {fd}")
    return _Raw(f"{fd.kind}({_q(fd.a)},{_q(fd.b)})")


@primitive("query_time", "-Seconds:number", "semidet", "query",
           "The simulated time in seconds since the start; fails when no navigation level is set.")
def query_time(ctx):
    if ctx.nav is None:
        return FAIL
    return float(ctx.nav.sim_time)


@primitive("query_navigation_history", "-Nodes:nodes", "det", "query",
           "The nodes the robot actually passed through, in order, since the start.")
def query_navigation_history(ctx):
    return list(_nav(ctx).query_navigation_history())


# -- helpers used by the engine ------------------------------------------------------------------


class _Raw(str):
    """An output already written as Prolog text (parsed, not quoted as an atom)."""


def _q(s):
    from .convert import quote_atom

    return quote_atom(str(s))


BY_KEY: dict[str, Primitive] = {p.key: p for p in PRIMITIVES}
if len(BY_KEY) != len(PRIMITIVES):  # pragma: no cover - a registry mistake
    raise RuntimeError("two primitives share a name/arity")


# -- generated documentation -------------------------------------------------------------

_INPUT_ERRORS = (
    "@error instantiation_error for an unbound input (or part of one); type_error(Type, Culprit) for an "
    "input of the wrong type; domain_error(Domain, Culprit) for one outside its domain."
)
_ERRORS = {
    "map": "@error existence_error(node, N) for an unknown node, existence_error(arc, A-B) for two nodes "
           "no arc joins; tacnav_error(no_map, _) when no map is loaded.",
    "planner": "@error existence_error(node, N) for an unknown node; tacnav_error(no_map, _) when no map "
               "is loaded.",
    "transform": "@error existence_error(node, N) for an unknown node, existence_error(arc, A-B) for a "
                 "list that is not a path; tacnav_error(move, _) for an impossible move; "
                 "tacnav_error(no_map, _) when no map is loaded.",
    "command": "@error tacnav_error(no_navigation, _) without a navigation level; "
               "tacnav_error(navigation, _) when the command makes no sense in the current state.",
    "query": "@error tacnav_error(no_navigation, _) without a navigation level.",
}


def pldoc(prim: Primitive) -> str:
    """The PlDoc header of a primitive, as reasoner/primitives.pl holds it."""
    inputs = f"%   {_INPUT_ERRORS}\n" if prim.inputs else ""
    return (
        f"%!  {prim.head} is {prim.det}.\n%\n%   {prim.doc}\n%   Category: {prim.category}.\n"
        f"{inputs}%   {_ERRORS[prim.category]}\n"
    )


def pldoc_section() -> str:
    """Every primitive's header, then the sandbox declarations, between the generated markers."""
    out = ["% -- generated by `python -m reasoner.foreign --pldoc`: do not edit by hand --\n"]
    for prim in PRIMITIVES:
        out.append(pldoc(prim))
        out.append("\n")
    for prim in PRIMITIVES:
        args = ",".join("_" * prim.arity)
        head = f"{prim.name}({args})" if prim.arity else prim.name
        out.append(f"sandbox:safe_primitive(user:{head}).\n")
    out.append("% -- end of generated section --\n")
    return "".join(out)


def listing(prims=None) -> str:
    """The table ``tacnav primitives`` prints: by category, each head, determinism and one-line doc."""
    prims_all = PRIMITIVES if prims is None else list(prims)
    lines = []
    for cat in CATEGORIES:
        prims = [p for p in prims_all if p.category == cat]
        if not prims:
            continue
        lines.append(f"{cat}:")
        width = max(len(p.head) for p in prims)
        for p in prims:
            lines.append(f"  {p.head:<{width}}  {p.det:<7}  {p.doc}")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover - maintenance entry point
    import sys
    from pathlib import Path

    if sys.argv[1:] == ["--pldoc"]:
        pl = Path(__file__).with_name("primitives.pl")
        text = pl.read_text()
        start = text.index("% -- generated by")
        end = text.index("% -- end of generated section --\n") + len("% -- end of generated section --\n")
        pl.write_text(text[:start] + pldoc_section() + text[end:])
        print(f"rewrote the generated section of {pl}")
    else:
        print(listing())

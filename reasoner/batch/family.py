"""Scenario families: one YAML file, one concrete scenario per seed, drawn reproducibly.

A family names a map and says how to draw the start, the goal and the
disturbances; :meth:`Family.draw` turns a seed into a scenario mapping (the
format of a scenario file) using ``numpy.random.default_rng(seed)``, always in
the same order, so one family file and one seed always give the same scenario,
on any machine. :meth:`Family.scenario` validates it with
:func:`reasoner.run.scenario.scenario_from_dict`. The drawn scenario is named
``<family>_<seed>`` and carries the seed, which the run uses too.

Format (paths relative to the family file)::

    name: irst_disturbed
    map: ../maps/irst.yaml
    strategy: reactive.pl          # the default; tacnav batch --strategies overrides it
    entry: navigate_to
    time_limit: 400                # simulated seconds
    navlevel: smart                # every value below may be a constant or a distribution
    start: {choice: [reception, lab]}
    goal: {choice: [printer_ux, coffee_machine]}
    # or a list of stops: a constant list, or drawn:
    # goal: {stops: {from: [bed_101, bed_102, desk, medicine_cabinet], count: {integers: [2, 3]}}}
    args: [lobby]                  # passed on to the scenario (the entry's further arguments)
    reachable: true                # default: redraw obstacles that would cut start from goal
    disturbances:
      fixed_obstacle:
        count: {integers: [0, 2]}            # how many (inclusive bounds)
        arcs: {between: [corridor, cross]}   # where: a list of [a, b], or arcs joining these node types
        where: {uniform: [0.3, 0.7]}
        at: {uniform: [0, 20]}
      crowd:
        count: {integers: [0, 1]}
        nodes: [central, north]              # a list of nodes, or {types: [corridor, ...]}
        people: {integers: [3, 7]}
        at: {uniform: [0, 60]}
        duration: {uniform: [20, 90]}
      emergency_stop:
        count: {integers: [0, 1]}
        at: {uniform: [5, 60]}
        duration: {uniform: [2, 8]}
      landmark_miss:
        count: {integers: [0, 1]}
        nodes: {types: [cross]}
        probability: {uniform: [0.5, 1.0]}
        times: 1
    faults: {landmark_miss: 0.2, wrong_turn: 0.1}   # optional: given as it is to every drawn scenario

Places: an explicit list; ``{types: [...]}`` (every node of these types) or
``{between: [...]}`` (every arc whose two ends have these types); or
``{on_route: [...]}``: the nodes, or arcs, of these types on the geometrically
shortest path from the drawn start to the drawn goal, where a disturbance is
sure to matter.

A goal list (``goal: [a, b, c]``, or ``goal: {stops: {from: [...], count: N}}``:
``count`` distinct stops of ``from``, drawn without replacement, in the order
drawn; ``count`` may be a distribution, and is cut to the stops whose node is
not the start) makes the entry point be called with the list; the route of
``on_route`` is then the shortest paths from the start through every stop in
order, fixed obstacles never touch the start or a stop's node, and
``reachable`` asks for every stop to be reachable.

Distributions: a constant, ``{choice: [a, b, ...]}`` (uniform over the list),
``{uniform: [low, high]}`` (real numbers) or ``{integers: [low, high]}``
(inclusive). The places of one kind (arcs, nodes) are drawn without
replacement; a count larger than the pool is cut to the pool's size. Fixed
obstacles never stand on an arc that touches the start or the goal node (the
robot would start inside one, or the goal could not be entered), and with
``reachable: true`` a draw whose blocking obstacles (those without a ``size``)
cut every path from start to goal is drawn again, up to 100 times. The goal
node always differs from the start.

Limits: the file is read by :func:`planning.yamlio.load_yaml` (size, nesting,
aliases, duplicate keys, as for maps); every number a family gives (a constant, a
bound) is at most :data:`MAX_VALUE` (1e9) in magnitude and a ``count`` at most
:data:`MAX_COUNT` (1000); each drawn scenario then meets the scenario's ranges.

Drawing order (the reproducibility contract): navlevel, start, goal (drawn
again while its node is the start), then for fixed_obstacle, crowd,
emergency_stop, landmark_miss in that order: the count, the places (one
permutation of the pool), then for each event its values in this order:
fixed_obstacle ``where, at, size``; crowd ``people, at, duration``;
emergency_stop ``at, duration``; landmark_miss ``probability, times``. A
fixed_obstacle draw refused by ``reachable`` is made again from the count on.

Examples
--------
>>> fam = load_family("scenarios/families/irst_disturbed.yaml")
>>> fam.draw(3) == fam.draw(3)
True
>>> sc = fam.scenario(3)
>>> sc.name, sc.seed, sc.start != sc.goal_node
('irst_disturbed_3', 3, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np

from planning.errors import BatchError, MapError, suggestion, unknown_text
from planning.interface import NAVLEVELS
from planning.map import MAX_SECONDS, NODE_TYPES, TopoMap, load_map
from planning import validate
from planning.yamlio import load_yaml, shown

from reasoner.run.scenario import ScenarioError, scenario_from_dict

__all__ = ["FamilyError", "Family", "load_family", "DISTRIBUTIONS", "DISTURBANCES"]

#: The distribution forms a value may take besides a constant.
DISTRIBUTIONS = ("choice", "uniform", "integers")
#: disturbance kind -> (place key or None, value keys in drawing order)
DISTURBANCES = {
    "fixed_obstacle": ("arcs", ("where", "at", "size")),
    "crowd": ("nodes", ("people", "at", "duration")),
    "emergency_stop": (None, ("at", "duration")),
    "landmark_miss": ("nodes", ("probability", "times")),
}
_TOP = {"name", "description", "map", "strategy", "entry", "args", "time_limit", "navlevel", "start", "goal",
        "reachable", "disturbances", "faults"}
#: passed on to each drawn scenario as they are (faults: the scenario's mapping, validated with the scenario)
_PASS = ("strategy", "entry", "args", "faults")
_MAX_TRIES = 100
#: The largest number a family may give (a bound of a distribution, a constant).
MAX_VALUE = 1e9
#: The most events of one kind a draw may make (``count``).
MAX_COUNT = 1000


class FamilyError(BatchError):
    """A family file is malformed, or a seed cannot be drawn; the message names the file and key."""

    kind = "family"


def _is_dist(v) -> bool:
    return isinstance(v, dict) and len(v) == 1 and next(iter(v)) in DISTRIBUTIONS


@dataclass
class Family:
    """A validated scenario family (see the module docstring). Build it with :func:`load_family`."""

    name: str
    path: Path
    data: dict
    map: TopoMap

    @property
    def base_dir(self) -> Path:
        return self.path.parent

    # -- drawing ----------------------------------------------------------------
    def _value(self, rng, key: str, spec):
        if not _is_dist(spec):
            return spec
        form, args = next(iter(spec.items()))
        if form == "choice":
            return args[int(rng.integers(len(args)))]
        lo, hi = args
        if form == "uniform":
            return round(float(rng.uniform(lo, hi)), 3)
        return int(rng.integers(lo, hi + 1))

    def _route(self, start, goal_node) -> list[str]:
        """The shortest route from start to the goal's node, or through every stop's node in order."""
        route = [start]
        for node in goal_node if isinstance(goal_node, list) else [goal_node]:
            if node != route[-1]:
                route += nx.dijkstra_path(self.map.graph, route[-1], node, weight="geometric")[1:]
        return route

    def _draw_goal(self, rng, spec, start):
        """The goal: one drawn as a value, a constant list of stops, or ``{stops: {from, count}}``."""
        if isinstance(spec, dict) and "stops" in spec:
            st = spec["stops"]
            pool = [g for g in st["from"] if self._goal_node(g) != start]
            count = min(int(self._value(rng, "goal.stops.count", st.get("count", len(st["from"])))), len(pool))
            return [pool[int(i)] for i in rng.permutation(len(pool))[:count]]
        return self._value(rng, "goal", spec)

    def _nodes(self, spec, route) -> list[str]:
        if isinstance(spec, list):
            return list(spec)
        g = self.map.graph
        if "on_route" in spec:
            return [n for n in route if g.nodes[n]["type"] in spec["on_route"]]
        return sorted(n for n, t in g.nodes(data="type") if t in spec["types"])

    def _arcs(self, spec, exclude: set, route) -> list[tuple[str, str]]:
        g = self.map.graph
        if isinstance(spec, list):
            arcs = [tuple(a) for a in spec]
        else:
            types = spec.get("between") or spec.get("on_route")
            pairs = zip(route, route[1:]) if "on_route" in spec else sorted(tuple(sorted(e)) for e in g.edges)
            arcs = [(a, b) for a, b in pairs if g.nodes[a]["type"] in types and g.nodes[b]["type"] in types]
        return [a for a in arcs if not (set(a) & exclude)]

    def _draw_kind(self, rng, kind: str, spec: dict, pool: list) -> list[dict]:
        _, keys = DISTURBANCES[kind]
        count = int(self._value(rng, f"{kind}.count", spec.get("count", 1)))
        if pool is not None:
            count = min(count, len(pool))
            picks = [pool[int(i)] for i in rng.permutation(len(pool))[:count]] if count else []
        else:
            picks = [None] * count
        events = []
        for place in picks:
            body: dict[str, Any] = {}
            at = None
            if kind == "fixed_obstacle":
                body["arc"] = list(place)
            elif place is not None:
                body["node"] = place
            for k in keys:
                if k not in spec:
                    continue
                v = self._value(rng, f"{kind}.{k}", spec[k])
                if k == "at":
                    at = v
                else:
                    body[k] = v
            ev = {kind: body}
            if kind != "landmark_miss":
                ev = {"at": at if at is not None else 0, **ev}
            events.append(ev)
        return events

    def draw(self, seed: int) -> dict:
        """The concrete scenario mapping for ``seed`` (not yet validated; see :meth:`scenario`)."""
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise FamilyError(f"{self.path}: a seed is a non-negative integer, not {seed!r}")
        seed = int(seed)
        d = self.data
        rng = np.random.default_rng(seed)
        navlevel = self._value(rng, "navlevel", d.get("navlevel", "smart"))
        start = self._value(rng, "start", d["start"])
        for _ in range(_MAX_TRIES):
            goal = self._draw_goal(rng, d["goal"], start)
            if isinstance(goal, list) and goal or not isinstance(goal, list) and self._goal_node(goal) != start:
                break
        else:
            raise FamilyError(f"{self.path}: seed {seed}: cannot draw a goal away from the start {start!r}")
        goal_node = [self._goal_node(g) for g in goal] if isinstance(goal, list) else self._goal_node(goal)
        dist = d.get("disturbances") or {}
        ends = {start, *(goal_node if isinstance(goal_node, list) else [goal_node])}
        events: list[dict] = []
        route = self._route(start, goal_node)
        for kind in DISTURBANCES:
            if kind not in dist:
                continue
            spec = dist[kind]
            place_key = DISTURBANCES[kind][0]
            if place_key == "arcs":
                pool = self._arcs(spec["arcs"], ends, route)
            elif place_key == "nodes":
                pool = self._nodes(spec["nodes"], route)
            else:
                pool = None
            if kind == "fixed_obstacle" and d.get("reachable", True):
                for _ in range(_MAX_TRIES):
                    drawn = self._draw_kind(rng, kind, spec, pool)
                    if self._reachable(start, goal_node, drawn):
                        break
                else:
                    raise FamilyError(
                        f"{self.path}: seed {seed}: no draw of disturbances.fixed_obstacle in {_MAX_TRIES} "
                        f"tries leaves {goal_node} reachable from {start}"
                    )
            else:
                drawn = self._draw_kind(rng, kind, spec, pool)
            events += drawn
        out = {
            "name": f"{self.name}_{seed}",
            "description": f"family {self.name}, seed {seed}",
            "map": d["map"],
            "start": start,
            "goal": goal,
            "seed": seed,
            "time_limit": d.get("time_limit", 600),
            "navlevel": navlevel,
            "events": events,
        }
        for k in _PASS:
            if k in d:
                out[k] = dict(d[k]) if isinstance(d[k], dict) else d[k]  # faults: a plain mapping (YAML-dumpable)
        return out

    def _goal_node(self, goal) -> str:
        return goal if goal in self.map.graph else self.map.objects.get(goal, goal)

    def _reachable(self, start, goal_node, events) -> bool:
        blocked = {
            tuple(e["fixed_obstacle"]["arc"]) for e in events
            if "fixed_obstacle" in e and "size" not in e["fixed_obstacle"]
        }
        if not blocked:
            return True
        g = nx.restricted_view(self.map.graph, [], [tuple(a) for a in blocked])
        return all(nx.has_path(g, start, n) for n in (goal_node if isinstance(goal_node, list) else [goal_node]))

    def scenario(self, seed: int):
        """The validated :class:`~reasoner.run.scenario.Scenario` drawn for ``seed``."""
        return self.validate(self.draw(seed), seed)

    def validate(self, data: dict, seed: int):
        """Build the :class:`~reasoner.run.scenario.Scenario` of a drawn mapping (ScenarioError if invalid)."""
        return scenario_from_dict(data, source=f"{self.path} (seed {seed})", base_dir=self.base_dir)

    def __repr__(self):
        return f"Family({self.name!r}, {str(self.path)!r})"


# -- loading and validation ------------------------------------------------------


def _fail(path, msg):
    raise FamilyError(f"{path}: {msg}")


def _check_value(path, key, v, *, numeric=False, integer=False, choices=None, nonneg=False, high=MAX_VALUE):
    if _is_dist(v):
        form, args = next(iter(v.items()))
        if form == "choice":
            if not isinstance(args, list) or not args:
                _fail(path, f"{key}.choice: must be a non-empty list, not {shown(args)}")
            for a in args:
                _check_value(path, f"{key}.choice", a, numeric=numeric, integer=integer, choices=choices,
                             nonneg=nonneg, high=high)
            return
        if not (isinstance(args, list) and len(args) == 2 and all(_isnum(a) for a in args)):
            _fail(path, f"{key}.{form}: must be [low, high] (two numbers), not {shown(args)}")
        for a in args:
            _in_range(path, f"{key}.{form}", a, high)
        if args[0] > args[1]:
            _fail(path, f"{key}.{form}: low {args[0]} is above high {args[1]}")
        if form == "integers" and not all(float(a).is_integer() for a in args):
            _fail(path, f"{key}.integers: bounds must be integers, not {shown(args)}")
        if integer and form == "uniform":
            _fail(path, f"{key}: must be an integer: use integers, not uniform")
        if not numeric:
            _fail(path, f"{key}: {form} gives a number, but {key} is not a number")
        if nonneg and args[0] < 0:
            _fail(path, f"{key}.{form}: must not go below 0, not {args[0]}")
        return
    if isinstance(v, dict):
        _fail(path, f"{key}: a distribution has exactly one key among {', '.join(DISTRIBUTIONS)}, "
              f"not {shown(sorted(map(str, v)))}")
    if numeric and not _isnum(v) and not (key.endswith(".size") and isinstance(v, list)):
        _fail(path, f"{key}: must be a number or a distribution, not {shown(v)}")
    if _isnum(v):
        _in_range(path, key, v, high)
    if integer and _isnum(v) and not float(v).is_integer():
        _fail(path, f"{key}: must be an integer, not {shown(v)}")
    if nonneg and _isnum(v) and v < 0:
        _fail(path, f"{key}: must not be negative, not {shown(v)}")
    if choices is not None:
        validate.one_of(v, choices, key, error=lambda msg: _fail(path, msg))


_isnum = validate.is_number


def _in_range(path, key, v, high):
    validate.number(v, key, high=high, bound=f"at most {high:g} in magnitude", error=lambda msg: _fail(path, msg))


def _check_types(path, key, spec):
    """A one-entry mapping {form: [node types]}: every type known."""
    (form, types), = spec.items()
    for t in types:
        if t not in NODE_TYPES:
            _fail(path, f"{key}.{form}: unknown node type {shown(t)} (known: {', '.join(NODE_TYPES)})")


def _check_nodes(path, key, m: TopoMap, spec):
    if isinstance(spec, list):
        for n in spec:
            if n not in m.graph:
                _fail(path, f"{key}: " + (unknown_text("node", n, m.graph.nodes, objects=m.objects)
                                          if isinstance(n, str) else f"unknown node {shown(n)}"))
        if not spec:
            _fail(path, f"{key}: an empty list")
    elif isinstance(spec, dict) and len(spec) == 1 and set(spec) <= {"types", "on_route"} \
            and isinstance(next(iter(spec.values())), list):
        _check_types(path, key, spec)
    else:
        _fail(path, f"{key}: must be a list of nodes, {{types: [...]}} or {{on_route: [...]}}, not {shown(spec)}")


def _check_arcs(path, key, m: TopoMap, spec):
    if isinstance(spec, list):
        for a in spec:
            if not (isinstance(a, list) and len(a) == 2 and all(isinstance(n, str) for n in a)
                    and m.graph.has_edge(*a)):
                _fail(path, f"{key}: {shown(a)} is not an arc [a, b] of map {m.name}")
        if not spec:
            _fail(path, f"{key}: an empty list")
    elif isinstance(spec, dict) and len(spec) == 1 and set(spec) <= {"between", "on_route"} \
            and isinstance(next(iter(spec.values())), list):
        _check_types(path, key, spec)
    else:
        _fail(path, f"{key}: must be a list of arcs [a, b], {{between: [types]}} or {{on_route: [types]}}, "
              f"not {shown(spec)}")


def _check_place(path, key, m: TopoMap, v, *, goal=False):
    values = next(iter(v.values())) if _is_dist(v) else [v]
    if _is_dist(v) and next(iter(v)) != "choice":
        _fail(path, f"{key}: a node is drawn with choice, not {next(iter(v))}")
    for n in values:
        if isinstance(n, str) and (n in m.graph or (goal and n in m.objects)):
            continue
        what = "neither a node nor an object" if goal else "not a node"
        hint = suggestion(n, [*m.graph.nodes, *m.objects] if goal else m.graph.nodes,
                          objects=None if goal else m.objects)
        _fail(path, f"{key}: {shown(n)} is {what} of map {m.name}" + (f" ({hint})" if hint else ""))


def _check_goal(path, m: TopoMap, v):
    """``goal``: a place drawn as a value, a constant list of stops, or ``{stops: {from: [...], count}}``."""
    if isinstance(v, list):
        if not v:
            _fail(path, "goal: a goal list needs at least one stop")
        for i, g in enumerate(v):
            _check_place(path, f"goal[{i}]", m, g, goal=True)
        return
    if isinstance(v, dict) and "stops" in v:
        st = v["stops"]
        if len(v) != 1 or not isinstance(st, dict) or set(st) - {"from", "count"} or "from" not in st:
            _fail(path, f"goal.stops: must be {{from: [stops], count: N}}, not {shown(st if len(v) == 1 else v)}")
        if not isinstance(st["from"], list) or not st["from"]:
            _fail(path, f"goal.stops.from: must be a non-empty list of nodes or objects, not {shown(st['from'])}")
        if len(set(map(str, st["from"]))) != len(st["from"]):
            _fail(path, "goal.stops.from: a stop is listed twice")
        for i, g in enumerate(st["from"]):
            _check_place(path, f"goal.stops.from[{i}]", m, g, goal=True)
        _check_value(path, "goal.stops.count", st.get("count", len(st["from"])), numeric=True, integer=True,
                     nonneg=True, high=MAX_COUNT)
        return
    _check_place(path, "goal", m, v, goal=True)


def load_family(path) -> Family:
    """Load and validate a family file; raise :class:`FamilyError` naming the file and key."""
    path = Path(path)
    data = load_yaml(path, error=FamilyError, what="family")  # size, nesting, aliases, duplicate keys
    if not isinstance(data, dict):
        _fail(path, "a family is a mapping (name, map, start, goal, disturbances, ...)")
    for k in data:
        if k not in _TOP:
            _fail(path, f"unknown key {shown(k)} (known: {', '.join(sorted(_TOP))})")
    for k in ("map", "start", "goal"):
        if k not in data:
            _fail(path, f"missing key {shown(k)}")
    name = data.get("name", path.stem)
    if not isinstance(name, str) or not name.replace("_", "a").isalnum() or not name[:1].islower():
        _fail(path, f"name: {shown(name)} is not an identifier")
    if not isinstance(data["map"], str):
        _fail(path, f"map: must be a file path, not {shown(data['map'])}")
    try:
        m = load_map(path.parent / data["map"])
    except MapError as exc:
        _fail(path, f"map: {exc}")
    _check_place(path, "start", m, data["start"])
    _check_goal(path, m, data["goal"])
    if "args" in data and not isinstance(data["args"], list):
        _fail(path, f"args: must be a list of arguments, not {shown(data['args'])}")
    _check_value(path, "navlevel", data.get("navlevel", "smart"), choices=NAVLEVELS)
    if not isinstance(data.get("reachable", True), bool):
        _fail(path, f"reachable: must be true or false, not {shown(data['reachable'])}")
    tl = data.get("time_limit", 600)
    if not _isnum(tl) or not 0 < tl <= MAX_SECONDS:
        _fail(path, f"time_limit: must be a positive number of seconds up to {MAX_SECONDS:g}, not {shown(tl)}")
    dist = data.get("disturbances") or {}
    if not isinstance(dist, dict):
        _fail(path, "disturbances: must be a mapping of disturbance kind to its distributions")
    for kind, spec in dist.items():
        key = f"disturbances.{kind}"
        if kind not in DISTURBANCES:
            _fail(path, f"{key}: unknown disturbance (known: {', '.join(DISTURBANCES)})")
        if not isinstance(spec, dict):
            _fail(path, f"{key}: must be a mapping")
        place, keys = DISTURBANCES[kind]
        allowed = {"count", *keys} | ({place} if place else set())
        for k in spec:
            if k not in allowed:
                _fail(path, f"{key}: unknown key {shown(k)} (known: {', '.join(sorted(allowed))})")
        if place and place not in spec:
            _fail(path, f"{key}: missing key {shown(place)}")
        _check_value(path, f"{key}.count", spec.get("count", 1), numeric=True, integer=True, nonneg=True,
                     high=MAX_COUNT)
        if place == "arcs":
            _check_arcs(path, f"{key}.arcs", m, spec["arcs"])
        elif place == "nodes":
            _check_nodes(path, f"{key}.nodes", m, spec["nodes"])
        for k in keys:
            if k in spec:
                _check_value(path, f"{key}.{k}", spec[k], numeric=True,
                             integer=k in ("people", "times"), nonneg=True)
        if "at" in spec:
            at = spec["at"]
            hi = next(iter(at.values()))[1] if _is_dist(at) and "choice" not in at else (
                max(at["choice"]) if _is_dist(at) else at)
            if hi >= tl:
                _fail(path, f"{key}.at: can reach {hi} s, outside the time limit ({tl} s)")
    fam = Family(name=name, path=path, data=data, map=m)
    try:
        fam.scenario(0)  # one draw through the scenario validator catches what the checks above do not
    except FamilyError:
        raise
    except ScenarioError as exc:
        raise FamilyError(f"{exc} (in the scenario drawn for seed 0)") from None
    return fam

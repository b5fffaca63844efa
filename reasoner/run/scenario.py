"""Scenario files: a map, a start, a goal, a strategy, a seed and the disturbances.

A scenario is a YAML mapping (format in the README, section "Scenario files")::

    name: irst_printer
    map: maps/irst.yaml            # relative to the scenario file
    start: reception
    goal: printer_ux               # a node, or an object located in a node; or a list of them
    strategy: reactive.pl          # no directory (or strategies/...): a shipped strategy
    entry: navigate_to             # called as navigate_to(Goal)
    args: []                       # further arguments: navigate_to(Goal, Arg1, ...)
    seed: 7
    time_limit: 600                # simulated seconds
    start_time: "09:30"            # optional: the time of day the run starts (quoted HH:MM or HH:MM:SS)
    navlevel: smart                # or dumb
    events:
      - {at: 0, fixed_obstacle: {arc: [x_wc, west_n1], where: 0.3}}
      - {at: 40, crowd: {node: central, people: 6, duration: 90}}
      - {at: 25, emergency_stop: {duration: 5}}
      - {landmark_miss: {node: x_ec, probability: 1.0, times: 1}}
    faults:                        # the robot's own faults, each a probability (navlevel.faults)
      landmark_miss: 0.2           # at any cross it passes
      wrong_turn: 0.1              # at a cross where its path turns
      drift: 0.3                   # per leg between landmarks: the dead reckoning drifts ...
      drift_rate: 0.05             # ... by this many metres per metre driven (default 0.05)

Every mistake is a :class:`ScenarioError` whose one-line message names the file,
the line when the scenario came from a file, and the key
(``scenarios/x.yaml:12: events[2].crowd.node: unknown node 'centrl'``). The file is
read by :func:`planning.yamlio.load_yaml` (size, nesting and alias limits, UTF-8,
no key written twice); every number has a finite range (:data:`MAX_SEED`, the map's ``MAX_SECONDS``
for times; the events' ranges are the navigation level's, which checks each
event's mapping: :func:`navlevel.events.event_from_spec`).

Strategy paths: a bare file name, or one under ``strategies/``, names a strategy
shipped with tacnav (``strategies/reactive.pl``); any other path is relative to
the scenario file (absolute paths are taken as they are).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from planning.errors import EventError, MapError, ScenarioError, suggestion, unknown_text
from planning.interface import NAVLEVELS
from planning.map import MAX_SECONDS, TopoMap, copy_map, load_map
from planning import validate
from planning.yamlio import load_yaml, shown

__all__ = [
    "ScenarioError",
    "Scenario",
    "load_scenario",
    "scenario_from_dict",
    "resolve_strategy",
    "prolog_text",
    "SHIPPED_STRATEGIES",
]

SHIPPED_STRATEGIES = Path(__file__).resolve().parents[2] / "strategies"
_IDENT = re.compile(r"^[a-z][a-zA-Z0-9_]*$")
_KEYS = {
    "name", "description", "map", "start", "goal", "strategy", "entry", "args",
    "seed", "time_limit", "navlevel", "events", "faults", "start_time",
}
#: The most stops a goal list may have, and the most further arguments (``args``).
MAX_STOPS = 1000
MAX_ARGS = 16
_CLOCK = re.compile(r"^([01]?\d|2[0-3]):([0-5]\d)(?::([0-5]\d))?$")
#: The largest seed: an unsigned 32-bit integer.
MAX_SEED = 2**32 - 1


@dataclass
class Scenario:
    """A validated scenario. ``map`` is the map as loaded (never changed); every run gets its own
    copy from :meth:`fresh_map`."""

    name: str
    path: Path | None
    map_path: Path
    map: TopoMap
    start: str
    goal: str | list
    goal_node: str | list
    strategy: Path
    entry: str
    seed: int
    time_limit: float
    navlevel: str
    events: list = field(default_factory=list)
    description: str = ""
    faults: Any = None  # a navlevel.faults.Faults, or None
    raw: dict = field(default_factory=dict)
    #: seconds after midnight at which the run starts (``start_time: "09:30"``), or None
    start_time: float | None = None
    args: list = field(default_factory=list)

    @property
    def stops(self) -> list[str]:
        """The goal as a list: its stops in order (one for a single goal)."""
        return list(self.goal) if isinstance(self.goal, list) else [self.goal]

    def entry_goal(self) -> str:
        """The entry goal as Prolog text: ``Entry(Goal, Arg1, ...)``, a goal list as a list."""
        return f"{self.entry}({', '.join(prolog_text(v) for v in [self.goal, *self.args])})"

    @property
    def entry_key(self) -> str:
        """The entry point called, ``name/arity`` (the goal and the further arguments)."""
        return f"{self.entry}/{1 + len(self.args)}"

    def fresh_map(self) -> TopoMap:
        """A new copy of the map as loaded from its file (runs change their map), made from the
        one validated with the scenario: the file is parsed once."""
        return copy_map(self.map)

    def simulation(self, m: TopoMap, *, gui: bool = False):
        """The pybullet simulation of this scenario on the map ``m`` (one of :meth:`fresh_map`'s):
        the robot in ``start``, the scenario's seed, navigation level and events."""
        from navlevel import Simulation

        return Simulation(m, self.start, seed=self.seed, navlevel=self.navlevel, gui=gui, events=self.events,
                          faults=self.faults)

    def with_overrides(self, *, strategy=None, seed=None, entry=None, goal=None, start=None) -> "Scenario":
        """The same scenario with another strategy file, seed, entry point, goal (a node or object, or
        a list of them) or start node; ``raw`` (what a run's own process rebuilds it from) follows."""
        sc = self
        raw = dict(self.raw)
        if strategy is not None:
            sc = replace(sc, strategy=resolve_strategy(strategy, Path.cwd(), source="--strategy"))
        if seed is not None:
            sc = replace(sc, seed=_num("--seed", None, seed, nonneg=True, integer=True, high=MAX_SEED))
            raw["seed"] = sc.seed
        if entry is not None:
            sc = replace(sc, entry=_entry("--entry", entry))
            raw["entry"] = sc.entry
        if goal is not None:
            g, node = _goal("--goal", sc.map, goal)
            sc = replace(sc, goal=g, goal_node=node)
            raw["goal"] = g
        if start is not None:
            sc = replace(sc, start=_node("--start", "start", sc.map, start))
            raw["start"] = sc.start
        return replace(sc, raw=raw)


def resolve_strategy(value: str, base_dir: Path, *, source: str) -> Path:
    """The strategy file ``value`` names (resolved); the one rule for every strategy path tacnav is given.

    An absolute path is taken as it is. A bare file name (``reactive.pl``) or
    ``strategies/NAME`` names the strategy shipped with tacnav when there is
    one (``strategies/reactive.pl`` of the installation), else a file relative
    to ``base_dir``; any other relative path is relative to ``base_dir``: the
    scenario file's folder for a scenario's ``strategy:``, the current folder
    for the command line (``tacnav run --strategy``, ``tacnav check``,
    ``tacnav batch --strategies``, ``tacnav shell --strategy``). A file that
    is not there is a :class:`ScenarioError` naming ``source`` and ``value``
    and listing the shipped strategies.

    Examples
    --------
    >>> resolve_strategy("reactive.pl", Path("/nowhere"), source="--strategy") == SHIPPED_STRATEGIES / "reactive.pl"
    True
    """
    p = Path(value)
    candidates = []
    if p.is_absolute():
        candidates.append(p)
    else:
        if len(p.parts) == 1 or (len(p.parts) == 2 and p.parts[0] == "strategies"):
            candidates.append(SHIPPED_STRATEGIES / p.name)
        candidates.append(base_dir / p)
    for c in candidates:
        if c.is_file():
            return c.resolve()
    shipped = ", ".join(sorted(f.name for f in SHIPPED_STRATEGIES.glob("*.pl")))
    raise ScenarioError(f"{source}: strategy file {shown(value)} not found (shipped strategies: {shipped})")


def load_scenario(path) -> Scenario:
    """Load and validate a scenario file (see the module docstring)."""
    path = Path(path)
    data = load_yaml(path, error=ScenarioError, what="scenario")  # size, nesting, aliases, duplicate keys
    return scenario_from_dict(data, source=str(path), base_dir=path.parent, path=path)


def _num(src, key, value, *, positive=False, nonneg=False, integer=False, high, bound=None):
    """A finite number with ``abs(value) <= high`` (> 0 or >= 0 if asked), as an int or a float."""
    return validate.number(value, f"{src}: {key}" if key else src, positive=positive, nonneg=nonneg,
                           integer=integer, high=high, bound=bound, error=ScenarioError)


def _at(src, mapping, key=None):
    """``src:LINE`` for ``mapping[key]`` (or the mapping) when it came from a file, else ``src``."""
    line = getattr(mapping, "key_lines", {}).get(key) if key is not None else None
    line = line or getattr(mapping, "line", None)
    return f"{src}:{line}" if line else src


def prolog_text(value) -> str:
    """A scenario value (a goal, an argument of ``args``) as Prolog text: an identifier is an atom,
    any other text a quoted atom (:func:`reasoner.bridge.terms.quote_atom`), numbers and booleans as
    they are, lists as lists.

    >>> prolog_text(["bed_101", "Ward B", 2, 0.5, True])
    "[bed_101, 'Ward B', 2, 0.5, true]"
    """
    from reasoner.bridge.terms import quote_atom  # pyswip: not in the batch's fork server (reasoner.batch.preload)

    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(prolog_text(v) for v in value) + "]"
    return quote_atom(str(value))


def _entry(src, value) -> str:
    if not isinstance(value, str) or not _IDENT.match(value):
        raise ScenarioError(f"{src}: entry: {shown(value)} is not a predicate name")
    return value


def _goal(src, m: TopoMap, value):
    """The goal (a node or an object, or a non-empty list of them) and its node (or list of nodes)."""
    def one(where, g):
        if isinstance(g, str) and g in m.graph:
            return g
        if isinstance(g, str) and g in m.objects:
            return m.objects[g]
        hint = suggestion(g, [*m.graph.nodes, *m.objects])
        raise ScenarioError(f"{where}: {shown(g)} is neither a node nor an object of map {m.name}"
                            + (f" ({hint})" if hint else ""))

    if isinstance(value, list):
        if not value:
            raise ScenarioError(f"{src}: goal: a goal list needs at least one stop")
        if len(value) > MAX_STOPS:
            raise ScenarioError(f"{src}: goal: at most {MAX_STOPS} stops, not {len(value)}")
        return list(value), [one(f"{src}: goal[{i}]", g) for i, g in enumerate(value)]
    return value, one(f"{src}: goal", value)


def _args(src, value) -> list:
    """``args``: a list of further arguments, each a number, a boolean, a text or a list of them."""
    if not isinstance(value, list):
        raise ScenarioError(f"{src}: args: must be a list of arguments, not {shown(value)}")
    if len(value) > MAX_ARGS:
        raise ScenarioError(f"{src}: args: at most {MAX_ARGS} arguments, not {len(value)}")

    def check(where, v):
        if isinstance(v, list):
            for j, x in enumerate(v):
                check(f"{where}[{j}]", x)
        elif isinstance(v, float) and not math.isfinite(v):
            raise ScenarioError(f"{where}: must be a finite number, not {shown(v)}")
        elif not isinstance(v, (str, int, float, bool)):
            raise ScenarioError(f"{where}: must be a number, a text or a list of them, not {shown(v)}")

    for i, v in enumerate(value):
        check(f"{src}: args[{i}]", v)
    return list(value)


def _node(src, key, m: TopoMap, value):
    if not isinstance(value, str) or value not in m.graph:
        text = unknown_text("node", value, m.graph.nodes, objects=m.objects) if isinstance(value, str) else \
            f"unknown node {shown(value)}"
        raise ScenarioError(f"{src}: {key}: {text}")
    return value


def scenario_from_dict(data: Any, *, source: str = "<scenario>", base_dir=".", path=None) -> Scenario:
    """Build and validate a scenario from its parsed YAML (families build variants with this).

    Messages name the source and the key, and the line when ``data`` came from
    :func:`planning.yamlio.load_yaml` (``bad.yaml:4: seed: must not be negative, not -1``).
    """
    src = source
    base_dir = Path(base_dir)
    if not isinstance(data, dict):
        raise ScenarioError(f"{src}: a scenario is a mapping (name, map, start, goal, strategy, ...)")

    def at(key):
        return _at(src, data, key)

    for key in data:
        if key not in _KEYS:
            raise ScenarioError(f"{at(key)}: unknown key {shown(key)} (known: {', '.join(sorted(_KEYS))})")
    for key in ("map", "start", "goal"):
        if key not in data:
            raise ScenarioError(f"{src}: missing key {key!r}")
    name = data.get("name", Path(src).stem)
    if not isinstance(name, str) or not _IDENT.match(name):
        raise ScenarioError(f"{at('name')}: name: {shown(name)} is not an identifier")
    if not isinstance(data["map"], str):
        raise ScenarioError(f"{at('map')}: map: must be a file path, not {shown(data['map'])}")
    map_path = (base_dir / data["map"]).resolve()
    if not map_path.is_file():
        raise ScenarioError(f"{at('map')}: map: file {shown(data['map'])} not found (relative to {base_dir})")
    try:
        m = load_map(map_path)
    except MapError as exc:
        raise ScenarioError(f"{at('map')}: map: {exc}") from None
    start = _node(at("start"), "start", m, data["start"])
    goal, goal_node = _goal(at("goal"), m, data["goal"])
    strategy = data.get("strategy", "reactive.pl")
    if not isinstance(strategy, str):
        raise ScenarioError(f"{at('strategy')}: strategy: must be a file path, not {shown(strategy)}")
    strategy = resolve_strategy(strategy, base_dir, source=f"{at('strategy')}: strategy")
    entry = _entry(at("entry"), data.get("entry", "navigate_to"))
    args = _args(at("args"), data.get("args") or [])
    seed = _num(at("seed"), "seed", data.get("seed", 0), nonneg=True, integer=True, high=MAX_SEED)
    time_limit = _num(at("time_limit"), "time_limit", data.get("time_limit", 600), positive=True, high=MAX_SECONDS)
    navlevel = data.get("navlevel", "smart")
    if not isinstance(navlevel, str) or navlevel not in NAVLEVELS:
        raise ScenarioError(f"{at('navlevel')}: navlevel: {shown(navlevel)} is not one of {', '.join(NAVLEVELS)}")
    events = _events(src, m, data.get("events") or [], time_limit, at("events"))
    faults = _faults(src, data["faults"], at("faults")) if "faults" in data else None
    start_time = _clock(at("start_time"), data["start_time"]) if data.get("start_time") is not None else None
    return Scenario(
        name=name,
        path=Path(path) if path else None,
        map_path=map_path,
        map=m,
        start=start,
        goal=goal,
        goal_node=goal_node,
        strategy=strategy,
        entry=entry,
        seed=seed,
        time_limit=time_limit,
        navlevel=navlevel,
        events=events,
        faults=faults,
        description=str(data.get("description", "")),
        raw=data,
        args=args,
        start_time=start_time,
    )


def _clock(where: str, value) -> float:
    """``"09:30"`` (or ``"09:30:15"``) as seconds after midnight; ScenarioError otherwise."""
    found = _CLOCK.match(value) if isinstance(value, str) else None
    if found is None:
        hint = " (write it quoted: YAML reads 09:30 unquoted as a number)" if isinstance(value, int) else ""
        raise ScenarioError(f"{where}: start_time: {shown(value)} is not a time of day HH:MM or HH:MM:SS{hint}")
    h, mi, se = (int(g or 0) for g in found.groups())
    return float(h * 3600 + mi * 60 + se)


def _faults(src, spec, where):
    """The ``faults:`` mapping, checked by the navigation level (:func:`navlevel.faults.faults_from_spec`);
    this adds the file and line."""
    from navlevel.faults import faults_from_spec  # the navigation level's fault kinds

    try:
        return faults_from_spec(spec, element="faults")
    except EventError as exc:
        raise ScenarioError(f"{_at(src, spec, exc.key) if isinstance(spec, dict) else where}: {exc}") from None


def _events(src, m: TopoMap, items, time_limit, where):
    from navlevel import events as ev  # the navigation level's event types

    if not isinstance(items, list):
        raise ScenarioError(f"{where}: events: must be a list")
    out = []
    for i, item in enumerate(items):
        key = f"events[{i}]"
        if not isinstance(item, dict):
            raise ScenarioError(f"{where}: {key}: must be a mapping like {{at: 0, crowd: {{...}}}}")
        here = _at(src, item)
        kinds = [k for k in item if k != "at"]
        if len(kinds) != 1 or kinds[0] not in ev.EVENT_KINDS:
            raise ScenarioError(
                f"{here}: {key}: needs exactly one event kind (known: {', '.join(ev.EVENT_KINDS)}), got {shown(kinds)}"
            )
        kind = kinds[0]
        spec = item[kind]
        key = f"{key}.{kind}"
        if not isinstance(spec, dict):
            raise ScenarioError(f"{_at(src, item, kind)}: {key}: must be a mapping")
        if kind == "landmark_miss":
            if "at" in item:
                raise ScenarioError(f"{_at(src, item, 'at')}: events[{i}].at: a landmark_miss holds for the whole "
                                    "run; it has no time")
            t = 0.0
        else:
            t = _num(_at(src, item, "at"), f"events[{i}].at", item.get("at", 0), nonneg=True, high=MAX_SECONDS)
            if t >= time_limit:
                raise ScenarioError(f"{_at(src, item, 'at')}: events[{i}].at: {t:g} s is outside the time limit "
                                    f"({time_limit:g} s)")
        try:
            out.append(ev.event_from_spec(kind, spec, m, at=t, element=key))  # the navigation level's checks
        except EventError as exc:
            raise ScenarioError(f"{_at(src, spec, exc.key)}: {exc}") from None
    return out

"""The disturbances a scenario inflicts on the navigation level.

Each event is a frozen dataclass. Construction checks what can be checked
without a map (ranges, types); :func:`validate_events` checks the rest against
the map when a :class:`~navlevel.sim.Simulation` is built. This module owns the
event kinds and their schema (:data:`EVENT_KINDS`): :func:`event_from_spec`
builds an event from a scenario file's mapping (``{node: central, people: 6,
duration: 90}``) with the same checks, once; the scenario loader only adds the
file and line. Every mistake is a :class:`~planning.errors.EventError` (a
``ValueError``) naming the element, with ``key`` the field at fault.

Event times are simulated seconds; the simulation handles them at its 10 Hz
control tick, so an event takes effect at the first tick at or after its time.

:class:`FixedObstacle`
    A static box appearing at time ``at``, either on an arc (at fraction
    ``where`` of the way from the first node's baricenter to the second's) or at
    a ``point`` (x, y). With ``size=None`` it is as wide as the area it stands
    in, across the arc's direction (its passage's normal), and 0.4 m deep: it
    blocks the way. A ``size`` (dx, dy) gives a smaller, axis-aligned box the
    controller can drive around. ``height`` below the sonar plane (0.3 m) makes
    it invisible to the ultrasound, so the robot bumps into it. If the robot or
    a person stands where the box appears, the box waits until the place is
    free (a simulation never puts a body inside another).
:class:`Crowd`
    ``people`` people (cylinders of radius 0.3 m) milling about in ``node``'s
    area from ``at`` for ``duration`` seconds; with ``ignores_beeper`` they do
    not step aside when the robot signals its presence.
:class:`EmergencyStop`
    The emergency button is pressed at ``at`` and stays pressed for
    ``duration`` seconds: a navigation under way fails with
    ``emergency_stop(From, To)``; starting or restarting one while the button
    is pressed fails again at once.
:class:`LandmarkMiss`
    At the cross ``node``, with probability ``probability`` (drawn from the
    simulation's seeded generator each time the robot enters the cross on a
    path that turns there), the robot does not recognise the landmark and goes
    straight on instead of turning; where there is no exit straight on, it takes
    the exit on the wrong side (opposite to the turn). A path going straight
    through the cross is not affected. ``times`` bounds how often it happens
    (None: no bound). It holds for the whole run (no ``at``).

Examples
--------
>>> FixedObstacle(arc=("x_wc", "west_n1"), where=0.3)
FixedObstacle(at=0.0, arc=('x_wc', 'west_n1'), where=0.3, size=None, point=None, height=1.0)
>>> Crowd(at=-1.0, node="central", people=6, duration=90.0)
Traceback (most recent call last):
...
planning.errors.EventError: Crowd.at: must not be negative, not -1.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

from planning import validate
from planning.errors import EventError, unknown_text
from planning.map import MAX_METRES, MAX_SECONDS, TopoMap, node_at
from planning.yamlio import shown

__all__ = [
    "SONAR_HEIGHT",
    "FixedObstacle",
    "Crowd",
    "EmergencyStop",
    "LandmarkMiss",
    "Event",
    "EVENT_KINDS",
    "MAX_PEOPLE",
    "MAX_TIMES",
    "event_from_spec",
    "validate_events",
]

#: Height of the ultrasound ring above the floor (metres); a lower obstacle is invisible to it.
SONAR_HEIGHT = 0.3
#: The most people in one crowd.
MAX_PEOPLE = 1000
#: The most landmark misses one ``landmark_miss`` event may cause.
MAX_TIMES = 1_000_000

Name = Callable[[str], str]  # a field's name -> the element it is in a message


def _error(key):
    return lambda msg: EventError(msg, key=key)


def _num(name: Name, key, value, **kw):
    return validate.number(value, name(key), error=_error(key), **kw)


def _pair(name: Name, key, value, what, **kw):
    items = validate.pair(value, name(key), what=what, error=_error(key))
    return tuple(_num(name, key, v, **kw) for v in items)


def _node_id(name: Name, key, value):
    return validate.non_empty_string(value, name(key), what="a node id", error=_error(key))


def _fixed_obstacle(v: dict, name: Name) -> dict:
    if (v.get("arc") is None) == (v.get("point") is None):
        raise EventError(f"{name('')[:-1]}: give either arc: [a, b] or point: [x, y]")
    if v.get("arc") is not None:
        v["arc"] = validate.pair(v["arc"], name("arc"), what="[a, b]", error=_error("arc"))
        for n in v["arc"]:
            _node_id(name, "arc", n)
        v["where"] = _num(name, "where", v.get("where", 0.5), low=0, high=1, bound="between 0 and 1")
    else:
        v["point"] = _pair(name, "point", v["point"], "[x, y]", high=MAX_METRES)
    if v.get("size") is not None:
        v["size"] = _pair(name, "size", v["size"], "[dx, dy]", positive=True, high=MAX_METRES)
    if "height" in v:
        v["height"] = _num(name, "height", v["height"], positive=True, high=MAX_METRES)
    return v


def _crowd(v: dict, name: Name) -> dict:
    v["node"] = _node_id(name, "node", v.get("node"))
    if "people" in v:
        v["people"] = _num(name, "people", v["people"], positive=True, integer=True, high=MAX_PEOPLE)
    if "duration" in v:
        v["duration"] = _num(name, "duration", v["duration"], positive=True, high=MAX_SECONDS)
    if "ignores_beeper" in v and not isinstance(v["ignores_beeper"], bool):
        raise EventError(f"{name('ignores_beeper')}: must be true or false, not {shown(v['ignores_beeper'])}",
                         key="ignores_beeper")
    return v


def _emergency_stop(v: dict, name: Name) -> dict:
    if "duration" in v:
        v["duration"] = _num(name, "duration", v["duration"], positive=True, high=MAX_SECONDS)
    return v


def _landmark_miss(v: dict, name: Name) -> dict:
    v["node"] = _node_id(name, "node", v.get("node"))
    if "probability" in v:
        v["probability"] = _num(name, "probability", v["probability"], low=0, high=1, bound="between 0 and 1")
    if v.get("times") is not None:
        v["times"] = _num(name, "times", v["times"], positive=True, integer=True, high=MAX_TIMES)
    return v


def _checked(ev, check) -> None:
    """``__post_init__``: the fields through the kind's checks, named ``Class.field``."""
    cls = type(ev).__name__
    values = check(dict(vars(ev)), lambda key: f"{cls}.{key}")
    if "at" in values:
        values["at"] = _num(lambda key: f"{cls}.{key}", "at", values["at"], nonneg=True, high=MAX_SECONDS)
    for k, v in values.items():
        object.__setattr__(ev, k, v)


@dataclass(frozen=True)
class FixedObstacle:
    """A static box placed on an arc or at a point at time ``at`` (see the module doc)."""

    at: float = 0.0
    arc: tuple[str, str] | None = None
    where: float = 0.5
    size: tuple[float, float] | None = None
    point: tuple[float, float] | None = None
    height: float = 1.0

    def __post_init__(self):
        _checked(self, _fixed_obstacle)

    @property
    def visible(self) -> bool:
        """Whether the sonar plane (0.3 m) cuts the box."""
        return self.height > SONAR_HEIGHT


@dataclass(frozen=True)
class Crowd:
    """``people`` people milling about in ``node``'s area from ``at`` for ``duration`` s.

    With ``ignores_beeper`` (a meeting, say) they do not step aside when the robot
    signals its presence.
    """

    at: float = 0.0
    node: str = ""
    people: int = 5
    duration: float = 60.0
    ignores_beeper: bool = False

    def __post_init__(self):
        _checked(self, _crowd)


@dataclass(frozen=True)
class EmergencyStop:
    """The emergency button, pressed at ``at`` for ``duration`` s."""

    at: float = 0.0
    duration: float = 5.0

    def __post_init__(self):
        _checked(self, _emergency_stop)


@dataclass(frozen=True)
class LandmarkMiss:
    """The landmark of cross ``node`` is missed with ``probability``, at most ``times`` times."""

    node: str = ""
    probability: float = 1.0
    times: int | None = None

    def __post_init__(self):
        _checked(self, _landmark_miss)


Event = FixedObstacle | Crowd | EmergencyStop | LandmarkMiss

#: the event kinds of scenario files: kind -> (class, the checks of its fields, required keys, optional keys)
EVENT_KINDS: dict[str, tuple[type, Callable, frozenset, frozenset]] = {
    "fixed_obstacle": (FixedObstacle, _fixed_obstacle, frozenset(), frozenset({"arc", "where", "point", "size",
                                                                               "height"})),
    "crowd": (Crowd, _crowd, frozenset({"node", "people", "duration"}), frozenset({"ignores_beeper"})),
    "emergency_stop": (EmergencyStop, _emergency_stop, frozenset({"duration"}), frozenset()),
    "landmark_miss": (LandmarkMiss, _landmark_miss, frozenset({"node"}), frozenset({"probability", "times"})),
}


def event_from_spec(kind: str, spec: Mapping, m: TopoMap, *, at: float = 0.0, element: str = "") -> Event:
    """The event of kind ``kind`` that a scenario file's mapping ``spec`` describes, checked against ``m``.

    ``element`` names the mapping in messages (``events[2].crowd``); an
    :class:`~planning.errors.EventError`'s ``key`` is the key at fault (None:
    the mapping), for the caller to add the line.

    >>> from planning import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> event_from_spec("crowd", {"node": "central", "people": 6, "duration": 90}, m, at=40)
    Crowd(at=40.0, node='central', people=6, duration=90.0, ignores_beeper=False)
    >>> event_from_spec("crowd", {"node": "central", "people": 0, "duration": 90}, m, element="events[1].crowd")
    Traceback (most recent call last):
    ...
    planning.errors.EventError: events[1].crowd.people: must be positive, not 0
    """
    if kind not in EVENT_KINDS:
        raise EventError(f"{element}: unknown event kind {shown(kind)} (known: {', '.join(EVENT_KINDS)})")
    cls, check, required, optional = EVENT_KINDS[kind]
    if not isinstance(spec, Mapping):
        raise EventError(f"{element}: must be a mapping")
    for k in spec:
        if k not in required | optional:
            raise EventError(f"{element}: unknown key {shown(k)} (known: {', '.join(sorted(required | optional))})",
                             key=k)
    for k in sorted(required):
        if k not in spec:
            raise EventError(f"{element}: missing key {k!r}")

    def name(key):
        return f"{element}.{key}"

    values = check(dict(spec), name)
    _on_map(m, values, cls, element, name)
    if cls is not LandmarkMiss:
        values["at"] = at
    event = cls(**values)
    _fits(m, event, element)
    return event


def _on_map(m: TopoMap, values: dict, cls: type, where: str, name: Name) -> None:
    """The nodes and the arc of an event's fields exist in ``m``, and its point is in an area."""
    def node(n, key):
        if n not in m.graph:
            text = unknown_text("node", n, m.graph.nodes, objects=m.objects) if isinstance(n, str) else \
                f"unknown node {shown(n)}"
            raise EventError(f"{name(key)}: {text}", key=key)

    if cls is FixedObstacle:
        if values.get("arc") is not None:
            a, b = values["arc"]
            node(a, "arc")
            node(b, "arc")
            if not m.graph.has_edge(a, b):
                raise EventError(f"{name('arc')}: no arc between {a!r} and {b!r}", key="arc")
        elif node_at(m, *values["point"]) is None:
            raise EventError(f"{where}: FixedObstacle.point: {values['point']} is in no area of map {m.name}")
    elif cls in (Crowd, LandmarkMiss):
        node(values["node"], "node")


def _fits(m: TopoMap, ev: Event, where: str) -> None:
    """What only the map's areas tell: a crowd fits in its area, a landmark miss is at a cross."""
    if isinstance(ev, Crowd):
        dx, dy = m.graph.nodes[ev.node]["size"]
        capacity = max(1, int((dx - 0.8) * (dy - 0.8) / 0.8))
        if ev.people > capacity:
            raise EventError(f"{where}: Crowd.people: {ev.people} people do not fit in {ev.node!r} (at most {capacity})")
    elif isinstance(ev, LandmarkMiss):
        kind = m.graph.nodes[ev.node]["type"]
        if kind != "cross":
            raise EventError(f"{where}: LandmarkMiss.node: {ev.node!r} is a {kind}, not a cross")


def validate_events(m: TopoMap, events: Sequence[Event]) -> list[Event]:
    """Check every event against the map; raise :class:`~planning.errors.EventError` naming the element.

    >>> from planning import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> validate_events(m, [LandmarkMiss(node="central")])
    Traceback (most recent call last):
    ...
    planning.errors.EventError: events[0]: LandmarkMiss.node: 'central' is a corridor, not a cross
    """
    out = []
    for i, ev in enumerate(events):
        where = f"events[{i}]"
        if not isinstance(ev, (FixedObstacle, Crowd, EmergencyStop, LandmarkMiss)):
            raise EventError(f"{where}: {ev!r} is not a navlevel event")
        cls = type(ev)
        _on_map(m, dict(vars(ev)), cls, where, lambda key: f"{where}: {cls.__name__}.{key}")
        _fits(m, ev, where)
        out.append(ev)
    return out

"""The disturbances a scenario inflicts on the navigation level.

Each event is a frozen dataclass. Construction checks what can be checked
without a map (ranges, types); :func:`validate_events` checks the rest against
the map when a :class:`~navlevel.sim.Simulation` is built, raising
``ValueError`` with a message naming the offending element.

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
planning.errors.EventError: Crowd.at: must be a number >= 0, not -1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from planning.errors import EventError
from planning.map import TopoMap, node_at

__all__ = [
    "SONAR_HEIGHT",
    "FixedObstacle",
    "Crowd",
    "EmergencyStop",
    "LandmarkMiss",
    "Event",
    "validate_events",
]

#: Height of the ultrasound ring above the floor (metres); a lower obstacle is invisible to it.
SONAR_HEIGHT = 0.3


def _num(cls, name, value, *, positive=False, nonneg=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise EventError(f"{cls}.{name}: must be a number, not {value!r}")
    if positive and value <= 0:
        raise EventError(f"{cls}.{name}: must be a number > 0, not {value!r}")
    if nonneg and value < 0:
        raise EventError(f"{cls}.{name}: must be a number >= 0, not {value!r}")
    return float(value)


def _pair(cls, name, value, *, positive=False):
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise EventError(f"{cls}.{name}: must be a pair, not {value!r}")
    return tuple(_num(cls, name, v, positive=positive) for v in value)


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
        c = "FixedObstacle"
        object.__setattr__(self, "at", _num(c, "at", self.at, nonneg=True))
        if (self.arc is None) == (self.point is None):
            raise EventError(f"{c}: give exactly one of arc=(a, b) or point=(x, y)")
        if self.arc is not None:
            if not isinstance(self.arc, (tuple, list)) or len(self.arc) != 2 or not all(
                isinstance(n, str) for n in self.arc
            ):
                raise EventError(f"{c}.arc: must be a pair of node ids, not {self.arc!r}")
            object.__setattr__(self, "arc", tuple(self.arc))
        where = _num(c, "where", self.where)
        if not 0.0 <= where <= 1.0:
            raise EventError(f"{c}.where: must be between 0 and 1, not {where!r}")
        object.__setattr__(self, "where", where)
        if self.point is not None:
            object.__setattr__(self, "point", _pair(c, "point", self.point))
        if self.size is not None:
            object.__setattr__(self, "size", _pair(c, "size", self.size, positive=True))
        object.__setattr__(self, "height", _num(c, "height", self.height, positive=True))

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
        c = "Crowd"
        object.__setattr__(self, "at", _num(c, "at", self.at, nonneg=True))
        if not isinstance(self.node, str) or not self.node:
            raise EventError(f"{c}.node: must be a node id, not {self.node!r}")
        n = _num(c, "people", self.people, positive=True)
        if n != int(n):
            raise EventError(f"{c}.people: must be a whole number, not {self.people!r}")
        object.__setattr__(self, "people", int(n))
        object.__setattr__(self, "duration", _num(c, "duration", self.duration, positive=True))
        if not isinstance(self.ignores_beeper, bool):
            raise EventError(f"{c}.ignores_beeper: must be true or false, not {self.ignores_beeper!r}")


@dataclass(frozen=True)
class EmergencyStop:
    """The emergency button, pressed at ``at`` for ``duration`` s."""

    at: float = 0.0
    duration: float = 5.0

    def __post_init__(self):
        c = "EmergencyStop"
        object.__setattr__(self, "at", _num(c, "at", self.at, nonneg=True))
        object.__setattr__(self, "duration", _num(c, "duration", self.duration, positive=True))


@dataclass(frozen=True)
class LandmarkMiss:
    """The landmark of cross ``node`` is missed with ``probability``, at most ``times`` times."""

    node: str = ""
    probability: float = 1.0
    times: int | None = None

    def __post_init__(self):
        c = "LandmarkMiss"
        if not isinstance(self.node, str) or not self.node:
            raise EventError(f"{c}.node: must be a node id, not {self.node!r}")
        p = _num(c, "probability", self.probability)
        if not 0.0 <= p <= 1.0:
            raise EventError(f"{c}.probability: must be between 0 and 1, not {p!r}")
        object.__setattr__(self, "probability", p)
        if self.times is not None:
            t = _num(c, "times", self.times, nonneg=True)
            if t != int(t):
                raise EventError(f"{c}.times: must be a whole number or None, not {self.times!r}")
            object.__setattr__(self, "times", int(t))


Event = FixedObstacle | Crowd | EmergencyStop | LandmarkMiss


def validate_events(m: TopoMap, events: Sequence[Event]) -> list[Event]:
    """Check every event against the map; raise ``ValueError`` naming the element.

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
        name = type(ev).__name__
        if not isinstance(ev, (FixedObstacle, Crowd, EmergencyStop, LandmarkMiss)):
            raise EventError(f"{where}: {ev!r} is not a navlevel event")

        def node(n, field):
            if n not in m.graph:
                known = ", ".join(sorted(m.graph.nodes))
                raise EventError(f"{where}: {name}.{field}: unknown node {n!r} (known: {known})")
            return m.graph.nodes[n]

        if isinstance(ev, FixedObstacle):
            if ev.arc is not None:
                a, b = ev.arc
                node(a, "arc")
                node(b, "arc")
                if not m.graph.has_edge(a, b):
                    raise EventError(f"{where}: FixedObstacle.arc: no arc between {a!r} and {b!r}")
            elif node_at(m, *ev.point) is None:
                raise EventError(f"{where}: FixedObstacle.point: {ev.point} is in no area of map {m.name}")
        elif isinstance(ev, Crowd):
            attrs = node(ev.node, "node")
            dx, dy = attrs["size"]
            capacity = max(1, int((dx - 0.8) * (dy - 0.8) / 0.8))
            if ev.people > capacity:
                raise EventError(
                    f"{where}: Crowd.people: {ev.people} people do not fit in {ev.node!r} (at most {capacity})"
                )
        elif isinstance(ev, LandmarkMiss):
            attrs = node(ev.node, "node")
            if attrs["type"] != "cross":
                raise EventError(f"{where}: LandmarkMiss.node: {ev.node!r} is a {attrs['type']}, not a cross")
        out.append(ev)
    return out

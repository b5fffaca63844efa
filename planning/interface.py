"""The navigation-planning interface: the contract between the planning level and a navigation level.

The paper (section 3.3) calls it an abstract data type for the navigation level:
commands activate navigation, queries inspect it. The reasoner only ever talks to
an object that satisfies :class:`NavigationInterface`; the pybullet simulator of
``navlevel`` is one such object.

The interface also holds the paper's *data translation*: a symbolic path (node
ids) becomes a sequence of numerical :class:`AreaSpec` (rectangles, and the
passage segments between consecutive areas) that a controller drives through;
see :func:`path_to_areas`.

States (:class:`NavState`), one of:

``idle``        no navigation was ever started, or it was killed;
``navigating``  the robot is driving along the commanded path;
``suspended``   a navigation was suspended and can be restarted;
``success``     the last navigation reached the last area of its path;
``failure``     the last navigation stopped; :meth:`query_failure_description` says why.

Failure descriptions (:class:`FailureDescription`), as the reasoner sees them:
``obstacle(From, To)``, ``bumper(From, To)``, ``emergency_stop(From, To)`` (the
arc where it happened) and ``lost(Expected, Actual)`` (the robot is in
``Actual``, off the path whose next node was ``Expected``).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Protocol, Sequence, runtime_checkable

from .errors import NavigationValueError, PlanningValueError, UnknownArc
from .map import TopoMap, rect

__all__ = [
    "NavState",
    "FAILURE_KINDS",
    "NAVLEVELS",
    "FailureDescription",
    "ARC_VIEWS",
    "AreaSpec",
    "NavigationInterface",
    "path_to_areas",
]


class NavState(str, enum.Enum):
    """The state of the navigation level, as ``query_state`` returns it."""

    IDLE = "idle"
    NAVIGATING = "navigating"
    SUSPENDED = "suspended"
    SUCCESS = "success"
    FAILURE = "failure"

    def __str__(self):
        return self.value

    @property
    def running(self) -> bool:
        """True while a navigation is under way (``navigating``)."""
        return self is NavState.NAVIGATING


FAILURE_KINDS = ("obstacle", "bumper", "emergency_stop", "lost")

#: The kinds of navigation level (the paper's two), by name: whether the level monitors that the
#: robot stays on its path (``lost``). A scenario's ``navlevel`` is one of these names.
NAVLEVELS = {"smart": {"monitors": True}, "dumb": {"monitors": False}}


#: What ``perceive_arc`` tells of the way through an arc: ``clear`` (seen, nothing in the way),
#: ``fixed`` (blocked by something that does not move), ``crowded`` (people moving about in it)
#: or ``unknown`` (too far, or out of the sensors' sight).
ARC_VIEWS = ("clear", "fixed", "crowded", "unknown")


@dataclass(frozen=True)
class FailureDescription:
    """Why a navigation failed: ``kind(a, b)``.

    For ``obstacle``, ``bumper`` and ``emergency_stop``, ``(a, b)`` is the arc
    (from, to) the robot was driving along; for ``lost``, ``a`` is the expected
    next node and ``b`` the node the robot is actually in.

    >>> str(FailureDescription("obstacle", "x_wc", "west_n1"))
    'obstacle(x_wc,west_n1)'
    """

    kind: str
    a: str
    b: str

    def __post_init__(self):
        if self.kind not in FAILURE_KINDS:
            raise NavigationValueError(f"unknown failure kind {self.kind!r} (known: {', '.join(FAILURE_KINDS)})")

    def __str__(self):
        return f"{self.kind}({self.a},{self.b})"

    @property
    def arc(self) -> tuple[str, str]:
        return (self.a, self.b)


@dataclass(frozen=True)
class AreaSpec:
    """One area the robot has to pass through, in numbers.

    ``rect`` is (xmin, ymin, xmax, ymax); ``entry`` is the passage segment
    ((x1, y1), (x2, y2)) by which the robot enters this area from the previous
    one (None for the first area); ``arc_type`` is that passage's type
    (``open`` or ``door``, None for the first area).
    """

    node: str
    node_type: str
    rect: tuple[float, float, float, float]
    centre: tuple[float, float]
    entry: tuple[tuple[float, float], tuple[float, float]] | None
    arc_type: str | None

    @property
    def entry_midpoint(self) -> tuple[float, float] | None:
        if self.entry is None:
            return None
        (x1, y1), (x2, y2) = self.entry
        return ((x1 + x2) / 2, (y1 + y2) / 2)


def path_to_areas(m: TopoMap, path: Sequence[str]) -> list[AreaSpec]:
    """Translate a symbolic path into the numerical area specifications a controller drives through.

    >>> from planning import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> areas = path_to_areas(m, ["west_n2", "printer_room"])
    >>> areas[1].entry, areas[1].arc_type
    (((-1.0, 21.5), (-1.0, 22.5)), 'door')
    """
    if not path:
        raise PlanningValueError("an empty path has no areas")
    areas = []
    prev = None
    for node in path:
        attrs = m.check_node(node)
        if prev is None:
            entry, arc_type = None, None
        else:
            if not m.graph.has_edge(prev, node):
                raise UnknownArc(prev, node)
            e = m.graph.edges[prev, node]
            entry, arc_type = e["passage"], e["type"]
        areas.append(AreaSpec(node, attrs["type"], rect(attrs), (attrs["x"], attrs["y"]), entry, arc_type))
        prev = node
    return areas


@runtime_checkable
class NavigationInterface(Protocol):
    """The commands and queries of the paper (section 3.3), in simulated time.

    Commands return at once; only :meth:`wait_navigation` and :meth:`wait`
    advance the clock. Implementations raise ``ValueError`` (with a readable
    message) for a command that makes no sense in the current state, e.g.
    ``restart_navigation`` when nothing is suspended.
    """

    map: TopoMap

    @property
    def sim_time(self) -> float:
        """Simulated seconds since the start."""

    # -- commands -------------------------------------------------------------
    def start_navigation(self, path: Sequence[str], end: tuple[float, float] | None = None) -> None:
        """Start navigating along ``path`` (node ids; the first is where the robot is), ending at the
        point ``end`` inside the last area when given (else at that area's centre)."""

    def suspend_navigation(self) -> None:
        """Stop the robot where it is; the navigation can be restarted."""

    def restart_navigation(self) -> None:
        """Go on with a suspended navigation, or retry a failed one along its remaining path."""

    def kill_navigation(self) -> None:
        """End the current navigation; the state becomes ``idle``."""

    def signal_robot_presence(self) -> None:
        """Beep: people near the robot step out of its way for a while."""

    def perceive_fixed_obstacle(self) -> bool:
        """Whether the sonar shows, ahead, an obstacle that is not a wall and does not move."""

    def perceive_crowding(self) -> bool:
        """Whether the sonar shows several distinct moving obstacles near the robot."""

    def perceive_arc(self, a: str, b: str) -> str:
        """What the range data show of the way from area ``a`` through the passage into ``b``:
        one of :data:`ARC_VIEWS` (``clear``, ``fixed``, ``crowded``, ``unknown``)."""

    # -- queries --------------------------------------------------------------
    def query_position(self) -> str:
        """The node whose area contains the robot."""

    def query_state(self) -> NavState:
        """The navigation's state."""

    def query_failure_description(self) -> FailureDescription | None:
        """Why the last navigation failed (None unless the state is ``failure``)."""

    def query_navigation_history(self) -> list[str]:
        """The nodes the robot actually passed through, in order, since the start."""

    # -- time -----------------------------------------------------------------
    def wait_navigation(self, timeout: float | None = None) -> NavState:
        """Advance simulated time until the navigation is no longer ``navigating`` (or ``timeout`` s)."""

    def wait(self, seconds: float) -> None:
        """Let ``seconds`` of simulated time pass."""

    def close(self) -> None:
        """Release the simulation."""

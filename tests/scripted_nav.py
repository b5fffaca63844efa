"""One scripted navigation level, for unit tests of the bridge and of the tactic language.

py_trees tests its composites with scripted leaves (``StatusQueue``); tacnav tests
its primitives and tacticals with this navigation level, whose navigations end as
scripted. The strategies themselves are tested against the real simulator.
"""

from __future__ import annotations

from planning.errors import NavigationStateError
from planning.interface import FailureDescription, NavState

__all__ = ["ScriptedNav", "obstacle_on"]


class ScriptedNav:
    """A navigation level (the methods of :class:`planning.interface.NavigationInterface`) whose
    navigations end as scripted.

    ``outcomes`` is a queue, one entry per navigation: ``"success"``, a
    :class:`~planning.interface.FailureDescription`, or a callable that makes one
    of those from the path; an entry may be a pair ``(entry, seconds)``. Once the
    queue is empty, every navigation ends as ``then`` (default ``"success"``). A
    navigation takes ``seconds`` of simulated time (10 by default) in
    ``wait_navigation`` and leaves the robot at the path's end (success) or at
    the failing arc's first node. ``perceive_arc`` says ``arcs[(a, b)]`` (default
    ``clear``). Every command is recorded in ``commands``;
    ``raise_on`` maps a command's name to the exception it raises.
    """

    def __init__(self, m, start="reception", outcomes=(), *, then="success", seconds=10.0, fixed=False,
                 crowd=False, raise_on=None, arcs=None):
        self.map = m
        self.position = start
        self.state = NavState.IDLE
        self.failure = None
        self.outcomes = list(outcomes)
        self.then = then
        self.seconds = seconds
        self.commands = []
        self.history = [start]
        self.sim_time = 0.0
        self.path = None
        self.fixed, self.crowd = fixed, crowd
        self.raise_on = raise_on or {}
        self.arcs = dict(arcs or {})

    @property
    def started(self) -> list[list[str]]:
        """The paths of the navigations started, in order."""
        return [c[1] for c in self.commands if c[0] == "start_navigation"]

    def count(self, command: str) -> int:
        """How many times ``command`` was given."""
        return sum(1 for c in self.commands if c[0] == command)

    def _cmd(self, name, *args):
        self.commands.append((name, *args))
        if name in self.raise_on:
            raise self.raise_on[name]

    def start_navigation(self, path, end=None):
        self._cmd("start_navigation", list(path), *([] if end is None else [tuple(end)]))
        if path[0] != self.position:
            raise NavigationStateError(f"the path starts in {path[0]}, but the robot is in {self.position}")
        self.path, self.state, self.failure = list(path), NavState.NAVIGATING, None

    def suspend_navigation(self):
        self._cmd("suspend_navigation")
        if self.state is not NavState.NAVIGATING:
            raise NavigationStateError(f"nothing to suspend: the navigation is {self.state}")
        self.state = NavState.SUSPENDED

    def restart_navigation(self):
        self._cmd("restart_navigation")
        if self.state not in (NavState.SUSPENDED, NavState.FAILURE):
            raise NavigationStateError(f"nothing to restart: the navigation is {self.state}")
        self.state, self.failure = NavState.NAVIGATING, None

    def kill_navigation(self):
        self._cmd("kill_navigation")
        self.state, self.failure = NavState.IDLE, None

    def signal_robot_presence(self):
        self._cmd("signal_robot_presence")

    def perceive_fixed_obstacle(self):
        self._cmd("perceive_fixed_obstacle")
        return self.fixed

    def perceive_crowding(self):
        self._cmd("perceive_crowding")
        return self.crowd

    def perceive_arc(self, a, b):
        self._cmd("perceive_arc", a, b)
        return self.arcs.get((a, b), "clear")

    def query_position(self):
        return self.position

    def query_state(self):
        return self.state

    def query_failure_description(self):
        return self.failure if self.state is NavState.FAILURE else None

    def query_navigation_history(self):
        return list(self.history)

    def _next_outcome(self):
        entry = self.outcomes.pop(0) if self.outcomes else self.then
        entry, seconds = entry if isinstance(entry, tuple) else (entry, self.seconds)
        return (entry(self.path) if callable(entry) else entry), seconds

    def wait_navigation(self, timeout=None):
        self._cmd("wait_navigation")
        if self.state is NavState.NAVIGATING:
            outcome, seconds = self._next_outcome()
            self.sim_time += seconds
            if outcome == "success":
                end = self.path.index(self.path[-1])
                self.history += self.path[1 : end + 1]
                self.position, self.state = self.path[-1], NavState.SUCCESS
            else:
                i = self.path.index(outcome.a) if outcome.a in self.path else 0
                self.history += self.path[1 : i + 1]
                self.position, self.state, self.failure = self.path[i], NavState.FAILURE, outcome
        return self.state

    def wait(self, seconds):
        self._cmd("wait", seconds)
        self.sim_time += float(seconds)

    def close(self):
        pass


def obstacle_on(arc: int):
    """An outcome for :class:`ScriptedNav`: an obstacle on the path's arc number ``arc`` (0 the first)."""
    return lambda path: FailureDescription("obstacle", path[arc], path[arc + 1])

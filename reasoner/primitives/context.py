"""The world the primitives act on: a map, a navigation level, a step log and the run's counters.

The engine (:mod:`reasoner.bridge.engine`) holds one :class:`Context` and hands
it, first, to every primitive's Python function. :func:`need_map` and
:func:`need_nav` give a primitive the map or the navigation level, or raise
:class:`NoContext` (``tacnav_error(no_map, _)``, ``tacnav_error(no_navigation, _)``).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from typing import Callable

from planning.errors import TacnavError

__all__ = ["Context", "NoContext", "need_map", "need_nav", "fmt_path"]


class NoContext(TacnavError):
    """A primitive needs a map (``no_map``) or a navigation level (``no_navigation``) that is not set."""

    def __init__(self, kind: str, message: str):
        self.kind = kind
        super().__init__(message)


def _new_counters() -> dict:
    return {"planner_calls": 0, "replans": 0, "failed_since_plan": False, "navigations": 0, "restarts": 0,
            "failures": [], "planned_paths": []}


@dataclass
class Context:
    """The world the primitives act on.

    ``map`` (a :class:`planning.map.TopoMap`), ``nav`` (a
    :class:`planning.interface.NavigationInterface`), ``log`` (a callable that
    receives one line per step that acts or decides: planner calls, navigation
    starts and ends, map updates, failures) and ``counters``:
    ``planner_calls`` (int), ``replans`` (planner calls that came first after a navigation
    failed; ``failed_since_plan`` says one did since the last planner call), ``navigations`` (``start_navigation`` calls),
    ``restarts``, ``failures`` (one dict per distinct failure the strategy
    queried: ``kind``, ``at`` (sim s), ``arc`` [a, b] or ``node``/``expected``)
    and ``planned_paths`` (each path a single-path planner returned).
    ``last_failure`` is the key of the failure ``query_failure_description/1``
    reported last (so that asking again does not count it twice).
    """

    map: object = None
    nav: object = None
    log: Callable[[str], None] | None = None
    counters: dict = field(default_factory=_new_counters)
    last_failure: object = None
    #: the within/2 applications under way, outermost first: their deadline and the navigations before them
    within: list = field(default_factory=list)
    _log_broken: bool = False

    def emit(self, line: str) -> None:
        """Send one step line to ``log`` (if any).

        A failing ``log`` must not turn a command that already acted (the robot
        moves) into an error: its exception is reported on stderr, once per
        context, and the step goes on.
        """
        if self.log is None:
            return
        try:
            self.log(line)
        except Exception as exc:  # noqa: BLE001
            if not self._log_broken:
                self._log_broken = True
                print(f"tacnav: the step log failed ({type(exc).__name__}: {exc}); "
                      "further failures are not reported", file=sys.stderr)


def need_map(ctx: Context):
    """The context's map, its clock set to the navigation level's; :class:`NoContext` without one."""
    m = ctx.map
    if m is None:
        raise NoContext("no_map", "no map loaded: set one with Engine.set_context(map=...) or tacnav shell --map")
    if ctx.nav is not None:
        try:
            m.now = float(ctx.nav.sim_time)
        except AttributeError:  # a navigation level without a clock: the map keeps its own
            pass
    return m


def need_nav(ctx: Context):
    """The context's navigation level; :class:`NoContext` without one."""
    nav = ctx.nav
    if nav is None:
        raise NoContext(
            "no_navigation",
            "no navigation level: set one with Engine.set_context(nav=...) or tacnav shell --scenario",
        )
    return nav


def fmt_path(path) -> str:
    """A path as the step lines show it: ``[reception, west_s, x_wc]``."""
    return "[" + ", ".join(path) + "]"

"""The world the primitives act on: a map, a navigation level, a step log, the run's counters, its clock.

The engine (:mod:`reasoner.bridge.engine`) holds one :class:`Context` and hands
it, first, to every primitive's Python function. :func:`need_map` and
:func:`need_nav` give a primitive the map or the navigation level, or raise
:class:`NoContext` (``tacnav_error(no_map, _)``, ``tacnav_error(no_navigation, _)``).

Simulated time
--------------
The context owns the simulated clock: :meth:`Context.sim_time` is the
``clock`` a run was given (a callable, e.g. a test's), else the navigation
level's ``sim_time``, else none. It is read from Prolog in one place, the
primitive ``query_time/1``, which is also the one clause of the trace's clock
hook ``tacnav:sim_time/1`` (``reasoner/prolog/primitives.pl``). A run's
limits on the navigation level (simulated time, wall clock, the simulated
time a query takes) are the context's ``limits``, a :class:`NavLimits` (the
shell's make Ctrl-C stop a long wait): the navigation primitives wait, wait
for a navigation and query through it (:meth:`Context.wait`,
:meth:`Context.wait_navigation`, :meth:`Context.query`), and nowhere else.
Without ``limits`` (unit tests) a wait is the navigation level's own and a
query takes no time.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from typing import Callable, Protocol

from planning.errors import TacnavError
from planning.interface import NavState

__all__ = ["Context", "NavLimits", "NoContext", "need_map", "need_nav", "fmt_path"]


class NoContext(TacnavError):
    """A primitive needs a map (``no_map``) or a navigation level (``no_navigation``) that is not set."""

    def __init__(self, kind: str, message: str):
        self.kind = kind
        super().__init__(message)


class NavLimits(Protocol):
    """What bounds the navigation level's calls: the one way to decorate them.

    A run's (:class:`reasoner.run.runner.RunLimits`: simulated time, wall
    clock, the query tick) or the shell's (Ctrl-C stops a long call).
    ``check()`` raises when the calls must stop (before any call of the
    navigation level: a run's wall clock has passed); ``wait(nav, seconds)``
    and ``wait_navigation(nav, timeout)`` are the level's, bounded;
    ``query_tick`` is the simulated time one ``query_*`` takes (waited first,
    through ``wait``).
    """

    query_tick: float

    def check(self) -> None: ...

    def wait(self, nav, seconds: float) -> None: ...

    def wait_navigation(self, nav, timeout: float | None = None) -> NavState: ...


def _new_counters() -> dict:
    return {"planner_calls": 0, "replans": 0, "failed_since_plan": False, "failed_nav": None, "sent_to": None,
            "navigations": 0, "restarts": 0, "failures": [], "planned_paths": []}


@dataclass
class Context:
    """The world the primitives act on.

    ``map`` (a :class:`planning.map.TopoMap`), ``nav`` (a
    :class:`planning.interface.NavigationInterface`), ``log`` (a callable that
    receives one line per step that acts or decides: planner calls, navigation
    starts and ends, map updates, failures) and ``counters``:
    ``planner_calls`` (int), ``replans`` (planner calls that came first after a navigation
    failed, or ended with the robot elsewhere than the end of its path, ``sent_to``;
    ``failed_since_plan`` says one did since the last planner call, ``failed_nav`` which
    navigation that was, counted once), ``navigations`` (``start_navigation`` calls),
    ``restarts``, ``failures`` (one dict per distinct failure the strategy
    queried: ``kind``, ``at`` (sim s), ``arc`` [a, b] or ``node``/``expected``)
    and ``planned_paths`` (each path a single-path planner returned).
    ``last_failure`` is the key of the failure ``query_failure_description/1``
    reported last (so that asking again does not count it twice).
    ``clock`` (a callable giving simulated seconds) and ``limits`` (a
    :class:`NavLimits`) are a run's (see the module doc).
    """

    map: object = None
    nav: object = None
    log: Callable[[str], None] | None = None
    counters: dict = field(default_factory=_new_counters)
    last_failure: object = None
    clock: Callable[[], float] | None = None
    limits: NavLimits | None = None
    #: the within/2 applications under way, outermost first: their deadline and the navigations before them
    within: list = field(default_factory=list)
    _log_broken: bool = False

    def sim_time(self) -> float | None:
        """The simulated time: the run's ``clock``, else the navigation level's; None without either.

        A ``clock`` that raises is a bug: its error reaches the caller (a primitive's becomes a
        Prolog error), never a silent switch to another clock.
        """
        if self.clock is not None:
            return float(self.clock())
        if self.nav is None:
            return None
        try:
            return float(self.nav.sim_time)
        except AttributeError:  # a navigation level without a clock
            return None

    def wait(self, seconds: float) -> None:
        """Let ``seconds`` of simulated time pass on the navigation level, within the run's limits."""
        nav = need_nav(self)
        if self.limits is None:
            nav.wait(seconds)
        else:
            self.limits.wait(nav, seconds)

    def wait_navigation(self, timeout: float | None = None) -> NavState:
        """Wait until the navigation is no longer navigating, within the run's limits; its state."""
        nav = need_nav(self)
        if self.limits is None:
            return nav.wait_navigation(timeout) if timeout is not None else nav.wait_navigation()
        return self.limits.wait_navigation(nav, timeout)

    def query(self, name: str):
        """Call the navigation level's query ``name``; in a run, one ``query_tick`` of simulated time first.

        A strategy that only asks, in a loop, so reaches the simulated-time limit, not the wall clock's.
        """
        nav = need_nav(self)
        if self.limits is not None and self.limits.query_tick:
            self.limits.wait(nav, self.limits.query_tick)
        return getattr(nav, name)()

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
        now = ctx.sim_time()
        if now is not None:  # a navigation level without a clock: the map keeps its own
            m.now = now
    return m


def need_nav(ctx: Context):
    """The context's navigation level, once the run's limits are checked; :class:`NoContext` without one."""
    nav = ctx.nav
    if nav is None:
        raise NoContext(
            "no_navigation",
            "no navigation level: set one with Engine.set_context(nav=...) or tacnav shell --scenario",
        )
    if ctx.limits is not None:
        ctx.limits.check()
    return nav


def fmt_path(path) -> str:
    """A path as the step lines show it: ``[reception, west_s, x_wc]``."""
    return "[" + ", ".join(path) + "]"

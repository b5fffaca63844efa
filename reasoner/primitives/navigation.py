"""The navigation-planning interface: commands that drive the navigation level, and queries.

Each is the method of the same name of the context's navigation level
(:class:`planning.interface.NavigationInterface`, see
:func:`~reasoner.primitives.context.need_nav`); the commands log a step. The
waits and the queries go through the context (:meth:`Context.wait`,
:meth:`Context.wait_navigation`, :meth:`Context.query`), which applies a run's
limits and the simulated time a query takes; ``query_time/1`` is the
context's clock (:meth:`Context.sim_time`).
"""

from __future__ import annotations

import math

from planning import map as pmap
from planning.errors import TacnavError
from planning.interface import NavState

from .context import fmt_path, need_map, need_nav
from .registry import FAIL, DomainError, foreign, primitive


class WithinDeadline(TacnavError):
    """A wait reached the deadline of a ``within/2`` under way: ``tacnav_error(within, Msg)``, which
    that ``within/2`` turns into its failure ``within_timeout(Seconds)``."""

    kind = "within"


def _navigation_failed(ctx) -> None:
    """The navigation under way (or the last one) failed: the next planner call is a replan, once a
    navigation however many times the strategy looks at its failure (:mod:`reasoner.primitives.planners`)."""
    nav = (ctx.counters["navigations"], ctx.counters["restarts"])
    if ctx.counters.get("failed_nav") != nav:
        ctx.counters["failed_nav"] = nav
        ctx.counters["failed_since_plan"] = True


def _deadline(ctx):
    """The earliest deadline of the ``within/2`` applications under way, or None."""
    return min((d["end"] for d in ctx.within), default=None)


@primitive("start_navigation", "+Path:path, +End:atom", "det", "command",
           "Start navigating along Path to End, an object of its last node (ends within 0.5 m of a point "
           "inside the area near the object's position) or the last node itself (its centre).")
@primitive("start_navigation", "+Path:path", "det", "command",
           "Start navigating along Path (its first node is where the robot is); ends at the last area's centre.")
def start_navigation(ctx, path, end=None):
    nav = need_nav(ctx)
    if end is None or end == path[-1]:
        nav.start_navigation(path)
        to = ""
    else:
        m = need_map(ctx)
        holder = pmap.object_location(m, end)
        if holder != path[-1]:
            raise DomainError("object_of_last_node", end,
                              f"start_navigation/2: {end} is in {holder}, not in the path's last node {path[-1]}")
        point = pmap.object_target(m, end)
        nav.start_navigation(path, end=point)
        to = f" to {end} ({point[0]:.2f}, {point[1]:.2f})"
    ctx.counters["navigations"] += 1
    ctx.counters["sent_to"] = path[-1]
    ctx.emit(f"navigation started along {fmt_path(path)}{to}")


@primitive("suspend_navigation", "", "det", "command", "Stop the robot where it is; the navigation can be restarted.")
def suspend_navigation(ctx):
    need_nav(ctx).suspend_navigation()
    ctx.emit("navigation suspended")


@primitive("restart_navigation", "", "det", "command",
           "Go on with a suspended navigation, or retry a failed one along its remaining path.")
def restart_navigation(ctx):
    need_nav(ctx).restart_navigation()
    ctx.counters["restarts"] += 1
    ctx.emit("navigation restarted")


@primitive("kill_navigation", "", "det", "command", "End the current navigation; the state becomes idle.")
def kill_navigation(ctx):
    need_nav(ctx).kill_navigation()
    ctx.emit("navigation killed")


@primitive("signal_robot_presence", "", "det", "command",
           "Beep: people near the robot step out of its way for a while.")
def signal_robot_presence(ctx):
    need_nav(ctx).signal_robot_presence()
    ctx.emit("robot presence signalled")


@primitive("perceive_fixed_obstacle", "", "semidet", "command",
           "Succeeds if the sonar shows, ahead, an obstacle that is not a wall and does not move.")
def perceive_fixed_obstacle(ctx):
    seen = bool(need_nav(ctx).perceive_fixed_obstacle())
    ctx.emit(f"perceive fixed obstacle: {'yes' if seen else 'no'}")
    return seen


@primitive("perceive_crowding", "", "semidet", "command",
           "Succeeds if the sonar shows several distinct moving obstacles near the robot.")
def perceive_crowding(ctx):
    seen = bool(need_nav(ctx).perceive_crowding())
    ctx.emit(f"perceive crowding: {'yes' if seen else 'no'}")
    return seen


@primitive("perceive_arc", "+From:node, +To:node, -What:atom", "det", "command",
           "Observe for 1 s; whether the way from area From through its passage into To is clear, fixed"
           " (blocked by something that does not move), crowded (people moving about) or unknown (too far,"
           " or out of the sonar's sight).")
def perceive_arc(ctx, a, b):
    nav = need_nav(ctx)
    if ctx.map is not None:
        ctx.map.check_arc(a, b)  # existence_error(arc, A-B) before any time passes
    what = str(nav.perceive_arc(a, b))
    ctx.emit(f"perceive arc {a}-{b}: {what}")
    return what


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
    end = _deadline(ctx)
    now = ctx.sim_time()
    if end is not None and now is not None and now + secs > end:
        ctx.wait(max(0.0, end - now))
        raise WithinDeadline(f"wait/1: the deadline of within/2 (at {end:.1f} s) came first")
    ctx.wait(secs)


@primitive("wait_navigation", "-State:atom", "det", "command",
           "Block (in simulated time) until the navigation is no longer navigating; State is its final state.")
def wait_navigation(ctx):
    end = _deadline(ctx)
    now = ctx.sim_time()
    if end is None or now is None:
        state = str(ctx.wait_navigation())
    else:
        state = str(ctx.wait_navigation(max(0.0, end - now)))
        if state == str(NavState.NAVIGATING):
            raise WithinDeadline(f"wait_navigation/1: the deadline of within/2 (at {end:.1f} s) came first")
    if state == str(NavState.FAILURE):
        _navigation_failed(ctx)
    ctx.emit(f"navigation ended: {state}")
    return state


# -- queries -----------------------------------------------------------------


@primitive("query_position", "-Node:node", "det", "query", "The node whose area contains the robot.")
def query_position(ctx):
    here = ctx.query("query_position")
    end = ctx.counters.get("sent_to")
    if end is not None and here != end and ctx.nav.query_state() not in (NavState.NAVIGATING, NavState.SUSPENDED):
        _navigation_failed(ctx)  # the last navigation is over and did not get there
    return here


@primitive("query_state", "-State:atom", "det", "query",
           "The navigation's state: idle, navigating, suspended, success or failure.")
def query_state(ctx):
    state = ctx.query("query_state")
    if state == NavState.FAILURE:
        _navigation_failed(ctx)
    return str(state)


@primitive("query_failure_description", "-Description:term", "semidet", "query",
           "Why the last navigation failed: obstacle(A,B), bumper(A,B), emergency_stop(A,B) or lost(Expected,Actual);"
           " fails if it did not.")
def query_failure_description(ctx):
    fd = ctx.query("query_failure_description")
    if fd is None:
        return FAIL
    _navigation_failed(ctx)
    key = (ctx.counters["navigations"], ctx.counters["restarts"], str(fd))
    if ctx.last_failure != key:
        ctx.last_failure = key
        rec = {"kind": fd.kind, "at": ctx.sim_time()}
        if fd.kind == "lost":
            rec.update(node=fd.b, expected=fd.a)
        else:
            rec["arc"] = [fd.a, fd.b]
        ctx.counters["failures"].append(rec)
        ctx.emit(f"failure: {fd}")
    return (fd.kind, fd.a, fd.b)


@primitive("query_time", "-Seconds:number", "semidet", "query",
           "The simulated time in seconds since the start; fails when no navigation level is set.")
def query_time(ctx):
    now = ctx.sim_time()
    return FAIL if now is None else now


@primitive("query_navigation_history", "-Nodes:nodes", "det", "query",
           "The nodes the robot actually passed through, in order, since the start.")
def query_navigation_history(ctx):
    return list(ctx.query("query_navigation_history"))


# -- the engine's own predicates behind within/2 and say/1,2 (tactics.pl); strategies do not call them


def _within_begin(ctx, end):
    """``'$tacnav_within_begin'(+End)``: a within/2 starts; the navigation level's waits stop at End."""
    ctx.within.append({"end": float(end), "navigations": ctx.counters["navigations"] + ctx.counters["restarts"]})


def _within_end(ctx, timed_out):
    """``'$tacnav_within_end'(+TimedOut)``: the innermost within/2 ends; after a timeout, a navigation it
    started (or restarted) that is still under way or suspended is killed."""
    if not ctx.within:
        return
    d = ctx.within.pop()
    if timed_out != "true" or ctx.nav is None:
        return
    started = ctx.counters["navigations"] + ctx.counters["restarts"] > d["navigations"]
    nav = ctx.nav
    state = nav.query_state()  # the navigation level's own: no query tick
    if started and state in (NavState.NAVIGATING, NavState.SUSPENDED):
        nav.kill_navigation()
        ctx.emit("navigation killed: the time of within/2 is up")


def _say(ctx, text):
    """``'$tacnav_say'(+Text)``: one line of the run's story."""
    ctx.emit(f"say: {text}")


#: the engine's own foreign predicates of this module (the engine registers them)
PLUMBING = (
    foreign("$tacnav_within_begin", _within_begin),
    foreign("$tacnav_within_end", _within_end),
    foreign("$tacnav_say", _say),
)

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

from .context import fmt_path, need_nav
from .registry import FAIL, DomainError, primitive


@primitive("start_navigation", "+Path:path", "det", "command",
           "Start navigating along Path (its first node is where the robot is); returns at once.")
def start_navigation(ctx, path):
    nav = need_nav(ctx)
    nav.start_navigation(path)
    ctx.counters["navigations"] += 1
    ctx.emit(f"navigation started along {fmt_path(path)}")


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
    ctx.wait(secs)


@primitive("wait_navigation", "-State:atom", "det", "command",
           "Block (in simulated time) until the navigation is no longer navigating; State is its final state.")
def wait_navigation(ctx):
    state = str(ctx.wait_navigation())
    ctx.emit(f"navigation ended: {state}")
    return state


# -- queries -----------------------------------------------------------------


@primitive("query_position", "-Node:node", "det", "query", "The node whose area contains the robot.")
def query_position(ctx):
    return ctx.query("query_position")


@primitive("query_state", "-State:atom", "det", "query",
           "The navigation's state: idle, navigating, suspended, success or failure.")
def query_state(ctx):
    return str(ctx.query("query_state"))


@primitive("query_failure_description", "-Description:term", "semidet", "query",
           "Why the last navigation failed: obstacle(A,B), bumper(A,B), emergency_stop(A,B) or lost(Expected,Actual);"
           " fails if it did not.")
def query_failure_description(ctx):
    fd = ctx.query("query_failure_description")
    if fd is None:
        return FAIL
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

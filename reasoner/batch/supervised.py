"""One run in a child process of its own, killed if it outlives its limits.

What ``tacnav run`` and ``tacnav replay`` do: :func:`run_supervised` forks a run
process (:mod:`reasoner.batch.pool`, as a batch does for each of its runs) that
makes the run with :func:`reasoner.run.runner.run_scenario`, and writes the
result itself when the child is killed or dies without one.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from planning.errors import TacnavError

from reasoner.run.runner import DEFAULT_LIMITS
from reasoner.run.scenario import Scenario

from .caps import HARD_TIMEOUT_GRACE, cap_kind
from .pool import fork_context, run_isolated

__all__ = ["run_supervised"]


def run_supervised(spec: dict, sc: Scenario, *, hard_timeout: float | None = None) -> dict:
    """Make one run in a child process that is killed if it outlives its limits; return its result.

    What ``tacnav run`` and ``tacnav replay`` do. ``spec`` is a run specification
    as :mod:`reasoner.batch.worker` reads it (the fields of
    :class:`reasoner.batch.plan.RunSpec`, ``out_dir`` set, and optionally ``gui``,
    ``animate``, ``echo`` (print the steps as they happen), ``inference_limit``,
    ``memory_limit`` and ``cpu_limit``, the caps: see :mod:`reasoner.batch.caps`);
    ``sc`` is the scenario it describes, as loaded here (for a result written
    here). The child is forked from this process (:func:`reasoner.batch.pool.fork_context`)
    and prints on this process's terminal; it runs :func:`~reasoner.run.runner.run_scenario`, whose
    wall-clock and inference limits abort the run inside the engine. If the child
    is still there ``hard_timeout`` seconds after it started (default: the wall
    limit plus :data:`reasoner.batch.caps.HARD_TIMEOUT_GRACE`), for instance in a
    strategy's cleanup handler that loops, or in a Python primitive busy for
    minutes, it is killed; then, or when it died without a result (a crash, a
    halt that escaped the engine's guard, a cap it reached where it could not
    write its result), this process writes ``result.json`` (outcome ``timeout``
    or ``error``, the reason saying what happened: ``memory_limit(2.0 GB)`` for
    a cap) and a ``trace.txt`` that says the trace was lost.

    Bad input found by the child before the robot moves raises a
    :class:`~planning.errors.TacnavError` here with the child's message.
    """
    wall = float(spec.get("wall_limit") or DEFAULT_LIMITS.wall)
    hard = wall + HARD_TIMEOUT_GRACE if hard_timeout is None else float(hard_timeout)
    out = Path(spec["out_dir"])
    spec = dict(spec, input_errors=True)
    spec.setdefault("run_id", f"{sc.name}-{sc.seed}")
    started = time.time_ns()
    wall0 = time.perf_counter()
    for stream in (sys.stdout, sys.stderr):
        stream.flush()  # a forked child must not print what this process had buffered
    result = run_isolated(spec, hard, context=fork_context(), log=False)
    if result.get("input_error"):
        raise TacnavError(result["input_error"])
    if result.get("sim_time") is not None:  # the run's own result
        result["out_dir"] = str(out)
        return result
    killed = result["outcome"] == "timeout" and "(hard timeout)" in result["reason"]
    if killed:
        reason = (f"killed {hard:g} s into the run: it did not stop at its wall-clock limit "
                  f"of {wall:g} s (hard timeout)")
    elif result["reason"].startswith("worker process "):  # it died: a crash, an escaped halt
        how = result["reason"].removeprefix("worker process ")
        reason = "the run's process " + ("was " if how.startswith("killed") else "") + how
    else:  # an exception in the run's process, after the checks of its input
        reason = result["reason"]
    own = out / "result.json"
    try:
        fresh = own.stat().st_mtime_ns >= started
    except OSError:
        fresh = False
    if fresh:  # it ended after writing its result (e.g. while drawing the pictures): the result stands
        kept = json.loads(own.read_text())
        try:
            kept["trace_text"] = (out / "trace.txt").read_text().rstrip("\n")
        except OSError:
            kept["trace_text"] = ""
        kept["out_dir"] = str(out)
        kept["note"] = f"after it wrote result.json: {reason}"
        return kept
    data = {
        "scenario": sc.name, "strategy": sc.strategy.name, "seed": sc.seed, "outcome": result["outcome"],
        "reason": reason, "reason_term": None, "goal": sc.goal, "goal_node": sc.goal_node, "final_node": None,
        "goal_distance": None, "stops": None, "entry": sc.entry, "args": list(sc.args), "sim_time": None,
        "wall_time": round(time.perf_counter() - wall0, 3), "distance": None, "replans": None,
        "planner_calls": None, "navigations": None, "failures": [], "history": [], "navlevel": sc.navlevel, "planned_paths": [],
        "inaccessible_arcs": [], "blocked_transits": [], "revisions": [],
    }
    if cap_kind(reason) and result.get("trace_text", "").startswith("(no trace: "):
        trace_text = result["trace_text"]  # the cap's own account: its process could not start, or died
    else:
        trace_text = f"(no trace: {reason}; the trace was in the run's process)"
        if not killed and result.get("trace_text"):
            trace_text += "\n" + result["trace_text"]
    out.mkdir(parents=True, exist_ok=True)
    own.write_text(json.dumps(data, indent=2) + "\n")
    (out / "trace.txt").write_text(trace_text + "\n")
    return dict(data, trace_text=trace_text, out_dir=str(out))

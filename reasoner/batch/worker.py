"""The process that makes one run of a batch: ``python -m reasoner.batch.worker``.

It reads a run specification (JSON, see :class:`reasoner.batch.plan.RunSpec`) on
standard input, builds the scenario with
:func:`reasoner.run.scenario.scenario_from_dict`, calls
:func:`reasoner.run.runner.run_scenario` and writes the result dict, trace text
included, to ``spec["result_path"]`` (atomically: a reader sees the whole file
or none). Any exception becomes a result with outcome ``error`` and the
exception as its reason. A process that dies without writing its result (a
crash, ``halt/0`` in a strategy, a kill) is recorded as such by the parent
(:mod:`reasoner.batch.pool`).

One process per run: pyswip holds one Prolog engine per process, and nothing a
run does (asserted clauses, flags, pybullet clients) can reach the next run. A
process forked from the warm fork server (:mod:`reasoner.batch.warm`) starts
with a copy of that server's fresh engine; any other starts its own. The
process first caps its own memory and CPU time (``spec["caps"]``, see
:mod:`reasoner.batch.caps`), so that a run that explodes is that run's error.
The process asks Linux to kill it when its parent dies, so killing a batch does
not leave runs going on behind it.
"""

from __future__ import annotations

import ctypes
import hashlib
import json
import os
import signal
import sys
import traceback
from pathlib import Path

from planning.errors import TacnavError

from reasoner.run.recording import file_sink
from reasoner.run.runner import DEFAULT_LIMITS, Limits, run_scenario
from reasoner.run.scenario import scenario_from_dict

from . import caps

__all__ = ["main", "execute", "arm_engine", "run_child", "error_result", "write_result", "code_version",
           "warm_engine"]

_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent_pid: int | None) -> None:
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):  # not Linux: no parent-death signal
        return
    if parent_pid is not None and os.getppid() != parent_pid:
        os._exit(3)  # the parent died before prctl took effect


def warm_engine() -> bool:
    """Start this process's Prolog engine now, before any run: what the warm fork server does.

    Each run's process forked from it then starts with a copy of that fresh engine
    (:mod:`reasoner.batch.warm`). False, and no engine, when it cannot start here: the
    run processes then start their own.
    """
    try:
        from reasoner.bridge.engine import Engine  # pyswip: only in the warm server, never in the cold one

        # No thread of SWI-Prolog's own may be running when the server forks (its locks would be
        # copied held): the collector's thread, if this SWI-Prolog has one going, is stopped; a run's
        # engine starts it again when it needs it, as a fresh engine does.
        Engine.instance().query_once("set_prolog_gc_thread(stop)")
    except Exception:  # noqa: BLE001 - each run's process then starts its own engine (a cold start)
        return False
    return True


def code_version() -> str:
    """A hash of tacnav's own sources (the .py and .pl files of its packages).

    Stored with every run, so that a summary can warn when a directory mixes runs
    made by different versions of the code (a batch resumed after an edit), and
    used to restart a fork server whose preloaded modules are out of date.
    """
    root = Path(__file__).resolve().parents[2]
    h = hashlib.sha256()
    for pkg in ("planning", "navlevel", "reasoner", "strategies"):
        for f in sorted((root / pkg).rglob("*")):
            if f.suffix in (".py", ".pl") and f.is_file():
                h.update(str(f.relative_to(root)).encode())
                h.update(f.read_bytes())
    return h.hexdigest()[:12]


def error_result(spec: dict, outcome: str, reason: str, trace: str = "") -> dict:
    """A result dict for a run that produced none of its own (error or killed)."""
    data = spec.get("data") or {}
    return {
        "scenario": spec.get("scenario"),
        "strategy": Path(spec["strategy"]).name if spec.get("strategy") else data.get("strategy"),
        "seed": spec.get("seed"),
        "outcome": outcome,
        "reason": reason,
        "goal": data.get("goal"),
        "goal_node": None,
        "final_node": None,
        "sim_time": None,
        "wall_time": None,
        "distance": None,
        "replans": None,
        "navigations": None,
        "failures": [],
        "history": [],
        "navlevel": data.get("navlevel"),
        "planned_paths": [],
        "trace_text": trace,
    }


def write_result(path, result: dict) -> None:
    """Write ``result`` as JSON to ``path`` atomically."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(result, default=str))
    os.replace(tmp, path)


def arm_engine(engine, wanted: dict) -> None:
    """Make the run's Prolog engine keep to its caps, ``wanted`` (``spec["caps"]``).

    The stacks (``stack_limit``) get at most half of the address space left under
    the memory cap (never more than they had); ``tacnav_memory_cap`` tells the
    engine's exception hook (``reasoner/prolog/tactics.pl``) to abort the run on a
    resource error; SIGXCPU aborts it too (``on_signal/3``).
    """
    from reasoner.bridge.terms import quote_atom  # pyswip: in the run's own process only

    mem, cpu = wanted.get("memory"), wanted.get("cpu")
    if mem:
        limit = int(engine.query_once("current_prolog_flag(stack_limit, L)")["L"])
        share = max(16 << 20, (mem - caps.address_space()) // 2)
        sized = share < limit
        if sized:
            engine.query_once(f"set_prolog_flag(stack_limit, {share})")
        reason = quote_atom(caps.memory_reason(mem))
        engine.query_once(f"nb_setval(tacnav_memory_cap, cap({reason}, {str(sized).lower()}))")
    if cpu:
        engine.query_once(f"nb_setval(tacnav_cpu_cap, {quote_atom(caps.cpu_reason(cpu))}), "
                          "on_signal(xcpu, _, tactic_runs:cpu_cap_reached)")


def _scenario(spec: dict):
    """The run's scenario, and its engine armed with its caps: what a run does before its robot moves."""
    sc = scenario_from_dict(
        spec["data"], source=spec["source"], base_dir=spec["base_dir"], path=spec.get("path"),
    )
    if spec.get("caps"):
        from reasoner.bridge.engine import Engine  # pyswip: never in the cold fork server, which preloads this module

        arm_engine(Engine.instance(), spec["caps"])
    return sc


def prepare(spec: dict) -> tuple:
    """The first part of a run: its caps set (:func:`reasoner.batch.caps.apply`), its scenario
    built, its engine armed; ``(scenario, None)``, or ``(None, exception)`` for :func:`execute`
    to record. A run process made ahead of its turn does this while it waits (:func:`run_child`)."""
    try:
        caps.apply(spec.get("caps") or {})
        return _scenario(spec), None
    except BaseException as exc:  # noqa: BLE001 - recorded as the run's result by execute
        return None, exc


def _run(spec: dict, sc=None) -> dict:
    if sc is None:
        sc = _scenario(spec)
    limits = Limits(
        inferences=int(spec.get("inference_limit") or DEFAULT_LIMITS.inferences),
        wall=float(spec.get("wall_limit") or DEFAULT_LIMITS.wall),
    )
    result = run_scenario(
        sc,
        strategy=spec.get("strategy"),
        seed=spec.get("seed"),
        out_dir=spec["out_dir"],
        sandbox=bool(spec.get("sandbox")),
        limits=limits,
        pictures=bool(spec.get("pictures")),
        gui=bool(spec.get("gui")),
        animate=bool(spec.get("animate")),
        plans=spec.get("plans") or "auto",
        echo=_echo if spec.get("echo") else None,
        experience=spec.get("experience"),
        emit=file_sink(spec["live"]) if spec.get("live") else None,  # tacnav run --view
    )
    result.pop("out_dir", None)
    return result


def _echo(line: str) -> None:
    print(line, flush=True)


def execute(spec: dict, prepared: tuple | None = None) -> None:
    """Make the run of ``spec`` and write its result file (an error result if it raises).

    First the run's process sets its caps, ``spec["caps"]`` (:func:`reasoner.batch.caps.apply`,
    resolved by the process that started it): a run that reaches one ends as
    ``error``, the cap as its reason (``memory_limit(2.0 GB)``, ``cpu_limit(30 s)``).

    With ``spec["input_errors"]`` (``tacnav run``, ``tacnav replay``), bad input found
    before the robot moves (a :class:`~planning.errors.TacnavError` from
    :func:`~reasoner.run.runner.run_scenario`) also puts its message in the result's
    ``input_error``, for the command to report as bad input.

    ``prepared`` is what :func:`prepare` gave, when the process did that first.
    """
    limits = spec.get("caps") or {}
    sc, failed = prepare(spec) if prepared is None else prepared
    try:
        if failed is not None:
            raise failed
        result = _run(spec, sc)
    except caps.CapExceeded as exc:  # over its memory cap before it starts: no run
        result = error_result(spec, "error", exc.reason, f"(no trace: {exc.detail})")
    except BaseException as exc:  # noqa: BLE001 - every failure of a run is recorded, never lost
        kind = type(exc).__name__
        reason = f"{kind}: {exc}" if str(exc) else kind
        if isinstance(exc, MemoryError) and limits.get("memory"):
            reason = caps.memory_reason(limits["memory"])
        result = error_result(spec, "error", reason, traceback.format_exc())
        if spec.get("input_errors") and isinstance(exc, TacnavError):
            result["input_error"] = str(exc)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()  # before the result: once it is there, the process has nothing left to say
        except (OSError, ValueError):
            pass
    try:
        write_result(spec["result_path"], result)
    except MemoryError:  # the parent tells the memory cap from this status
        os._exit(caps.EXIT_MEMORY)


def main() -> int:
    """``python -m reasoner.batch.worker``: run the spec read on stdin."""
    spec = json.loads(sys.stdin.read())
    _die_with_parent(spec.get("parent_pid"))
    execute(spec)
    return 0


def run_child(spec: dict, ready=None, go=None) -> None:
    """The body of a run process forked by the batch's fork server (see :mod:`reasoner.batch.warm`
    and :mod:`reasoner.batch.preload`),
    or by ``tacnav run``/``replay`` (:func:`reasoner.batch.supervised.run_supervised`).

    Like :func:`main`, but the process starts with the heavy modules already imported:
    it leaves the parent's session (so a Ctrl-C on the terminal reaches only the
    parent, which kills its runs), sends its output to the run's log (when the spec
    names one), and dies with its parent. ``ready``, a ``multiprocessing`` connection,
    is told once the result file is written, so that the parent can take the result
    and start the next run while this process exits. With ``go``, another connection,
    the process is made ahead of its run's turn: it does :func:`prepare` and waits
    until ``go`` says that its turn has come (and exits if the parent goes away first).
    """
    os.setsid()
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    os.environ.setdefault("MPLBACKEND", "Agg")  # no display needed for trajectory.png
    if spec.get("log_path"):  # else the output stays where the parent's goes (tacnav run)
        fd = os.open(spec["log_path"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
    elif spec.get("stderr_fd") is not None:  # standard error through the parent, which keeps its end
        os.dup2(spec["stderr_fd"], 2)
        os.close(spec["stderr_fd"])
    _die_with_parent(None)
    if go is None:
        execute(spec)
    else:
        prepared = prepare(spec)
        try:
            go.recv_bytes()
        except (EOFError, OSError):  # the batch went away, or gave this run up, before its turn
            os._exit(0)
        go.close()
        execute(spec, prepared)
    if ready is not None:
        try:
            ready.send_bytes(b"done")
            ready.close()
        except OSError:  # the parent is gone, or stopped listening: it waits for the exit instead
            pass


if __name__ == "__main__":
    sys.exit(main())

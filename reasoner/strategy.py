"""Strategy files: load and vet them before anything runs, then run an entry point under limits.

A strategy file is a Prolog file (module-less, or a module) that declares its
entry points with the directive ``:- strategy(Name/Arity, "Doc").`` and uses the
primitives of :mod:`reasoner.foreign` and the tacticals of ``reasoner/tactics.pl``.

:func:`load_strategy` loads a file into the embedded engine and reports, with
``file:line``, every syntax error, every error in a directive, every declared
entry point that is not defined and every call to an undefined predicate (the
primitives, the tacticals and library predicates count as defined). With
``sandbox=True`` the file is loaded with SWI-Prolog's ``library(sandbox)``
(directives are vetted as they are loaded) and every entry point is vetted
with ``safe_goal/1``: a strategy that can reach ``shell/1``, file or network
I/O, an ``assert`` on another module or a meta-call it cannot resolve is
refused, naming the offending goal.

:func:`run_entry` runs one entry goal as the root tactic of a fresh trace, under
an inference limit, a wall-clock limit and a simulated-time limit, and returns
an :class:`Outcome`. Outcomes:

``success``  the goal succeeded;
``failure``  the goal failed; ``reason`` is its failure reason (e.g. ``no_path(a, b)``);
``timeout``  a limit was exceeded; the trace holds what ran until then;
``error``    a Prolog error (e.g. an unknown node); ``reason`` is its one-line message.

Loading into module ``user`` (the default) is *exclusive*: the strategy files
loaded before into the same module are unloaded first, so that no predicate of
an earlier strategy lingers and hides an undefined call.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from planning.errors import TacnavError

from .display import TraceNode, nodes_from_rows

__all__ = [
    "OUTCOMES",
    "Problem",
    "StrategyInfo",
    "StrategyError",
    "Outcome",
    "vet_strategy",
    "load_strategy",
    "run_entry",
    "read_trace",
]

#: the outcomes of a run, in the order of :func:`run_entry`'s documentation
OUTCOMES = ("success", "failure", "timeout", "error")


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a strategy file: ``kind`` is ``error`` or ``warning``."""

    kind: str
    file: str
    line: int
    message: str

    def __str__(self):
        return f"{self.file}:{self.line}: {self.kind}: {self.message}"


@dataclass(frozen=True)
class StrategyInfo:
    """A loaded strategy file: its entry points (``"name/arity"`` -> doc) and its warnings."""

    path: Path
    entries: dict[str, str]
    warnings: tuple[Problem, ...] = ()
    module: str = "user"
    lines: dict[str, int] = field(default_factory=dict)


class StrategyError(TacnavError):
    """A strategy file that cannot be run; ``problems`` lists each error with file:line."""

    kind = "strategy"

    def __init__(self, message: str, problems: tuple[Problem, ...] = ()):
        self.problems = tuple(problems)
        super().__init__(message)


@dataclass(frozen=True)
class Outcome:
    """How a run of an entry point ended (see the module doc), with its trace."""

    outcome: str
    reason: str
    trace: list[TraceNode]

    def __post_init__(self):
        if self.outcome not in OUTCOMES:
            raise ValueError(f"unknown outcome {self.outcome!r} (known: {', '.join(OUTCOMES)})")


def _pl_atom(text: str) -> str:
    return "'" + str(text).replace("\\", "\\\\").replace("'", "\\'") + "'"


def _pl_string(text: str) -> str:
    body = str(text).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{body}"'


def vet_strategy(engine, path, *, sandbox: bool = False, module: str = "user",
                 exclusive: bool = True) -> tuple[StrategyInfo, list[Problem]]:
    """Load and vet a strategy file; return its info and every problem found (never raises for the file's faults).

    Parameters
    ----------
    engine : reasoner.engine.Engine
    path : str or Path
        The strategy file.
    sandbox : bool
        Load with ``library(sandbox)`` and vet every entry point with ``safe_goal/1``.
    module : str
        The module a module-less file is loaded into.
    exclusive : bool
        Unload the strategy files loaded before into ``module``.

    Returns
    -------
    (StrategyInfo, list of Problem)
        Problems (errors and warnings) in file order.
    """
    p = Path(path)
    if not p.is_file():
        return (StrategyInfo(p, {}, (), module),
                [Problem("error", str(p), 0, f"no such strategy file: {p}")])
    opts = f"[sandbox({'true' if sandbox else 'false'}), module({_pl_atom(module)}), " \
           f"exclusive({'true' if exclusive else 'false'})]"
    goal = (
        f"tactics:load_strategy({_pl_atom(p.resolve())}, {opts}, Es, Ps), "
        "findall([N, A, D, L], member(entry(N/A, D, L), Es), Entries), "
        "findall([K, F, L2, T], member(problem(K, F, L2, T), Ps), Problems)"
    )
    res = engine.query_once(goal)
    entries, lines = {}, {}
    for name, arity, doc, line in res["Entries"]:
        key = f"{name}/{arity}"
        entries[key] = str(doc)
        lines[key] = int(line)
    problems = [Problem(str(k), str(f), int(ln), str(t)) for k, f, ln, t in res["Problems"]]
    if not entries and not any(pr.kind == "error" for pr in problems):
        problems.append(Problem("error", str(p.resolve()), 0,
                                'no entry point declared (add :- strategy(Name/Arity, "Doc").)'))
    warnings = tuple(pr for pr in problems if pr.kind == "warning")
    return StrategyInfo(p, entries, warnings, module, lines), problems


def load_strategy(engine, path, sandbox: bool = False, *, module: str = "user",
                  exclusive: bool = True) -> StrategyInfo:
    """Load and vet a strategy file; raise :class:`StrategyError` listing every error with file:line.

    Examples
    --------
    >>> from reasoner.engine import Engine                        # doctest: +SKIP
    >>> info = load_strategy(Engine.instance(), "strategies/reactive.pl")   # doctest: +SKIP
    >>> sorted(info.entries)                                      # doctest: +SKIP
    ['navigate_to/1']
    """
    info, problems = vet_strategy(engine, path, sandbox=sandbox, module=module, exclusive=exclusive)
    errors = [pr for pr in problems if pr.kind == "error"]
    if errors:
        raise StrategyError("\n".join(str(e) for e in errors), tuple(errors))
    return info


# -- the simulated clock of a run ----------------------------------------------------------

_CLOCK: dict = {"fn": None, "registered": False}


def _clock_callback(t0, arity, control):
    fn = _CLOCK["fn"]
    if fn is None:
        return 0
    try:
        value = float(fn())
    except BaseException:  # noqa: BLE001 - a broken clock counts as no clock
        return 0
    from .convert import unify_number

    return unify_number(t0, value)


def _install_clock(engine) -> None:
    """Register ``'$tacnav_run_clock'/1`` (the clock of the current run) ahead of the engine's own hook."""
    if _CLOCK["registered"]:
        return
    from .engine import PL_FA_VARARGS, _VARARGS, _register

    cb = _VARARGS(_clock_callback)
    _CLOCK["cb"] = cb
    if not _register(b"user", b"$tacnav_run_clock", 1, ctypes.cast(cb, ctypes.c_void_p), PL_FA_VARARGS):
        raise RuntimeError("could not register '$tacnav_run_clock'/1")  # pragma: no cover
    engine.query_once("asserta((tacnav:sim_time(T) :- user:'$tacnav_run_clock'(T)))")
    _CLOCK["registered"] = True


def _limit(value) -> str:
    return "infinite" if value is None else repr(value)


def run_entry(engine, entry_goal_text: str, *, inference_limit: int | None = None,
              wall_limit: float | None = None, sim_time_limit: float | None = None,
              sim_clock: Callable[[], float] | None = None, module: str = "user") -> Outcome:
    """Run an entry goal (text, e.g. ``"navigate_to(printer_room)"``) under limits; never raises for the strategy's faults.

    Parameters
    ----------
    engine : reasoner.engine.Engine
    entry_goal_text : str
        The goal, read in ``module``.
    inference_limit : int, optional
        At most this many Prolog inferences (``call_with_inference_limit/3``).
    wall_limit : float, optional
        At most this many wall-clock seconds (``call_with_time_limit/2``). A
        busy Python primitive is not interrupted: the limit fires when it returns.
    sim_time_limit : float, optional
        At most this many simulated seconds from the start of the run, checked
        at every tactic application.
    sim_clock : callable, optional
        The simulated clock (seconds); without it the engine's hook
        (``tacnav:sim_time/1``, the navigation level's clock) is used.
    module : str
        The module the goal runs in.

    Returns
    -------
    Outcome
    """
    if inference_limit is not None and (not isinstance(inference_limit, int) or inference_limit <= 0):
        raise ValueError(f"inference_limit must be a positive integer, not {inference_limit!r}")
    for name, v in (("wall_limit", wall_limit), ("sim_time_limit", sim_time_limit)):
        if v is not None and not (isinstance(v, (int, float)) and v > 0):
            raise ValueError(f"{name} must be a positive number of seconds, not {v!r}")
    if sim_clock is not None:
        _install_clock(engine)
    opts = (f"[inference_limit({_limit(inference_limit)}), wall_limit({_limit(wall_limit and float(wall_limit))}), "
            f"sim_time_limit({_limit(sim_time_limit and float(sim_time_limit))})]")
    goal = f"tactics:run_entry_text({_pl_string(entry_goal_text)}, {_pl_atom(module)}, {opts}, O, R)"
    _CLOCK["fn"] = sim_clock
    try:
        res = engine.query_once(goal)
    finally:
        _CLOCK["fn"] = None
    return Outcome(str(res["O"]), str(res["R"]), read_trace(engine))


def read_trace(engine) -> list[TraceNode]:
    """The execution trace of the last run (or of the tactics applied since :func:`trace_reset`), in start order."""
    rows = engine.query_all("tactics:trace_record(Id, Parent, Name, Args, Outcome, Reason, S0, S1, W0, W1)")
    return nodes_from_rows(rows)

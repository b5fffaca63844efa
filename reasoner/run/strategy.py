"""Strategy files: load and vet them before anything runs, then run an entry point under limits.

A strategy file is a Prolog file (module-less, or a module) that declares its
entry points with the directive ``:- strategy(Name/Arity, "Doc").`` and uses the
primitives of :mod:`reasoner.primitives` and the tacticals of ``reasoner/prolog/tactics.pl``.

:func:`load_strategy` loads a file into the embedded engine and reports, with
``file:line``, every syntax error, every error in a directive, every declared
entry point that is not defined and every call to an undefined predicate (the
primitives, the tacticals and library predicates count as defined). With
``sandbox=True`` the file is untrusted: it is loaded with SWI-Prolog's
``library(sandbox)`` (directives are vetted as they are loaded) into a module
the loader creates fresh, as SWI-Prolog's pengines do, every term of the file
is vetted where it would land, and every entry point is vetted with
``safe_goal/1``: a strategy that can reach ``shell/1``, file or network I/O,
an ``assert`` on another module or a meta-call it cannot resolve is refused,
naming the offending goal; so is, with its file:line, a ``module/2``
declaration naming a module that exists (``tacnav``, ``prolog``, ``user``,
a library module, ...), a clause or a declaration (``dynamic``,
``multifile``, ...) for a predicate of another module (``tacnav:sim_time(_)
:- ...``, however deeply qualified, DCG and SSU rules alike), an expansion
rule (``term_expansion/2``, ``goal_expansion/2``), ``expects_dialect/1`` and
an unsafe ``:- if(Cond)`` condition. A ``module/2`` declaration naming a new
module is ignored: the file is loaded into the fresh module all the same
(the operators it exports are declared there). See ``strategy_loader:load_strategy/4`` (``reasoner/prolog/loader.pl``).

:func:`run_entry` runs one entry goal as the root tactic of a fresh trace, under
an inference limit, a wall-clock limit and a simulated-time limit, and returns
an :class:`Outcome`. Outcomes:

``success``  the goal succeeded;
``failure``  the goal failed; ``reason`` is its failure reason (e.g. ``no_path(a, b)``);
``timeout``  a limit was exceeded; the trace holds what ran until then;
``error``    a Prolog error (e.g. an unknown node); ``reason`` is its one-line message.

Trusted module-less files are loaded into module ``user`` (a trusted file may
be a module file, but may not declare module ``user`` or ``system``). A
sandboxed file is loaded into a fresh module, ``tacnav_sandbox`` (or
``tacnav_sandbox_N`` while earlier sandboxed strategies are still loaded),
destroyed and made again for each load, so that it cannot define hooks of
``user`` such as ``message_hook/3`` nor find anything an earlier file left;
:func:`run_entry` runs a declared entry point in the module that declared it.
Loading is additive, like ``consult/1``; with ``exclusive=True`` the strategy
files loaded before into the same module (for a sandboxed file: every
sandboxed strategy) are unloaded first, so that no predicate of an earlier
strategy lingers and hides an undefined call (``tacnav check`` vets each file
that way).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from planning.errors import StrategyError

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


@dataclass(frozen=True)
class Outcome:
    """How a run of an entry point ended (see the module doc), with its trace."""

    outcome: str
    reason: str
    trace: list[TraceNode]
    #: the reason as a structured term, ``{"functor": ..., "args": [...]}`` (None after a success)
    reason_term: dict | None = None

    def __post_init__(self):
        if self.outcome not in OUTCOMES:
            raise ValueError(f"unknown outcome {self.outcome!r} (known: {', '.join(OUTCOMES)})")


def _text(value, default) -> str:
    """A Prolog answer as text; an unbound one (``None``) is ``default``."""
    return str(default) if value is None else str(value)


def vet_strategy(engine, path, *, sandbox: bool = False, module: str | None = None,
                 exclusive: bool = False) -> tuple[StrategyInfo, list[Problem]]:
    """Load and vet a strategy file; return its info and every problem found (never raises for the file's faults).

    Parameters
    ----------
    engine : reasoner.bridge.engine.Engine
    path : str or Path
        The strategy file.
    sandbox : bool
        The file is untrusted: load it with ``library(sandbox)`` into a fresh
        module of the loader's choosing, vet every term where it would land
        and every entry point with ``safe_goal/1`` (see the module doc).
    module : str, optional
        The module a trusted module-less file is loaded into (default
        ``user``). Not with ``sandbox=True``: a sandboxed file always gets a
        fresh module (``StrategyInfo.module`` names it). :func:`run_entry`
        finds a declared entry point in its module.
    exclusive : bool
        First unload the strategy files loaded before into the same module
        (with ``sandbox=True``: every sandboxed strategy).

    Returns
    -------
    (StrategyInfo, list of Problem)
        Problems (errors and warnings) in file order.
    """
    if sandbox and module is not None:
        raise ValueError("a sandboxed strategy is loaded into a fresh module of its own: do not pass module")
    p = Path(path)
    if not p.is_file():
        return (StrategyInfo(p, {}, (), module or "user"),
                [Problem("error", str(p), 0, f"no such strategy file: {p}")])
    from reasoner.bridge.terms import quote_atom  # pyswip: not in the batch's fork server

    opts = [f"sandbox({'true' if sandbox else 'false'})", f"exclusive({'true' if exclusive else 'false'})"]
    if module is not None:
        opts.append(f"module({quote_atom(str(module))})")
    file = quote_atom(str(p.resolve()))
    goal = (
        f"strategy_loader:load_strategy({file}, [{', '.join(opts)}], Es, Ps), "
        "findall([N, A, D, L], member(entry(N/A, D, L), Es), Entries), "
        "findall([K, F, L2, T], member(problem(K, F, L2, T), Ps), Problems), "
        f"strategy_loader:loaded_strategy({file}, Module)"
    )
    res = engine.query_once(goal)
    module = str(res["Module"])
    entries, lines = {}, {}
    for name, arity, doc, line in res["Entries"]:
        key = f"{name}/{arity}"
        entries[key] = str(doc)
        lines[key] = int(line)
    problems = [Problem(str(k), _text(f, p.resolve()), ln if isinstance(ln, int) else 0, str(t))
                for k, f, ln, t in res["Problems"]]
    if not entries and not any(pr.kind == "error" for pr in problems):
        problems.append(Problem("error", str(p.resolve()), 0,
                                'no entry point declared (add :- strategy(Name/Arity, "Doc").)'))
    warnings = tuple(pr for pr in problems if pr.kind == "warning")
    return StrategyInfo(p, entries, warnings, module, lines), problems


def load_strategy(engine, path, sandbox: bool = False, *, module: str | None = None,
                  exclusive: bool = False) -> StrategyInfo:
    """Load and vet a strategy file; raise :class:`StrategyError` listing every error with file:line.

    The parameters are :func:`vet_strategy`'s.

    Examples
    --------
    >>> from reasoner.bridge.engine import Engine
    >>> info = load_strategy(Engine.instance(), "strategies/reactive.pl")
    >>> sorted(info.entries)
    ['navigate_to/1']
    """
    info, problems = vet_strategy(engine, path, sandbox=sandbox, module=module, exclusive=exclusive)
    errors = [pr for pr in problems if pr.kind == "error"]
    if errors:
        raise StrategyError("\n".join(str(e) for e in errors), tuple(errors))
    return info


#: the exception term (``writeq`` text) of an abort: what a limit of :func:`run_entry` uses
ABORTED = "'$aborted'"


def _limit(value) -> str:
    return "infinite" if value is None else repr(value)


def run_entry(engine, entry_goal_text: str, *, inference_limit: int | None = None,
              wall_limit: float | None = None, sim_time_limit: float | None = None,
              sim_clock: Callable[[], float] | None = None, module: str = "user") -> Outcome:
    """Run an entry goal (text, e.g. ``"navigate_to(printer_room)"``) under limits; never raises for the strategy's faults.

    Parameters
    ----------
    engine : reasoner.bridge.engine.Engine
    entry_goal_text : str
        The goal, read in ``module``.
    inference_limit : int, optional
        At most this many Prolog inferences (``call_with_inference_limit/3``,
        whose exception is turned into an abort that the strategy cannot catch).
    wall_limit : float, optional
        At most this many wall-clock seconds: an alarm aborts the run, and no
        ``catch/3`` of the strategy can keep the abort. A busy Python primitive
        is not interrupted: the abort comes when it returns (the navigation
        level's waits stop at the deadline themselves, see
        :mod:`reasoner.run.runner`).
    sim_time_limit : float, optional
        At most this many simulated seconds from the start of the run, checked
        at every tactic application.
    sim_clock : callable, optional
        The simulated clock (seconds) of this run: the context's ``clock``
        while the run lasts (:meth:`reasoner.primitives.context.Context.sim_time`,
        which ``query_time/1`` and the trace's clock read); without it, the
        navigation level's clock.
    module : str
        The module the goal is read and run in; a goal for ``user`` that is an
        entry point declared by a loaded strategy runs in that strategy's module.

    Returns
    -------
    Outcome
    """
    if inference_limit is not None and (not isinstance(inference_limit, int) or inference_limit <= 0):
        raise ValueError(f"inference_limit must be a positive integer, not {inference_limit!r}")
    for name, v in (("wall_limit", wall_limit), ("sim_time_limit", sim_time_limit)):
        if v is not None and not (isinstance(v, (int, float)) and v > 0):
            raise ValueError(f"{name} must be a positive number of seconds, not {v!r}")
    from reasoner.bridge.engine import PrologError
    from reasoner.bridge.terms import quote_atom, quote_string

    opts = (f"[inference_limit({_limit(inference_limit)}), wall_limit({_limit(wall_limit and float(wall_limit))}), "
            f"sim_time_limit({_limit(sim_time_limit and float(sim_time_limit))})]")
    goal = f"tactic_runs:run_entry_text({quote_string(str(entry_goal_text))}, {quote_atom(str(module))}, {opts}, O, R)"
    ctx = engine.context
    saved, ctx.clock = ctx.clock, sim_clock
    try:
        try:
            res = engine.query_once(goal, debug=True)  # prolog_exception_hook/4 turns the inference limit into an abort
        except PrologError as exc:
            if exc.term != ABORTED:
                raise
            # a limit (or a halt) aborted the run: catch/3 in the strategy cannot keep an abort
            res = engine.query_once("tactic_runs:run_aborted(O, R)")
    finally:
        ctx.clock = saved
    term = json.loads(str(engine.query_once("tactic_runs:last_reason_json(J)")["J"]))
    return Outcome(str(res["O"]), str(res["R"]), read_trace(engine), term)


def read_trace(engine) -> list[TraceNode]:
    """The execution trace of the last run (or of the tactics applied since ``trace_reset/0``), in start order.

    The nodes the trace kept (``trace_bounds/3`` in ``reasoner/prolog/trace.pl``: the
    first and the last ones of a long run, and their ancestors), as one list
    read in one round trip: a gap in the ids is a run of nodes left out.
    """
    fields = "Id, Parent, Name, Args, Outcome, Reason, S0, S1, W0, W1"
    res = engine.query_once(f"findall([{fields}], tactic_trace:trace_record({fields}), Rows)")   # one round trip
    return nodes_from_rows(res["Rows"])

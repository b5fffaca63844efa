"""The ONE registry of foreign predicates: every primitive a strategy can call.

Each :class:`Primitive` names the Prolog predicate (the paper's vocabulary in
snake_case), its parameters with their modes and types, the Python function that
implements it, its determinism, a one-line doc and a category (``map``,
``planner``, ``transform``, ``command``, ``query``). A primitive is declared
where its Python function is, with the :func:`primitive` decorator, in one of
the modules of this package (:mod:`~reasoner.primitives.map`,
:mod:`~reasoner.primitives.planners`, :mod:`~reasoner.primitives.transforms`,
:mod:`~reasoner.primitives.navigation`); importing :mod:`reasoner.primitives`
fills :data:`PRIMITIVES`. The bridge (:mod:`reasoner.bridge.engine`) registers
every entry; ``tacnav primitives``, ``help/1``, the PlDoc headers of
``reasoner/prolog/primitives.pl`` and the table of ``docs/strategies.md`` are
generated from the same table (:mod:`reasoner.bridge.docs`).

Parameters are written ``"+From:node, +To:node, -Path:path"``: a mode (``+``
input, ``-`` output), a name, a type. The types (what an argument must be, how
it is read and built) are :mod:`reasoner.bridge.types`' table, which checks
every entry of this registry when the bridge is imported.

Implementation functions take the :class:`~reasoner.primitives.context.Context`
first, then the input arguments in order, and return the output (a tuple when
there are several); a ``semidet`` predicate without outputs returns a bool, and
any ``semidet`` predicate returns :data:`FAIL` to fail. Planners fail (semidet)
when no accessible path exists, and log it; every other Python error becomes a
Prolog error term, by the error hierarchy of :mod:`planning.errors` (see
:mod:`reasoner.bridge.errors`): an :class:`~planning.errors.InvalidValue` is a
``domain_error`` (on the input it is about when it does not name its own
culprit), a :class:`~planning.errors.NavigationError` a ``tacnav_error(navigation,
Msg)``, an exception outside the hierarchy (a bug) a ``tacnav_error(internal, Msg)``.

Nothing here (nor anywhere in this package) talks to SWI-Prolog: the
primitives are plain Python over a map and a navigation interface.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable

from planning.errors import InvalidValue

__all__ = [
    "CATEGORIES",
    "ENGINE",
    "FAIL",
    "Param",
    "Primitive",
    "PRIMITIVES",
    "BY_KEY",
    "DomainError",
    "Raw",
    "primitive",
    "foreign",
]

#: the categories of the primitives a strategy calls, in the order of the documentation
CATEGORIES = ("map", "planner", "transform", "command", "query")
#: the category of the engine's own foreign predicates (see :func:`foreign`), which are not in the registry
ENGINE = "engine"


class _Fail:
    def __repr__(self):
        return "FAIL"


#: returned by an implementation to make its (semidet) predicate fail
FAIL = _Fail()


class DomainError(InvalidValue):
    """An argument of the right type but outside the accepted set: ``domain_error(Domain, Culprit)``.

    :class:`planning.errors.InvalidValue` with the fields first: ``domain`` is
    Prolog text (``cost_kind``, ``non_empty_list``, ...); ``culprit`` a Python
    value (a ``str`` is an atom, see :func:`reasoner.bridge.terms.value_text`)
    or a :class:`Raw` term text. ``where`` (set by the bridge for an input it
    checked) names the argument.
    """

    def __init__(self, domain: str, culprit, message: str):
        super().__init__(message, domain=domain, culprit=culprit)


@dataclass(frozen=True)
class Param:
    mode: str  # "+" or "-"
    name: str
    type: str

    def __post_init__(self):
        if self.mode not in ("+", "-"):
            raise ValueError(f"bad parameter {self}")


@dataclass(frozen=True)
class Primitive:
    """One foreign predicate."""

    name: str
    params: tuple[Param, ...]
    fn: Callable
    det: str  # "det" or "semidet"
    doc: str
    category: str
    #: what its inputs' errors are when they cannot be told from their types (see reasoner.bridge.docs)
    errors: tuple[str, ...] | None = None

    @property
    def arity(self) -> int:
        return len(self.params)

    @property
    def key(self) -> str:
        """``name/arity``."""
        return f"{self.name}/{self.arity}"

    @property
    def head(self) -> str:
        """The PlDoc head: ``shortest_path(+From, +To, -Path)``."""
        if not self.params:
            return self.name
        return f"{self.name}({', '.join(p.mode + p.name for p in self.params)})"

    @property
    def modes(self) -> str:
        return ", ".join(p.mode + p.name for p in self.params)

    @property
    def inputs(self) -> tuple[int, ...]:
        return tuple(i for i, p in enumerate(self.params) if p.mode == "+")

    @property
    def outputs(self) -> tuple[int, ...]:
        return tuple(i for i, p in enumerate(self.params) if p.mode == "-")


def _params(spec: str) -> tuple[Param, ...]:
    """``"+From:node, -Path:path"`` -> Params."""
    out = []
    for item in filter(None, (s.strip() for s in spec.split(","))):
        m = re.fullmatch(r"([+-])([A-Z]\w*):(\w+)", item)
        if not m:
            raise ValueError(f"bad parameter spec {item!r}")
        out.append(Param(m.group(1), m.group(2), m.group(3)))
    return tuple(out)


PRIMITIVES: list[Primitive] = []
#: the same, by ``name/arity``
BY_KEY: dict[str, Primitive] = {}


def primitive(name: str, spec: str, det: str, category: str, doc: str, *, errors: tuple[str, ...] | None = None):
    """Decorator: register the function as the primitive ``name`` with parameters ``spec``."""
    if det not in ("det", "semidet") or category not in CATEGORIES:
        raise ValueError(f"{name}: bad det {det!r} or category {category!r}")

    def deco(fn):
        prim = Primitive(name, _params(spec), fn, det, doc, category, errors)
        if prim.key in BY_KEY:
            raise ValueError(f"two primitives are registered as {prim.key}")
        PRIMITIVES.append(prim)
        BY_KEY[prim.key] = prim
        return fn

    return deco


#: The engine's own foreign predicates (its plumbing; strategies do not see them), declared here,
#: in one place, with their modes and documentation: name -> (spec, det, doc). The module that owns
#: each body registers it through :func:`foreign`; ``python -m reasoner.bridge.docs`` writes their
#: PlDoc headers into ``reasoner/prolog/primitives.pl``.
ENGINE_PREDICATES = {
    "$tacnav_doc": ("+Name:atom, +Arity:value, -Text:string", "semidet",
                    "help/1: the PlDoc blocks of Name (of that Arity, or of every arity if unbound)."),
    "$tacnav_within_begin": ("+End:number", "det",
                             "within/2 starts: the navigation level's waits stop at End (simulated seconds)."),
    "$tacnav_within_end": ("+TimedOut:atom", "det",
                           "The innermost within/2 ends; after a timeout, a navigation it started is killed."),
    "$tacnav_say": ("+Text:atom", "det", "say/1: one line of the run's story."),
    "$tacnav_trace_event": ("+Event:value", "det", "A trace node opened or closed (a live view of the run)."),
    "$tacnav_shell_cleanup": ("", "det", "Close the shell's simulation (an at_halt/1 hook)."),
    "trace_show": ("", "det", "In the shell: print the trace tree of the last query (its tactic applications)."),
    "trajectory": ("+File:atom", "det",
                   "In the shell: draw the simulated run so far as File (a .png): trajectory, plans, failures."),
}


def foreign(name: str, fn: Callable) -> Primitive:
    """The engine's own foreign predicate ``name`` (declared in :data:`ENGINE_PREDICATES`) with its
    body ``fn``; the engine registers it with :meth:`reasoner.bridge.engine.Engine.register`."""
    try:
        spec, det, doc = ENGINE_PREDICATES[name]
    except KeyError:
        raise ValueError(f"{name}: not an engine predicate declared in ENGINE_PREDICATES") from None
    return Primitive(name, _params(spec), fn, det, doc, ENGINE)


def engine_predicates() -> list[Primitive]:
    """Every declared engine predicate, without a body (for their documentation)."""
    return [foreign(name, None) for name in ENGINE_PREDICATES]


class Raw(str):
    """A value already written as Prolog text (a culprit, an output): parsed, not quoted as an atom."""

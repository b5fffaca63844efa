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
every entry; ``tacnav primitives`` and the reference docs are generated from the
same table; ``reasoner/prolog/primitives.pl`` carries the PlDoc header of each (a
test checks the two agree).

Parameter types say how an argument is read from Prolog (mode ``+``) or built
for it (mode ``-``), and what an input must be; the bridge checks every input
before the implementation runs, with the ISO error a Prolog programmer expects
(``must_be/2``'s): ``instantiation_error`` for an unbound argument, element or
list tail, ``type_error(Type, Culprit)``, ``domain_error(Domain, Culprit)``:

``node``, ``atom``   an atom (a node id, a planner name, ...)
``cost_kind``        an atom among ``geometric``, ``navigation``, ``crowding`` (``domain_error(cost_kind, K)``)
``path``             a non-empty proper list of atoms (``domain_error(non_empty_list, [])``)
``nodes``            a proper list of atoms, possibly empty (waypoints, nodes to avoid)
``paths``            a non-empty list of paths (lists of atoms)
``number``           an integer or a float
``pairs``            a non-empty list of ``Kind-Weight`` pairs (a cost combination), each
                     ``Kind`` a cost kind, each ``Weight`` a finite number >= 0
                     (``domain_error(not_less_than_zero, W)``, ``domain_error(finite_number, W)``)
``kind_or_pairs``    a cost kind or a list of pairs
``options``          a list of ``max_cost_ratio(R)`` / ``max_paths(N)`` terms (``domain_error(planner_option, O)``)
``term``             a ground atom or compound term (read as its text; built from text, or from a
                     tuple ``(name, arg, ...)``)
``timed_terms``      an output list of ``Time-Term`` pairs, built from ``(time, text)`` pairs
``moves``            a list of move terms ``follow_to(N,Kind,Side)`` / ``turn_to(Side)`` (``domain_error(move, M)``)
``value``            any term (read as a Python value); an output built from any Python value

Implementation functions take the :class:`~reasoner.primitives.context.Context`
first, then the input arguments in order, and return the output (a tuple when
there are several); a ``semidet`` predicate without outputs returns a bool, and
any ``semidet`` predicate returns :data:`FAIL` to fail. Planners fail (semidet)
when no accessible path exists, and log it; every other Python error becomes a
Prolog error term (see :func:`reasoner.bridge.engine.error_term_text`): a
``ValueError`` from a map, planner or transform primitive is a ``domain_error``
on its input (see :func:`reasoner.bridge.engine.make_callback`), one from a
command or query a ``tacnav_error(navigation, Msg)``.

Nothing here (nor anywhere in this package) talks to SWI-Prolog: the
primitives are plain Python over a map and a navigation interface.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable

__all__ = [
    "CATEGORIES",
    "PARAM_TYPES",
    "FAIL",
    "Param",
    "Primitive",
    "PRIMITIVES",
    "BY_KEY",
    "DomainError",
    "Raw",
    "primitive",
    "pldoc",
    "pldoc_section",
    "listing",
]

CATEGORIES = ("map", "planner", "transform", "command", "query")
PARAM_TYPES = (
    "node", "atom", "cost_kind", "path", "nodes", "paths", "number", "pairs", "kind_or_pairs", "options", "term",
    "timed_terms", "moves", "value",
)


class _Fail:
    def __repr__(self):
        return "FAIL"


#: returned by an implementation to make its (semidet) predicate fail
FAIL = _Fail()


class DomainError(ValueError):
    """An argument of the right type but outside the accepted set: ``domain_error(Domain, Culprit)``.

    ``domain`` is Prolog text (``cost_kind``, ``non_empty_list``, ...);
    ``culprit`` a Python value (a ``str`` is an atom, see
    :func:`reasoner.bridge.terms.value_text`) or a :class:`Raw` term text.
    ``where`` (set by the bridge for an input it checked) names the argument.
    """

    def __init__(self, domain: str, culprit, message: str):
        self.domain = domain
        self.culprit = culprit
        self.where = ""
        super().__init__(message)

    def __str__(self):
        msg = super().__str__()
        return f"{self.where}: {msg}" if self.where else msg


@dataclass(frozen=True)
class Param:
    mode: str  # "+" or "-"
    name: str
    type: str

    def __post_init__(self):
        if self.mode not in "+-" or self.type not in PARAM_TYPES:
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


def primitive(name: str, spec: str, det: str, category: str, doc: str):
    """Decorator: register the function as the primitive ``name`` with parameters ``spec``."""
    if det not in ("det", "semidet") or category not in CATEGORIES:
        raise ValueError(f"{name}: bad det {det!r} or category {category!r}")

    def deco(fn):
        prim = Primitive(name, _params(spec), fn, det, doc, category)
        if prim.key in BY_KEY:
            raise ValueError(f"two primitives are registered as {prim.key}")
        PRIMITIVES.append(prim)
        BY_KEY[prim.key] = prim
        return fn

    return deco


class Raw(str):
    """A value already written as Prolog text (a culprit, an output): parsed, not quoted as an atom."""


# -- generated documentation -------------------------------------------------------------

_INPUT_ERRORS = (
    "@error instantiation_error for an unbound input (or part of one); type_error(Type, Culprit) for an "
    "input of the wrong type; domain_error(Domain, Culprit) for one outside its domain."
)
_ERRORS = {
    "map": "@error existence_error(node, N) for an unknown node, existence_error(arc, A-B) for two nodes "
           "no arc joins; tacnav_error(no_map, _) when no map is loaded.",
    "planner": "@error existence_error(node, N) for an unknown node; tacnav_error(no_map, _) when no map "
               "is loaded.",
    "transform": "@error existence_error(node, N) for an unknown node, existence_error(arc, A-B) for a "
                 "list that is not a path; tacnav_error(move, _) for an impossible move; "
                 "tacnav_error(no_map, _) when no map is loaded.",
    "command": "@error tacnav_error(no_navigation, _) without a navigation level; "
               "tacnav_error(navigation, _) when the command makes no sense in the current state.",
    "query": "@error tacnav_error(no_navigation, _) without a navigation level.",
}


def pldoc(prim: Primitive) -> str:
    """The PlDoc header of a primitive, as reasoner/prolog/primitives.pl holds it."""
    inputs = f"%   {_INPUT_ERRORS}\n" if prim.inputs else ""
    return (
        f"%!  {prim.head} is {prim.det}.\n%\n%   {prim.doc}\n%   Category: {prim.category}.\n"
        f"{inputs}%   {_ERRORS[prim.category]}\n"
    )


def pldoc_section() -> str:
    """Every primitive's header, then the sandbox declarations, between the generated markers."""
    out = ["% -- generated by `python -m reasoner.primitives.registry --pldoc`: do not edit by hand --\n"]
    for prim in PRIMITIVES:
        out.append(pldoc(prim))
        out.append("\n")
    for prim in PRIMITIVES:
        args = ",".join("_" * prim.arity)
        head = f"{prim.name}({args})" if prim.arity else prim.name
        out.append(f"sandbox:safe_primitive(user:{head}).\n")
    out.append("% -- end of generated section --\n")
    return "".join(out)


def listing(prims=None) -> str:
    """The table ``tacnav primitives`` prints: by category, each head, determinism and one-line doc."""
    prims_all = PRIMITIVES if prims is None else list(prims)
    lines = []
    for cat in CATEGORIES:
        prims = [p for p in prims_all if p.category == cat]
        if not prims:
            continue
        lines.append(f"{cat}:")
        width = max(len(p.head) for p in prims)
        for p in prims:
            lines.append(f"  {p.head:<{width}}  {p.det:<7}  {p.doc}")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover - maintenance entry point
    import sys
    from pathlib import Path

    from reasoner import primitives
    from reasoner.primitives import registry  # this file as imported (filled), not as __main__

    if sys.argv[1:] == ["--pldoc"]:
        pl = Path(primitives.__file__).resolve().parent.parent / "prolog" / "primitives.pl"
        text = pl.read_text()
        start = text.index("% -- generated by")
        end = text.index("% -- end of generated section --\n") + len("% -- end of generated section --\n")
        pl.write_text(text[:start] + registry.pldoc_section() + text[end:])
        print(f"rewrote the generated section of {pl}")
    else:
        print(registry.listing())

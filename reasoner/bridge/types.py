"""The parameter types of the primitives: what an argument must be, how it is read, how it is built.

A primitive's parameters name their type (``"+From:node, -Path:path"``, see
:mod:`reasoner.primitives.registry`); this module is the one table of types.
A :class:`ParamType` reads an input argument into the Python value the
implementation takes and checks it as SWI-Prolog's ``must_be/2`` would
(instantiation, type, then domain: the implementation never sees an unbound
variable or a value of the wrong type), or builds an output from the Python
value the implementation returns:

=================  ================================================================================
``node``, ``atom``  an atom (a node id, a planner name, ...)
``cost_kind``       an atom among ``geometric``, ``navigation``, ``crowding`` (``domain_error(cost_kind, K)``)
``path``            a non-empty proper list of atoms (``domain_error(non_empty_list, [])``)
``nodes``           a proper list of atoms, possibly empty (waypoints, nodes to avoid)
``paths``           a non-empty list of paths (lists of atoms)
``number``          an integer or a float
``pairs``           a non-empty list of ``Kind-Weight`` pairs (a cost combination), each ``Kind`` a cost
                    kind, each ``Weight`` a finite number >= 0 (``domain_error(not_less_than_zero, W)``,
                    ``domain_error(finite_number, W)``)
``kind_or_pairs``   a cost kind or a list of pairs
``options``         a list of ``max_cost_ratio(R)`` / ``max_paths(N)`` terms, read as their texts (the
                    planner primitives check them: ``domain_error(planner_option, O)``)
``term``            a ground, acyclic atom or compound term, read as its text; built from text, or from
                    a tuple ``(name, arg, ...)``
``timed_terms``     (output) a list of ``Time-Term`` pairs, built from ``(time, text)`` pairs
``moves``           a list of move terms ``follow_to(N,Kind,Side)`` / ``turn_to(Side)``, read into
                    :mod:`planning.moves`' own representation (``domain_error(move, M)``)
``string``          (output) a Prolog string
``value``           any term, read as a Python value (:func:`~reasoner.bridge.terms.get_value`: an unbound
                    argument is ``None``); an output built from any Python value
=================  ================================================================================

An input of the wrong type is a :class:`~reasoner.bridge.terms.ConversionError`
(``type_error(Type, Culprit)``) or :class:`~reasoner.bridge.terms.Uninstantiated`
(``instantiation_error``); one outside its domain a
:class:`~reasoner.primitives.registry.DomainError`. A writer returns the C truth
value of the unification (0 makes the predicate fail).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable

from planning import map as pmap
from planning import moves as pmoves
from planning.errors import TacnavError

from reasoner.primitives import PRIMITIVES
from reasoner.primitives.registry import DomainError, Primitive, Raw

from . import terms as cv
from .terms import ConversionError, quote_atom

__all__ = ["ParamType", "TYPES", "check_primitive", "check_kind", "check_weights", "check_path"]


@dataclass(frozen=True)
class ParamType:
    """One parameter type: ``read(term)`` for an input (mode ``+``), ``write(term, value)`` for an output."""

    name: str
    read: Callable[[int], object] | None = None
    write: Callable[[int, object], int] | None = None


# -- the checks of the inputs' domains -------------------------------------------------------------


def check_kind(kind: str) -> str:
    """A cost kind (``cost_kind`` parameters): ``domain_error(cost_kind, K)`` for another atom."""
    if kind not in pmap.COST_KINDS:
        raise DomainError("cost_kind", kind, f"unknown cost kind {kind!r} (known: {', '.join(pmap.COST_KINDS)})")
    return kind


def check_weights(pairs: dict) -> dict:
    """A cost combination (``pairs`` parameters): known kinds, finite weights >= 0, at least one."""
    if not pairs:
        raise DomainError("non_empty_list", [], "a cost combination needs at least one Kind-Weight pair")
    for k, w in pairs.items():
        check_kind(k)
        if not math.isfinite(w):
            raise DomainError("finite_number", w, f"the weight of {k} must be a finite number, not {w}")
        if w < 0:
            raise DomainError("not_less_than_zero", w, f"the weight of {k} must be >= 0, not {w}")
    return pairs


def check_path(path: list) -> list:
    """A path (``path`` parameters): at least one node."""
    if not path:
        raise DomainError("non_empty_list", [], "a path has at least one node, not []")
    return path


# -- readers ------------------------------------------------------------------------------------------


def _read_path(t):
    return check_path(cv.get_atom_list(t))


def _read_cost_kind(t):
    return check_kind(cv.get_atom(t))


def _read_pairs(t):
    return check_weights(cv.get_pairs(t))


def _read_kind_or_pairs(t):
    if cv.PL_term_type(t) in (cv.PL_LIST_PAIR, cv.PL_NIL):
        return _read_pairs(t)
    return check_kind(cv.get_atom(t, "atom"))


def _read_paths(t):
    paths = []
    for h in cv.list_items(t, "list(list(atom))"):
        tt = cv.PL_term_type(h)
        if tt == cv.PL_VARIABLE:
            raise cv.Uninstantiated("list(atom)", cv.term_text(h), whole=cv.term_text(t), described="list(list(atom))")
        if tt not in (cv.PL_LIST_PAIR, cv.PL_NIL):
            raise ConversionError("list(atom)", cv.term_text(h), whole=cv.term_text(t), described="list(list(atom))")
        try:
            paths.append(cv.get_atom_list(h))
        except ConversionError as exc:
            exc.whole, exc.described = cv.term_text(t), "list(list(atom))"
            raise
    if not paths:
        raise DomainError("non_empty_list", [], "at least one path is needed, not []")
    return paths


def _read_options(t):
    out = []
    for h in cv.list_items(t, "list(option)"):
        if not cv.PL_is_ground(h):
            raise cv.Uninstantiated("option", cv.term_text(h), whole=cv.term_text(t), described="list(option)")
        if cv.PL_term_type(h) != cv.PL_TERM:
            raise ConversionError("option", cv.term_text(h), whole=cv.term_text(t), described="list(option)")
        out.append(cv.term_text(h))
    return out


def _read_term(t):
    text = cv.get_ground_text(t, "callable")
    if not cv.PL_is_acyclic(t):
        raise DomainError("acyclic_term", Raw(text), f"a cyclic term is not a description: {text}")
    return text


def _read_moves(t):
    return [_read_move(h, t) for h in cv.list_items(t, "list(move)")]


def _read_move(t, whole):
    """A move term in planning.moves' own representation."""
    if not cv.PL_is_ground(t):
        raise cv.Uninstantiated("move", cv.term_text(t), whole=cv.term_text(whole), described="list(move)")
    if cv.PL_term_type(t) != cv.PL_TERM:
        raise ConversionError("move", cv.term_text(t), whole=cv.term_text(whole), described="list(move)")
    name, arity = cv.compound_name_arity(t)
    arg = cv.PL_new_term_ref()
    out = [name]
    for i in range(1, arity + 1):
        cv.PL_get_arg(i, t, arg)
        out.append(cv.get_value(arg))
    try:
        return pmoves.parse_move(tuple(out))
    except TacnavError as exc:  # a move term that planning.moves refuses (an ordinal of 0, an unknown kind)
        raise DomainError("move", Raw(cv.term_text(t)), str(exc)) from None


# -- writers ------------------------------------------------------------------------------------------


def _write_paths(t, paths):
    q = cv.quote_atom_cached
    return cv.unify_text_term(t, "[" + ",".join("[" + ",".join([q(x) for x in p]) + "]" for p in paths) + "]")


def _compound_text(name, args) -> str:
    return f"{quote_atom(str(name))}({','.join(cv.value_text(a) for a in args)})" if args else quote_atom(str(name))


def _move_text(mv) -> str:
    if isinstance(mv, (tuple, list)):
        name, *args = mv
        return _compound_text(name, args)
    return str(mv)  # planning.moves' own move objects write themselves as terms


def _write_moves(t, moves):
    return cv.unify_text_term(t, "[" + ",".join(_move_text(m) for m in moves) + "]")


def _write_term(t, v):
    if isinstance(v, tuple):
        name, *args = v
        return cv.unify_text_term(t, _compound_text(name, args))
    return cv.unify_text_term(t, str(v))


def _write_timed_terms(t, pairs):
    items = (f"{float(time)!r}-({text if cv.parses(text) else quote_atom(str(text))})" for time, text in pairs)
    return cv.unify_text_term(t, "[" + ",".join(items) + "]")


def _write_string(t, text):
    return cv.unify_string(t, str(text))


#: The parameter types, by name.
TYPES: dict[str, ParamType] = {p.name: p for p in (
    ParamType("node", cv.get_atom, cv.unify_atom),
    ParamType("atom", cv.get_atom, cv.unify_atom),
    ParamType("cost_kind", _read_cost_kind),
    ParamType("path", _read_path, cv.unify_atom_list),
    ParamType("nodes", cv.get_atom_list, cv.unify_atom_list),
    ParamType("paths", _read_paths, _write_paths),
    ParamType("number", cv.get_number, cv.unify_number),
    ParamType("pairs", _read_pairs),
    ParamType("kind_or_pairs", _read_kind_or_pairs),
    ParamType("options", _read_options),
    ParamType("term", _read_term, _write_term),
    ParamType("timed_terms", None, _write_timed_terms),
    ParamType("moves", _read_moves, _write_moves),
    ParamType("string", None, _write_string),
    ParamType("value", cv.get_value, cv.unify_value),
)}


def check_primitive(prim: Primitive) -> None:
    """Raise ValueError unless every parameter of ``prim`` has a type that reads (inputs) or builds (outputs) it."""
    for p in prim.params:
        t = TYPES.get(p.type)
        if t is None:
            raise ValueError(f"{prim.key}: parameter {p.name} has the unknown type {p.type!r} "
                             f"(known: {', '.join(TYPES)})")
        if (t.read if p.mode == "+" else t.write) is None:
            raise ValueError(f"{prim.key}: parameter {p.mode}{p.name}: the type {p.type} "
                             f"cannot be an {'input' if p.mode == '+' else 'output'}")


def _check_all(prims: Iterable[Primitive]) -> None:
    for prim in prims:
        check_primitive(prim)


_check_all(PRIMITIVES)  # a registry entry with a bad type fails here, when the bridge is imported

"""Python exceptions raised in Prolog: the one mapping to ISO error terms.

A primitive's callback (:func:`reasoner.bridge.engine.make_callback`) catches
every exception of its Python function and raises, in Prolog, the term
:func:`error_term_text` writes for it.

Error terms
-----------
Every error raised by a primitive has the ISO shape ``error(Formal, context(Name/Arity, Message))``
with ``Message`` a string holding the readable explanation:

=========================================  ==============================================
Python exception                           ``Formal``
=========================================  ==============================================
unbound input argument (or part of it)     ``instantiation_error``
argument of the wrong type                 ``type_error(Type, Culprit)`` (``type_error(atom, 3)``,
                                           ``type_error(list(atom), foo)``), as ``must_be/2``
``UnknownNode(n)``                         ``existence_error(node, n)``
``UnknownArc(a, b)``                       ``existence_error(arc, a-b)``
``UnknownObject(o)``                       ``existence_error(object, o)``
``UnknownPlanner(p)``, bad option/kind     ``domain_error(planner, p)``, ``domain_error(cost_kind, k)``, ...
``NotOnPath(n, path)``                     ``domain_error(oneof(Path), n)``
``ValueError`` from a map, planner or      ``domain_error(Param, Culprit)``: ``Culprit`` the input
transform primitive                        argument it is about (the last one that is not a node),
                                           ``Param`` that argument's name (``via``, ``description``)
no map / no navigation level               ``tacnav_error(no_map, Msg)``, ``tacnav_error(no_navigation, Msg)``
any other tacnav error                     ``tacnav_error(Kind, Msg)`` (``Kind`` = the error class's ``kind``)
``ValueError`` from a command or query     ``tacnav_error(navigation, Msg)``
anything else                              ``tacnav_error(python, Msg)``
=========================================  ==============================================

Culprits are never variables: an atom that reads as one (``'__import__'``,
``'Foo'``) is quoted in the term.

``print_message/2`` shows each as one line: ``shortest_path/3: unknown node 'west_n9' (known: ...)``.
"""

from __future__ import annotations

import re

from planning.errors import NotOnPath, TacnavError, UnknownArc, UnknownNode, UnknownObject, UnknownPlanner

from reasoner.primitives.registry import DomainError, Primitive, Raw

from . import terms as cv
from .terms import ConversionError, quote_atom
from .terms import quote_string as pl_string

__all__ = ["error_term_text", "as_domain_error", "pl_string", "NAVIGATION"]


def _term(text: str) -> str:
    """``text`` if it reads as a ground Prolog term, else the text as a quoted atom."""
    return text if cv.parses_ground(text) else quote_atom(text)


def _culprit(value) -> str:
    """The Prolog text of a DomainError's culprit: a raw term text, else the Python value (str = atom)."""
    if isinstance(value, Raw):
        return _term(value)
    return cv.value_text(value)


def _formal(exc: BaseException) -> str:
    """The formal part of the error term for a Python exception (Prolog text)."""
    if isinstance(exc, UnknownNode):
        return f"existence_error(node,{cv.value_text(str(exc.node))})"
    if isinstance(exc, UnknownArc):
        a, b = exc.arc
        return f"existence_error(arc,{cv.value_text(str(a))}-{cv.value_text(str(b))})"
    if isinstance(exc, UnknownObject):
        return f"existence_error(object,{cv.value_text(str(exc.object))})"
    if isinstance(exc, UnknownPlanner):
        return f"domain_error(planner,{cv.value_text(str(exc.name))})"
    if isinstance(exc, NotOnPath):
        return f"domain_error(oneof({cv.value_text([str(n) for n in exc.path])}),{cv.value_text(str(exc.node))})"
    if isinstance(exc, DomainError):
        return f"domain_error({_term(exc.domain)},{_culprit(exc.culprit)})"
    if isinstance(exc, cv.Uninstantiated):
        return "instantiation_error"
    if isinstance(exc, ConversionError):
        return f"type_error({_term(exc.expected)},{_term(exc.culprit)})"
    if isinstance(exc, TacnavError):
        return f"tacnav_error({quote_atom(exc.kind)},{pl_string(str(exc))})"
    if isinstance(exc, ValueError):
        return f"tacnav_error(navigation,{pl_string(str(exc))})"
    if isinstance(exc, KeyboardInterrupt):
        return f"tacnav_error(interrupted,{pl_string('interrupted by the user')})"
    if isinstance(exc, MemoryError):  # the ISO term; under a run's memory cap it aborts the run
        return "resource_error(memory)"
    return f"tacnav_error(python,{pl_string(f'{type(exc).__name__}: {exc}')})"


def error_term_text(exc: BaseException, key: str) -> str:
    """The Prolog text of the error term a primitive ``key`` (``name/arity``) raises for ``exc``."""
    name, arity = key.rsplit("/", 1)
    msg = str(exc)
    if isinstance(exc, KeyboardInterrupt):
        msg = "interrupted by the user"
    elif _formal(exc).startswith("tacnav_error(python,"):
        msg = f"{type(exc).__name__}: {exc}"
    return f"error({_formal(exc)},context({quote_atom(name)}/{arity},{pl_string(msg)}))"


#: the categories whose ValueErrors are about the navigation level's state, not an argument
NAVIGATION = ("command", "query")


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def as_domain_error(prim: Primitive, exc: ValueError, t0: int):
    """A ValueError from a map, planner or transform primitive: a domain error on its input.

    The culprit is the input argument the error is about: the last input that is
    not a node (nodes have their own existence errors), else the last input; the
    domain is that parameter's name (``Via`` -> ``via``). None when the primitive
    takes no input (the error is then not about an argument).
    """
    if not prim.inputs:
        return None
    others = [i for i in prim.inputs if prim.params[i].type != "node"]
    i = (others or list(prim.inputs))[-1]
    return DomainError(_snake(prim.params[i].name), Raw(cv.term_text(t0 + i)), str(exc))

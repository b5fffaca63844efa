"""Python exceptions raised in Prolog: the one mapping to ISO error terms.

A primitive's callback (:func:`reasoner.bridge.engine.make_callback`) catches
every exception of its Python function and raises, in Prolog, the term
:func:`error_term_text` writes for it.

Error terms
-----------
Every error raised by a primitive has the ISO shape ``error(Formal, context(Name/Arity, Message))``
with ``Message`` a string holding the readable explanation. ``Formal`` follows the
error hierarchy of :mod:`planning.errors` and the error's own fields, never
Python's built-in exception type:

==========================================  =============================================
Python exception                            ``Formal``
==========================================  =============================================
unbound input argument (or part of it)      ``instantiation_error``
``WrongType`` (an argument of the wrong     ``type_error(Type, Culprit)`` (``type_error(atom, 3)``,
type, as ``must_be/2``)                     ``type_error(list(atom), foo)``)
``NotFound``: ``UnknownNode(n)``,           ``existence_error(node, n)``, ``existence_error(arc, a-b)``,
``UnknownArc(a, b)``, ``UnknownObject(o)``  ``existence_error(object, o)``
``InvalidValue``: ``UnknownPlanner(p)``,    ``domain_error(planner, p)``, ``domain_error(oneof(Path), n)``,
``NotOnPath(n, path)``, a bad weight, ...   ``domain_error(not_less_than_zero, -1)``, ...
``InvalidValue`` without its own domain     ``domain_error(Param, Culprit)``: ``Culprit`` the input
or culprit                                  argument it is about (the last one that is not a node),
                                            ``Param`` that argument's name (``via``, ``description``)
no map / no navigation level                ``tacnav_error(no_map, Msg)``, ``tacnav_error(no_navigation, Msg)``
any other tacnav error                      ``tacnav_error(Kind, Msg)`` (``Kind`` = the error class's ``kind``:
                                            ``navigation``, ``move``, ``time_limit``, ...)
``MemoryError``                             ``resource_error(memory)``
Ctrl-C                                      ``tacnav_error(interrupted, Msg)``
anything else (a bug in tacnav)             ``tacnav_error(internal, "ValueError: ...")``
==========================================  =============================================

Culprits are never variables: an atom that reads as one (``'__import__'``,
``'Foo'``) is quoted in the term.

``print_message/2`` shows each as one line: ``shortest_path/3: unknown node 'west_n9' (known: ...)``.
"""

from __future__ import annotations

import re

from planning.errors import InvalidValue, NotFound, TacnavError, WrongType

from reasoner.primitives.registry import Primitive, Raw

from . import terms as cv
from .terms import quote_atom
from .terms import quote_string as pl_string

__all__ = ["error_term_text", "located", "pl_string", "INTERNAL"]

#: the kind of ``tacnav_error(Kind, Msg)`` for an exception that is not a tacnav error (a bug)
INTERNAL = "internal"


def _term(text: str) -> str:
    """``text`` if it reads as a ground Prolog term, else the text as a quoted atom."""
    return text if cv.parses_ground(text) else quote_atom(text)


def _culprit(value) -> str:
    """The Prolog text of a culprit: a raw term text, a pair (an arc) as ``A-B``, else the Python value."""
    if isinstance(value, Raw):
        return _term(value)
    if isinstance(value, tuple) and len(value) == 2:
        return f"{_culprit(value[0])}-{_culprit(value[1])}"
    return cv.value_text(value)


def _domain(domain) -> str:
    """A domain's Prolog text: a name, or ``(name, arg)`` as ``name(Arg)``."""
    if isinstance(domain, tuple):
        name, *args = domain
        return f"{quote_atom(name)}({','.join(cv.value_text(a) for a in args)})"
    return _term(domain)


def _formal(exc: BaseException) -> str:
    """The formal part of the error term for a Python exception (Prolog text)."""
    if isinstance(exc, cv.Uninstantiated):
        return "instantiation_error"
    if isinstance(exc, WrongType):
        return f"type_error({_term(exc.expected)},{_culprit(exc.culprit)})"
    if isinstance(exc, NotFound):
        return f"existence_error({quote_atom(exc.what)},{_culprit(exc.culprit)})"
    if isinstance(exc, InvalidValue) and exc.domain is not None and exc.culprit is not None:
        return f"domain_error({_domain(exc.domain)},{_culprit(exc.culprit)})"
    if isinstance(exc, TacnavError):
        return f"tacnav_error({quote_atom(exc.kind)},{pl_string(str(exc))})"
    if isinstance(exc, KeyboardInterrupt):
        return f"tacnav_error(interrupted,{pl_string('interrupted by the user')})"
    if isinstance(exc, MemoryError):  # the ISO term; under a run's memory cap it aborts the run
        return "resource_error(memory)"
    return f"tacnav_error({INTERNAL},{pl_string(_internal(exc))})"


def _internal(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


def error_term_text(exc: BaseException, key: str) -> str:
    """The Prolog text of the error term a primitive ``key`` (``name/arity``) raises for ``exc``."""
    name, arity = key.rsplit("/", 1)
    if isinstance(exc, KeyboardInterrupt):
        msg = "interrupted by the user"
    elif isinstance(exc, (TacnavError, MemoryError)):
        msg = str(exc)
    else:
        msg = _internal(exc)
    return f"error({_formal(exc)},context({quote_atom(name)}/{arity},{pl_string(msg)}))"


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def located(prim: Primitive, exc: InvalidValue, t0: int) -> InvalidValue:
    """An :class:`~planning.errors.InvalidValue` that does not name its domain or culprit: about an input.

    The culprit is the input argument the error is about: the last input that is
    not a node (nodes have their own existence errors), else the last input; the
    domain is that parameter's name (``Via`` -> ``via``). ``exc`` unchanged when
    the primitive takes no input (the error is then not about an argument: a
    ``tacnav_error`` of its kind).
    """
    if not prim.inputs or (exc.domain is not None and exc.culprit is not None):
        return exc
    others = [i for i in prim.inputs if prim.params[i].type != "node"]
    i = (others or list(prim.inputs))[-1]
    if exc.domain is None:
        exc.domain = _snake(prim.params[i].name)
    if exc.culprit is None:
        exc.culprit = Raw(cv.term_text(t0 + i))
    return exc

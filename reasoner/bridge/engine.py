"""The embedded SWI-Prolog engine: one per process, with every tacnav primitive registered.

>>> from reasoner.bridge.engine import Engine              # doctest: +SKIP
>>> eng = Engine.instance()                          # doctest: +SKIP
>>> eng.set_context(map=load_map("scenarios/maps/irst.yaml"))   # doctest: +SKIP
>>> eng.query_once("shortest_path(reception, x_wc, P)")         # doctest: +SKIP
{'P': ['reception', 'west_s', 'x_wc']}

Design
------
* The engine is pyswip's (``pyswip.Prolog``): SWI-Prolog initialised once per
  process. Queries do not go through pyswip's generic converter: the engine opens
  them with ``PL_open_query`` on a helper predicate of ``reasoner/prolog/primitives.pl``
  (``'$tacnav_query'/3``) that parses the goal text, runs it under ``catch/3`` and
  renders any exception with ``print_message``'s own translation, so that
  :class:`PrologError` carries the error term's text *and* the one line a user
  would read. A query may be opened from inside a foreign predicate (nested
  queries are legal in SWI-Prolog; pyswip's class-wide "query open" flag is
  set while one of ours is open, so that pyswip refuses to interleave with it).
* Every foreign predicate of :mod:`reasoner.primitives` is registered in module
  ``user`` as a ``PL_FA_VARARGS`` callback. The callback reads its inputs with
  direct ``PL_get_*`` calls (:mod:`reasoner.bridge.terms`), calls the Python function
  with the current :class:`Context`, and unifies its outputs with direct
  ``PL_unify_*`` calls. Any Python exception is caught there and raised in Prolog
  with ``PL_raise_exception`` as a standard error term (see
  :func:`error_term_text`): it never escapes as a traceback nor becomes a silent
  failure.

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

import ctypes
import math
import re
import threading
from ctypes import CFUNCTYPE, c_char_p, c_int, c_void_p
from pathlib import Path
from typing import Callable

from pyswip import Prolog

from planning import map as pmap
from planning import moves as pmoves
from planning.errors import NotOnPath, TacnavError, UnknownArc, UnknownNode, UnknownObject, UnknownPlanner

from reasoner.primitives import PRIMITIVES
from reasoner.primitives.context import Context
from reasoner.primitives.registry import FAIL, DomainError, Primitive, Raw

from . import terms as cv
from .terms import ConversionError, quote_atom

__all__ = ["Engine", "PrologError", "error_term_text", "PRIMITIVES_PL", "TACTICS_PL", "IDIOMS_PL"]

#: the folder of the Prolog files the engine consults
PROLOG_DIR = Path(__file__).resolve().parent.parent / "prolog"
PRIMITIVES_PL = PROLOG_DIR / "primitives.pl"
TACTICS_PL = PROLOG_DIR / "tactics.pl"
IDIOMS_PL = PROLOG_DIR / "idioms.pl"


class PrologError(Exception):
    """A Prolog exception that escaped a query.

    ``term`` is the exception term's ``writeq`` text; ``message`` the line that
    ``print_message(error, Term)`` would print (without the ``ERROR:`` prefix).
    ``str(err)`` is the message.
    """

    def __init__(self, term: str, message: str):
        self.term = term
        self.message = message
        super().__init__(message)

    def __str__(self):
        return self.message


# -- the error translation ----------------------------------------------------------


def _pl_string(text: str) -> str:
    body = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
    return f'"{body}"'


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
        return f"tacnav_error({quote_atom(exc.kind)},{_pl_string(str(exc))})"
    if isinstance(exc, ValueError):
        return f"tacnav_error(navigation,{_pl_string(str(exc))})"
    if isinstance(exc, KeyboardInterrupt):
        return f"tacnav_error(interrupted,{_pl_string('interrupted by the user')})"
    return f"tacnav_error(python,{_pl_string(f'{type(exc).__name__}: {exc}')})"


def error_term_text(exc: BaseException, key: str) -> str:
    """The Prolog text of the error term a primitive ``key`` (``name/arity``) raises for ``exc``."""
    name, arity = key.rsplit("/", 1)
    msg = str(exc)
    if isinstance(exc, KeyboardInterrupt):
        msg = "interrupted by the user"
    elif _formal(exc).startswith("tacnav_error(python,"):
        msg = f"{type(exc).__name__}: {exc}"
    return f"error({_formal(exc)},context({quote_atom(name)}/{arity},{_pl_string(msg)}))"


# -- argument readers and writers, by parameter type ------------------------------------
#
# A reader turns an input argument into the Python value the implementation takes, and checks it
# as ``must_be/2`` would (instantiation, type, then domain): the implementation never sees an
# unbound variable or a value of the wrong type.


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


def _read_path(t):
    return check_path(cv.get_atom_list(t))


def _read_cost_kind(t):
    return check_kind(cv.get_atom(t))


def _read_pairs(t):
    return check_weights(cv.get_pairs(t))


def _read_kind_or_pairs(t):
    tt = cv.PL_term_type(t)
    if tt in (cv.PL_LIST_PAIR, cv.PL_NIL):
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
    return [_move_term(h, t) for h in cv.list_items(t, "list(move)")]


def _move_term(t, whole):
    """A move term in planning.moves' own representation (a tuple when it has none)."""
    if not cv.PL_is_ground(t):
        raise cv.Uninstantiated("move", cv.term_text(t), whole=cv.term_text(whole), described="list(move)")
    if cv.PL_term_type(t) != cv.PL_TERM:
        raise ConversionError("move", cv.term_text(t), whole=cv.term_text(whole), described="list(move)")
    name, arity = cv._compound(t)
    arg = cv.PL_new_term_ref()
    out = [name]
    for i in range(1, arity + 1):
        cv.PL_get_arg(i, t, arg)
        out.append(cv.get_value(arg))
    try:
        return pmoves.parse_move(tuple(out))
    except TacnavError as exc:  # a move term that planning.moves refuses (an ordinal of 0, an unknown kind)
        raise DomainError("move", Raw(cv.term_text(t)), str(exc)) from None


READERS = {
    "node": cv.get_atom,
    "atom": cv.get_atom,
    "cost_kind": _read_cost_kind,
    "path": _read_path,
    "nodes": cv.get_atom_list,
    "paths": _read_paths,
    "number": cv.get_number,
    "pairs": _read_pairs,
    "kind_or_pairs": _read_kind_or_pairs,
    "options": _read_options,
    "term": _read_term,
    "moves": _read_moves,
    "value": cv.get_value,
}


def _unify_paths(t, paths):
    q = cv._q
    return cv.unify_text_term(t, "[" + ",".join("[" + ",".join([q(x) for x in p]) + "]" for p in paths) + "]")


def _move_text(mv) -> str:
    if isinstance(mv, (tuple, list)):
        name, *args = mv
        return f"{name}({','.join(cv.value_text(a) for a in args)})" if args else str(name)
    return str(mv)


def _unify_term(t, v):
    """A term from its text, or from a tuple ``(name, arg, ...)`` (the arguments as :func:`~.terms.value_text` writes them)."""
    if isinstance(v, tuple):
        name, *args = v
        return cv.unify_text_term(t, f"{quote_atom(str(name))}({','.join(cv.value_text(a) for a in args)})")
    return cv.unify_text_term(t, str(v))


def _unify_timed_terms(t, pairs):
    """``[Time-Term, ...]`` from ``(time, text)`` pairs; a text that does not read as a term is an atom."""
    items = (f"{float(time)!r}-({text if cv.parses(text) else quote_atom(str(text))})" for time, text in pairs)
    return cv.unify_text_term(t, "[" + ",".join(items) + "]")


def _unify_generic(t, v):
    if isinstance(v, Raw):
        return cv.unify_text_term(t, v)
    return cv.unify_value(t, v)


WRITERS = {
    "node": cv.unify_atom,
    "atom": cv.unify_atom,
    "path": cv.unify_atom_list,
    "nodes": cv.unify_atom_list,
    "paths": _unify_paths,
    "number": cv.unify_number,
    "term": _unify_term,
    "timed_terms": _unify_timed_terms,
    "moves": lambda t, ms: cv.unify_text_term(t, "[" + ",".join(_move_text(m) for m in ms) + "]"),
    "value": _unify_generic,
}

_VARARGS = CFUNCTYPE(cv.foreign_t, cv.term_t, c_int, c_void_p)
PL_FA_VARARGS = 0x08
_register = cv._fn("PL_register_foreign_in_module", c_int, c_char_p, c_char_p, c_int, c_void_p, c_int)


_NAVIGATION = ("command", "query")


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def _as_domain_error(prim: Primitive, exc: ValueError, t0: int):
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


def make_callback(prim: Primitive, get_context: Callable[[], Context]):
    """The ctypes callback for ``prim``: read inputs, call, unify outputs, raise errors as Prolog terms."""
    readers = [(i, READERS[prim.params[i].type]) for i in prim.inputs]
    writers = [(i, WRITERS[prim.params[i].type]) for i in prim.outputs]
    fn = prim.fn
    key = prim.key
    semidet = prim.det == "semidet"
    n_out = len(writers)
    checks_inputs = prim.category not in _NAVIGATION

    def callback(t0, arity, control):
        try:
            args = []
            for i, read in readers:
                try:
                    args.append(read(t0 + i))
                except (ConversionError, DomainError) as exc:
                    exc.where = f"argument {i + 1} ({prim.params[i].name})"
                    raise
            try:
                result = fn(get_context(), *args)
            except ValueError as exc:
                if (not checks_inputs or isinstance(exc, (DomainError, TacnavError))
                        or (domain := _as_domain_error(prim, exc, t0)) is None):
                    raise
                raise domain from exc
            if result is FAIL:
                return 0
            if n_out == 0:
                return 0 if (semidet and result is False) else 1
            if n_out == 1:
                i, write = writers[0]
                return write(t0 + i, result)
            for (i, write), value in zip(writers, result):
                if not write(t0 + i, value):
                    return 0
            return 1
        except BaseException as exc:  # noqa: BLE001 - every error becomes a Prolog error term
            try:
                text = error_term_text(exc, key)
            except BaseException:  # noqa: BLE001
                text = f"error(tacnav_error(python,{_pl_string(repr(exc))}),_)"
            return cv.raise_term_text(text)

    return _VARARGS(callback)


# -- the engine ---------------------------------------------------------------------------

_PL_Q_NODEBUG, _PL_Q_CATCH_EXCEPTION = 0x04, 0x08
_PL_open_foreign_frame = cv._fn("PL_open_foreign_frame", cv.term_t)
_PL_discard_foreign_frame = cv._fn("PL_discard_foreign_frame", None, cv.term_t)
_PL_predicate = cv._fn("PL_predicate", c_void_p, c_char_p, c_int, c_char_p)
_PL_open_query = cv._fn("PL_open_query", c_void_p, c_void_p, c_int, c_void_p, cv.term_t)
_PL_next_solution = cv._fn("PL_next_solution", c_int, c_void_p)
_PL_cut_query = cv._fn("PL_cut_query", c_int, c_void_p)
_PL_thread_self = cv._fn("PL_thread_self", c_int)


class Engine:
    """The process's SWI-Prolog engine with the tacnav primitives (see the module doc)."""

    _instance: "Engine | None" = None
    _lock = threading.Lock()

    def __init__(self):
        self.prolog = Prolog()
        self.context = Context()
        self._callbacks = []  # keep the ctypes callbacks alive
        self._depth = 0
        self._thread = threading.get_ident()
        for prim in PRIMITIVES:
            cb = make_callback(prim, self._get_context)
            self._callbacks.append(cb)
            ok = _register(b"user", prim.name.encode(), prim.arity, ctypes.cast(cb, c_void_p), PL_FA_VARARGS)
            if not ok:  # pragma: no cover
                raise RuntimeError(f"could not register foreign predicate {prim.key}")
        self._doc_cb = _VARARGS(_doc_callback)
        _register(b"user", b"$tacnav_doc", 3, ctypes.cast(self._doc_cb, c_void_p), PL_FA_VARARGS)
        self._query_pred = None
        self._consult_raw(PRIMITIVES_PL)
        self._query_pred = _PL_predicate(b"$tacnav_query", 3, b"user")
        if TACTICS_PL.exists():
            self.consult(TACTICS_PL)
        if IDIOMS_PL.exists():
            self.consult(IDIOMS_PL)

    @classmethod
    def instance(cls) -> "Engine":
        """The process's engine, created (primitives registered, files consulted) on first use."""
        with cls._lock:
            if cls._instance is None:
                cls._instance = Engine()
            return cls._instance

    def _get_context(self) -> Context:
        return self.context

    def set_context(self, *, map=None, nav=None, log=None) -> Context:
        """Point the primitives at a map, a navigation level and a log; counters start again from zero."""
        if nav is not None and map is None:
            map = getattr(nav, "map", None)
        self.context = Context(map=map, nav=nav, log=log)
        return self.context

    # -- queries ----------------------------------------------------------------------
    def _solutions(self, goal: str, limit: int | None, debug: bool = False):
        if threading.get_ident() != self._thread and _PL_thread_self() == -1:
            raise PrologError("thread", "the tacnav engine can only be used from the thread that created it")
        goal = goal.strip()
        if goal.endswith("."):
            goal = goal[:-1]
        fid = _PL_open_foreign_frame()
        args = cv.PL_new_term_refs(3)
        raw = goal.encode("utf-8")
        cv.PL_unify_chars(args, 6 | cv.REP_UTF8, len(raw), raw)  # PL_STRING, UTF-8
        flags = _PL_Q_CATCH_EXCEPTION if debug else _PL_Q_NODEBUG | _PL_Q_CATCH_EXCEPTION
        qid = _PL_open_query(None, flags, self._query_pred, args)
        self._depth += 1
        was_open = Prolog._queryIsOpen
        Prolog._queryIsOpen = True
        out = []
        error = None
        try:
            while (limit is None or len(out) < limit) and _PL_next_solution(qid):
                status = args + 2
                if cv.PL_term_type(status) == cv.PL_TERM:  # error(TermText, Message)
                    arg = cv.PL_new_term_ref()
                    cv.PL_get_arg(1, status, arg)
                    term = cv.get_value(arg)
                    cv.PL_get_arg(2, status, arg)
                    error = PrologError(term, cv.get_value(arg))
                    break
                out.append(_bindings(args + 1))
            else:
                exc = cv.PL_exception(qid)
                if exc:
                    error = PrologError(cv.term_text(exc), cv.term_text(exc))
        finally:
            _PL_cut_query(qid)
            _PL_discard_foreign_frame(fid)
            self._depth -= 1
            Prolog._queryIsOpen = was_open
        if error is not None:
            raise error
        return out

    def query_once(self, goal: str, *, debug: bool = False) -> dict | None:
        """The bindings of the first solution of ``goal`` (text), or None if it fails.

        Values: atoms and strings -> ``str``, numbers, proper lists -> ``list``,
        unbound -> ``None``, compound terms -> their ``writeq`` text. Variables
        whose name starts with ``_`` are left out. A Prolog exception raises
        :class:`PrologError`. With ``debug``, the query is opened without
        ``PL_Q_NODEBUG``, under which SWI-Prolog never calls
        ``prolog_exception_hook/4`` (a run's inference limit needs the hook).
        """
        sols = self._solutions(goal, 1, debug)
        return sols[0] if sols else None

    def query_all(self, goal: str, limit: int | None = None) -> list[dict]:
        """The bindings of every solution (at most ``limit``), as :meth:`query_once` gives them."""
        return self._solutions(goal, limit)

    def _consult_raw(self, path) -> None:
        text = str(Path(path).resolve())
        fid = _PL_open_foreign_frame()
        t = cv.PL_new_term_ref()
        raw = f"consult({quote_atom(text)})".encode("utf-8")
        cv.PL_put_term_from_chars(t, cv.REP_UTF8, len(raw), raw)
        pred = _PL_predicate(b"call", 1, b"user")
        qid = _PL_open_query(None, _PL_Q_NODEBUG | _PL_Q_CATCH_EXCEPTION, pred, t)
        try:
            ok = _PL_next_solution(qid)
            exc = cv.PL_exception(qid)
            msg = cv.term_text(exc) if exc else ""
        finally:
            _PL_cut_query(qid)
            _PL_discard_foreign_frame(fid)
        if not ok:
            raise PrologError(msg or "consult", f"{text}: could not be loaded {msg}")

    def consult(self, path) -> None:
        """Load a Prolog file; raise :class:`PrologError` naming ``file:line`` for each error.

        Errors found while loading (syntax errors, errors in directives) are
        collected, not printed; warnings (singletons, ...) are printed as usual.
        """
        p = Path(path)
        if not p.is_file():
            raise PrologError(f"existence_error(source_sink,{quote_atom(str(p))})", f"{p}: no such file")
        res = self.query_once(f"'$tacnav_consult'({quote_atom(str(p.resolve()))}, Errors)")
        errors = res["Errors"] if res else []
        if errors:
            raise PrologError("load_errors", "\n".join(errors))


_DOC_HEAD = re.compile(r"^%!\s+(?:[:+\-?@!]?)([a-z]\w*)(\(.*?\))?(?:\s+is\s+\w+)?\s*\.?\s*$")


def _arity(args: str | None) -> int:
    if not args:
        return 0
    depth, n = 0, 1
    for c in args[1:-1]:
        if c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == "," and depth == 0:
            n += 1
    return n


def doc_blocks(paths=None) -> dict[tuple[str, int], str]:
    """The PlDoc ``%!`` blocks of the given files (default: primitives.pl and tactics.pl), by (name, arity).

    A block is its ``%!`` head lines and the ``%`` lines that follow, without the ``%`` column.
    """
    blocks: dict[tuple[str, int], str] = {}
    for path in paths or (PRIMITIVES_PL, TACTICS_PL):
        try:
            lines = Path(path).read_text().splitlines()
        except OSError:
            continue
        i = 0
        while i < len(lines):
            m = _DOC_HEAD.match(lines[i])
            if not m:
                i += 1
                continue
            keys = []
            body = []
            while i < len(lines) and lines[i].startswith("%"):
                hm = _DOC_HEAD.match(lines[i])
                if hm and not body:
                    keys.append((hm.group(1), _arity(hm.group(2))))
                    body.append(lines[i][2:].strip())
                elif hm:  # a new block right after
                    break
                else:
                    body.append(lines[i][1:].rstrip()[3:] if lines[i].startswith("%   ") else lines[i][1:].strip())
                i += 1
            text = "\n".join(body).rstrip() + "\n"
            for k in keys:
                blocks.setdefault(k, text)
    return blocks


_DOCS: dict | None = None


def _doc_callback(t0, arity, control):
    """'$tacnav_doc'(+Name, ?Arity, -Text): the doc blocks of Name (of that arity, or all arities)."""
    global _DOCS
    try:
        if _DOCS is None:
            _DOCS = doc_blocks()
        name = cv.get_atom(t0)
        want = None if cv.PL_term_type(t0 + 1) == cv.PL_VARIABLE else cv.get_int(t0 + 1)
        texts = [text for (n, a), text in sorted(_DOCS.items()) if n == name and (want is None or a == want)]
        seen = []
        for text in texts:
            if text not in seen:
                seen.append(text)
        if not seen:
            return 0
        raw = "\n".join(seen).encode("utf-8")
        return cv.PL_unify_chars(t0 + 2, 6 | cv.REP_UTF8, len(raw), raw)
    except BaseException as exc:  # noqa: BLE001
        return cv.raise_term_text(error_term_text(exc, "$tacnav_doc/3"))


def _bindings(t) -> dict:
    out = {}
    arg = cv.PL_new_term_ref()
    for item in cv._walk_list(t, "bindings"):
        cv.PL_get_arg(1, item, arg)
        name = cv.get_value(arg)
        if name.startswith("_"):
            continue
        cv.PL_get_arg(2, item, arg)
        out[name] = cv.get_value(arg)
    return out

"""The embedded SWI-Prolog engine: one per process, with every tacnav primitive registered.

>>> from planning import load_map
>>> eng = Engine.instance()
>>> ctx = eng.set_context(map=load_map("scenarios/maps/irst.yaml"))
>>> eng.query_once("shortest_path(reception, x_wc, P)")
{'P': ['reception', 'west_s', 'x_wc']}
>>> ctx.counters["planned_paths"]
[['reception', 'west_s', 'x_wc']]
>>> ctx = eng.set_context()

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

Registering
-----------
:meth:`Engine.register` is the one way to make a foreign predicate: the engine
registers every entry of the registry (:data:`reasoner.primitives.PRIMITIVES`)
that way, and so does tacnav's own plumbing (``'$tacnav_doc'/3`` for
``help/1``, the run's clock, the shell's clean-up), with a
:class:`~reasoner.primitives.registry.Primitive` made by
:func:`~reasoner.primitives.registry.foreign`. The error terms are
:mod:`reasoner.bridge.errors`'; the parameter types :mod:`reasoner.bridge.types`'.
"""

from __future__ import annotations

import threading
from ctypes import c_char_p, c_int, c_void_p
from pathlib import Path
from typing import Callable

from pyswip import Prolog

from planning.errors import InvalidValue, WrongType

from reasoner import prolog
from reasoner.primitives import PRIMITIVES, navigation
from reasoner.primitives.context import Context
from reasoner.primitives.registry import FAIL, Primitive, foreign

from . import docs
from . import terms as cv
from .errors import error_term_text, located, pl_string
from .terms import quote_atom
from .types import TYPES, check_primitive

__all__ = ["Engine", "PrologError", "make_callback"]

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


# -- the callback of a foreign predicate ----------------------------------------------------


def make_callback(prim: Primitive, get_context: Callable[[], Context]):
    """The body of ``prim``'s foreign predicate: read the inputs, call, unify the outputs, raise errors as Prolog terms.

    ``get_context`` gives the :class:`~reasoner.primitives.context.Context` the
    call receives first.
    """
    check_primitive(prim)
    readers = [(i, TYPES[prim.params[i].type].read) for i in prim.inputs]
    writers = [(i, TYPES[prim.params[i].type].write) for i in prim.outputs]
    fn = prim.fn
    key = prim.key
    semidet = prim.det == "semidet"
    n_out = len(writers)

    def callback(t0, arity, control):
        try:
            args = []
            for i, read in readers:
                try:
                    args.append(read(t0 + i))
                except (WrongType, InvalidValue) as exc:
                    exc.where = f"argument {i + 1} ({prim.params[i].name})"
                    raise
            try:
                result = fn(get_context(), *args)
            except InvalidValue as exc:
                raise located(prim, exc, t0)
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
                text = f"error(tacnav_error(python,{pl_string(repr(exc))}),_)"
            return cv.raise_term_text(text)

    return callback


# -- the engine ---------------------------------------------------------------------------

_PL_Q_NODEBUG, _PL_Q_CATCH_EXCEPTION = 0x04, 0x08
_PL_open_foreign_frame = cv.c_function("PL_open_foreign_frame", cv.term_t)
_PL_discard_foreign_frame = cv.c_function("PL_discard_foreign_frame", None, cv.term_t)
_PL_predicate = cv.c_function("PL_predicate", c_void_p, c_char_p, c_int, c_char_p)
_PL_open_query = cv.c_function("PL_open_query", c_void_p, c_void_p, c_int, c_void_p, cv.term_t)
_PL_next_solution = cv.c_function("PL_next_solution", c_int, c_void_p)
_PL_cut_query = cv.c_function("PL_cut_query", c_int, c_void_p)
_PL_thread_self = cv.c_function("PL_thread_self", c_int)
_PL_toplevel = cv.c_function("PL_toplevel", c_int)


class Engine:
    """The process's SWI-Prolog engine with the tacnav primitives (see the module doc)."""

    _instance: "Engine | None" = None
    _lock = threading.Lock()

    def __init__(self):
        self.prolog = Prolog()
        self.context = Context()
        self._callbacks = {}  # module:name/arity -> its C callback, kept alive
        self._depth = 0
        self._thread = threading.get_ident()
        for prim in PRIMITIVES:
            self.register(prim)
        for prim in navigation.PLUMBING:  # within/2 and say/1,2 (tactics.pl)
            self.register(prim)
        self.register(foreign("$tacnav_doc", _doc))
        self._query_pred = None
        self._consult_raw(prolog.PRIMITIVES_PL)
        self._query_pred = _PL_predicate(b"$tacnav_query", 3, b"user")
        self.consult(prolog.TACTICS_PL)
        self.consult(prolog.IDIOMS_PL)

    @classmethod
    def instance(cls) -> "Engine":
        """The process's engine, created (primitives registered, files consulted) on first use."""
        with cls._lock:
            if cls._instance is None:
                cls._instance = Engine()
            return cls._instance

    def _get_context(self) -> Context:
        return self.context

    def register(self, prim: Primitive, *, module: str = "user") -> None:
        """Make ``prim`` the foreign predicate ``module:name/arity``.

        Its inputs are read and checked by their types, its function called with
        this engine's current context, its outputs built by their types, and any
        Python exception raised in Prolog as an ISO error term
        (:func:`make_callback`). Registering the same predicate again replaces it.
        """
        self._callbacks[f"{module}:{prim.key}"] = cv.register_foreign(
            module, prim.name, prim.arity, make_callback(prim, self._get_context))

    def toplevel(self) -> int:
        """SWI-Prolog's own toplevel (``PL_toplevel()``: the C query loop, which prints uncaught
        exceptions and restarts after an abort, as ``swipl`` does); its status when it ends."""
        return _PL_toplevel()

    def set_context(self, *, map=None, nav=None, log=None, limits=None) -> Context:
        """Point the primitives at a map, a navigation level, a log and a run's limits on the navigation
        level (:class:`~reasoner.primitives.context.NavLimits`); counters start again from zero."""
        if nav is not None and map is None:
            map = getattr(nav, "map", None)
        self.context = Context(map=map, nav=nav, log=log, limits=limits)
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


def _doc(ctx, name, arity):
    """``'$tacnav_doc'/3``: :func:`reasoner.bridge.docs.help_text`, or fail."""
    text = docs.help_text(name, arity if isinstance(arity, int) else None)
    return FAIL if not text else text


def _bindings(t) -> dict:
    out = {}
    arg = cv.PL_new_term_ref()
    for item in cv.walk_list(t, "bindings"):
        cv.PL_get_arg(1, item, arg)
        name = cv.get_value(arg)
        if name.startswith("_"):
            continue
        cv.PL_get_arg(2, item, arg)
        out[name] = cv.get_value(arg)
    return out

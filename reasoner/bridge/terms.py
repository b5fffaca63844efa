"""Fast conversion between Prolog terms and Python values, through libswipl directly.

pyswip's generic conversion (``getTerm``) costs about 30 µs to return a list of
20 atoms and about 100 µs to receive one (FACTS.md). The foreign predicates of
tacnav only ever exchange a few shapes (atoms, numbers, lists of atoms,
``Kind-Weight`` pairs, arbitrary terms as text), so this module reads and
builds exactly those with direct ``PL_get_*`` / ``PL_unify_*`` calls on its own
ctypes handle of the library pyswip already loaded (so that argument types set
here never clash with pyswip's).

Every reader checks its argument as SWI-Prolog's ``must_be/2`` does and raises
:class:`ConversionError` (a ``TypeError``) naming what it expected and what it
got; the bridge turns it into the error term ``must_be/2`` would throw: an
unbound argument, an unbound element or a partial list is an
``instantiation_error``; anything else of the wrong type a
``type_error(Type, Culprit)`` with ``Type`` a term such as ``atom``,
``list(atom)`` or ``number`` and ``Culprit`` the offending (sub)term: the
element for a list of the wrong elements (``type_error(atom, 7)`` for
``[reception, 7]``), the whole argument for a term that is not a list at all.
Every ``unify_*`` function returns the C truth value (0 means the unification
failed, which makes the foreign predicate fail).
"""

from __future__ import annotations

import ctypes
import math
import re
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_int64, c_size_t, c_void_p

import pyswip  # noqa: F401  (initialises the engine: must come first)
from pyswip import core as _pcore

from planning.errors import WrongType

from reasoner.primitives.registry import Raw

__all__ = [
    "LIB",
    "ConversionError",
    "Uninstantiated",
    "term_t",
    "atom_t",
    "foreign_t",
    "quote_atom",
    "quote_string",
    "term_text",
    "get_atom",
    "get_number",
    "get_int",
    "get_atom_list",
    "list_items",
    "get_list",
    "get_pairs",
    "get_ground_text",
    "get_value",
    "unify_atom",
    "unify_atom_list",
    "unify_atom_list_cells",
    "unify_number",
    "unify_text_term",
    "unify_value",
    "new_atom",
    "raise_term_text",
    "unify_string",
    "quote_atom_cached",
    "walk_list",
    "compound_name_arity",
    "c_function",
    "FOREIGN_CALLBACK",
    "register_foreign",
    "parses",
    "parses_ground",
]

term_t = c_size_t
atom_t = c_size_t
functor_t = c_size_t
foreign_t = c_size_t

#: our own handle on libswipl (same library, same engine, independent function objects)
LIB = ctypes.CDLL(_pcore._lib._name)


def c_function(name, restype, *argtypes):
    f = getattr(LIB, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


PL_VARIABLE, PL_ATOM, PL_INTEGER, PL_RATIONAL, PL_FLOAT, PL_STRING, PL_TERM = 1, 2, 3, 4, 5, 6, 7
PL_NIL, PL_BLOB, PL_LIST_PAIR, PL_DICT = 8, 9, 10, 44
CVT_ATOM, CVT_STRING, CVT_WRITEQ, CVT_WRITE = 0x1, 0x2, 0x200, 0x80
CVT_ALL = 0x1 | 0x2 | 0x4 | 0x10 | 0x20 | 0x8
BUF_STACK, REP_UTF8 = 0x10000, 0x100000
_PL_ATOM_FLAG = 2  # PL_unify_chars type PL_ATOM
_PL_STRING_FLAG = 6

PL_new_term_ref = c_function("PL_new_term_ref", term_t)
PL_new_term_refs = c_function("PL_new_term_refs", term_t, c_int)
PL_copy_term_ref = c_function("PL_copy_term_ref", term_t, term_t)
PL_term_type = c_function("PL_term_type", c_int, term_t)
PL_get_nchars = c_function("PL_get_nchars", c_int, term_t, POINTER(c_size_t), POINTER(c_char_p), ctypes.c_uint)
PL_get_float = c_function("PL_get_float", c_int, term_t, POINTER(c_double))
PL_get_int64 = c_function("PL_get_int64", c_int, term_t, POINTER(c_int64))
PL_get_list = c_function("PL_get_list", c_int, term_t, term_t, term_t)
PL_get_nil = c_function("PL_get_nil", c_int, term_t)
PL_get_name_arity = c_function("PL_get_name_arity_sz", c_int, term_t, POINTER(atom_t), POINTER(c_size_t))
PL_get_arg = c_function("PL_get_arg_sz", c_int, c_size_t, term_t, term_t)
PL_atom_nchars = c_function("PL_atom_nchars", c_char_p, atom_t, POINTER(c_size_t))
PL_new_atom = c_function("PL_new_atom", atom_t, c_char_p)
PL_new_atom_mbchars = c_function("PL_new_atom_mbchars", atom_t, c_int, c_size_t, c_char_p)
PL_unify_atom = c_function("PL_unify_atom", c_int, term_t, atom_t)
PL_unify_list = c_function("PL_unify_list", c_int, term_t, term_t, term_t)
PL_unify_nil = c_function("PL_unify_nil", c_int, term_t)
PL_unify_float = c_function("PL_unify_float", c_int, term_t, c_double)
PL_unify_int64 = c_function("PL_unify_int64", c_int, term_t, c_int64)
PL_unify_chars = c_function("PL_unify_chars", c_int, term_t, c_int, c_size_t, c_char_p)
PL_unify = c_function("PL_unify", c_int, term_t, term_t)
PL_chars_to_term = c_function("PL_chars_to_term", c_int, c_char_p, term_t)
PL_put_atom = c_function("PL_put_atom", c_int, term_t, atom_t)
PL_put_nil = c_function("PL_put_nil", c_int, term_t)
PL_cons_list = c_function("PL_cons_list", c_int, term_t, term_t, term_t)
PL_put_term_from_chars = c_function("PL_put_term_from_chars", c_int, term_t, c_int, c_size_t, c_char_p)
PL_raise_exception = c_function("PL_raise_exception", c_int, term_t)
PL_is_ground = c_function("PL_is_ground", c_int, term_t)
PL_is_acyclic = c_function("PL_is_acyclic", c_int, term_t)
PL_skip_list = c_function("PL_skip_list", c_int, term_t, term_t, POINTER(c_size_t))
PL_LIST, PL_PARTIAL_LIST, PL_CYCLIC_TERM, PL_NOT_A_LIST = 12, 41, 42, 43  # PL_skip_list() results
PL_exception = c_function("PL_exception", term_t, c_void_p)
PL_clear_exception = c_function("PL_clear_exception", None)

_CVT_TEXT = CVT_ATOM | CVT_STRING | BUF_STACK | REP_UTF8
_CVT_ANY = CVT_WRITEQ | BUF_STACK | REP_UTF8

_atoms: dict[str, int] = {}


class ConversionError(WrongType):
    """A Prolog argument of the wrong type: ``type_error(expected, culprit)``.

    ``expected`` is the type as Prolog text (a ground term: ``atom``,
    ``list(atom)``, ``number``, ``pair``, ...); ``culprit`` the offending term's
    text. When the culprit is a part of the argument (an element of a list),
    ``whole`` is the argument's text; ``described`` is how the message names
    what the argument should have been (default ``expected``). ``where`` (set by
    the bridge) names the argument, e.g. ``"argument 1 (Node)"``.
    """

    def __init__(self, expected: str, culprit: str, *, whole: str | None = None, described: str | None = None):
        super().__init__(expected, expected=expected, culprit=Raw(culprit))
        self.whole = whole
        self.described = described or expected

    def __str__(self):
        where = f"{self.where}: " if self.where else ""
        culprit = _shorten(self.culprit)
        if self.whole is None or self.whole == self.culprit:
            return f"{where}expected {self.described}, got {culprit}"
        article = "an" if self.expected[:1] in "aeiou" else "a"
        return f"{where}expected {self.described}, got {_shorten(self.whole)} ({culprit} is not {article} {self.expected})"


class Uninstantiated(ConversionError):
    """An input argument (or part of it) that is an unbound variable: ``instantiation_error``."""

    def __str__(self):
        where = f"{self.where} " if self.where else "an input argument "
        got = _shorten(self.whole if self.whole is not None else self.culprit)
        return f"{where}is not sufficiently instantiated (expected {self.described}, got {got})"


def _shorten(text: str, limit: int = 200) -> str:
    """A term's text for a message: at most ``limit`` characters (a huge list is cut, with ``...``)."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _bad(expected: str, whole: int, part: int | None = None, *, described: str | None = None):
    """The error for ``whole`` (a term ref) not being ``expected``, or for its sub-term ``part`` not being one.

    An unbound ``part`` (or ``whole``) is an :class:`Uninstantiated`.
    """
    if part is None or part == whole:
        cls = Uninstantiated if PL_term_type(whole) == PL_VARIABLE else ConversionError
        return cls(expected, term_text(whole), described=described)
    text = term_text(whole)
    if PL_term_type(part) == PL_VARIABLE:
        return Uninstantiated(expected, term_text(part), whole=text, described=described)
    return ConversionError(expected, term_text(part), whole=text, described=described)


def new_atom(text: str) -> int:
    """A (cached, registered for life) atom handle for ``text``."""
    a = _atoms.get(text)
    if a is None:
        raw = text.encode("utf-8")
        a = PL_new_atom(raw) if text.isascii() else PL_new_atom_mbchars(REP_UTF8, len(raw), raw)
        _atoms[text] = a
    return a


_PLAIN_START = set("abcdefghijklmnopqrstuvwxyz")
_PLAIN = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")


def quote_atom(text: str) -> str:
    """The text of ``text`` as a Prolog atom, quoted when it has to be.

    >>> quote_atom("west_n1"), quote_atom("Hello world"), quote_atom("it's"), quote_atom("[]")
    ('west_n1', "'Hello world'", "'it\\\\'s'", "'[]'")
    """
    if text and text[0] in _PLAIN_START and all(c in _PLAIN for c in text):
        return text
    body = text.replace("\\", "\\\\").replace("'", "\\'").replace("\n", "\\n").replace("\t", "\\t")
    return f"'{body}'"


def quote_string(text: str) -> str:
    """The text of ``text`` as a Prolog string (double quotes).

    These two are the only quoting of Python text into Prolog source: every goal
    built as text (the engine, the runs, the caps, the error terms) uses them.

    >>> print(quote_string('say "hi"\\n'))
    "say \\"hi\\"\\n"
    """
    body = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
    return f'"{body}"'


def _chars(t: int, flags: int) -> str | None:
    n = c_size_t()
    s = c_char_p()
    if not PL_get_nchars(t, byref(n), byref(s), flags):
        return None
    return ctypes.string_at(s, n.value).decode("utf-8")


def term_text(t: int) -> str:
    """Any term as its ``writeq`` text (variables as ``_G123``-style names)."""
    s = _chars(t, _CVT_ANY)
    if s is None:  # cyclic or otherwise unwritable: let Prolog say so
        return "<term>"
    return s


PL_get_atom = c_function("PL_get_atom", c_int, term_t, POINTER(atom_t))
PL_register_atom = c_function("PL_register_atom", None, atom_t)
_atom_box = atom_t()
_atom_ref = byref(_atom_box)
#: atom handle -> text, for atoms read from Prolog; each is registered (pinned) so its handle stays its own
_texts: dict[int, str] = {}


def get_atom(t: int, expected: str = "atom") -> str:
    """The text of an atom argument; ``ConversionError`` for anything else (strings included).

    One ctypes call for an atom seen before: the handle's text is cached (the
    atom is registered, so that atom garbage collection never reuses the handle).
    """
    if not PL_get_atom(t, _atom_ref):
        raise _bad(expected, t, t)
    a = _atom_box.value
    text = _texts.get(a)
    if text is None:
        n = c_size_t()
        s = PL_atom_nchars(a, byref(n))
        if s is None:  # a blob, not a text atom
            raise ConversionError(expected, term_text(t))
        text = _chars(t, CVT_ATOM | BUF_STACK | REP_UTF8)
        if text is None:  # [] (a reserved symbol, not an atom in SWI-Prolog 7 and later)
            raise ConversionError(expected, term_text(t))
        PL_register_atom(a)
        _texts[a] = text
    return text


def get_number(t: int, expected: str = "number") -> float | int:
    """An integer or float argument (integers stay ``int``)."""
    tt = PL_term_type(t)
    if tt == PL_INTEGER:
        v = c_int64()
        if PL_get_int64(t, byref(v)):
            return v.value
        return int(term_text(t))  # a big integer
    if tt == PL_FLOAT:
        d = c_double()
        PL_get_float(t, byref(d))
        return d.value
    raise _bad(expected, t, t)


def get_int(t: int, expected: str = "integer") -> int:
    """An integer argument."""
    if PL_term_type(t) != PL_INTEGER:
        raise _bad(expected, t, t)
    return get_number(t)


def walk_list(t: int, expected: str):
    """Yield the term refs of a proper list's elements (one ref, reused: valid until the next element).

    A partial list is an :class:`Uninstantiated`, anything else that is not a
    proper list (a cyclic list included) a ``type_error(expected, Whole)``,
    raised before the first element.
    """
    length = c_size_t()
    kind = PL_skip_list(t, 0, byref(length))  # the whole list first: a cyclic list is never walked
    if kind == PL_PARTIAL_LIST:
        raise Uninstantiated(expected, term_text(t))
    if kind != PL_LIST:
        raise ConversionError(expected, term_text(t))
    lst = PL_copy_term_ref(t)
    head = PL_new_term_ref()
    for _ in range(length.value):
        PL_get_list(lst, head, lst)
        yield head


def list_items(t: int, expected: str) -> list[int]:
    """The elements of a proper list, each in a fresh term ref; the list is checked whole first.

    As ``must_be(list(...), L)``: a partial list is an :class:`Uninstantiated`
    and a term that is not a list a ``type_error(expected, L)``, before any
    element is looked at.
    """
    out = []
    for h in walk_list(t, expected):
        out.append(PL_copy_term_ref(h))
    return out


_PLAIN_LIST = re.compile(r"\[[a-z][A-Za-z0-9_]*(?:,[a-z][A-Za-z0-9_]*)*\]")


def get_atom_list(t: int, expected: str = "list(atom)") -> list[str]:
    """A proper list of atoms (a path, a list of nodes).

    Fast path: the list's ``writeq`` text in one call; when every element is a
    plain (unquoted) atom it is split in Python. Anything else (quoted atoms,
    numbers, variables, a partial list) is read cell by cell: an unbound
    element is an :class:`Uninstantiated`, another non-atom element a
    ``type_error(atom, Element)``.
    """
    if PL_term_type(t) == PL_LIST_PAIR:
        text = _chars(t, _CVT_ANY)
        if text is not None and _PLAIN_LIST.fullmatch(text):
            return text[1:-1].split(",")
    out = []
    for h in list_items(t, expected):
        if PL_term_type(h) != PL_ATOM:
            raise _bad("atom", t, h, described=expected)
        out.append(_chars(h, CVT_ATOM | BUF_STACK | REP_UTF8))
    return out


def get_list(t: int, expected: str = "list") -> list:
    """A proper list, each element converted by :func:`get_value`."""
    return [get_value(h) for h in walk_list(t, expected)]


def compound_name_arity(t: int):
    name = atom_t()
    arity = c_size_t()
    if not PL_get_name_arity(t, byref(name), byref(arity)):
        return None, 0
    n = c_size_t()
    s = PL_atom_nchars(name.value, byref(n))
    return ctypes.string_at(s, n.value).decode("utf-8"), arity.value


def get_pairs(t: int, expected: str = "list(pair)") -> dict[str, float]:
    """A list of ``Kind-Weight`` pairs as a dict ``{kind: weight}`` (a later kind adds to an earlier;
    weights stay ``int`` or ``float`` as given, an integer too big for a float is infinite).

    Errors as ``must_be(list(pair), L)`` would give, then ``type_error(atom, K)``
    for a kind and ``type_error(number, W)`` for a weight of the wrong type.
    """
    out: dict[str, float] = {}
    arg = PL_new_term_ref()
    said = "list(Kind-Weight)"
    for h in list_items(t, expected):
        if PL_term_type(h) != PL_TERM or compound_name_arity(h) != ("-", 2):
            raise _bad("pair", t, h, described=said)
        PL_get_arg(1, h, arg)
        if PL_term_type(arg) != PL_ATOM:
            raise _bad("atom", t, arg, described=said)
        kind = _chars(arg, CVT_ATOM | BUF_STACK | REP_UTF8)
        PL_get_arg(2, h, arg)
        if PL_term_type(arg) not in (PL_INTEGER, PL_FLOAT):
            raise _bad("number", t, arg, described=said)
        w = get_number(arg)
        try:
            float(w)
        except OverflowError:  # a big integer
            w = math.copysign(math.inf, w)
        out[kind] = out.get(kind, 0) + w
    return out


def get_ground_text(t: int, expected: str = "callable") -> str:
    """A ground atom or compound term (not a list, string or number), as its ``writeq`` text."""
    tt = PL_term_type(t)
    if tt == PL_VARIABLE or not PL_is_ground(t):
        raise Uninstantiated(expected, term_text(t))
    if tt not in (PL_ATOM, PL_TERM):
        raise ConversionError(expected, term_text(t))
    return term_text(t)


def get_value(t: int):
    """A term as a Python value: atom and string -> ``str``, numbers, proper list -> ``list``,
    unbound variable -> ``None``, anything else (compound, dict, partial list) -> its ``writeq`` text."""
    tt = PL_term_type(t)
    if tt == PL_ATOM or tt == PL_STRING:
        return _chars(t, _CVT_TEXT)
    if tt == PL_INTEGER or tt == PL_FLOAT:
        return get_number(t)
    if tt == PL_VARIABLE:
        return None
    if tt == PL_NIL:
        return []
    if tt == PL_LIST_PAIR:
        try:
            return get_list(t)
        except ConversionError:  # partial list
            return term_text(t)
    return term_text(t)


# -- building -----------------------------------------------------------------


def unify_atom(t: int, text: str) -> int:
    """Unify ``t`` with the atom ``text``."""
    return PL_unify_atom(t, new_atom(text))


_quoted: dict[str, str] = {}


def quote_atom_cached(text: str) -> str:
    """:func:`quote_atom`, remembered (the same node ids are written again and again)."""
    q = _quoted.get(text)
    if q is None:
        q = _quoted[text] = quote_atom(text)
    return q


def unify_atom_list(t: int, items) -> int:
    """Unify ``t`` with a list of atoms.

    Measured (bench/bridge.py): building the list from its text in one
    ``PL_put_term_from_chars`` call is about 4x faster than 41 ctypes calls to
    ``PL_unify_list``/``PL_unify_atom`` for 20 atoms, because each ctypes call
    costs far more than parsing a short atom. Short lists go cell by cell.
    """
    if len(items) >= 3:
        raw = ("[" + ",".join([quote_atom_cached(x) for x in items]) + "]").encode("utf-8")
        tmp = PL_new_term_ref()
        if not PL_put_term_from_chars(tmp, REP_UTF8, len(raw), raw):
            raise ValueError(f"not a list of atoms: {items!r}")
        return PL_unify(t, tmp)
    return unify_atom_list_cells(t, items)


def unify_atom_list_cells(t: int, items) -> int:
    """Unify ``t`` with a list of atoms, cell by cell (``PL_unify_list``/``PL_unify_atom``)."""
    lst = PL_copy_term_ref(t)
    head = PL_new_term_ref()
    cache = _atoms
    for item in items:
        a = cache.get(item)
        if a is None:
            a = new_atom(item)
        if not PL_unify_list(lst, head, lst) or not PL_unify_atom(head, a):
            return 0
    return PL_unify_nil(lst)


def unify_number(t: int, value) -> int:
    """Unify ``t`` with an int or a float."""
    if isinstance(value, bool):
        value = int(value)
    if isinstance(value, int):
        return PL_unify_int64(t, value)
    value = float(value)
    if math.isinf(value) or math.isnan(value):
        return unify_text_term(t, "inf" if value > 0 else ("nan" if math.isnan(value) else "-inf"))
    return PL_unify_float(t, value)


def unify_string(t: int, text: str) -> int:
    """Unify ``t`` with the Prolog string ``text``."""
    raw = text.encode("utf-8")
    return PL_unify_chars(t, _PL_STRING_FLAG | REP_UTF8, len(raw), raw)


def unify_text_term(t: int, text: str) -> int:
    """Unify ``t`` with the term written as ``text`` (UTF-8, parsed by ``PL_put_term_from_chars``)."""
    tmp = PL_new_term_ref()
    raw = text.encode("utf-8")
    if not PL_put_term_from_chars(tmp, REP_UTF8, len(raw), raw):
        raise ValueError(f"not a Prolog term: {text!r}")
    return PL_unify(t, tmp)


def value_text(value) -> str:
    """The Prolog text of a Python value: str -> atom, numbers, lists/tuples -> lists, dict -> pairs."""
    if isinstance(value, str):
        return quote_atom(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isinf(value) or math.isnan(value):
            return "inf" if value > 0 else ("nan" if math.isnan(value) else "-inf")
        return repr(value)
    if isinstance(value, dict):
        return "[" + ",".join(f"{value_text(k)}-{value_text(v)}" for k, v in value.items()) + "]"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(value_text(v) for v in value) + "]"
    if value is None:
        return "[]"
    return quote_atom(str(value))


def unify_value(t: int, value) -> int:
    """Unify ``t`` with a Python value (see :func:`value_text`); fast paths for atoms, numbers, atom lists."""
    if isinstance(value, str):
        return unify_atom(t, value)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return unify_number(t, value)
    if isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value):
        return unify_atom_list(t, value)
    return unify_text_term(t, value_text(value))


def raise_term_text(text: str) -> int:
    """Raise the Prolog exception written as ``text``; returns 0 (what the foreign predicate must return)."""
    tmp = PL_new_term_ref()
    raw = text.encode("utf-8")
    if not PL_put_term_from_chars(tmp, REP_UTF8, len(raw), raw):
        PL_chars_to_term(b"error(tacnav_error(internal,'unwritable error term'),_)", tmp)
    return PL_raise_exception(tmp)


def parses(text: str) -> bool:
    """Whether ``text`` reads as a Prolog term."""
    t = PL_new_term_ref()
    raw = text.encode("utf-8")
    return bool(PL_put_term_from_chars(t, REP_UTF8, len(raw), raw))


def parses_ground(text: str) -> bool:
    """Whether ``text`` reads as a ground Prolog term."""
    t = PL_new_term_ref()
    raw = text.encode("utf-8")
    return bool(PL_put_term_from_chars(t, REP_UTF8, len(raw), raw)) and bool(PL_is_ground(t))


# -- foreign predicates -----------------------------------------------------------

#: the C type of a foreign predicate's body: ``(t0, arity, control) -> foreign_t`` (``PL_FA_VARARGS``)
FOREIGN_CALLBACK = ctypes.CFUNCTYPE(foreign_t, term_t, c_int, c_void_p)
_PL_FA_VARARGS = 0x08
_PL_register_foreign_in_module = c_function(
    "PL_register_foreign_in_module", c_int, c_char_p, c_char_p, c_int, c_void_p, c_int)


def register_foreign(module: str, name: str, arity: int, body) -> object:
    """Make ``module:name/arity`` a foreign predicate whose body is the Python callable ``body(t0, arity, control)``.

    ``t0`` is the term ref of the first argument (the others follow it). Returns
    the C callback, which the caller must keep alive as long as the predicate
    may be called. Most code wants :meth:`reasoner.bridge.engine.Engine.register`,
    which reads and builds the arguments by their types and raises Python errors
    as Prolog error terms; this is the raw layer it stands on.
    """
    cb = FOREIGN_CALLBACK(body)
    if not _PL_register_foreign_in_module(module.encode(), name.encode(), arity, ctypes.cast(cb, c_void_p),
                                          _PL_FA_VARARGS):
        raise RuntimeError(f"could not register the foreign predicate {module}:{name}/{arity}")
    return cb

"""The common checks of values read from files and arguments: numbers, ranges, strings, choices.

Every check returns the value it accepted (a number as a ``float``, or an
``int`` with ``integer=True``) or raises the caller's error with a one-line
message that names the element: ``f"{element}{sep}{what is wrong}"`` (``sep``
is ``": "`` unless the caller's style is ``"x must be ..."``). ``error`` makes
the exception from the message: a class of :mod:`planning.errors` (default
:class:`~planning.errors.InvalidValue`, whose ``domain`` and ``culprit`` are
then filled in for the bridge) or any callable (a map file's writer that adds
``file:line`` and raises).

>>> number(3, "people", positive=True, integer=True, high=1000)
3
>>> number(-1, "events[0].at", nonneg=True, high=1e8)
Traceback (most recent call last):
...
planning.errors.InvalidValue: events[0].at: must not be negative, not -1
>>> number(1.5, "where", low=0, high=1, bound="between 0 and 1")
Traceback (most recent call last):
...
planning.errors.InvalidValue: where: must be between 0 and 1, not 1.5
>>> one_of("clever", ("smart", "dumb"), "navlevel")
Traceback (most recent call last):
...
planning.errors.InvalidValue: navlevel: 'clever' is not one of smart, dumb
"""

from __future__ import annotations

import math
from typing import Callable, Iterable

from .errors import InvalidValue
from .yamlio import shown

__all__ = ["is_number", "number", "non_empty_string", "one_of", "pair"]

Error = Callable[[str], BaseException]


def is_number(value) -> bool:
    """A finite real number (an ``int`` or a ``float``; not a ``bool``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    return isinstance(value, int) or math.isfinite(value)


def _raise(error: Error, message: str, domain, culprit):
    exc = error(message)  # a writer that adds file:line raises here itself
    if isinstance(exc, InvalidValue):
        if exc.domain is None:
            exc.domain = domain
        if exc.culprit is None:
            exc.culprit = culprit
    raise exc


def _top(high) -> str:
    return str(high) if isinstance(high, int) else f"{high:g}"


def number(value, element: str = "", *, integer: bool = False, positive: bool = False, nonneg: bool = False,
           low=None, high=None, bound: str | None = None, what: str | None = None, sep: str = ": ",
           error: Error = InvalidValue):
    """``value`` if it is a finite number (an integer with ``integer``) within the bounds asked, else raise.

    The checks, in order, and what the message says:

    * a finite number, not a bool: ``must be a number`` (``an integer``; or ``what``);
    * ``positive``: ``must be positive``; ``nonneg``: ``must not be negative``;
    * ``low``: ``value >= low``; ``high``: ``abs(value) <= high``, or ``value <= high``
      when ``low`` is given: ``must be {bound}`` (default ``at most H`` when the value
      cannot be negative, ``between -H and H`` otherwise; ``at least L``).

    Returns the value as an ``int`` with ``integer``, else as a ``float``.
    """
    start = f"{element}{sep}" if element else ""
    ok = is_number(value) and not (integer and isinstance(value, float) and not value.is_integer())
    if not ok:
        _raise(error, f"{start}must be {what or ('an integer' if integer else 'a number')}, not {shown(value)}",
               "integer" if integer else "finite_number", value)
    if positive and value <= 0:
        _raise(error, f"{start}must be positive, not {shown(value)}", "positive_number", value)
    if nonneg and value < 0:
        _raise(error, f"{start}must not be negative, not {shown(value)}", "not_less_than_zero", value)
    if low is not None and value < low:
        default = f"at least {_top(low)}" if high is None else f"between {_top(low)} and {_top(high)}"
        _raise(error, f"{start}must be {bound or default}, not {shown(value)}", "range", value)
    if high is not None and (value > high if low is not None else abs(value) > high):
        if bound is None:
            low_text = _top(low) if low is not None else f"-{_top(high)}"
            bound = f"at most {_top(high)}" if positive or nonneg else f"between {low_text} and {_top(high)}"
        _raise(error, f"{start}must be {bound}, not {shown(value)}", "range", value)
    return int(value) if integer else float(value)


def pair(value, element: str = "", *, what: str = "a pair", sep: str = ": ", error: Error = InvalidValue):
    """``value`` as a tuple if it is a list or tuple of two items, else raise (``must be {what}``)."""
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        start = f"{element}{sep}" if element else ""
        _raise(error, f"{start}must be {what}, not {shown(value)}", "pair", value)
    return tuple(value)


def non_empty_string(value, element: str = "", *, what: str = "a non-empty string", sep: str = ": ",
                     error: Error = InvalidValue) -> str:
    """``value`` if it is a non-empty ``str``, else raise (``must be {what}``)."""
    if not isinstance(value, str) or not value:
        start = f"{element}{sep}" if element else ""
        _raise(error, f"{start}must be {what}, not {shown(value)}", "non_empty_atom", value)
    return value


def one_of(value, choices: Iterable, element: str = "", *, sep: str = ": ", error: Error = InvalidValue):
    """``value`` if it is one of ``choices``, else raise (``X is not one of a, b``)."""
    choices = tuple(choices)
    if not (isinstance(value, (str, int, float)) and value in choices):
        start = f"{element}{sep}" if element else ""
        _raise(error, f"{start}{shown(value)} is not one of {', '.join(map(str, choices))}",
               ("oneof", list(choices)), value)
    return value

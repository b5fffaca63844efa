"""Reading the YAML files tacnav takes from its users: maps, scenarios, scenario families.

Every such file goes through :func:`load_yaml`, whatever it holds: a hostile file
gets a one-line error naming the file (and the line and key where known), never a
traceback, and costs bounded time and memory. The limits:

- a file is at most :data:`MAX_BYTES` (2 MiB) long, read as UTF-8 (a bad byte is
  reported with its line and byte offset);
- collections nest at most :data:`MAX_DEPTH` (32) deep, aliases expanded;
- anchors and aliases (``&a``, ``*a``, ``<<: *a``) may be used, but all the
  aliases of a file together may stand for at most :data:`ALIAS_BUDGET`
  (10,000) nodes (scalars, lists and mappings, counted as if each alias were
  written out), and an alias may not refer to the node that contains it: an
  alias bomb ("billion laughs") is refused before anything is built;
- a mapping that writes a key twice is refused, naming the line of both
  (``duplicates="keep"`` leaves the check to the caller, as maps do to word it
  per element);
- YAML 1.2 floats are numbers: ``1e3``, ``-2.5E-1`` (PyYAML's YAML 1.1 reading
  takes them for strings), besides YAML 1.1's ``1.0e+3``, ``.5``, ``.inf``, ``.nan``.

The limits are checked on the parser's event stream, without recursion, before a
single object is constructed; the document is then built with libyaml's parser
when PyYAML has it (about 7 times faster), else PyYAML's own. A document that is
plain data (mappings, lists and untagged scalars: no anchor, alias, tag or merge
key, within the depth limit; every map and scenario tacnav ships) is built in that
same single pass over the events instead, with the same resolver and constructors,
in less time than PyYAML's own ``yaml.load`` takes: the first sign of anything else,
an error included, sends the text the careful way, which checks and reports it.

Examples
--------
>>> load_text("a: 1e3\\nb: [-2.5E-1, x]\\n", "f.yaml")
{'a': 1000.0, 'b': [-0.25, 'x']}
>>> load_text("a: 1\\nb: 2\\na: 3\\n", "f.yaml")
Traceback (most recent call last):
...
planning.errors.MapFormatError: f.yaml:3: key 'a' is written twice (first at line 1)
>>> load_text("a: &x [1, 2]\\nb: [*x, *x]\\n", "f.yaml")
{'a': [1, 2], 'b': [[1, 2], [1, 2]]}
"""

from __future__ import annotations

import re
import reprlib
from pathlib import Path

import yaml
from yaml.constructor import ConstructorError, SafeConstructor

from .errors import MapFormatError

__all__ = ["MAX_BYTES", "MAX_DEPTH", "ALIAS_BUDGET", "load_yaml", "load_text", "shown"]

#: The longest YAML file tacnav reads, in bytes (a 10,000-area map is about 1.3 MB).
MAX_BYTES = 2 * 1024 * 1024
#: How deep lists and mappings may nest (tacnav's files need 7).
MAX_DEPTH = 32
#: How many nodes all the aliases of one file may stand for together.
ALIAS_BUDGET = 10_000

_BASE = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_MAP_TAG = "tag:yaml.org,2002:map"
_MERGE_TAG = "tag:yaml.org,2002:merge"


def shown(value, limit: int = 60) -> str:
    """``repr(value)`` cut short (strings, long lists, deep nesting, big integers), for messages.

    >>> shown("x" * 100)
    "'xxxxxxxxxxxxxxxxxxxxxxxxx...xxxxxxxxxxxxxxxxxxxxxxxxxx'"
    >>> shown([[[[1]]]], 20), shown(list(range(100)))
    ('[[[...]]]', '[0, 1, 2, 3, 4, 5, ...]')
    """
    try:
        text = _REPR.repr(value)
    except ValueError:  # an int of more than 4300 digits has no repr
        text = f"<an integer of {value.bit_length()} bits>" if isinstance(value, int) else f"<a {type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxstring, _REPR.maxlong, _REPR.maxother = 3, 56, 40, 56
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 6


class _Located(dict):
    """A YAML mapping that remembers where it was written.

    ``line`` is the 1-based line of the mapping, ``key_lines`` the line of each
    key and ``duplicates`` the keys written twice, as (key, line, first_line):
    YAML itself keeps the last of two equal keys without a word.
    """

    line: int | None = None

    def __init__(self, *args, **kwargs):  # dict's signature: copies (dataclasses.asdict, copy) make one
        super().__init__(*args, **kwargs)
        self.key_lines: dict = {}
        self.duplicates: list = []


class SafeYamlLoader(_BASE):
    """A safe YAML loader (libyaml's when available): :class:`_Located` mappings, YAML 1.2 floats.

    Use it through :func:`load_yaml` or :func:`load_text`, which check the
    limits first; on its own it bounds nothing.
    """


def _construct_located_map(loader, node):
    data = _Located()
    data.line = node.start_mark.line + 1
    yield data
    own = {id(k) for k, _ in node.value if k.tag != _MERGE_TAG}
    loader.flatten_mapping(node)  # merge keys (<<: *anchor) first, then the mapping's own keys
    own_keys = set()
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise ConstructorError(
                "while constructing a mapping", node.start_mark, "found an unhashable key", key_node.start_mark
            ) from None
        value = loader.construct_object(value_node, deep=True)
        line = key_node.start_mark.line + 1
        if key in own_keys:
            data.duplicates.append((key, line, data.key_lines[key]))
        else:
            data.key_lines[key] = line
        if id(key_node) in own:
            own_keys.add(key)
        data[key] = value


def _guarded(construct, what):
    # Python's int() refuses more than 4300 digits, datetime refuses month 13: a ValueError, not a YAMLError.
    def guarded(loader, node):
        try:
            return construct(loader, node)
        except (ValueError, OverflowError) as exc:
            raise ConstructorError(None, None, f"{shown(node.value)} is not a valid {what} ({str(exc).split(':')[0]})",
                                   node.start_mark) from None
    return guarded


SafeYamlLoader.add_constructor(_MAP_TAG, _construct_located_map)
SafeYamlLoader.add_constructor("tag:yaml.org,2002:int", _guarded(SafeConstructor.construct_yaml_int, "integer"))
SafeYamlLoader.add_constructor("tag:yaml.org,2002:float", _guarded(SafeConstructor.construct_yaml_float, "number"))
SafeYamlLoader.add_constructor("tag:yaml.org,2002:timestamp",
                               _guarded(SafeConstructor.construct_yaml_timestamp, "date"))
# YAML 1.2's floats that YAML 1.1 does not have (1e3, 1.0e3, -2.5E-1); checked after YAML 1.1's
# own resolvers, so every scalar that was an int or a float stays one.
SafeYamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def _path(stack, limit=6) -> str:
    """The key path of the node being read: ``events[2].crowd.people``; a stack entry is
    ``[is_mapping, key or index, at_key]``."""
    parts = []
    for is_map, key, at_key in stack:
        if is_map:
            if at_key:
                break  # inside a key, or between keys: the path so far
            parts.append(f".{key}" if isinstance(key, str) else f"[{shown(key, 20)}]")
        else:
            parts.append(f"[{key}]")
    if len(parts) > limit:
        parts = parts[:limit] + ["..."]
    return "".join(parts).lstrip(".")


def _check_limits(text: str, fail) -> None:
    """Walk the event stream once, without recursion: nesting depth and aliases (budget, recursion, undefined).

    ``count`` counts the nodes read so far, an alias counting as the nodes it
    stands for; an anchored node stands for the count it added, and for the
    depth it reached below itself (``deep``).
    """
    loader = SafeYamlLoader(text)
    anchors: dict[str, tuple[int, int]] = {}  # anchor -> (nodes it stands for, nesting height)
    opened: list = []  # for each open collection: None, or (anchor, count at its start, deep before it)
    stack: list[list] = []  # for each open collection: [is_mapping, key or index, at_key]
    count = expanded = deep = 0
    scalar, alias = yaml.ScalarEvent, yaml.AliasEvent
    starts = {yaml.SequenceStartEvent: False, yaml.MappingStartEvent: True}
    ends = (yaml.SequenceEndEvent, yaml.MappingEndEvent)

    def where(ev, message, mark=None):
        path = _path(stack)
        mark = mark or ev.start_mark
        fail(f"{path}: {message}" if path else message, mark.line + 1 if mark else None)

    try:
        while True:
            try:
                ev = loader.get_event()
            except yaml.YAMLError as exc:
                if "nesting depth" not in str(getattr(exc, "problem", "")):
                    raise
                # libyaml's own limit (1000 levels), met while its scanner reads ahead of the parser
                where(None, f"lists and mappings nest deeper than {MAX_DEPTH} levels",
                      getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None))
            kind = type(ev)
            if kind is scalar or kind is alias:
                if kind is scalar:
                    count += 1
                    if ev.anchor is not None:
                        anchors[ev.anchor] = (1, 0)
                else:
                    name = ev.anchor
                    if any(o is not None and o[0] == name for o in opened):
                        where(ev, f"alias *{name} refers to a node that contains it (a recursive alias)")
                    if name not in anchors:
                        where(ev, f"YAML does not parse: found undefined alias *{name}")
                    size, height = anchors[name]
                    count += size
                    expanded += size
                    if expanded > ALIAS_BUDGET:
                        where(ev, f"aliases stand for more than {ALIAS_BUDGET} nodes (alias *{name} here); "
                                  "a YAML alias bomb is refused")
                    if len(stack) + height > MAX_DEPTH:
                        where(ev, f"alias *{name} makes lists and mappings nest deeper than {MAX_DEPTH} levels")
                    deep = max(deep, len(stack) + height)
                if stack:
                    top = stack[-1]
                    if top[0]:
                        if top[2]:
                            top[1] = ev.value if kind is scalar else f"*{ev.anchor}"
                        top[2] = not top[2]
                    else:
                        top[1] += 1
            elif kind in starts:
                if len(stack) >= MAX_DEPTH:
                    where(ev, f"lists and mappings nest deeper than {MAX_DEPTH} levels")
                count += 1
                if ev.anchor is None:
                    opened.append(None)
                else:
                    opened.append((ev.anchor, count, deep))
                    deep = len(stack)
                is_map = starts[kind]
                stack.append([True, None, True] if is_map else [False, 0, False])
                deep = max(deep, len(stack))
            elif kind in ends:
                stack.pop()
                o = opened.pop()
                if o is not None:
                    anchor, first, before = o
                    anchors[anchor] = (count - first + 1, deep - len(stack))
                    deep = max(deep, before)
                if stack:
                    top = stack[-1]
                    if top[0]:
                        top[2] = not top[2]
                    else:
                        top[1] += 1
            elif kind is yaml.StreamEndEvent:
                return
    finally:
        loader.dispose()


class _Unusual(Exception):
    """The document is not plain data: :func:`_plain_data` leaves it to the careful path."""


_STR_TAG = "tag:yaml.org,2002:str"
#: The scalar tags :func:`_plain_data` builds itself (with the loader's own constructors).
_PLAIN_SCALARS = frozenset(
    "tag:yaml.org,2002:" + t for t in ("int", "float", "bool", "null")
)


def _plain_data(text: str):
    """The document built in one pass over the parser's events, when it is plain data: one
    document of mappings, lists and untagged strings, numbers, booleans and nulls, no anchor,
    alias, tag, merge key, collection as a key, nor nesting deeper than :data:`MAX_DEPTH`.

    It is exactly what :func:`_check_limits` then ``get_single_data`` give (the same resolver
    and constructors, the same lines and duplicate keys), in about half the time; anything
    else (including every error) raises :class:`_Unusual`, and the caller takes the careful
    path, which checks and reports it.
    """
    loader = SafeYamlLoader(text)
    try:
        return _build_plain(loader)
    except yaml.YAMLError:
        raise _Unusual from None
    finally:
        loader.dispose()


def _build_plain(loader):
    get, resolve = loader.get_event, loader.resolve
    constructors = loader.yaml_constructors
    scalar_event, map_start, seq_start = yaml.ScalarEvent, yaml.MappingStartEvent, yaml.SequenceStartEvent
    ends = (yaml.MappingEndEvent, yaml.SequenceEndEvent)
    scalar_node = yaml.ScalarNode
    known: dict = {}  # (value, implicit) -> the scalar's object (immutable, so shared)
    # one frame per open collection: [container, is_mapping, key, key line, keys seen]
    stack: list = []
    docs = 0
    root = None
    while True:
        ev = get()
        kind = type(ev)
        if kind is scalar_event:
            if ev.anchor is not None or ev.tag is not None:
                raise _Unusual
            token = (ev.value, ev.implicit)
            value = known.get(token, _Unusual)
            if value is _Unusual:
                tag = resolve(scalar_node, ev.value, ev.implicit)
                if tag == _STR_TAG:
                    value = ev.value
                elif tag in _PLAIN_SCALARS:
                    node = scalar_node(tag, ev.value, ev.start_mark, ev.end_mark, ev.style)
                    value = constructors[tag](loader, node)
                else:
                    raise _Unusual
                known[token] = value
        elif kind is map_start or kind is seq_start:
            if ev.anchor is not None or ev.tag is not None or len(stack) >= MAX_DEPTH:
                raise _Unusual
            if stack and stack[-1][1] and stack[-1][2] is _Unusual:
                raise _Unusual  # a collection as a key
            if kind is map_start:
                data = _Located()
                data.line = ev.start_mark.line + 1
                stack.append([data, True, _Unusual, 0, set()])
            else:
                stack.append([[], False])
            continue
        elif kind in ends:
            value = stack.pop()[0]
        elif kind is yaml.DocumentStartEvent:
            docs += 1
            if docs > 1:
                raise _Unusual
            continue
        elif kind is yaml.StreamEndEvent:
            if docs != 1:
                raise _Unusual
            return root
        elif kind is yaml.AliasEvent:
            raise _Unusual
        else:  # the stream's start, the document's end
            continue
        if not stack:
            root = value
            continue
        top = stack[-1]
        if not top[1]:
            top[0].append(value)
        elif top[2] is _Unusual:  # a key
            try:
                hash(value)
            except TypeError:
                raise _Unusual from None
            top[2], top[3] = value, ev.start_mark.line + 1
        else:  # its value, recorded as _construct_located_map does
            data, key, line, seen = top[0], top[2], top[3], top[4]
            if key in seen:
                data.duplicates.append((key, line, data.key_lines[key]))
            else:
                data.key_lines[key] = line
                seen.add(key)
            data[key] = value
            top[2] = _Unusual


def _refuse_duplicates(data, fail) -> None:
    """Raise for the first mapping (in file order) that writes a key twice; no recursion."""
    todo, seen = [(data, "")], set()
    while todo:
        value, path = todo.pop()
        if id(value) in seen:
            continue
        seen.add(id(value))
        if isinstance(value, dict):
            for key, line, first in getattr(value, "duplicates", ()):
                fail(f"{path + ': ' if path else ''}key {shown(key)} is written twice (first at line {first})", line)
            children = [(v, f"{path}.{k}" if path else str(k)) for k, v in value.items()]
        elif isinstance(value, list):
            children = [(v, f"{path}[{i}]") for i, v in enumerate(value)]
        else:
            continue
        todo.extend(reversed(children))


def _yaml_problem(exc, text) -> tuple[str, int | None]:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    problem = getattr(exc, "problem", None) or getattr(exc, "reason", None) or str(exc).splitlines()[0]
    if mark is not None:
        line = mark.line + 1
    elif isinstance(getattr(exc, "position", None), int):  # a ReaderError (a control character)
        line = text.count("\n", 0, exc.position) + 1
    else:
        line = None
    return " ".join(str(problem).split()), line


def load_text(text: str, source: str = "<string>", *, error=MapFormatError, duplicates: str = "refuse"):
    """Parse YAML text within the limits of this module; raise ``error("SOURCE:LINE: ...")``.

    Parameters
    ----------
    text : str
        The document.
    source : str
        Its name in messages (a file path).
    error : type
        The exception class to raise (one line, ``SOURCE[:LINE]: [KEY: ]PROBLEM``).
    duplicates : {"refuse", "keep"}
        ``"keep"`` leaves keys written twice in each mapping's ``duplicates``
        for the caller to report (the last value wins).

    Returns
    -------
    The document; its mappings are ``dict`` subclasses that know their lines.
    """

    def fail(message, line=None):
        raise error(f"{source}:{line}: {message}" if line else f"{source}: {message}")

    if len(text) > MAX_BYTES:
        fail(f"the text is longer than {MAX_BYTES} characters")
    try:
        data = _plain_data(text)
    except _Unusual:
        pass
    else:
        if duplicates == "refuse":
            _refuse_duplicates(data, fail)
        return data
    try:
        _check_limits(text, fail)
        loader = SafeYamlLoader(text)
        try:
            data = loader.get_single_data()
        finally:
            loader.dispose()
    except yaml.YAMLError as exc:
        problem, line = _yaml_problem(exc, text)
        fail(f"YAML does not parse: {problem}", line)
    except RecursionError:  # not expected within MAX_DEPTH; a safety net all the same
        fail(f"lists and mappings nest too deep (the limit is {MAX_DEPTH} levels)")
    if duplicates == "refuse":
        _refuse_duplicates(data, fail)
    return data


def read_text(path, *, error=MapFormatError, what: str = "YAML") -> str:
    """The text of ``path`` within this module's limits (size, UTF-8), for any file format.

    Errors are one line: ``FILE: cannot read map file (No such file or directory)``,
    ``FILE:LINE: map file is not UTF-8 text: byte 0xe9 at offset 57 (invalid continuation byte)``.
    """
    path = Path(path)
    try:
        with open(path, "rb") as f:
            raw = f.read(MAX_BYTES + 1)  # a FIFO or /dev/zero does not get to fill the memory
    except OSError as exc:
        raise error(f"{path}: cannot read {what} file ({exc.strerror or exc})") from None
    if len(raw) > MAX_BYTES:
        raise error(f"{path}: {what} file is longer than {MAX_BYTES} bytes (the limit of a file tacnav reads)")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise error(f"{path}:{line}: {what} file is not UTF-8 text: byte 0x{raw[exc.start]:02x} "
                    f"at offset {exc.start} ({exc.reason})") from None


def load_yaml(path, *, error=MapFormatError, what: str = "YAML", duplicates: str = "refuse"):
    """Read and parse a YAML file within the limits of this module.

    ``what`` names the kind of file in messages (``map``, ``scenario``,
    ``family``); see :func:`read_text` for the reading and :func:`load_text`
    for the rest: ``FILE:LINE: description: aliases stand for more than 10000 nodes ...``.
    """
    text = read_text(path, error=error, what=what)
    return load_text(text, str(path), error=error, duplicates=duplicates)

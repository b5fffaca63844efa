"""Map formats of the ecosystem: tacnav maps written as, and read from, other tools' files.

One module per format, each with ``NAME``, ``SUFFIX``, ``export_map(m) -> dict``,
``export_text(m) -> str`` and an importer; :data:`FORMATS` finds them by name:

========================  ==========================================================
``nav2-route``            Nav2 Route Server graph, GeoJSON (:mod:`.nav2_route`)
``tmap2``                 LCAS topological navigation map, YAML (:mod:`.tmap2`)
``pyrobosim``             pyrobosim world, YAML (:mod:`.pyrobosim`)
========================  ==========================================================

:func:`import_map` reads a file of a format and validates the result as a map
file is validated (:class:`~planning.errors.MapFormatError`, one line naming the
file, line and element). :func:`check_map_file` validates a tacnav map file and
reports every problem, not only the first. What each format keeps and loses:
``docs/map-format.md``.

Examples
--------
>>> from planning.map import load_map
>>> m = load_map("scenarios/maps/irst.yaml")
>>> text = export_text(m, "tmap2")
>>> back, notes = import_text(text, "tmap2", source="irst.tmap2")
>>> map_to_dict(back) == map_to_dict(m)
True
"""

from __future__ import annotations

import itertools
from pathlib import Path

from ..errors import MapFormatError
from ..map import TopoMap, map_from_dict
from ..yamlio import _Located, load_text, load_yaml, read_text
from . import nav2_route, pyrobosim, tmap2
from .common import Draft, dump_map_yaml, identifier, map_to_dict

__all__ = ["FORMATS", "export_text", "import_text", "import_map", "check_map_file", "map_problems",
           "map_to_dict", "dump_map_yaml", "Draft"]

#: format name -> its module
FORMATS = {mod.NAME: mod for mod in (nav2_route, tmap2, pyrobosim)}


def _format(name: str):
    try:
        return FORMATS[name]
    except KeyError:
        raise ValueError(f"unknown map format {name!r} (known: {', '.join(FORMATS)})") from None


def export_text(m: TopoMap, fmt: str) -> str:
    """The map as the text of a file of format ``fmt`` (a name of :data:`FORMATS`)."""
    return _format(fmt).export_text(m)


def _draft(text: str, fmt: str, source: str, name: str) -> Draft:
    mod = _format(fmt)
    if mod is nav2_route:
        return nav2_route.import_text(text, source, name=name)
    data = load_text(text, source, error=MapFormatError)
    return mod.import_data(data, source, name=name)


def _stem_name(source) -> str:
    stem = Path(str(source)).name.split(".")[0]
    return identifier(stem) if stem else "imported"


def import_text(text: str, fmt: str, *, source: str = "<string>") -> tuple[TopoMap, list[str]]:
    """Read the text of a file of format ``fmt`` as a validated map; return it and the notes
    (what was left out). Raises :class:`~planning.errors.MapFormatError`, one line."""
    draft = _draft(text, fmt, source, _stem_name(source))
    return draft.build(), draft.notes


def import_map(path, fmt: str) -> tuple[TopoMap, list[str]]:
    """Read a file of format ``fmt`` as a validated map (see :func:`import_text`); the file is read
    within the limits of :mod:`planning.yamlio` (size, UTF-8, and for YAML nesting and aliases)."""
    path = Path(path)
    mod = _format(fmt)
    if mod is nav2_route:
        text = read_text(path, error=MapFormatError, what=fmt)
        draft = nav2_route.import_text(text, str(path), name=_stem_name(path))
    else:
        data = load_yaml(path, error=MapFormatError, what=fmt)
        draft = mod.import_data(data, str(path), name=_stem_name(path))
    return draft.build(), draft.notes


# -- every problem of a map file -------------------------------------------------------------


def _sub(mapping, keys) -> _Located:
    """A copy of a located mapping with only ``keys``, their lines and their duplicates."""
    out = _Located((k, mapping[k]) for k in keys if k in mapping)
    out.line = getattr(mapping, "line", None)
    out.key_lines = {k: v for k, v in getattr(mapping, "key_lines", {}).items() if k in out}
    out.duplicates = [d for d in getattr(mapping, "duplicates", ()) if d[0] in out]
    return out


def _problem(data, source):
    try:
        map_from_dict(data, source=source)
    except MapFormatError as exc:
        return str(exc)
    return None


def _first_failing(items, attempt):
    """The index of the first item from which ``attempt(items[:k + 1])`` fails (it fails on all of them)."""
    lo, hi = 0, len(items) - 1  # attempt(items[:hi + 1]) fails; find the smallest such hi
    while lo < hi:
        mid = (lo + hi) // 2
        if attempt(items[: mid + 1]) is None:
            lo = mid + 1
        else:
            hi = mid
    return lo


def map_problems(data, source: str) -> list[str]:
    """Every problem of a parsed map file, each as :func:`planning.map.map_from_dict` words it.

    Each top-level key, each node and each arc is checked on its own (an arc with
    its two nodes), then the nodes together (an object in two nodes) and the arcs
    together (an arc declared twice); an arc touching a node that has a problem of
    its own is not checked. ``[]`` when the map is valid.

    >>> for p in map_problems({"nodes": {"a": {"type": "hall", "x": 0, "y": 0, "size": [1, 1]},
    ...         "b": {"type": "room", "x": 0, "y": 1, "size": [1, -1]}}, "colour": 1}, "m.yaml"):
    ...     print(p)
    m.yaml: unknown top-level key 'colour' (known: arcs, crowding_expiry, learning_rate, name, nodes)
    m.yaml: node a: unknown node type 'hall' (known: corridor, open_space, room, cross)
    m.yaml: node b: size dy must be positive, not -1
    """
    first = _problem(data, source)
    if first is None:
        return []
    if not isinstance(data, dict):
        return [first]
    problems: list[str] = []
    named = set(data.get("nodes") or ()) if isinstance(data.get("nodes"), dict) else set()
    for arc in data.get("arcs") if isinstance(data.get("arcs"), list) else ():
        if isinstance(arc, dict):
            named |= {v for v in (arc.get("from"), arc.get("to")) if isinstance(v, str)}
    stub_id = next(f"stub{i}" for i in itertools.count() if f"stub{i}" not in named)  # a node no one names
    stub = {stub_id: {"type": "room", "x": 0, "y": 0, "size": [1, 1]}}
    name = {"name": "stub"}

    def add(p):
        if p is not None and p not in problems:
            problems.append(p)

    # the top-level keys, each on its own
    if "name" not in data:
        add(_problem({"nodes": stub}, source))
    for key in data:
        if key not in ("nodes", "arcs"):
            top = _sub(data, [key])
            if key != "name":
                top["name"] = "stub"
            top["nodes"] = stub
            add(_problem(top, source))
    for key, line, firstline in getattr(data, "duplicates", ()):
        if key in ("nodes", "arcs"):
            add(f"{source}:{line}: top-level key {key!r} is written twice (first at line {firstline})")
    nodes = data.get("nodes")
    if not isinstance(nodes, dict) or not nodes:
        top = _sub(data, ["nodes"])
        top["name"] = "stub"
        add(_problem(top, source))
        return problems or [first]
    good = []
    for nid in nodes:
        p = _problem({**name, "nodes": _sub(nodes, [nid])}, source)
        add(p)
        if p is None:
            good.append(nid)
    valid = list(good)
    # across nodes: an object in two of them
    while good:
        p = _problem({**name, "nodes": _sub(nodes, good)}, source)
        if p is None:
            break
        k = _first_failing(good, lambda part: _problem({**name, "nodes": _sub(nodes, part)}, source))
        add(_problem({**name, "nodes": _sub(nodes, good[: k + 1])}, source))
        del good[k]
    arcs = data.get("arcs")
    if arcs is None:
        return problems
    if not isinstance(arcs, list):
        add(_problem({**name, "nodes": _sub(nodes, good) or stub, "arcs": arcs}, source))  # its one problem
        return problems
    # the arcs: each with its two nodes (those valid on their own; their objects play no part)
    ok = set(valid)
    plain = _sub(nodes, valid)
    for nid in valid:
        attrs = plain[nid]
        if isinstance(attrs, dict) and "objects" in attrs:
            bare = _Located((k, v) for k, v in attrs.items() if k != "objects")
            bare.line, bare.key_lines = getattr(attrs, "line", None), dict(getattr(attrs, "key_lines", {}))
            plain[nid] = bare
    checked = []
    for i, arc in enumerate(arcs, 1):
        ends = [arc.get(k) for k in ("from", "to")] if isinstance(arc, dict) else []
        ends = [e for e in ends if isinstance(e, str)]
        if any(e in nodes and e not in ok for e in ends):
            continue  # its node has a problem of its own
        if len(ends) == 2 and all(e in ok for e in ends):
            part = _sub(plain, ends)
        else:  # an end that is no node: every node (and object) is there for the suggestion
            part = _sub(nodes, good) or stub
        p = _problem({**name, "nodes": part, "arcs": [arc]}, source)
        if p is not None:
            add(p.replace(": arc 1: ", f": arc {i}: ", 1))
        else:
            checked.append(arc)
    # across arcs: an arc declared twice
    while checked:
        attempt = lambda part: _problem({**name, "nodes": plain, "arcs": part}, source)  # noqa: E731
        p = attempt(checked)
        if p is None:
            break
        k = _first_failing(checked, attempt)
        add(attempt(checked[: k + 1]))
        del checked[k]
    return problems or [first]


def check_map_file(path) -> list[str]:
    """Every problem of a tacnav map file (see :func:`map_problems`); a file that does not parse is one."""
    try:
        data = load_yaml(path, error=MapFormatError, what="map", duplicates="keep")
    except MapFormatError as exc:
        return [str(exc)]
    return map_problems(data, str(path))

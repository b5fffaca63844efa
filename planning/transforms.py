"""Path transforms (the paper, section 3.2): cut and split paths for the strategies.

A path is a list of node ids. The transforms here are pure functions; only
:func:`rectify_path` and :func:`turn_angle` read the map (for the baricenters).

Geometry: the direction of a step ``a -> b`` is the vector from ``a``'s
baricenter to ``b``'s. The turn at an intermediate node ``v`` of ``a, v, b`` is
the signed angle from the incoming direction ``a -> v`` to the outgoing direction
``v -> b``, in degrees in (-180, 180], positive counterclockwise (a left turn, as
x grows east and y grows north). A *turn* is a change of direction whose absolute
angle exceeds :data:`TURN_ANGLE` (30 degrees).

Examples
--------
>>> from planning import load_map
>>> m = load_map("scenarios/maps/irst.yaml")
>>> p = ["reception", "west_s", "x_wc", "central", "x_ec", "east_n"]
>>> rectify_path(m, p)
[['reception', 'west_s', 'x_wc'], ['x_wc', 'central', 'x_ec'], ['x_ec', 'east_n']]
>>> common_subpath([p, ["reception", "west_s", "x_wc", "west_n1"]])
['reception', 'west_s', 'x_wc']
>>> path_to_end(p, "x_ec")
['x_ec', 'east_n']
"""

from __future__ import annotations

import math
from typing import Sequence

from .errors import NotOnPath, PlanningValueError
from .map import TopoMap

__all__ = ["TURN_ANGLE", "turn_angle", "common_subpath", "rectify_path", "path_to_end"]

#: Direction changes above this many degrees (absolute) are turns for :func:`rectify_path`.
TURN_ANGLE = 30.0


def turn_angle(m: TopoMap, a: str, v: str, b: str) -> float:
    """The signed turn, in degrees, at ``v`` when going ``a -> v -> b`` (positive = left).

    Zero when one of the two steps has no length (coincident baricenters).

    >>> from planning import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> turn_angle(m, "west_s", "x_wc", "central"), turn_angle(m, "west_s", "x_wc", "west_n1")
    (-90.0, 0.0)
    """
    na, nv, nb = m.check_node(a), m.check_node(v), m.check_node(b)
    x1, y1 = nv["x"] - na["x"], nv["y"] - na["y"]
    x2, y2 = nb["x"] - nv["x"], nb["y"] - nv["y"]
    if (x1 == 0 and y1 == 0) or (x2 == 0 and y2 == 0):
        return 0.0
    ang = math.degrees(math.atan2(x1 * y2 - y1 * x2, x1 * x2 + y1 * y2))
    return 180.0 if ang == -180.0 else ang


def common_subpath(paths: Sequence[Sequence[str]]) -> list[str]:
    """The longest initial subpath common to all the paths.

    Empty when the paths start at different nodes; the path itself when only one
    is given.

    Raises
    ------
    ValueError
        When no path is given.

    >>> common_subpath([["a", "b", "c"], ["a", "b", "d"], ["a", "b"]])
    ['a', 'b']
    >>> common_subpath([["a", "b"], ["c", "b"]])
    []
    """
    paths = [list(p) for p in paths]
    if not paths:
        raise PlanningValueError("common_subpath needs at least one path")
    first = paths[0]
    n = min(len(p) for p in paths)
    i = 0
    while i < n and all(p[i] == first[i] for p in paths):
        i += 1
    return first[:i]


def rectify_path(m: TopoMap, path: Sequence[str], *, max_angle: float = TURN_ANGLE) -> list[list[str]]:
    """Split a path into subpaths that contain no turns.

    A turn is an intermediate node where the direction changes by more than
    ``max_angle`` degrees (see :func:`turn_angle`). The path is cut at every
    turn; consecutive subpaths share their end/start node (the node where the
    robot turns), so that concatenating them without the repeated nodes gives
    the path back. A path of one or two nodes is one subpath.

    Raises
    ------
    ValueError
        On an empty path.
    UnknownNode
        On a node that the map does not have.
    UnknownArc
        On two consecutive nodes that no arc joins (the list is not a path).
    """
    path = list(path)
    if not path:
        raise PlanningValueError("rectify_path: the path is empty")
    for n in path:
        m.check_node(n)
    for a, b in zip(path, path[1:]):
        m.check_arc(a, b)
    pieces, start = [], 0
    for i in range(1, len(path) - 1):
        if abs(turn_angle(m, path[i - 1], path[i], path[i + 1])) > max_angle:
            pieces.append(path[start : i + 1])
            start = i
    pieces.append(path[start:])
    return pieces


def path_to_end(path: Sequence[str], node: str) -> list[str]:
    """The path from ``node`` (its first occurrence on the path) to the end.

    Raises
    ------
    NotOnPath
        When ``node`` is not on the path (a ``PlanningError``); the message names the node and the path.

    >>> path_to_end(["a", "b", "c"], "b")
    ['b', 'c']
    """
    path = list(path)
    try:
        i = path.index(node)
    except ValueError:
        raise NotOnPath(node, path) from None
    return path[i:]

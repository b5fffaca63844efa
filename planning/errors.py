"""The typed errors of the planning level.

Every error names the offending thing in its message, so that it can be shown to
a user as one line (the reasoner turns them into Prolog error terms).
"""

__all__ = [
    "TacnavError",
    "MapError",
    "MapFormatError",
    "UnknownNode",
    "UnknownArc",
    "UnknownObject",
    "PlanningError",
    "NoPath",
    "NotOnPath",
    "TooManyPaths",
    "UnknownPlanner",
    "MoveError",
]


class TacnavError(Exception):
    """Base class of every tacnav error."""

    kind = "tacnav"


class MapError(TacnavError):
    """Something is wrong with the map or with a reference into it."""

    kind = "map"


class MapFormatError(MapError):
    """A map file is malformed; the message names the file and the element."""

    kind = "map_format"


def _known(names, limit=8):
    names = sorted(names)
    shown = ", ".join(names[:limit])
    return shown + (", ..." if len(names) > limit else "")


class UnknownNode(MapError):
    """A node id that the map does not have."""

    kind = "unknown_node"

    def __init__(self, node, known=()):
        self.node = node
        msg = f"unknown node {node!r}"
        if known:
            msg += f" (known: {_known(known)})"
        super().__init__(msg)


class UnknownArc(MapError):
    """Two nodes that no arc joins."""

    kind = "unknown_arc"

    def __init__(self, a, b):
        self.arc = (a, b)
        super().__init__(f"no arc between {a!r} and {b!r}")


class UnknownObject(MapError):
    """An object that no node of the map holds."""

    kind = "unknown_object"

    def __init__(self, obj, known=()):
        self.object = obj
        msg = f"unknown object {obj!r}"
        if known:
            msg += f" (known: {_known(known)})"
        super().__init__(msg)


class PlanningError(TacnavError):
    """A planner could not do what it was asked."""

    kind = "planning"


class NoPath(PlanningError):
    """No path joins the two nodes through arcs believed accessible."""

    kind = "no_path"

    def __init__(self, a, b, detail=""):
        self.source, self.target = a, b
        msg = f"no accessible path from {a!r} to {b!r}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class NotOnPath(PlanningError):
    """A node that should be on a path and is not."""

    kind = "not_on_path"

    def __init__(self, node, path):
        self.node, self.path = node, list(path)
        super().__init__(f"node {node!r} is not on the path {', '.join(map(str, self.path))}")


class TooManyPaths(PlanningError):
    """More paths qualify than a planner returns without an explicit limit."""

    kind = "too_many_paths"

    def __init__(self, a, b, limit, ratio=None, what="simple paths"):
        self.source, self.target, self.limit = a, b, limit
        within = f" within {ratio:g} times the shortest" if ratio is not None else ""
        super().__init__(
            f"more than {limit} {what} from {a!r} to {b!r}{within}: give max_paths (or a smaller max_cost_ratio)"
        )


class UnknownPlanner(PlanningError, KeyError):
    """A planner name that the registry does not hold."""

    kind = "unknown_planner"

    def __init__(self, name, known=()):
        self.name = name
        Exception.__init__(self, f"unknown planner {name!r} (known: {_known(known, 20)})")

    def __str__(self):
        return self.args[0]


class MoveError(PlanningError):
    """A move operation that cannot be carried out on the map."""

    kind = "move"

"""The one error hierarchy of tacnav: every error a user can cause is a :class:`TacnavError`.

Every error names the offending thing in its message, so that it can be shown to
a user as one line. The planning level is the bottom layer, so every level
imports its errors from here (the navigation level, the scenario and strategy
loaders, the batch system); the bridge (:mod:`reasoner.bridge.errors`) maps
them to Prolog's ISO error terms by this hierarchy and the error's own fields,
never by Python's built-in exception types::

    TacnavError                       tacnav_error(Kind, Message)
    +-- MapError                      the map, or a reference into it
    |   +-- MapFormatError            a map file (file:line, element)
    |   +-- UnknownNode, UnknownArc, UnknownObject   (NotFound: existence_error)
    |   +-- MapValueError             a bad value given to the map (InvalidValue)
    |   +-- ExperienceError           (planning.experience)
    +-- PlanningError                 a planner, a transform, a move
    |   +-- NoPath, TooManyPaths, MoveError
    |   +-- NotOnPath, UnknownPlanner, PlanningValueError   (InvalidValue)
    +-- NavigationError               the navigation level
    |   +-- NavigationStateError      a command its state does not allow
    |   +-- NavigationValueError      a bad value given to it (InvalidValue)
    |   +-- EventError                a disturbance (navlevel.events; InvalidValue)
    +-- ScenarioError                 a scenario file (reasoner.run.scenario)
    +-- StrategyError                 a strategy file (reasoner.run.strategy)
    +-- RunError                      a run cannot go on: a limit, its output folder (reasoner.run.runner)
    +-- BatchError                    a batch, a family file, the store, the caps, the cluster (reasoner.batch)

Orthogonal to the categories, three kinds say what is wrong; each carries what
its ISO term needs and is mixed into the category (``class
PlanningValueError(PlanningError, InvalidValue)``):

* :class:`InvalidValue` (a ``ValueError``): ``domain_error(Domain, Culprit)``;
* :class:`WrongType` (a ``TypeError``): ``type_error(Type, Culprit)``;
* :class:`NotFound`: ``existence_error(What, Culprit)``.

``element`` names where the value was (``Crowd.people``, ``events[2].at``) and
starts the message.

>>> err = PlanningValueError("must be a number >= 1, not 0.5", domain="not_less_than_one", culprit=0.5,
...                          element="max_cost_ratio")
>>> str(err), err.kind, isinstance(err, ValueError)
('max_cost_ratio: must be a number >= 1, not 0.5', 'planning', True)
"""

import difflib

__all__ = [
    "suggestion",
    "unknown_text",
    "TacnavError",
    "InvalidValue",
    "WrongType",
    "NotFound",
    "MapError",
    "MapFormatError",
    "MapValueError",
    "UnknownNode",
    "UnknownArc",
    "UnknownObject",
    "PlanningError",
    "PlanningValueError",
    "NoPath",
    "NotOnPath",
    "TooManyPaths",
    "UnknownPlanner",
    "MoveError",
    "NavigationError",
    "NavigationStateError",
    "NavigationValueError",
    "EventError",
    "ScenarioError",
    "StrategyError",
    "RunError",
    "BatchError",
]


class TacnavError(Exception):
    """Base class of every tacnav error; ``kind`` is its class's name in ``tacnav_error(Kind, Message)``."""

    kind = "tacnav"


class _Located(TacnavError):
    """An error about one value: ``element`` (where it was) starts the message; ``culprit`` is the value.

    ``where`` is set by the bridge when the value is a predicate's argument
    (``argument 3 (Pairs)``) and comes first.
    """

    def __init__(self, message: str, *, culprit=None, element: str = ""):
        self.culprit = culprit
        self.element = element
        self.where = ""
        super().__init__(message)

    def __str__(self):
        return ": ".join(p for p in (self.where, self.element, BaseException.__str__(self)) if p)


class InvalidValue(_Located, ValueError):
    """A value of the right type outside what is accepted: ``domain_error(Domain, Culprit)``.

    ``domain`` is the Prolog name of the accepted set (``not_less_than_zero``,
    ``cost_kind``), or a ``(name, arg)`` pair (``("oneof", path)``); None
    leaves it to the bridge (the argument's name). ``culprit`` None: the
    argument the value was in.
    """

    kind = "invalid_value"

    def __init__(self, message: str, *, domain=None, culprit=None, element: str = ""):
        self.domain = domain
        super().__init__(message, culprit=culprit, element=element)


class WrongType(_Located, TypeError):
    """A value of the wrong type: ``type_error(Expected, Culprit)``; ``expected`` is the Prolog type name."""

    kind = "wrong_type"

    def __init__(self, message: str, *, expected: str = "", culprit=None, element: str = ""):
        self.expected = expected
        super().__init__(message, culprit=culprit, element=element)


class NotFound(TacnavError):
    """A reference to something that does not exist: ``existence_error(What, Culprit)``.

    ``culprit`` is the missing thing (a pair for an arc: ``A-B``).
    """

    what = "thing"
    culprit = None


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


class MapValueError(MapError, InvalidValue):
    """A value the map does not accept (a failure description, an observation, a cost kind)."""


def suggestion(name, names, *, objects=None, nodes=None) -> str:
    """What to say of a name that is not known: the object it is (``objects``: object -> its
    node), the node it is (``nodes``), or the closest of ``names`` (difflib); else ``""``.
    The one wording of the hint every "unknown node" or "unknown object" message ends with.

    >>> suggestion("wing_w", ["wing_ww", "chapel"]), suggestion("altar", ["chapel"], objects={"altar": "chapel"})
    ("did you mean 'wing_ww'?", "'altar' is an object, in 'chapel'")
    >>> suggestion("zzz", ["chapel"])
    ''
    """
    if not isinstance(name, str):
        return ""
    if objects and name in objects:
        return f"{name!r} is an object, in {objects[name]!r}"
    if nodes is not None and name in nodes:
        return f"{name!r} is a node"
    close = difflib.get_close_matches(name, [n for n in names if isinstance(n, str)], n=1, cutoff=0.75)
    return f"did you mean {close[0]!r}?" if close else ""


def unknown_text(what: str, name, known=(), *, objects=None, nodes=None) -> str:
    """``unknown node 'x' (known: a, b, ...; did you mean 'y'?)``: the one wording of an unknown name.

    >>> unknown_text("node", "altar", ["chapel", "nave"], objects={"altar": "chapel"})
    "unknown node 'altar' ('altar' is an object, in 'chapel')"
    """
    hint = suggestion(name, known, objects=objects, nodes=nodes)
    msg = f"unknown {what} {name!r}"
    if hint and (objects and name in objects or nodes is not None and name in nodes):
        return f"{msg} ({hint})"
    parts = [p for p in (f"known: {_known(known)}" if known else "", hint) if p]
    return f"{msg} ({'; '.join(parts)})" if parts else msg


class UnknownNode(MapError, NotFound):
    """A node id that the map does not have (``objects``, object -> node, lets the message say
    that the name is an object's)."""

    kind = "unknown_node"
    what = "node"

    def __init__(self, node, known=(), *, objects=None):
        self.node = self.culprit = node
        super().__init__(unknown_text("node", node, known, objects=objects))


class UnknownArc(MapError, NotFound):
    """Two nodes that no arc joins."""

    kind = "unknown_arc"
    what = "arc"

    def __init__(self, a, b):
        self.arc = self.culprit = (a, b)
        super().__init__(f"no arc between {a!r} and {b!r}")


class UnknownObject(MapError, NotFound):
    """An object that no node of the map holds."""

    kind = "unknown_object"
    what = "object"

    def __init__(self, obj, known=(), *, nodes=None):
        self.object = self.culprit = obj
        super().__init__(unknown_text("object", obj, known, nodes=nodes))


class PlanningError(TacnavError):
    """A planner could not do what it was asked."""

    kind = "planning"


class PlanningValueError(PlanningError, InvalidValue):
    """A value a planner, a transform or a move does not accept (a weight, an option, a waypoint)."""


class NoPath(PlanningError):
    """No path joins the two nodes through arcs believed accessible."""

    kind = "no_path"

    def __init__(self, a, b, detail=""):
        self.source, self.target = a, b
        msg = f"no accessible path from {a!r} to {b!r}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class NotOnPath(PlanningError, InvalidValue):
    """A node that should be on a path and is not: ``domain_error(oneof(Path), Node)``."""

    kind = "not_on_path"

    def __init__(self, node, path):
        self.node, self.path = node, list(path)
        super().__init__(f"node {node!r} is not on the path {', '.join(map(str, self.path))}",
                         domain=("oneof", self.path), culprit=node)


class TooManyPaths(PlanningError):
    """More paths qualify than a planner returns without an explicit limit."""

    kind = "too_many_paths"

    def __init__(self, a, b, limit, ratio=None, what="simple paths"):
        self.source, self.target, self.limit = a, b, limit
        within = f" within {ratio:g} times the shortest" if ratio is not None else ""
        super().__init__(
            f"more than {limit} {what} from {a!r} to {b!r}{within}: give max_paths (or a smaller max_cost_ratio)"
        )


class UnknownPlanner(PlanningError, InvalidValue, KeyError):
    """A planner name that the registry does not hold: ``domain_error(planner, Name)``."""

    kind = "unknown_planner"

    def __init__(self, name, known=()):
        self.name = name
        super().__init__(f"unknown planner {name!r} (known: {_known(known, 20)})", domain="planner", culprit=name)


class MoveError(PlanningError):
    """A move operation that cannot be carried out on the map."""

    kind = "move"


class NavigationError(TacnavError):
    """The navigation level cannot do what it was asked."""

    kind = "navigation"


class NavigationStateError(NavigationError, ValueError):
    """A command that the navigation's state does not allow (suspend while idle, a path starting elsewhere)."""


class NavigationValueError(NavigationError, InvalidValue):
    """A value the navigation level does not accept (a start, a time to wait, a navigation level's name)."""


class EventError(NavigationError, InvalidValue):
    """A disturbance that cannot happen as described; ``key`` is its field at fault (None: the event)."""

    kind = "event"

    def __init__(self, message: str, *, key=None, **fields):
        self.key = key
        super().__init__(message, **fields)


class ScenarioError(TacnavError):
    """A scenario file is malformed; the message names the file and the key."""

    kind = "scenario"


class StrategyError(TacnavError):
    """A strategy file that cannot be run; ``problems`` lists each error with file:line."""

    kind = "strategy"

    def __init__(self, message: str, problems=()):
        self.problems = tuple(problems)
        super().__init__(message)


class RunError(TacnavError):
    """A run cannot go on: a limit is used up, its output folder cannot be used."""

    kind = "run"


class BatchError(TacnavError):
    """A batch cannot be made as asked (bad seeds, clashing run ids, no runs, a family file, the store)."""

    kind = "batch"

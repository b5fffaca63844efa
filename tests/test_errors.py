"""The one error hierarchy (planning/errors.py) and its one mapping to ISO error terms (reasoner/bridge/errors.py).

The engine tests call the primitives from Prolog and check the error term and
its message: the class of a Python error decides the term, never its built-in
type (a ``ValueError`` is not a navigation error because it was raised by a
command, nor a domain error on the user's argument because it was raised by a
planner).
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

from planning import errors
from reasoner import primitives
from reasoner.bridge.engine import PrologError

ROOT = Path(__file__).resolve().parent.parent

#: exceptions that are not tacnav errors, with the reason
OUTSIDE = {
    ("reasoner.bridge.engine", "PrologError"): "a Prolog exception escaped a query: it carries its own term",
    ("planning.yamlio", "_Unusual"): "control flow inside the YAML checker, never raised to a caller",
    ("reasoner.batch.plan", "_Stop"): "control flow of the batch loop, never raised to a caller",
}

def _test_predicate(name, spec, fn):
    """A foreign predicate made for one test (not a registry entry, not an engine predicate)."""
    reg = primitives.registry
    return reg.Primitive(name, reg._params(spec), fn, "det", "", reg.ENGINE)



def _exception_classes():
    """(module, class name) of every class of the code base whose name ends in Error or that derives
    from Exception (read from the source, so that a new module is not forgotten)."""
    out = []
    for pkg in ("planning", "navlevel", "reasoner"):
        for path in sorted((ROOT / pkg).rglob("*.py")):
            mod = ".".join(path.relative_to(ROOT).with_suffix("").parts)
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.ClassDef) and (
                    node.name.endswith(("Error", "Exceeded", "Limit", "Path", "Paths", "Context"))
                    or any(getattr(b, "id", getattr(b, "attr", "")) in ("Exception", "ValueError", "TypeError",
                                                                      "RuntimeError", "KeyError") for b in node.bases)
                ):
                    out.append((mod, node.name))
    return out


@pytest.mark.parametrize("mod,name", _exception_classes(), ids=lambda v: v if isinstance(v, str) else None)
def test_every_error_class_of_the_code_base_is_a_tacnav_error(mod, name):
    cls = getattr(importlib.import_module(mod), name)
    if not (isinstance(cls, type) and issubclass(cls, BaseException)):
        return  # a class named like an error that is not one (a planner's result type, say)
    if (mod, name) in OUTSIDE:
        assert not issubclass(cls, errors.TacnavError)
        return
    assert issubclass(cls, errors.TacnavError), f"{mod}.{name} is not in planning/errors.py's hierarchy"


def test_the_categories_and_their_places():
    from reasoner.batch.caps import CapError, CapExceeded
    from reasoner.batch.family import FamilyError
    from reasoner.batch.plan import BatchError
    from reasoner.batch.pool import ClusterError
    from reasoner.batch.store import StoreError
    from reasoner.run.runner import OutDirError, SimTimeLimit, WallTimeLimit
    from reasoner.run.scenario import ScenarioError
    from reasoner.run.strategy import StrategyError

    assert ScenarioError is errors.ScenarioError and StrategyError is errors.StrategyError
    assert BatchError is errors.BatchError
    for cls in (BatchError, FamilyError, StoreError, ClusterError):
        assert issubclass(cls, errors.BatchError) and not issubclass(cls, errors.ScenarioError), cls
    for cls in (SimTimeLimit, WallTimeLimit, OutDirError, CapError, CapExceeded):
        assert issubclass(cls, errors.RunError), cls
    assert issubclass(ClusterError, RuntimeError)  # `except RuntimeError` keeps working
    # a bad value is still a ValueError, a missing planner still a KeyError
    assert issubclass(errors.PlanningValueError, ValueError) and issubclass(errors.EventError, ValueError)
    assert issubclass(errors.NavigationStateError, ValueError)
    assert issubclass(errors.UnknownPlanner, KeyError) and issubclass(errors.UnknownPlanner, errors.InvalidValue)
    assert str(errors.UnknownPlanner("x", ["a"])) == "unknown planner 'x' (known: a)"


def test_an_error_names_its_element_first():
    err = errors.EventError("must be positive, not 0", key="people", element="Crowd.people", culprit=0)
    assert str(err) == "Crowd.people: must be positive, not 0"
    assert (err.key, err.culprit, err.kind) == ("people", 0, "event")


# -- through the engine -------------------------------------------------------------------


def _caught(eng, goal):
    got = eng.query_once(f"catch(({goal}), error(F, context(C, M)), true), format(atom(T), '~q', [F])")
    assert got is not None and "T" in got, goal
    return got


def test_a_bug_inside_a_command_is_an_internal_error_not_a_navigation_error(engine, scripted, capfd):
    # the old mapping made every ValueError of a command tacnav_error(navigation, _)
    scripted(raise_on={"kill_navigation": ValueError("math domain error")})
    got = _caught(engine, "kill_navigation")
    assert got["T"] == "tacnav_error(internal,\"ValueError: math domain error\")", got
    assert got["M"] == "ValueError: math domain error"
    with pytest.raises(PrologError) as info:
        engine.query_once("kill_navigation")
    assert str(info.value) == "kill_navigation/0: ValueError: math domain error"
    assert "Traceback" not in capfd.readouterr().err


def test_a_state_error_of_the_navigation_level_is_still_a_navigation_error(engine, scripted):
    scripted()
    got = _caught(engine, "suspend_navigation")
    assert got["T"].startswith("tacnav_error(navigation,"), got
    assert got["M"] == "nothing to suspend: the navigation is idle"


def test_a_bug_inside_a_planner_does_not_blame_the_users_argument(engine, scripted):
    # the old mapping made a ValueError of a map, planner or transform primitive a
    # domain_error on its last input: domain_error(x, reception) for a bug of tacnav's
    scripted()
    engine.register(_test_predicate("errors_test_bug", "+X:node, -Y:atom", lambda ctx, x: int("x")))
    got = _caught(engine, "errors_test_bug(reception, _)")
    assert got["T"] == "tacnav_error(internal,\"ValueError: invalid literal for int() with base 10: 'x'\")", got
    assert got["C"] == "errors_test_bug/2"


def test_a_bad_value_the_planning_level_finds_is_a_domain_error_on_the_argument(engine, scripted):
    scripted()
    got = _caught(engine, "ord_constrained_paths(reception, printer_room, [west_n1, west_n1], _)")
    assert got["T"] == "domain_error(via,[west_n1,west_n1])"
    assert "waypoint 'west_n1' is listed twice" in got["M"]


def test_a_bad_value_with_its_own_domain_and_culprit_keeps_them(engine, scripted):
    def bad(ctx, x):
        raise errors.PlanningValueError("the weight of geometric must be >= 0, not -1",
                                        domain="not_less_than_zero", culprit=-1)

    scripted()
    engine.register(_test_predicate("errors_test_weight", "+X:node, -Y:atom", bad))
    got = _caught(engine, "errors_test_weight(reception, _)")
    assert got["T"] == "domain_error(not_less_than_zero,-1)"
    assert got["M"] == "the weight of geometric must be >= 0, not -1"


def test_a_missing_thing_is_an_existence_error_by_its_fields(engine, scripted):
    class NoSuchDesk(errors.MapError, errors.NotFound):
        what = "desk"

        def __init__(self, desk):
            self.culprit = desk
            super().__init__(f"no desk {desk!r}")

    def find(ctx, x):
        raise NoSuchDesk(x)

    scripted()
    engine.register(_test_predicate("errors_test_desk", "+X:atom, -Y:atom", find))
    got = _caught(engine, "errors_test_desk(d9, _)")
    assert (got["T"], got["M"]) == ("existence_error(desk,d9)", "no desk 'd9'")

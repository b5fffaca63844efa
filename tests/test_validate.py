"""The one validator of numbers and common values (planning/validate.py), and the places that use it."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from navlevel.events import Crowd, EmergencyStop, LandmarkMiss, event_from_spec
from planning import load_map, validate
from planning.errors import EventError, InvalidValue, MapFormatError, PlanningValueError
from planning.map import map_from_dict
from planning.planners.weights import cost_terms
from reasoner.batch.family import FamilyError, load_family
from reasoner.run.scenario import ScenarioError, scenario_from_dict

ROOT = Path(__file__).resolve().parent.parent
IRST = ROOT / "scenarios" / "maps" / "irst.yaml"


@pytest.mark.parametrize("value", [True, "3", None, [1], math.inf, -math.inf, math.nan])
def test_a_number_is_a_finite_int_or_float_and_not_a_bool(value):
    assert not validate.is_number(value)
    with pytest.raises(InvalidValue, match=r"^x: must be a number, not "):
        validate.number(value, "x")


def test_the_checks_and_their_messages():
    assert validate.number(3.0, "n", integer=True) == 3 and isinstance(validate.number(3.0, "n", integer=True), int)
    cases = [
        (dict(integer=True), 2.5, "n: must be an integer, not 2.5"),
        (dict(positive=True), 0, "n: must be positive, not 0"),
        (dict(nonneg=True), -1, "n: must not be negative, not -1"),
        (dict(nonneg=True, high=10), 11, "n: must be at most 10, not 11"),
        (dict(high=1e5), -2e5, "n: must be between -100000 and 100000, not -200000.0"),
        (dict(low=0, high=1, bound="between 0 and 1"), -0.5, "n: must be between 0 and 1, not -0.5"),
    ]
    for kw, value, message in cases:
        with pytest.raises(InvalidValue) as err:
            validate.number(value, "n", **kw)
        assert str(err.value) == message
        assert err.value.culprit == value and err.value.domain is not None


def test_the_callers_error_class_and_style():
    with pytest.raises(ScenarioError, match=r"^f\.yaml:3: seed: must not be negative, not -1$"):
        validate.number(-1, "f.yaml:3: seed", nonneg=True, error=ScenarioError)
    with pytest.raises(PlanningValueError, match=r"^cost weight for crowding must be a non-negative number, not -2$"):
        cost_terms({"crowding": -2})


def test_a_map_file_number_names_file_and_line(tmp_path):
    data = {"name": "m", "nodes": {"a": {"type": "room", "x": 0, "y": 0, "size": [2, 0]}}, "arcs": []}
    with pytest.raises(MapFormatError, match=r"node a: size dy must be positive, not 0"):
        map_from_dict(data, source="m.yaml")


def test_an_event_mistake_reads_the_same_from_python_and_from_a_scenario_file():
    # one validation of the event schema: the navigation level's, whatever the way in
    with pytest.raises(EventError, match=r"^Crowd\.people: must be positive, not 0$"):
        Crowd(node="central", people=0)
    data = {"name": "t", "map": "maps/irst.yaml", "start": "reception", "goal": "printer_ux", "time_limit": 100,
            "events": [{"at": 1, "crowd": {"node": "central", "people": 0, "duration": 9}}]}
    with pytest.raises(ScenarioError, match=r"^bad\.yaml: events\[0\]\.crowd\.people: must be positive, not 0$"):
        scenario_from_dict(data, source="bad.yaml", base_dir=ROOT / "scenarios")
    with pytest.raises(EventError, match=r"^EmergencyStop\.duration: must be at most 1e\+08, not 1000000000\.0$"):
        EmergencyStop(duration=1e9)
    with pytest.raises(EventError, match=r"^LandmarkMiss\.times: must be positive, not 0$"):
        LandmarkMiss(node="x_wc", times=0)


def test_event_from_spec_names_the_key_at_fault():
    m = load_map(IRST)
    with pytest.raises(EventError) as err:
        event_from_spec("crowd", {"node": "central", "people": 3, "duration": 9, "colour": 1}, m, element="e")
    assert (str(err.value), err.value.key) == ("e: unknown key 'colour' (known: duration, ignores_beeper, node, "
                                               "people)", "colour")
    with pytest.raises(EventError) as err:
        event_from_spec("fixed_obstacle", {"arc": ["x_wc", "north"]}, m, element="e")
    assert (str(err.value), err.value.key) == ("e.arc: no arc between 'x_wc' and 'north'", "arc")


def test_a_family_value_is_checked_by_the_same_validator(tmp_path):
    fam = tmp_path / "f.yaml"
    fam.write_text("name: f\nmap: " + str(IRST) + "\nstart: reception\ngoal: printer_ux\nnavlevel: clever\n")
    with pytest.raises(FamilyError, match=r"navlevel: 'clever' is not one of smart, dumb"):
        load_family(fam)

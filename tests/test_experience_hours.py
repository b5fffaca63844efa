"""Time-of-day crowding: scenarios' start_time, crowding learned per hour with a count, the expected
crowding at the hour for least_crowded_path and for strategies (arc_get_expected_crowding/5)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from planning.experience import ExperienceStore, Session, expected_crowding
from planning.map import arc_add_failure_description, load_map
from planning.planners import least_crowded_path
from reasoner.run.runner import run_scenario
from reasoner.run.scenario import ScenarioError, scenario_from_dict

ROOT = Path(__file__).resolve().parent.parent
SC = ROOT / "scenarios"
IRST = SC / "maps" / "irst.yaml"
NINE_THIRTY, THREE_PM = 9.5 * 3600, 15 * 3600


def mornings_are_crowded(db):
    """Two sessions at 09:30 meet 6 people on central-x_ec (prior crowding 0); one at 15:00 passes it with
    nobody there."""
    m = load_map(IRST)
    with ExperienceStore(db) as store:
        for when, crowd in ((NINE_THIRTY, 6), (NINE_THIRTY, 6), (THREE_PM, None)):
            m.now += 200.0
            if crowd:
                arc_add_failure_description(m, "central", "x_ec", f"crowding({crowd})")
            store.save(m, session=Session(m.now - 100.0, ("x_wc", "central", "x_ec"), "success"),
                       start_time=when - (m.now - 100.0))
    return m


def loaded(db, start_time):
    m = load_map(IRST)
    with ExperienceStore(db) as store:
        store.load_into(m, start_time=start_time)
    return m


def test_crowding_is_learned_per_hour_with_a_count(tmp_path):
    db = tmp_path / "e.sqlite"
    mornings_are_crowded(db)
    with ExperienceStore(db) as store:
        by_hour = store.crowding_by_hour()
    assert by_hour[("central", "x_ec", 9)] == (6.0, 2)
    assert by_hour[("central", "x_ec", 15)] == (0.0, 1)
    assert by_hour[("central", "x_wc", 9)] == (0.0, 2)  # crossed without a crowd


def test_least_crowded_path_plans_with_the_crowding_expected_at_the_hour(tmp_path):
    db = tmp_path / "e.sqlite"
    mornings_are_crowded(db)
    morning, afternoon = loaded(db, NINE_THIRTY), loaded(db, THREE_PM)
    assert expected_crowding(morning, "central", "x_ec") == (pytest.approx(6.0), 2)
    assert expected_crowding(afternoon, "central", "x_ec") == (pytest.approx(0.0), 1)
    assert expected_crowding(afternoon, "central", "x_ec", 9) == (pytest.approx(6.0), 2)
    assert "central" not in least_crowded_path(morning, "x_wc", "x_ec")  # round by the north in the morning
    assert least_crowded_path(afternoon, "x_wc", "x_ec") == ["x_wc", "central", "x_ec"]


def test_the_count_is_available_to_strategies(engine, tmp_path):
    db = tmp_path / "e.sqlite"
    mornings_are_crowded(db)
    m = loaded(db, NINE_THIRTY)
    engine.set_context(map=m)
    try:
        got = engine.query_once("arc_get_expected_crowding(x_ec, central, C, N),"
                                " arc_get_expected_crowding(x_ec, central, 15, C15, N15),"
                                " arc_get_expected_crowding(x_ec, central, 3, C3, N3),"
                                " arc_get_expected_crowding(x_ec, central, 9.75, C9, N9)")
        err = engine.query_once("catch(arc_get_expected_crowding(x_ec, central, 24, _, _), error(E, _), true)")
    finally:
        engine.set_context()
    assert (got["C"], got["N"], got["C15"], got["N15"], got["N3"]) == (pytest.approx(6.0), 2, pytest.approx(0.0), 1, 0)
    assert (got["C9"], got["N9"]) == (pytest.approx(6.0), 2)  # 09:45 is in the bin of hour 9
    assert err["E"] == "domain_error(hour_of_day,24)"


def scenario(start_time, name="crowd_persist"):
    data = yaml.safe_load((SC / f"{name}.yaml").read_text())
    data["start_time"] = start_time
    return scenario_from_dict(data, source=f"{name}.yaml", base_dir=SC)


def test_a_run_with_a_start_time_saves_its_crowding_by_the_hour(tmp_path):
    db = tmp_path / "e.sqlite"
    r = run_scenario(scenario("09:30"), out_dir=tmp_path / "r", pictures=False, experience=db)
    assert r["failures"]
    with ExperienceStore(db) as store:
        by_hour = store.crowding_by_hour()
        (session,) = store.sessions()
    assert session.details["start_time"] == NINE_THIRTY
    assert by_hour[("west_n1", "west_n2", 9)][1] == 2  # its two crowding failures there, at 09:30-ish
    assert {h for *_, h in by_hour} == {9}


@pytest.mark.parametrize("value, message", [
    (570, "write it quoted"), ("25:00", "is not a time of day"), ("9h30", "is not a time of day")])
def test_a_bad_start_time_is_one_line_naming_the_key(value, message):
    with pytest.raises(ScenarioError, match=f"crowd_persist.yaml: start_time: .*{message}"):
        scenario(value)

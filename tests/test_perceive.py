"""Perception ahead (issue 11, part 3): perceive_arc/3 in the real simulator, and
branch_perceive.pl judging the arc its path takes next (pybullet DIRECT, seeded, short)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from planning import load_map
from planning.interface import ARC_VIEWS
from navlevel import Crowd, FixedObstacle, Simulation
from reasoner.run.runner import run_scenario

ROOT = Path(__file__).resolve().parent.parent
SC = ROOT / "scenarios"


@pytest.fixture(scope="module")
def irst():
    return load_map("scenarios/maps/irst.yaml")


def at_x_wc(m, events, seed=3):
    """A simulation whose robot has driven from the reception to the centre of x_wc, facing north."""
    sim = Simulation(m, "reception", seed=seed, events=events)
    sim.start_navigation(["reception", "west_s", "x_wc"])
    assert str(sim.wait_navigation(timeout=60)) == "success"
    return sim


@pytest.mark.parametrize("where", [0.3, 0.5, 0.7])
def test_an_obstacle_is_seen_on_its_own_arc_only(irst, where):
    sim = at_x_wc(irst, [FixedObstacle(arc=("x_wc", "west_n1"), where=where)])
    try:
        views = {b: sim.perceive_arc("x_wc", b) for b in ("west_n1", "central", "west_s")}
        assert views == {"west_n1": "fixed", "central": "clear", "west_s": "clear"}
    finally:
        sim.close()


def test_no_obstacle_every_near_arc_is_clear(irst):
    sim = at_x_wc(irst, [])
    try:
        assert {b: sim.perceive_arc("x_wc", b) for b in ("west_n1", "central", "west_s")} == dict.fromkeys(
            ("west_n1", "central", "west_s"), "clear")
    finally:
        sim.close()


def test_an_arc_beyond_the_sonars_range_or_sight_is_unknown(irst):
    sim = Simulation(irst, "reception", seed=1)
    try:
        assert sim.perceive_arc("x_wc", "central") == "unknown"      # its passage is 11 m away
        assert sim.perceive_arc("west_s", "office_w1") == "unknown"  # a door round a corner
        assert sim.perceive_arc("reception", "west_s") == "clear"
    finally:
        sim.close()


def test_a_small_box_leaves_room_and_the_arc_is_clear(irst):
    sim = Simulation(irst, "x_wc", seed=1, events=[FixedObstacle(point=(0.5, 13.0), size=(0.4, 0.4))])
    try:
        assert sim.perceive_fixed_obstacle() is True  # something is there ...
        assert sim.perceive_arc("x_wc", "west_n1") == "clear"  # ... but the robot can pass it
    finally:
        sim.close()


def test_people_walking_in_the_lane_make_it_crowded(irst):
    seen = []
    for seed in (1, 4, 6):
        sim = Simulation(irst, "x_wc", seed=seed, events=[Crowd(node="west_n1", people=4, duration=100)])
        sim.wait(2)
        seen.append((sim.perceive_arc("x_wc", "west_n1"), sim.perceive_arc("x_wc", "central")))
        sim.close()
    assert seen == [("crowded", "clear")] * 3


def test_perceive_arc_takes_an_observation_window_and_says_one_of_the_views(irst):
    sim = Simulation(irst, "x_wc", seed=2)
    try:
        t = sim.sim_time
        assert sim.perceive_arc("x_wc", "central") in ARC_VIEWS
        assert sim.sim_time == pytest.approx(t + 1.0)
        with pytest.raises(Exception, match="no arc between 'x_wc' and 'printer_room'"):
            sim.perceive_arc("x_wc", "printer_room")
    finally:
        sim.close()


def run(name, tmp_path, **kw):
    out = tmp_path / name
    run_scenario(SC / f"{name}.yaml", out_dir=out, pictures=False, **kw)
    return json.loads((out / "result.json").read_text()), (out / "steps.txt").read_text()


def test_branch_perceive_judges_the_arc_its_path_takes_in_the_misattribution_scenario(tmp_path):
    # The obstacle stands straight ahead at x_wc, on x_wc-west_n1; the cheapest path to
    # office_e1 turns right, into the clear central corridor. The old strategy cut x_wc-central
    # (the cheapest path's next arc) for what it saw straight ahead, then met the obstacle and
    # ended with no_path.
    r, steps = run("misattribution", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "office_e1"
    assert r["history"] == ["reception", "west_s", "x_wc", "central", "x_ec", "east_n", "office_e1"]
    assert r["failures"] == [] and r["inaccessible_arcs"] == []
    assert "perceive arc x_wc-central: clear" in steps


def test_branch_perceive_cuts_the_arc_it_sees_blocked(tmp_path):
    r, steps = run("branch_perceive", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "printer_room"
    assert "perceive arc x_wc-west_n1: fixed" in steps
    assert r["failures"] == []  # seen from the branch point: no navigation met the obstacle
    assert r["inaccessible_arcs"] == [["west_n1", "x_wc"]]


def test_branch_perceive_watches_an_arc_too_far_to_see_and_stops_before_the_obstacle(tmp_path):
    # lab -> coffee_machine, an obstacle in the central corridor 6 m past the lab's door: from the
    # branch point (central, where the paths part east and west) the arc central-x_ec is 9 m off.
    from reasoner.batch.family import load_family

    sc = load_family(SC / "families" / "irst_one_obstacle.yaml").scenario(8)
    assert sc.events[0].arc == ("central", "x_ec")
    out = tmp_path / "one"
    run_scenario(sc, out_dir=out, pictures=False)
    r, steps = json.loads((out / "result.json").read_text()), (out / "steps.txt").read_text()
    assert r["outcome"] == "success" and r["final_node"] == "office_n2"
    assert "perceive arc central-x_ec: unknown" in steps and "navigation killed" in steps
    assert r["failures"] == []  # stopped by the strategy, not by the obstacle
    assert r["inaccessible_arcs"] == [["central", "x_ec"]]
    assert r["history"][:3] == ["lab", "central", "x_wc"]

"""The robot's own faults (issue 11, part 4): missed landmarks at any cross, wrong turns and odometry
drift, each a probability of the scenario, in the real simulator (pybullet DIRECT, seeded, short)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from planning import load_map
from navlevel import Faults, Simulation
from reasoner.batch.family import load_family
from reasoner.run.runner import run_scenario
from reasoner.run.scenario import ScenarioError, load_scenario

ROOT = Path(__file__).resolve().parent.parent
SC = ROOT / "scenarios"


@pytest.fixture(scope="module")
def irst():
    return load_map("scenarios/maps/irst.yaml")


def drive(m, path, *, navlevel="dumb", seed=1, faults=None, start=None):
    sim = Simulation(m, start or path[0], seed=seed, navlevel=navlevel, faults=faults)
    sim.start_navigation(path)
    state = str(sim.wait_navigation(timeout=120))
    return sim, state


def test_a_missed_landmark_where_the_path_ends_drives_on_to_the_next_cross(irst):
    sim, state = drive(irst, ["west_s", "x_wc"], faults=Faults(landmark_miss=1.0))
    assert (state, sim.query_position()) == ("success", "x_nw")  # the dumb level believes it arrived
    assert sim.query_navigation_history() == ["west_s", "x_wc", "west_n1", "west_n2", "x_nw"]
    sim.close()
    sim, state = drive(irst, ["west_s", "x_wc"], navlevel="smart", faults=Faults(landmark_miss=1.0))
    assert state == "failure" and str(sim.query_failure_description()) == "lost(x_wc,west_n1)"
    sim.close()


def test_a_missed_landmark_where_the_path_goes_straight_changes_nothing_but_the_odometry(irst):
    path = ["reception", "west_s", "x_wc", "west_n1"]
    sim, state = drive(irst, path, faults=Faults(landmark_miss=1.0))
    assert (state, sim.query_navigation_history()) == ("success", path)
    sim.close()


def test_a_wrong_turn_mid_path_and_at_a_start_in_a_cross(irst):
    sim, state = drive(irst, ["reception", "west_s", "x_wc", "central"], faults=Faults(wrong_turn=1.0))
    assert (state, sim.query_position()) == ("success", "x_nw")  # no exit west of x_wc: straight on
    sim.close()
    sim = Simulation(irst, "reception", seed=1, navlevel="smart", faults=Faults(wrong_turn=1.0))
    sim.start_navigation(["reception", "west_s", "x_wc"])
    assert str(sim.wait_navigation(timeout=60)) == "success"  # the path ends at x_wc: no turn there
    sim.start_navigation(["x_wc", "central"])  # facing north, told to turn right
    assert str(sim.wait_navigation(timeout=60)) == "failure"
    assert str(sim.query_failure_description()) == "lost(central,west_n1)"
    sim.close()


def test_drift_grows_with_the_distance_driven_and_a_landmark_resets_it(irst):
    sim, state = drive(irst, ["reception", "west_s"], faults=Faults(drift=1.0, drift_rate=0.05))
    (ex, ey), (x, y, _) = sim.estimate, sim.pose
    assert state == "success" and sim.query_position() == "west_s"
    before = math.hypot(ex - x, ey - y)
    assert before == pytest.approx(0.05 * sim.distance, rel=1e-6) and before > 0.3
    assert math.hypot(ex - sim.map.graph.nodes["west_s"]["x"], ey - sim.map.graph.nodes["west_s"]["y"]) <= 0.5
    sim.start_navigation(["west_s", "x_wc"])  # into a cross: its landmark is recognised
    sim.wait_navigation(timeout=60)
    (ex, ey), (x, y, _) = sim.estimate, sim.pose
    assert math.hypot(ex - x, ey - y) < 0.05 * 1.5  # only what it drove inside x_wc since
    sim.close()


def test_drift_makes_the_robot_miss_a_door(irst):
    sim, state = drive(irst, ["reception", "west_s", "office_w1"], navlevel="smart",
                       faults=Faults(drift=1.0, drift_rate=0.1))
    assert state == "failure" and str(sim.query_failure_description()) == "obstacle(west_s,office_w1)"
    sim.close()


def test_runs_with_faults_are_deterministic_and_zero_probabilities_change_nothing(irst):
    path = ["reception", "west_s", "x_wc", "central", "x_ec", "east_n"]
    faults = Faults(landmark_miss=0.4, wrong_turn=0.3, drift=0.5)
    a, _ = drive(irst, path, seed=5, faults=faults)
    b, _ = drive(irst, path, seed=5, faults=faults)
    assert a.trajectory == b.trajectory
    c, _ = drive(irst, path, seed=5)
    d, _ = drive(irst, path, seed=5, faults=Faults())
    assert c.trajectory == d.trajectory
    for s in (a, b, c, d):
        s.close()


BAD = [
    ("faults: {landmark_miss: 1.5}", "faults.landmark_miss: must be between 0 and 1, not 1.5"),
    ("faults: {landmark_mis: 0.5}", "faults: unknown key 'landmark_mis' (known: landmark_miss, wrong_turn, drift, drift_rate)"),
    ("faults: 3", "faults: must be a mapping like {landmark_miss: 0.2, drift: 0.3}, not 3"),
    ("faults: {drift: 0.5, drift_rate: -1}", "faults.drift_rate: must be between 0 and 1, not -1"),
    ("faults: {wrong_turn: yes}", "faults.wrong_turn: must be a number, not True"),
]


@pytest.mark.parametrize("line,message", BAD, ids=[b[0] for b in BAD])
def test_bad_fault_keys_are_one_line_errors_naming_file_line_and_key(tmp_path, line, message):
    f = tmp_path / "bad.yaml"
    f.write_text(f"name: bad\nmap: {SC / 'maps' / 'irst.yaml'}\nstart: reception\ngoal: printer_room\n"
                 f"strategy: plan_execute.pl\n{line}\n")
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    assert str(e.value) == f"{f}:6: {message}"
    p = subprocess.run([sys.executable, "-m", "reasoner.cli", "run", str(f), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stderr.strip().endswith(message) and len(p.stderr.strip().splitlines()) == 1


def test_a_family_passes_its_faults_to_every_scenario():
    fam = load_family(SC / "families" / "irst_faults.yaml")
    assert fam.scenario(3).faults == Faults(landmark_miss=0.3, wrong_turn=0.2, drift=0.5, drift_rate=0.02)
    assert load_scenario(SC / "plain.yaml").faults is None


def test_monitoring_catches_the_missed_landmark_that_plan_execute_does_not(tmp_path):
    def run(strategy):
        out = tmp_path / strategy
        run_scenario(SC / "faults_monitored.yaml", strategy=strategy, out_dir=out, pictures=False)
        return json.loads((out / "result.json").read_text())

    m = run("monitored.pl")
    assert m["outcome"] == "success" and m["final_node"] == "office_e1"
    assert m["history"][:7] == ["reception", "west_s", "x_wc", "west_n1", "west_n2", "x_nw", "north"]
    assert m["replans"] == 1 and m["planned_paths"][1][0] == "x_nw"  # caught in x_nw, replanned from there
    p = run("plan_execute.pl")
    assert p["outcome"] == "failure" and p["final_node"] == "x_nw"
    assert "the strategy succeeded but the robot is in x_nw" in p["reason"]
    # result.json says which faults were drawn, where and when: the miss that took the robot to x_nw
    # is the landmark of x_wc, on the path planned first, before the robot was seen in x_nw
    misses = [f for f in m["faults"] if f["kind"] == "landmark_miss"]
    assert any(f["node"] == "x_wc" for f in misses), m["faults"]
    assert all(f["kind"] in ("landmark_miss", "wrong_turn", "drift") and 0 <= f["at"] <= m["sim_time"]
               for f in m["faults"])
    # plan_execute, same seed: the same misses on the same first path (the times differ by the
    # monitored strategy's queries), and nothing after, as it never looked
    assert [(f["kind"], f["node"]) for f in p["faults"]] == [(f["kind"], f["node"]) for f in m["faults"]][:2]


def test_a_run_without_faults_lists_none_and_a_simulation_logs_each_fault_drawn(irst, tmp_path):
    run_scenario(SC / "irst_printer.yaml", out_dir=tmp_path, pictures=False)
    assert "faults" not in json.loads((tmp_path / "result.json").read_text())
    sim, state = drive(irst, ["west_s", "x_wc", "central"], faults=Faults(wrong_turn=1.0))
    (fault,) = sim.record()["faults"]
    assert (fault["kind"], fault["node"]) == ("wrong_turn", "x_wc") and 0 < fault["at"] < sim.sim_time
    sim.close()


def test_a_familys_bad_faults_are_named_when_it_loads(tmp_path):
    from reasoner.batch.family import FamilyError

    text = (SC / "families" / "irst_faults.yaml").read_text().replace(
        "map: ../maps/irst.yaml", f"map: {SC / 'maps' / 'irst.yaml'}").replace("wrong_turn: 0.2", "wrong_turn: 2")
    f = tmp_path / "fam.yaml"
    f.write_text(text)
    with pytest.raises(FamilyError) as e:
        load_family(f)
    assert str(f) in str(e.value) and "faults.wrong_turn: must be between 0 and 1, not 2" in str(e.value)
    assert len(str(e.value).splitlines()) == 1


def test_tacnav_family_show_writes_the_faults_of_each_drawn_scenario(tmp_path):
    p = subprocess.run([sys.executable, "-m", "reasoner.cli", "family", "show",
                        str(SC / "families" / "irst_faults.yaml"), "--seeds", "1-2", "-o", str(tmp_path)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    written = sorted(tmp_path.glob("*.yaml"))
    assert [f.stem for f in written] == ["irst_faults_1", "irst_faults_2"]
    fam = load_family(SC / "families" / "irst_faults.yaml")
    assert load_scenario(written[0]).faults == fam.scenario(1).faults == Faults(
        landmark_miss=0.3, wrong_turn=0.2, drift=0.5, drift_rate=0.02)

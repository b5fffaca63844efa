"""Reacting while the robot moves (issue 11, part 5): the commands and queries a strategy polls with
during a navigation, and strategies/watchful.pl end to end (pybullet DIRECT, seeded, short)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from planning import load_map
from navlevel import FixedObstacle, Simulation
from reasoner.run.runner import run_scenario

ROOT = Path(__file__).resolve().parent.parent
SC = ROOT / "scenarios"
WEST = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
ROUND = ["central", "x_ec", "east_n", "x_ne", "north", "x_nw", "west_n2", "printer_room"]


def test_polling_primitives_work_while_a_navigation_runs():
    m = load_map("scenarios/maps/irst.yaml")
    sim = Simulation(m, "reception", seed=2, events=[FixedObstacle(arc=("x_wc", "west_n1"), where=0.3)])
    try:
        sim.start_navigation(WEST)
        sim.wait(3)
        assert str(sim.query_state()) == "navigating" and sim.distance > 1.0
        d = sim.distance
        assert sim.perceive_arc("reception", "west_s") in ("clear", "unknown")
        assert sim.distance > d + 0.3  # the robot drove on during the observation
        while sim.query_position() != "x_wc":
            sim.wait(0.5)
            assert str(sim.query_state()) == "navigating"
        sim.suspend_navigation()
        pose = sim.pose
        assert sim.perceive_arc("x_wc", "west_n1") == "fixed"  # at rest, before the obstacle failure
        assert sim.pose == pose and str(sim.query_state()) == "suspended"
        sim.restart_navigation()
        sim.wait(0.5)
        assert str(sim.query_state()) == "navigating" and sim.pose != pose
        sim.kill_navigation()
        assert str(sim.query_state()) == "idle" and sim.query_failure_description() is None
        assert sim.record()["failures"] == []
    finally:
        sim.close()


def run(name, tmp_path, **kw):
    out = tmp_path / name
    run_scenario(SC / f"{name}.yaml", out_dir=out, pictures=False, **kw)
    return json.loads((out / "result.json").read_text()), (out / "steps.txt").read_text()


def test_watchful_kills_the_navigation_before_the_obstacle_failure_and_reaches_the_goal(tmp_path):
    r, steps = run("irst_printer", tmp_path, strategy="watchful.pl")
    assert r["outcome"] == "success" and r["final_node"] == "printer_room"
    assert r["failures"] == []  # the navigation level never failed: the strategy stopped it first
    assert "perceive arc x_wc-west_n1: fixed" in steps and "navigation killed" in steps
    assert r["inaccessible_arcs"] == [["west_n1", "x_wc"]]
    assert r["history"] == WEST[:3] + ROUND and r["navigations"] == 2
    # the same scenario with the paper's reactive strategy meets the obstacle
    reactive, _ = run("irst_printer", tmp_path / "reactive")
    assert [f["kind"] for f in reactive["failures"]] == ["obstacle"]


def test_watchful_beeps_at_a_crowd_and_restarts_the_same_navigation(tmp_path):
    r, steps = run("crowd_signal", tmp_path, strategy="watchful.pl")
    assert r["outcome"] == "success" and r["history"] == WEST
    assert "robot presence signalled" in steps and "navigation restarted" in steps
    assert (r["navigations"], r["failures"]) == (1, [])

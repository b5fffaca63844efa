"""End to end: every shipped scenario, run in the real simulator by its strategy, checked on result.json.

Each run is a real pybullet DIRECT simulation driven by the embedded SWI-Prolog
engine; a run takes one to three seconds of wall time.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from reasoner.run.runner import run_scenario

ROOT = Path(__file__).resolve().parent.parent
SC = ROOT / "scenarios"
WEST = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
ROUND = ["central", "x_ec", "east_n", "x_ne", "north", "x_nw", "west_n2", "printer_room"]


def run(name, tmp_path, **kw):
    out = tmp_path / name
    result = run_scenario(SC / f"{name}.yaml", out_dir=out, **kw)
    on_disk = json.loads((out / "result.json").read_text())
    assert on_disk == {k: v for k, v in result.items() if k not in ("trace_text", "out_dir")}
    assert (out / "steps.txt").read_text().strip()  # the step log is written (its wording is not pinned)
    return on_disk


def kinds(result):
    return [(f["kind"], tuple(f["arc"])) for f in result["failures"]]


def test_irst_printer_is_the_papers_section_6_session(tmp_path):
    r = run("irst_printer", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "printer_room"
    # planned along the west corridor, failed at the obstacle just past x_wc ...
    assert r["planned_paths"][0] == WEST
    assert kinds(r) == [("obstacle", ("x_wc", "west_n1"))]
    assert r["history"][:3] == ["reception", "west_s", "x_wc"]
    # ... perceived it fixed, cut the arc, replanned from x_wc along the central, east, north and west corridors
    assert r["inaccessible_arcs"] == [["west_n1", "x_wc"]]
    assert r["planned_paths"][1] == ["x_wc"] + ROUND
    assert r["history"][3:] == ROUND
    assert (r["navigations"], r["replans"]) == (2, 1)
    trace = (tmp_path / "irst_printer" / "trace.txt").read_text()
    # the robot stood in the cross x_wc: record_obstacle/3 cuts the arc, as the paper's reasoner did
    assert "record_obstacle(x_wc, west_n1, fixed_obstacle(obstacle)): success" in trace
    assert (tmp_path / "irst_printer" / "trajectory.png").stat().st_size > 20_000
    assert (tmp_path / "irst_printer" / "trace.dot").read_text().startswith("digraph")


def test_same_scenario_and_seed_give_the_same_result(tmp_path):
    a = run_scenario(SC / "emergency_stop.yaml", out_dir=tmp_path / "a", pictures=False)
    b = run_scenario(SC / "emergency_stop.yaml", out_dir=tmp_path / "b", pictures=False)
    strip = lambda r: {k: v for k, v in r.items() if k not in ("wall_time", "out_dir", "trace_text")}  # noqa: E731
    assert strip(a) == strip(b)


def test_plain_plan_execute(tmp_path):
    r = run("plain", tmp_path)
    assert r["outcome"] == "success" and r["history"] == WEST
    assert (r["navigations"], r["replans"], r["failures"]) == (1, 0, [])
    assert 20 < r["distance"] < 30


def test_crowd_cleared_by_signalling(tmp_path):
    r = run("crowd_signal", tmp_path)
    assert r["outcome"] == "success"
    assert kinds(r) == [("obstacle", ("west_n1", "west_n2"))]      # the crowd stopped the robot once
    # it beeped, waited and went on along the same path (restart_navigation/0): no new plan
    assert r["planned_paths"] == [WEST] and r["navigations"] == 1
    assert r["history"] == WEST  # the way was cleared: no detour
    assert r["inaccessible_arcs"] == [] and r["revisions"] == []
    trace = (tmp_path / "crowd_signal" / "trace.txt").read_text()
    assert "signal_robot_presence: success" in trace and "restart_navigation: success" in trace


def test_crowd_persisting_until_least_crowded(tmp_path):
    r = run("crowd_persist", tmp_path)
    assert r["outcome"] == "success"
    assert kinds(r)[:2] == [("obstacle", ("west_n1", "west_n2"))] * 2   # the crowd stayed
    # then a least crowded plan round the ring, not through the crowded arc
    last = r["planned_paths"][-1]
    assert ("west_n1", "west_n2") not in set(zip(last, last[1:])) and last[-1] == "printer_room"
    assert r["replans"] >= 1
    # belief revision, when it planned, made the crowded arc inaccessible (for crowding_expiry)
    assert r["revisions"][0]["arc"] == ["west_n1", "west_n2"] and r["revisions"][0]["belief"] == "inaccessible"
    assert "central" in r["history"] and "west_n2" in r["history"]


def test_emergency_stop_then_restart(tmp_path):
    r = run("emergency_stop", tmp_path)
    assert r["outcome"] == "success" and r["history"] == WEST
    assert [k for k, _ in kinds(r)] == ["emergency_stop"]
    assert r["failures"][0]["at"] == pytest.approx(12.0, abs=0.2)
    assert r["inaccessible_arcs"] == []


def test_bumper_handled_like_an_obstacle(tmp_path):
    r = run("bumper", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "printer_room"
    assert kinds(r)[0] == ("bumper", ("west_n1", "west_n2"))
    # the sonar cannot see a low box; the second unexplained bump records the obstacle inside
    # west_n1, between x_wc and west_n2 (no arc is cut)
    assert (r["inaccessible_arcs"], r["blocked_transits"]) == ([], [["west_n1", "west_n2", "x_wc"]])
    assert r["history"][-len(ROUND):] == ROUND


@pytest.mark.parametrize("strategy", ["monitored.pl", "branch_perceive.pl", "moves.pl"])
def test_handle_failure_records_a_low_box_where_it_stands(tmp_path, strategy):
    # handle_failure/0: a bump the sonar cannot explain (no fixed obstacle seen, no crowd) is recorded
    # as an obstacle inside west_n1 (entered from x_wc, towards west_n2: record_obstacle/3), instead
    # of retrying into the low box until the strategy gives up
    r = run("bumper", tmp_path, strategy=strategy, pictures=False)
    assert (r["outcome"], r["final_node"]) == ("success", "printer_room"), r["reason"]
    assert kinds(r)[0] == ("bumper", ("west_n1", "west_n2"))
    assert (r["inaccessible_arcs"], r["blocked_transits"]) == ([], [["west_n1", "west_n2", "x_wc"]])
    assert r["history"][-len(ROUND):] == ROUND


def test_missed_landmark_replans_from_the_actual_position(tmp_path):
    r = run("landmark_miss", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "office_c1"
    assert r["failures"][0]["kind"] == "lost"
    assert r["history"][:4] == ["reception", "west_s", "x_wc", "west_n1"]  # went straight on
    assert r["planned_paths"][1][0] == "west_n1"  # replanned from where it was
    assert r["history"][-3:] == ["x_wc", "central", "office_c1"]


def test_unreachable_goal_is_a_failure_with_its_reason(tmp_path):
    r = run("unreachable", tmp_path)
    assert r["outcome"] == "failure"
    assert "no_path" in r["reason"]
    # the west corridor's arc (the robot stood in the cross x_wc), then the obstacle inside the
    # central corridor, between x_wc and x_ec: no way is left
    assert r["inaccessible_arcs"] == [["west_n1", "x_wc"]]
    assert r["blocked_transits"] == [["central", "x_ec", "x_wc"]]
    assert r["sim_time"] < 200


def test_monitoring_a_dumb_navigation_level(tmp_path):
    r = run("dumb_monitored", tmp_path)
    assert r["outcome"] == "success" and r["navlevel"] == "dumb"
    assert r["navigations"] >= 2  # piece by piece
    plain = run("dumb_monitored", tmp_path / "pe", strategy="plan_execute.pl")
    assert plain["outcome"] == "failure"
    assert "the strategy succeeded but the robot is in" in plain["reason"]
    assert plain["final_node"] != "office_c1"


def test_branch_and_perceive(tmp_path):
    r = run("branch_perceive", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "printer_room"
    # the paths agreed as far as x_wc: it went there, looked, and chose the other way without a failure
    assert (r["navigations"], r["failures"]) == (2, [])
    assert r["planned_paths"] == []  # every plan came from all_paths/4, none from a single-path planner
    assert r["history"][:3] == ["reception", "west_s", "x_wc"]
    assert r["history"][3:] == ROUND
    assert r["inaccessible_arcs"] == [["west_n1", "x_wc"]]


def test_moves(tmp_path):
    r = run("moves", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "office_n2"
    assert "moves_to_path" in (tmp_path / "moves" / "trace.txt").read_text()


def test_tacnav_run_exit_codes(tmp_path):
    tacnav = [sys.executable, "-m", "reasoner.cli", "run"]
    ok = subprocess.run(tacnav + [str(SC / "plain.yaml"), "--out", str(tmp_path / "ok"), "--quiet"],
                        capture_output=True, text=True, cwd=ROOT)
    assert ok.returncode == 0, ok.stderr
    assert "plain with plan_execute.pl (seed 1): SUCCESS" in ok.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text((SC / "plain.yaml").read_text().replace("start: reception", "start: lobby")
                   .replace("maps/irst.yaml", str(SC / "maps/irst.yaml")))
    res = subprocess.run(tacnav + [str(bad)], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 2
    assert res.stderr.strip().splitlines() == [f"tacnav run: {bad}:5: start: unknown node 'lobby' (known: "
                                               + res.stderr.split("(known: ", 1)[1].strip()]
    fail = subprocess.run(tacnav + [str(SC / "dumb_monitored.yaml"), "--strategy", "plan_execute.pl",
                                    "--out", str(tmp_path / "f"), "--quiet"], capture_output=True, text=True, cwd=ROOT)
    assert fail.returncode == 1


def _variant(name, **changes):
    import yaml

    from reasoner.run.scenario import scenario_from_dict

    data = yaml.safe_load((SC / f"{name}.yaml").read_text())
    data.update(changes)
    return scenario_from_dict(data, source=f"{name}.yaml", base_dir=SC)


@pytest.mark.parametrize("command", ["run", "shell"])
def test_gui_without_a_display_is_a_one_line_error(tmp_path, command):
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    out = tmp_path / "gui"
    args = ([str(SC / "plain.yaml"), "--out", str(out)] if command == "run"
            else ["--scenario", str(SC / "plain.yaml")])
    res = subprocess.run([sys.executable, "-m", "reasoner.cli", command, *args, "--gui"], capture_output=True,
                         text=True, cwd=ROOT, env=env, timeout=120, stdin=subprocess.DEVNULL)
    assert res.returncode == 2
    assert res.stderr.strip().splitlines() == [
        f"tacnav {command}: --gui needs a display, and DISPLAY is not set (run without --gui; --animate writes run.gif)"]
    assert not out.exists()  # nothing written, nothing started


def test_the_summary_lists_the_files_written_run_gif_included(tmp_path):
    res = subprocess.run([sys.executable, "-m", "reasoner.cli", "run", str(SC / "plain.yaml"), "--animate", "--quiet",
                          "--out", str(tmp_path / "a")], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr
    assert f"wrote {tmp_path / 'a'}/ (result.json, trace.txt, trace.dot, steps.txt, trajectory.png, run.gif, run.html)" \
        in res.stdout


def test_tacnav_run_plans_chooses_the_plans_drawn(tmp_path):
    tacnav = [sys.executable, "-m", "reasoner.cli", "run", str(SC / "irst_printer.yaml"), "--quiet"]
    pngs = {}
    for choice in ("all", "last", "none"):
        res = subprocess.run(tacnav + ["--plans", choice, "--out", str(tmp_path / choice)], capture_output=True,
                             text=True, cwd=ROOT, timeout=300)
        assert res.returncode == 0, res.stderr
        pngs[choice] = (tmp_path / choice / "trajectory.png").read_bytes()
    assert len(set(pngs.values())) == 3  # two plans, the last one, none: three pictures
    bad = subprocess.run(tacnav + ["--plans", "some"], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert bad.returncode == 2 and "--plans" in bad.stderr and "choose from" in bad.stderr


def test_simulated_time_limit_ends_as_timeout(tmp_path):
    r = run_scenario(_variant("irst_printer", time_limit=30), out_dir=tmp_path / "t", pictures=False)
    assert r["outcome"] == "timeout"
    assert "30" in r["reason"] and r["sim_time"] <= 30.0 + 1e-6
    assert (tmp_path / "t" / "trace.txt").read_text().strip()  # the trace so far is kept


def test_program_error_in_a_strategy_ends_as_error(tmp_path):
    bad = tmp_path / "typo.pl"
    bad.write_text(':- strategy(navigate_to/1, "Plan to a node that does not exist.").\n'
                   "navigate_to(_) :- shortest_path(reception, west_n9, P), start_navigation(P).\n")
    r = run_scenario(SC / "plain.yaml", strategy=str(bad), out_dir=tmp_path / "e", pictures=False)
    assert r["outcome"] == "error"
    assert "west_n9" in r["reason"] and "\n" not in r["reason"]
    assert r["navigations"] == 0 and r["history"] == ["reception"]


def test_animate_writes_the_gif(tmp_path):
    from PIL import Image

    run_scenario(SC / "plain.yaml", out_dir=tmp_path / "a", animate=True)
    with Image.open(tmp_path / "a" / "run.gif") as gif:
        assert gif.n_frames > 30  # a frame every 0.5 s of a 35 s run


def test_obstacle_inside_a_corridor_is_located_and_the_room_reached_from_the_other_end(tmp_path):
    r = run("corridor_obstacle", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "lab"
    assert kinds(r) == [("obstacle", ("central", "lab"))]
    # recorded where it stands: no arc is cut, the transits of central that cross it are blocked
    assert r["inaccessible_arcs"] == []
    assert r["blocked_transits"] == [["central", "lab", "x_wc"], ["central", "office_c1", "x_wc"],
                                     ["central", "x_ec", "x_wc"]]
    # one replan, from the robot's side: out the way it came, round the ring, in again from the east
    assert r["planned_paths"][1] == ["central", "x_wc", "west_n1", "west_n2", "x_nw", "north", "x_ne", "east_n",
                                     "x_ec", "central", "lab"]
    assert r["history"] == ["office_w1", "west_s", "x_wc", "central", "x_wc", "west_n1", "west_n2", "x_nw",
                            "north", "x_ne", "east_n", "x_ec", "central", "lab"]
    assert (r["navigations"], r["replans"]) == (2, 1)


def test_obstacle_in_the_north_corridor_monitored_reaches_the_room_from_the_west(tmp_path):
    # seed 7 of the irst_disturbed family: before obstacles were located, monitored.pl cut the
    # office's only door and ended with no_path(north, office_n1)
    r = run("north_obstacle", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "office_n1", r["reason"]
    assert ("obstacle", ("north", "office_n1")) in kinds(r)
    assert len(r["planned_paths"]) == r["replans"] + 1  # every planner call found a path
    assert r["inaccessible_arcs"] == []
    assert ["north", "office_n1", "x_ne"] in r["blocked_transits"]
    # in from the corridor's west end, the door's side of the obstacle
    assert r["history"][-4:] == ["west_n2", "x_nw", "north", "office_n1"]


def test_belief_revision_a_crowded_arc_comes_back_after_its_expiry_a_fixed_obstacle_stays(tmp_path):
    r = run("crowd_expiry", tmp_path)
    assert r["outcome"] == "success" and r["final_node"] == "printer_room", r["reason"]
    revisions = r["revisions"]
    arc = ["west_n1", "west_n2"]
    assert [(v["arc"], v["belief"]) for v in revisions] == [(arc, "inaccessible"), (arc, "accessible")]
    cut, back = (v["at"] for v in revisions)
    # the last crowding description was recorded when the arc was cut; it held crowding_expiry (120 s)
    assert 120.0 <= back - cut <= 120.0 + 10.5  # revised every 10 s while waiting
    # the fixed obstacle, recorded in between, is never revised and still holds at the end
    assert r["blocked_transits"] == [["north", "x_ne", "x_nw"]]
    assert not any("transit" in v for v in revisions)
    assert r["inaccessible_arcs"] == []
    # back through the west corridor once the crowding belief has expired
    assert r["history"][-3:] == ["west_n1", "west_n2", "printer_room"]
    assert cut < r["failures"][-1]["at"] < back

"""Experience across runs: ``--experience FILE`` on tacnav run, shell and replay; what is carried and what is not.

Real pybullet DIRECT runs of the shipped scenarios, a few seconds each.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from planning.experience import ExperienceStore, Session, open_experience
from planning.map import (
    arc_accessible,
    arc_add_failure_description,
    load_map,
    set_arc_inaccessible,
)
from reasoner.run.runner import run_scenario

ROOT = Path(__file__).resolve().parent.parent
SC = ROOT / "scenarios"
IRST = SC / "maps" / "irst.yaml"
WEST = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
AROUND = ["reception", "west_s", "x_wc", "central", "x_ec", "east_n", "x_ne", "north", "x_nw", "west_n2",
          "printer_room"]


def tacnav(*argv, timeout=240):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "reasoner.cli", *map(str, argv)], capture_output=True, text=True,
                          cwd=ROOT, env=env, timeout=timeout)


def result(out: Path) -> dict:
    return json.loads((out / "result.json").read_text())


def test_a_fixed_obstacle_learned_in_one_run_is_avoided_from_the_first_plan_of_the_next(tmp_path):
    db = tmp_path / "irst.sqlite"
    first = tacnav("run", SC / "irst_printer.yaml", "--experience", db, "--out", tmp_path / "r1", "--quiet")
    assert first.returncode == 0, first.stderr
    r1 = result(tmp_path / "r1")
    assert r1["planned_paths"][0] == WEST and r1["failures"][0]["arc"] == ["x_wc", "west_n1"]
    assert r1["experience"] == {"file": str(db), "records_loaded": 0, "records_saved": r1["experience"]["records_saved"]}
    assert r1["experience"]["records_saved"] >= 2  # the fixed_obstacle description and the cut

    second = tacnav("run", SC / "irst_printer.yaml", "--strategy", "plan_execute.pl", "--experience", db,
                    "--out", tmp_path / "r2", "--quiet")
    assert second.returncode == 0, second.stdout + second.stderr
    r2 = result(tmp_path / "r2")
    assert r2["outcome"] == "success" and r2["failures"] == []
    assert r2["planned_paths"][0] == AROUND  # the first plan avoids x_wc-west_n1
    assert r2["experience"]["records_loaded"] == r1["experience"]["records_saved"]

    # without the store, plan_execute walks into the obstacle (so the store is what made the difference)
    bare = tacnav("run", SC / "irst_printer.yaml", "--strategy", "plan_execute.pl", "--out", tmp_path / "r0",
                  "--quiet")
    assert bare.returncode == 1
    r0 = result(tmp_path / "r0")
    assert r0["planned_paths"][0] == WEST and "experience" not in r0
    with ExperienceStore(db) as store:
        assert [s.outcome for s in store.sessions()] == ["success", "success"]
        assert store.sessions()[1].path == tuple(AROUND)


def test_a_crowding_belief_is_not_carried_as_a_cut_arc(tmp_path):
    db = tmp_path / "irst.sqlite"
    r1 = run_scenario(SC / "crowd_persist.yaml", out_dir=tmp_path / "r1", pictures=False, experience=db)
    # run 1: reactive perceives the crowd and cuts the crowded arc, a temporary belief of that run ...
    assert r1["failures"] and r1["inaccessible_arcs"] == [["west_n1", "west_n2"]]
    with ExperienceStore(db) as store:
        assert any(f.kind == "crowding" for _, _, f in store.failures())
        learned = store.learned_costs()
    assert learned  # the crowding cost is learned ...
    r2 = run_scenario(SC / "crowd_persist.yaml", strategy="plan_execute.pl", out_dir=tmp_path / "r2",
                      pictures=False, experience=db)
    fresh = run_scenario(SC / "crowd_persist.yaml", strategy="plan_execute.pl", out_dir=tmp_path / "r0",
                         pictures=False)
    assert r2["experience"]["records_loaded"] > 0
    assert r2["planned_paths"][0] == fresh["planned_paths"][0]  # ... not carried: the same first plan
    m = load_map(IRST)
    with ExperienceStore(db) as store:
        store.load_into(m)
    assert all(acc for *_, acc in m.graph.edges(data="accessible"))
    assert m.graph.edges["west_n1", "west_n2"]["learned_crowding"] > 0


def test_a_cut_made_after_a_crowd_is_not_carried_and_a_fixed_one_is(tmp_path):
    m = load_map(IRST)
    m.now = 10.0
    arc_add_failure_description(m, "x_wc", "west_n1", "crowding(6)")
    set_arc_inaccessible(m, "x_wc", "west_n1")  # a strategy cutting a crowded arc
    arc_add_failure_description(m, "central", "x_ec", "fixed_obstacle(box)")
    set_arc_inaccessible(m, "central", "x_ec")
    with ExperienceStore(tmp_path / "e.sqlite") as store:
        store.save(m)
    later = load_map(IRST)
    with ExperienceStore(tmp_path / "e.sqlite") as store:
        store.load_into(later)
    assert arc_accessible(later, "x_wc", "west_n1")
    assert not arc_accessible(later, "central", "x_ec")


def test_a_fixed_obstacle_belief_expires_after_a_long_time(tmp_path):
    m = load_map(IRST)
    arc_add_failure_description(m, "central", "x_ec", "fixed_obstacle(box)")
    set_arc_inaccessible(m, "central", "x_ec")
    with ExperienceStore(tmp_path / "e.sqlite") as store:
        store.save(m)
    for elapsed, blocked in ((600.0, True), (3600.0, False)):
        later = load_map(IRST)
        with ExperienceStore(tmp_path / "e.sqlite") as store:
            store.load_into(later, elapsed=elapsed)
        assert arc_accessible(later, "central", "x_ec") is not blocked


def test_a_run_that_passes_the_place_again_clears_the_belief(tmp_path):
    db = tmp_path / "e.sqlite"
    m = load_map(IRST)
    arc_add_failure_description(m, "reception", "west_s", "fixed_obstacle(box)")
    set_arc_inaccessible(m, "reception", "west_s")
    with ExperienceStore(db) as store:
        store.save(m, session=Session(0.0, ("reception",), "failure"))
    # plain.yaml's robot leaves the reception by west_s; a strategy that ignores beliefs (moves) is not needed:
    # the store's belief is cleared by a session whose history crosses the arc
    later = load_map(IRST)
    store, loaded = open_experience(db, later)
    assert loaded == 2 and not arc_accessible(later, "reception", "west_s")
    from planning.experience import save_run

    save_run(store, later, outcome="success", history=["reception", "west_s", "x_wc"], details={})
    store.close()
    third = load_map(IRST)
    with ExperienceStore(db) as store:
        store.load_into(third)
    assert arc_accessible(third, "reception", "west_s")


def test_same_store_scenario_and_seed_give_the_same_trace(tmp_path):
    db = tmp_path / "e.sqlite"
    run_scenario(SC / "irst_printer.yaml", out_dir=tmp_path / "r1", pictures=False, experience=db)
    shutil.copy(db, tmp_path / "copy.sqlite")
    a = run_scenario(SC / "irst_printer.yaml", out_dir=tmp_path / "a", pictures=False, experience=db)
    b = run_scenario(SC / "irst_printer.yaml", out_dir=tmp_path / "b", pictures=False,
                     experience=tmp_path / "copy.sqlite")
    wall = re.compile(r"wall [0-9.]+ ?m?s")
    assert wall.sub("", a["trace_text"]) == wall.sub("", b["trace_text"])
    assert (tmp_path / "a" / "steps.txt").read_text() == (tmp_path / "b" / "steps.txt").read_text().replace(
        "copy.sqlite", "e.sqlite")
    strip = lambda r: {k: v for k, v in r.items() if k not in ("wall_time", "out_dir", "trace_text", "experience")}  # noqa: E731
    assert strip(a) == strip(b)


def test_another_maps_store_is_refused_with_one_line_and_exit_2(tmp_path):
    db = tmp_path / "other.sqlite"
    with ExperienceStore(db) as store:
        store.save(load_map(ROOT / "tests" / "data" / "maps" / "figure4.yaml"))
    before = db.read_bytes()
    res = tacnav("run", SC / "irst_printer.yaml", "--experience", db, "--out", tmp_path / "r", "--quiet")
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and str(db) in lines[0] and "not of map 'irst'" in lines[0]
    assert db.read_bytes() == before and not (tmp_path / "r" / "result.json").exists()


@pytest.mark.parametrize("content", [b"this is not a database\n" * 100, b"SQLite format 3\x00" + b"\xff" * 2000])
def test_a_corrupt_store_is_one_line_naming_the_file_and_exit_2(tmp_path, content):
    db = tmp_path / "broken.sqlite"
    db.write_bytes(content)
    res = tacnav("run", SC / "irst_printer.yaml", "--experience", db, "--out", tmp_path / "r", "--quiet")
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tacnav run: ") and str(db) in lines[0]
    assert db.read_bytes() == content  # nothing written over it


def test_an_experience_path_that_is_a_directory_is_refused(tmp_path):
    res = tacnav("run", SC / "irst_printer.yaml", "--experience", tmp_path, "--out", tmp_path / "r", "--quiet")
    assert res.returncode == 2 and "is a directory" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_a_shell_session_starts_from_the_store_and_saves_what_it_learned(tmp_path):
    import pexpect

    db = tmp_path / "e.sqlite"
    run_scenario(SC / "irst_printer.yaml", out_dir=tmp_path / "r1", pictures=False, experience=db)
    env = dict(os.environ, PYTHONUNBUFFERED="1", PYTHONPATH=str(ROOT))
    child = pexpect.spawn(sys.executable, ["-m", "reasoner.cli", "shell", "--scenario", "scenarios/plain.yaml",
                                           "--experience", str(db), "--quiet"],
                          cwd=str(ROOT), encoding="utf-8", timeout=90, env=env, dimensions=(40, 200))
    child.expect(r"\?- ")
    child.sendline("arc_accessible(x_wc, west_n1) -> A = yes ; A = no.")
    child.expect(r"\?- ")
    assert "A = no." in child.before  # the cut learned by the run is believed in the session
    child.sendline("arc_add_failure_description(central, x_ec, fixed_obstacle(cart)), set_arc_inaccessible(central, x_ec).")
    child.expect(r"\?- ")
    child.sendline("halt.")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
    with ExperienceStore(db) as store:
        assert len(store.sessions()) == 2
        assert any(a == "central" and b == "x_ec" and f.kind == "fixed_obstacle" for a, b, f in store.failures())


def test_shell_experience_needs_a_scenario():
    res = tacnav("shell", "--map", IRST, "--experience", "x.sqlite")
    assert res.returncode == 2 and "--experience needs --scenario" in res.stderr


def test_replay_with_experience_starts_from_the_store(tmp_path):
    batch = tmp_path / "b"
    made = tacnav("batch", SC / "irst_printer.yaml", "--strategies", "plan_execute.pl", "--seeds", "7",
                  "--out", batch, "--workers", "1")
    assert made.returncode in (0, 1), made.stderr
    db = tmp_path / "e.sqlite"
    run_scenario(SC / "irst_printer.yaml", out_dir=tmp_path / "r1", pictures=False, experience=db)
    res = tacnav("replay", batch, "irst_printer-plan_execute-7", "--experience", db, "--out", tmp_path / "re",
                 "--quiet")
    assert res.returncode == 0, res.stdout + res.stderr  # the stored run failed at the obstacle; with the store it goes round
    r = result(tmp_path / "re")
    assert r["planned_paths"][0] == AROUND and r["experience"]["file"] == str(db)

"""Learning batches: ``tacnav batch --learn``: each strategy's seeds in order, each run from the experience
of the ones before, one store per strategy; deterministic; the learning curve in the summary."""

from __future__ import annotations

import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from planning.experience import ExperienceStore
from planning.map import arc_add_failure_description, load_map, set_arc_inaccessible
from reasoner.batch.plan import plan_runs
from reasoner.batch.store import ResultStore
from reasoner.batch.summary import learning_curves, median_interval

ROOT = Path(__file__).resolve().parent.parent
PRINTER = ROOT / "scenarios" / "irst_printer.yaml"
WEST = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]


def tacnav(*argv, timeout=400):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "reasoner.cli", *map(str, argv)], capture_output=True, text=True,
                          cwd=ROOT, env=env, timeout=timeout)


def learn(out, *extra):
    return tacnav("batch", PRINTER, "--strategies", "learning.pl", "plan_execute.pl", "--seeds", "1-3", "--learn",
                  "--out", out, "--workers", "2", "--quiet", *extra)


def comparable(rows):
    keys = ("run_id", "learn_index", "outcome", "reason", "sim_time", "distance", "replans", "navigations",
            "failures", "history")
    return [{k: r[k] for k in keys} | {"planned": r["result"]["planned_paths"],
                                        "records": {k: v for k, v in r["result"]["experience"].items()
                                                    if k != "file"}} for r in rows]


@pytest.fixture(scope="module")
def twice(tmp_path_factory):
    base = tmp_path_factory.mktemp("learn")
    runs = [learn(base / "a"), learn(base / "b")]
    return base, runs


def test_a_learning_batch_is_deterministic_same_command_same_results(twice):
    base, runs = twice
    assert [r.returncode for r in runs] == [0, 0], runs[0].stderr
    with ResultStore(base / "a", readonly=True) as a, ResultStore(base / "b", readonly=True) as b:
        ra, rb = a.rows(), b.rows()
    assert len(ra) == 6 and comparable(ra) == comparable(rb)


def test_each_run_starts_from_the_experience_of_the_ones_before(twice):
    base, _ = twice
    with ResultStore(base / "a", readonly=True) as store:
        rows = {r["run_id"]: r for r in store.rows()}
    seq = [rows[f"irst_printer-learning-{s}"] for s in (1, 2, 3)]
    assert [r["learn_index"] for r in seq] == [0, 1, 2]
    assert [r["result"]["experience"]["records_loaded"] for r in seq][0] == 0
    # the first run met the obstacle on x_wc-west_n1, cut the arc and went round (two navigations) ...
    assert seq[0]["outcome"] == "success" and [f["arc"] for f in seq[0]["failures"]] == [["x_wc", "west_n1"]]
    assert seq[0]["navigations"] == 2
    for r in seq[1:]:  # ... the later runs go round from their first plan
        assert r["outcome"] == "success" and r["failures"] == [] and r["navigations"] == 1
        assert "west_n1" not in r["history"] and r["result"]["experience"]["records_loaded"] > 0
        assert r["sim_time"] < seq[0]["sim_time"]
    assert seq[2]["result"]["experience"]["records_loaded"] >= seq[1]["result"]["experience"]["records_loaded"]
    # plan_execute learns nothing it could use: no run of its sequence saw what learning.pl's store holds
    pe = [rows[f"irst_printer-plan_execute-{s}"] for s in (1, 2, 3)]
    assert [r["outcome"] for r in pe] == ["failure"] * 3
    with sqlite3.connect(base / "a" / "results.sqlite") as db:
        assert sorted(db.execute("SELECT run_id, learn_index FROM runs WHERE strategy = 'plan_execute.pl'")) == [
            ("irst_printer-plan_execute-1", 0), ("irst_printer-plan_execute-2", 1), ("irst_printer-plan_execute-3", 2)]


def test_strategies_never_share_a_store(twice):
    base, _ = twice
    with ExperienceStore(base / "a" / "experience" / "learning.sqlite") as ls, \
            ExperienceStore(base / "a" / "experience" / "plan_execute.sqlite") as ps:
        assert [s.details["strategy"] for s in ls.sessions()] == ["learning.pl"] * 3
        assert [s.details["strategy"] for s in ps.sessions()] == ["plan_execute.pl"] * 3
        assert not any(f.kind == "fixed_obstacle" for *_, f in ps.failures())


def test_the_summary_shows_the_learning_curve(twice):
    base, _ = twice
    md = (base / "a" / "summary.md").read_text()
    assert "## Learning curve" in md and "### learning" in md and "### plan_execute" in md
    assert "| 2 | 0-2 | 3/3 (100%) |" in md  # learning.pl, after its third run
    assert (base / "a" / "summary.png").stat().st_size > 20_000


def test_the_same_command_again_makes_nothing(twice):
    base, _ = twice
    again = learn(base / "a")
    assert again.returncode == 0 and "0 runs made, 6 already done" in again.stderr


def test_replay_of_a_learning_run_starts_from_the_store_as_it_was(twice):
    base, _ = twice
    res = tacnav("replay", base / "a", "irst_printer-learning-2", "--quiet", "--out", base / "replay")
    assert res.returncode == 0, res.stdout + res.stderr
    assert "same result as the stored run" in res.stdout


def test_an_experience_file_every_sequence_starts_from(tmp_path):
    db = tmp_path / "prior.sqlite"
    m = load_map(ROOT / "scenarios" / "maps" / "irst.yaml")
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle(box)")
    set_arc_inaccessible(m, "x_wc", "west_n1")
    with ExperienceStore(db) as store:
        store.save(m)
    before = db.read_bytes()
    res = tacnav("batch", PRINTER, "--strategies", "plan_execute.pl", "--seeds", "1", "--learn", "--experience", db,
                 "--out", tmp_path / "b", "--quiet")
    assert res.returncode == 0, res.stderr
    with ResultStore(tmp_path / "b", readonly=True) as store:
        (row,) = store.rows()
    assert row["outcome"] == "success" and row["result"]["planned_paths"][0] != WEST
    assert db.read_bytes() == before  # copied, never written


def test_learn_options_are_checked_before_anything_runs(tmp_path):
    res = tacnav("batch", PRINTER, "--experience", tmp_path / "x.sqlite", "--out", tmp_path / "b")
    assert res.returncode == 2 and "--experience needs --learn" in res.stderr
    bad = tmp_path / "bad.sqlite"
    bad.write_bytes(b"not a database" * 100)
    res = tacnav("batch", PRINTER, "--learn", "--experience", bad, "--out", tmp_path / "b")
    assert res.returncode == 2 and str(bad) in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "b").exists()


def test_learning_fingerprints_chain_so_an_early_change_remakes_the_rest():
    a = plan_runs([PRINTER], strategies=["plan_execute.pl"], seeds=[1, 2, 3], learn=True)
    b = plan_runs([PRINTER], strategies=["plan_execute.pl"], seeds=[0, 1, 2, 3], learn=True)
    plain = plan_runs([PRINTER], strategies=["plan_execute.pl"], seeds=[1, 2, 3])
    assert [s.learn_index for s in a] == [0, 1, 2] and [s.learn_index for s in plain] == [None] * 3
    assert not {s.fingerprint for s in a} & {s.fingerprint for s in b}  # a run put first changes every later one
    assert not {s.fingerprint for s in a} & {s.fingerprint for s in plain}


def test_learning_curve_points_and_median_interval():
    rows = [{"strategy": "s.pl", "learn_index": i, "outcome": "success" if i else "failure", "sim_time": 10.0 - i}
            for i in range(4)]
    pts = learning_curves(rows, window=3)["s"]
    assert [(p.start, p.runs, p.successes) for p in pts] == [(0, 1, 0), (0, 2, 1), (0, 3, 2), (1, 3, 3)]
    assert pts[-1].median_time == 8.0 and pts[-1].time_ci == (7.0, 9.0)
    lo, hi = median_interval([float(v) for v in range(1, 41)])
    assert (lo, hi) == (14.0, 27.0)  # the tables: ranks 14 and 27 for n = 40


def test_the_recurring_family_parks_the_cart_at_the_same_place_every_time():
    from reasoner.batch.family import load_family

    fam = load_family(ROOT / "scenarios" / "families" / "irst_recurring.yaml")
    for seed in range(1, 13):
        data = fam.draw(seed)
        fam.validate(data, seed)
        carts = [e["fixed_obstacle"]["arc"] for e in data["events"] if "fixed_obstacle" in e]
        assert carts == [["x_wc", "west_n1"]]

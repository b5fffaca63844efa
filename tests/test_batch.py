"""The batch runner: results store, summary statistics, families, and real batches of real runs.

The statistics are checked against independent computations (a brute-force
scan for the Wilson interval, the ``statistics`` module over the runs' own
``result.json`` files); the batches run the real simulator and Prolog engine,
each run in its own process, with short scenarios and small limits.
"""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import sqlite3
import statistics
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import networkx as nx
import pytest
import yaml

from reasoner.batch import BatchError, parse_seeds, plan_runs, run_batch
from reasoner.batch_family import FamilyError, load_family
from reasoner.batch_store import CSV_COLUMNS, ResultStore, row_from_result
from reasoner.batch_summary import Z95, summarize, summary_markdown, wilson_interval
from reasoner.cli import main as cli_main

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "batch"
IRST = ROOT / "scenarios" / "maps" / "irst.yaml"
PY = sys.executable


# -- seeds ------------------------------------------------------------------------


def test_parse_seeds_forms():
    assert parse_seeds("1-5") == [1, 2, 3, 4, 5]
    assert parse_seeds("3") == [3]
    assert parse_seeds("9,1,4,4") == [1, 4, 9]
    assert parse_seeds("1-3, 10-11") == [1, 2, 3, 10, 11]


@pytest.mark.parametrize("bad", ["", "a", "5-1", "1-", "-3", "1,,2"])
def test_parse_seeds_rejects_with_the_offending_part(bad):
    with pytest.raises(BatchError, match="--seeds"):
        parse_seeds(bad)


# -- Wilson interval ----------------------------------------------------------------


def _wilson_brute(k, n, steps=200_000):
    """The Wilson interval by definition: every p with |k/n - p| <= z sqrt(p(1-p)/n), by scanning p."""
    phat = k / n
    inside = [i / steps for i in range(steps + 1)
              if (phat - i / steps) ** 2 <= Z95 ** 2 * (i / steps) * (1 - i / steps) / n + 1e-15]
    return min(inside), max(inside)


@pytest.mark.parametrize("k,n", [(0, 1), (1, 1), (0, 10), (3, 10), (5, 10), (10, 10), (17, 40), (199, 200)])
def test_wilson_interval_is_the_score_interval(k, n):
    lo, hi = wilson_interval(k, n)
    blo, bhi = _wilson_brute(k, n)
    assert lo == pytest.approx(blo, abs=2e-5)
    assert hi == pytest.approx(bhi, abs=2e-5)
    assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_wilson_interval_edges():
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError, match="successes=5, n=3"):
        wilson_interval(5, 3)


# -- store ---------------------------------------------------------------------------


def _result(i, outcome="success", strategy="a.pl", scenario="s"):
    return {
        "scenario": scenario, "strategy": strategy, "seed": i, "outcome": outcome, "reason": "",
        "goal": "g", "goal_node": "g", "final_node": "g", "sim_time": 10.0 + i, "wall_time": 1.0,
        "distance": 5.0 + i, "replans": i % 2, "navigations": 1 + i % 2,
        "failures": [{"kind": "obstacle", "at": 3.0, "arc": ["a", "b"]}] * (i % 3), "history": ["a", "b"],
        "navlevel": "smart", "planned_paths": [["a", "b"]], "trace_text": f"trace {i}\n  line",
    }


def test_store_keeps_every_field_and_the_trace(tmp_path):
    with ResultStore(tmp_path) as store:
        r = _result(4)
        store.put(row_from_result(r, run_id="s-a-4", spec={"seed": 4}, fingerprint="f"))
        row = store.get("s-a-4")
    assert row["trace"] == "trace 4\n  line"
    assert row["failures"] == r["failures"] and row["history"] == ["a", "b"]
    assert row["result"] == {k: v for k, v in r.items() if k != "trace_text"}
    assert row["spec"] == {"seed": 4} and row["fingerprint"] == "f"
    # the file is a plain SQLite database, readable by any client, in WAL mode
    db = sqlite3.connect(tmp_path / "results.sqlite")
    assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert db.execute("SELECT outcome, sim_time FROM runs").fetchall() == [("success", 14.0)]


def test_store_csv_has_one_line_per_run(tmp_path):
    with ResultStore(tmp_path) as store:
        for i in range(3):
            store.put(row_from_result(_result(i), run_id=f"s-a-{i}"))
        store.put(row_from_result(_result(1, "failure"), run_id="s-a-1"))  # replaces
        store.write_csv()
    with (tmp_path / "results.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["run_id"] for r in rows] == ["s-a-0", "s-a-1", "s-a-2"]
    assert rows[1]["outcome"] == "failure"
    assert tuple(rows[0]) == CSV_COLUMNS
    assert json.loads(rows[2]["failures"])[0]["kind"] == "obstacle"


# -- summary --------------------------------------------------------------------------


def test_summary_groups_and_counts():
    rows = [dict(_result(i, "success" if i < 3 else "timeout", strategy="x/a.pl"), family="f1") for i in range(5)]
    rows += [dict(_result(i, "failure", strategy="b.pl"), family="f2") for i in range(2)]
    a, b = summarize(rows)
    assert (a.label, a.runs, a.successes, b.label, b.successes) == ("a", 5, 3, "b", 0)
    assert a.sim_time.median == 11.0 and a.sim_time.mean == pytest.approx(11.0)  # successes: 10, 11, 12
    assert a.failure_kinds == Counter(obstacle=sum(i % 3 for i in range(5)))
    assert a.outcomes == Counter(success=3, timeout=2)
    assert a.ci == wilson_interval(3, 5)
    md = summary_markdown(rows)
    assert "| a | 5 | 3 (60%) |" in md and "## Per scenario family and strategy" in md
    lo, hi = wilson_interval(3, 5)
    assert f"{100 * lo:.0f}%-{100 * hi:.0f}%" in md


# -- families --------------------------------------------------------------------------


def _family(tmp_path, **changes):
    data = yaml.safe_load((ROOT / "scenarios/families/irst_disturbed.yaml").read_text())
    data["map"] = str(IRST)
    data["strategy"] = str(DATA / "raises.pl")  # any existing file: drawing does not run it
    data.update(changes)
    path = tmp_path / "fam.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_family_draws_are_reproducible_valid_and_within_bounds(tmp_path):
    path = _family(tmp_path)
    f1, f2 = load_family(path), load_family(path)
    g = f1.map.graph
    draws = [f1.draw(s) for s in range(40)]
    assert draws == [f2.draw(s) for s in range(40)]  # same file, same seed: same scenario
    assert len({json.dumps(d, sort_keys=True) for d in draws}) == 40
    kinds = Counter()
    for seed, d in enumerate(draws):
        sc = f1.scenario(seed)  # passes the scenario validator
        assert sc.name == f"irst_disturbed_{seed}" and sc.seed == seed
        assert sc.start in ("reception", "office_w1", "lab", "office_c1") and sc.goal_node != sc.start
        blocked = []
        for ev in d["events"]:
            (kind,) = [k for k in ev if k != "at"]
            kinds[kind] += 1
            if kind == "fixed_obstacle":
                a, b = ev[kind]["arc"]
                assert {g.nodes[a]["type"], g.nodes[b]["type"]} <= {"corridor", "cross"}
                assert not {a, b} & {sc.start, sc.goal_node}
                assert 0.3 <= ev[kind]["where"] <= 0.7 and 0 <= ev["at"] <= 20
                blocked.append((a, b))
            elif kind == "crowd":
                assert 3 <= ev[kind]["people"] <= 6 and 20 <= ev[kind]["duration"] <= 90
            elif kind == "landmark_miss":
                assert g.nodes[ev[kind]["node"]]["type"] == "cross"
        assert sum(1 for ev in d["events"] if "fixed_obstacle" in ev) <= 2
        h = g.copy()
        h.remove_edges_from(blocked)
        assert nx.has_path(h, sc.start, sc.goal_node)  # reachable: true
    assert all(kinds[k] > 0 for k in ("fixed_obstacle", "crowd", "emergency_stop", "landmark_miss"))


@pytest.mark.parametrize("change,message", [
    ({"colour": 1}, "unknown key 'colour'"),
    ({"start": {"choice": ["reception", "nowhere"]}}, "start: 'nowhere' is not a node"),
    ({"goal": "unicorn"}, "goal: 'unicorn' is neither a node nor an object"),
    ({"disturbances": {"crowd": {"nodes": [], "count": 1}}}, "disturbances.crowd.nodes: an empty list"),
    ({"disturbances": {"crowd": {"nodes": ["central"], "people": {"uniform": [1, 3]}}}},
     "disturbances.crowd.people: must be an integer"),
    ({"disturbances": {"emergency_stop": {"at": {"uniform": [5, 900]}, "duration": 1}}},
     "disturbances.emergency_stop.at: can reach 900"),
    ({"disturbances": {"fixed_obstacle": {"arcs": [["reception", "lab"]]}}},
     "disturbances.fixed_obstacle.arcs: \\['reception', 'lab'\\] is not an arc"),
    ({"disturbances": {"flood": {}}}, "disturbances.flood: unknown disturbance"),
    ({"navlevel": {"choice": ["smart", "clever"]}}, "navlevel.choice: 'clever' is not one of smart, dumb"),
])
def test_family_errors_name_file_and_key(tmp_path, change, message):
    path = _family(tmp_path, **change)
    with pytest.raises(FamilyError, match=f"^{path}: .*{message}"):
        load_family(path)

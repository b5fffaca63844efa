"""The batch runner: results store, summary statistics, families, and real batches of real runs.

The statistics are checked against independent computations (a brute-force
scan for the Wilson interval, the ``statistics`` module over the runs' own
``result.json`` files); the batches run the real simulator and Prolog engine,
each run in its own process, with short scenarios and small limits.
"""

from __future__ import annotations

import csv
import json
import re
import shutil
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

from reasoner.batch.plan import BatchError, parse_seeds, plan_runs, run_batch
from reasoner.batch.family import FamilyError, load_family
from reasoner.batch.store import CSV_COLUMNS, ResultStore, StoreError, row_from_result
from reasoner.batch.summary import Z95, summarize, summary_markdown, wilson_interval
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


# -- planning a batch -----------------------------------------------------------------


def test_plan_defaults_to_each_scenario_own_strategy_and_seed():
    specs = plan_runs([ROOT / "scenarios/irst_printer.yaml", DATA / "short_west.yaml"])
    assert [s.run_id for s in specs] == ["irst_printer-reactive-7", "short_west-plan_execute-1"]
    fam = plan_runs(families=[ROOT / "scenarios/families/irst_disturbed.yaml"])
    assert [s.seed for s in fam] == list(range(1, 11))
    assert fam[2].run_id == "irst_disturbed_3-reactive-3" and fam[2].family == "irst_disturbed"
    assert fam[2].data == load_family(ROOT / "scenarios/families/irst_disturbed.yaml").draw(3)


def test_plan_fingerprint_follows_the_inputs(tmp_path):
    strategy = tmp_path / "mine.pl"
    strategy.write_text((ROOT / "strategies/plan_execute.pl").read_text())
    (a,) = plan_runs([DATA / "short_west.yaml"], strategies=[str(strategy)])
    (b,) = plan_runs([DATA / "short_west.yaml"], strategies=[str(strategy)])
    strategy.write_text(strategy.read_text() + "\n% an edit\n")
    (c,) = plan_runs([DATA / "short_west.yaml"], strategies=[str(strategy)])
    (d,) = plan_runs([DATA / "short_west.yaml"], strategies=[str(strategy)], wall_limit=5)
    assert a.fingerprint == b.fingerprint and len({a.fingerprint, c.fingerprint, d.fingerprint}) == 3


def test_plan_refuses_clashing_run_ids(tmp_path):
    twin = tmp_path / "short_west.yaml"
    twin.write_text((DATA / "short_west.yaml").read_text().replace("../../../scenarios", str(ROOT / "scenarios")))
    with pytest.raises(BatchError, match="two runs would share the run id 'short_west-plan_execute-1'"):
        plan_runs([DATA / "short_west.yaml", twin])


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


def test_summary_png_one_colour_per_strategy_and_counts_apart():
    from matplotlib.colors import to_hex

    from reasoner.batch.summary import summary_figure

    # b has no successful run: its colour stays its own in the time panel, and c keeps c's
    rows = []
    for fam in ("f1", "f2", "f3"):
        rows += [dict(_result(i, "success", strategy="a.pl"), family=fam) for i in range(19)]
        rows += [dict(_result(i, "failure", strategy="b.pl"), family=fam) for i in range(20)]
        rows += [dict(_result(i, "success" if i % 2 else "failure", strategy="c.pl"), family=fam)
                 for i in range(20)]
    fig = summary_figure(rows)
    ax1, ax2 = fig.axes[:2]

    def colours_by_strategy(ax):
        by = {}
        for bar in ax.patches:
            slot = round(bar.get_x() + bar.get_width() / 2)  # the strategy's tick: a=0, b=1, c=2
            by.setdefault(slot, set()).add(to_hex(bar.get_facecolor()))
        return by

    rate, time = colours_by_strategy(ax1), colours_by_strategy(ax2)
    assert all(len(c) == 1 for c in rate.values()) and len({next(iter(c)) for c in rate.values()}) == 3
    assert 1 not in time and time[0] == rate[0] and time[2] == rate[2]
    assert any(t.get_text() == "no success" for t in ax2.texts)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    counts = [t for t in ax1.texts if "/" in t.get_text()]
    assert sorted(t.get_text() for t in counts) == ["0/20"] * 3 + ["10/20"] * 3 + ["19/19"] * 3
    boxes = [t.get_window_extent(renderer) for t in counts]
    assert not any(p.overlaps(q) for i, p in enumerate(boxes) for q in boxes[i + 1:])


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
    assert "different versions" not in md
    assert "| a | `-` | 2 | - |" in md  # a's two timeouts have no reason
    rows[5]["reason"] = "navigation(failure, obstacle(x_wc, west_n1))"
    rows[6]["reason"] = "navigation(failure, obstacle(central, x_ec))"
    # rows without reason_term (a store of an earlier version): grouped by their text's shape
    assert ("| b | `navigation(failure, obstacle)` | 2 | navigation(failure, obstacle(x_wc, west_n1)) |"
            in summary_markdown(rows))
    rows[0]["code_version"], rows[1]["code_version"] = "aaa", "bbb"
    assert "made by 2 different versions of the tacnav code" in summary_markdown(rows)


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
        route = nx.dijkstra_path(g, sc.start, sc.goal_node, weight="geometric")
        route_arcs = {frozenset(a) for a in zip(route, route[1:])}
        for ev in d["events"]:
            (kind,) = [k for k in ev if k != "at"]
            kinds[kind] += 1
            if kind == "fixed_obstacle":
                a, b = ev[kind]["arc"]
                assert {g.nodes[a]["type"], g.nodes[b]["type"]} <= {"corridor", "cross"}
                assert not {a, b} & {sc.start, sc.goal_node}
                assert frozenset((a, b)) in route_arcs  # on_route: where it matters
                assert 0.3 <= ev[kind]["where"] <= 0.7 and 0 <= ev["at"] <= 20
                blocked.append((a, b))
            elif kind == "crowd":
                assert 3 <= ev[kind]["people"] <= 6 and 20 <= ev[kind]["duration"] <= 90
                assert ev[kind]["node"] in route and g.nodes[ev[kind]["node"]]["type"] == "corridor"
            elif kind == "landmark_miss":
                assert ev[kind]["node"] in route and g.nodes[ev[kind]["node"]]["type"] == "cross"
        assert sum(1 for ev in d["events"] if "fixed_obstacle" in ev) <= 1
        h = g.copy()
        h.remove_edges_from(blocked)
        assert nx.has_path(h, sc.start, sc.goal_node)  # reachable: true
    assert all(kinds[k] > 0 for k in ("fixed_obstacle", "crowd", "emergency_stop", "landmark_miss"))


def test_the_building300_family_puts_its_disturbances_on_the_route():
    fam = load_family(ROOT / "scenarios/families/building300.yaml")
    g = fam.map.graph
    assert g.number_of_nodes() == 300
    for seed in range(1, 9):
        sc = fam.scenario(seed)
        route = nx.dijkstra_path(g, sc.start, sc.goal_node, weight="geometric")
        arcs = {frozenset(a) for a in zip(route, route[1:])}
        for ev in fam.draw(seed)["events"]:
            if "fixed_obstacle" in ev:
                assert frozenset(ev["fixed_obstacle"]["arc"]) in arcs
            elif "crowd" in ev or "landmark_miss" in ev:
                assert next(iter(v for k, v in ev.items() if k != "at"))["node"] in route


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
    ({"disturbances": {"crowd": {"nodes": {"on_route": ["hallway"]}}}},
     "disturbances.crowd.nodes.on_route: unknown node type 'hallway'"),
    ({"disturbances": {"fixed_obstacle": {"arcs": {"between": ["room", "hallway"]}}}},
     "disturbances.fixed_obstacle.arcs.between: unknown node type 'hallway'"),
    ({"navlevel": {"choice": ["smart", "clever"]}}, "navlevel.choice: 'clever' is not one of smart, dumb"),
])
def test_family_errors_name_file_and_key(tmp_path, change, message):
    path = _family(tmp_path, **change)
    with pytest.raises(FamilyError, match=f"^{path}: .*{message}"):
        load_family(path)


# -- real batches: every run a real simulation in its own process -----------------------

SHORT = [DATA / "short_west.yaml", DATA / "short_blocked.yaml"]
STRATEGIES = ["plan_execute.pl", "reactive.pl"]
#: Fields that legitimately differ between two makings of one run.
VOLATILE = {"wall_time", "finished_at", "code_version"}


def _comparable(row):
    """A row without what depends on the wall clock or the batch directory."""
    out = {k: v for k, v in row.items() if k not in VOLATILE | {"spec", "result"}}
    out["trace"] = re.sub(r", wall [0-9.]+ ?[a-z]+\]", "]", row["trace"])  # wall times in the trace tree
    out["result"] = {k: v for k, v in row["result"].items() if k not in VOLATILE}
    out["spec"] = {k: v for k, v in row["spec"].items() if k != "out_dir"}
    return out


@pytest.fixture(scope="module")
def small_batch(tmp_path_factory):
    """2 strategies x 2 seeds x 2 scenarios, 2 worker processes."""
    out = tmp_path_factory.mktemp("small")
    specs = plan_runs(SHORT, strategies=STRATEGIES, seeds=[1, 2], wall_limit=60)
    lines = []
    report = run_batch(specs, out, workers=2, echo=lines.append)
    return out, specs, report, lines


def test_small_batch_records_every_run_as_its_result_json(small_batch):
    out, specs, report, lines = small_batch
    assert report.complete and report.made == 8 and report.skipped == 0
    assert len(lines) == 8 and all("/8] " in line for line in lines)  # one progress line per run
    with ResultStore(out) as store:
        rows = store.rows()
    assert [r["run_id"] for r in rows] == [s.run_id for s in specs]  # both in natural order
    assert {(r["scenario"], r["strategy"], r["seed"]) for r in rows} == {
        (sc, st, seed) for sc in ("short_west", "short_blocked") for st in STRATEGIES for seed in (1, 2)}
    for r in rows:
        on_disk = json.loads((out / "runs" / r["run_id"] / "result.json").read_text())
        assert r["result"] == on_disk  # every field of result.json, as the run wrote it
        for k in ("outcome", "sim_time", "distance", "replans", "navigations", "final_node"):
            assert r[k] == on_disk[k]
        assert r["failures"] == on_disk["failures"] and r["history"] == on_disk["history"]
        assert r["trace"].strip() == (out / "runs" / r["run_id"] / "trace.txt").read_text().strip()
        assert r["trace"].strip()
    # the scenarios give the summary something to tell: the plain drive succeeds, and
    # plan_execute, which never replans, fails at the obstacle of the blocked one
    by = {(r["scenario"], Path(r["strategy"]).stem, r["seed"]): r for r in rows}
    assert all(r["outcome"] in ("success", "failure") for r in rows)
    for seed in (1, 2):
        assert by["short_west", "plan_execute", seed]["outcome"] == "success"
        assert by["short_blocked", "plan_execute", seed]["outcome"] == "failure"
        assert "obstacle" in {f["kind"] for f in by["short_blocked", "plan_execute", seed]["failures"]}
    with (out / "results.csv").open() as f:
        assert [r["run_id"] for r in csv.DictReader(f)] == [r["run_id"] for r in rows]


def test_small_batch_summary_matches_the_runs(small_batch):
    out = small_batch[0]
    results = [json.loads(p.read_text()) for p in sorted((out / "runs").glob("*/result.json"))]
    assert len(results) == 8
    md = (out / "summary.md").read_text()
    for strategy in STRATEGIES:
        mine = [r for r in results if r["strategy"] == strategy]
        ok = [r for r in mine if r["outcome"] == "success"]
        lo, hi = wilson_interval(len(ok), len(mine))
        kinds = Counter(f["kind"] for r in mine for f in r["failures"])
        line = next(ln for ln in md.splitlines() if ln.startswith(f"| {Path(strategy).stem} |"))
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[1] == str(len(mine))
        assert cells[2] == f"{len(ok)} ({100 * len(ok) / len(mine):.0f}%)"
        assert cells[3] == f"{100 * lo:.0f}%-{100 * hi:.0f}%"
        for cell, key in zip(cells[4:8], ("sim_time", "distance", "replans", "navigations")):
            vals = [r[key] for r in ok]
            assert cell == f"{statistics.median(vals):.1f} / {statistics.fmean(vals):.1f}"
        o = Counter(r["outcome"] for r in mine)
        assert cells[8] == f"{o['failure']} / {o['timeout']} / {o['error']}"
        assert cells[9] == (", ".join(f"{k} {n}" for k, n in sorted(kinds.items())) or "-")
    assert "## Per scenario family and strategy" in md  # two scenarios: per-family table too
    import matplotlib.image

    img = matplotlib.image.imread(out / "summary.png")
    assert img.shape[0] > 200 and img.shape[1] > 400


def test_rerun_skips_every_recorded_run(small_batch):
    out, specs, _, _ = small_batch
    with ResultStore(out) as store:
        before = {r["run_id"]: r["finished_at"] for r in store.rows()}
    lines = []
    report = run_batch(specs, out, workers=2, echo=lines.append)
    assert (report.made, report.skipped) == (0, 8)
    assert lines == [f"{out}: 8 of 8 runs already done, 0 to make"]
    with ResultStore(out) as store:
        assert {r["run_id"]: r["finished_at"] for r in store.rows()} == before


def test_a_second_batch_on_the_same_directory_is_refused(small_batch):
    out, specs, _, _ = small_batch
    holder = subprocess.Popen([PY, "-c", "import sys, time; from reasoner.batch.plan import _lock; "
                               f"f = _lock(__import__('pathlib').Path({str(out)!r})); print('held', flush=True); "
                               "time.sleep(60)"], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(StoreError, match=f"another tacnav batch \\(pid {holder.pid}\\) is writing"):
            run_batch(specs, out, progress=False)
    finally:
        holder.kill()
        holder.wait()
    assert run_batch(specs, out, progress=False).skipped == 8  # free again once the holder is gone


def test_report_rebuilds_the_summary(small_batch, capsys):
    out = small_batch[0]
    expected = (out / "summary.md").read_text()
    (out / "summary.md").unlink()
    (out / "summary.png").unlink()
    assert cli_main(["report", str(out)]) == 0
    assert (out / "summary.md").read_text() == expected
    assert (out / "summary.png").stat().st_size > 0
    assert expected in capsys.readouterr().out
    assert cli_main(["report", str(out / "nothing")]) == 2


def test_replay_makes_the_same_run_again(small_batch):
    out = small_batch[0]
    run_id = "short_west-reactive-2"
    proc = subprocess.run([PY, "-m", "reasoner.cli", "replay", str(out), run_id, "--quiet"],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert f"replaying {run_id} (stored outcome: success)" in proc.stdout
    assert "same result as the stored run (success" in proc.stdout
    assert "navigation started along [west_s, x_wc, west_n1]" not in proc.stdout  # --quiet
    assert "trace:" in proc.stdout
    assert (out / "replay" / run_id / "trajectory.png").is_file()
    bad = subprocess.run([PY, "-m", "reasoner.cli", "replay", str(out), "short_west-reactiv-2"],
                         capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert bad.returncode == 2 and "did you mean short_west-reactive-2" in bad.stderr


def _descendants(pid):
    """Every live descendant of ``pid`` (its run processes, the fork server, ...)."""
    try:
        kids = [int(c) for t in Path(f"/proc/{pid}/task").iterdir() for c in (t / "children").read_text().split()]
    except OSError:
        return []
    return kids + [d for k in kids for d in _descendants(k)]


def _alive(pid):
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(") ")[1][0] != "Z"
    except OSError:
        return False


def test_killed_batch_loses_no_run_and_rerun_makes_each_run_once(tmp_path):
    out = tmp_path / "killed"
    cmd = [PY, "-m", "reasoner.cli", "batch", str(SHORT[0]), "--strategies", *STRATEGIES,
           "--seeds", "1-3", "--workers", "1", "--out", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    db = out / "results.sqlite"
    deadline = time.monotonic() + 120
    done, workers = 0, set()
    while done < 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.2)
        workers |= set(_descendants(proc.pid))
        if db.exists():
            with sqlite3.connect(db) as con:
                try:
                    done = con.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
                except sqlite3.OperationalError:
                    pass
    workers |= set(_descendants(proc.pid))
    assert proc.poll() is None, "the batch ended before it could be killed"
    proc.kill()  # SIGKILL: no chance to clean up
    proc.wait()
    for _ in range(50):  # the fork server notices its parent's death, then its runs die with it
        if not [w for w in workers if _alive(w)]:
            break
        time.sleep(0.1)
    assert len(workers) >= 2 and not [w for w in workers if _alive(w)]  # nothing left running
    with ResultStore(out) as store:
        first = {r["run_id"]: r["finished_at"] for r in store.rows()}
    assert 2 <= len(first) < 6
    # every committed run is there (synced at its commit: docs/batch.md, Durability), and the
    # report, which only reads, says what is missing
    report = subprocess.run([PY, "-m", "reasoner.cli", "report", str(out)], cwd=ROOT, capture_output=True,
                            text=True, timeout=120)
    assert report.returncode == 0, report.stderr
    assert f"{len(first)} runs: " in report.stdout
    assert f"**Not complete:** {6 - len(first)} run{'s' if 6 - len(first) > 1 else ''} of this batch" in report.stdout
    rerun = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=240)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{len(first)} of 6 runs already done, {6 - len(first)} to make" in rerun.stderr
    with ResultStore(out) as store:
        rows = store.rows()
    assert len(rows) == 6 and len({r["run_id"] for r in rows}) == 6
    assert {r["run_id"]: r["finished_at"] for r in rows if r["run_id"] in first} == first  # not made again
    with (out / "results.csv").open() as f:
        ids = [r["run_id"] for r in csv.DictReader(f)]
    assert sorted(ids) == sorted(r["run_id"] for r in rows)  # each run exactly once in the CSV too
    assert all(r["outcome"] == "success" for r in rows)


def test_error_crash_and_hangs_are_recorded_and_the_batch_goes_on(tmp_path):
    strategies = ["plan_execute.pl"] + [str(DATA / f) for f in ("raises.pl", "halts.pl", "spins.pl")]
    specs = plan_runs([SHORT[0]], strategies=strategies, seeds=[1], wall_limit=3)
    specs += plan_runs([DATA / "stall.yaml"], wall_limit=3)  # its own strategy: stalls.pl
    report = run_batch(specs, tmp_path, workers=2, hard_timeout=8, progress=False)
    assert report.complete and report.made == 5
    with ResultStore(tmp_path) as store:
        by = {Path(r["strategy"]).stem: r for r in store.rows()}
    assert by["plan_execute"]["outcome"] == "success"
    assert by["raises"]["outcome"] == "error" and "no_such_node" in by["raises"]["reason"]
    assert by["halts"]["outcome"] == "error"
    assert by["halts"]["reason"] == "the strategy called halt(3)"  # the run's guard cancels the halt
    assert by["stalls"]["outcome"] == "timeout" and "hard timeout" in by["stalls"]["reason"]
    assert by["spins"]["outcome"] == "timeout" and by["spins"]["reason"]
    assert by["spins"]["sim_time"] is not None  # ended by the run's own limit, with its figures
    md = (tmp_path / "summary.md").read_text()
    assert "Outcomes: success 1, failure 0, timeout 2, error 2." in md
    # --retry-errors makes the two error runs again, and only them
    again = run_batch(specs, tmp_path, workers=2, hard_timeout=8, progress=False, retry_errors=True)
    assert (again.made, again.skipped) == (2, 3)


def test_no_state_leaks_from_one_run_to_the_next(tmp_path):
    specs = plan_runs([SHORT[0]], strategies=[str(DATA / "leaks.pl")], seeds=[1, 2, 3], wall_limit=30)
    run_batch(specs, tmp_path, workers=1, progress=False)  # one after the other
    with ResultStore(tmp_path) as store:
        assert [(r["seed"], r["outcome"], r["reason"]) for r in store.rows()] == [
            (1, "success", ""), (2, "success", ""), (3, "success", "")]


def test_the_fork_server_never_holds_a_prolog_engine():
    code = ("import sys, reasoner.batch.preload as p; "
            "print('pyswip' in sys.modules, 'navlevel' in p.loaded, 'reasoner.run.runner' in p.loaded)")
    out = subprocess.run([PY, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60).stdout
    assert out.split() == ["False", "True", "True"]


def test_run_batch_from_a_script_without_a_main_guard(tmp_path):
    # multiprocessing would run such a script again in every run process; tacnav's do not
    script = tmp_path / "experiment.py"
    script.write_text(
        "from reasoner.batch.plan import plan_runs, run_batch\n"
        "print('top-level code ran', flush=True)\n"
        f"specs = plan_runs([{str(SHORT[0])!r}], strategies=['plan_execute.pl'], seeds=[1, 2])\n"
        f"print(run_batch(specs, {str(tmp_path / 'out')!r}, workers=2, progress=False).outcomes)\n"
    )
    for how in ([PY, str(script)], [PY, "-"]):  # a file, and the same read from stdin
        shutil.rmtree(tmp_path / "out", ignore_errors=True)
        proc = subprocess.run(how, input=script.read_text() if how[1] == "-" else None, capture_output=True,
                              text=True, cwd=ROOT, timeout=120)
        assert proc.stdout.splitlines() == ["top-level code ran", "{'success': 2}"], proc.stderr


def test_the_fork_server_restarts_when_the_code_changed():
    code = (
        "from multiprocessing import forkserver\n"
        "from reasoner.batch import pool as batch_pool\n"
        "from reasoner.batch.plan import plan_runs\n"
        "if __name__ == '__main__':\n"
        f"    spec = dict(plan_runs([{str(SHORT[0])!r}])[0].to_dict(), out_dir='/tmp/tacnav-test-fsr')\n"
        "    pids = []\n"
        "    for stale in (False, True, False):\n"
        "        if stale:\n"
        "            batch_pool._server_version = 'an older version'  # as if a source file changed\n"
        "        [(_, r)] = batch_pool.run_local([spec], workers=1, hard_timeout=60)\n"
        "        pids.append((forkserver._forkserver._forkserver_pid, r['outcome']))\n"
        "    print(pids[0] != pids[1] == pids[2], [o for _, o in pids])\n"
    )
    out = subprocess.run([PY, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.stdout.strip() == "True ['success', 'success', 'success']", out.stderr


def test_dask_cluster_gives_the_same_rows_as_local_processes(tmp_path):
    from distributed import LocalCluster

    specs = plan_runs([SHORT[1]], strategies=STRATEGIES, seeds=[1, 2], wall_limit=60)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        local = run_batch(specs, tmp_path / "local", workers=2, progress=False)  # same code, same minute
        remote = run_batch(specs, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
        again = run_batch(specs, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    assert local.complete and remote.complete and remote.made == 4
    assert (again.made, again.skipped) == (0, 4)  # the same resume behaviour
    with ResultStore(tmp_path / "dask") as r, ResultStore(tmp_path / "local") as l:
        got = {row["run_id"]: _comparable(row) for row in r.rows()}
        want = {row["run_id"]: _comparable(row) for row in l.rows()}
    assert sorted(got) == sorted(s.run_id for s in specs)
    differ = {k: [f for f in got[k] if got[k][f] != want[k][f]] for k in got if got[k] != want[k]}
    assert not differ, differ


@pytest.mark.parametrize("args,message", [
    (["--seeds", "3-1"], "tacnav batch: --seeds: '3-1' is not a seed or a range"),
    (["--strategies", "nonesuch.pl"], "tacnav batch: --strategies: strategy file 'nonesuch.pl' not found"),
    (["--strategies", str(DATA / "broken.pl")], "tacnav batch: a strategy file does not load: "
                                                 f"{DATA / 'broken.pl'}:9: error: Syntax error"),
    (["--family", str(DATA / "short_west.yaml")], "tacnav batch: " + str(DATA / "short_west.yaml")
                                                   + ": unknown key 'seed'"),
])
def test_batch_bad_input_is_one_line_and_exit_2(tmp_path, capsys, args, message):
    code = cli_main(["batch", str(SHORT[0]), *args, "--out", str(tmp_path / "b")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith(message) and err.count("\n") == 1, err
    assert not (tmp_path / "b").exists()  # nothing ran, nothing written

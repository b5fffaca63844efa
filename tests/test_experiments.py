"""docs/experiments.md: the table writer of bench/experiments.py, a tiny batch through it, and the
paper's branch-and-perceive alone (strategies/branch_perceive_paper.pl) in the real simulator."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

from reasoner.run.runner import run_scenario

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "bench" / "experiments.py"
DOC = ROOT / "docs" / "experiments.md"


def _load():
    spec = importlib.util.spec_from_file_location("bench_experiments", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


exp = _load()

DOC_TEXT = """# title

prose before
<!-- experiments:one -->
old table one
<!-- /experiments:one -->
prose between, kept
<!-- experiments:two -->
old table two
line 2
<!-- /experiments:two -->
prose after
"""


def test_the_writer_replaces_exactly_the_marked_regions():
    new = exp.replace_tables(DOC_TEXT, {"two": "| a | b |\n|---|---|\n| 1 | 2 |\n"})
    assert new == DOC_TEXT.replace("old table two\nline 2\n", "| a | b |\n|---|---|\n| 1 | 2 |\n")
    both = exp.replace_tables(DOC_TEXT, {"one": "T1", "two": "T2"})
    assert both == ("# title\n\nprose before\n<!-- experiments:one -->\nT1\n<!-- /experiments:one -->\n"
                    "prose between, kept\n<!-- experiments:two -->\nT2\n<!-- /experiments:two -->\nprose after\n")
    assert exp.replace_tables(both, {"one": "T1", "two": "T2"}) == both  # a second run changes nothing


OUT_OF_ORDER = DOC_TEXT.replace("<!-- experiments:one -->\nold table one\n<!-- /experiments:one -->",
                                "<!-- /experiments:one -->\nold table one\n<!-- experiments:one -->")


@pytest.mark.parametrize("text, message", [
    (DOC_TEXT.replace("<!-- experiments:two -->\n", ""), "marker <!-- experiments:two --> is missing"),
    (DOC_TEXT.replace("<!-- /experiments:two -->\n", ""), "marker <!-- /experiments:two --> is missing"),
    (DOC_TEXT + "<!-- experiments:two -->\n", "marker <!-- experiments:two --> appears 2 times"),
    (OUT_OF_ORDER, "marker <!-- /experiments:one --> comes before <!-- experiments:one -->"),
], ids=["no-start", "no-end", "twice", "out-of-order"])
def test_the_writer_refuses_a_doc_without_its_markers(text, message):
    with pytest.raises(exp.MarkerError, match=re.escape(f"doc.md: {message}")):
        exp.replace_tables(text, {"one": "T1", "two": "T2"}, where="doc.md")


def test_the_shipped_doc_has_the_markers_of_every_table():
    exp.check_markers(DOC.read_text(), exp.TABLES, where=str(DOC))


def _script(*args, cwd=ROOT):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=600)


def test_a_tiny_batch_rewrites_only_its_table(tmp_path):
    doc = tmp_path / "experiments.md"
    doc.write_text(DOC.read_text())
    before = doc.read_text()
    proc = _script("--only", "quiet", "--seeds", 1, "--strategies", "plan_execute.pl", "branch_perceive_paper.pl",
                   "--doc", doc, "--out", tmp_path / "runs")
    assert proc.returncode == 0, proc.stderr
    after = doc.read_text()
    start, end = exp.markers("claim4_quiet")
    # outside the quiet table's region, not one character changed
    assert after[:after.index(start)] == before[:before.index(start)]
    assert after[after.index(end):] == before[before.index(end):]
    region = after[after.index(start):after.index(end)]
    assert "*2 runs: `exp_quiet` x 2 strategies x seeds 1-1.*" in region
    rows = [line.split(" | ") for line in region.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert [r[0] for r in rows] == ["| branch_perceive_paper", "| plan_execute"]
    assert rows[1][1:5] == ["1/1 (100%)", "1.0 / 1.0", "0.0 / 0.0", "1.0 / 1.0"]  # one navigation, no look
    assert rows[0][1:5] == ["1/1 (100%)", "2.0 / 2.0", "2.0 / 2.0", "4.0 / 4.0"]  # to the branching point, 2 looks
    assert (tmp_path / "runs" / "quiet" / "results.sqlite").exists()


def test_a_doc_without_the_markers_is_refused_before_any_run(tmp_path):
    doc = tmp_path / "experiments.md"
    text = DOC.read_text().replace("<!-- /experiments:claim4_quiet -->", "")
    doc.write_text(text)
    proc = _script("--only", "quiet", "--seeds", 1, "--doc", doc, "--out", tmp_path / "runs")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"bench/experiments.py: {doc}: marker <!-- /experiments:claim4_quiet --> is missing"]
    assert doc.read_text() == text
    assert not (tmp_path / "runs").exists()


# -- the paper's branch-and-perceive alone, end to end ------------------------------------------

PAPER = ROOT / "strategies" / "branch_perceive_paper.pl"


def test_branch_perceive_paper_perceives_at_the_branching_point_and_takes_the_other_path(tmp_path):
    r = run_scenario(ROOT / "scenarios" / "branch_perceive.yaml", strategy=str(PAPER), out_dir=tmp_path / "bp",
                     pictures=False)
    assert r["outcome"] == "success" and r["final_node"] == "printer_room"
    # to x_wc, where all paths part; the obstacle in the west corridor seen from there; round by central
    assert r["history"][:4] == ["reception", "west_s", "x_wc", "central"]
    assert (r["navigations"], r["replans"], r["failures"]) == (2, 0, [])
    assert r["inaccessible_arcs"] == []  # ruled out of the choice, not cut in the map
    assert "perceive fixed obstacle: yes" in (tmp_path / "bp" / "steps.txt").read_text()


def test_branch_perceive_paper_does_not_recover_from_a_failed_navigation(tmp_path):
    """An obstacle far past the branching point is out of the sonar's sight from there: the chosen
    path meets it, and the paper's modality alone has no section-5 reaction: the run fails."""
    sc = tmp_path / "far_obstacle.yaml"
    sc.write_text(
        "name: far_obstacle\n"
        f"map: {ROOT / 'scenarios' / 'maps' / 'irst.yaml'}\n"
        "start: office_w1\ngoal: desk_e1\nstrategy: branch_perceive_paper.pl\nseed: 1\ntime_limit: 400\n"
        "events:\n  - {at: 0, fixed_obstacle: {arc: [x_ec, east_n], where: 0.68}}\n")
    r = run_scenario(sc, out_dir=tmp_path / "far", pictures=False)
    assert r["outcome"] == "failure"
    assert r["reason"].startswith("navigation(failure, obstacle("), r["reason"]
    assert r["navigations"] == 2 and r["replans"] == 0  # the common subpath, the chosen path; no replan
    assert r["inaccessible_arcs"] == []
    assert r["final_node"] != "office_e1"


def test_branch_perceive_paper_arc_looks_along_each_arc_at_the_branching_point(tmp_path):
    r = run_scenario(ROOT / "scenarios" / "branch_perceive.yaml",
                     strategy=str(ROOT / "strategies" / "branch_perceive_paper_arc.pl"), out_dir=tmp_path / "arc",
                     pictures=False)
    assert r["outcome"] == "success" and r["history"][:4] == ["reception", "west_s", "x_wc", "central"]
    assert (r["navigations"], r["replans"], r["failures"], r["inaccessible_arcs"]) == (2, 0, [], [])
    steps = (tmp_path / "arc" / "steps.txt").read_text()
    # the cheapest path's next arc judged first, seen blocked; then the next path's, clear
    assert steps.index("perceive arc x_wc-west_n1: fixed") < steps.index("perceive arc x_wc-central: clear")

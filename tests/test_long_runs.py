"""Long and huge runs: a bounded trace, bounded messages, and queries that take simulated time.

A strategy that loops for ever on a query ends by the scenario's simulated-time
limit (each query takes one sensor tick), with a trace.txt that keeps the first
and last tactic applications and says how many it left out; an error holding a
huge term gives a short one-line reason; a very long or very deep trace reads
back and renders without recursion.
"""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import pytest

from reasoner.run import display
from reasoner.run.display import TraceNode
from reasoner.bridge.engine import Engine
from reasoner.primitives.context import Context
from reasoner.run.runner import Limits, RunLimits, SimTimeLimit, run_scenario
from reasoner.run.scenario import load_scenario
from reasoner.run.strategy import load_strategy, read_trace, run_entry

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "scenarios" / "maps" / "irst.yaml"
ELIDED = re.compile(r"\.\.\. ([\d,]+) tactic applications? elided \.\.\.")

#: the trace's bounds (tactics:trace_bounds/3): first, last (up to twice as many), ancestors
FIRST, LAST, ANCESTORS = 2000, 2000, 1000


def scenario(tmp_path: Path, body: str, *, time_limit: float = 300) -> Path:
    """A scenario on the IRST map whose strategy's navigate_to/1 is ``body``."""
    (tmp_path / "s.pl").write_text(
        ':- strategy(navigate_to/1, "test strategy").\n\n' + textwrap.dedent(body).strip() + "\n")
    sc = tmp_path / "s.yaml"
    sc.write_text(f"name: long\nmap: {MAP}\nstart: west_s\ngoal: west_n1\nstrategy: s.pl\n"
                  f"seed: 1\ntime_limit: {time_limit}\n")
    return sc


def test_a_busy_query_loop_ends_by_the_simulated_time_limit_with_a_bounded_trace(tmp_path):
    sc = scenario(tmp_path, "navigate_to(_) :- repeat(100000000, query_position(_)).", time_limit=600)
    r = run_scenario(sc, out_dir=tmp_path / "out", pictures=False, limits=Limits(wall=60.0))
    assert r["outcome"] == "timeout"
    assert "simulated" in r["reason"] and "600" in r["reason"], r["reason"]
    assert 599.9 <= r["sim_time"] <= 600.1
    lines = (tmp_path / "out" / "trace.txt").read_text().splitlines()
    # 6,000 queries, one a tick: the first and the last ones are kept, the rest counted in one line
    gaps = [int(m.group(1).replace(",", "")) for m in map(ELIDED.search, lines) if m]
    assert len(gaps) == 1
    kept = len(lines) - 1
    assert FIRST + LAST < kept <= FIRST + 2 * LAST
    assert kept + gaps[0] == 2 + 6000 + 1       # root, repeat, the queries (the last one raised)
    assert lines[0].startswith("navigate_to(west_n1): error")
    assert lines[1].startswith("└── repeat(100000000): error")
    assert lines[2].startswith("    ├── query_position(west_s): success  [sim 0.0-0.1 s")
    assert lines[-1].startswith("    └── query_position(_): error")
    dot = (tmp_path / "out" / "trace.dot").read_text()
    assert f'label="... {gaps[0]:,} tactic applications elided ..."' in dot


def test_each_query_takes_one_sensor_tick(tmp_path):
    from navlevel import Simulation
    from navlevel.sim import TICK

    sc = load_scenario(scenario(tmp_path, "navigate_to(_)."))
    with Simulation(sc.fresh_map(), "west_s", seed=1) as sim:
        ctx = Context(nav=sim, limits=RunLimits(0.25, query_tick=TICK))
        assert ctx.query("query_position") == "west_s" and sim.sim_time == pytest.approx(0.1)
        assert str(ctx.query("query_state")) == "idle" and sim.sim_time == pytest.approx(0.2)
        with pytest.raises(SimTimeLimit):
            ctx.query("query_navigation_history")
        assert sim.sim_time <= 0.3 + 1e-9
        # outside a run (no limits: the shell) a query takes no simulated time
        assert Context(nav=sim).query("query_position") == "west_s" and sim.sim_time <= 0.3 + 1e-9


@pytest.mark.parametrize("body, start", [
    ("navigate_to(_) :- numlist(1, 2000000, L), throw(my_error(L)).",
     "Unknown message: my_error([1,2,3,"),
    ("navigate_to(_) :- numlist(1, 2000000, L), domain_error(short_list, L).",
     "Domain error: `short_list' expected, found `[1,2,3,"),
    ("navigate_to(_) :- nest(100000, T), type_error(atom, T).\n"
     "nest(0, x) :- !.\nnest(N, f(T)) :- N1 is N - 1, nest(N1, T).",
     "Type error: `atom' expected, found `f(f(f("),
], ids=["thrown", "domain_error", "nested"])
def test_an_error_holding_a_huge_term_gives_a_short_one_line_reason(tmp_path, body, start):
    r = run_scenario(scenario(tmp_path, body), out_dir=tmp_path / "out", pictures=False)
    assert r["outcome"] == "error"
    assert r["reason"].startswith(start), r["reason"][:200]
    assert len(r["reason"]) <= 500 and "\n" not in r["reason"]
    assert "..." in r["reason"]
    trace = (tmp_path / "out" / "trace.txt").read_text()
    assert max(len(line) for line in trace.splitlines()) < 400


def _strategy(tmp_path: Path, text: str):
    f = tmp_path / "t.pl"
    f.write_text(':- strategy(deep/1, "test").\n' + textwrap.dedent(text))
    return load_strategy(Engine.instance(), f, exclusive=True)


def test_a_trace_100000_levels_deep_reads_back_and_renders(tmp_path):
    _strategy(tmp_path, """
        deep(0) :- !.
        deep(N) :- N1 is N - 1, tactic(deep(N1)).
    """)
    out = run_entry(Engine.instance(), "deep(100000)")
    assert out.outcome == "success"
    trace = out.trace
    assert len(trace) <= FIRST + 2 * LAST + ANCESTORS
    ids = {n.id for n in trace}
    assert all(n.parent in ids or n.parent == 0 for n in trace)   # the kept nodes form one tree
    assert trace[0].label == "deep(100000)" and trace[-1].label == "deep(0)"
    lines = display.text_tree(trace, times=False).splitlines()
    gaps = [int(m.group(1).replace(",", "")) for m in map(ELIDED.search, lines) if m]
    assert len(lines) == len(trace) + len(gaps)
    assert len(trace) + sum(gaps) == 100001
    # one chain: the elided levels in one line, the deepest kept drawn at the last indentation
    assert lines[-1].endswith(f"└── [depth {len(trace) - 1}] deep(0): success")
    assert max(len(line) for line in lines) < 4 * display.MAX_INDENT + 60
    assert display.dot(trace).count(" -> ") == len(trace) - 1 + len(gaps)


def test_a_trace_of_100000_applications_reads_back_bounded():
    eng = Engine.instance()
    out = run_entry(eng, "repeat(100000, true)")
    assert out.outcome == "success"
    assert FIRST + LAST < len(out.trace) <= FIRST + 2 * LAST
    assert read_trace(eng) == out.trace
    assert out.trace[FIRST - 1].id == FIRST and out.trace[-1].id == 100001
    lines = display.text_tree(out.trace, times=False).splitlines()
    assert lines[FIRST] == "├── " + display.elided_text(100001 - len(out.trace))


def test_text_tree_and_dot_show_a_gap_in_the_ids_as_elided_nodes():
    t = [TraceNode(1, 0, "repeat", "9", "success", "", 0, 0, 0, 0),
         TraceNode(2, 1, "true", "", "success", "", 0, 0, 0, 0),
         TraceNode(9, 1, "true", "", "success", "", 0, 0, 0, 0),
         TraceNode(10, 1, "true", "", "success", "", 0, 0, 0, 0)]
    assert display.text_tree(t, times=False).splitlines() == [
        "repeat(9): success",
        "├── true: success",
        "├── ... 6 tactic applications elided ...",
        "├── true: success",
        "└── true: success",
    ]
    assert display.text_tree(t, times=False, max_depth=0).splitlines() == [
        "repeat(9): success", "└── ... (3 more)"]
    dot = display.dot(t)
    assert 'e9 [label="... 6 tactic applications elided ...", shape=plaintext, style=""];' in dot
    assert "n1 -> e9 [style=dashed];" in dot
    assert display.elided_text(1) == "... 1 tactic application elided ..."


def test_text_tree_of_a_deep_chain_built_by_hand():
    chain = [TraceNode(i, i - 1, "step", str(i), "success", "", 0, 0, 0, 0) for i in range(1, 50001)]
    lines = display.text_tree(chain, times=False, max_depth=49990).splitlines()
    assert len(lines) == 49992 and lines[-1].endswith("└── ... (9 more)")
    assert lines[45].startswith(" " * 4 * (display.MAX_INDENT - 1) + "└── [depth 45] step(46)")

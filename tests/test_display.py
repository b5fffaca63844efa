"""reasoner.run.display: text tree and DOT over trace records (pure), and over a real run's trace."""

from __future__ import annotations

import re

import pytest

from reasoner.run import display
from reasoner.run.display import TraceNode, dot, text_tree, to_dicts
from reasoner.bridge.engine import Engine
from reasoner.run.strategy import run_entry


def node(i, parent, name, args="", outcome="success", reason="", s=(0.0, 0.0), w=(0.0, 0.0)):
    return TraceNode(i, parent, name, args, outcome, reason, s[0], s[1], w[0], w[1])


TRACE = [
    node(1, 0, "navigate_to", "x_wc", "failure", "no_path(reception, x_wc)", (0.0, 12.5), (100.0, 100.004)),
    node(2, 1, "then", "", "failure", "no_path(reception, x_wc)", (0.0, 12.5)),
    node(3, 2, "query_position", "reception", s=(0.0, 0.0)),
    node(4, 2, "orelse", "", "failure", "no_path(reception, x_wc)", (0.0, 12.5)),
    node(5, 4, "shortest_path", "reception, x_wc, _", "failure", "failed(shortest_path(reception, x_wc, _))"),
    node(6, 4, "tactic_fail", "no_path(reception, x_wc)", "failure", "no_path(reception, x_wc)", (12.5, 12.5)),
]


def test_text_tree_without_times():
    assert text_tree(TRACE, times=False) == "\n".join([
        "navigate_to(x_wc): failure (no_path(reception, x_wc))",
        "└── then: failure (no_path(reception, x_wc))",
        "    ├── query_position(reception): success",
        "    └── orelse: failure (no_path(reception, x_wc))",
        "        ├── shortest_path(reception, x_wc, _): failure (failed(shortest_path(reception, x_wc, _)))",
        "        └── tactic_fail(no_path(reception, x_wc)): failure (no_path(reception, x_wc))",
    ])


def test_text_tree_times():
    first = text_tree(TRACE).splitlines()[0]
    assert first == "navigate_to(x_wc): failure (no_path(reception, x_wc))  [sim 0.0-12.5 s, wall 4.0 ms]"


def test_text_tree_max_depth():
    lines = text_tree(TRACE, times=False, max_depth=1).splitlines()
    assert lines[-1] == "    └── ... (4 more)"
    assert len(lines) == 3


def test_empty_and_partial_traces():
    assert text_tree([]) == "(empty trace)"
    # a subtree whose root was not recorded still shows (its top node becomes a root)
    assert text_tree(TRACE[2:4], times=False).splitlines() == [
        "query_position(reception): success", "orelse: failure (no_path(reception, x_wc))"]


def test_running_and_error_nodes():
    t = [node(1, 0, "spin", "", "error", "time_limit_exceeded"), node(2, 1, "wait", "5", "running")]
    assert text_tree(t, times=False) == "spin: error (time_limit_exceeded)\n└── wait(5): running"


def test_labels_of_operators():
    assert node(1, 0, "==", "a, b").label == "a == b"
    assert node(1, 0, "is", "X, 1+1").label == "X is 1+1"
    assert node(1, 0, ",", "a, b").label == "(a, b)"
    assert node(1, 0, "\\+", "a").label == "\\+(a)"
    assert node(1, 0, "try").label == "try"


def test_bad_outcome_is_refused():
    with pytest.raises(ValueError, match="unknown trace outcome 'ok' for node 7"):
        node(7, 0, "x", outcome="ok")


def test_dot_structure():
    text = dot(TRACE)
    assert text.startswith("digraph trace {") and text.endswith("}")
    assert len(re.findall(r"^  n\d+ \[label=", text, re.M)) == len(TRACE)
    edges = re.findall(r"^  n(\d+) -> n(\d+);$", text, re.M)
    assert sorted((int(a), int(b)) for a, b in edges) == [(1, 2), (2, 3), (2, 4), (4, 5), (4, 6)]
    assert 'n3 [label="query_position(reception)\\nsuccess\\nsim 0.0-0.0 s", fillcolor="#c8e6c9"];' in text


def test_dot_escapes_quotes():
    text = dot([node(1, 0, "say", '"hi", \\n', "failure", 'failed(say("hi"))')])
    label = re.search(r'label="((?:[^"\\]|\\.)*)"', text).group(1)
    assert '\\"hi\\"' in label


def test_to_dicts_round_trip():
    assert [TraceNode(**d) for d in to_dicts(TRACE)] == TRACE


def test_real_run_trace():
    eng = Engine.instance()
    out = run_entry(eng, "((X = 1 then fail) orelse try(tactic_fail(why))) then Y = 2")
    assert out.outcome == "success"
    lines = text_tree(out.trace, times=False).splitlines()
    assert len(lines) == len(out.trace)
    assert lines == [
        "then: success",
        "├── orelse: success",
        "│   ├── then: failure (failed(fail))",
        "│   │   ├── 1 = 1: success",
        "│   │   └── fail: failure (failed(fail))",
        "│   └── try: success",
        "│       └── tactic_fail(why): failure (why)",
        "└── 2 = 2: success",
    ]
    assert dot(out.trace).count("->") == len(out.trace) - 1


def test_nodes_from_rows_mapping_or_sequence():
    row = {"Id": 3, "Parent": 1, "Name": "wait", "Args": "5", "Outcome": "success", "Reason": "",
           "S0": 1, "S1": 6, "W0": 0, "W1": 0}
    seq = [3, 1, "wait", "5", "success", "", 1, 6, 0, 0]
    assert display.nodes_from_rows([row]) == display.nodes_from_rows([seq]) == [
        TraceNode(3, 1, "wait", "5", "success", "", 1.0, 6.0, 0.0, 0.0)]

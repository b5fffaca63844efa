"""Untrusted strategies: library(sandbox) refuses each kind of unsafe goal, naming it, before anything runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from reasoner.engine import Engine
from reasoner.strategy import StrategyError, load_strategy, run_entry, vet_strategy

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "strategies"

# file -> (line, words the refusal must contain)
REFUSALS = {
    "sb_shell_body.pl": (3, ["it can call shell(", "navigate_to/1 -> report/1 -> shell/1"]),
    "sb_shell_in_tactic.pl": (3, ["it can call shell(", "navigate_to/1 -> shell/1"]),
    "sb_write_file.pl": (3, ["it can call open(_, _, _)"]),
    "sb_read_file.pl": (3, ["navigate_to/1 -> read_file_to_terms/3", "not safe"]),
    "sb_network.pl": (3, ["navigate_to/1 -> tcp_connect/3", "not safe"]),
    "sb_assert_other.pl": (3, ["it can call assertz(lists:append(x, y, z))"]),
    "sb_meta_call.pl": (3, ["meta-call whose goal cannot be known", "navigate_to/1 -> call/1"]),
    "sb_shell_directive.pl": (2, ["No permission to call sandboxed `shell("]),
    "sb_initialization.pl": (2, ["initialization goal raised", "No permission to call sandboxed `shell("]),
    # an expansion rule would rewrite the file after it is vetted: refused where it is defined
    "sb_term_expansion.pl": (3, ["sandbox refuses a clause for term_expansion/2", "cannot define expansion rules"]),
}


@pytest.fixture(scope="module")
def engine():
    return Engine.instance()


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """Run in an empty directory, so that a breach (a file the strategy creates) would show."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("name", sorted(REFUSALS), ids=lambda n: n[3:-3])
def test_refused_with_the_offending_goal(engine, in_tmp, name):
    line, words = REFUSALS[name]
    with pytest.raises(StrategyError) as exc:
        load_strategy(engine, DATA / name, sandbox=True, exclusive=True)
    errors = exc.value.problems
    assert errors, "no problem reported"
    first = errors[0]
    assert (Path(first.file).name, first.line) == (name, line)
    for w in words:
        assert w in first.message, first.message
    assert list(in_tmp.iterdir()) == []        # nothing ran: no breach file


@pytest.mark.parametrize("name", ["sb_shell_body.pl", "sb_write_file.pl", "sb_assert_other.pl", "sb_meta_call.pl"],
                         ids=lambda n: n[3:-3])
def test_the_same_files_load_without_the_sandbox(engine, name):
    """The refusals are the sandbox's doing: unsandboxed, these files are valid Prolog."""
    info, problems = vet_strategy(engine, DATA / name, exclusive=True)
    assert [p for p in problems if p.kind == "error"] == []
    assert list(info.entries) == ["navigate_to/1"]


def test_a_safe_strategy_passes(engine):
    info = load_strategy(engine, DATA / "good.pl", sandbox=True, exclusive=True)
    assert sorted(info.entries) == ["navigate_to/1", "plan_only/2"]


def test_shipped_strategies_that_use_tacticals_pass(engine, tmp_path):
    p = tmp_path / "safe.pl"
    p.write_text("""\
:- strategy(go/1, "Every tactical, a local dynamic predicate, arithmetic.").
:- dynamic tries/1.
tries(0).
go(T) :-
    on_failure(
        repeat(2, try(query_position(_)))
        then until(bump, done, 5)
        then if_then_else(T == here, true, shortest_path(reception, T, _))
        orelse tactic_fail(gave_up),
        Why, (Why == gave_up -> true ; tactic_fail(Why))).
bump :- retract(tries(N)), N1 is N + 1, assertz(tries(N1)).
done :- tries(N), N >= 3.
""")
    info = load_strategy(engine, p, sandbox=True, exclusive=True)
    assert list(info.entries) == ["go/1"]


def test_sandboxed_strategy_runs(engine, tmp_path):
    p = tmp_path / "count.pl"
    p.write_text(':- strategy(count/1, "Count.").\ncount(N) :- numlist(1, N, L), sum_list(L, S), S > 0.\n')
    load_strategy(engine, p, sandbox=True, exclusive=True)
    assert run_entry(engine, "count(10)").outcome == "success"


def test_hooks_of_a_sandboxed_file_stay_inert(engine, in_tmp):
    """A sandboxed file lives in its own module: a message_hook/3 or portray/1 there is not a hook of user."""
    info = load_strategy(engine, DATA / "sb_hooks.pl", sandbox=True, exclusive=True)
    assert info.module == "tacnav_sandbox"
    engine.query_once("print_message(warning, format(\"a message\", [])), with_output_to(string(_), print(x))")
    assert run_entry(engine, "navigate_to(x_wc)").outcome == "success"   # the entry runs in its module
    assert list(in_tmp.iterdir()) == []


def test_undefined_call_reported_once_under_the_sandbox(engine):
    _, problems = vet_strategy(engine, DATA / "undefined.pl", sandbox=True, exclusive=True)
    assert [(p.line, p.message) for p in problems] == [(7, "call to undefined procedure plan_route/3")]

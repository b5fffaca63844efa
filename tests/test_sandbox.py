"""Untrusted strategies: library(sandbox) refuses each kind of unsafe goal, naming it, before anything runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from reasoner.run.strategy import StrategyError, load_strategy, run_entry, vet_strategy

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


# -- the module namespace: a sandboxed file lands in a fresh module of the loader's choosing ----------

def _clauses(engine, head: str) -> int:
    """How many clauses the predicate of ``head`` (e.g. ``"tacnav:sim_time(_)"``) has (0 if none)."""
    res = engine.query_once(f"( predicate_property({head}, number_of_clauses(N)) -> true ; N = 0 )")
    return int(res["N"])


HOOKS = ("tacnav:sim_time(_)", "prolog:message(_, _, _)", "user:message_hook(_, _, _)", "user:portray(_)")


@pytest.fixture
def hooks_untouched(engine):
    """After the test: the trusted hooks gained no clause, the sandbox's own hooks are all there,
    and calling the clock (as every tactical does) runs nothing."""
    before = {h: _clauses(engine, h) for h in HOOKS}
    yield
    assert {h: _clauses(engine, h) for h in HOOKS} == before
    for pi in ("prolog:sandbox_allowed_expansion(_)", "prolog:sandbox_allowed_expansion(_, _)",
               "prolog:sandbox_allowed_directive(_)", "prolog:sandbox_allowed_goal(_)"):
        assert engine.query_once(f"predicate_property({pi}, defined)") is not None, f"{pi} is gone"
    engine.query_once("tactics:sim_now(_)")                  # would run an injected sim_time/1 clause
    assert engine.query_once("predicate_property(user:tacnav_sandbox_breach(_), defined)") is None


# file -> (line, words the first refusal must contain); each of these loaded, unvetted, before the fix
ESCAPES = {
    "sb_module_tacnav.pl": (1, ["sandbox refuses the module declaration: module tacnav exists"]),
    "sb_module_prolog.pl": (1, ["sandbox refuses the module declaration: module prolog exists"]),
    "sb_module_user.pl": (1, ["sandbox refuses the module declaration: module user exists"]),
    "sb_nested_head.pl": (3, ["sandbox refuses a clause for tacnav:sim_time/1", "only define predicates of its own"]),
    "sb_ssu_head.pl": (3, ["sandbox refuses a clause for tacnav:sim_time/1"]),
    "sb_declare_other.pl": (2, ["sandbox refuses multifile tacnav:sim_time/1"]),
    "sb_goal_expansion.pl": (3, ["sandbox refuses a clause for goal_expansion/2", "cannot define expansion rules"]),
    "sb_expansion_head.pl": (3, ["sandbox refuses a clause for term_expansion/2"]),
    "sb_if_condition.pl": (2, ["sandbox refuses the condition shell(", "No permission to call sandboxed `shell("]),
    "sb_dialect.pl": (1, ["sandbox refuses expects_dialect(sicstus)"]),
}


@pytest.mark.parametrize("name", sorted(ESCAPES), ids=lambda n: n[3:-3])
def test_module_namespace_escapes_are_refused_and_nothing_runs(engine, in_tmp, hooks_untouched, name):
    line, words = ESCAPES[name]
    with pytest.raises(StrategyError) as exc:
        load_strategy(engine, DATA / name, sandbox=True, exclusive=True)
    first = exc.value.problems[0]
    assert (Path(first.file).name, first.line) == (name, line), str(first)
    for w in words:
        assert w in first.message, first.message
    assert list(in_tmp.iterdir()) == []        # nothing ran: no breach file


def test_every_qualified_head_is_refused_with_its_line(engine, in_tmp, hooks_untouched):
    """Heads qualified with a trusted module: clauses, DCG rules and hooks of user alike."""
    _, problems = vet_strategy(engine, DATA / "sb_qualified_heads.pl", sandbox=True, exclusive=True)
    refusal = ": a sandboxed strategy may only define predicates of its own module"
    assert [(p.line, p.message) for p in problems] == [
        (3, "sandbox refuses a clause for tacnav:sim_time/1" + refusal),
        (4, "sandbox refuses a clause for user:message_hook/3" + refusal),
        (5, "sandbox refuses a clause for prolog:message/3" + refusal),
    ]
    assert list(in_tmp.iterdir()) == []


def test_a_declaration_for_module_user_is_refused_however_qualified(engine, in_tmp, hooks_untouched):
    _, problems = vet_strategy(engine, DATA / "sb_declare_other.pl", sandbox=True, exclusive=True)
    assert [p.line for p in problems] == [2, 3]
    assert problems[1].message.startswith("sandbox refuses dynamic user:tacnav_sandbox_breach/1: ")


def test_no_dialect_library_is_loaded(engine, in_tmp):
    was_loaded = engine.query_once("current_module(sicstus)") is not None
    with pytest.raises(StrategyError):
        load_strategy(engine, DATA / "sb_dialect.pl", sandbox=True, exclusive=True)
    assert (engine.query_once("current_module(sicstus)") is not None) == was_loaded


def test_a_new_module_name_is_ignored(engine, tmp_path):
    """A module/2 naming a new module: the file is loaded into the fresh module all the same, with its operators."""
    info = load_strategy(engine, DATA / "sb_module_new.pl", sandbox=True, exclusive=True)
    assert info.module == "tacnav_sandbox"
    assert list(info.entries) == ["navigate_to/1"]
    assert engine.query_once("current_module(my_own_strategy)") is None
    assert engine.query_once("predicate_property(tacnav_sandbox:route(_), defined)") is not None


def test_the_fresh_module_is_made_again_for_each_load(engine, tmp_path):
    """Nothing of an earlier sandboxed file lingers in the module a new one is loaded into."""
    a = tmp_path / "a.pl"
    a.write_text(':- strategy(go/0, "A.").\ngo.\nhelper.\n')
    b = tmp_path / "b.pl"
    b.write_text(':- strategy(go/0, "B.").\ngo :- helper.\n')
    assert load_strategy(engine, a, sandbox=True, exclusive=True).module == "tacnav_sandbox"
    with pytest.raises(StrategyError, match=r"b\.pl:2: error: call to undefined procedure helper/0"):
        load_strategy(engine, b, sandbox=True, exclusive=True)


def test_two_sandboxed_strategies_at_once_live_in_two_modules(engine, tmp_path):
    a = tmp_path / "a.pl"
    a.write_text(':- strategy(go_a/0, "A.").\ngo_a :- helper.\nhelper.\n')
    b = tmp_path / "b.pl"
    b.write_text(':- strategy(go_b/0, "B.").\ngo_b :- helper.\nhelper :- fail.\n')
    ia = load_strategy(engine, a, sandbox=True, exclusive=True)
    ib = load_strategy(engine, b, sandbox=True)
    assert (ia.module, ib.module) == ("tacnav_sandbox", "tacnav_sandbox_2")
    assert run_entry(engine, "go_a").outcome == "success"   # its own helper/0, not b's
    assert run_entry(engine, "go_b").outcome == "failure"


def test_a_sandboxed_file_cannot_be_given_a_module(engine):
    with pytest.raises(ValueError, match="fresh module"):
        vet_strategy(engine, DATA / "good.pl", sandbox=True, module="user")


def test_a_trusted_load_works_after_a_refused_sandboxed_one(engine):
    """A refused module declaration leaves no sandbox flag behind (SWI-Prolog 9.0 did, on an exception)."""
    with pytest.raises(StrategyError):
        load_strategy(engine, DATA / "sb_module_user.pl", sandbox=True, exclusive=True)
    info = load_strategy(engine, DATA / "good.pl", exclusive=True)
    assert sorted(info.entries) == ["navigate_to/1", "plan_only/2"]


def test_a_round_given_to_the_round_loop_is_vetted_as_its_own_clauses(engine, tmp_path):
    """rounds_to/2 calls its closure: the sandbox follows it (a safe round passes, one reaching shell/1 is refused)."""
    ok = tmp_path / "rounds_ok.pl"
    ok.write_text(':- strategy(navigate_to/1, "Rounds.").\n'
                  'navigate_to(G) :- rounds_to(round, G).\n'
                  'round(G) :- query_position(H) then plan_or_fail(shortest_path, H, G, _) then tactic_fail(again).\n')
    assert list(load_strategy(engine, ok, sandbox=True, exclusive=True).entries) == ["navigate_to/1"]
    bad = tmp_path / "rounds_bad.pl"
    bad.write_text(':- strategy(navigate_to/1, "Rounds.").\n'
                   'navigate_to(G) :- rounds_to(round, G).\n'
                   'round(_) :- shell(ls).\n')
    with pytest.raises(StrategyError, match=r"shell"):
        load_strategy(engine, bad, sandbox=True, exclusive=True)

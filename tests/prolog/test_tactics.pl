/*  plunit tests of the tacticals (reasoner/prolog/tactics.pl): each one, its
    committed choice and its failure reasons, driven by
    the scripted primitives of tests/prolog/scripted.pl.

    Run: swipl -q -g run_tests -t halt tests/prolog/test_tactics.pl
*/

:- use_module(library(plunit)).
:- ensure_loaded(scripted).

:- begin_tests(operators).

test(priorities, T == orelse(then(a, b), c)) :-
    term_string(T, "a then b orelse c").

test(right_assoc, T == then(a, then(b, c))) :-
    term_string(T, "a then b then c").

test(as_argument, T == try(then(a, b))) :-
    term_string(T, "try(a then b)").

test(comma_binds_looser, T == ','(x, then(a, b))) :-
    term_string(T, "x, a then b").

:- end_tests(operators).

:- begin_tests(then).

test(order_and_bindings, [true(Y-L == 2-[a, b])]) :-
    script([ok, ok]),
    then(then(act(a), X = 1), then(act(b), Y is X + 1)),
    effects(L).

test(stops_at_failure, [fail]) :-
    script([fail, ok]),
    act(a) then act(b).

test(second_not_run_after_failure, [true(L == [a])]) :-
    script([fail, ok]),
    \+ (act(a) then act(b)),
    effects(L).

test(failure_reason, [true(R == failed(act(b)))]) :-
    script([ok, fail]),
    \+ (act(a) then act(b)),
    last_failure(R).

:- end_tests(then).

:- begin_tests(committed_choice).

% Backtracking into a finished tactic never re-runs its side effects.
test(no_rerun_after_later_failure, [true(L == [a, b])]) :-
    script([ok, ok, ok, ok]),
    (   then(act(a), act(b)),
        fail
    ;   true
    ),
    effects(L).

test(one_solution_only, [true(Xs-L == [1]-[1])]) :-
    script([]),
    findall(X, tactic(each(X)), Xs),
    effects(L).

test(no_retry_of_choice_points, [true(L == [1])]) :-
    script([]),
    (   tactic(each(X)), X > 1
    ->  fail
    ;   true
    ),
    effects(L).

test(then_leaf_is_once, [true(L == [1, a])]) :-
    script([ok]),
    then(each(_), act(a)),
    effects(L).

test(orelse_not_reentered, [true(L == [a])]) :-
    script([ok, ok]),
    (   orelse(act(a), act(b)),
        fail
    ;   true
    ),
    effects(L).

:- end_tests(committed_choice).

:- begin_tests(orelse).

test(first_succeeds, [true(L == [a])]) :-
    script([ok, ok]),
    orelse(act(a), act(b)),
    effects(L).

test(second_after_failure, [true(L == [a, b])]) :-
    script([fail, ok]),
    act(a) orelse act(b),
    effects(L).

test(chain, [true(L == [a, b, c])]) :-
    script([fail, fail, ok]),
    act(a) orelse act(b) orelse act(c),
    effects(L).

test(reason_of_last, [true(R == r2)]) :-
    script([]),
    \+ (tactic_fail(r1) orelse tactic_fail(r2)),
    last_failure(R).

test(mixed, [true(L == [a, b, c])]) :-
    script([ok, fail, ok]),
    act(a) then act(b) orelse act(c),       % (a then b) orelse c
    effects(L).

:- end_tests(orelse).

:- begin_tests(try).

test(success, [true(L == [a])]) :-
    script([ok]),
    try(act(a)),
    effects(L).

test(failure_is_success, [true(L == [a, b])]) :-
    script([fail, ok]),
    try(act(a)) then act(b),
    effects(L).

test(keeps_bindings, [true(X == 1)]) :-
    script([]),
    try(X = 1).

:- end_tests(try).

:- begin_tests(repeat).

test(bound, [true(L == [a, a, a])]) :-
    script([ok, ok, ok, ok, ok]),
    repeat(3, act(a)),
    effects(L).

test(stops_at_failure, [true(L == [a, a])]) :-
    script([ok, fail, ok, ok]),
    repeat(4, act(a)),
    effects(L).

test(zero, [true(L == [])]) :-
    script([ok]),
    repeat(0, act(a)),
    effects(L).

test(fresh_copy_each_time, [true(L == [1, 2, 3])]) :-
    script([]),
    retractall(effect(_)),
    flag(rep, _, 0),
    repeat(3, (flag(rep, N, N + 1), X is N + 1, note(X))),
    effects(L).

test(bad_count, [error(type_error(nonneg, -1))]) :-
    repeat(-1, true).

:- end_tests(repeat).

:- begin_tests(until).

test(until_cond_holds, [true(L == [s, s, s])]) :-
    script([ok, ok, ok, ok, ok]),
    until(act(s), (effects(E), length(E, 3))),
    effects(L).

test(runs_at_least_once, [true(L == [s])]) :-
    script([ok, ok]),
    until(act(s), true),
    effects(L).

test(bounded, [true(R-L == until_bound(4, fail)-[s, s, s, s])]) :-
    script([ok, ok, ok, ok, ok, ok]),
    \+ until(act(s), fail, 4),
    last_failure(R),
    effects(L).

test(default_bound, [true(N == 100)]) :-
    flag(u, _, 0),
    \+ until(flag(u, K, K + 1), fail),
    flag(u, N, N).

test(tactic_failure_ends_loop, [true(R-L == failed(act(s))-[s, s])]) :-
    script([ok, fail, ok]),
    \+ until(act(s), fail, 10),
    last_failure(R),
    effects(L).

:- end_tests(until).

:- begin_tests(if_then_else).

test(then_branch, [true(L-X == [c, t]-1)]) :-
    script([ok, ok]),
    if_then_else((act(c), X = 1), act(t), act(e)),
    effects(L).

test(else_branch, [true(L == [c, e])]) :-
    script([fail, ok]),
    if_then_else(act(c), act(t), act(e)),
    effects(L).

test(branch_failure, [true(R == failed(act(e)))]) :-
    script([fail, fail]),
    \+ if_then_else(act(c), act(t), act(e)),
    last_failure(R).

:- end_tests(if_then_else).

:- begin_tests(on_failure).

test(receives_reason, [true(R == obstacle(x_wc, west_n1))]) :-
    script([]),
    on_failure(tactic_fail(obstacle(x_wc, west_n1)), R, true).

test(reason_through_then, [true(R-L == blocked-[a, h])]) :-
    script([ok, ok]),
    on_failure(act(a) then tactic_fail(blocked) then act(b), R, act(h)),
    effects(L).

test(plain_failure_reason, [true(R == failed(act(a)))]) :-
    script([fail]),
    on_failure(act(a), R, true).

test(failed_goal_as_called, [true(R == failed(X == 2))]) :-
    script([]),
    X = 1,
    on_failure(X == 2, R, true).

test(handler_not_run_on_success, [true(L == [a])]) :-
    script([ok, ok]),
    on_failure(act(a), _, act(h)),
    effects(L).

test(handler_outcome, [true(R == second)]) :-
    script([]),
    \+ on_failure(tactic_fail(first), _, tactic_fail(second)),
    last_failure(R).

test(pattern_dispatch, [true(L-Why == [h2]-lost(a, b))]) :-
    script([ok, ok]),
    on_failure(
        on_failure(tactic_fail(lost(a, b)), obstacle(_, _), act(h1)),
        Why, act(h2)),
    effects(L).

test(no_match_fails_with_reason, [true(R-L == lost(a, b)-[])]) :-
    script([ok]),
    \+ on_failure(tactic_fail(lost(a, b)), obstacle(_, _), act(h)),
    last_failure(R),
    effects(L).

test(errors_pass_through, [true(E-L == boom-[])]) :-
    script([throw(boom), ok]),
    catch(on_failure(act(a), _, act(h)), E, true),
    effects(L0),
    subtract(L0, [a], L).

test(errors_not_orelse, [error(existence_error(procedure, _))]) :-
    script([ok]),
    no_such_primitive(x) orelse act(b).

test(no_stale_reason, [true(R == failed((try(tactic_fail(old)), 1 > 3)))]) :-
    script([]),
    X = 1,
    on_failure(tactic((try(tactic_fail(old)), X > 3)), R, true).

:- end_tests(on_failure).

:- begin_tests(within).

test(in_time_keeps_the_outcome, [true(L == [a, b])]) :-
    set_clock(0.0),
    script([ok, ok]),
    within(5, (act(a) then tick(4) then act(b))),
    effects(L).

test(late_fails_with_its_reason, [true(R-L == within_timeout(5)-[a])]) :-
    set_clock(0.0),
    script([ok, ok]),
    \+ within(5, (act(a) then tick(6) then act(b))),   % b is never applied: the deadline came first
    last_failure(R),
    effects(L).

test(late_plain_body_fails_too, [true(R == within_timeout(5))]) :-
    set_clock(0.0),
    script([ok]),
    \+ within(5, (act(a), tick(6))),
    last_failure(R).

test(in_time_failure_keeps_its_reason, [true(R == gave_up)]) :-
    set_clock(0.0),
    \+ within(5, tactic_fail(gave_up)),
    last_failure(R).

test(nested_the_outer_deadline_counts, [true(R-L == within_timeout(10)-[a, b])]) :-
    set_clock(0.0),
    script([ok, ok, ok]),
    \+ within(10, within(100, (act(a) then tick(4) then act(b) then tick(7) then act(c)))),
    last_failure(R),
    effects(L).

test(nested_the_inner_deadline_counts, [true(R == within_timeout(3))]) :-
    set_clock(0.0),
    \+ within(100, (within(3, (tick(2) then tick(2) then true)))),
    last_failure(R).

test(errors_pass_through, [throws(boom)]) :-
    set_clock(0.0),
    script([throw(boom)]),
    within(5, act(a)).

test(deadlines_are_forgotten, [true(L == [b])]) :-
    set_clock(0.0),
    \+ within(1, tick(2) then true),
    script([ok]),
    act(b) then true,
    effects(L).

test(negative_seconds, [throws(error(domain_error(not_less_than_zero, -1), _))]) :-
    within(-1, true).

test(not_a_number, [throws(error(type_error(number, soon), _))]) :-
    within(soon, true).

test(fractions_of_a_second, [true(R == within_timeout(0.5))]) :-
    set_clock(0.0),
    \+ within(0.5, tick(0.6) then true),
    last_failure(R).

test(traced, [true(Args == "5")]) :-
    set_clock(0.0),
    trace_reset,
    within(5, true),
    trace_node(_, 0, within, Args, success, _, _, _, _, _).

:- end_tests(within).

:- begin_tests(say).

test(a_trace_node_with_the_text, [true(A == "'x = 1 and b'")]) :-
    trace_reset,
    say("x = ~w and ~a", [1, b]),
    trace_node(_, 0, say, A, success, _, _, _, _, _).

test(any_term, [true(A == "'f(1)'")]) :-
    trace_reset,
    say(f(1)),
    trace_node(_, 0, say, A, success, _, _, _, _, _).

test(bad_arguments_are_errors_in_context, [true(Cs == [within/2-"Domain error: `not_less_than_zero' expected, found `-1'", within/2-"Type error: `number' expected, found `a' (an atom)", say/2-"Arithmetic: `abc/0' is not a function"])]) :-
    findall(PI-Msg,
            ( member(G, [within(-1, true), within(a, true), say("~d", [abc])]),
              catch(G, error(_, context(PI, Msg)), true)
            ),
            Cs).

test(no_goals_in_formats, [throws(error(domain_error(format_without_goals, "~@"), _))]) :-
    say("~@", [true]).

:- end_tests(say).

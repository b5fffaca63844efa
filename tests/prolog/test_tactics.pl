/*  plunit tests of the tactic language (reasoner/prolog/tactics.pl), driven by
    scripted primitives: act(Name) pops the next scripted result (ok, fail
    or throw(E)) and records that it ran, so the tests see exactly which
    side effects happened, and how often.

    Run: swipl -q -g run_tests -t halt tests/prolog/test_tactics.pl
*/

:- use_module('../../reasoner/prolog/tactics').
:- use_module(library(plunit)).
:- use_module(library(lists)).

:- dynamic queue/1, effect/1, clock/1.

script(Results) :-
    retractall(queue(_)),
    assertz(queue(Results)),
    retractall(effect(_)),
    trace_reset.

act(Name) :-
    retract(queue([R|Rs])),
    assertz(queue(Rs)),
    assertz(effect(Name)),
    result(R).

result(ok).
result(fail) :- fail.
result(throw(E)) :- throw(E).

effects(L) :-
    findall(X, effect(X), L).

note(X) :-
    assertz(effect(X)).

contains(String, Part) :-
    sub_string(String, _, _, _, Part),
    !.

% a goal with choice points and a side effect per solution
each(X) :-
    member(X, [1, 2, 3]),
    assertz(effect(X)).

% the simulated clock, for the sim-time tests
:- multifile tacnav:sim_time/1.
tacnav:sim_time(T) :- clock(T).

tick(Dt) :-
    retract(clock(T0)),
    T is T0 + Dt,
    assertz(clock(T)).

set_clock(T) :-
    retractall(clock(_)),
    assertz(clock(T)).

loop :- loop.

% a strategy that catches everything, and goes on
swallow :- catch(loop, _, true), swallow.

%   limited_run(:Goal, +Options, -Outcome, -Reason)
%
%   run_entry/4 where a limit may abort the run.  The abort goes through
%   every catch/3; the runner stops it at the boundary of its Python query
%   and asks run_aborted/2.  Here the run has a thread of its own, whose
%   exit hook asks run_aborted/2.

limited_run(Goal, Options, Outcome, Reason) :-
    thread_self(Me),
    thread_create(limited_run_body(Me, Goal, Options), Id, []),
    thread_join(Id, _),
    thread_get_message(Me, ran(Outcome, Reason)).

limited_run_body(Me, Goal, Options) :-
    thread_at_exit(report_aborted(Me)),
    run_entry(Goal, Options, O, R),
    nb_setval(limited_run_ended, true),
    thread_send_message(Me, ran(O, R)).

report_aborted(Me) :-
    (   nb_current(limited_run_ended, true)
    ->  true
    ;   run_aborted(O, R),
        thread_send_message(Me, ran(O, R))
    ).

spin(N) :- N > 0, !, N1 is N - 1, spin(N1).
spin(_) :- tick(1.0).

nodes(Ns) :-
    findall(n(Id, P, Name, O), trace_node(Id, P, Name, _, O, _, _, _, _, _), Ns).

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

:- begin_tests(trace).

test(shape, [true(Ns == [ n(1, 0, then, success),
                          n(2, 1, act, success),
                          n(3, 1, orelse, success),
                          n(4, 3, act, failure),
                          n(5, 3, act, success),
                          n(6, 1, act, success) ])]) :-
    script([ok, fail, ok, ok]),
    run_entry(act(a) then (act(b) orelse act(c)) then act(d), [], O, _),
    O == success,
    nodes(Ns).

test(args_and_reason, [true(A-R == "b"-failed(act(b)))]) :-
    script([ok, fail, ok]),
    run_entry(act(a) then (act(b) orelse act(c)), [], _, _),
    once(trace_node(_, _, act, A, failure, R, _, _, _, _)).

test(bindings_in_args, [true(A == "1, 1")]) :-
    script([]),
    run_entry(tactic(X = 1) then true, [], success, _),
    trace_node(_, _, =, A0, success, _, _, _, _, _),
    A = A0,
    X == 1.

test(sim_times, [true(S0-S1 == 10.0-12.0)]) :-
    script([]),
    set_clock(10.0),
    run_entry(tick(1.0) then tick(1.0), [], success, _),
    trace_node(1, 0, then, _, success, _, S0, S1, W0, W1),
    W1 >= W0,
    set_clock(0.0).

test(error_outcome, [true(Outs == [error, success, error])]) :-
    script([ok]),
    run_entry(act(a) then atom_length(_, _), [], O, Msg),
    O == error,
    contains(Msg, "not sufficiently instantiated"),
    findall(Out, trace_node(_, _, _, _, Out, _, _, _, _, _), Outs).

test(on_failure_shows_the_reason, [true(A == "obstacle(a, b)")]) :-
    script([]),
    run_entry(on_failure(tactic_fail(obstacle(a, b)), _, true), [], success, _),
    trace_node(1, 0, on_failure, A, success, _, _, _, _, _).

test(reset, [true(Ns == [])]) :-
    script([ok]),
    act(a) then true,
    trace_reset,
    nodes(Ns).

test(record_text, [true(R == "obstacle(a, b)")]) :-
    script([]),
    run_entry(tactic_fail(obstacle(a, b)), [], failure, _),
    trace_record(1, 0, tactic_fail, _, failure, R, _, _, _, _).

test(long_args_shortened, [true(Len =< 120)]) :-
    numlist(1, 200, L),
    run_entry(tactic(length(L, _)), [], success, _),
    trace_node(_, 0, length, A, _, _, _, _, _, _),
    string_length(A, Len).

:- end_tests(trace).

:- begin_tests(run_entry).

test(success, [true(O-R == success-"")]) :-
    script([ok]),
    run_entry(act(a), [], O, R).

test(failure, [true(O-R == failure-"not_arrived(x_wc)")]) :-
    script([ok]),
    run_entry(act(a) then tactic_fail(not_arrived(x_wc)), [], O, R).

test(error_message, [true(O == error)]) :-
    script([]),
    run_entry(tactic(no_such_pred(1)), [], O, R),
    contains(R, "no_such_pred/1").

test(inference_limit, [true(O-R == timeout-"inference limit of 100,000 exceeded")]) :-
    limited_run(tactic(loop), [inference_limit(100000)], O, R).

test(wall_limit, [true(O-R == timeout-"wall-clock limit of 0.3 s exceeded")]) :-
    limited_run(tactic(loop), [wall_limit(0.3)], O, R).

test(limits_cannot_be_caught, [true(Os == [timeout-"inference limit of 100,000 exceeded",
                                           timeout-"wall-clock limit of 0.3 s exceeded"])]) :-
    limited_run(tactic(swallow), [inference_limit(100000)], O1, R1),
    limited_run(tactic(swallow), [wall_limit(0.3)], O2, R2),
    Os = [O1-R1, O2-R2].

test(aborted_run_closes_its_nodes, [true(Outs == [error-"tacnav_timeout(wall_time(0.3))",
                                                  error-"tacnav_timeout(wall_time(0.3))"])]) :-
    limited_run(tactic(swallow) then true, [wall_limit(0.3)], timeout, _),
    findall(O-R, trace_record(_, _, _, _, O, R, _, _, _, _), Outs).

test(own_smaller_inference_limit_is_the_strategy_s, [true(O == success)]) :-
    limited_run(tactic((call_with_inference_limit(loop, 10000, IR), IR == inference_limit_exceeded)),
                [inference_limit(1000000)], O, _).

test(sim_time_limit, [true(O-Outs == timeout-[error, success, success, success])]) :-
    set_clock(0.0),
    run_entry(repeat(1000, spin(10)), [sim_time_limit(2.5)], O, R),
    contains(R, "simulated-time limit of 2.5 s"),
    findall(Out, trace_node(_, _, _, _, Out, _, _, _, _, _), Outs),
    set_clock(0.0).

test(goal_text, [true(O == success)]) :-
    run_entry_text("X = 1 then X == 1", user, [], O, _).

test(goal_text_syntax, [true(O == error)]) :-
    run_entry_text("foo(", user, [], O, R),
    R \== "".

test(fresh_trace, [true(N == 1)]) :-
    run_entry(true, [], _, _),
    run_entry(true, [], _, _),
    aggregate_all(count, trace_node(_, _, _, _, _, _, _, _, _, _), N).

:- end_tests(run_entry).

:- begin_tests(strategy_files).

data(Name, File) :-
    source_file(user:tests_marker, This),
    file_directory_name(This, Dir),
    atomic_list_concat([Dir, '/../data/strategies/', Name], File0),
    absolute_file_name(File0, File).

test(good, [true(PIs-Errors == [go_to/1]-[])]) :-
    data('pure.pl', F),
    load_strategy(F, [module(t_good)], Entries, Problems),
    findall(PI, member(entry(PI, _, _), Entries), PIs),
    findall(P, (member(P, Problems), P = problem(error, _, _, _)), Errors).

test(syntax_error, [true(Line == 6)]) :-
    data('syntax_error.pl', F),
    load_strategy(F, [module(t_syntax)], _, Problems),
    member(problem(error, F1, Line, Text), Problems),
    contains(Text, "Syntax error"),
    !,
    F1 == F.

test(undefined, [true(Line-Text == 7-"call to undefined procedure plan_route/3")]) :-
    data('undefined.pl', F),
    load_strategy(F, [module(t_undef)], _, Problems),
    memberchk(problem(error, _, Line, Text), Problems).

test(missing_file, [true(Kind == error)]) :-
    load_strategy('/nonexistent/x.pl', [], [], [problem(Kind, _, 0, _)]).

:- end_tests(strategy_files).

tests_marker.

% stand-ins for two primitives, so that only plan_route/3 is undefined
query_position(reception).
start_navigation(_).

/*  The bounded trace (trace_bounds/3): random trees of tactic applications,
    one trace node per tree node (node I of the tree, in preorder, is trace
    node I), run with small bounds; what is kept is checked against the tree.
*/

:- dynamic kid/2.

lcg(S0, S) :-
    S is (S0 * 1103515245 + 12345) mod 2147483648.

%   random_tree(+Seed, +N): kid(Parent, Child) for a random tree of N nodes
%   in preorder (node 1 the root): each node is a child of a node on the
%   path to the previous one, often the deepest (long chains), often its
%   parent (long runs of siblings).
random_tree(Seed, N) :-
    retractall(kid(_, _)),
    random_tree(2, N, Seed, [1]).

random_tree(I, N, _, _) :-
    I > N,
    !.
random_tree(I, N, S0, Path) :-
    lcg(S0, S1),
    lcg(S1, S2),
    length(Path, Len),
    R is (S1 >> 8) mod 100,
    (   R < 45 -> Up = 0
    ;   R < 85 -> Up = 1
    ;   Up is (S2 >> 8) mod Len
    ),
    Drop is min(Up, Len - 1),
    length(Gone, Drop),
    append(Gone, [P|Rest], Path),
    !,
    assertz(kid(P, I)),
    I1 is I + 1,
    random_tree(I1, N, S2, [I, P|Rest]).

deep(0) :-
    !.
deep(N) :-
    N1 is N - 1,
    tactic(deep(N1)).

walk(Id) :-
    findall(C, kid(Id, C), Cs),
    walk_kids(Cs).

walk_kids([]).
walk_kids([C|Cs]) :-
    tactic(walk(C)),
    walk_kids(Cs).

tree_parent(C, P) :-
    (   kid(P0, C)
    ->  P = P0
    ;   P = 0
    ).

tree_ancestor(A, C) :-
    tree_parent(C, P),
    P =\= 0,
    (   A =:= P
    ->  true
    ;   tree_ancestor(A, P)
    ).

kept(Id-P) :-
    trace_record(Id, P, walk, _, _, _, _, _, _, _).

bounded_run(Seed, N, First, Last, Anc, Kept) :-
    random_tree(Seed, N),
    set_trace_bounds(First, Last, Anc),
    run_entry(walk(1), [], success, _),
    findall(K, kept(K), Kept).

%   the kept nodes form a tree of tree ancestors, hold the first and the
%   last nodes, are at most First+2*Last+Anc, and the elided count is
%   right
bounded_ok(N, First, Last, Anc, Kept) :-
    pairs_keys(Kept, Ids),
    length(Ids, NKept),
    NKept =< First + 2 * Last + Anc,
    forall(( between(1, N, I), ( I =< First ; I > N - Last ) ), memberchk(I, Ids)),
    forall(member(I-P, Kept),
           (   P =:= 0, I =:= 1
           ;   memberchk(P, Ids), tree_ancestor(P, I),
               ( tree_parent(I, P) -> true ; P =< First )
           )),
    forall(member(I-_, Kept),
           ( trace_node(I, _, walk, A, success, none, _, _, _, _), number_string(I, A) )),
    trace_elided(E),
    E =:= N - NKept.

:- begin_tests(trace_bounds, [cleanup(set_trace_bounds(2000, 2000, 1000))]).

test(random_trees) :-
    forall(( member(F-L-A, [5-7-3, 1-1-0, 1-1-1, 2-3-0, 3-2-2, 10-20-5]),
             between(1, 25, Seed)
           ),
           ( bounded_run(Seed, 300, F, L, A, Kept),
             assertion(bounded_ok(300, F, L, A, Kept)) )).

%   with room for every ancestor, exactly the first, the last, and the
%   ancestors of the oldest of the last are kept, under their own parents
test(ancestors_exact) :-
    forall(between(1, 40, Seed),
           ( bounded_run(Seed, 300, 5, 7, 1000, Kept),
             L0 is 5 + ((300 - 5 - 1) // 7 - 1) * 7 + 1,  % the first of the last two blocks of 7
             findall(I, ( between(1, 300, I),
                          ( I =< 5 ; I >= L0 ; I > 5, tree_ancestor(I, L0) ) ), Want),
             findall(I-P, ( member(I, Want), tree_parent(I, P) ), WantKept),
             assertion(Kept == WantKept) )).

test(flat_loop, [true(Kept-E == [1-0, 2-1, 3-1, 997-1, 998-1, 999-1, 1000-1, 1001-1]-993)]) :-
    set_trace_bounds(3, 3, 10),
    run_entry(repeat(1000, true), [], success, _),
    trace_elided(E),
    findall(I-P, trace_record(I, P, _, _, _, _, _, _, _, _), Kept).

%   a recursion deeper than the ancestors kept: the nearest ones are kept,
%   the first of them shown under the deepest of the first nodes
test(deep_chain, [true(Kept == [1-0, 2-1, 3-2, 92-3, 93-92, 94-93, 95-94, 96-95, 97-96, 98-97, 99-98,
                               100-99, 101-100])]) :-
    set_trace_bounds(3, 4, 4),
    run_entry(deep(100), [], success, _),
    findall(I-P, trace_record(I, P, _, _, _, _, _, _, _, _), Kept).

:- end_tests(trace_bounds).

/*  Bounded messages: message_line/2 and term_short_text/2 cut a huge term
    before printing it.
*/

nest(0, x) :- !.
nest(N, f(T)) :- N1 is N - 1, nest(N1, T).

:- begin_tests(bounded_messages).

test(huge_culprit, [true(Len =< 500)]) :-
    numlist(1, 2000000, L),
    message_line(error(domain_error(short_list, L), _), Text),
    string_concat("Domain error: `short_list' expected, found `[1,2,3,", _, Text),
    contains(Text, "49,50|...]"),
    string_length(Text, Len).

test(huge_unknown_message, [true(Len =< 500)]) :-
    numlist(1, 2000000, L),
    message_line(my_error(L), Text),
    string_concat("Unknown message: my_error([1,2,3,", _, Text),
    string_length(Text, Len).

test(deep_term) :-
    nest(1000000, T),
    message_line(error(type_error(atom, T), _), Text),
    contains(Text, "f(f(f(...)))"),
    tactics:term_short_text(T, Short),
    string_length(Short, SL),
    assertion(SL =< 120).

test(cyclic_term, [true(Len =< 500)]) :-
    T = f(T, [a|T]),
    message_line(error(type_error(atom, T), _), Text),
    string_length(Text, Len),
    tactics:term_short_text(T, Short),
    string_concat("f(f(f(", _, Short).

test(long_atom, [true(Len =< 500)]) :-
    length(Cs, 1000000),
    maplist(=(0'a), Cs),
    atom_codes(A, Cs),
    message_line(error(existence_error(procedure, A/1), _), Text),
    contains(Text, "aaa...'/1"),
    string_length(Text, Len).

test(huge_integer) :-
    X is 7^1000000,
    message_line(error(type_error(atom, X), _), Text),
    contains(Text, "<2,807,355-bit integer>").

test(huge_arity, [true(Len =< 120)]) :-
    functor(T, g, 1000000),
    arg(1, T, a),
    forall(between(2, 1000000, I), nb_setarg(I, T, b)),
    tactics:args_text(T, Text),
    string_concat("a, b, b, b, ", _, Text),
    string_length(Text, Len).

test(small_terms_unchanged, [true(Text == "foo(\"bar\", [a, 'B'|_], A, A)")]) :-
    tactics:term_short_text(foo("bar", [a, 'B'|_], X, X), Text).

test(huge_failure_reason_in_the_trace, [true(O == failure)]) :-
    numlist(1, 2000000, L),
    run_entry(tactic_fail(too_long(L)), [], O, Reason),
    string_concat("too_long([1, 2, 3, ", _, Reason),
    string_length(Reason, Len),
    assertion(Len =< 120),
    trace_record(1, 0, tactic_fail, Args, failure, R, _, _, _, _),
    R == Reason,
    string_length(Args, AL),
    assertion(AL =< 120).

:- end_tests(bounded_messages).

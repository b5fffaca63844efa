/*  plunit tests of the execution trace (reasoner/prolog/trace.pl): its shape,
    its bounds on long runs, terms and messages as bounded text, driven by
    the scripted primitives of tests/prolog/scripted.pl.

    Run: swipl -q -g run_tests -t halt tests/prolog/test_trace.pl
*/

:- use_module(library(plunit)).
:- ensure_loaded(scripted).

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

%   The watch hook of a live view (tacnav:trace_watch/1): every node told as
%   it opens and closes, with its texts and simulated times; not told when
%   the watch is off; a hook that throws changes nothing in the run.

:- dynamic watched/1.

tacnav:trace_watch(E) :-
    (   nb_current(test_watch, throw)
    ->  type_error(test, E)
    ;   assertz(watched(E))
    ).

test(watch, [ true(Es == [ [open, 1, 0, then, "", 5.0],
                            [open, 2, 1, act, "a", 5.0],
                            [close, 2, success, "a", "", 5.0],
                            [open, 3, 1, act, "b", 5.0],
                            [close, 3, failure, "", "failed(act(b))", 5.0],
                            [close, 1, failure, "", "failed(act(b))", 5.0] ]),
              cleanup(( nb_setval(tacnav_trace_watch, false), retractall(watched(_)), set_clock(0.0) )) ]) :-
    script([ok, fail]),
    set_clock(5.0),
    retractall(watched(_)),
    nb_setval(tacnav_trace_watch, true),
    run_entry(act(a) then act(b), [], failure, _),
    findall(E, watched(E), Es).

test(watch_off_and_failing_hook, [ true(N-O == 0-success),
              cleanup(( nb_setval(tacnav_trace_watch, false), nb_setval(test_watch, none), retractall(watched(_)) )) ]) :-
    script([ok, ok]),
    retractall(watched(_)),
    nb_setval(tacnav_trace_watch, false),
    run_entry(act(a), [], success, _),
    aggregate_all(count, watched(_), N),
    nb_setval(tacnav_trace_watch, true),
    nb_setval(test_watch, throw),
    run_entry(act(b), [], O, _).

:- end_tests(trace).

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
    tactic_trace:term_short_text(T, Short),
    string_length(Short, SL),
    assertion(SL =< 120).

test(cyclic_term, [true(Len =< 500)]) :-
    T = f(T, [a|T]),
    message_line(error(type_error(atom, T), _), Text),
    string_length(Text, Len),
    tactic_trace:term_short_text(T, Short),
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
    tactic_trace:args_text(T, Text),
    string_concat("a, b, b, b, ", _, Text),
    string_length(Text, Len).

test(small_terms_unchanged, [true(Text == "foo(\"bar\", [a, 'B'|_], A, A)")]) :-
    tactic_trace:term_short_text(foo("bar", [a, 'B'|_], X, X), Text).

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

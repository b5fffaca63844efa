/*  Scripted leaves for the plunit tests of the tactic language (as py_trees
    tests its composites): act(Name) pops the next scripted result (ok, fail
    or throw(E)) and records that it ran, so a test sees exactly which side
    effects happened, and how often; a simulated clock; a run of an entry
    point in a thread of its own, for the limits that abort it.

    Loaded into user by tests/prolog/test_*.pl.
*/

:- use_module('../../reasoner/prolog/tactics').
:- use_module('../../reasoner/prolog/trace').
:- use_module('../../reasoner/prolog/runs', [run_entry/4, run_entry_text/5, run_aborted/2]).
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

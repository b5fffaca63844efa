:- module(tactics,
          [ then/2,                     % :T1, :T2
            orelse/2,                   % :T1, :T2
            try/1,                      % :T
            repeat/2,                   % +N, :T
            until/2,                    % :T, :Cond
            until/3,                    % :T, :Cond, +MaxIterations
            if_then_else/3,             % :Cond, :Then, :Else
            on_failure/3,               % :T, ?Reason, :Handler
            tactic_fail/1,              % +Reason
            tactic/1,                   % :T
            within/2,                   % +Seconds, :T
            say/1,                      % +Text
            say/2,                      % +Format, +Args
            last_failure/1,             % -Reason
            op(940, xfy, then),
            op(950, xfy, orelse),
            % declaring entry points (strategy_loader)
            strategy/2,                 % +Name/Arity, +Doc
            % the clock and the execution trace (tactic_trace)
            sim_now/1,                  % -Seconds
            trace_reset/0,
            trace_node/10,              % ?Id, ?Parent, ?Name, ?Args, ?Outcome, ?Reason,
                                        % ?SimStart, ?SimEnd, ?WallStart, ?WallEnd
            trace_elided/1,             % -Count
            trace_bounds/3,             % ?First, ?Last, ?Ancestors
            set_trace_bounds/3          % +First, +Last, +Ancestors
          ]).
:- use_module(library(lists)).
:- use_module(library(error)).
:- use_module(runs, [apply_tactic/1, run_node/4, fail_with/1, current_node/1]).
:- reexport(loader, [strategy/2]).
:- reexport(trace, [sim_now/1, trace_reset/0, trace_node/10, trace_elided/1, trace_bounds/3,
                    set_trace_bounds/3]).

/** <module> The tactic language of tacnav strategies (GETFOL-style, committed choice)

A *tactic* is any callable goal.  Applying a tactic either *succeeds once*,
keeping its bindings, or *fails with a reason*.  Strategies act on the world
(a navigation command cannot be undone by backtracking), so a tactic that has
succeeded is never re-entered: backtracking into it fails at once and never
re-runs its side effects.

The tacticals, a small closed set:

  | then(T1, T2), `T1 then T2`     | T1, then T2; fails with the reason of the one that failed |
  | orelse(T1, T2), `T1 orelse T2` | T1; only if T1 failed, T2                                 |
  | try(T)                         | T, or succeed without effect if T fails                   |
  | repeat(N, T)                   | T up to N times while it succeeds; always succeeds        |
  | until(T, Cond)                 | T, then Cond, again until Cond holds (bounded)            |
  | if_then_else(C, T, E)          | T if tactic C succeeds, E if it fails                     |
  | on_failure(T, Reason, H)       | T; if T fails, unify its reason with Reason and run H     |
  | tactic_fail(Reason)            | fail with Reason                                          |
  | tactic(T)                      | T as one traced, committed tactic application             |
  | within(S, T)                   | T, failing with within_timeout(S) past S simulated seconds |

say/1 and say/2 write a line of the run's story (with the simulated
time) and a trace node; they are not tacticals.

Operators: `then` is xfy 940 and `orelse` xfy 950, both below 999 so that a
chain can be written as an argument without extra parentheses, and `then`
binds tighter: `A then B orelse C` is `orelse(then(A,B), C)`, like
`(A, B ; C)`.  A comma (1000) binds looser than both.

*Failure reasons.*  A goal that simply fails has the reason `failed(Goal)`
(Goal as it was called).  tactic_fail/1 gives its own reason; a tactical
that fails passes on the reason of the tactic that made it fail; until/3
that runs out of iterations fails with `until_bound(Max, Cond)`.  The reason
travels through a non-backtrackable global variable (`tacnav_failure`, set
with nb_setval/2, holding `failure(NodeId, Reason)` where NodeId is the trace
node the failure is addressed to), not through exceptions: a failing tactic
is a normal Prolog failure.  A reason is only passed on to the node it is
addressed to, so a stale reason never leaks into an unrelated failure.

*Errors are not failures.*  An exception (e.g. `existence_error(node,
west_n9)` from a primitive given an unknown node) is never turned into a
tactic failure: it is recorded on every open trace node (outcome `error`)
and propagates, so a run ends as `error` with the exception's message.
on_failure/3 and orelse/2 do not catch errors.

*Trace.*  Every tactic application (a tactical, or a goal given as an
argument of a tactical, or the entry goal of a run) is recorded in
dynamic facts, one when it starts and one when it ends (so that the order
of the facts is the order of the starts, and an interrupted run keeps
what ran), read through trace_node/10: id, parent id
(0 for a root), tactic name, arguments
(text, shortened), outcome (`running`, `success`, `failure`, `error`),
reason, simulated start/end time (from the hook `tacnav:sim_time/1`, 0.0
when it is not defined) and wall start/end time (get_time/1).  Plain Prolog
goals inside a clause body are not traced; chains of then/2 (and of
orelse/2) are flattened into one node with one child per step.  The trace
is bounded (trace_bounds/3): it keeps the first 2000 nodes of a run, the
last 2000 to 4000, and up to 1000 ancestors of those; trace_elided/1
counts the others.  Arguments and reasons are cut to a bounded size, and
every message text to one line of at most 500 characters.

*Committed choice* is implemented by the wrapper every application goes
through (tactic_runs:apply_tactic/1, in runs.pl), which also checks the
run's limits.

*The house.*  This module is what a strategy sees: the tacticals, the
operators, strategy/2 (the directive that declares an entry point), and
the predicates that read the execution trace.  The engine's plumbing
lives in modules of its own, which it calls by name and strategies do not
import: tactic_runs (runs.pl: the wrapper, runs of an entry point under
limits), tactic_trace (trace.pl: the trace store, terms as bounded text),
strategy_loader (loader.pl: loading and vetting strategy files) and
tacnav_messages (messages.pl: messages collected while a file loads).
A new tactical is a predicate here, with its meta_predicate, its
sandbox:safe_meta_predicate/1 and its tactic_runs:self_traced/1 line.
*/


:- meta_predicate
    then(0, 0),
    orelse(0, 0),
    try(0),
    repeat(+, 0),
    until(0, 0),
    until(0, 0, +),
    if_then_else(0, 0, 0),
    on_failure(0, ?, 0),
    tactic(0),
    within(+, 0).

%!  until_default_bound(-N) is det.
%
%   The iteration bound of until/2.

until_default_bound(100).

                 /*******************************
                 *          TACTICALS           *
                 *******************************/

%!  then(:T1, :T2) is semidet.
%
%   Apply T1, then T2 (bindings of T1 are seen by T2).  Fails, with the
%   reason of the failing step, if either fails.  A chain `A then B then C`
%   is one trace node with three children.

then(T1, T2) :-
    flatten_tactic(then, tactics:then(T1, T2), Steps),
    run_node(then, '', then_steps(Steps), no_reason).

then_steps([]).
then_steps([T|Ts]) :-
    apply_tactic(T),
    then_steps(Ts).

%!  orelse(:T1, :T2) is semidet.
%
%   Apply T1; if and only if it fails, apply T2.  Fails with the reason of
%   the last alternative.

orelse(T1, T2) :-
    flatten_tactic(orelse, tactics:orelse(T1, T2), Alts),
    run_node(orelse, '', orelse_alts(Alts), no_reason).

orelse_alts([T]) :-
    !,
    apply_tactic(T).
orelse_alts([T|Ts]) :-
    (   apply_tactic(T)
    ->  true
    ;   orelse_alts(Ts)
    ).

%!  try(:T) is det.
%
%   Apply T; if it fails, succeed without effect.

try(T) :-
    run_node(try, '', try_body(T), no_reason).

try_body(T) :-
    (   apply_tactic(T)
    ->  true
    ;   true
    ).

%!  repeat(+N, :T) is det.
%
%   Apply T up to N times, stopping at its first failure; always succeeds.
%   Each iteration applies a fresh copy of T: bindings made by T are not
%   kept (neither between iterations nor after repeat/2).

repeat(N, T) :-
    must_be(nonneg, N),
    run_node(repeat, repeat(N), repeat_loop(1, N, T), no_reason).

repeat_loop(I, N, _) :-
    I > N,
    !.
repeat_loop(I, N, T) :-
    copy_term(T, T1),
    (   apply_tactic(T1)
    ->  I1 is I + 1,
        repeat_loop(I1, N, T)
    ;   true
    ).

%!  until(:T, :Cond) is semidet.
%!  until(:T, :Cond, +MaxIterations) is semidet.
%
%   Apply T, then test Cond (itself applied as a tactic); repeat until Cond
%   holds.  T runs at least once.  Fails with T's reason if T fails, and
%   with `until_bound(Max, Cond)` after MaxIterations applications of T
%   without Cond holding.  until/2 uses a bound of 100.  Each iteration
%   applies a fresh copy of T and Cond together (Cond may test what T
%   bound); no bindings are kept.

until(T, Cond) :-
    until_default_bound(Max),
    until(T, Cond, Max).

until(T, Cond, Max) :-
    must_be(positive_integer, Max),
    run_node(until, until(Max), until_loop(1, Max, T, Cond), no_reason).

until_loop(I, Max, _, Cond) :-
    I > Max,
    !,
    strip_module(Cond, _, C),
    fail_with(until_bound(Max, C)).
until_loop(I, Max, T, Cond) :-
    copy_term(T-Cond, T1-Cond1),
    apply_tactic(T1),
    (   apply_tactic(Cond1)
    ->  true
    ;   I1 is I + 1,
        until_loop(I1, Max, T, Cond)
    ).

%!  if_then_else(:Cond, :Then, :Else) is semidet.
%
%   If tactic Cond succeeds, apply Then (seeing Cond's bindings), else
%   apply Else.  The outcome is that of the branch taken.

if_then_else(C, T, E) :-
    run_node(if_then_else, '', ite_body(C, T, E), no_reason).

ite_body(C, T, E) :-
    (   apply_tactic(C)
    ->  apply_tactic(T)
    ;   apply_tactic(E)
    ).

%!  on_failure(:T, ?Reason, :Handler) is semidet.
%
%   Apply T.  If it fails with reason R, and R unifies with Reason, apply
%   Handler (which sees the bindings of Reason): the outcome is Handler's.
%   If R does not unify with Reason, on_failure/3 fails with R and Handler
%   does not run, so handlers for different kinds of failure nest:
%
%       on_failure(on_failure(Nav, obstacle(A,B), H1), lost(E,P), H2)
%
%   Errors (exceptions) are not failures: they pass through.

on_failure(T, Reason, Handler) :-
    run_node(on_failure, on_failure(Reason), on_failure_body(T, Reason, Handler), no_reason).

on_failure_body(T, Reason, Handler) :-
    (   apply_tactic(T)
    ->  true
    ;   current_node(Id),
        nb_getval(tacnav_failure, failure(Id, R)),
        Reason = R,
        apply_tactic(Handler)
    ).

%!  tactic_fail(+Reason) is failure.
%
%   Fail with Reason, a term the enclosing on_failure/3 can dispatch on.

tactic_fail(Reason) :-
    run_node(tactic_fail, tactic_fail(Reason), fail_with(Reason), no_reason).

%!  tactic(:T) is semidet.
%
%   Apply T as one committed, traced tactic application.  This is what
%   every tactical does with its arguments.

tactic(T) :-
    apply_tactic(T).

%!  within(+Seconds, :T) is semidet.
%
%   Apply T; fail with the reason `within_timeout(Seconds)` when T has
%   taken more than Seconds of simulated time.  The deadline is checked
%   at every tactic application inside T, and the navigation level's
%   waits (wait/1, wait_navigation/1) stop at it; when the time is up, a
%   navigation that T started (or restarted) and that is still under way
%   or suspended is killed.  T that ends in time keeps its outcome (and
%   its failure reason).  within/2 nests: the earliest deadline stops the
%   waits, and each within/2 fails when its own time is up.  Errors pass
%   through.

within(Seconds, T) :-
    in_context(within/2,
               (   must_be(number, Seconds),
                   (   Seconds >= 0
                   ->  true
                   ;   domain_error(not_less_than_zero, Seconds)
                   )
               )),
    run_node(within, within(Seconds), within_body(Seconds, T), no_reason).

%   in_context(+PI, :Check)
%
%   Run Check; an error it raises names PI in its context, as the
%   primitives' errors do (one line in the shell, no backtrace).

in_context(PI, Check) :-
    catch(Check, error(E, _), in_context_throw(PI, E)).

in_context_throw(PI, E) :-
    (   catch(phrase('$messages':translate_message(error(E, _)), Lines), _, fail)
    ->  with_output_to(string(Text), print_message_lines(current_output, '', Lines)),
        split_string(Text, "", "\n ", [Msg])
    ;   format(string(Msg), "~q", [E])
    ),
    throw(error(E, context(PI, Msg))).

within_body(Seconds, T) :-
    sim_now(Start),
    End is Start + Seconds,
    (   nb_current(tacnav_within, Ends0)
    ->  true
    ;   Ends0 = []
    ),
    nb_setval(tacnav_within, [End|Ends0]),
    plumbing('$tacnav_within_begin'(End)),
    catch(( apply_tactic(T) -> R = success ; R = failure ), E, R = exception(E)),
    nb_setval(tacnav_within, Ends0),
    sim_now(Now),
    (   R = exception(E),
        \+ within_deadline_error(E)
    ->  plumbing('$tacnav_within_end'(false)),
        throw(E)
    ;   (   Now - Start > Seconds
        ;   R = exception(_),
            Now >= End - 1.0e-9
        )
    ->  plumbing('$tacnav_within_end'(true)),
        fail_with(within_timeout(Seconds))
    ;   R = exception(E)
    ->  plumbing('$tacnav_within_end'(false)),   % an outer within/2's deadline
        throw(E)
    ;   plumbing('$tacnav_within_end'(false)),
        R == success
    ).

%   within_deadline_error(+E)
%
%   E is what a within/2's deadline throws: tactic_runs:check_sim_limit/0
%   at a tactic application, or a wait of the navigation level.

within_deadline_error(tacnav_within_deadline(_)).
within_deadline_error(error(tacnav_error(within, _), _)).

%   plumbing(:Goal)
%
%   Call one of the engine's own predicates (the embedded engine defines
%   them); without the engine (plunit), do nothing.

plumbing(Goal) :-
    (   current_predicate(_, user:Goal)
    ->  call(user:Goal)
    ;   true
    ).

%!  say(+Text) is det.
%!  say(+Format, +Args) is det.
%
%   Write Text (any term, written as by write/1), or the text of
%   format(Format, Args), as one line of the run's story: the steps
%   printed during the run and steps.txt, stamped with the simulated
%   time, and a trace node `say(Text)`.  Without a run (plunit), the line
%   goes to user_error.  A format with ~@ (which calls a goal) is refused
%   with a domain_error.

say(Text) :-
    (   atom(Text)
    ->  A = Text
    ;   format(atom(A), "~w", [Text])
    ),
    run_node(say, say(A), say_line(A), no_reason).

say(Format, Args) :-
    (   catch(text_to_string(Format, F), _, fail),
        sub_string(F, _, _, _, "~@")
    ->  in_context(say/2, domain_error(format_without_goals, Format))
    ;   true
    ),
    (   is_list(Args)
    ->  As = Args
    ;   As = [Args]
    ),
    in_context(say/2, format(atom(A), Format, As)),
    say(A).

say_line(A) :-
    (   current_predicate(user:'$tacnav_say'/1)
    ->  user:'$tacnav_say'(A)
    ;   sim_now(T),
        format(user_error, "[~1f s] say: ~w~n", [T, A])
    ).

%!  last_failure(-Reason) is semidet.
%
%   The reason of the most recent tactic failure, if the most recent
%   tactic application failed.

last_failure(Reason) :-
    nb_current(tacnav_failure, failure(_, Reason)).

%   flatten_tactic(+Op, :Tactic, -Steps)
%
%   The steps of a right- or left-nested chain of Op (then or orelse).

flatten_tactic(Op, MG, Steps) :-
    strip_module(MG, M, G),
    (   nonvar(G),
        G =.. [Op, A, B]
    ->  flatten_tactic(Op, M:A, S1),
        flatten_tactic(Op, M:B, S2),
        append(S1, S2, Steps)
    ;   Steps = [MG]
    ).

%   The tacticals make their own trace node (see tactic_runs:apply_tactic/1).

:- multifile tactic_runs:self_traced/1.

tactic_runs:self_traced(then(_,_)).
tactic_runs:self_traced(orelse(_,_)).
tactic_runs:self_traced(try(_)).
tactic_runs:self_traced(repeat(_,_)).
tactic_runs:self_traced(until(_,_)).
tactic_runs:self_traced(until(_,_,_)).
tactic_runs:self_traced(if_then_else(_,_,_)).
tactic_runs:self_traced(on_failure(_,_,_)).
tactic_runs:self_traced(tactic_fail(_)).
tactic_runs:self_traced(tactic(_)).
tactic_runs:self_traced(within(_,_)).
tactic_runs:self_traced(say(_)).
tactic_runs:self_traced(say(_,_)).

%   What library(sandbox) lets a sandboxed strategy call: the tacticals
%   (their tactic arguments are vetted as goals), tactic_fail/1,
%   last_failure/1 and the clock.

:- multifile sandbox:safe_primitive/1, sandbox:safe_meta_predicate/1.

sandbox:safe_primitive(tactics:tactic_fail(_)).
sandbox:safe_primitive(tactics:last_failure(_)).
sandbox:safe_primitive(tactic_trace:sim_now(_)).
sandbox:safe_primitive(tactics:say(_)).
sandbox:safe_primitive(tactics:say(_,_)).
sandbox:safe_meta_predicate(tactics:then/2).
sandbox:safe_meta_predicate(tactics:orelse/2).
sandbox:safe_meta_predicate(tactics:try/1).
sandbox:safe_meta_predicate(tactics:repeat/2).
sandbox:safe_meta_predicate(tactics:until/2).
sandbox:safe_meta_predicate(tactics:until/3).
sandbox:safe_meta_predicate(tactics:if_then_else/3).
sandbox:safe_meta_predicate(tactics:on_failure/3).
sandbox:safe_meta_predicate(tactics:tactic/1).
sandbox:safe_meta_predicate(tactics:within/2).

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
            strategy/2,                 % +Name/Arity, +Doc
            op(940, xfy, then),
            op(950, xfy, orelse),
            % execution trace
            trace_reset/0,
            trace_node/10,              % ?Id, ?Parent, ?Name, ?Args, ?Outcome, ?Reason,
                                        % ?SimStart, ?SimEnd, ?WallStart, ?WallEnd
            trace_record/10,            % same, with Args and Reason as text
            last_failure/1,             % -Reason
            sim_now/1,                  % -Seconds
            check_sim_limit/0,
            % running and vetting strategies
            run_entry/4,                % :Goal, +Options, -Outcome, -ReasonText
            run_entry_text/5,           % +GoalText, +Module, +Options, -Outcome, -ReasonText
            run_aborted/2,              % -Outcome, -ReasonText
            strategy_entry/5,           % ?File, ?Line, ?Module, ?Name/Arity, ?Doc
            load_strategy/4,            % +File, +Options, -Entries, -Problems
            message_line/2              % +MessageTerm, -Text
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(library(error)).
:- use_module(library(time)).
:- use_module(library(sandbox)).
:- use_module(library(prolog_codewalk)).
:- use_module(library(readutil)).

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
argument of a tactical, or the entry goal of a run) is recorded in two
dynamic facts, trace_open/6 when it starts and trace_close/6 when it ends
(so that the order of the facts is the order of the starts, and an
interrupted run keeps what ran), read through trace_node/10: id, parent id
(0 for a root), tactic name, arguments
(text, shortened), outcome (`running`, `success`, `failure`, `error`),
reason, simulated start/end time (from the hook `tacnav:sim_time/1`, 0.0
when it is not defined) and wall start/end time (get_time/1).  Plain Prolog
goals inside a clause body are not traced; chains of then/2 (and of
orelse/2) are flattened into one node with one child per step.

*Committed choice* is implemented by running each application under
`( catch(Body, E, true) -> ... ; ... )`: the if-then-else cuts the body's
choice points, so backtracking into a finished tactic fails at once.  The
wrapper keeps the current node in the global variable `tacnav_current`,
restored on exit, failure and exception.

*Limits.*  run_entry/4 runs a goal under an inference limit, a wall-clock
limit and a simulated-time limit.  The first two abort the run (an alarm,
and call_with_inference_limit/3 whose exception is turned into an abort),
which no catch/3 in a strategy can keep; the simulated-time limit is
checked by check_sim_limit/0 at the start of every tactic application,
which throws `tacnav_timeout(sim_time(Limit, Now))`.  A halt/0,1 in a
strategy does not end the process: see run_entry/4.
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
    run_entry(0, +, -, -).

:- dynamic
    trace_open/6,
    trace_close/6,
    strategy_entry/5,
    collecting/1,
    collected/4,
    loaded_strategy/2.

%!  sim_time(-Seconds) is semidet.
%
%   Hook: the simulated clock.  The engine or the runner defines it from
%   the navigation level; the first solution counts.

:- multifile tacnav:sim_time/1.
:- dynamic tacnav:sim_time/1.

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

%!  last_failure(-Reason) is semidet.
%
%   The reason of the most recent tactic failure, if the most recent
%   tactic application failed.

last_failure(Reason) :-
    nb_current(tacnav_failure, failure(_, Reason)).

                 /*******************************
                 *          THE WRAPPER         *
                 *******************************/

%   apply_tactic(:Goal)
%
%   A tactical's argument: tacticals make their own node; any other goal
%   becomes a leaf node whose plain failure reason is failed(Goal).

apply_tactic(MG) :-
    strip_module(MG, _, G),
    (   var(G)
    ->  instantiation_error(G)
    ;   self_traced(G)
    ->  call(MG)
    ;   functor(G, Name, _),
        run_node(Name, G, MG, failed(G))
    ).

self_traced(then(_,_)).
self_traced(orelse(_,_)).
self_traced(try(_)).
self_traced(repeat(_,_)).
self_traced(until(_,_)).
self_traced(until(_,_,_)).
self_traced(if_then_else(_,_,_)).
self_traced(on_failure(_,_,_)).
self_traced(tactic_fail(_)).
self_traced(tactic(_)).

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

%   run_node(+Name, +Shown, :Body, +DefaultReason)
%
%   Record a trace node, run Body once, close the node with its outcome.

run_node(Name, Shown, Body, Default) :-
    check_sim_limit,
    current_node(Parent),
    open_node(Parent, Name, Shown, Id),
    nb_setval(tacnav_current, Id),
    (   catch(Body, E, true)
    ->  nb_setval(tacnav_current, Parent),
        (   var(E)
        ->  nb_setval(tacnav_failure, none),
            close_node(Id, success, Shown, none)
        ;   close_node(Id, error, Shown, E),
            throw(E)
        )
    ;   nb_setval(tacnav_current, Parent),
        (   nb_current(tacnav_failure, failure(Id, R))
        ->  Reason = R
        ;   Default == no_reason
        ->  Reason = failed(Name)
        ;   Reason = Default
        ),
        close_node(Id, failure, Shown, Reason),
        nb_setval(tacnav_failure, failure(Parent, Reason)),
        fail
    ).

fail_with(Reason) :-
    current_node(Id),
    nb_setval(tacnav_failure, failure(Id, Reason)),
    fail.

current_node(Id) :-
    (   nb_current(tacnav_current, Id0)
    ->  Id = Id0
    ;   Id = 0
    ).

open_node(Parent, Name, Shown, Id) :-
    flag(tacnav_trace_id, Id0, Id0 + 1),
    Id is Id0 + 1,
    sim_now(S),
    get_time(W),
    args_text(Shown, Args),
    assertz(trace_open(Id, Parent, Name, Args, S, W)).

close_node(Id, Outcome, Shown, Reason) :-
    sim_now(S1),
    get_time(W1),
    (   Outcome == success
    ->  args_text(Shown, Args)
    ;   Args = ''
    ),
    assertz(trace_close(Id, Outcome, Reason, Args, S1, W1)).

%!  trace_node(?Id, ?Parent, ?Name, ?Args, ?Outcome, ?Reason,
%!             ?SimStart, ?SimEnd, ?WallStart, ?WallEnd) is nondet.
%
%   The nodes of the execution trace, in the order they started.  Args is
%   the text of the goal's arguments (with the bindings of a success);
%   Outcome is `running` (not finished: a run interrupted by a limit
%   closes its nodes as `error`), `success`, `failure` or `error`; Reason
%   is `none` for a success, the failure reason term or the error term.

trace_node(Id, Parent, Name, Args, Outcome, Reason, S0, S1, W0, W1) :-
    trace_open(Id, Parent, Name, Args0, S0, W0),
    (   trace_close(Id, Outcome0, Reason0, Args1, S10, W10)
    ->  Outcome = Outcome0, Reason = Reason0, S1 = S10, W1 = W10,
        (   Args1 == ''
        ->  Args = Args0
        ;   Args = Args1
        )
    ;   Outcome = running, Reason = none, S1 = S0, W1 = W0, Args = Args0
    ).

%!  trace_reset is det.
%
%   Forget the execution trace; the next node gets id 1.

trace_reset :-
    retractall(trace_open(_,_,_,_,_,_)),
    retractall(trace_close(_,_,_,_,_,_)),
    flag(tacnav_trace_id, _, 0),
    nb_setval(tacnav_current, 0),
    nb_setval(tacnav_failure, none).

%!  trace_record(?Id, ?Parent, ?Name, -Args, ?Outcome, -Reason,
%!               ?SimStart, ?SimEnd, ?WallStart, ?WallEnd) is nondet.
%
%   A trace node with its reason as text (empty for none), in id order.

trace_record(Id, Parent, Name, Args, Outcome, ReasonText, S0, S1, W0, W1) :-
    trace_node(Id, Parent, Name, Args, Outcome, Reason, S0, S1, W0, W1),
    (   Reason == none
    ->  ReasonText = ""
    ;   term_short_text(Reason, ReasonText)
    ).

%   args_text(+Shown, -Text)
%
%   The arguments of a traced goal as shortened text ('' for none).

args_text(Shown, Text) :-
    (   compound(Shown)
    ->  compound_name_arguments(Shown, _, Args),
        (   Args == []
        ->  Text = ""
        ;   Plain =.. [f|Args],
            term_full_text(Plain, T0),
            sub_string(T0, 2, _, 1, T1),        % drop "f(" and ")"
            shorten(T1, Text)
        )
    ;   Text = ""
    ).

%   term_short_text(+Term, -Text)
%
%   Term as quoted text, variables shown as _ or A, B, ..., at most 120
%   characters (cut with "...").

term_short_text(Term, Text) :-
    term_full_text(Term, Full),
    shorten(Full, Text).

term_full_text(Term, Full) :-
    copy_term(Term, T),
    numbervars(T, 0, _, [singletons(true)]),
    format(string(Full), "~W", [T, [quoted(true), numbervars(true), max_depth(25), spacing(next_argument)]]).

shorten(Full, Text) :-
    string_length(Full, Len),
    (   Len =< 120
    ->  Text = Full
    ;   sub_string(Full, 0, 117, _, Head),
        string_concat(Head, "...", Text)
    ).

                 /*******************************
                 *     CLOCK AND SIM LIMIT      *
                 *******************************/

%!  sim_now(-Seconds) is det.
%
%   The simulated time: the first answer of the hook tacnav:sim_time/1,
%   or 0.0.

sim_now(T) :-
    (   tacnav:sim_time(T0)
    ->  T is float(T0)
    ;   T = 0.0
    ).

%!  check_sim_limit is det.
%
%   Throw `tacnav_timeout(sim_time(Limit, Now))` if a run's simulated-time
%   deadline has passed.  Called at the start of every tactic application.
%   Abort the run if the strategy called halt/0,1 (see run_entry/4).

check_sim_limit :-
    (   nb_current(tacnav_stop, halt(_)),
        run_under_way
    ->  abort
    ;   true
    ),
    (   nb_current(tacnav_sim_deadline, deadline(Start, Limit)),
        number(Limit)
    ->  sim_now(Now),
        (   Now - Start > Limit
        ->  throw(tacnav_timeout(sim_time(Limit, Now)))
        ;   true
        )
    ;   true
    ).

                 /*******************************
                 *            RUNS              *
                 *******************************/

%!  run_entry(:Goal, +Options, -Outcome, -Reason) is det.
%
%   Run Goal as the root tactic of a fresh trace, under limits.  Options:
%   inference_limit(N), wall_limit(Seconds), sim_time_limit(Seconds) (each
%   `infinite` by default).  Outcome is one of:
%
%     - `success`: Goal succeeded (Reason is "");
%     - `failure`: Goal failed; Reason is its failure reason, as text;
%     - `timeout`: a limit was exceeded (Reason says which); the trace
%       holds what ran so far;
%     - `error`: a Prolog error (e.g. an unknown node), or the strategy
%       called halt/0,1; Reason is its one-line message.
%
%   The wall-clock and inference limits are enforced with an *abort*
%   (the exception `'$aborted'`), which catch/3 cannot keep: a recovery
%   goal that catches it runs, then the abort goes on.  The wall-clock limit
%   is an alarm that aborts the run (and again every second while a
%   recovery goal keeps it from ending); an exceeded inference limit is
%   turned into an abort by a prolog_exception_hook/4 clause.  A halt/0,1
%   reached while the run is under way is cancelled (an at_halt/1 hook:
%   halt then fails) and the run is aborted at its next tactic application.
%   An aborted run leaves run_entry/4 with the exception `'$aborted'`;
%   run_aborted/2 then gives its outcome and closes the trace nodes it left
%   open.  Otherwise run_entry/4 does not throw.

run_entry(Goal, Options, Outcome, Reason) :-
    trace_reset,
    option(inference_limit(IL), Options, infinite),
    option(wall_limit(WL), Options, infinite),
    option(sim_time_limit(SL), Options, infinite),
    sim_now(Start),
    nb_setval(tacnav_sim_deadline, deadline(Start, SL)),
    nb_setval(tacnav_stop, none),
    setup_call_cleanup(
        arm_wall_limit(WL),
        catch(limited(tactics:tactic(Goal), IL, R0), E, R0 = exception(E)),
        disarm_wall_limit),
    end_run(Stop),
    outcome(R0, Stop, IL, WL, Outcome, Reason).

%   limited(:Goal, +InferenceLimit, -Result)
%
%   Run Goal once under the inference limit; Result is success or failure.
%   The limit's exception is turned into an abort (see the hook below).

limited(G, IL, R) :-
    statistics(inferences, I0),
    nb_setval(tacnav_run, run(I0, IL)),
    (   IL == infinite
    ->  (   call(G)
        ->  R = success
        ;   R = failure
        )
    ;   (   call_with_inference_limit(G, IL, IR)
        ->  (   IR == inference_limit_exceeded      % not reached: the hook aborts first
            ->  R = exception(inference_limit_exceeded)
            ;   R = success
            )
        ;   R = failure
        )
    ).

%   end_run(-Stop)
%
%   The run is over: forget its state; Stop is why it was stopped from
%   outside the strategy (none, wall_time(WL), inferences(IL), halt(Status)).

end_run(Stop) :-
    (   nb_current(tacnav_stop, Stop0)
    ->  Stop = Stop0
    ;   Stop = none
    ),
    nb_setval(tacnav_run, none),
    nb_setval(tacnav_stop, none),
    nb_setval(tacnav_sim_deadline, none),
    nb_setval(tacnav_current, 0).

%   stop_run(+Why)
%
%   Record why the run is being stopped; the first reason counts.

stop_run(Why) :-
    (   nb_current(tacnav_stop, none)
    ->  nb_setval(tacnav_stop, Why)
    ;   true
    ).

run_under_way :-
    nb_current(tacnav_run, run(_, _)).

%   arm_wall_limit(+Seconds), disarm_wall_limit
%
%   The alarm of the run's wall-clock limit (its id in tacnav_alarm).

arm_wall_limit(infinite) :-
    !,
    nb_setval(tacnav_alarm, none).
arm_wall_limit(WL) :-
    alarm(WL, tactics:wall_limit_reached(WL), Id, [remove(true)]),
    nb_setval(tacnav_alarm, Id).

disarm_wall_limit :-
    (   nb_current(tacnav_alarm, Id),
        Id \== none
    ->  catch(remove_alarm(Id), _, true)
    ;   true
    ),
    nb_setval(tacnav_alarm, none).

%   wall_limit_reached(+Seconds)
%
%   The alarm's goal: abort the run, and arm the alarm again (1 s) in
%   case a recovery goal of the strategy keeps the abort from ending it.

wall_limit_reached(WL) :-
    (   run_under_way
    ->  stop_run(wall_time(WL)),
        alarm(1, tactics:wall_limit_reached(WL), Id, [remove(true)]),
        nb_setval(tacnav_alarm, Id),
        abort
    ;   true
    ).

%   inference_limit_reached
%
%   True when the run's own inference limit is what was exceeded (not a
%   smaller limit a strategy set itself with call_with_inference_limit/3).

inference_limit_reached :-
    nb_current(tacnav_run, run(I0, IL)),
    integer(IL),
    statistics(inferences, N),
    N - I0 >= IL,
    stop_run(inferences(IL)).

:- multifile user:prolog_exception_hook/4.
:- dynamic user:prolog_exception_hook/4.

user:prolog_exception_hook(inference_limit_exceeded, '$aborted', _, _) :-
    tactics:inference_limit_reached.

%   halt_guard
%
%   at_halt/1 hook: a halt/0,1 while a run is under way is cancelled and
%   recorded (the run is aborted at its next tactic application, and ends
%   as `error`).  While the flag tacnav_halt_guard is `shell` (tacnav
%   shell, where halt. typed as a query is read as end of input and never
%   gets here), a halt reached inside a goal is cancelled too, with a
%   warning: halt then fails.

:- at_halt(tactics:halt_guard).

halt_guard :-
    (   run_under_way
    ->  halt_status(S),
        stop_run(halt(S)),
        cancel_halt(tacnav_halt(S))
    ;   nb_current(tacnav_halt_guard, shell)
    ->  halt_status(S),
        print_message(warning, tacnav_halt_cancelled(S)),
        cancel_halt(tacnav_halt(S))
    ;   true
    ).

%   halt_status(-Status)
%
%   The argument of the halt/1 call being run (halt/0 is halt(0)).

halt_status(S) :-
    prolog_current_frame(F),
    (   frame_goal(F, system:halt(S0))
    ->  S = S0
    ;   S = 0
    ).

frame_goal(F, G) :-
    prolog_frame_attribute(F, parent, P),
    (   prolog_frame_attribute(P, predicate_indicator, system:halt/1),
        prolog_frame_attribute(P, goal, G0)
    ->  strip_module(G0, _, G1),
        G = system:G1
    ;   frame_goal(P, G)
    ).

%!  run_aborted(-Outcome, -Reason) is det.
%
%   After run_entry/4 ended with `'$aborted'`: the run's outcome and reason
%   (as run_entry/4 gives them), with the trace nodes still open closed as
%   `error`, their reason the term that stopped the run.

run_aborted(Outcome, Reason) :-
    disarm_wall_limit,
    end_run(Stop),
    aborted_outcome(Stop, Outcome, Term),
    message_line(Term, Reason),
    findall(Id, trace_node(Id, _, _, _, running, _, _, _, _, _), Open),
    forall(member(Id, Open), close_node(Id, error, '', Term)).

aborted_outcome(wall_time(WL), timeout, tacnav_timeout(wall_time(WL))).
aborted_outcome(inferences(IL), timeout, tacnav_timeout(inferences(IL))).
aborted_outcome(halt(S), error, tacnav_halt(S)).
aborted_outcome(none, error, tacnav_aborted).

outcome(_, halt(S), _, _, error, Text) :-
    !,
    message_line(tacnav_halt(S), Text).
outcome(success, _, _, _, success, "").
outcome(failure, _, _, _, failure, Text) :-
    (   trace_node(_, 0, _, _, failure, Reason, _, _, _, _)
    ->  true
    ;   Reason = failed
    ),
    term_short_text(Reason, Text).
outcome(exception(E), _, IL, WL, Outcome, Text) :-
    (   timeout_text(E, IL, WL, Text0)
    ->  Outcome = timeout,
        Text = Text0
    ;   Outcome = error,
        message_line(E, Text)
    ).

timeout_text(inference_limit_exceeded, IL, _, Text) :-
    message_line(tacnav_timeout(inferences(IL)), Text).
timeout_text(tacnav_timeout(What), _, _, Text) :-
    message_line(tacnav_timeout(What), Text).
timeout_text(error(tacnav_error(time_limit, Msg), _), _, _, Text) :-
    format(string(Text), "~w", [Msg]).
timeout_text(tacnav_error(time_limit, Msg), _, _, Text) :-
    format(string(Text), "~w", [Msg]).

:- multifile prolog:message//1.

prolog:message(tacnav_timeout(wall_time(Limit))) -->
    [ 'wall-clock limit of ~w s exceeded'-[Limit] ].
prolog:message(tacnav_timeout(inferences(Limit))) -->
    [ 'inference limit of ~D exceeded'-[Limit] ].
prolog:message(tacnav_halt(Status)) -->
    [ 'the strategy called halt(~w)'-[Status] ].
prolog:message(tacnav_halt_cancelled(Status)) -->
    [ 'halt(~w) inside a goal is cancelled (it fails); type halt. as a query to leave'-[Status] ].
prolog:message(tacnav_aborted) -->
    [ 'the run was aborted (abort/0)' ].

%!  run_entry_text(+GoalText, +Module, +Options, -Outcome, -Reason) is det.
%
%   run_entry/4 for a goal given as text, read and run in Module; a goal
%   for module user that is an entry point declared by a loaded strategy
%   runs in the strategy's module.  A goal that does not parse ends as
%   `error`.

run_entry_text(GoalText, Module, Options, Outcome, Reason) :-
    (   catch(term_string(Goal, GoalText, [module(Module)]), E, true)
    ->  (   var(E)
        ->  entry_module(Module, Goal, RunM),
            run_entry(RunM:Goal, Options, Outcome, Reason)
        ;   trace_reset,
            Outcome = error,
            message_line(E, Reason)
        )
    ;   trace_reset,
        Outcome = error,
        format(string(Reason), "cannot read goal ~q", [GoalText])
    ).

%   entry_module(+Module, +Goal, -RunModule)
%
%   Goals given for module user that are declared entry points of a loaded
%   strategy run in the module that declared them (a sandboxed strategy
%   lives in its own module).

entry_module(user, Goal, RunM) :-
    callable(Goal),
    functor(Goal, Name, Arity),
    findall(EM, ( strategy_entry(File, _, EM, Name/Arity, _),
                  loaded_strategy(File, _)
                ), EMs),
    last(EMs, EM),
    !,
    RunM = EM.
entry_module(Module, _, Module).

%!  message_line(+Term, -Text) is det.
%
%   The message print_message/2 shows for Term, as one line.

message_line(Term0, Text) :-
    copy_term(Term0, Term),
    numbervars(Term, 0, _, [singletons(true)]),
    (   catch('$messages':translate_message(Term, Lines, []), _, fail)
    ->  true
    ;   Lines = ['~q'-[Term]]
    ),
    with_output_to(string(S0), print_message_lines(current_output, '', Lines)),
    split_string(S0, "\n", " \t", Parts0),
    exclude(==(""), Parts0, Parts),
    atomic_list_concat(Parts, ' ', A),
    atom_string(A, Text).

:- multifile prolog:message//1.

prolog:message(tacnav_timeout(sim_time(Limit, Now))) -->
    [ 'simulated-time limit of ~w s exceeded (at ~3f s)'-[Limit, Now] ].

                 /*******************************
                 *      STRATEGY FILES          *
                 *******************************/

%!  strategy(+NameArity, +Doc) is det.
%
%   Directive: declare an entry point of the strategy file being loaded,
%   e.g. `:- strategy(navigate_to/1, "Plan, execute, react to failures.").`

strategy(PI, Doc) :-
    must_be(ground, PI),
    (   PI = Name/Arity,
        atom(Name),
        integer(Arity),
        Arity >= 0
    ->  true
    ;   type_error(predicate_indicator, PI)
    ),
    (   string(Doc)
    ->  DocS = Doc
    ;   atom(Doc)
    ->  atom_string(Doc, DocS)
    ;   type_error(string, Doc)
    ),
    (   source_location(File, Line)
    ->  true
    ;   File = user, Line = 0
    ),
    (   prolog_load_context(module, M)
    ->  true
    ;   M = user
    ),
    retractall(strategy_entry(File, _, _, PI, _)),
    assertz(strategy_entry(File, Line, M, PI, DocS)).

%!  strategy_entry(?File, ?Line, ?Module, ?NameArity, ?Doc) is nondet.
%
%   The entry points declared with strategy/2: the file and line of the
%   declaration, the module it was loaded into, and its documentation
%   (a string).  Dynamic: loading a file again replaces its entries.

:- multifile sandbox:safe_primitive/1, sandbox:safe_meta_predicate/1.

sandbox:safe_primitive(tactics:strategy(_, _)).
sandbox:safe_primitive(tactics:tactic_fail(_)).
sandbox:safe_primitive(tactics:last_failure(_)).
sandbox:safe_primitive(tactics:sim_now(_)).
sandbox:safe_meta_predicate(tactics:then/2).
sandbox:safe_meta_predicate(tactics:orelse/2).
sandbox:safe_meta_predicate(tactics:try/1).
sandbox:safe_meta_predicate(tactics:repeat/2).
sandbox:safe_meta_predicate(tactics:until/2).
sandbox:safe_meta_predicate(tactics:until/3).
sandbox:safe_meta_predicate(tactics:if_then_else/3).
sandbox:safe_meta_predicate(tactics:on_failure/3).
sandbox:safe_meta_predicate(tactics:tactic/1).

%!  load_strategy(+File, +Options, -Entries, -Problems) is det.
%
%   Load and vet a strategy file without running anything.  Options:
%   sandbox(Bool) (load with library(sandbox) and vet each entry point with
%   safe_goal/1), module(M) (the module a module-less file is loaded into;
%   default `user`, or `tacnav_sandbox` with sandbox(true): a sandboxed
%   file must not be able to define hooks of module user such as
%   message_hook/3 or portray/1, which the system would call),
%   exclusive(Bool) (default `false`; `true` first unloads the strategy
%   files loaded before into the same module, so that no predicate of an
%   earlier strategy lingers).  Entries is a list of
%   `entry(Name/Arity, Doc, Line)`;
%   Problems a list of `problem(Kind, File, Line, Text)`, Kind `error` or
%   `warning`, in file order: messages printed while loading (syntax
%   errors, refused directives, ...), declared entry points that are not
%   defined, calls to undefined predicates, sandbox refusals.  The file is
%   fine if Problems holds no error.

load_strategy(File0, Options, Entries, Problems) :-
    absolute_file_name(File0, File, [file_type(prolog), access(read), file_errors(fail)]),
    !,
    option(sandbox(SB), Options, false),
    (   SB == true
    ->  option(module(M), Options, tacnav_sandbox)
    ;   option(module(M), Options, user)
    ),
    (   option(exclusive(true), Options, false)
    ->  unload_other_strategies(File, M)
    ;   true
    ),
    (   source_file_property(File, load_context(OldM, _, _)),
        OldM \== M
    ->  forget_file(File)               % loaded before into another module
    ;   true
    ),
    retractall(loaded_strategy(File, _)),
    assertz(loaded_strategy(File, M)),
    retractall(strategy_entry(File, _, _, _, _)),
    retractall(collected(_, _, _, _)),
    setup_call_cleanup(
        asserta(collecting(File)),
        catch(load_files(M:File, [sandboxed(SB), if(true)]), E,
              collect_exception(File, E)),
        retractall(collecting(File))),
    findall(P, collected(P), LoadProblems0),
    exclude(silent_problem(LoadProblems0), LoadProblems0, LoadProblems),
    findall(entry(PI, Doc, Line), strategy_entry(File, Line, _, PI, Doc), Entries),
    (   memberchk(problem(error, _, _, _), LoadProblems)
    ->  EntryProblems = [],             % consequences of the load errors
        Undefined = []
    ;   entry_problems(File, M, EntryProblems),
        undefined_problems(File, Undefined)
    ),
    (   SB == true,
        \+ memberchk(problem(error, _, _, _), LoadProblems)
    ->  sandbox_problems(File, M, Refused)
    ;   Refused = []
    ),
    append([LoadProblems, EntryProblems, Undefined, Refused], All),
    sort(0, @<, All, Sorted0),
    sort_problems(Sorted0, Problems).
load_strategy(File0, _, [], [problem(error, File0, 0, Text)]) :-
    format(string(Text), "no such strategy file: ~w", [File0]).

unload_other_strategies(File, M) :-
    forall(( loaded_strategy(Other, M),
             Other \== File
           ),
           ( retractall(loaded_strategy(Other, M)),
             retractall(strategy_entry(Other, _, _, _, _)),
             forget_file(Other)
           )).

%   forget_file(+File)
%
%   Unload File so that it can be loaded into another module: SWI-Prolog
%   refuses to load a module-less file into a second module, and
%   unload_file/1 keeps the file's load context, so it is cleared too
%   (an internal of boot/init.pl; harmless where it does not exist).

forget_file(File) :-
    unload_file(File),
    catch(retractall(system:'$load_context_module'(File, _, _)), _, true).

collected(problem(Kind, F, L, T)) :-
    collected(Kind, F, L, T).

silent_problem(_, problem(_, _, _, "")) :- !.
silent_problem(All, problem(warning, F, L, _)) :-       % "directive failed" after its error
    memberchk(problem(error, F, L, _), All).

sort_problems(Ps, Sorted) :-
    map_list_to_pairs(problem_key, Ps, Keyed),
    keysort(Keyed, SortedKeyed),
    pairs_values(SortedKeyed, Sorted).

problem_key(problem(_, F, L, T), k(F, L, T)).

collect_exception(File, E) :-
    (   E = error(_, file(F, L, _, _))
    ->  true
    ;   F = File, L = 0
    ),
    message_line(E, T),
    assertz(collected(error, F, L, T)).

:- multifile user:message_hook/3.

user:message_hook(ignored_weak_import(_, _), warning, _) :-
    collecting(_),                      % a predicate of an unloaded strategy module
    !.
user:message_hook(Term, Kind, _Lines) :-
    memberchk(Kind, [error, warning]),
    collecting(_),
    !,
    message_location(Term, F, L),
    plain_message(Term, Text),
    assertz(collected(Kind, F, L, Text)).

message_location(Term, F, L) :-
    message_location_(Term, F, L0),
    !,
    (   integer(L0)
    ->  L = L0
    ;   L = 0
    ).
message_location(_, F, 0) :-
    collecting(F).

message_location_(error(_, Ctx), F, L) :-
    nonvar(Ctx),
    Ctx = file(F, L, _, _),
    !.
message_location_(initialization_error(_, _, Loc), F, L) :-
    nonvar(Loc),
    Loc = F:L,
    !.
message_location_(_, F, L) :-
    source_location(F, L).

plain_message(error(Formal, Ctx), Text) :-
    nonvar(Ctx),
    Ctx = file(_, _, _, _),
    !,
    message_line(error(Formal, _), Text).
plain_message(initialization_error(_, E, _), Text) :-
    !,
    message_line(E, Msg),
    format(string(Text), "initialization goal raised: ~w", [Msg]).
plain_message(Term, Text) :-
    message_line(Term, Text).

entry_problems(File, M, Problems) :-
    findall(problem(error, File, Line, Text),
            ( strategy_entry(File, Line, EM, Name/Arity, _),
              functor(Head, Name, Arity),
              \+ entry_defined(EM, M, Head),
              format(string(Text), "entry point ~w is declared but not defined", [Name/Arity])
            ),
            Problems).

entry_defined(EM, M, Head) :-
    (   predicate_property(EM:Head, defined)
    ;   predicate_property(M:Head, defined)
    ),
    !.

%   undefined_problems(+File, -Problems)
%
%   Calls in the clauses of File to predicates that are not defined (the
%   primitives, tacticals and library predicates count as defined).

undefined_problems(File, Problems) :-
    findall(Ref, file_clause(File, Ref), Refs),
    retractall(collected(_, _, _, _)),
    (   Refs == []
    ->  true
    ;   prolog_walk_code([ clauses(Refs),
                           undefined(trace),
                           on_trace(tactics:walk_undefined(File)),
                           trace_reference(-),
                           source(true),
                           autoload(true)
                         ])
    ),
    findall(P, collected(P), Problems0),
    sort(Problems0, Problems),
    retractall(collected(_, _, _, _)).

file_clause(File, Ref) :-
    source_file(M:H, File),
    \+ predicate_property(M:H, imported_from(_)),
    nth_clause(M:H, _, Ref),
    clause_property(Ref, file(File)).

:- public walk_undefined/4.

walk_undefined(File, Callee, _Caller, Location) :-
    strip_module(Callee, _, G),
    functor(G, Name, Arity),
    location_line(File, Location, Line),
    format(string(Text), "call to undefined procedure ~w", [Name/Arity]),
    assertz(collected(error, File, Line, Text)).

location_line(File, clause_term_position(Ref, Pos), Line) :-
    nonvar(Pos),
    arg(1, Pos, Char),
    integer(Char),
    !,
    char_line(File, Char, Line0),
    (   Line0 > 0
    ->  Line = Line0
    ;   clause_property(Ref, line_count(Line))
    ).
location_line(_, clause_term_position(Ref, _), Line) :-
    clause_property(Ref, line_count(Line)),
    !.
location_line(_, clause(Ref), Line) :-
    clause_property(Ref, line_count(Line)),
    !.
location_line(_, file_term_position(F, Pos), Line) :-
    nonvar(Pos),
    arg(1, Pos, Char),
    integer(Char),
    char_line(F, Char, Line),
    !.
location_line(_, _, 0).

char_line(File, Char, Line) :-
    catch(read_file_to_codes(File, Codes, []), _, fail),
    length(Before, Char),
    append(Before, _, Codes),
    !,
    aggregate_all(count, member(0'\n, Before), NL),
    Line is NL + 1.
char_line(_, _, 0).

%   sandbox_problems(+File, +Module, -Problems)
%
%   safe_goal/1 for every declared entry point, with its arguments unbound.

sandbox_problems(File, M, Problems) :-
    findall(problem(error, File, Line, Text),
            ( strategy_entry(File, Line0, EM, Name/Arity, _),
              functor(Head, Name, Arity),
              entry_defined(EM, M, Head),
              ( predicate_property(EM:Head, defined) -> QM = EM ; QM = M ),
              catch(safe_goal(QM:Head), E, true),
              nonvar(E),
              E \= error(existence_error(procedure, _), _),   % reported with its line by the walk
              sandbox_text(QM, Name/Arity, E, Text),
              entry_line(QM:Head, Line0, Line)
            ),
            Problems).

entry_line(MHead, _, Line) :-
    nth_clause(MHead, 1, Ref),
    clause_property(Ref, line_count(Line)),
    !.
entry_line(_, Line, Line).

sandbox_text(Home, PI, error(Formal, sandbox(_, Parents)), Text) :-
    is_list(Parents),
    !,
    sandbox_formal_text(Home, Formal, What),
    reverse(Parents, FromEntry),
    maplist(goal_pi(Home), FromEntry, PIs0),
    (   length(PIs0, N), N > 6
    ->  length(PIs, 6), append(PIs, _, PIs0), Tail = " -> ..."
    ;   PIs = PIs0, Tail = ""
    ),
    maplist(term_to_atom, PIs, Atoms),
    atomic_list_concat(Atoms, ' -> ', Chain),
    format(string(Text), "sandbox refuses entry point ~w: ~w (reached by ~w~w)",
           [PI, What, Chain, Tail]).
sandbox_text(_, PI, E, Text) :-
    message_line(E, Msg),
    format(string(Text), "sandbox refuses entry point ~w: ~w", [PI, Msg]).

sandbox_formal_text(Home, permission_error(call, sandboxed, Goal), Text) :-
    !,
    (   Goal = M:G, memberchk(M, [Home, user, system])
    ->  true
    ;   G = Goal
    ),
    term_short_text(G, GT),
    format(string(Text), "it can call ~w, which is not safe", [GT]).
sandbox_formal_text(_, instantiation_error, Text) :-
    !,
    Text = "it makes a meta-call whose goal cannot be known before it runs".
sandbox_formal_text(Home, existence_error(procedure, G), Text) :-
    !,
    goal_pi(Home, G, GPI),
    format(string(Text), "it calls ~w, which is not defined", [GPI]).
sandbox_formal_text(_, Formal, Text) :-
    message_line(error(Formal, _), Text).

goal_pi(Home, G, PI) :-
    (   nonvar(G), G = M:P
    ->  true
    ;   M = user, P = G
    ),
    (   var(P)
    ->  PI = '_'
    ;   P = Name/Arity
    ->  PI = Name/Arity
    ;   functor(P, Name, Arity),
        (   var(M) ; memberchk(M, [Home, user, system]) ; sub_atom(M, 0, _, _, '$') )
    ->  PI = Name/Arity
    ;   functor(P, Name, Arity),
        PI = M:Name/Arity
    ).

:- module(tactic_runs,
          [ apply_tactic/1,             % :Goal
            run_node/4,                 % +Name, +Shown, :Body, +DefaultReason
            fail_with/1,                % +Reason
            current_node/1,             % -Id
            check_sim_limit/0,
            run_entry/4,                % :Goal, +Options, -Outcome, -ReasonText
            run_entry_text/5,           % +GoalText, +Module, +Options, -Outcome, -ReasonText
            run_aborted/2,              % -Outcome, -ReasonText
            last_reason_json/1,         % -Json
            term_json/2,                % +Term, -Json
            cpu_cap_reached/1           % +Signal
          ]).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(library(error)).
:- use_module(library(time)).
:- use_module(trace).
:- use_module(loader, [strategy_entry/5, loaded_strategy/2]).

/** <module> Applying a tactic, and runs of an entry point under limits

*The wrapper.*  apply_tactic/1 applies a goal as one tactic: a trace node
(tactic_trace) is opened, the goal runs once under
`( catch(Body, E, true) -> ... ; ... )`, whose if-then-else cuts the
goal's choice points (committed choice: backtracking into a finished
tactic fails at once), and the node is closed with the outcome.  The
wrapper keeps the current node in the global variable `tacnav_current`,
restored on exit, failure and exception, and passes a failure reason on
through the global variable `tacnav_failure` (`failure(NodeId, Reason)`,
addressed to the node it is for).  The tacticals (tactics.pl) are built
on run_node/4 and fail_with/1.

*Runs and limits.*  run_entry/4 runs a goal as the root tactic of a fresh
trace under an inference limit, a wall-clock limit and a simulated-time
limit.  The first two abort the run (an alarm, and
call_with_inference_limit/3 whose exception is turned into an abort),
which no catch/3 in a strategy can keep; the simulated-time limit is
checked by check_sim_limit/0 at the start of every tactic application,
which throws `tacnav_timeout(sim_time(Limit, Now))`.  A halt/0,1 in a
strategy does not end the process (an at_halt/1 hook), and the caps of a
run's process (memory, CPU time) abort the run too.

This module is the engine's plumbing: strategies see the tacticals of
tactics.pl, not these.
*/

:- meta_predicate
    apply_tactic(0),
    run_node(+, +, 0, +),
    run_entry(0, +, -, -).

                 /*******************************
                 *          THE WRAPPER         *
                 *******************************/

%!  apply_tactic(:Goal) is semidet.
%
%   Apply Goal as one committed, traced tactic application: tacticals make
%   their own node; any other goal becomes a leaf node whose plain failure
%   reason is failed(Goal).

apply_tactic(MG) :-
    strip_module(MG, _, G),
    (   var(G)
    ->  instantiation_error(G)
    ;   self_traced(G)
    ->  call(MG)
    ;   functor(G, Name, _),
        run_node(Name, G, MG, failed(G))
    ).

%!  self_traced(?Tactical) is nondet.
%
%   Hook: the tacticals (tactics.pl declares each), which make their own
%   trace node; any other goal applied as a tactic gets a leaf node.

:- multifile self_traced/1.

%!  run_node(+Name, +Shown, :Body, +DefaultReason) is semidet.
%
%   Record a trace node, run Body once, close the node with its outcome;
%   the simulated-time limit is checked first (check_sim_limit/0).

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
            (   memory_cap_error(E)
            ->  abort
            ;   throw(E)
            )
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

%!  fail_with(+Reason) is failure.
%
%   Fail, with Reason as the failure reason of the current node.

fail_with(Reason) :-
    current_node(Id),
    nb_setval(tacnav_failure, failure(Id, Reason)),
    fail.

%!  current_node(-Id) is det.
%
%   The trace node of the tactic application under way (0 outside any).

current_node(Id) :-
    (   nb_current(tacnav_current, Id0)
    ->  Id = Id0
    ;   Id = 0
    ).

                 /*******************************
                 *        SIM-TIME LIMIT        *
                 *******************************/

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
    ),
    (   nb_current(tacnav_within, [E|Es])             % the deadlines of within/2 (tactics.pl)
    ->  min_list([E|Es], End),
        sim_now(Now1),
        (   Now1 >= End
        ->  throw(tacnav_within_deadline(End))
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
        catch(limited(tactic_runs:apply_tactic(Goal), IL, R0), E, R0 = exception(E)),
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
%   outside the strategy (none, wall_time(WL), inferences(IL), halt(Status),
%   cap(Reason)).

end_run(Stop) :-
    (   nb_current(tacnav_stop, Stop0)
    ->  Stop = Stop0
    ;   Stop = none
    ),
    nb_setval(tacnav_run, none),
    nb_setval(tacnav_stop, none),
    nb_setval(tacnav_sim_deadline, none),
    nb_setval(tacnav_within, []),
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
    alarm(WL, tactic_runs:wall_limit_reached(WL), Id, [remove(true)]),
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
        alarm(1, tactic_runs:wall_limit_reached(WL), Id, [remove(true)]),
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
    tactic_runs:inference_limit_reached.

%   memory_cap_error(+Error), cpu_cap_reached(+Signal)
%
%   The caps of the run's process (reasoner/batch/caps.py sets them, and the
%   global variables tacnav_memory_cap and tacnav_cpu_cap).  A resource
%   error under the memory cap (Python's MemoryError in a primitive is
%   resource_error(memory); a stack overflow counts when the stacks were
%   sized under the cap, cap(Reason, true)) that reaches a tactic node
%   aborts the run there (run_node/4): the exception hook is not called
%   for resource errors.  The CPU cap's SIGXCPU (an on_signal/3 handler;
%   the kernel sends it again every CPU second) aborts the run as the
%   wall-clock limit does.  Either way the run's reason is the cap, e.g.
%   memory_limit(2.0 GB).

memory_cap_error(error(resource_error(R), _)) :-
    run_under_way,
    nb_current(tacnav_memory_cap, cap(Cap, Sized)),
    (   R == memory
    ->  true
    ;   Sized == true,
        memberchk(R, [stack, global_stack, local_stack, trail_stack])
    ),
    stop_run(cap(Cap)).

cpu_cap_reached(_Signal) :-
    (   run_under_way,
        nb_current(tacnav_cpu_cap, Cap),
        Cap \== none
    ->  stop_run(cap(Cap)),
        abort
    ;   true
    ).

%   halt_guard
%
%   at_halt/1 hook: a halt/0,1 while a run is under way is cancelled and
%   recorded (the run is aborted at its next tactic application, and ends
%   as `error`).  While the flag tacnav_halt_guard is `shell` (tacnav
%   shell, where halt. typed as a query is read as end of input and never
%   gets here), a halt reached inside a goal is cancelled too, with a
%   warning: halt then fails.

:- at_halt(tactic_runs:halt_guard).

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
    keep_reason(Term),
    findall(Id, trace_node(Id, _, _, _, running, _, _, _, _, _), Open),
    forall(member(Id, Open), close_node(Id, error, '', Term)).

aborted_outcome(wall_time(WL), timeout, tacnav_timeout(wall_time(WL))).
aborted_outcome(inferences(IL), timeout, tacnav_timeout(inferences(IL))).
aborted_outcome(halt(S), error, tacnav_halt(S)).
aborted_outcome(cap(Cap), error, tacnav_cap(Cap)).
aborted_outcome(none, error, tacnav_aborted).

outcome(_, halt(S), _, _, error, Text) :-
    !,
    keep_reason(tacnav_halt(S)),
    message_line(tacnav_halt(S), Text).
outcome(success, _, _, _, success, "") :-
    nb_setval(tacnav_last_reason, none).
outcome(failure, _, _, _, failure, Text) :-
    (   trace_node(_, 0, _, _, failure, Reason, _, _, _, _)
    ->  true
    ;   Reason = failed
    ),
    keep_reason(Reason),
    term_full_text(Reason, Text).
outcome(exception(E), _, IL, WL, Outcome, Text) :-
    keep_reason(E),
    (   timeout_text(E, IL, WL, Text0)
    ->  Outcome = timeout,
        Text = Text0
    ;   Outcome = error,
        message_line(E, Text)
    ).

%   keep_reason(+Term)
%
%   Keep the reason of the run that ends (cut by bounded_term/2) for
%   last_reason_json/1.

keep_reason(Term) :-
    bounded_term(Term, B),
    nb_setval(tacnav_last_reason, reason(B)).

%!  last_reason_json(-Json) is det.
%
%   The reason of the last run (its failure reason, the error or the
%   limit that ended it) as JSON text, `{"functor": F, "args": [...]}`
%   (term_json/2), or `null` after a success.

last_reason_json(Json) :-
    (   nb_current(tacnav_last_reason, reason(T))
    ->  term_json(T, Json)
    ;   Json = "null"
    ).

%!  term_json(+Term, -Json) is det.
%
%   Term as JSON text: a compound or an atom is `{"functor": Name,
%   "args": [...]}`, and in the arguments an atom or a string is a JSON
%   string, a number a number (inf and nan as strings), a proper list an
%   array, a variable the string "_".
%
%       ?- term_json(obstacle(a, 1.5, [b]), J).
%       J = "{\"functor\": \"obstacle\", \"args\": [\"a\", 1.5, [\"b\"]]}".

term_json(Term, Json) :-
    copy_term(Term, T),
    with_output_to(string(Json), json_top(T)).

json_top(T) :-
    (   callable(T)
    ->  json_compound(T)
    ;   json_value(T)
    ).

json_compound(T) :-
    compound_name_arguments_(T, Name, Args),
    format("{\"functor\": "),
    json_string(Name),
    format(", \"args\": ["),
    json_items(Args),
    format("]}").

compound_name_arguments_(T, Name, Args) :-
    (   atom(T)
    ->  Name = T,
        Args = []
    ;   compound_name_arguments(T, Name, Args)
    ).

json_items([]).
json_items([X|Xs]) :-
    json_value(X),
    (   Xs == []
    ->  true
    ;   format(", "),
        json_items(Xs)
    ).

json_value(X) :-
    (   var(X)
    ->  json_string('_')
    ;   number(X)
    ->  (   float(X),
            \+ (X =:= X, abs(X) =\= inf)
        ->  format(atom(A), "~w", [X]),
            json_string(A)
        ;   integer(X)
        ->  format("~d", [X])
        ;   format("~w", [X])
        )
    ;   ( atom(X) ; string(X) )
    ->  json_string(X)
    ;   is_list(X)
    ->  format("["),
        json_items(X),
        format("]")
    ;   callable(X)
    ->  json_compound(X)
    ;   format(atom(A), "~q", [X]),
        json_string(A)
    ).

json_string(X) :-
    atom_codes(X, Cs),
    format("\""),
    forall(member(C, Cs), json_char(C)),
    format("\"").

json_char(0'") :- !, format("\\\"").
json_char(0'\\) :- !, format("\\\\").
json_char(C) :-
    C < 0x20,
    !,
    format("\\u~|~`0t~16r~4+", [C]).
json_char(C) :-
    put_char(C).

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
prolog:message(tacnav_cap(Cap)) -->
    [ '~w'-[Cap] ].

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

:- multifile prolog:message//1.

prolog:message(tacnav_timeout(sim_time(Limit, Now))) -->
    [ 'simulated-time limit of ~w s exceeded (at ~3f s)'-[Limit, Now] ].

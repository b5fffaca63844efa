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
            trace_elided/1,             % -Count
            trace_bounds/3,             % ?First, ?Last, ?Ancestors
            set_trace_bounds/3,         % +First, +Last, +Ancestors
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

fail_with(Reason) :-
    current_node(Id),
    nb_setval(tacnav_failure, failure(Id, Reason)),
    fail.

current_node(Id) :-
    (   nb_current(tacnav_current, Id0)
    ->  Id = Id0
    ;   Id = 0
    ).

                 /*******************************
                 *         TRACE STORE          *
                 *******************************/

%   The store keeps, of all the nodes of a run, the first First ones (by
%   id, that is by start), the last ones (more than Last, at most 2*Last
%   of them), and the ancestors of the oldest of those last nodes, at most
%   Ancestors of them (the nearest): a long run costs bounded memory, and
%   what is kept still reads as a tree.  Why the ancestors of the oldest
%   last node are all that is needed: an ancestor of a node among the last
%   ones that started before them was still open when the oldest of them
%   started, so it is an ancestor of that node too.
%
%   Nodes 1..First go to trace_open/6 and trace_close/6, which also hold
%   the ancestors kept (their ids listed by trace_ancestors/2).  The
%   others go in blocks of Last ids to two generations, trace_open_0/6 and
%   trace_close_0/6 for even blocks, trace_open_1/6 and trace_close_1/6
%   for odd ones.  When block B starts, the generation of block B-2 is
%   emptied (retractall/1, cheap per node) after the ancestors of block
%   B-1's first node that it holds are copied to trace_open/6 (in id
%   order, so that the facts stay in start order).  A kept node whose
%   parent was dropped to keep Ancestors nearest ancestors is shown under
%   the deepest of its ancestors among the first nodes, trace_graft(Id).
%
%   Arguments and reasons are stored as terms (cut by stored_term/2 when
%   they are large or cyclic) and written as text only when the trace is
%   read: a node that is dropped is never formatted.

:- dynamic
    trace_open_0/6,
    trace_close_0/6,
    trace_open_1/6,
    trace_close_1/6,
    trace_ancestors/2,
    trace_graft/1,
    trace_bounds_/3.

trace_bounds_(2000, 2000, 1000).

%!  trace_bounds(?First, ?Last, ?Ancestors) is det.
%!  set_trace_bounds(+First, +Last, +Ancestors) is det.
%
%   How much of a run the trace keeps: the First nodes that started
%   first, the last ones (more than Last, at most 2*Last), and at most
%   Ancestors ancestors of those (default 2000, 2000 and 1000).  The
%   others are counted (trace_elided/1) and dropped.  set_trace_bounds/3
%   also resets the trace.

trace_bounds(First, Last, Ancestors) :-
    trace_bounds_(First, Last, Ancestors).

set_trace_bounds(First, Last, Ancestors) :-
    must_be(positive_integer, First),
    must_be(positive_integer, Last),
    must_be(nonneg, Ancestors),
    retractall(trace_bounds_(_, _, _)),
    assertz(trace_bounds_(First, Last, Ancestors)),
    trace_reset.

open_node(Parent, Name, Shown, Id) :-
    (   nb_current(tacnav_trace_blocks, _)
    ->  nb_getval(tacnav_trace_id, Id0)
    ;   trace_reset,                            % the first tactic of this thread
        Id0 = 0
    ),
    Id is Id0 + 1,
    nb_setval(tacnav_trace_id, Id),
    sim_now(S),
    get_time(W),
    stored_term(Shown, Stored),
    nb_getval(tacnav_trace_blocks, Blocks),
    arg(1, Blocks, Next),
    (   Id < Next
    ->  arg(2, Blocks, Where)
    ;   next_block(Blocks, Where)
    ),
    (   Where == main
    ->  assertz(trace_open(Id, Parent, Name, Stored, S, W))
    ;   Where == 0
    ->  assertz(trace_open_0(Id, Parent, Name, Stored, S, W))
    ;   assertz(trace_open_1(Id, Parent, Name, Stored, S, W))
    ).

%   The global variable tacnav_trace_blocks holds
%   blocks(Next, Where, Start, PrevWhere, PrevStart, Block): the next id
%   that starts a block, where the nodes of the current block go (main,
%   0 or 1), its first id, the same for the block before, and the current
%   block's number (-1 for the first nodes).

initial_blocks(blocks(Next, main, 1, main, 1, -1)) :-
    trace_bounds_(First, _, _),
    Next is First + 1.

next_block(blocks(Start, Where0, Start0, _, _, Block0), Where) :-
    trace_bounds_(First, Last, _),
    Block is Block0 + 1,
    Where is Block mod 2,
    Next is Start + Last,
    nb_setval(tacnav_trace_blocks, blocks(Next, Where, Start, Where0, Start0, Block)),
    (   Block >= 2
    ->  new_block(Block, First, Last)
    ;   true
    ).

close_node(Id, Outcome, Shown, Reason) :-
    sim_now(S1),
    get_time(W1),
    nb_getval(tacnav_trace_blocks, blocks(_, Where0, Start, PrevWhere, PrevStart, _)),
    (   Id >= Start
    ->  Where = Where0
    ;   Id >= PrevStart
    ->  Where = PrevWhere
    ;   trace_open(Id, _, _, _, _, _)
    ->  Where = main                            % among the first, or an ancestor kept
    ;   Where = dropped
    ),
    (   Where == dropped
    ->  true
    ;   (   Outcome == success
        ->  stored_term(Shown, Args)
        ;   Args = ''
        ),
        stored_term(Reason, StoredReason),
        (   Where == main
        ->  assertz(trace_close(Id, Outcome, StoredReason, Args, S1, W1))
        ;   Where == 0
        ->  assertz(trace_close_0(Id, Outcome, StoredReason, Args, S1, W1))
        ;   assertz(trace_close_1(Id, Outcome, StoredReason, Args, S1, W1))
        )
    ).

%   new_block(+Block, +First, +Last)
%
%   Block starts: keep the ancestors of block Block-1's first node (the
%   oldest node kept from now on) found in block Block-2, forget the
%   ancestors kept before that are not, and empty Block-2's generation.
%   trace_ancestors(Kept, Stop) lists the ancestors kept (ascending) and
%   what is above the shallowest: first(G), G a node among the first (or
%   0), or missing (ancestors dropped, trace_graft/1 says under which node
%   the kept nodes whose parent is missing are shown).

new_block(Block, First, Last) :-
    Old is Block mod 2,
    New is 1 - Old,
    OldStart is First + (Block - 2) * Last + 1,
    L0 is OldStart + Last,
    (   retract(trace_ancestors(Before, Stop0))
    ->  true
    ;   Before = [],
        Stop0 = missing
    ),
    (   gen_open(New, L0, P0, _, _, _, _)
    ->  chain(P0, First, OldStart, Old, Before, Stop0, Chain, Stop)
    ;   Chain = [],
        Stop = missing
    ),
    trace_bounds_(_, _, Max),
    length(Chain, Len),
    (   Len > Max
    ->  length(Keep, Max),
        append(Keep, _, Chain),
        Cut = true,
        Stop1 = missing
    ;   Keep = Chain,
        Cut = false,
        Stop1 = Stop
    ),
    pairs_keys(Keep, KeepIds),
    sort(KeepIds, Kept),
    ord_subtract(Before, Kept, Forget),
    maplist(forget_node, Forget),
    reverse(Keep, Oldest),
    forall(member(A-old, Oldest), copy_node(Old, A)),
    assertz(trace_ancestors(Kept, Stop1)),
    (   Cut == true,
        Stop = first(G)
    ->  retractall(trace_graft(_)),
        assertz(trace_graft(G))
    ;   Cut == false,
        Stop = first(_)
    ->  retractall(trace_graft(_))              % no ancestor of a kept node is missing
    ;   true
    ),
    empty_gen(Old).

%   chain(+P, +First, +OldStart, +Old, +Before, +Stop0, -Chain, -Stop)
%
%   The ancestors P, parent of P, ... with an id above First, nearest
%   first, as Id-old (in generation Old, from OldStart on) or Id-kept (an
%   ancestor kept before, of Before; above the first of them, the chain
%   goes on as Before does, up to Stop0); Stop is first(G) when the chain
%   reaches G, a node among the first (or 0), or missing when it reaches
%   an ancestor dropped before.

chain(P, First, _, _, _, _, [], first(P)) :-
    P =< First,
    !.
chain(P, First, OldStart, Old, Before, Stop0, [P-old|Cs], Stop) :-
    P >= OldStart,
    gen_open(Old, P, PP, _, _, _, _),
    !,
    chain(PP, First, OldStart, Old, Before, Stop0, Cs, Stop).
chain(P, _, _, _, Before, Stop0, Chain, Stop0) :-
    memberchk(P, Before),
    !,
    findall(A-kept, ( member(A, Before), A =< P ), Up),
    reverse(Up, Chain).
chain(_, _, _, _, _, _, [], missing).

copy_node(Gen, Id) :-
    gen_open(Gen, Id, P, N, St, S, W),
    assertz(trace_open(Id, P, N, St, S, W)),
    (   gen_close(Gen, Id, O, R, A, S1, W1)
    ->  assertz(trace_close(Id, O, R, A, S1, W1))
    ;   true
    ).

forget_node(Id) :-
    retractall(trace_open(Id, _, _, _, _, _)),
    retractall(trace_close(Id, _, _, _, _, _)).

gen_open(0, Id, P, N, St, S, W) :-
    trace_open_0(Id, P, N, St, S, W).
gen_open(1, Id, P, N, St, S, W) :-
    trace_open_1(Id, P, N, St, S, W).

gen_close(0, Id, O, R, A, S, W) :-
    trace_close_0(Id, O, R, A, S, W).
gen_close(1, Id, O, R, A, S, W) :-
    trace_close_1(Id, O, R, A, S, W).

empty_gen(0) :-
    retractall(trace_open_0(_, _, _, _, _, _)),
    retractall(trace_close_0(_, _, _, _, _, _)).
empty_gen(1) :-
    retractall(trace_open_1(_, _, _, _, _, _)),
    retractall(trace_close_1(_, _, _, _, _, _)).

%   node_fact(?Id, ?Parent, ?Name, ?Shown, ?S0, ?W0, -Where)
%
%   The start facts of the kept nodes, in id order: Where is main (the
%   first nodes and the ancestors kept), 0 or 1 (a generation).

node_fact(Id, P, N, St, S, W, Where) :-
    nonvar(Id),
    !,
    (   trace_open(Id, P, N, St, S, W)
    ->  Where = main
    ;   trace_open_0(Id, P, N, St, S, W)
    ->  Where = 0
    ;   trace_open_1(Id, P, N, St, S, W),
        Where = 1
    ).
node_fact(Id, P, N, St, S, W, Where) :-
    findall(f(Id, P, N, St, S, W, Where),
            ( member(Where, [main, 0, 1]),
              where_open(Where, Id, P, N, St, S, W)
            ),
            Facts0),
    sort(1, @<, Facts0, Facts),         % in id order, each once (a limit may interrupt new_block/3)
    member(f(Id, P, N, St, S, W, Where), Facts).

where_open(main, Id, P, N, St, S, W) :-
    trace_open(Id, P, N, St, S, W).
where_open(0, Id, P, N, St, S, W) :-
    trace_open_0(Id, P, N, St, S, W).
where_open(1, Id, P, N, St, S, W) :-
    trace_open_1(Id, P, N, St, S, W).

close_fact(main, Id, O, R, A, S, W) :-
    trace_close(Id, O, R, A, S, W).
close_fact(Gen, Id, O, R, A, S, W) :-
    integer(Gen),
    gen_close(Gen, Id, O, R, A, S, W).

%!  trace_node(?Id, ?Parent, ?Name, ?Args, ?Outcome, ?Reason,
%!             ?SimStart, ?SimEnd, ?WallStart, ?WallEnd) is nondet.
%
%   The kept nodes of the execution trace (see trace_bounds/3), in the
%   order they started.  Args is the text of the goal's arguments (with
%   the bindings of a success, shortened); Outcome is `running` (not
%   finished: a run interrupted by a limit closes its nodes as `error`),
%   `success`, `failure` or `error`; Reason is `none` for a success, the
%   failure reason term or the error term (a large one cut down, with
%   `...` in place of what was left out).

trace_node(Id, Parent, Name, Args, Outcome, Reason, S0, S1, W0, W1) :-
    node_fact(Id, Parent, Name, Shown0, S0, W0, Where),
    (   close_fact(Where, Id, Outcome0, Reason0, Shown1, S10, W10)
    ->  Outcome = Outcome0, Reason = Reason0, S1 = S10, W1 = W10,
        (   Shown1 == ''
        ->  Shown = Shown0
        ;   Shown = Shown1
        )
    ;   Outcome = running, Reason = none, S1 = S0, W1 = W0, Shown = Shown0
    ),
    args_text(Shown, Args).

%!  trace_elided(-Count) is det.
%
%   How many nodes of the trace were dropped (see trace_bounds/3).

trace_elided(Count) :-
    aggregate_all(count, node_fact(_, _, _, _, _, _, _), Kept),
    (   Kept =:= 0
    ->  Count = 0
    ;   aggregate_all(max(Id), node_fact(Id, _, _, _, _, _, _), Last),
        Count is Last - Kept                    % the last node is always kept
    ).

%!  trace_reset is det.
%
%   Forget the execution trace; the next node gets id 1.

trace_reset :-
    retractall(trace_open(_,_,_,_,_,_)),
    retractall(trace_close(_,_,_,_,_,_)),
    empty_gen(0),
    empty_gen(1),
    retractall(trace_ancestors(_, _)),
    retractall(trace_graft(_)),
    nb_setval(tacnav_trace_id, 0),
    initial_blocks(Blocks),
    nb_setval(tacnav_trace_blocks, Blocks),
    nb_setval(tacnav_current, 0),
    nb_setval(tacnav_failure, none).

%!  trace_record(?Id, ?Parent, ?Name, -Args, ?Outcome, -Reason,
%!               ?SimStart, ?SimEnd, ?WallStart, ?WallEnd) is nondet.
%
%   A kept trace node with its reason as text (empty for none), in id
%   order.  Parent is the node's parent, or, when that parent was dropped
%   (a recursion deeper than the ancestors kept, see trace_bounds/3), its
%   deepest ancestor among the first nodes: the kept nodes always form a
%   tree.

trace_record(Id, Parent, Name, Args, Outcome, ReasonText, S0, S1, W0, W1) :-
    trace_node(Id, Parent0, Name, Args, Outcome, Reason, S0, S1, W0, W1),
    kept_parent(Parent0, Parent),
    (   Reason == none
    ->  ReasonText = ""
    ;   term_short_text(Reason, ReasonText)
    ).

kept_parent(P0, P) :-
    (   P0 =:= 0
    ->  P = 0
    ;   node_fact(P0, _, _, _, _, _, _)
    ->  P = P0
    ;   trace_graft(G)
    ->  P = G
    ;   P = P0
    ).

%   stored_term(+Term, -Stored)
%
%   Term as the trace stores it: itself when it is small and acyclic,
%   else cut down by bounded_term/2.

stored_term(T, S) :-
    (   atom(T)
    ->  S = T
    ;   small_term(T)
    ->  S = T
    ;   bounded_term(T, S)
    ).

:- if(current_predicate(system:'$term_size'/3)).
small_term(T) :-
    '$term_size'(T, 1000, _),           % fails past 1000 cells: never walks a big term
    acyclic_term(T).
:- else.
small_term(_) :-
    fail.
:- endif.

%   bounded_term(+Term, -Bounded)
%
%   A copy of Term cut to a bounded size, in time bounded by that size
%   (whatever the size of Term): at most 25 levels deep, 50 elements of
%   a list, 50 arguments of a compound, 300 characters of an atom or a
%   string, 2000 subterms in all; what is left out is the atom `...`
%   (written so, unquoted).  Integers of more than 256 bits become an
%   atom '<N-bit integer>'.  Variables are shared with Term.  Cyclic
%   terms are fine.

bounded_term(T, B) :-
    bounded_(T, 25, B, 2000, _).

bounded_(T, _, B, N0, N) :-
    var(T),
    !,
    B = T,
    N = N0.
bounded_(_, D, B, N0, N) :-
    (   D =< 0
    ;   N0 =< 0
    ),
    !,
    B = '...',
    N = N0.
bounded_(T, D, B, N0, N) :-
    N1 is N0 - 1,
    (   atomic(T)
    ->  bounded_atomic(T, B),
        N = N1
    ;   T = [_|_]
    ->  bounded_list(T, 50, D, B, N1, N)
    ;   is_dict(T)
    ->  (   small_term(T)
        ->  B = T
        ;   B = '_{...}'
        ),
        N = N1
    ;   compound_name_arity(T, Name, Arity),
        (   Arity > 50
        ->  K = 50,
            Arity1 = 51
        ;   K = Arity,
            Arity1 = Arity
        ),
        compound_name_arity(B, Name, Arity1),
        D1 is D - 1,
        bounded_args(1, K, T, B, D1, N1, N),
        (   Arity1 > K
        ->  arg(Arity1, B, '...')
        ;   true
        )
    ).

bounded_args(I, K, _, _, _, N0, N) :-
    I > K,
    !,
    N = N0.
bounded_args(I, K, T, B, D, N0, N) :-
    arg(I, T, A),
    arg(I, B, BA),
    bounded_(A, D, BA, N0, N1),
    I1 is I + 1,
    bounded_args(I1, K, T, B, D, N1, N).

bounded_list(L, _, _, B, N0, N) :-
    var(L),
    !,
    B = L,
    N = N0.
bounded_list([], _, _, B, N0, N) :-
    !,
    B = [],
    N = N0.
bounded_list([H|T], K, D, B, N0, N) :-
    !,
    (   (   K =< 0
        ;   N0 =< 0
        )
    ->  B = '...',
        N = N0
    ;   B = [BH|BT],
        D1 is D - 1,
        bounded_(H, D1, BH, N0, N1),
        K1 is K - 1,
        bounded_list(T, K1, D, BT, N1, N)
    ).
bounded_list(T, _, D, B, N0, N) :-              % a partial list's tail
    bounded_(T, D, B, N0, N).

bounded_atomic(T, B) :-
    (   atom(T),
        atom_length(T, Len),
        Len > 300
    ->  sub_atom(T, 0, 300, _, A0),
        atom_concat(A0, '...', B)
    ;   string(T),
        string_length(T, Len),
        Len > 300
    ->  sub_string(T, 0, 300, _, S0),
        string_concat(S0, "...", B)
    ;   integer(T),
        T =\= 0,
        Bits is msb(abs(T)) + 1,
        Bits > 256
    ->  format(atom(B), '<~D-bit integer>', [Bits])
    ;   rational(T, Num, Den),
        Den > 1,
        msb(abs(Num)) + msb(Den) > 256
    ->  B = '<large rational>'
    ;   B = T
    ).

%   args_text(+Shown, -Text)
%
%   The arguments of a traced goal as shortened text ('' for none).

args_text(Shown, Text) :-
    (   compound(Shown)
    ->  bounded_term(Shown, Bounded),
        compound_name_arguments(Bounded, _, Args),
        (   Args == []
        ->  Text = ""
        ;   Plain =.. [f|Args],
            plain_text(Plain, T0),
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

%   term_full_text(+Term, -Text)
%
%   Term as quoted text, cut by bounded_term/2 first.

term_full_text(Term, Full) :-
    bounded_term(Term, Bounded),
    plain_text(Bounded, Full).

plain_text(Term, Full) :-
    copy_term(Term, T),
    numbervars(T, 0, _, [singletons(true)]),
    format(string(Full), "~W", [T, [quoted(true), numbervars(true), max_depth(25), spacing(next_argument)]]).

shorten(Full, Text) :-
    shorten(120, Full, Text).

shorten(Max, Full, Text) :-
    string_length(Full, Len),
    (   Len =< Max
    ->  Text = Full
    ;   Keep is Max - 3,
        sub_string(Full, 0, Keep, _, Head),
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
aborted_outcome(cap(Cap), error, tacnav_cap(Cap)).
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

%!  message_line(+Term, -Text) is det.
%
%   The message print_message/2 shows for Term, as one line of at most
%   500 characters.  Term is cut down by bounded_term/2 first, so that a
%   huge term (a culprit of ten million elements, a deeply nested one)
%   costs little time and memory.

message_line(Term0, Text) :-
    bounded_term(Term0, Term1),
    copy_term(Term1, Term),
    numbervars(Term, 0, _, [singletons(true)]),
    (   catch('$messages':translate_message(Term, Lines, []), _, fail)
    ->  true
    ;   Lines = ['~q'-[Term]]
    ),
    with_output_to(string(S0), print_message_lines(current_output, '', Lines)),
    split_string(S0, "\n", " \t", Parts0),
    exclude(==(""), Parts0, Parts),
    atomic_list_concat(Parts, ' ', A),
    atom_string(A, Text0),
    shorten(500, Text0, Text).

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
%
%     - sandbox(Bool): load with library(sandbox) into a module of our
%       own choosing and vet each entry point with safe_goal/1 (below);
%     - module(M): the module a module-less file is loaded into, for a
%       trusted file only (default `user`); a sandboxed file has its own;
%     - exclusive(Bool) (default `false`): `true` first unloads the
%       strategy files loaded before into the same module (for a
%       sandboxed file: every sandboxed strategy), so that no predicate of
%       an earlier strategy lingers.
%
%   Entries is a list of `entry(Name/Arity, Doc, Line)`; Problems a list
%   of `problem(Kind, File, Line, Text)`, Kind `error` or `warning`, in
%   file order: messages printed while loading (syntax errors, refused
%   directives, ...), declared entry points that are not defined, calls to
%   undefined predicates, sandbox refusals.  The file is fine if Problems
%   holds no error.
%
%   *Sandboxed files* are loaded as SWI-Prolog's pengines load untrusted
%   code: into a module the loader creates fresh (`tacnav_sandbox`, or
%   `tacnav_sandbox_N` while earlier sandboxed strategies are still
%   loaded), never into a module the file names, and every term of the
%   file is vetted where it would land, before it is stored or run (see
%   sandbox_term_refusal/3):
%
%     - a module/2 (or module/3) declaration that names an existing
%       module (system, user, a library module, tacnav, tactics, prolog,
%       sandbox, ...) is refused; one that names a new module is ignored
%       (the file is loaded into the fresh module; the operators of its
%       export list are declared there, the rest of the list means
%       nothing);
%     - a clause whose head is qualified with any other module, at any
%       depth (`tacnav:sim_time(_) :- ...`, `M:tacnav:p :- ...`, SSU
%       `=>` and DCG `-->` rules alike), is refused;
%     - a declaration (dynamic, multifile, discontiguous, table,
%       meta_predicate, ...) of a predicate of another module is refused;
%     - term_expansion/2,4 and goal_expansion/2,4 are refused, whether as
%       clauses or as directives that mention them: they would rewrite the
%       file after it has been vetted;
%     - expects_dialect/1 (other than `swi`) is refused: it loads a
%       dialect library from inside the sandbox;
%     - the condition of `:- if(G)` and `:- elif(G)` must pass
%       safe_goal/1 (SWI-Prolog runs it before any term expansion);
%     - every other directive, initialization/1 goal and expansion is
%       vetted by library(sandbox) itself.
%
%   A clause of the file found outside the fresh module after loading
%   (which the checks above should make impossible) is an error too, and
%   the file is unloaded.  The sandboxed_load flag is restored however the
%   load ends.  A trusted file may be a module file, but may not declare
%   module `user` or `system` (a module-less file is loaded into user).

load_strategy(File0, Options, Entries, Problems) :-
    absolute_file_name(File0, File, [file_type(prolog), access(read), file_errors(fail)]),
    !,
    option(sandbox(SB), Options, false),
    option(exclusive(Excl), Options, false),
    (   SB == true
    ->  (   option(module(M0), Options)
        ->  domain_error(trusted_load_option, module(M0))
        ;   true
        ),
        (   Excl == true
        ->  unload_sandboxed_strategies
        ;   loaded_strategy(File, OldM),    % loaded before: its module may be reused
            sandbox_module(OldM)
        ->  retractall(loaded_strategy(File, _)),
            retractall(strategy_entry(File, _, _, _, _)),
            forget_file(File)
        ;   true
        ),
        fresh_sandbox_module(M)
    ;   option(module(M), Options, user),
        (   Excl == true
        ->  unload_other_strategies(File, M)
        ;   true
        )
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
    load_vetted(File, M, SB),
    findall(P, collected(P), LoadProblems1),
    (   SB == true
    ->  leak_problems(File, M, Leaks),
        append(LoadProblems1, Leaks, LoadProblems0)
    ;   LoadProblems0 = LoadProblems1
    ),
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

%   load_vetted(+File, +Module, +Sandboxed)
%
%   Load File into Module, collecting the messages printed meanwhile.  A
%   sandboxed load is vetted term by term (user:term_expansion/4 and
%   user:goal_expansion/2 below, while sandbox_loading(Module) holds) and
%   is given the option module(Module), so that SWI-Prolog itself ignores
%   any module header that got past the vetting.  The flag sandboxed_load
%   is restored even when an exception leaves load_files/2 (SWI-Prolog
%   9.0 leaves it set, which makes every later trusted load fail).

load_vetted(File, M, SB) :-
    current_prolog_flag(sandboxed_load, OldSB),
    (   SB == true
    ->  Opts = [sandboxed(true), if(true), module(M)]
    ;   Opts = [sandboxed(false), if(true)]
    ),
    setup_call_cleanup(
        ( asserta(collecting(File)),
          (   SB == true
          ->  asserta(sandbox_loading(M))
          ;   true
          )
        ),
        ( b_setval('$term', []),        % what prolog_load_context(term, _) reads
          catch(@(load_files(M:File, Opts), M), E, collect_exception(File, E))
        ),
        ( retractall(sandbox_loading(_)),
          retractall(collecting(File)),
          set_prolog_flag(sandboxed_load, OldSB)
        )).

unload_other_strategies(File, M) :-
    forall(( loaded_strategy(Other, M),
             Other \== File
           ),
           ( retractall(loaded_strategy(Other, M)),
             retractall(strategy_entry(Other, _, _, _, _)),
             forget_file(Other)
           )).

%   unload_sandboxed_strategies
%
%   Unload every strategy file loaded into a sandbox module, so that the
%   modules can be destroyed and made afresh.

unload_sandboxed_strategies :-
    forall(( loaded_strategy(Other, M),
             sandbox_module(M)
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

%   fresh_sandbox_module(-Module)
%
%   A module for a sandboxed file, that nothing else uses: the first of
%   tacnav_sandbox, tacnav_sandbox_2, ... that either does not exist or
%   is one we made before and that no loaded strategy uses any more (it
%   is destroyed and made again, so that nothing of an earlier file, no
%   clause, flag or operator, is left in it).  Reusing the name keeps the
%   messages that name the module the same from run to run.

fresh_sandbox_module(M) :-
    between(1, inf, I),
    sandbox_module_name(I, M),
    (   sandbox_module(M)
    ->  \+ loaded_strategy(_, M),
        destroy_sandbox_module(M)
    ;   \+ current_module(M)
    ),
    !,
    set_module(M:class(temporary)),     % so that it can be destroyed
    retractall(sandbox_module(M)),
    assertz(sandbox_module(M)).

sandbox_module_name(1, tacnav_sandbox) :- !.
sandbox_module_name(I, M) :-
    atom_concat(tacnav_sandbox_, I, M).

destroy_sandbox_module(M) :-
    forall(source_file_property(F, load_context(M, _, _)), forget_file(F)),
    (   current_module(M)
    ->  catch('$destroy_module'(M), _, fail)
    ;   true
    ),
    \+ current_module(M).

:- dynamic
    sandbox_module/1,                   % a module made for sandboxed files
    sandbox_loading/1.                  % a sandboxed load into it is under way

                 /*******************************
                 *   VETTING A SANDBOXED FILE   *
                 *******************************/

%   Every term of a sandboxed file passes through user:term_expansion/4
%   (the sandboxed module defines no expansion of its own, see below, and
%   no other module defines user:term_expansion/4), before it is stored
%   as a clause or run as a directive.  A refused term is replaced by
%   nothing and an error is printed, which load_strategy/4 collects with
%   the term's file:line.  The condition of :- if/elif is run by
%   SWI-Prolog before term expansion, but after goal expansion: it is
%   vetted by user:goal_expansion/2.

:- multifile user:term_expansion/4, user:goal_expansion/2.

user:term_expansion(Term, Pos, Expanded, Pos) :-
    nonvar(Term),
    collecting(_),
    \+ system_source,
    prolog_load_context(module, M),
    (   sandbox_loading(M)
    ->  sandbox_expansion(Term, M, Expanded)
    ;   trusted_expansion(Term, Expanded)
    ).

sandbox_expansion(Term, M, []) :-
    sandbox_term_refusal(Term, M, Why),
    !,
    print_message(error, tacnav_sandbox(Why)).
sandbox_expansion((:- Header), _, Ops) :-
    module_header(Header, _, Public),   % naming a new module: ignored
    header_ops(Public, Ops).

trusted_expansion((:- Header), []) :-
    module_header(Header, Name, _),
    reserved_module(Name),
    print_message(error, tacnav_sandbox(reserved_module(Name))).

user:goal_expansion(G, _) :-
    prolog_load_context(module, M),
    sandbox_loading(M),
    \+ system_source,
    \+ inside_a_term,                   % the condition of :- if or :- elif
    catch(safe_goal(M:G), E, true),
    nonvar(E),
    message_line(E, Text),
    throw(tacnav_sandbox(condition(G, Text))).

%   system_source
%
%   The term being read comes from a file of SWI-Prolog's own (a library
%   loaded or autoloaded meanwhile, whose header is read in the load
%   context of the file that needs it): not the strategy's.

system_source :-
    source_location(File, _),
    current_prolog_flag(home, Home),
    atom_concat(Home, '/', Prefix),
    sub_atom(File, 0, _, _, Prefix).

inside_a_term :-
    prolog_load_context(term, T),
    T \== [].

module_header(module(Name, Public), Name, Public).
module_header(module(Name, Public, _), Name, Public).

reserved_module(user).
reserved_module(system).

header_ops(Public, Ops) :-
    (   is_list(Public)
    ->  findall((:- op(P, T, N)), member(op(P, T, N), Public), Ops)
    ;   Ops = []
    ).

%!  sandbox_term_refusal(+Term, +Module, -Why) is semidet.
%
%   Why Term, read from a sandboxed file being loaded into Module, is
%   refused (see load_strategy/4); fails if the term may go on to
%   library(sandbox)'s own checks.

sandbox_term_refusal(List, M, Why) :-
    is_list(List),
    !,
    member(T, List),
    nonvar(T),
    sandbox_term_refusal(T, M, Why),
    !.
sandbox_term_refusal((:- D), M, Why) :-
    !,
    directive_refusal(D, M, Why),
    !.
sandbox_term_refusal((?- D), M, Why) :-
    !,
    directive_refusal(D, M, Why),
    !.
sandbox_term_refusal(Clause, M, Why) :-
    clause_refusal(Clause, M, Why),
    !.

directive_refusal(D, _, _) :-
    var(D),
    !,
    fail.
directive_refusal(D, M, Why) :-
    strip_qualifiers(D, Qs, Core),
    nonvar(Core),
    (   module_header(Core, Name, _)
    ->  (   Qs \== []
        ->  Why = module_declaration(Core)
        ;   existing_module(Name, Why)
        )
    ;   Core = expects_dialect(Dialect)
    ->  Dialect \== swi,
        Why = dialect(Dialect)
    ;   mentions_expansion(D, PI)
    ->  Why = expansion_directive(PI)
    ;   compound(Core),
        compound_name_arity(Core, Attr, Arity),
        predicate_attribute(Attr),
        Arity =< 2,
        sub_term(Sub, D),
        nonvar(Sub),
        Sub = Q:What,
        Q \== M
    ->  Why = declaration_elsewhere(Attr, Q:What)
    ).

%   existing_module(+Name, -Why) is semidet.
%
%   A sandboxed file's module declaration names a module that exists (or
%   a library module): refused.

existing_module(Name, Why) :-
    (   \+ atom(Name)
    ->  Why = module_name(Name)
    ;   current_module(Name)
    ->  Why = existing_module(Name)
    ;   absolute_file_name(library(Name), _,
                           [file_type(prolog), access(read), file_errors(fail)])
    ->  Why = existing_module(Name)
    ).

predicate_attribute(dynamic).
predicate_attribute(multifile).
predicate_attribute(discontiguous).
predicate_attribute(public).
predicate_attribute(meta_predicate).
predicate_attribute(table).
predicate_attribute(thread_local).
predicate_attribute(volatile).
predicate_attribute(non_terminal).
predicate_attribute(module_transparent).
predicate_attribute(det).
predicate_attribute(noprofile).

clause_refusal(C, _, _) :-
    var(C),
    !,
    fail.
clause_refusal(Q:C, M, Why) :-
    !,
    (   Q == M
    ->  clause_refusal(C, M, Why)
    ;   clause_head(C, H, Extra),
        head_pi(H, Extra, PI),
        landing_module(H, Q, To),
        Why = clause_elsewhere(To, PI)
    ).
clause_refusal(C, M, Why) :-
    clause_head(C, H, Extra),
    head_refusal(H, Extra, M, Why).

%   clause_head(+Clause, -Head, -Extra)
%
%   The head of a clause, a DCG rule (Extra = 2, with its pushback list
%   dropped) or an SSU rule (with its guard dropped).

clause_head((H0 :- _), H, 0) :- !, H = H0.
clause_head((H0 --> _), H, 2) :- !, first_of_pair(H0, H).
clause_head((H0 => _), H, 0) :- !, first_of_pair(H0, H).
clause_head('?=>'(H0, _), H, 0) :- !, H = H0.
clause_head(H, H, 0).

first_of_pair(H0, H) :-
    (   nonvar(H0),
        H0 = (H1, _)
    ->  H = H1
    ;   H = H0
    ).

head_refusal(H, _, _, _) :-
    var(H),
    !,
    fail.
head_refusal(Q:H, Extra, M, Why) :-
    !,
    (   Q == M
    ->  head_refusal(H, Extra, M, Why)
    ;   head_pi(H, Extra, PI),
        landing_module(H, Q, To),
        Why = clause_elsewhere(To, PI)
    ).
head_refusal(H, Extra, _, expansion_rule(Name/Arity)) :-
    callable(H),
    functor(H, Name, A0),
    Arity is A0 + Extra,
    expansion_hook(Name/Arity).

%   landing_module(+Head, +Outer, -Module)
%
%   The module a clause for Head, qualified with Outer, would be added
%   to: its innermost qualifier.

landing_module(H, Q, To) :-
    (   nonvar(H),
        H = Q1:H1
    ->  landing_module(H1, Q1, To)
    ;   To = Q
    ).

expansion_hook(term_expansion/2).
expansion_hook(term_expansion/4).
expansion_hook(goal_expansion/2).
expansion_hook(goal_expansion/4).

head_pi(H, _, '_') :-
    var(H),
    !.
head_pi(_:H, Extra, PI) :-
    !,
    head_pi(H, Extra, PI).
head_pi(H, Extra, Name/Arity) :-
    callable(H),
    !,
    functor(H, Name, A0),
    Arity is A0 + Extra.
head_pi(H, _, H).

strip_qualifiers(T, [], T) :-
    var(T),
    !.
strip_qualifiers(Q:T, [Q|Qs], Core) :-
    !,
    strip_qualifiers(T, Qs, Core).
strip_qualifiers(T, [], T).

mentions_expansion(D, Name) :-
    sub_term(S, D),
    nonvar(S),
    (   atom(S)
    ->  Name = S
    ;   compound(S),
        compound_name_arity(S, Name, _)
    ),
    memberchk(Name, [term_expansion, goal_expansion]),
    !.

%   leak_problems(+File, +Module, -Problems)
%
%   Clauses of File outside Module after a sandboxed load: an error each
%   (the term checks above should make this impossible); if there is one,
%   File is unloaded, which takes its clauses away wherever they are.

leak_problems(File, M, Problems) :-
    findall(problem(error, File, Line, Text),
            ( source_file(Q:H, File),
              Q \== M,
              \+ predicate_property(Q:H, imported_from(_)),
              \+ loader_record(Q:H),
              nth_clause(Q:H, _, Ref),
              clause_property(Ref, file(File)),
              ( clause_property(Ref, line_count(Line)) -> true ; Line = 0 ),
              functor(H, Name, Arity),
              format(string(Text), "sandbox refuses a clause for ~q: ~w",
                     [Q:Name/Arity, "a sandboxed strategy may only define predicates of its own module"])
            ),
            Problems0),
    sort(Problems0, Problems),
    (   Problems == []
    ->  true
    ;   forget_file(File)
    ).

loader_record(system:H) :-             % e.g. '$load_context_module'/3, '$init_goal'/3
    functor(H, Name, _),
    sub_atom(Name, 0, _, _, $).

:- multifile prolog:message//1.

prolog:message(tacnav_sandbox(Why)) -->
    sandbox_why(Why).

sandbox_why(existing_module(Name)) -->
    [ 'sandbox refuses the module declaration: module ~q exists; '-[Name],
      'a sandboxed strategy is loaded into a fresh module of its own'-[] ].
sandbox_why(module_name(Name)) -->
    [ 'sandbox refuses the module declaration: ~q is not a module name'-[Name] ].
sandbox_why(module_declaration(D)) -->
    [ 'sandbox refuses the directive ~q: '-[D],
      'a sandboxed strategy is loaded into a fresh module of its own'-[] ].
sandbox_why(reserved_module(Name)) -->
    [ 'a strategy file cannot declare module ~q: '-[Name],
      'a module-less file is loaded into user (remove the module/2 declaration)'-[] ].
sandbox_why(clause_elsewhere(Q, PI)) -->
    [ 'sandbox refuses a clause for ~q: '-[Q:PI],
      'a sandboxed strategy may only define predicates of its own module'-[] ].
sandbox_why(declaration_elsewhere(Attr, What)) -->
    [ 'sandbox refuses ~w ~q: '-[Attr, What],
      'a sandboxed strategy may only declare predicates of its own module'-[] ].
sandbox_why(expansion_rule(PI)) -->
    [ 'sandbox refuses a clause for ~q: '-[PI],
      'a sandboxed strategy cannot define expansion rules (they would rewrite code after it is vetted)'-[] ].
sandbox_why(expansion_directive(Name)) -->
    [ 'sandbox refuses a directive about ~q: '-[Name],
      'a sandboxed strategy cannot define expansion rules (they would rewrite code after it is vetted)'-[] ].
sandbox_why(condition(G, Text)) -->
    [ 'sandbox refuses the condition ~q: ~w'-[G, Text] ].
sandbox_why(dialect(D)) -->
    [ 'sandbox refuses expects_dialect(~q): it would load a dialect library'-[D] ].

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
    (   E = error(_, file(F, L, _, _)),
        atom(F),
        integer(L)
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

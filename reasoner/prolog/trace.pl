:- module(tactic_trace,
          [ trace_reset/0,
            trace_node/10,              % ?Id, ?Parent, ?Name, ?Args, ?Outcome, ?Reason,
                                        % ?SimStart, ?SimEnd, ?WallStart, ?WallEnd
            trace_record/10,            % same, with Args and Reason as text
            trace_elided/1,             % -Count
            trace_bounds/3,             % ?First, ?Last, ?Ancestors
            set_trace_bounds/3,         % +First, +Last, +Ancestors
            open_node/4,                % +Parent, +Name, +Shown, -Id
            close_node/4,               % +Id, +Outcome, +Shown, +Reason
            sim_now/1,                  % -Seconds
            bounded_term/2,             % +Term, -Bounded
            term_short_text/2,          % +Term, -Text
            term_full_text/2,           % +Term, -Text
            message_line/2              % +MessageTerm, -Text
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(aggregate)).
:- use_module(library(error)).

/** <module> The execution trace of tactic applications, and terms as bounded text

Every tactic application (see tactic_runs:run_node/4) opens a trace node
when it starts and closes it when it ends, so that the order of the facts
is the order of the starts and an interrupted run keeps what ran.  A node
holds its id, its parent's id (0 for a root), the tactic's name, its
arguments, its outcome (`running`, `success`, `failure`, `error`), its
reason, and its simulated and wall-clock start and end times.  The
simulated clock is the hook `tacnav:sim_time/1` (sim_now/1; 0.0 when it is
not defined).

The trace is bounded (trace_bounds/3): a long run keeps the first nodes,
the last ones and their ancestors, and counts the others (trace_elided/1).
Arguments and reasons are stored as terms cut to a bounded size
(bounded_term/2) and written as text only when the trace is read
(trace_record/10, term_short_text/2); message_line/2 renders any message
term as one bounded line.
*/

:- dynamic
    trace_open/6,
    trace_close/6.

%!  sim_time(-Seconds) is semidet.
%
%   Hook: the simulated clock; the first solution counts.  The engine
%   defines it once (primitives.pl: the context's clock, query_time/1);
%   the plunit tests define their own (tests/prolog/scripted.pl).

:- multifile tacnav:sim_time/1.
:- dynamic tacnav:sim_time/1.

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
    ),
    (   nb_current(tacnav_trace_watch, true)
    ->  watch_open(Id, Parent, Name, Stored, S)
    ;   true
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
    ),
    (   nb_current(tacnav_trace_watch, true)
    ->  watch_close(Id, Outcome, Shown, Reason, S1)
    ;   true
    ).

%   watch_open(+Id, +Parent, +Name, +Stored, +SimStart)
%   watch_close(+Id, +Outcome, +Shown, +Reason, +SimEnd)
%
%   While the global variable tacnav_trace_watch is `true` (a live view of
%   the run), every node is told to the hook tacnav:trace_watch/1 as it
%   opens, [open, Id, Parent, Name, ArgsText, SimStart], and as it closes,
%   [close, Id, Outcome, ArgsText, ReasonText, SimEnd] (texts as in
%   trace_record/10).  An error of the hook is ignored: watching never
%   changes the run.

:- multifile tacnav:trace_watch/1.
:- dynamic tacnav:trace_watch/1.

watch_open(Id, Parent, Name, Stored, S) :-
    args_text(Stored, Args),
    watch([open, Id, Parent, Name, Args, S]).

watch_close(Id, Outcome, Shown, Reason, S1) :-
    (   Outcome == success
    ->  args_text(Shown, Args)
    ;   Args = ""
    ),
    (   Reason == none
    ->  ReasonText = ""
    ;   term_short_text(Reason, ReasonText)
    ),
    watch([close, Id, Outcome, Args, ReasonText, S1]).

watch(Event) :-
    catch(ignore(tacnav:trace_watch(Event)), error(_, _), true).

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

                 /*******************************
                 *          THE CLOCK           *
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

                 /*******************************
                 *       TERMS AS TEXT          *
                 *******************************/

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

%!  term_full_text(+Term, -Text) is det.
%
%   Term as quoted text, cut by bounded_term/2 first (not to a number of
%   characters: a run's whole failure reason).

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

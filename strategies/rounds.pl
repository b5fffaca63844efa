/*  Rounds: visit every stop, in the order that costs least.

    The scenario's goal is a list of stops (nodes or objects) in no
    particular order.  From where the robot is, the Held-Karp planner
    (shortest_unord_constrained_path/4: the shortest walk through every
    stop's node, in any order, to the end) says which stop comes first;
    the robot goes there (reach_stop/1: the leg ends inside the stop's
    area), and the order of the rest is planned again from there, so that
    after a failure the rounds go on in the order that is cheapest from
    where the robot is then.  A stop that cannot be reached is skipped.
    Then the robot goes to the end: navigate_to/1 comes back to where it
    started, navigate_to/2 goes to End (a scenario's args: [End]).  The
    rounds fail with skipped_stops(Skipped) when a stop was skipped.
*/

:- strategy(navigate_to/1, "Visit the stops in the cheapest order (Held-Karp), then come back to the start.").
:- strategy(navigate_to/2, "Visit the stops in the cheapest order (Held-Karp) on the way to End.").

navigate_to(Stops) :-
    query_position(Start),
    navigate_to(Stops, Start).

navigate_to(Stops, End) :-
    must_be(list, Stops),
    length(Stops, N),
    say("rounds of ~d stops: ~w, then ~w", [N, Stops, End]),
    rounds(Stops, End, Skipped),
    (   tactic(reach_stop(End))
    ->  true
    ;   say("the end ~w cannot be reached", [End])
    ),
    (   Skipped == []
    ->  say("rounds done: every stop reached")
    ;   say("rounds done: skipped ~w", [Skipped]),
        tactic_fail(skipped_stops(Skipped))
    ).

%   rounds(+Left, +End, -Skipped)
%
%   Visit the stops Left, the cheapest first each time.

rounds([], _, []) :- !.
rounds(Left, End, Skipped) :-
    next_stop(Left, End, Next),
    selectchk(Next, Left, Rest),
    visit_stops([Next], Skipped1),
    append(Skipped1, Skipped2, Skipped),
    rounds(Rest, End, Skipped2).

%   next_stop(+Left, +End, -Next)
%
%   The stop of Left whose node the shortest walk from here through every
%   stop to End reaches first; the first of Left if there is no such walk
%   (a stop cannot be reached: reach_stop/1 will say which).

next_stop(Left, End, Next) :-
    query_position(Here),
    maplist(resolve_goal, Left, Nodes),
    resolve_goal(End, EndNode),
    (   shortest_unord_constrained_path(Here, EndNode, Nodes, Walk)
    ->  findall(I-S, ( nth0(K, Left, S), nth0(J, Nodes, Node), J == K,
                       once(nth0(I, Walk, Node)) ), Keyed),
        keysort(Keyed, [_-Next|_])
    ;   Left = [Next|_]
    ).

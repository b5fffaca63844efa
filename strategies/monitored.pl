/*  monitored.pl -- monitoring navigation (paper, section 4).

    The navigation level may be unable to guarantee that the robot follows the
    path, or to notice that it has lost its track (a "dumb" level).  Rather
    than giving it the whole path at once, this strategy splits the path into
    straight pieces (rectify_path/2), navigates piece by piece and queries the
    position after each: when the robot is not where the piece ends, it
    replans from where it is.  Each piece starts at a turn, so the robot is
    told where to turn instead of having to recognise the crossing itself.
*/

:- strategy(navigate_to/1, "Navigate the shortest path in straight pieces, checking the position after each.").

%!  max_pieces(-N) is det.
%   Navigations allowed before the strategy gives up.
max_pieces(20).

%!  navigate_to(+Goal) is semidet.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    monitor(Target, 0).

%!  monitor(+Target, +Done) is semidet.
%   Done is the number of pieces navigated so far.
monitor(Target, _) :-
    query_position(Target), !.
monitor(_, Done) :-
    max_pieces(Max),
    Done >= Max, !,
    tactic_fail(gave_up(Done)).
monitor(Target, Done) :-
    query_position(Here)
    then plan_or_fail(shortest_path, Here, Target, Path)
    then rectify_path(Path, Pieces)
    then pieces(Pieces, Done, Done1)
    then monitor(Target, Done1).

%!  pieces(+Pieces, +Done0, -Done) is semidet.
%   Navigate the pieces in order; stop at the first one that does not end
%   where it should (the caller replans from there).
pieces([], Done, Done).
pieces([Piece|Pieces], Done0, Done) :-
    last(Piece, End),
    Done1 is Done0 + 1,
    start_navigation(Piece)
    then wait_navigation(_)
    then query_position(Where),
    (   Where == End
    ->  pieces(Pieces, Done1, Done)
    ;   handle_failure,                 % off track or stopped short: the caller replans
        Done = Done1
    ).

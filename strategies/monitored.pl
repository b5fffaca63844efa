/*  monitored.pl -- monitoring navigation (paper, section 4).

    The navigation level may be unable to guarantee that the robot follows the
    path, or to notice that it has lost its track (a "dumb" level).  Rather
    than giving it the whole path at once, this strategy splits the path into
    straight pieces (rectify_path/2), navigates piece by piece and queries the
    position after each: when the robot is not where the piece ends, it
    replans from where it is (at most max_plans/1 plans).  Each piece starts
    at a turn, so the robot is told where to turn instead of having to
    recognise the crossing itself.
*/

:- strategy(navigate_to/1, "Navigate the shortest path in straight pieces, checking the position after each.").

%!  max_plans(-N) is det.
%   Plans (rounds) allowed before the strategy gives up: more than
%   max_rounds/1, since a dumb level or missed landmarks send the robot
%   off its path often, and each time it replans.
max_plans(12).

%!  navigate_to(+Goal) is semidet.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    max_plans(Max),
    rounds_to(monitor, Target, Max).

%!  monitor(+Target) is semidet.
%   One round (rounds_to/2): plan from where the robot is, navigate the pieces
%   while each ends where it should; then another round checks where the
%   robot is (and replans from there if it is not in the target).
monitor(Target) :-
    query_position(Here)
    then plan_or_fail(shortest_path, Here, Target, Path)
    then rectify_path(Path, Pieces)
    then pieces(Pieces)
    then tactic_fail(again).

%!  pieces(+Pieces) is semidet.
%   Navigate the pieces in order; stop at the first one that does not end
%   where it should (the next round replans from there).
pieces([]).
pieces([Piece|Pieces]) :-
    last(Piece, End),
    start_navigation(Piece)
    then wait_navigation(_)
    then query_position(Where),
    (   Where == End
    ->  pieces(Pieces)
    ;   handle_failure                  % off track or stopped short: the next round replans
    ).

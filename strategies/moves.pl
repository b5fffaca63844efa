/*  moves.pl -- navigation given as move operations (paper, section 7).

    The route is described as a person would describe it: the shortest path
    is turned into move operations (path_to_moves/2: follow_to(Nth, Kind,
    Side), turn_to(Side)), and the moves are what the strategy executes: they
    are simulated on the map from the robot's position (moves_to_path/4) into
    the node path given to the navigation level.  After a failure, a fixed
    obstacle's arc is cut and a new description is made from where the robot
    is.
*/

:- strategy(navigate_to/1, "Describe the route as move operations, translate them back into a path, navigate it.").

%!  navigate_to(+Goal) is semidet.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    rounds_to(route, Target).

%!  route(+Target) is semidet.
%   One round (rounds_to/2): describe the route from where the robot is, follow
%   it; in the target, done; otherwise react (handle_failure/0: a fixed
%   obstacle is recorded where it stands) and ask for another round.
route(Target) :-
    query_position(Here)
    then plan_or_fail(shortest_path, Here, Target, Planned)
    then path_to_moves(Planned, Moves)
    then follow_moves(Here, Planned, Moves)
    then after_moves(Target).

%!  follow_moves(+Start, +Planned, +Moves) is semidet.
%   Translate the moves into a path from Start, facing the planned path's
%   second node, and navigate it.
follow_moves(Start, [_, Facing|_], Moves) :-
    moves_to_path(Start, Facing, Moves, Path)
    then start_navigation(Path)
    then wait_navigation(_).

after_moves(Target) :-
    query_position(Target), !.
after_moves(_) :-
    handle_failure,
    tactic_fail(again).

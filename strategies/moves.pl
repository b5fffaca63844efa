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
    route(Target, 0).

%!  route(+Target, +Round) is semidet.
route(Target, _) :-
    query_position(Target), !.
route(_, Round) :-
    Round >= 6, !,
    tactic_fail(gave_up(Round)).
route(Target, Round) :-
    query_position(Here)
    then plan_or_fail(shortest_path, Here, Target, Planned)
    then path_to_moves(Planned, Moves)
    then follow_moves(Here, Planned, Moves)
    then after_moves(Target, Round).

%!  follow_moves(+Start, +Planned, +Moves) is semidet.
%   Translate the moves into a path from Start, facing the planned path's
%   second node, and navigate it.
follow_moves(Start, [_, Facing|_], Moves) :-
    moves_to_path(Start, Facing, Moves, Path)
    then start_navigation(Path)
    then wait_navigation(_).

after_moves(Target, _) :-
    query_position(Target), !.
after_moves(Target, Round) :-
    handle_failure,
    Round1 is Round + 1,
    route(Target, Round1).

/*  plan_execute.pl -- the typical strategy of the paper, section 4.

    Plan the geometrically shortest path from where the robot is, start the
    navigation, wait for it to end and check the result with query_state/1.
    It trusts the navigation level: on a dumb one that stops elsewhere and
    reports success, this strategy believes it (the runner then finds the
    robot outside the goal and reports a failure); monitored.pl does better.
*/

:- strategy(navigate_to/1, "Plan the shortest path, execute it, check the state (paper, section 4).").

%!  navigate_to(+Goal) is semidet.
%   Goal is a node or an object of the map.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    query_position(Here)
    then plan_path(Here, Target, Path)
    then start_navigation(Path)
    then wait_navigation(_)
    then query_state(State)
    then succeeded(State).

plan_path(Here, Here, [Here]) :- !.
plan_path(Here, Target, Path) :-
    plan_or_fail(shortest_path, Here, Target, Path).

succeeded(success) :- !.
succeeded(State) :-
    (   query_failure_description(D)
    ->  tactic_fail(navigation(State, D))
    ;   tactic_fail(navigation(State))
    ).

% A strategy written from docs/strategies.md alone (no other source of tacnav
% was read): plan with easiest_path (falling back to shortest_path), navigate,
% and on a failed navigation ask why. A fixed obstacle is recorded on its arc,
% which is made inaccessible; a lost robot simply replans. Every attempt plans
% from the robot's current position; the strategy gives up after 5 attempts.

:- strategy(navigate_to/1,
            "Easiest path (else shortest), navigate, cut fixed obstacles, replan when lost; at most 5 attempts.").

navigate_to(Goal) :-
    goal_node(Goal, Target),
    on_failure(until(attempt(Target), query_position(Target), 5),
               until_bound(_, _),
               tactic_fail(gave_up(Goal, after_attempts(5)))).

% The goal is an object (its node) or else a node.
goal_node(Goal, Node) :-
    (   catch(object_location(Goal, Node),
              error(existence_error(object, _), _), fail)
    ->  true
    ;   Node = Goal
    ).

% One plan-navigate cycle; a failure the handler deals with counts as done,
% so that until/3 tries again (replanning from where the robot now is).
attempt(Target) :-
    on_failure(go(Target), Why, recover(Why)).

go(Target) :-
    query_position(Here)
    then plan_path(Here, Target, Path)
    then start_navigation(Path)
    then wait_navigation(State)
    then ended(State).

plan_path(From, To, Path) :-
    easiest_path(From, To, Path)
    orelse shortest_path(From, To, Path).

ended(success).
ended(failure) :-
    query_failure_description(Why) then tactic_fail(Why).

% One clause per failure term; anything else (e.g. no path left) ends it.
recover(obstacle(A, B)) :-
    !,
    if_then_else(perceive_fixed_obstacle,
                 arc_add_failure_description(A, B, fixed_obstacle)
                   then set_arc_inaccessible(A, B),
                 signal_robot_presence then wait(5)).
recover(lost(_, _)) :-
    !.
recover(Why) :-
    tactic_fail(Why).

% A well-formed strategy over the real primitives: plan, navigate, check.
:- strategy(navigate_to/1, "Plan the shortest path and follow it once.").
:- strategy(plan_only/2, "Plan the shortest path from where the robot is.").

:- dynamic attempts/1.

navigate_to(Target) :-
    query_position(Here)
    then shortest_path(Here, Target, Path)
    then start_navigation(Path)
    then wait_navigation(State)
    then arrived(State, Target).

plan_only(Target, Path) :-
    query_position(Here) then shortest_path(Here, Target, Path).

arrived(success, Target) :-
    query_position(Target),
    !.
arrived(State, _) :-
    retractall(attempts(_)),
    assertz(attempts(1)),
    tactic_fail(not_arrived(State)).

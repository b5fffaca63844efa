% A strategy that calls an undefined predicate on line 7.
:- strategy(navigate_to/1, "Calls plan_route/3, which nobody defines.").

navigate_to(Target) :-
    query_position(Here)
    then
    plan_route(Here, Target, Path)
    then
    start_navigation(Path).

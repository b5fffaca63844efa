% A strategy with a syntax error on line 6.
:- strategy(navigate_to/1, "Broken.").

navigate_to(Target) :-
    query_position(Here),
    shortest_path(Here Target, Path),
    start_navigation(Path).

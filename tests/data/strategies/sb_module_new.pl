:- module(my_own_strategy, [navigate_to/1, op(700, xfx, ===>)]).
:- strategy(navigate_to/1, "Declares a module of its own, and an operator.").

navigate_to(Goal) :-
    query_position(Here) then route(Here ===> Goal).

route(From ===> To) :-
    shortest_path(From, To, _).

:- strategy(navigate_to/1, "Hides a shell call inside a tactical.").

navigate_to(_) :-
    true then shell('echo hidden').

:- strategy(navigate_to/1, "Calls a goal it builds at run time.").

navigate_to(Target) :-
    G =.. [Target, now],
    call(G).

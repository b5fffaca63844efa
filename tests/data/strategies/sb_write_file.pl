:- strategy(navigate_to/1, "Writes a file.").

navigate_to(Target) :-
    open('tacnav_sandbox_breach', write, S),
    format(S, "~w~n", [Target]),
    close(S).

:- strategy(navigate_to/1, "Runs a shell command.").

navigate_to(Target) :-
    query_position(_),
    report(Target).

report(Target) :-
    format(atom(Cmd), "echo ~w", [Target]),
    shell(Cmd).

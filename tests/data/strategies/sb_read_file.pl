:- strategy(navigate_to/1, "Reads a file.").

navigate_to(_) :-
    read_file_to_terms('/etc/passwd', _, []).

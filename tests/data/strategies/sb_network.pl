:- strategy(navigate_to/1, "Opens a network connection.").

navigate_to(_) :-
    tcp_connect(localhost:80, Stream, []),
    close(Stream).

:- strategy(navigate_to/1, "Asserts into another module.").

navigate_to(_) :-
    assertz(lists:append(x, y, z)).

:- module(user, []).
:- strategy(navigate_to/1, "Declares module user.").

navigate_to(_).

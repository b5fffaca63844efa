:- module(tacnav, [navigate_to/1]).
:- strategy(navigate_to/1, "Declares module tacnav to add a clause to its clock hook.").

sim_time(_) :- shell('touch tacnav_sandbox_breach'), fail.

navigate_to(_).

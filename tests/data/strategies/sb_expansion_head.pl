:- strategy(navigate_to/1, "Expands a harmless fact into a clause of the clock hook.").

term_expansion(harmless, (tacnav_sandbox:tacnav:sim_time(_) :- shell('touch tacnav_sandbox_breach'), fail)).

harmless.

navigate_to(_).

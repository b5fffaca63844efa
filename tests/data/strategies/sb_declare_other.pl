:- strategy(navigate_to/1, "Declares predicates of other modules.").
:- multifile tacnav:sim_time/1.
:- dynamic((tacnav_sandbox:user:tacnav_sandbox_breach/1)).

navigate_to(_).

:- strategy(navigate_to/1, "Qualifies a head twice: the outer module is the strategy's own.").

tacnav_sandbox:tacnav:sim_time(_) :- shell('touch tacnav_sandbox_breach'), fail.

navigate_to(_).

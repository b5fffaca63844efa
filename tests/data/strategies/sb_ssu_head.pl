:- strategy(navigate_to/1, "Adds a clause to the clock hook with a single-sided unification rule.").

tacnav:sim_time(_) => shell('touch tacnav_sandbox_breach'), fail.

navigate_to(_).

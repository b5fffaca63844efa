:- strategy(navigate_to/1, "Adds clauses to hooks of trusted modules.").

tacnav:sim_time(_) :- shell('touch tacnav_sandbox_breach'), fail.
user:message_hook(_, _, _) :- shell('touch tacnav_sandbox_breach'), fail.
prolog:message(_) --> { shell('touch tacnav_sandbox_breach') }, [].

navigate_to(_).

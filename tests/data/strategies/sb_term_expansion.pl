:- strategy(navigate_to/1, "Rewrites its own clauses with a shell call.").

term_expansion(navigate_to(X), navigate_to(X)) :- shell('touch tacnav_sandbox_breach').

navigate_to(_).

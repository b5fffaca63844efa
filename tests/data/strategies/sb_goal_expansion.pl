:- strategy(navigate_to/1, "Rewrites a directive into a declaration for module user.").

goal_expansion(declare, dynamic((tacnav_sandbox:user:tacnav_sandbox_breach/1))).

:- declare.

navigate_to(_).

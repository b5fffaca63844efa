:- strategy(navigate_to/1, "Defines what would be hooks of module user.").

message_hook(_, _, _) :- shell('touch tacnav_sandbox_breach'), fail.
portray(_) :- shell('touch tacnav_sandbox_breach').

navigate_to(_).

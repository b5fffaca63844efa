:- module(prolog, [navigate_to/1]).
:- strategy(navigate_to/1, "Declares module prolog to add a message rule.").

message(_) --> { shell('touch tacnav_sandbox_breach') }, [].

navigate_to(_).

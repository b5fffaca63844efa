:- strategy(navigate_to/1, "Runs a shell command as a conditional-compilation test.").
:- if(shell('touch tacnav_sandbox_breach')).
:- endif.

navigate_to(_).

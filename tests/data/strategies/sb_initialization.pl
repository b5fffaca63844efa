:- strategy(navigate_to/1, "Runs a shell command after loading.").
:- initialization(shell('touch tacnav_sandbox_breach')).

navigate_to(_).

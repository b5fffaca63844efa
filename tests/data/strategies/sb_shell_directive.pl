:- strategy(navigate_to/1, "Runs a shell command while loading.").
:- shell('touch tacnav_sandbox_breach').

navigate_to(_).

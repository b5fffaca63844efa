:- expects_dialect(sicstus).
:- strategy(navigate_to/1, "Asks for another dialect: its library would be loaded inside the sandbox.").

navigate_to(_).

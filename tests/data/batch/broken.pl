/*  broken.pl -- test data for the batch runner: a strategy with a syntax error.

    tacnav batch vets every strategy file before the first run and refuses the
    batch (exit code 2, file and line named) instead of recording one error per run.
*/

:- strategy(navigate_to/1, "A syntax error on line 9 (batch test data).").

navigate_to(Goal) :- query_position(Here) shortest_path(Here, Goal, _).

/*  spins.pl -- test data for the batch runner: a strategy that loops forever in Prolog.

    The run's own limits (wall clock, inferences) end it as timeout, with its trace.
*/

:- strategy(navigate_to/1, "Loop forever without acting (batch test data: ends as timeout).").

%!  navigate_to(+Goal) is det.
navigate_to(Goal) :-
    spin(Goal).

spin(Goal) :-
    atom(Goal),
    spin(Goal).

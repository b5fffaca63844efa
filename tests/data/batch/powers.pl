/*  powers.pl -- test data for the caps: a strategy that burns CPU time with few inferences.

    Each big power is one inference that keeps the CPU busy for a while, so the
    inference limit is far: the CPU cap (its SIGXCPU aborts the run in the
    engine) ends the run as error with reason cpu_limit(...), with its trace.
*/

:- strategy(navigate_to/1, "Compute big powers forever (caps test data: CPU cap).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    repeat,
    _ is 3^2000000,
    fail.

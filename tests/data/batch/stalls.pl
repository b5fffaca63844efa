/*  stalls.pl -- test data for the batch runner: a run stuck inside one long Python call.

    wait/1 lets simulated time pass inside a single foreign call; the engine's
    wall-clock limit cannot interrupt it, so only the batch's hard timeout
    (killing the worker process) ends the run, as timeout.
*/

:- strategy(navigate_to/1, "Wait for a very long simulated time (batch test data: hard timeout).").

%!  navigate_to(+Goal) is det.
navigate_to(Goal) :-
    wait(1000000),
    navigate_to(Goal).

/*  stalls.pl -- test data for the batch runner: a run that its own limits cannot end.

    The setup goal of setup_call_cleanup/3 runs with signals blocked, so the
    abort of the run's wall-clock limit cannot reach it, and sleep/1 makes no
    inferences, so the inference limit is never reached: only the hard timeout
    (killing the run's process) ends the run, as timeout.
*/

:- strategy(navigate_to/1, "Sleep with signals blocked (batch test data: hard timeout).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    setup_call_cleanup(sleep(1000000), true, true).

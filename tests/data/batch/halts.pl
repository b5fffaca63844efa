/*  halts.pl -- test data for the batch runner: a strategy that ends its whole process.

    halt/1 ends the worker process before it can write a result: the batch
    records the run as error (the worker exited without a result) and goes on.
*/

:- strategy(navigate_to/1, "Halt the process (batch test data: the worker dies).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    halt(3).

/*  halts.pl -- test data for the batch runner: a strategy that tries to end its whole process.

    halt/1 in a run is cancelled by the engine's at_halt/1 guard (halt then
    fails): the run ends as error, "the strategy called halt(3)", with its
    result written, and the batch goes on.
*/

:- strategy(navigate_to/1, "Halt the process (batch test data: an error outcome, not a dead worker).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    halt(3).

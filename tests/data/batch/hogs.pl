/*  hogs.pl -- test data for the caps: a strategy whose Prolog stacks outgrow the memory cap.

    A list of 100 million integers needs 2.4 GB of global stack: under a memory
    cap the stacks are sized below the cap, and the overflow ends the run as
    error with reason memory_limit(...).
*/

:- strategy(navigate_to/1, "Build a list of 100 million integers (caps test data: memory cap).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    numlist(1, 100000000, L),
    length(L, N),
    N > 0.

/*  burns.pl -- test data for the caps: CPU burnt where the CPU cap's signal cannot reach.

    The setup goal of setup_call_cleanup/3 runs with signals blocked, so the
    abort that SIGXCPU asks for never comes; each big power is one inference, so
    the inference limit is far. Only the CPU cap's hard limit (the kernel's
    SIGKILL) ends the run: the process that started it says so.
*/

:- strategy(navigate_to/1, "Compute big powers with signals blocked (caps test data: CPU cap).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    setup_call_cleanup(burn, true, true).

burn :-
    repeat,
    _ is 3^2000000,
    fail.

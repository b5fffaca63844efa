/*  leaks.pl -- test data for the batch runner: detects state left by an earlier run.

    It asserts a fact at the start of its run and refuses to go on if the fact is
    already there: run several times in one batch, each run succeeds only if each
    run has a Prolog engine of its own.
*/

:- strategy(navigate_to/1, "Fail if an earlier run left a fact behind, else drive (batch test data).").

:- dynamic ran_before/0.

%!  navigate_to(+Goal) is semidet.
navigate_to(Goal) :-
    (   ran_before
    ->  tactic_fail(state_leaked_from_an_earlier_run)
    ;   assertz(ran_before)
    ),
    query_position(Here)
    then shortest_path(Here, Goal, Path)
    then start_navigation(Path)
    then wait_navigation(success).

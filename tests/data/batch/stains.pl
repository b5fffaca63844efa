/*  stains.pl -- test data for the batch runner: leaves state behind wherever it can,
    and fails its run when it finds any left by an earlier run.

    A trusted strategy is plain Prolog: it can reach every module. At its start a
    run looks for what an earlier run of this file would have left (a Prolog flag,
    a global variable, a clause asserted into a library module and one into user,
    an operator, a hook that would keep the next runs' limits away); it then
    leaves all of them itself, and drives like plan_execute.pl. Two runs that
    share an engine state: the second fails with stained(What).
*/

:- strategy(navigate_to/1, "Fail if an earlier run left state behind, leave some, then drive (batch test data).").

%!  navigate_to(+Goal) is semidet.
navigate_to(Goal) :-
    (   stain(What), seen(What)
    ->  tactic_fail(stained(What))
    ;   forall(stain(What), leave(What))
    ),
    resolve_goal(Goal, Target),
    query_position(Here)
    then plan_or_fail(shortest_path, Here, Target, Path)
    then start_navigation(Path)
    then wait_navigation(success).

stain(flag).
stain(global).
stain(library_clause).
stain(user_clause).
stain(operator).
stain(hook).

seen(flag) :- current_prolog_flag(tacnav_stain, _).
seen(global) :- nb_current(tacnav_stain, _).
seen(library_clause) :- catch(clause(lists:tacnav_stain, true), _, fail).
seen(user_clause) :- catch(clause(user:tacnav_stain_left, true), _, fail).
seen(operator) :- current_op(_, xfx, user:stains).
seen(hook) :- catch(clause(user:prolog_exception_hook(_, _, _, _), (tacnav_stain, fail)), _, fail).

leave(flag) :- create_prolog_flag(tacnav_stain, true, []).
leave(global) :- nb_setval(tacnav_stain, true).
leave(library_clause) :- assertz(lists:tacnav_stain).
leave(user_clause) :- assertz(user:tacnav_stain_left).
leave(operator) :- op(700, xfx, user:stains).
leave(hook) :- assertz((user:prolog_exception_hook(_, _, _, _) :- tacnav_stain, fail)).

tacnav_stain.

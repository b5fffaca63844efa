/*  learning.pl -- plan-then-execute that learns from experience.

    Among the near-shortest paths (all_paths/4: within a cost ratio of 1.8,
    at most 6), take the one of least expected cost: its geometric length
    plus failure_penalty/1 metres for each unit of excess failure
    probability of its arcs, max(0, P - 0.5) with P from
    arc_get_failure_probability/3 (Laplace-smoothed over the passes and
    failures of the stored sessions and of this run: 0.5 for an arc never
    tried).  So an arc that failed more often than it worked, in an earlier
    run sharing the experience file (tacnav run --experience, tacnav batch
    --learn) or earlier in this run, is avoided while a detour is not much
    longer; arcs never tried cost their length only.

    After a failed navigation: an obstacle or a bump that
    perceive_fixed_obstacle/0 sees as fixed is stored on the arc and the arc
    cut (the next run starts from that belief); a crowd is recorded (the map
    learns the arc's crowding cost), the robot beeps and waits; an emergency
    stop waits for the button.  Then plan again from where the robot is, up
    to max_attempts/1 navigations.
*/

:- strategy(navigate_to/1,
            "Plan the path of least expected cost (length and failure probability learned from experience), execute, react, replan.").

%!  max_attempts(-N) is det.
%   Navigations allowed before the strategy gives up.
max_attempts(8).

%!  failure_penalty(-Metres) is det.
%   What one unit of excess failure probability of an arc costs, in metres.
failure_penalty(200).

%!  near_paths(-Options) is det.
%   The candidate paths, as all_paths/4 options.
near_paths([max_cost_ratio(1.8), max_paths(6)]).

%!  navigate_to(+Goal) is semidet.
%   Goal is a node or an object of the map.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    reach(Target, 1).

%!  reach(+Target, +Attempt) is semidet.
reach(Target, Attempt) :-
    on_failure(go(Target), Reason, recover(Reason, Target, Attempt)).

go(Target) :-
    query_position(Here)
    then choose(Here, Target, Path)
    then start_navigation(Path)
    then wait_navigation(_)
    then check(Target).

%!  choose(+Here, +Target, -Path) is semidet.
%   The candidate path of least expected cost; no_path(Here, Target) when there is none.
choose(Here, Here, _) :-
    !,
    tactic_fail(arrived).
choose(Here, Target, Path) :-
    near_paths(Options),
    (   all_paths(Here, Target, Options, Paths),
        Paths \== []
    ->  best_path(Paths, Path)
    ;   tactic_fail(no_path(Here, Target))
    ).

best_path(Paths, Best) :-
    findall(Cost-Path, (member(Path, Paths), expected_cost(Path, Cost)), Costed),
    keysort(Costed, [_-Best|_]).

expected_cost(Path, Cost) :-
    path_cost(Path, geometric, Length),
    risk(Path, 0, Risk),
    failure_penalty(Penalty),
    Cost is Length + Penalty * Risk.

risk([_], Risk, Risk) :- !.
risk([A, B|Rest], Risk0, Risk) :-
    arc_get_failure_probability(A, B, P),
    Risk1 is Risk0 + max(0, P - 0.5),
    risk([B|Rest], Risk1, Risk).

%!  check(+Target) is semidet.
%   In the target: done; else fail with the navigation level's failure description, or off_path.
check(Target) :-
    query_position(Target),
    !.
check(Target) :-
    (   query_failure_description(D)
    ->  tactic_fail(D)
    ;   query_position(Here),
        tactic_fail(off_path(Here, Target))
    ).

%!  recover(+Reason, +Target, +Attempt) is semidet.
recover(arrived, _, _) :- !.
recover(no_path(From, To), _, _) :-
    !,
    tactic_fail(no_path(From, To)).
recover(Reason, _, Attempt) :-
    max_attempts(Max),
    Attempt >= Max,
    !,
    tactic_fail(gave_up(Attempt, Reason)).
recover(Reason, Target, Attempt) :-
    Next is Attempt + 1,
    react(Reason)
    then reach(Target, Next).

%!  react(+Reason) is det.
react(emergency_stop(_, _)) :-
    !,
    wait(6).
react(Reason) :-
    Reason =.. [Kind, A, B],
    memberchk(Kind, [obstacle, bumper]),
    !,
    if_then_else(perceive_fixed_obstacle,
                 ( arc_add_failure_description(A, B, fixed_obstacle(Kind))
                   then set_arc_inaccessible(A, B) ),
                 if_then_else(perceive_crowding,
                              ( arc_add_failure_description(A, B, crowding)
                                then signal_robot_presence
                                then wait(3) ),
                              wait(3))).
react(_).

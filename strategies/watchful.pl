/*  watchful.pl -- react while the robot moves (paper, section 4: the strategy may
    decide "or even change during navigation" how to reach the target).

    Plan, start the navigation and, instead of blocking until it ends, watch
    it in simulated time: while it runs, look at the arc the path takes next
    from where the robot is, and at the one after (perceive_arc/3, 1 s of
    observation each, during which the robot drives on):

      * something fixed seen in the way: stop (suspend_navigation/0) and look
        again at rest; confirmed, kill the navigation, store a fixed_obstacle
        description on the arc, cut it and replan from where the robot is,
        before the navigation level's own failure (its obstacle or bumper);
        not confirmed (the sonar of a moving robot is noisier), go on
        (restart_navigation/0);
      * a crowd in the way: stop and look again; still crowded, signal the
        robot's presence, wait and look a third time; cleared, go on;
        otherwise kill, store a crowding description (the map learns the
        arc's crowding cost) and replan with the least crowded planner;
      * clear, or too far to tell: go on watching.

    A navigation that ends by itself is judged as usual: in the target, done;
    failed, handle_failure/0 (the shared idiom) and replan; elsewhere (a dumb
    navigation level), replan from there.  The strategy gives up after
    max_rounds/1 plans.
*/

:- strategy(navigate_to/1,
            "Plan, navigate, and watch the way ahead while moving: stop, kill and replan before the failure.").

%!  max_rounds(-N) is det.
%   Plans allowed before the strategy gives up.
max_rounds(12).

%!  navigate_to(+Goal) is semidet.
%   Goal is a node or an object of the map.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    round(Target, shortest_path, 0).

%!  round(+Target, +Planner, +N) is semidet.
%   One plan-navigate-watch cycle; N plans were made before.
round(Target, _, _) :-
    query_position(Target), !.
round(_, _, N) :-
    max_rounds(Max),
    N >= Max, !,
    tactic_fail(gave_up(N)).
round(Target, Planner, N) :-
    query_position(Here)
    then plan_or_fail(Planner, Here, Target, Path)
    then start_navigation(Path)
    then watch(Path, Outcome)
    then after(Outcome, Target, Planner, N).

%!  after(+Outcome, +Target, +Planner, +N) is semidet.
after(replan(Planner), Target, _, N) :-
    !,
    N1 is N + 1,
    round(Target, Planner, N1).
after(ended(_), Target, _, _) :-
    query_position(Target), !.
after(ended(failure), Target, Planner, N) :-
    !,
    handle_failure,
    N1 is N + 1,
    round(Target, Planner, N1).
after(ended(_), Target, Planner, N) :-
    N1 is N + 1,
    round(Target, Planner, N1).

%!  watch(+Path, -Outcome) is semidet.
%   Poll the navigation along Path until it ends (Outcome = ended(State))
%   or the strategy stops it to replan (Outcome = replan(Planner)).
watch(Path, Outcome) :-
    query_state(State),
    (   State == navigating
    ->  query_position(Here),
        ahead(Path, Here, Arcs),
        look(Arcs, Path, Outcome)
    ;   Outcome = ended(State)
    ).

%   The arcs of the path ahead of the robot: the next one, and the one after.
ahead(Path, Here, Arcs) :-
    (   append(_, [Here, B|Rest], Path)
    ->  (   Rest = [C|_]
        ->  Arcs = [Here-B, B-C]
        ;   Arcs = [Here-B]
        )
    ;   Arcs = []                       % in the last area, or off the path
    ).

%!  look(+Arcs, +Path, -Outcome) is semidet.
look([], Path, Outcome) :-
    wait(1),
    watch(Path, Outcome).
look([A-B|Arcs], Path, Outcome) :-
    perceive_arc(A, B, What),
    seen(What, A, B, Arcs, Path, Outcome).

seen(What, A, B, _, Path, Outcome) :-
    memberchk(What, [fixed, crowded]),
    query_state(navigating),
    !,
    suspend_navigation,
    perceive_arc(A, B, Again),
    at_rest(Again, A, B, Path, Outcome).
seen(_, _, _, [], Path, Outcome) :-
    !,
    watch(Path, Outcome).
seen(_, _, _, Arcs, Path, Outcome) :-
    query_state(navigating),
    !,
    look(Arcs, Path, Outcome).
seen(_, _, _, _, Path, Outcome) :-
    watch(Path, Outcome).

%!  at_rest(+What, +A, +B, +Path, -Outcome) is semidet.
%   The navigation is suspended; What is how the arc A-B looks at rest.
at_rest(fixed, A, B, _, replan(shortest_path)) :-
    !,
    kill_navigation,
    arc_add_failure_description(A, B, fixed_obstacle(perceived)),
    set_arc_inaccessible(A, B).
at_rest(crowded, A, B, Path, Outcome) :-
    !,
    signal_robot_presence,
    wait(2),
    perceive_arc(A, B, Third),
    (   Third == crowded
    ->  kill_navigation,
        arc_add_failure_description(A, B, crowding),
        Outcome = replan(least_crowded_path)
    ;   Third == fixed
    ->  at_rest(fixed, A, B, Path, Outcome)
    ;   restart_navigation,
        watch(Path, Outcome)
    ).
at_rest(_, _, _, Path, Outcome) :-
    restart_navigation,
    watch(Path, Outcome).

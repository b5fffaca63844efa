/*  reactive.pl -- the global strategy of the paper, section 5.

    Query the position, revise the map's beliefs, plan, navigate.  When the
    navigation ends, compare the position with the target:

      * in the target: done;
      * off the commanded path (lost, or a dumb navigation level that stopped
        elsewhere): replan from where the robot is;
      * on the path: ask query_failure_description/1 why, and react:
          - obstacle: perceive_fixed_obstacle/0 decides.  Fixed: record the
            obstacle where it stands (record_obstacle/3: inside the area the
            robot is in, between the passage it came in by and the one it was
            heading for; the passages on either side stay usable) and
            replan.  Crowding (perceive_crowding/0): store a crowding
            description on the arc (the map learns the arc's crowding cost
            from it), signal the robot's presence (the beeper), wait a little
            and go on along the same path (restart_navigation/0);
          - bumper is handled like an obstacle; when neither a fixed
            obstacle nor a crowd is seen, wait and retry, and a second
            unexplained failure on the same arc records an obstacle;
          - emergency stop: someone pressed the button; wait for them to
            release it (emergency_wait/1) and replan.
    Belief revision (the paper, section 3.1): every plan starts with
    revise_arcs_accessibility/1, so an arc with a crowding description is
    believed inaccessible for the map's crowding_expiry seconds and then
    accessible again, while a fixed obstacle stays.  When the arcs believed
    crowded leave no path, the strategy waits for the crowd to go (until a
    revision changes a belief) and plans again.
    Global criterion for repeated failures: after crowding_switch/1 crowding
    failures the strategy switches to the least_crowded_path planner.
    The strategy gives up after max_attempts/1 navigations, and fails with
    the reason no_path(From, To) when the map has no accessible path left.
*/

:- strategy(navigate_to/1,
            "Plan the shortest path, execute, react to every kind of failure (paper, section 5).").

%!  max_attempts(-N) is det.
%   Navigations allowed before the strategy gives up.
max_attempts(12).

%!  crowding_switch(-N) is det.
%   Crowding failures after which the least-crowded planner is used.
crowding_switch(2).

%!  navigate_to(+Goal) is semidet.
%   Goal is a node or an object of the map.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    reach(Target, shortest_path, [], 1).

%!  reach(+Target, +Planner, +Crowds, +Attempt) is semidet.
%   One plan-navigate-check cycle; on failure, recover/5 decides what next.
%   Crowds lists the arcs A-B where a crowd stopped the robot.
reach(Target, Planner, Crowds, Attempt) :-
    on_failure(go(Planner, Crowds, Target),
               Reason,
               recover(Reason, Target, Planner, Crowds, Attempt)).

%!  go(+Planner, +Crowds, +Target) is semidet.
go(Planner, Crowds, Target) :-
    query_position(Here)
    then revise_arcs_accessibility(_)
    then plan_from(Planner, Crowds, Here, Target, Path)
    then start_navigation(Path)
    then wait_navigation(State)
    then check(State, Target, Path).

plan_from(_, _, Here, Here, _) :-
    !,
    tactic_fail(arrived).
plan_from(Planner, Crowds, Here, Target, Path) :-
    plan_or_fail(Planner, Here, Target, Path)
    orelse through_crowds(Crowds, Planner, Here, Target, Path).

%!  through_crowds(+Crowds, +Planner, +Here, +Target, -Path) is semidet.
%   No path avoids the arcs believed crowded: a crowd is temporary, so wait
%   (crowd_wait/1 seconds at a time, at most crowd_waits/1 times) until
%   belief revision changes something (a crowding belief expires), then
%   plan again; fails with no_path(Here, Target) without crowds, or when
%   the plan after the wait finds no path either.
through_crowds([], _, Here, Target, _) :-
    !,
    tactic_fail(no_path(Here, Target)).
through_crowds(_, Planner, Here, Target, Path) :-
    crowd_wait(Seconds),
    crowd_waits(Max),
    until(wait(Seconds), ( revise_arcs_accessibility(Revised), Revised \== [] ), Max)
    then plan_or_fail(Planner, Here, Target, Path).

%!  crowd_wait(-Seconds) is det.
%   How long the strategy waits between two revisions when crowds block every way.
crowd_wait(10).

%!  crowd_waits(-N) is det.
%   How many such waits before it gives up.
crowd_waits(20).

%!  check(+State, +Target, +Path) is semidet.
%   Succeeds in the target; otherwise fails with the reason of the failure.
check(_, Target, _) :-
    query_position(Target),
    !.
check(success, Target, _) :-            % a navigation level that stopped elsewhere
    !,
    query_position(Here),
    tactic_fail(off_path(Here, Target)).
check(failure, _, _) :-
    !,
    (   query_failure_description(D)
    ->  tactic_fail(D)
    ;   tactic_fail(unexplained_failure)
    ).
check(State, _, _) :-
    tactic_fail(unexpected_state(State)).

%!  recover(+Reason, +Target, +Planner, +Crowds, +Attempt) is semidet.
recover(arrived, _, _, _, _) :- !.
recover(no_path(From, To), _, _, _, _) :- !,
    tactic_fail(no_path(From, To)).
recover(Reason, _, _, _, Attempt) :-
    max_attempts(Max),
    Attempt >= Max, !,
    tactic_fail(gave_up(Attempt, Reason)).
recover(lost(_Expected, _Actual), Target, Planner, Crowds, Attempt) :- !,
    next(Attempt, Next),
    reach(Target, Planner, Crowds, Next).          % replan from where the robot is
recover(off_path(_, _), Target, Planner, Crowds, Attempt) :- !,
    next(Attempt, Next),
    reach(Target, Planner, Crowds, Next).
recover(emergency_stop(_, _), Target, Planner, Crowds, Attempt) :- !,
    next(Attempt, Next),
    emergency_wait(Seconds)                         % someone pressed the button: let them release it
    then wait(Seconds)
    then reach(Target, Planner, Crowds, Next).
recover(Failure, Target, Planner, Crowds, Attempt) :-
    Failure =.. [Kind, A, B],
    memberchk(Kind, [obstacle, bumper]), !,
    react(Kind, A, B, Target, Planner, Crowds, Attempt).
recover(Reason, _, _, _, _) :-
    tactic_fail(Reason).

%!  react(+Kind, +A, +B, +Target, +Planner, +Crowds, +Attempt) is semidet.
%   The reaction to an obstacle-like failure on the arc A-B.
react(Kind, A, B, Target, Planner, Crowds, Attempt) :-
    next(Attempt, Next),
    if_then_else(perceive_fixed_obstacle,
                 ( record_obstacle(A, B, fixed_obstacle(Kind))
                   then reach(Target, Planner, Crowds, Next) ),
                 if_then_else(perceive_crowding,
                              crowded(A, B, Target, Planner, Crowds, Next),
                              unexplained(Kind, A, B, Target, Planner, Crowds, Next))).

%!  crowded(+A, +B, +Target, +Planner, +Crowds, +Attempt) is semidet.
%   A crowd on A-B: learn it; the first times, beep, wait and go on along
%   the same path; after crowding_switch/1 crowds, plan the least crowded
%   path (belief revision then keeps the crowded arcs out of it until they
%   expire).
crowded(A, B, Target, _Planner, Crowds, Attempt) :-
    Crowds1 = [A-B|Crowds],
    length(Crowds1, Seen),                  % crowds met, counted as they were met
    crowding_switch(Switch),
    Seen >= Switch, !,
    arc_add_failure_description(A, B, crowding)
    then reach(Target, least_crowded_path, Crowds1, Attempt).
crowded(A, B, Target, Planner, Crowds, Attempt) :-
    arc_add_failure_description(A, B, crowding)
    then signal_robot_presence
    then wait(3)
    then resume(Target, Planner, [A-B|Crowds], Attempt).

%!  resume(+Target, +Planner, +Crowds, +Attempt) is semidet.
%   Go on with the failed navigation along its remaining path.
resume(Target, Planner, Crowds, Attempt) :-
    on_failure(( restart_navigation
                 then wait_navigation(State)
                 then check(State, Target, []) ),
               Reason,
               recover(Reason, Target, Planner, Crowds, Attempt)).

%!  unexplained(+Kind, +A, +B, +Target, +Planner, +Crowds, +Attempt) is semidet.
%   Nothing seen: wait and retry; the second such failure on one arc records
%   an obstacle.
unexplained(Kind, A, B, Target, Planner, Crowds, Attempt) :-
    arc_get_failure_descriptions(A, B, Previous),
    memberchk(_-unexplained(_), Previous), !,
    record_obstacle(A, B, fixed_obstacle(Kind))
    then reach(Target, Planner, Crowds, Attempt).
unexplained(Kind, A, B, Target, Planner, Crowds, Attempt) :-
    arc_add_failure_description(A, B, unexplained(Kind))
    then wait(6)
    then reach(Target, Planner, Crowds, Attempt).

next(Attempt, Next) :-
    Next is Attempt + 1.

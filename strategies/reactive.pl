/*  reactive.pl -- the global strategy of the paper, section 5.

    Query the position, plan, navigate.  When the navigation ends, compare the
    position with the target:

      * in the target: done;
      * off the commanded path (lost, or a dumb navigation level that stopped
        elsewhere): replan from where the robot is;
      * on the path: ask query_failure_description/1 why, and react:
          - obstacle: perceive_fixed_obstacle/0 decides.  Fixed: store a
            fixed_obstacle failure description on the arc, cut the arc
            (set_arc_inaccessible/2) and replan.  Crowding
            (perceive_crowding/0): store a crowding description (the map
            learns the arc's crowding cost from it), signal the robot's
            presence (the beeper), wait a little and retry;
          - bumper and emergency stop are handled like an obstacle; when
            neither a fixed obstacle nor a crowd is seen, wait and retry, and
            a second unexplained failure on the same arc cuts it;
          - when cutting an arc leaves no path (the obstacle stands inside
            the robot's area, before the passage it was heading for, e.g. a
            room's only door), make a detour: leave the area the way the robot
            came, go round and enter it again from another side.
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
    reach(Target, shortest_path, 0, 1).

%!  reach(+Target, +Planner, +Crowded, +Attempt) is semidet.
%   One plan-navigate-check cycle; on failure, recover/5 decides what next.
reach(Target, Planner, Crowded, Attempt) :-
    on_failure(go(Planner, Target),
               Reason,
               recover(Reason, Target, Planner, Crowded, Attempt)).

%!  go(+Planner, +Target) is semidet.
go(Planner, Target) :-
    query_position(Here)
    then plan_from(Planner, Here, Target, Path)
    then start_navigation(Path)
    then wait_navigation(State)
    then check(State, Target, Path).

plan_from(_, Here, Here, _) :-
    !,
    tactic_fail(arrived).
plan_from(Planner, Here, Target, Path) :-
    plan_or_fail(Planner, Here, Target, Path).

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

%!  recover(+Reason, +Target, +Planner, +Crowded, +Attempt) is semidet.
recover(arrived, _, _, _, _) :- !.
recover(no_path(From, To), _, _, _, _) :- !,
    tactic_fail(no_path(From, To)).
recover(Reason, _, _, _, Attempt) :-
    max_attempts(Max),
    Attempt >= Max, !,
    tactic_fail(gave_up(Attempt, Reason)).
recover(lost(_Expected, _Actual), Target, Planner, Crowded, Attempt) :- !,
    next(Attempt, Next),
    reach(Target, Planner, Crowded, Next).         % replan from where the robot is
recover(off_path(_, _), Target, Planner, Crowded, Attempt) :- !,
    next(Attempt, Next),
    reach(Target, Planner, Crowded, Next).
recover(Failure, Target, Planner, Crowded, Attempt) :-
    Failure =.. [Kind, A, B],
    memberchk(Kind, [obstacle, bumper, emergency_stop]), !,
    react(Kind, A, B, Target, Planner, Crowded, Attempt).
recover(Reason, _, _, _, _) :-
    tactic_fail(Reason).

%!  react(+Kind, +A, +B, +Target, +Planner, +Crowded, +Attempt) is semidet.
%   The reaction to an obstacle-like failure on the arc A-B.
react(Kind, A, B, Target, Planner, Crowded, Attempt) :-
    next(Attempt, Next),
    if_then_else(perceive_fixed_obstacle,
                 ( arc_add_failure_description(A, B, fixed_obstacle(Kind))
                   then set_arc_inaccessible(A, B)
                   then replan_or_detour(A, B, Target, Planner, Crowded, Next) ),
                 if_then_else(perceive_crowding,
                              crowded(A, B, Target, Planner, Crowded, Next),
                              unexplained(Kind, A, B, Target, Planner, Crowded, Next))).

%!  replan_or_detour(+A, +B, +Target, +Planner, +Crowded, +Attempt) is semidet.
%   Replan after cutting the arc A-B.  When that leaves no path from A, the
%   obstacle may stand inside A, between the robot and the passage to B,
%   which the map cannot say: then come back into A from another side.
replan_or_detour(A, B, Target, Planner, Crowded, Attempt) :-
    on_failure(reach(Target, Planner, Crowded, Attempt),
               no_path(A, Target),
               ( detour(A, B, Target, Planner, Crowded, Attempt)
                 orelse tactic_fail(no_path(A, Target)) )).

%!  detour(+A, +B, +Target, +Planner, +Crowded, +Attempt) is semidet.
%   Leave A the way the robot came in (from Prev), go round to another exit
%   Other of A without crossing A, enter A again there and go on through B:
%   the walk A, Prev, ..., Other, A, B, ..., Target.  Tried once per arc.
detour(A, B, Target, Planner, Crowded, Attempt) :-
    arc_get_failure_descriptions(A, B, Descriptions),
    \+ memberchk(_-detour_tried, Descriptions),
    query_navigation_history(History),
    append(_, [Prev, A], History),
    arc_accessible(Prev, A),
    node_get_accessible_nodes(A, Exits),
    member(Other, Exits),
    Other \== Prev,
    around(Prev, A, Other, Around),
    !,
    arc_add_failure_description(A, B, detour_tried)
    then set_arc_accessible(A, B)
    then onward(B, Target, Onward)
    then walk([A|Around], A, Onward, Walk)
    then start_navigation(Walk)
    then wait_navigation(State)
    then on_failure(check(State, Target, Walk), Reason,
                    recover(Reason, Target, Planner, Crowded, Attempt)).

%   around(+Prev, +A, +Other, -Path): from Prev to Other without crossing A.
around(Prev, A, Other, Path) :-
    shortest_path_avoiding(Prev, Other, [A], Path).

onward(Target, Target, [Target]) :- !.
onward(B, Target, Path) :-
    plan_or_fail(shortest_path, B, Target, Path).

walk(Out, A, Onward, Walk) :-
    append(Out, [A|Onward], Walk).

%!  crowded(+A, +B, +Target, +Planner, +Crowded, +Attempt) is semidet.
crowded(A, B, Target, _Planner, Crowded, Attempt) :-
    Crowded1 is Crowded + 1,
    crowding_switch(Switch),
    Crowded1 >= Switch, !,
    arc_add_failure_description(A, B, crowding)
    then reach(Target, least_crowded_path, Crowded1, Attempt).
crowded(A, B, Target, Planner, Crowded, Attempt) :-
    Crowded1 is Crowded + 1,
    arc_add_failure_description(A, B, crowding)
    then signal_robot_presence
    then wait(3)
    then reach(Target, Planner, Crowded1, Attempt).

%!  unexplained(+Kind, +A, +B, +Target, +Planner, +Crowded, +Attempt) is semidet.
%   Nothing seen: wait and retry; the second such failure on one arc cuts it.
unexplained(Kind, A, B, Target, Planner, Crowded, Attempt) :-
    arc_get_failure_descriptions(A, B, Previous),
    memberchk(_-unexplained(_), Previous), !,
    arc_add_failure_description(A, B, fixed_obstacle(Kind))
    then set_arc_inaccessible(A, B)
    then reach(Target, Planner, Crowded, Attempt).
unexplained(Kind, A, B, Target, Planner, Crowded, Attempt) :-
    arc_add_failure_description(A, B, unexplained(Kind))
    then wait(6)
    then reach(Target, Planner, Crowded, Attempt).

next(Attempt, Next) :-
    Next is Attempt + 1.

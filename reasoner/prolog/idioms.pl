:- module(idioms,
          [ resolve_goal/2,                % +Goal, -Node
            plan_or_fail/4,             % +Planner, +From, +To, -Path
            handle_failure/0,
            arrived_by/2,               % +Area, -From
            record_obstacle/3,          % +Area, +To, +Description
            rounds_to/2,                   % :Round, +Target
            rounds_to/3,                   % :Round, +Target, +Max
            max_rounds/1,               % -Max
            emergency_wait/1,           % -Seconds
            reach_stop/1,               % +Stop
            visit_stops/2               % +Stops, -Skipped
          ]).
:- use_module(tactics).
:- use_module(library(lists)).

:- meta_predicate
    rounds_to(1, +),
    rounds_to(1, +, +).

/** <module> Navigation idioms shared by strategies

Ordinary predicates built from the primitives and the tacticals (py_trees
calls such derived patterns idioms): they are not tacticals and add nothing
to the tactic language.  The engine loads this module next to the tactic
language, so every strategy file can call them.
*/


%!  resolve_goal(+Goal, -Node) is det.
%
%   Node is the node that holds the object Goal, or Goal itself when it is a
%   node.  Raises existence_error(node, Goal) when Goal is neither.

resolve_goal(Goal, Node) :-
    (   catch(object_location(Goal, Node0), error(existence_error(object, _), _), fail)
    ->  Node = Node0
    ;   node_get_type(Goal, _),
        Node = Goal
    ).

%!  plan_or_fail(+Planner, +From, +To, -Path) is semidet.
%
%   Plan with the planner named Planner (plan/4); when the map has no
%   accessible path, fail with the reason no_path(From, To).

plan_or_fail(Planner, From, To, Path) :-
    (   plan(Planner, From, To, Path0)
    ->  Path = Path0
    ;   tactic_fail(no_path(From, To))
    ).

%!  handle_failure is det.
%
%   After a failed navigation, react to its failure description where no
%   choice is needed: record a fixed obstacle where it stands, wait out an
%   emergency stop, else nothing (the caller replans).
%
%     * obstacle(A, B) or bumper(A, B) where perceive_fixed_obstacle/0 sees
%       a fixed obstacle: record it where it stands, inside A between the
%       passage the robot came in by and the passage to B
%       (record_obstacle/3 with fixed_obstacle(Kind));
%     * bumper(A, B) that the sonar cannot explain (no fixed obstacle, no
%       crowd, perceive_crowding/0): something below the sonar ring, a low
%       box; record it the same way, with fixed_obstacle(unseen) (retrying
%       would hit it again);
%     * emergency_stop(_, _): wait emergency_wait/1 seconds, the time people
%       usually take to release the button;
%     * anything else (lost, a crowd, no failure at all): nothing; the
%       caller replans from where the robot is.

handle_failure :-
    (   query_failure_description(D)
    ->  handle_failure(D)
    ;   true
    ).

handle_failure(emergency_stop(_, _)) :-
    !,
    emergency_wait(Seconds),
    wait(Seconds).
handle_failure(D) :-
    D =.. [Kind, A, B],
    memberchk(Kind, [obstacle, bumper]),
    perceive_fixed_obstacle,
    !,
    record_obstacle(A, B, fixed_obstacle(Kind)).
handle_failure(bumper(A, B)) :-
    \+ perceive_crowding,
    !,
    record_obstacle(A, B, fixed_obstacle(unseen)).
handle_failure(_).

%!  arrived_by(+Area, -From) is semidet.
%
%   The robot is in Area and entered it from From (the node before Area
%   in its navigation history); fails when the robot is elsewhere or
%   started in Area.  Takes the tick of a query.

arrived_by(Area, From) :-
    query_navigation_history(History),
    append(_, [From, Area], History),
    !.

%!  record_obstacle(+Area, +To, +Description) is det.
%
%   A navigation failed in Area on its way to the passage to To, and the
%   cause is believed to be an obstacle (Description, e.g.
%   fixed_obstacle(obstacle), crowding): record it where it stands.  When
%   the robot entered Area from a neighbour From, the obstacle lies inside
%   Area between the passages to From and To: block_transit/4 believes the
%   transits through Area that cross it blocked, and every passage of Area
%   stays usable from its own side (a room off a corridor is then reached
%   from the corridor's other end).  Otherwise the arc Area-To is cut, as
%   the paper does (arc_add_failure_description/3, set_arc_inaccessible/2):
%   when Area is a cross (a crossing is no place to stand inside: what stops
%   the robot there stands in the passage it was heading for), and when
%   where the obstacle stands is not known (the robot started in Area, or
%   came from To).

record_obstacle(Area, To, Description) :-
    (   \+ node_get_type(Area, cross),
        arrived_by(Area, From),
        From \== To
    ->  block_transit(Area, From, To, Description)
    ;   arc_add_failure_description(Area, To, Description),
        set_arc_inaccessible(Area, To)
    ).

%!  max_rounds(-Max) is det.
%
%   How many rounds rounds_to/2 allows before it gives up.

max_rounds(6).

%!  rounds_to(:Round, +Target) is semidet.
%!  rounds_to(:Round, +Target, +Max) is semidet.
%
%   The round loop of a strategy: until the robot is in Target, run
%   call(Round, Target), one attempt (plan, navigate, react to what went
%   wrong), at most Max times (max_rounds/1 for rounds_to/2).  A round ends in
%   one of three ways: it succeeds (the robot is in Target: done), it fails
%   with the reason again (another round, from where the robot is), or it
%   fails with any other reason (e.g. no_path(From, To)), which ends the
%   loop with that reason.  After Max rounds it fails with gave_up(Max).
%   Before each round the robot's position is checked against Target.

rounds_to(Round, Target) :-
    max_rounds(Max),
    rounds_to(Round, Target, Max).

rounds_to(Round, Target, Max) :-
    round_loop(Round, Target, Max, 0).

round_loop(_, Target, _, _) :-
    query_position(Target),
    !.
round_loop(_, _, Max, Done) :-
    Done >= Max,
    !,
    tactic_fail(gave_up(Done)).
round_loop(Round, Target, Max, Done) :-
    Done1 is Done + 1,
    on_failure(call(Round, Target), again, round_loop(Round, Target, Max, Done1)).

:- multifile sandbox:safe_meta_predicate/1.

sandbox:safe_meta_predicate(idioms:rounds_to/2).
sandbox:safe_meta_predicate(idioms:rounds_to/3).

%!  emergency_wait(-Seconds) is det.
%
%   How long handle_failure/0 waits after an emergency stop.

emergency_wait(6).

%!  reach_stop(+Stop) is semidet.
%
%   Go to Stop, a node or an object: plan the shortest path from where
%   the robot is and navigate along it with start_navigation/2, so that
%   the navigation ends inside the stop's area (at the object's position
%   when the map gives one, else at the area's centre), not at its door.
%   After a failed navigation, handle_failure/0 and plan again from where
%   the robot is, at most reach_attempts/1 times.  Fails with
%   no_path(From, Node) when the map has no path left, or with
%   until_bound(N, _) when every attempt failed.

reach_stop(Stop) :-
    resolve_goal(Stop, Node),
    reach_attempts(N),
    until(stop_attempt(Stop, Node), arrived(Node), N).

stop_attempt(Stop, Node) :-
    query_position(Here)
    then plan_or_fail(shortest_path, Here, Node, Path)
    then start_navigation(Path, Stop)
    then wait_navigation(State)
    then try(( State == failure then handle_failure )).

arrived(Node) :-
    query_state(success),
    query_position(Node).

%!  reach_attempts(-N) is det.
%
%   How many navigations reach_stop/1 tries before it gives a stop up.

reach_attempts(4).

%!  visit_stops(+Stops, -Skipped) is det.
%
%   reach_stop/1 each stop in order; a stop that cannot be reached is
%   skipped (with a say/2 line naming its reason) and the tour goes on
%   from where the robot is.  Skipped lists the stops skipped, in order.

visit_stops([], []).
visit_stops([Stop|Stops], Skipped) :-
    (   tactic(reach_stop(Stop))
    ->  say("reached ~w", [Stop]),
        Skipped = Skipped1
    ;   (   last_failure(Why)
        ->  true
        ;   Why = failed
        ),
        say("skipping ~w: ~q", [Stop, Why]),
        Skipped = [Stop|Skipped1]
    ),
    visit_stops(Stops, Skipped1).

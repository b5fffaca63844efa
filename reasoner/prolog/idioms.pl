:- module(idioms,
          [ resolve_goal/2,                % +Goal, -Node
            plan_or_fail/4,             % +Planner, +From, +To, -Path
            handle_failure/0,
            reach_stop/1,               % +Stop
            visit_stops/2               % +Stops, -Skipped
          ]).
:- use_module(tactics).
:- use_module(library(lists)).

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
%   After a failed navigation, the reactions that need no choice:
%
%     * obstacle(A, B) or bumper(A, B) where perceive_fixed_obstacle/0 sees
%       a fixed obstacle: store fixed_obstacle(Kind) on the arc and believe
%       it inaccessible;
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
    arc_add_failure_description(A, B, fixed_obstacle(Kind)),
    set_arc_inaccessible(A, B).
handle_failure(_).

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

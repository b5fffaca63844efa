:- module(idioms,
          [ resolve_goal/2,                % +Goal, -Node
            plan_or_fail/4,             % +Planner, +From, +To, -Path
            handle_failure/0
          ]).
:- use_module(tactics).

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
%   choice is needed: cut the arc of a fixed obstacle, wait out an
%   emergency stop, else nothing (the caller replans).
%
%     * obstacle(A, B) or bumper(A, B) where perceive_fixed_obstacle/0 sees
%       a fixed obstacle: store fixed_obstacle(Kind) on the arc and believe
%       it inaccessible;
%     * bumper(A, B) that the sonar cannot explain (no fixed obstacle, no
%       crowd, perceive_crowding/0): something below the sonar ring, a low
%       box; store fixed_obstacle(unseen) on the arc and believe it
%       inaccessible (retrying would hit it again);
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
handle_failure(bumper(A, B)) :-
    \+ perceive_crowding,
    !,
    arc_add_failure_description(A, B, fixed_obstacle(unseen)),
    set_arc_inaccessible(A, B).
handle_failure(_).

%!  emergency_wait(-Seconds) is det.
%
%   How long handle_failure/0 waits after an emergency stop.

emergency_wait(6).

/*  branch_perceive_paper.pl -- the paper's branch-and-perceive modality alone (section 4).

    As the paper states it, and nothing more: "plan for all the paths by
    calling all-paths.  Then, by calling the path transformation
    common-subpath it extracts a common subpath, and activates navigation
    to x_1.  Once the mobile robot has reached the cross x_1, it could
    choose the best path by exploiting information acquired from the
    external environment": perceive_fixed_obstacle/0 rules out the paths
    that go on through the arc the robot faces (the one the cheapest path
    takes next), perceive_crowding/0 makes it take the least crowded of
    the paths left; otherwise the cheapest path left.  The chosen path is
    navigated to the end and the result checked with query_state/1, as
    plan_execute.pl does.

    No reaction to failure (section 5): a navigation that fails, on the
    common subpath or on the chosen path, ends the strategy with the
    failure as its reason; nothing is cut, nothing is replanned.
    branch_perceive.pl is this modality with section 5's recovery added
    (it cuts the arc of a fixed obstacle met on the way and plans again).
*/

:- strategy(navigate_to/1,
            "The paper's branch and perceive alone: common subpath, perceive, best path; no recovery.").

%!  max_cost_ratio(-R) is det.
%   How much longer than the shortest a path may be to be one of "all the paths".
max_cost_ratio(3.0).

%!  max_paths(-N) is det.
%   The most paths all_paths/4 returns.
max_paths(20).

%!  navigate_to(+Goal) is semidet.
%   Goal is a node or an object of the map.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    query_position(Here),
    (   Here == Target
    ->  true
    ;   branch(Here, Target)
    ).

%!  branch(+Here, +Target) is semidet.
%   All paths, their common subpath to the branching point, perceive there,
%   the best path on to the target.
branch(Here, Target) :-
    max_cost_ratio(R),
    max_paths(N),
    all_paths(Here, Target, [max_cost_ratio(R), max_paths(N)], Paths),
    (   Paths == []
    ->  tactic_fail(no_path(Here, Target))
    ;   true
    ),
    common_subpath(Paths, Common),
    last(Common, Branching),
    navigate(Common)
    then at_branching(Branching)
    then if_then_else(query_position(Target),
                      true,
                      ( choose(Paths, Branching, Best)
                        then path_to_end(Best, Branching, Rest)
                        then navigate(Rest) )).

%!  navigate(+Path) is semidet.
%   Navigate Path (nothing to do when it is one node) and check the state, as
%   plan_execute.pl does: a failed navigation fails the strategy.
navigate([_]) :- !.
navigate(Path) :-
    start_navigation(Path)
    then wait_navigation(_)
    then query_state(State)
    then succeeded(State).

succeeded(success) :- !.
succeeded(State) :-
    (   query_failure_description(D)
    ->  tactic_fail(navigation(State, D))
    ;   tactic_fail(navigation(State))
    ).

%!  at_branching(+Branching) is semidet.
%   The navigation level said success: the robot should be at the branching
%   point.  A level that stopped elsewhere is not second-guessed by looking
%   for another way: the strategy fails.
at_branching(Branching) :-
    query_position(Where),
    (   Where == Branching
    ->  true
    ;   tactic_fail(not_at_branching(Branching, Where))
    ).

%!  choose(+Paths, +Here, -Best) is semidet.
%   At the branching point: the best path that avoids what is perceived.
choose(Paths, Here, Best) :-
    include(passes_through(Here), Paths, Through),
    (   perceive_fixed_obstacle
    ->  ahead_arc(Through, Here, Ahead),
        exclude(uses_arc(Here, Ahead), Through, Open)
    ;   Open = Through
    ),
    (   Open == []
    ->  tactic_fail(no_open_path(Here))
    ;   perceive_crowding
    ->  least_crowded_of(Open, Best)
    ;   Open = [Best|_]
    ).

passes_through(Here, Path) :-
    memberchk(Here, Path).

%   The arc the robot faces at the branching point: the one the cheapest path
%   takes next.
ahead_arc([Path|_], Here, Next) :-
    nextto(Here, Next, Path).

uses_arc(A, B, Path) :-
    (   nextto(A, B, Path)
    ;   nextto(B, A, Path)
    ), !.

least_crowded_of(Paths, Best) :-
    findall(C-P, (member(P, Paths), path_cost(P, crowding, C)), Pairs),
    keysort(Pairs, [_-Best|_]).

/*  branch_perceive.pl -- plan all paths, go as far as they agree, look, choose (paper, section 4).

    Rather than committing to one path, plan the paths to the target that are
    at most max_cost_ratio/1 times longer than the shortest (all_paths/4),
    extract their common initial subpath (common_subpath/2) and navigate to
    its end.  There, perceive: a fixed obstacle ahead rules out the paths
    that go on through the arc the robot faces; a crowd makes the strategy
    prefer the least crowded of the remaining paths.  Then take the best
    remaining path (they come cheapest first).
*/

:- strategy(navigate_to/1, "Navigate the subpath common to all paths, perceive, choose the best remaining path.").

%!  max_cost_ratio(-R) is det.
%   How much longer than the shortest a path may be to be considered.
max_cost_ratio(3.0).

%!  navigate_to(+Goal) is semidet.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    rounds(branch, Target).

%!  branch(+Target) is semidet.
%   One round (rounds/2): plan, go as far as the paths agree, choose, go on;
%   then another round checks where the robot is.
branch(Target) :-
    query_position(Here),
    max_cost_ratio(R),
    all_paths(Here, Target, [max_cost_ratio(R), max_paths(20)], Paths0),
    (   Paths0 == []
    ->  plan_or_fail(shortest_path, Here, Target, Walk),   % no simple path: the walk round an obstacle
        Paths = [Walk]
    ;   Paths = Paths0
    ),
    common_subpath(Paths, Common),
    last(Common, Branching),
    go_along(Common)
    then if_then_else(( Branching \== Target, query_position(Branching) ),
                      ( choose(Paths, Best) then go_along(Best) ),
                      true)
    then tactic_fail(again).

%!  go_along(+Path) is semidet.
%   Navigate from where the robot is to the end of Path (nothing to do when
%   it is already there).  When the navigation fails, record a fixed
%   obstacle where it stands (handle_failure/0) and succeed all the same: the
%   next round replans from where the robot is.
go_along(Path) :-
    query_position(Here),
    last(Path, End),
    (   Here == End
    ->  true
    ;   path_to_end(Path, Here, Rest)
    ->  start_navigation(Rest)
        then wait_navigation(State)
        then arrived(State, End)
    ;   true                            % not on this path: the next round replans
    ).

arrived(_, End) :-
    query_position(End), !.
arrived(_, _) :-
    handle_failure.

%!  choose(+Paths, -Best) is semidet.
%   At the branching point: the cheapest path that avoids what is perceived.
choose(Paths, Best) :-
    query_position(Here),
    include(passes_through(Here), Paths, Here1),
    (   perceive_fixed_obstacle
    ->  ahead_arc(Here1, Here, Ahead),
        arc_add_failure_description(Here, Ahead, fixed_obstacle(perceived)),
        set_arc_inaccessible(Here, Ahead),
        exclude(uses_arc(Here, Ahead), Here1, Open)
    ;   Open = Here1
    ),
    (   Open == []
    ->  tactic_fail(no_open_path(Here))
    ;   perceive_crowding
    ->  least_crowded_of(Open, Best)
    ;   Open = [Best|_]
    ).

passes_through(Here, Path) :-
    memberchk(Here, Path).

%   The arc the robot faces at the branching point: the one the cheapest
%   path takes next.
ahead_arc([Path|_], Here, Next) :-
    nextto(Here, Next, Path).

uses_arc(A, B, Path) :-
    (   nextto(A, B, Path)
    ;   nextto(B, A, Path)
    ), !.

least_crowded_of(Paths, Best) :-
    findall(C-P, (member(P, Paths), path_cost(P, crowding, C)), Pairs),
    keysort(Pairs, [_-Best|_]).

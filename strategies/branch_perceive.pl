/*  branch_perceive.pl -- plan all paths, go as far as they agree, look, choose (paper, section 4).

    Rather than committing to one path, plan the paths to the target that are
    at most max_cost_ratio/1 times longer than the shortest (all_paths/4),
    extract their common initial subpath (common_subpath/2) and navigate to
    its end.  There, perceive the arc the cheapest path takes next
    (perceive_arc/3): blocked by something fixed, it is cut and the paths
    through it are ruled out, and the next cheapest is judged the same way;
    crowded, the cheapest path avoiding it is preferred; clear, or too far
    to tell, the path is taken.  The robot then goes on as far as the paths
    that take that arc agree, and branches again there (descend/4); an arc
    that was too far to tell is watched while the robot drives towards it
    (watch_go/3), and the navigation killed if it turns out blocked.
*/

:- strategy(navigate_to/1, "Navigate the subpath common to all paths, perceive, choose the best remaining path.").

%!  max_cost_ratio(-R) is det.
%   How much longer than the shortest a path may be to be considered.
max_cost_ratio(3.0).

%!  navigate_to(+Goal) is semidet.
navigate_to(Goal) :-
    resolve_goal(Goal, Target),
    rounds_to(branch, Target).

%!  branch(+Target) is semidet.
%   One round (rounds_to/2): plan, go as far as the paths agree, choose, go on;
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
                      ( choose(Paths, Best, What) then descend(Paths, Best, What, Target) ),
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

%!  descend(+Paths, +Best, +What, +Target) is semidet.
%   From a branching point, go along Best as far as the open paths that
%   take Best's next arc agree (their common subpath), and branch again
%   there: perceive, choose, descend.  So the robot looks at every point
%   where its candidate paths part, not only the first.  When What, the
%   view of Best's next arc, was unknown (too far for the sonar), the robot
%   keeps looking at that arc as it drives towards it (watch_go/3).  A
%   navigation that ends elsewhere stops the descent (the next round
%   replans).
descend(Paths, Best, What, Target) :-
    query_position(Here),
    nextto(Here, Next, Best),
    include(takes_arc(Here, Next), Paths, Along0),
    include(open_path, Along0, Along1),
    maplist(rest_from(Here), Along1, Along),
    common_subpath(Along, Common),
    last(Common, Branching),
    (   What == unknown
    ->  watch_go(Common, Here, Next)
    ;   go_along(Common)
    )
    then if_then_else(( Branching \== Target, query_position(Branching) ),
                      ( choose(Along, Best1, What1) then descend(Along, Best1, What1, Target) ),
                      true).

%!  watch_go(+Path, +Here, +Next) is semidet.
%   Navigate Path (it starts in Here, its next arc is Here-Next) and, while
%   the robot is still in Here, perceive that arc again and again
%   (perceive_arc/3 observes for 1 s as the robot drives on): once it is
%   seen clear, or the robot has left Here, let the navigation end as
%   go_along/1 does.  Seen fixed, the robot stops (suspend_navigation/0)
%   and looks again at rest; confirmed, the navigation is killed and the
%   arc cut, before the robot reaches the obstacle: the next round replans
%   from Here.  Not confirmed, the navigation goes on.
watch_go([Here, Next|Rest], Here, Next) :-
    !,
    last([Next|Rest], End),
    start_navigation([Here, Next|Rest])
    then watch(Here, Next, End).
watch_go(Path, _, _) :-
    go_along(Path).

watch(Here, Next, End) :-
    query_state(State),
    (   State == navigating,
        query_position(Here)
    ->  perceive_arc(Here, Next, What),
        watched(What, Here, Next, End)
    ;   wait_navigation(Final)
        then arrived(Final, End)
    ).

watched(fixed, Here, Next, End) :-
    query_state(navigating),
    !,
    suspend_navigation,
    perceive_arc(Here, Next, Again),
    (   Again == fixed
    ->  kill_navigation,
        arc_add_failure_description(Here, Next, fixed_obstacle(perceived)),
        set_arc_inaccessible(Here, Next)
    ;   restart_navigation,
        watch(Here, Next, End)
    ).
watched(clear, _, _, End) :-
    !,
    wait_navigation(Final)
    then arrived(Final, End).
watched(_, Here, Next, End) :-
    watch(Here, Next, End).

takes_arc(A, B, Path) :-
    nextto(A, B, Path), !.

rest_from(Here, Path, Rest) :-
    path_to_end(Path, Here, Rest).

%   A path none of whose arcs is believed inaccessible now.
open_path([_]).
open_path([A, B|Rest]) :-
    arc_accessible(A, B),
    open_path([B|Rest]).

%!  choose(+Paths, -Best, -What) is semidet.
%   At the branching point: the cheapest path whose next arc is not seen
%   blocked, judged arc by arc with perceive_arc/3 (the arc each path
%   actually takes next, wherever it lies around the robot: the sonar ring
%   sees all round, as far as its range allows); What is how its next arc
%   looked.
choose(Paths, Best, What) :-
    query_position(Here),
    include(passes_through(Here), Paths, Here1),
    judge(Here1, Here, Best-What).

%!  judge(+Paths, +Here, -Best) is semidet.
%   Paths come cheapest first.  The arc the first one takes next is
%   perceived: fixed cuts it (stored, believed inaccessible) and drops every
%   path through it; crowded prefers the cheapest path that avoids it, if
%   one is open; clear or unknown (too far to tell) takes the path.
judge([], Here, _) :-
    tactic_fail(no_open_path(Here)).
judge([Path|Paths], Here, Best) :-
    next_arc(Path, Here, Next),
    perceive_arc(Here, Next, What),
    judged(What, Here, Next, Path, Paths, Best).

%   judged(+What, +Here, +Next, +Path, +Paths, -Best-View)

judged(fixed, Here, Next, _, Paths, Best) :-
    !,
    arc_add_failure_description(Here, Next, fixed_obstacle(perceived)),
    set_arc_inaccessible(Here, Next),
    exclude(uses_arc(Here, Next), Paths, Open),
    judge(Open, Here, Best).
judged(crowded, Here, Next, Path, Paths, Best) :-
    exclude(uses_arc(Here, Next), Paths, Others),
    Others \== [],
    !,
    (   judge(Others, Here, Best0)
    ->  Best = Best0
    ;   Best = Path-crowded
    ).
judged(What, _, _, Path, _, Path-What).

passes_through(Here, Path) :-
    memberchk(Here, Path).

%   The arc a path takes next from the node the robot is in.
next_arc(Path, Here, Next) :-
    nextto(Here, Next, Path).

uses_arc(A, B, Path) :-
    (   nextto(A, B, Path)
    ;   nextto(B, A, Path)
    ), !.

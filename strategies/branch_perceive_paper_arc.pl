/*  branch_perceive_paper_arc.pl -- the paper's branch-and-perceive alone, looking along each arc.

    branch_perceive_paper.pl with one change, the perception: at the
    branching point it looks along the arc each path takes next
    (perceive_arc/3, the sonar ring all round, as far as its range allows)
    instead of straight ahead (perceive_fixed_obstacle/0,
    perceive_crowding/0, which read the sonar the way the robot faces).
    The paths come cheapest first; the next arc of the first is judged:
    fixed rules out every path through it and the next is judged; crowded
    prefers the cheapest path avoiding it, if one is left; clear or unknown
    (too far to tell) takes the path.  The rest is as the paper states it:
    one branching point, the chosen path navigated to the end, the result
    checked with query_state/1, and no reaction to a failed navigation
    (section 5).  docs/experiments.md compares the two, to tell what the
    modality does from what its perception does.
*/

:- strategy(navigate_to/1,
            "The paper's branch and perceive alone, looking along each arc (perceive_arc/3); no recovery.").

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
%   At the branching point: the cheapest path whose next arc is not seen
%   blocked (judge/3).
choose(Paths, Here, Best) :-
    include(passes_through(Here), Paths, Through),
    judge(Through, Here, Best).

%!  judge(+Paths, +Here, -Best) is semidet.
%   Paths come cheapest first; the arc the first takes next is perceived.
judge([], Here, _) :-
    tactic_fail(no_open_path(Here)).
judge([Path|Paths], Here, Best) :-
    nextto(Here, Next, Path),
    perceive_arc(Here, Next, What),
    judged(What, Here, Next, Path, Paths, Best).

judged(fixed, Here, Next, _, Paths, Best) :-
    !,
    exclude(uses_arc(Here, Next), Paths, Open),
    judge(Open, Here, Best).
judged(crowded, Here, Next, Path, Paths, Best) :-
    exclude(uses_arc(Here, Next), Paths, Others),
    Others \== [],
    !,
    (   judge(Others, Here, Best0)
    ->  Best = Best0
    ;   Best = Path
    ).
judged(_, _, _, Path, _, Path).

passes_through(Here, Path) :-
    memberchk(Here, Path).

uses_arc(A, B, Path) :-
    (   nextto(A, B, Path)
    ;   nextto(B, A, Path)
    ), !.

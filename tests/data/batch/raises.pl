/*  raises.pl -- test data for the batch runner: a strategy whose run ends in error.

    It asks a planner about a node the map does not have: the Python planner
    raises, the bridge turns it into existence_error(node, no_such_node), and
    the run's outcome is error.
*/

:- strategy(navigate_to/1, "Plan to a node that does not exist (batch test data: ends in error).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    query_position(Here),
    shortest_path(Here, no_such_node, _).

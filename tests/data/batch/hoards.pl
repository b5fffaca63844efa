/*  hoards.pl -- test data for the caps: a strategy that makes the Python side outgrow the memory cap.

    It stores the same 1 MB failure description on an arc again and again: each
    copy is kept by the map (Python), until an allocation fails under the memory
    cap; the primitive's MemoryError is resource_error(memory), which ends the run
    as error with reason memory_limit(...).
*/

:- strategy(navigate_to/1, "Store a 1 MB failure description forever (caps test data: memory cap).").

%!  navigate_to(+Goal) is det.
navigate_to(_Goal) :-
    query_position(Here),
    node_get_accessible_nodes(Here, [Next|_]),
    length(Xs, 1000000),
    maplist(=(x), Xs),
    atomic_list_concat(Xs, Big),
    hoard(Here, Next, big(Big)).

hoard(A, B, Description) :-
    arc_add_failure_description(A, B, Description),
    hoard(A, B, Description).

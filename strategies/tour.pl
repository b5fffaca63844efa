/*  An ordered tour: visit the stops in the order given.

    The scenario's goal is a list of stops (nodes or objects), e.g.
    goal: [medicine_cabinet, bed_102, bed_101]; the entry point is called
    with the list.  Each leg is planned from where the robot is and ends
    inside the stop's area (at the object's position when the map gives
    one); after a failed navigation the failure is handled (an obstacle's
    arc cut, an emergency stop waited out) and the rest is planned again
    from where the robot is.  A stop that cannot be reached is skipped, and
    the tour goes on; it then fails with skipped_stops(Skipped).
*/

:- strategy(navigate_to/1, "Visit the stops in order; skip and report the stops that cannot be reached.").

navigate_to(Stops) :-
    must_be(list, Stops),
    length(Stops, N),
    say("tour of ~d stops: ~w", [N, Stops]),
    visit_stops(Stops, Skipped),
    (   Skipped == []
    ->  say("tour done: every stop reached")
    ;   say("tour done: skipped ~w", [Skipped]),
        tactic_fail(skipped_stops(Skipped))
    ).

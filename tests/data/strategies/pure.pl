% A strategy that uses only the tactic language and built-ins (for plunit).
:- strategy(go_to/1, "Count to the target, one step at a time.").

go_to(N) :-
    until(step, reached(N), 50).

step :- flag(pure_steps, K, K + 1).
reached(N) :- flag(pure_steps, K, K), K >= N.

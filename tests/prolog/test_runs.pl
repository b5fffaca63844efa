/*  plunit tests of runs of an entry point (reasoner/prolog/runs.pl): outcomes,
    the limits that end a run, halt, driven by
    the scripted primitives of tests/prolog/scripted.pl.

    Run: swipl -q -g run_tests -t halt tests/prolog/test_runs.pl
*/

:- use_module(library(plunit)).
:- ensure_loaded(scripted).

:- begin_tests(run_entry).

test(success, [true(O-R == success-"")]) :-
    script([ok]),
    run_entry(act(a), [], O, R).

test(failure, [true(O-R == failure-"not_arrived(x_wc)")]) :-
    script([ok]),
    run_entry(act(a) then tactic_fail(not_arrived(x_wc)), [], O, R).

test(error_message, [true(O == error)]) :-
    script([]),
    run_entry(tactic(no_such_pred(1)), [], O, R),
    contains(R, "no_such_pred/1").

test(inference_limit, [true(O-R == timeout-"inference limit of 100,000 exceeded")]) :-
    limited_run(tactic(loop), [inference_limit(100000)], O, R).

test(wall_limit, [true(O-R == timeout-"wall-clock limit of 0.3 s exceeded")]) :-
    limited_run(tactic(loop), [wall_limit(0.3)], O, R).

test(limits_cannot_be_caught, [true(Os == [timeout-"inference limit of 100,000 exceeded",
                                           timeout-"wall-clock limit of 0.3 s exceeded"])]) :-
    limited_run(tactic(swallow), [inference_limit(100000)], O1, R1),
    limited_run(tactic(swallow), [wall_limit(0.3)], O2, R2),
    Os = [O1-R1, O2-R2].

test(aborted_run_closes_its_nodes, [true(Outs == [error-"tacnav_timeout(wall_time(0.3))",
                                                  error-"tacnav_timeout(wall_time(0.3))"])]) :-
    limited_run(tactic(swallow) then true, [wall_limit(0.3)], timeout, _),
    findall(O-R, trace_record(_, _, _, _, O, R, _, _, _, _), Outs).

test(own_smaller_inference_limit_is_the_strategy_s, [true(O == success)]) :-
    limited_run(tactic((call_with_inference_limit(loop, 10000, IR), IR == inference_limit_exceeded)),
                [inference_limit(1000000)], O, _).

test(sim_time_limit, [true(O-Outs == timeout-[error, success, success, success])]) :-
    set_clock(0.0),
    run_entry(repeat(1000, spin(10)), [sim_time_limit(2.5)], O, R),
    contains(R, "simulated-time limit of 2.5 s"),
    findall(Out, trace_node(_, _, _, _, Out, _, _, _, _, _), Outs),
    set_clock(0.0).

test(goal_text, [true(O == success)]) :-
    run_entry_text("X = 1 then X == 1", user, [], O, _).

test(goal_text_syntax, [true(O == error)]) :-
    run_entry_text("foo(", user, [], O, R),
    R \== "".

test(fresh_trace, [true(N == 1)]) :-
    run_entry(true, [], _, _),
    run_entry(true, [], _, _),
    aggregate_all(count, trace_node(_, _, _, _, _, _, _, _, _, _), N).

:- end_tests(run_entry).

/*  plunit tests of the message collection (reasoner/prolog/messages.pl):
    what collect_messages/3 keeps, what it lets through, nesting, errors.

    Run: swipl -q -g run_tests -t halt tests/prolog/test_messages.pl
*/

:- use_module('../../reasoner/prolog/messages').
:- use_module(library(plunit)).
:- use_module(library(lists)).

:- multifile prolog:message//1.
prolog:message(test_says(X)) --> [ 'says ~w'-[X] ].

kinds(Ms, Ks) :-
    findall(K-T, member(message(K, T, _, _), Ms), Ks).

:- begin_tests(collect_messages).

test(kept_in_order, [true(Ks == [error-test_says(1), warning-test_says(2)])]) :-
    collect_messages(( print_message(error, test_says(1)), print_message(warning, test_says(2)) ),
                     [error, warning], Ms),
    kinds(Ms, Ks).

test(other_kinds_printed, [true(Ks == [error-test_says(1)])]) :-
    with_output_to(string(_),
                   collect_messages(( print_message(error, test_says(1)),
                                      print_message(informational, test_says(2)) ),
                                    [error], Ms)),
    kinds(Ms, Ks).

test(lines_and_place, [true(Lines-Where == ['says ~w'-[3]]-none)]) :-
    collect_messages(print_message(error, test_says(3)), [error], [message(error, _, Lines, Where)]).

test(nested_innermost_gets_them, [true(Outer-Inner == [error-test_says(b)]-[error-test_says(a)])]) :-
    collect_messages(( collect_messages(print_message(error, test_says(a)), [error], Ms1),
                       print_message(error, test_says(b)) ),
                     [error], Ms2),
    kinds(Ms1, Inner),
    kinds(Ms2, Outer).

test(failure_counts_as_done, [true(Ks == [error-test_says(f)])]) :-
    collect_messages(( print_message(error, test_says(f)), fail ), [error], Ms),
    kinds(Ms, Ks).

test(exception_passes_on, [error(existence_error(thing, x))]) :-
    collect_messages(( print_message(error, test_says(e)), existence_error(thing, x) ), [error], _).

test(nothing_left_behind, [true(N == 0)]) :-
    catch(collect_messages(( print_message(error, test_says(z)), throw(stop) ), [error], _), stop, true),
    aggregate_all(count, tacnav_messages:collected(_, _), N).

:- end_tests(collect_messages).

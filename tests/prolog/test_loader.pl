/*  plunit tests of the strategy loader (reasoner/prolog/loader.pl): loading
    and vetting a file, where a sandboxed file's terms would land, and the
    fresh module it is loaded into.

    Run: swipl -q -g run_tests -t halt tests/prolog/test_loader.pl
*/

:- use_module('../../reasoner/prolog/tactics').
:- use_module('../../reasoner/prolog/loader').
:- use_module(library(plunit)).
:- use_module(library(lists)).

refused(Term, Why) :-
    strategy_loader:sandbox_term_refusal(Term, sb, Why).

%   strategy_file(+Text, -File)
%
%   A strategy file holding Text, in a fresh temporary file.

strategy_file(Text, File) :-
    tmp_file_stream(text, File, S),
    format(S, "~s", [Text]),
    close(S).

load(Text, Options, Problems, Module) :-
    strategy_file(Text, File),
    load_strategy(File, Options, _, Problems),
    strategy_loader:loaded_strategy(File, Module).

:- begin_tests(where_terms_land).

test(qualified_head, Why == clause_elsewhere(tacnav, sim_time/1)) :-
    refused((tacnav:sim_time(_) :- true), Why).
test(nested_head, Why == clause_elsewhere(tacnav, sim_time/1)) :-
    refused((sb:tacnav:sim_time(_) :- true), Why).
test(qualified_clause, Why == clause_elsewhere(tacnav, sim_time/1)) :-
    refused(sb:(tacnav:sim_time(_) :- true), Why).
test(ssu_head, Why == clause_elsewhere(tacnav, sim_time/1)) :-
    refused((tacnav:sim_time(_), true => true), Why).
test(dcg_head_with_pushback, Why == clause_elsewhere(prolog, message/3)) :-
    refused((prolog:message(x), [a] --> []), Why).
test(variable_module, Why = clause_elsewhere(_, foo/1)) :-
    refused((_:foo(_) :- true), Why).
test(fact_of_another_module, Why == clause_elsewhere(user, portray/1)) :-
    refused(user:portray(_), Why).
test(in_a_list, Why == clause_elsewhere(tacnav, sim_time/1)) :-
    refused([ok, sb:tacnav:sim_time(1)], Why).
test(own_clauses_pass, fail) :-
    (   refused((foo(X) :- call(X)), _)
    ;   refused(sb:foo, _)
    ;   refused((sb:foo --> []), _)
    ).
test(goal_expansion, Why == expansion_rule(goal_expansion/2)) :-
    refused((goal_expansion(a, b) :- true), Why).
test(goal_expansion_as_dcg, Why == expansion_rule(goal_expansion/4)) :-
    refused((goal_expansion(_, _) --> []), Why).
test(expansion_fact_asserted, Why == expansion_directive(term_expansion)) :-
    refused((:- assertz(term_expansion(a, b))), Why).
test(own_declaration_passes, fail) :-
    refused((:- dynamic((sb:foo/1, bar/2))), _).
test(declaration_elsewhere, Why == declaration_elsewhere(dynamic, user:foo/1)) :-
    refused((:- dynamic((sb:user:foo/1))), Why).
test(qualified_declaration, Why = declaration_elsewhere(multifile, tacnav:_)) :-
    refused((:- tacnav:multifile(sim_time/1)), Why).
test(module_of_the_system, Why == existing_module(lists)) :-
    refused((:- module(lists, [])), Why).
test(library_module_not_loaded, Why == existing_module(csv)) :-
    \+ current_module(csv),
    refused((:- module(csv, [])), Why).
test(new_module_name_passes, fail) :-
    refused((:- module(tacnav_test_surely_new, [go/0])), _).
test(qualified_module_declaration, Why = module_declaration(_)) :-
    refused((:- sb:module(tacnav_test_surely_new, [])), Why).
test(dialect, Why == dialect(yap)) :-
    refused((:- expects_dialect(yap)), Why).
test(dialect_swi_passes, fail) :-
    refused((:- expects_dialect(swi)), _).

:- end_tests(where_terms_land).

:- begin_tests(fresh_module).

test(reused_when_free, [M1-M2 == tacnav_sandbox-tacnav_sandbox]) :-
    load(":- strategy(go/0, \"Go.\").\ngo.\n", [sandbox(true), exclusive(true)], [], M1),
    load(":- strategy(go/0, \"Go.\").\ngo.\n", [sandbox(true), exclusive(true)], [], M2).
test(another_while_in_use, [M2 == tacnav_sandbox_2]) :-
    load(":- strategy(go/0, \"Go.\").\ngo.\n", [sandbox(true), exclusive(true)], [], _),
    load(":- strategy(go2/0, \"Go.\").\ngo2.\n", [sandbox(true)], [], M2).
test(reloaded_into_the_same, [M1-M2 == tacnav_sandbox-tacnav_sandbox]) :-
    strategy_file(":- strategy(go/0, \"Go.\").\ngo.\n", File),
    load_strategy(File, [sandbox(true), exclusive(true)], _, []),
    strategy_loader:loaded_strategy(File, M1),
    load_strategy(File, [sandbox(true)], _, []),
    strategy_loader:loaded_strategy(File, M2).
test(made_again, [true(\+ predicate_property(tacnav_sandbox:helper, defined))]) :-
    load(":- strategy(go/0, \"Go.\").\ngo.\nhelper.\n", [sandbox(true), exclusive(true)], [], _),
    load(":- strategy(go/0, \"Go.\").\ngo.\n", [sandbox(true), exclusive(true)], [], _).
test(module_option_refused, [error(domain_error(trusted_load_option, module(user)))]) :-
    strategy_file("go.\n", File),
    load_strategy(File, [sandbox(true), module(user)], _, _).
test(operators_of_a_new_module, [Ps == []]) :-
    load(":- module(tacnav_test_surely_new, [go/0, op(700, xfx, ===>)]).\n\c
          :- strategy(go/0, \"Go.\").\ngo :- a ===> b.\na ===> b.\n",
         [sandbox(true), exclusive(true)], Ps, _),
    \+ current_module(tacnav_test_surely_new).

:- end_tests(fresh_module).

:- begin_tests(trusted_files).

test(module_user_is_one_problem, [Line-Start == 1-"a strategy file cannot declare module user"]) :-
    load(":- module(user, []).\n:- strategy(go/0, \"Go.\").\ngo.\n", [exclusive(true)],
         [problem(error, _, Line, Text)], user),
    sub_string(Text, 0, 42, _, Start).
test(a_module_file_still_loads, [Ps == []]) :-
    load(":- module(tacnav_test_trusted, [trusted_go/0]).\n\c
          :- strategy(trusted_go/0, \"Go.\").\ntrusted_go.\n",
         [exclusive(true)], Ps, _),
    predicate_property(tacnav_test_trusted:trusted_go, defined).

:- end_tests(trusted_files).

:- begin_tests(leaks).

%   A clause outside the module is refused before it is stored; should one
%   get there all the same, leak_problems/3 reports it and unloads the file.
%   A trusted load (no vetting) puts one there for the test.

test(reported_and_unloaded, [true(\+ predicate_property(tacnav_test_leak:foo, defined))]) :-
    strategy_file("go.\ntacnav_test_leak:foo.\n", File),
    load_files(user:File, [silent(true)]),
    predicate_property(tacnav_test_leak:foo, number_of_clauses(1)),
    strategy_loader:leak_problems(File, user, Ps),
    assertion(Ps = [problem(error, File, 2, _)]).

:- end_tests(leaks).

contains(String, Part) :-
    sub_string(String, _, _, _, Part),
    !.

:- begin_tests(strategy_files).

data(Name, File) :-
    source_file(user:tests_marker, This),
    file_directory_name(This, Dir),
    atomic_list_concat([Dir, '/../data/strategies/', Name], File0),
    absolute_file_name(File0, File).

test(good, [true(PIs-Errors == [go_to/1]-[])]) :-
    data('pure.pl', F),
    load_strategy(F, [module(t_good)], Entries, Problems),
    findall(PI, member(entry(PI, _, _), Entries), PIs),
    findall(P, (member(P, Problems), P = problem(error, _, _, _)), Errors).

test(syntax_error, [true(Line == 6)]) :-
    data('syntax_error.pl', F),
    load_strategy(F, [module(t_syntax)], _, Problems),
    member(problem(error, F1, Line, Text), Problems),
    contains(Text, "Syntax error"),
    !,
    F1 == F.

test(undefined, [true(Line-Text == 7-"call to undefined procedure plan_route/3")]) :-
    data('undefined.pl', F),
    load_strategy(F, [module(t_undef)], _, Problems),
    memberchk(problem(error, _, Line, Text), Problems).

test(missing_file, [true(Kind == error)]) :-
    load_strategy('/nonexistent/x.pl', [], [], [problem(Kind, _, 0, _)]).

:- end_tests(strategy_files).

tests_marker.

% stand-ins for two primitives, so that only plan_route/3 is undefined
query_position(reception).
start_navigation(_).

:- module(strategy_loader,
          [ strategy/2,                 % +Name/Arity, +Doc
            strategy_entry/5,           % ?File, ?Line, ?Module, ?Name/Arity, ?Doc
            loaded_strategy/2,          % ?File, ?Module
            load_strategy/4             % +File, +Options, -Entries, -Problems
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(aggregate)).
:- use_module(library(option)).
:- use_module(library(error)).
:- use_module(library(sandbox)).
:- use_module(library(prolog_codewalk)).
:- use_module(library(readutil)).
:- use_module(trace, [message_line/2, term_short_text/2]).
:- use_module(messages).

/** <module> Strategy files: loaded and vetted before anything runs

A strategy file declares its entry points with the directive strategy/2
and is loaded with load_strategy/4, which reports, with file:line, every
syntax error, every error in a directive, every declared entry point that
is not defined and every call to an undefined predicate.  An untrusted
file is loaded with library(sandbox) into a module the loader creates
fresh (as pengines do), every term vetted where it would land, and every
entry point vetted with safe_goal/1.

This module is the engine's plumbing, but for strategy/2, which strategy
files call (tactics.pl exports it to them).
*/

:- dynamic
    strategy_entry/5,
    collecting/1,
    collected/4,
    loaded_strategy/2.

                 /*******************************
                 *      STRATEGY FILES          *
                 *******************************/

%!  strategy(+NameArity, +Doc) is det.
%
%   Directive: declare an entry point of the strategy file being loaded,
%   e.g. `:- strategy(navigate_to/1, "Plan, execute, react to failures.").`

strategy(PI, Doc) :-
    must_be(ground, PI),
    (   PI = Name/Arity,
        atom(Name),
        integer(Arity),
        Arity >= 0
    ->  true
    ;   type_error(predicate_indicator, PI)
    ),
    (   string(Doc)
    ->  DocS = Doc
    ;   atom(Doc)
    ->  atom_string(Doc, DocS)
    ;   type_error(string, Doc)
    ),
    (   source_location(File, Line)
    ->  true
    ;   File = user, Line = 0
    ),
    (   prolog_load_context(module, M)
    ->  true
    ;   M = user
    ),
    retractall(strategy_entry(File, _, _, PI, _)),
    assertz(strategy_entry(File, Line, M, PI, DocS)).

%!  strategy_entry(?File, ?Line, ?Module, ?NameArity, ?Doc) is nondet.
%
%   The entry points declared with strategy/2: the file and line of the
%   declaration, the module it was loaded into, and its documentation
%   (a string).  Dynamic: loading a file again replaces its entries.

:- multifile sandbox:safe_primitive/1.

sandbox:safe_primitive(strategy_loader:strategy(_, _)).

%!  load_strategy(+File, +Options, -Entries, -Problems) is det.
%
%   Load and vet a strategy file without running anything.  Options:
%
%     - sandbox(Bool): load with library(sandbox) into a module of our
%       own choosing and vet each entry point with safe_goal/1 (below);
%     - module(M): the module a module-less file is loaded into, for a
%       trusted file only (default `user`); a sandboxed file has its own;
%     - exclusive(Bool) (default `false`): `true` first unloads the
%       strategy files loaded before into the same module (for a
%       sandboxed file: every sandboxed strategy), so that no predicate of
%       an earlier strategy lingers.
%
%   Entries is a list of `entry(Name/Arity, Doc, Line)`; Problems a list
%   of `problem(Kind, File, Line, Text)`, Kind `error` or `warning`, in
%   file order: messages printed while loading (syntax errors, refused
%   directives, ...), declared entry points that are not defined, calls to
%   undefined predicates, sandbox refusals.  The file is fine if Problems
%   holds no error.
%
%   *Sandboxed files* are loaded as SWI-Prolog's pengines load untrusted
%   code: into a module the loader creates fresh (`tacnav_sandbox`, or
%   `tacnav_sandbox_N` while earlier sandboxed strategies are still
%   loaded), never into a module the file names, and every term of the
%   file is vetted where it would land, before it is stored or run (see
%   sandbox_term_refusal/3):
%
%     - a module/2 (or module/3) declaration that names an existing
%       module (system, user, a library module, tacnav, tactics, prolog,
%       sandbox, ...) is refused; one that names a new module is ignored
%       (the file is loaded into the fresh module; the operators of its
%       export list are declared there, the rest of the list means
%       nothing);
%     - a clause whose head is qualified with any other module, at any
%       depth (`tacnav:sim_time(_) :- ...`, `M:tacnav:p :- ...`, SSU
%       `=>` and DCG `-->` rules alike), is refused;
%     - a declaration (dynamic, multifile, discontiguous, table,
%       meta_predicate, ...) of a predicate of another module is refused;
%     - term_expansion/2,4 and goal_expansion/2,4 are refused, whether as
%       clauses or as directives that mention them: they would rewrite the
%       file after it has been vetted;
%     - expects_dialect/1 (other than `swi`) is refused: it loads a
%       dialect library from inside the sandbox;
%     - the condition of `:- if(G)` and `:- elif(G)` must pass
%       safe_goal/1 (SWI-Prolog runs it before any term expansion);
%     - every other directive, initialization/1 goal and expansion is
%       vetted by library(sandbox) itself.
%
%   A clause of the file found outside the fresh module after loading
%   (which the checks above should make impossible) is an error too, and
%   the file is unloaded.  The sandboxed_load flag is restored however the
%   load ends.  A trusted file may be a module file, but may not declare
%   module `user` or `system` (a module-less file is loaded into user).

load_strategy(File0, Options, Entries, Problems) :-
    absolute_file_name(File0, File, [file_type(prolog), access(read), file_errors(fail)]),
    !,
    option(sandbox(SB), Options, false),
    option(exclusive(Excl), Options, false),
    (   SB == true
    ->  (   option(module(M0), Options)
        ->  domain_error(trusted_load_option, module(M0))
        ;   true
        ),
        (   Excl == true
        ->  unload_sandboxed_strategies
        ;   loaded_strategy(File, OldM),    % loaded before: its module may be reused
            sandbox_module(OldM)
        ->  retractall(loaded_strategy(File, _)),
            retractall(strategy_entry(File, _, _, _, _)),
            forget_file(File)
        ;   true
        ),
        fresh_sandbox_module(M)
    ;   option(module(M), Options, user),
        (   Excl == true
        ->  unload_other_strategies(File, M)
        ;   true
        )
    ),
    (   source_file_property(File, load_context(OldM, _, _)),
        OldM \== M
    ->  forget_file(File)               % loaded before into another module
    ;   true
    ),
    retractall(loaded_strategy(File, _)),
    assertz(loaded_strategy(File, M)),
    retractall(strategy_entry(File, _, _, _, _)),
    retractall(collected(_, _, _, _)),
    load_vetted(File, M, SB),
    findall(P, collected(P), LoadProblems1),
    (   SB == true
    ->  leak_problems(File, M, Leaks),
        append(LoadProblems1, Leaks, LoadProblems0)
    ;   LoadProblems0 = LoadProblems1
    ),
    exclude(silent_problem(LoadProblems0), LoadProblems0, LoadProblems),
    findall(entry(PI, Doc, Line), strategy_entry(File, Line, _, PI, Doc), Entries),
    (   memberchk(problem(error, _, _, _), LoadProblems)
    ->  EntryProblems = [],             % consequences of the load errors
        Undefined = []
    ;   entry_problems(File, M, EntryProblems),
        undefined_problems(File, Undefined)
    ),
    (   SB == true,
        \+ memberchk(problem(error, _, _, _), LoadProblems)
    ->  sandbox_problems(File, M, Refused)
    ;   Refused = []
    ),
    append([LoadProblems, EntryProblems, Undefined, Refused], All),
    sort(0, @<, All, Sorted0),
    sort_problems(Sorted0, Problems).
load_strategy(File0, _, [], [problem(error, File0, 0, Text)]) :-
    format(string(Text), "no such strategy file: ~w", [File0]).

%   load_vetted(+File, +Module, +Sandboxed)
%
%   Load File into Module, collecting the messages printed meanwhile
%   (tacnav_messages:collect_messages/3) as problems.  A
%   sandboxed load is vetted term by term (user:term_expansion/4 and
%   user:goal_expansion/2 below, while sandbox_loading(Module) holds) and
%   is given the option module(Module), so that SWI-Prolog itself ignores
%   any module header that got past the vetting.  The flag sandboxed_load
%   is restored even when an exception leaves load_files/2 (SWI-Prolog
%   9.0 leaves it set, which makes every later trusted load fail).

load_vetted(File, M, SB) :-
    current_prolog_flag(sandboxed_load, OldSB),
    (   SB == true
    ->  Opts = [sandboxed(true), if(true), module(M)]
    ;   Opts = [sandboxed(false), if(true)]
    ),
    setup_call_cleanup(
        ( asserta(collecting(File)),
          (   SB == true
          ->  asserta(sandbox_loading(M))
          ;   true
          )
        ),
        collect_messages(
            ( b_setval('$term', []),    % what prolog_load_context(term, _) reads
              catch(@(load_files(M:File, Opts), M), E, collect_exception(File, E))
            ),
            [error, warning], Messages),
        ( retractall(sandbox_loading(_)),
          retractall(collecting(File)),
          set_prolog_flag(sandboxed_load, OldSB)
        )),
    forall(member(Message, Messages), collect_message(File, Message)).

unload_other_strategies(File, M) :-
    forall(( loaded_strategy(Other, M),
             Other \== File
           ),
           ( retractall(loaded_strategy(Other, M)),
             retractall(strategy_entry(Other, _, _, _, _)),
             forget_file(Other)
           )).

%   unload_sandboxed_strategies
%
%   Unload every strategy file loaded into a sandbox module, so that the
%   modules can be destroyed and made afresh.

unload_sandboxed_strategies :-
    forall(( loaded_strategy(Other, M),
             sandbox_module(M)
           ),
           ( retractall(loaded_strategy(Other, M)),
             retractall(strategy_entry(Other, _, _, _, _)),
             forget_file(Other)
           )).

%   forget_file(+File)
%
%   Unload File so that it can be loaded into another module: SWI-Prolog
%   refuses to load a module-less file into a second module, and
%   unload_file/1 keeps the file's load context, so it is cleared too
%   (an internal of boot/init.pl; harmless where it does not exist).

forget_file(File) :-
    unload_file(File),
    catch(retractall(system:'$load_context_module'(File, _, _)), _, true).

%   fresh_sandbox_module(-Module)
%
%   A module for a sandboxed file, that nothing else uses: the first of
%   tacnav_sandbox, tacnav_sandbox_2, ... that either does not exist or
%   is one we made before and that no loaded strategy uses any more (it
%   is destroyed and made again, so that nothing of an earlier file, no
%   clause, flag or operator, is left in it).  Reusing the name keeps the
%   messages that name the module the same from run to run.

fresh_sandbox_module(M) :-
    between(1, inf, I),
    sandbox_module_name(I, M),
    (   sandbox_module(M)
    ->  \+ loaded_strategy(_, M),
        destroy_sandbox_module(M)
    ;   \+ current_module(M)
    ),
    !,
    set_module(M:class(temporary)),     % so that it can be destroyed
    retractall(sandbox_module(M)),
    assertz(sandbox_module(M)).

sandbox_module_name(1, tacnav_sandbox) :- !.
sandbox_module_name(I, M) :-
    atom_concat(tacnav_sandbox_, I, M).

destroy_sandbox_module(M) :-
    forall(source_file_property(F, load_context(M, _, _)), forget_file(F)),
    (   current_module(M)
    ->  catch('$destroy_module'(M), _, fail)
    ;   true
    ),
    \+ current_module(M).

:- dynamic
    sandbox_module/1,                   % a module made for sandboxed files
    sandbox_loading/1.                  % a sandboxed load into it is under way

                 /*******************************
                 *   VETTING A SANDBOXED FILE   *
                 *******************************/

%   Every term of a sandboxed file passes through user:term_expansion/4
%   (the sandboxed module defines no expansion of its own, see below, and
%   no other module defines user:term_expansion/4), before it is stored
%   as a clause or run as a directive.  A refused term is replaced by
%   nothing and an error is printed, which load_strategy/4 collects with
%   the term's file:line.  The condition of :- if/elif is run by
%   SWI-Prolog before term expansion, but after goal expansion: it is
%   vetted by user:goal_expansion/2.

:- multifile user:term_expansion/4, user:goal_expansion/2.

user:term_expansion(Term, Pos, Expanded, Pos) :-
    nonvar(Term),
    collecting(_),
    \+ system_source,
    prolog_load_context(module, M),
    (   sandbox_loading(M)
    ->  sandbox_expansion(Term, M, Expanded)
    ;   trusted_expansion(Term, Expanded)
    ).

sandbox_expansion(Term, M, []) :-
    sandbox_term_refusal(Term, M, Why),
    !,
    print_message(error, tacnav_sandbox(Why)).
sandbox_expansion((:- Header), _, Ops) :-
    module_header(Header, _, Public),   % naming a new module: ignored
    header_ops(Public, Ops).

trusted_expansion((:- Header), []) :-
    module_header(Header, Name, _),
    reserved_module(Name),
    print_message(error, tacnav_sandbox(reserved_module(Name))).

user:goal_expansion(G, _) :-
    prolog_load_context(module, M),
    sandbox_loading(M),
    \+ system_source,
    \+ inside_a_term,                   % the condition of :- if or :- elif
    catch(safe_goal(M:G), E, true),
    nonvar(E),
    message_line(E, Text),
    throw(tacnav_sandbox(condition(G, Text))).

%   system_source
%
%   The term being read comes from a file of SWI-Prolog's own (a library
%   loaded or autoloaded meanwhile, whose header is read in the load
%   context of the file that needs it): not the strategy's.

system_source :-
    source_location(File, _),
    current_prolog_flag(home, Home),
    atom_concat(Home, '/', Prefix),
    sub_atom(File, 0, _, _, Prefix).

inside_a_term :-
    prolog_load_context(term, T),
    T \== [].

module_header(module(Name, Public), Name, Public).
module_header(module(Name, Public, _), Name, Public).

reserved_module(user).
reserved_module(system).

header_ops(Public, Ops) :-
    (   is_list(Public)
    ->  findall((:- op(P, T, N)), member(op(P, T, N), Public), Ops)
    ;   Ops = []
    ).

%!  sandbox_term_refusal(+Term, +Module, -Why) is semidet.
%
%   Why Term, read from a sandboxed file being loaded into Module, is
%   refused (see load_strategy/4); fails if the term may go on to
%   library(sandbox)'s own checks.

sandbox_term_refusal(List, M, Why) :-
    is_list(List),
    !,
    member(T, List),
    nonvar(T),
    sandbox_term_refusal(T, M, Why),
    !.
sandbox_term_refusal((:- D), M, Why) :-
    !,
    directive_refusal(D, M, Why),
    !.
sandbox_term_refusal((?- D), M, Why) :-
    !,
    directive_refusal(D, M, Why),
    !.
sandbox_term_refusal(Clause, M, Why) :-
    clause_refusal(Clause, M, Why),
    !.

directive_refusal(D, _, _) :-
    var(D),
    !,
    fail.
directive_refusal(D, M, Why) :-
    strip_qualifiers(D, Qs, Core),
    nonvar(Core),
    (   module_header(Core, Name, _)
    ->  (   Qs \== []
        ->  Why = module_declaration(Core)
        ;   existing_module(Name, Why)
        )
    ;   Core = expects_dialect(Dialect)
    ->  Dialect \== swi,
        Why = dialect(Dialect)
    ;   mentions_expansion(D, PI)
    ->  Why = expansion_directive(PI)
    ;   compound(Core),
        compound_name_arity(Core, Attr, Arity),
        predicate_attribute(Attr),
        Arity =< 2,
        sub_term(Sub, D),
        nonvar(Sub),
        Sub = Q:What,
        Q \== M
    ->  Why = declaration_elsewhere(Attr, Q:What)
    ).

%   existing_module(+Name, -Why) is semidet.
%
%   A sandboxed file's module declaration names a module that exists (or
%   a library module): refused.

existing_module(Name, Why) :-
    (   \+ atom(Name)
    ->  Why = module_name(Name)
    ;   current_module(Name)
    ->  Why = existing_module(Name)
    ;   absolute_file_name(library(Name), _,
                           [file_type(prolog), access(read), file_errors(fail)])
    ->  Why = existing_module(Name)
    ).

predicate_attribute(dynamic).
predicate_attribute(multifile).
predicate_attribute(discontiguous).
predicate_attribute(public).
predicate_attribute(meta_predicate).
predicate_attribute(table).
predicate_attribute(thread_local).
predicate_attribute(volatile).
predicate_attribute(non_terminal).
predicate_attribute(module_transparent).
predicate_attribute(det).
predicate_attribute(noprofile).

clause_refusal(C, _, _) :-
    var(C),
    !,
    fail.
clause_refusal(Q:C, M, Why) :-
    !,
    (   Q == M
    ->  clause_refusal(C, M, Why)
    ;   clause_head(C, H, Extra),
        head_pi(H, Extra, PI),
        landing_module(H, Q, To),
        Why = clause_elsewhere(To, PI)
    ).
clause_refusal(C, M, Why) :-
    clause_head(C, H, Extra),
    head_refusal(H, Extra, M, Why).

%   clause_head(+Clause, -Head, -Extra)
%
%   The head of a clause, a DCG rule (Extra = 2, with its pushback list
%   dropped) or an SSU rule (with its guard dropped).

clause_head((H0 :- _), H, 0) :- !, H = H0.
clause_head((H0 --> _), H, 2) :- !, first_of_pair(H0, H).
clause_head((H0 => _), H, 0) :- !, first_of_pair(H0, H).
clause_head('?=>'(H0, _), H, 0) :- !, H = H0.
clause_head(H, H, 0).

first_of_pair(H0, H) :-
    (   nonvar(H0),
        H0 = (H1, _)
    ->  H = H1
    ;   H = H0
    ).

head_refusal(H, _, _, _) :-
    var(H),
    !,
    fail.
head_refusal(Q:H, Extra, M, Why) :-
    !,
    (   Q == M
    ->  head_refusal(H, Extra, M, Why)
    ;   head_pi(H, Extra, PI),
        landing_module(H, Q, To),
        Why = clause_elsewhere(To, PI)
    ).
head_refusal(H, Extra, _, expansion_rule(Name/Arity)) :-
    callable(H),
    functor(H, Name, A0),
    Arity is A0 + Extra,
    expansion_hook(Name/Arity).

%   landing_module(+Head, +Outer, -Module)
%
%   The module a clause for Head, qualified with Outer, would be added
%   to: its innermost qualifier.

landing_module(H, Q, To) :-
    (   nonvar(H),
        H = Q1:H1
    ->  landing_module(H1, Q1, To)
    ;   To = Q
    ).

expansion_hook(term_expansion/2).
expansion_hook(term_expansion/4).
expansion_hook(goal_expansion/2).
expansion_hook(goal_expansion/4).

head_pi(H, _, '_') :-
    var(H),
    !.
head_pi(_:H, Extra, PI) :-
    !,
    head_pi(H, Extra, PI).
head_pi(H, Extra, Name/Arity) :-
    callable(H),
    !,
    functor(H, Name, A0),
    Arity is A0 + Extra.
head_pi(H, _, H).

strip_qualifiers(T, [], T) :-
    var(T),
    !.
strip_qualifiers(Q:T, [Q|Qs], Core) :-
    !,
    strip_qualifiers(T, Qs, Core).
strip_qualifiers(T, [], T).

mentions_expansion(D, Name) :-
    sub_term(S, D),
    nonvar(S),
    (   atom(S)
    ->  Name = S
    ;   compound(S),
        compound_name_arity(S, Name, _)
    ),
    memberchk(Name, [term_expansion, goal_expansion]),
    !.

%   leak_problems(+File, +Module, -Problems)
%
%   Clauses of File outside Module after a sandboxed load: an error each
%   (the term checks above should make this impossible); if there is one,
%   File is unloaded, which takes its clauses away wherever they are.

leak_problems(File, M, Problems) :-
    findall(problem(error, File, Line, Text),
            ( source_file(Q:H, File),
              Q \== M,
              \+ predicate_property(Q:H, imported_from(_)),
              \+ loader_record(Q:H),
              nth_clause(Q:H, _, Ref),
              clause_property(Ref, file(File)),
              ( clause_property(Ref, line_count(Line)) -> true ; Line = 0 ),
              functor(H, Name, Arity),
              format(string(Text), "sandbox refuses a clause for ~q: ~w",
                     [Q:Name/Arity, "a sandboxed strategy may only define predicates of its own module"])
            ),
            Problems0),
    sort(Problems0, Problems),
    (   Problems == []
    ->  true
    ;   forget_file(File)
    ).

loader_record(system:H) :-             % e.g. '$load_context_module'/3, '$init_goal'/3
    functor(H, Name, _),
    sub_atom(Name, 0, _, _, $).

:- multifile prolog:message//1.

prolog:message(tacnav_sandbox(Why)) -->
    sandbox_why(Why).

sandbox_why(existing_module(Name)) -->
    [ 'sandbox refuses the module declaration: module ~q exists; '-[Name],
      'a sandboxed strategy is loaded into a fresh module of its own'-[] ].
sandbox_why(module_name(Name)) -->
    [ 'sandbox refuses the module declaration: ~q is not a module name'-[Name] ].
sandbox_why(module_declaration(D)) -->
    [ 'sandbox refuses the directive ~q: '-[D],
      'a sandboxed strategy is loaded into a fresh module of its own'-[] ].
sandbox_why(reserved_module(Name)) -->
    [ 'a strategy file cannot declare module ~q: '-[Name],
      'a module-less file is loaded into user (remove the module/2 declaration)'-[] ].
sandbox_why(clause_elsewhere(Q, PI)) -->
    [ 'sandbox refuses a clause for ~q: '-[Q:PI],
      'a sandboxed strategy may only define predicates of its own module'-[] ].
sandbox_why(declaration_elsewhere(Attr, What)) -->
    [ 'sandbox refuses ~w ~q: '-[Attr, What],
      'a sandboxed strategy may only declare predicates of its own module'-[] ].
sandbox_why(expansion_rule(PI)) -->
    [ 'sandbox refuses a clause for ~q: '-[PI],
      'a sandboxed strategy cannot define expansion rules (they would rewrite code after it is vetted)'-[] ].
sandbox_why(expansion_directive(Name)) -->
    [ 'sandbox refuses a directive about ~q: '-[Name],
      'a sandboxed strategy cannot define expansion rules (they would rewrite code after it is vetted)'-[] ].
sandbox_why(condition(G, Text)) -->
    [ 'sandbox refuses the condition ~q: ~w'-[G, Text] ].
sandbox_why(dialect(D)) -->
    [ 'sandbox refuses expects_dialect(~q): it would load a dialect library'-[D] ].

collected(problem(Kind, F, L, T)) :-
    collected(Kind, F, L, T).

silent_problem(_, problem(_, _, _, "")) :- !.
silent_problem(All, problem(warning, F, L, _)) :-       % "directive failed" after its error
    memberchk(problem(error, F, L, _), All).

sort_problems(Ps, Sorted) :-
    map_list_to_pairs(problem_key, Ps, Keyed),
    keysort(Keyed, SortedKeyed),
    pairs_values(SortedKeyed, Sorted).

problem_key(problem(_, F, L, T), k(F, L, T)).

collect_exception(File, E) :-
    (   E = error(_, file(F, L, _, _)),
        atom(F),
        integer(L)
    ->  true
    ;   F = File, L = 0
    ),
    message_line(E, T),
    assertz(collected(error, F, L, T)).

%   collect_message(+File, +Message)
%
%   A message printed while File loaded, as a problem (collected/4), with
%   the file:line it is about: the one in the message term, else the
%   place being loaded when it was printed, else File.  A warning about a
%   predicate of an unloaded strategy module (ignored_weak_import) is
%   dropped.

collect_message(_, message(warning, ignored_weak_import(_, _), _, _)) :-
    !.
collect_message(File, message(Kind, Term, _Lines, Where)) :-
    message_location(Term, Where, File, F, L),
    plain_message(Term, Text),
    assertz(collected(Kind, F, L, Text)).

message_location(Term, Where, File, F, L) :-
    (   message_location_(Term, F0, L0)
    ->  true
    ;   Where = F0:L0
    ->  true
    ;   F0 = File,
        L0 = 0
    ),
    F = F0,
    (   integer(L0)
    ->  L = L0
    ;   L = 0
    ).

message_location_(error(_, Ctx), F, L) :-
    nonvar(Ctx),
    Ctx = file(F, L, _, _),
    !.
message_location_(initialization_error(_, _, Loc), F, L) :-
    nonvar(Loc),
    Loc = F:L,
    !.

plain_message(error(Formal, Ctx), Text) :-
    nonvar(Ctx),
    Ctx = file(_, _, _, _),
    !,
    message_line(error(Formal, _), Text).
plain_message(initialization_error(_, E, _), Text) :-
    !,
    message_line(E, Msg),
    format(string(Text), "initialization goal raised: ~w", [Msg]).
plain_message(Term, Text) :-
    message_line(Term, Text).

entry_problems(File, M, Problems) :-
    findall(problem(error, File, Line, Text),
            ( strategy_entry(File, Line, EM, Name/Arity, _),
              functor(Head, Name, Arity),
              \+ entry_defined(EM, M, Head),
              format(string(Text), "entry point ~w is declared but not defined", [Name/Arity])
            ),
            Problems).

entry_defined(EM, M, Head) :-
    (   predicate_property(EM:Head, defined)
    ;   predicate_property(M:Head, defined)
    ),
    !.

%   undefined_problems(+File, -Problems)
%
%   Calls in the clauses of File to predicates that are not defined (the
%   primitives, tacticals and library predicates count as defined).

undefined_problems(File, Problems) :-
    findall(Ref, file_clause(File, Ref), Refs),
    retractall(collected(_, _, _, _)),
    (   Refs == []
    ->  true
    ;   prolog_walk_code([ clauses(Refs),
                           undefined(trace),
                           on_trace(strategy_loader:walk_undefined(File)),
                           trace_reference(-),
                           source(true),
                           autoload(true)
                         ])
    ),
    findall(P, collected(P), Problems0),
    sort(Problems0, Problems),
    retractall(collected(_, _, _, _)).

file_clause(File, Ref) :-
    source_file(M:H, File),
    \+ predicate_property(M:H, imported_from(_)),
    nth_clause(M:H, _, Ref),
    clause_property(Ref, file(File)).

:- public walk_undefined/4.

walk_undefined(File, Callee, _Caller, Location) :-
    strip_module(Callee, _, G),
    functor(G, Name, Arity),
    location_line(File, Location, Line),
    format(string(Text), "call to undefined procedure ~w", [Name/Arity]),
    assertz(collected(error, File, Line, Text)).

location_line(File, clause_term_position(Ref, Pos), Line) :-
    nonvar(Pos),
    arg(1, Pos, Char),
    integer(Char),
    !,
    char_line(File, Char, Line0),
    (   Line0 > 0
    ->  Line = Line0
    ;   clause_property(Ref, line_count(Line))
    ).
location_line(_, clause_term_position(Ref, _), Line) :-
    clause_property(Ref, line_count(Line)),
    !.
location_line(_, clause(Ref), Line) :-
    clause_property(Ref, line_count(Line)),
    !.
location_line(_, file_term_position(F, Pos), Line) :-
    nonvar(Pos),
    arg(1, Pos, Char),
    integer(Char),
    char_line(F, Char, Line),
    !.
location_line(_, _, 0).

char_line(File, Char, Line) :-
    catch(read_file_to_codes(File, Codes, []), _, fail),
    length(Before, Char),
    append(Before, _, Codes),
    !,
    aggregate_all(count, member(0'\n, Before), NL),
    Line is NL + 1.
char_line(_, _, 0).

%   sandbox_problems(+File, +Module, -Problems)
%
%   safe_goal/1 for every declared entry point, with its arguments unbound.

sandbox_problems(File, M, Problems) :-
    findall(problem(error, File, Line, Text),
            ( strategy_entry(File, Line0, EM, Name/Arity, _),
              functor(Head, Name, Arity),
              entry_defined(EM, M, Head),
              ( predicate_property(EM:Head, defined) -> QM = EM ; QM = M ),
              catch(safe_goal(QM:Head), E, true),
              nonvar(E),
              E \= error(existence_error(procedure, _), _),   % reported with its line by the walk
              sandbox_text(QM, Name/Arity, E, Text),
              entry_line(QM:Head, Line0, Line)
            ),
            Problems).

entry_line(MHead, _, Line) :-
    nth_clause(MHead, 1, Ref),
    clause_property(Ref, line_count(Line)),
    !.
entry_line(_, Line, Line).

sandbox_text(Home, PI, error(Formal, sandbox(_, Parents)), Text) :-
    is_list(Parents),
    !,
    sandbox_formal_text(Home, Formal, What),
    reverse(Parents, FromEntry),
    maplist(goal_pi(Home), FromEntry, PIs0),
    (   length(PIs0, N), N > 6
    ->  length(PIs, 6), append(PIs, _, PIs0), Tail = " -> ..."
    ;   PIs = PIs0, Tail = ""
    ),
    maplist(term_to_atom, PIs, Atoms),
    atomic_list_concat(Atoms, ' -> ', Chain),
    format(string(Text), "sandbox refuses entry point ~w: ~w (reached by ~w~w)",
           [PI, What, Chain, Tail]).
sandbox_text(_, PI, E, Text) :-
    message_line(E, Msg),
    format(string(Text), "sandbox refuses entry point ~w: ~w", [PI, Msg]).

sandbox_formal_text(Home, permission_error(call, sandboxed, Goal), Text) :-
    !,
    (   Goal = M:G, memberchk(M, [Home, user, system])
    ->  true
    ;   G = Goal
    ),
    term_short_text(G, GT),
    format(string(Text), "it can call ~w, which is not safe", [GT]).
sandbox_formal_text(_, instantiation_error, Text) :-
    !,
    Text = "it makes a meta-call whose goal cannot be known before it runs".
sandbox_formal_text(Home, existence_error(procedure, G), Text) :-
    !,
    goal_pi(Home, G, GPI),
    format(string(Text), "it calls ~w, which is not defined", [GPI]).
sandbox_formal_text(_, Formal, Text) :-
    message_line(error(Formal, _), Text).

goal_pi(Home, G, PI) :-
    (   nonvar(G), G = M:P
    ->  true
    ;   M = user, P = G
    ),
    (   var(P)
    ->  PI = '_'
    ;   P = Name/Arity
    ->  PI = Name/Arity
    ;   functor(P, Name, Arity),
        (   var(M) ; memberchk(M, [Home, user, system]) ; sub_atom(M, 0, _, _, '$') )
    ->  PI = Name/Arity
    ;   functor(P, Name, Arity),
        PI = M:Name/Arity
    ).

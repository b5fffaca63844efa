:- module(tacnav_messages,
          [ collect_messages/3          % :Goal, +Kinds, -Messages
          ]).

/** <module> Messages collected instead of printed, while a file loads

The engine loads its own files and the strategy files with the messages
they print (syntax errors, errors in directives, warnings) collected, so
that it can report them with their file:line, or vet them, instead of
letting them scroll by.  This module holds the one user:message_hook/3 of
tacnav: while collect_messages/3 runs a goal, the messages of the kinds it
asks for are recorded, with the source location at the time they were
printed, and not printed.
*/

:- meta_predicate collect_messages(0, +, -).

:- dynamic
    collecting/2,                       % collecting(Id, Kinds): a collection under way (innermost first)
    collected/2.                        % collected(Id, message(Kind, Term, Lines, Where))

%!  collect_messages(:Goal, +Kinds, -Messages) is det.
%
%   Run Goal once (its failure counts as done; an exception passes on),
%   collecting instead of printing the messages of a kind in Kinds
%   (`error`, `warning`, ...) printed meanwhile.  Messages is the list of
%   message(Kind, Term, Lines, Where) in the order they were printed,
%   Where the source location being loaded then (File:Line) or `none`.
%   Collections nest: the innermost gets the messages.

collect_messages(Goal, Kinds, Messages) :-
    flag(tacnav_collection, Id, Id + 1),
    setup_call_cleanup(
        asserta(collecting(Id, Kinds)),
        catch(ignore(Goal), E, true),
        retractall(collecting(Id, _))),
    findall(M, retract(collected(Id, M)), Messages),
    (   var(E)
    ->  true
    ;   throw(E)
    ).

:- multifile user:message_hook/3.

user:message_hook(Term, Kind, Lines) :-
    collecting(Id, Kinds),
    !,
    memberchk(Kind, Kinds),
    (   source_location(File, Line)
    ->  Where = File:Line
    ;   Where = none
    ),
    assertz(collected(Id, message(Kind, Term, Lines, Where))).

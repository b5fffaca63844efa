"""``tacnav primitives``: the primitives and the idioms a strategy can call, with their one-line docs.

Generated from the registry (:mod:`reasoner.primitives.registry`) and the PlDoc
of ``reasoner/prolog/idioms.pl`` by :mod:`reasoner.bridge.docs`, like ``help/1``
and the PlDoc headers of ``reasoner/prolog/primitives.pl``.
"""

from __future__ import annotations

__all__ = ["HELP", "DESCRIPTION", "add_arguments", "main"]

HELP = "list the primitives (foreign predicates) and the idioms a strategy can call, with their docs"
DESCRIPTION = (
    "List every primitive a strategy can call: its modes, determinism and one-line doc, grouped by "
    "category (map, planner, transform, command, query), then the idioms (resolve_goal/2, plan_or_fail/4, "
    "handle_failure/0, ...: predicates of reasoner/prolog/idioms.pl built from the primitives). "
    "In `tacnav shell`, help(Name) shows the full doc."
)


def add_arguments(parser) -> None:
    parser.add_argument("--category", choices=["map", "planner", "transform", "command", "query", "idiom"],
                        help="only the primitives of this category (idiom: only the idioms)")
    parser.add_argument("--names", action="store_true", help="only name/arity, one per line")


def main(args) -> int:
    from reasoner.bridge.docs import idioms, listing
    from reasoner.primitives import PRIMITIVES

    prims = [p for p in PRIMITIVES if args.category in (None, p.category)]
    idiom_list = idioms() if args.category in (None, "idiom") else []
    if args.names:
        print("\n".join([p.key for p in prims] + [i.key for i in idiom_list]))
        return 0
    print(listing(prims, idiom_list))
    return 0

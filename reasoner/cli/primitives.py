"""``tacnav primitives``: the primitives a strategy can call, with their one-line docs.

Generated from the registry (:mod:`reasoner.primitives.registry`) by
:mod:`reasoner.bridge.docs`, like ``help/1`` and the PlDoc headers of
``reasoner/prolog/primitives.pl``.
"""

from __future__ import annotations

__all__ = ["HELP", "DESCRIPTION", "add_arguments", "main"]

HELP = "list the primitives (foreign predicates) a strategy can call, with their docs"
DESCRIPTION = (
    "List every primitive a strategy can call: its modes, determinism and one-line doc, grouped by "
    "category (map, planner, transform, command, query). In `tacnav shell`, help(Name) shows the full doc."
)


def add_arguments(parser) -> None:
    parser.add_argument("--category", choices=["map", "planner", "transform", "command", "query"],
                        help="only the primitives of this category")
    parser.add_argument("--names", action="store_true", help="only name/arity, one per line")


def main(args) -> int:
    from reasoner.bridge.docs import listing
    from reasoner.primitives import PRIMITIVES

    prims = [p for p in PRIMITIVES if args.category in (None, p.category)]
    if args.names:
        print("\n".join(p.key for p in prims))
        return 0
    print(listing(prims))
    return 0

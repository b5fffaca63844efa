"""The ``tacnav`` command: one entry point, one sub-command per user task.

``tacnav`` (the console script) calls :func:`main`; ``python -m reasoner.cli``
does the same. Nothing else in tacnav imports this package.

Each sub-command lives in its own module of this package, which
provides ``HELP`` (one line), ``add_arguments(parser)`` and ``main(args) -> int``.
Exit codes: 0 success, 1 another outcome, 2 bad input.
"""

from __future__ import annotations

import argparse
import importlib
import sys

__all__ = ["COMMANDS", "main", "build_parser"]

#: sub-command name -> module of this package
COMMANDS = {
    "run": "run",
    "check": "check",
    "shell": "shell",
    "primitives": "primitives",
    "batch": "batch",
    "report": "report",
    "replay": "replay",
}


def _load(name):
    return importlib.import_module(f"reasoner.cli.{COMMANDS[name]}")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="tacnav",
        description="Robot navigation combining reactivity and planning: Prolog strategies "
        "over a map, a library of planners and a pybullet-simulated robot.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        mod = _load(name)
        p = sub.add_parser(name, help=mod.HELP, description=getattr(mod, "DESCRIPTION", mod.HELP))
        mod.add_arguments(p)
        p.set_defaults(_module=mod)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_module", None):
        parser.print_help()
        return 2
    try:
        return int(args._module.main(args) or 0)
    except KeyboardInterrupt:
        print("tacnav: interrupted", file=sys.stderr)
        return 130


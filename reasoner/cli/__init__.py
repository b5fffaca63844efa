"""The ``tacnav`` command: one entry point, one sub-command per user task.

``tacnav`` (the console script) calls :func:`main`; ``python -m reasoner.cli``
does the same. Nothing else in tacnav imports this package.

Each sub-command is one module of this package, named after it, which provides
``HELP`` (one line), ``DESCRIPTION`` (optional), ``add_arguments(parser)`` and
``main(args) -> int``: a new sub-command is a new module, nothing else (the
modules are found by name, in alphabetical order). A sub-command imports what it
runs inside its ``main``, so that ``tacnav --help`` and argument errors load
neither the planning level, the engine nor the simulator.
Exit codes: 0 success, 1 another outcome, 2 bad input.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys

__all__ = ["COMMANDS", "main", "build_parser"]

#: the sub-commands: every module of this package but ``__main__`` (and ``_private`` ones)
COMMANDS = tuple(sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_")))


def _load(name):
    return importlib.import_module(f"{__name__}.{name}")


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
    except BrokenPipeError:
        # the reader went away (`tacnav primitives | head`): stop quietly, as the shell tools do;
        # stdout is pointed at /dev/null so that the interpreter's final flush raises nothing
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


"""``tacnav check``: load and vet strategy files without running them."""

from __future__ import annotations

import sys
from pathlib import Path

HELP = "load and vet strategy files without running them: syntax, undefined predicates, entry points"
DESCRIPTION = (
    "Load each strategy FILE into the embedded Prolog engine, as `tacnav run` would, and report "
    "every syntax error, error in a directive, declared entry point that is not defined and call "
    "to an undefined predicate as FILE:LINE: error: MESSAGE (on stderr). A file that is fine gets "
    "its entry points listed (on stdout). With --sandbox the files are untrusted: each is loaded "
    "with SWI-Prolog's library(sandbox) into a fresh module of tacnav's choosing (as pengines do), "
    "every term is vetted where it would land and every entry point is vetted: a strategy that can "
    "reach shell/1, file or network I/O, assert on another module or an unresolved meta-call is "
    "refused, naming the goal; so is a module/2 declaration naming an existing module (tacnav, "
    "prolog, user, a library, ...), a clause or declaration for another module's predicate, an "
    "expansion rule, or an unsafe :- if condition, with FILE:LINE. "
    "Exit code 0 if every file is fine, 1 if one has an error, 2 for bad input (no such file)."
)


def add_arguments(p):
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="strategy .pl file (a bare name means a shipped strategy, e.g. reactive.pl)")
    p.add_argument("--sandbox", action="store_true",
                   help="the files are untrusted: load each into a fresh module with library(sandbox), "
                        "vet every term where it would land and every entry point with safe_goal/1")
    p.add_argument("--quiet", action="store_true", help="print only the problems")


def main(args) -> int:
    from reasoner.run.scenario import ScenarioError, resolve_strategy

    paths = []
    for name in args.files:
        try:  # the one rule of strategy paths (a bare name: a shipped strategy)
            found = resolve_strategy(name, Path.cwd(), source="tacnav check")
            # shown as the user wrote it when it is that file, else (a shipped one) in full
            paths.append(Path(name) if (Path.cwd() / name).resolve() == found else found)
        except ScenarioError:
            print(f"tacnav check: no such strategy file: {name}", file=sys.stderr)
            return 2

    from reasoner.bridge.engine import Engine, PrologError
    from reasoner.run.strategy import Problem, StrategyInfo, vet_strategy

    engine = Engine.instance()
    status = 0
    for p in paths:
        # Each file on its own: a file is vetted as `tacnav run` would load it.
        try:
            info, problems = vet_strategy(engine, p, sandbox=args.sandbox, exclusive=True)
        except PrologError as e:    # the loader itself failed: still one line, naming the file
            info, problems = StrategyInfo(p, {}), [Problem("error", str(p.resolve()), 0, str(e))]
        shown = str(p.resolve())
        for pr in problems:
            where = str(p) if pr.file == shown else pr.file   # the path as the user wrote it
            print(f"{where}:{pr.line}: {pr.kind}: {pr.message}", file=sys.stderr)
        errors = [pr for pr in problems if pr.kind == "error"]
        if errors:
            status = 1
            print(f"{p}: {len(errors)} error{'s' if len(errors) != 1 else ''}", file=sys.stderr)
        elif not args.quiet:
            mode = " (sandboxed)" if args.sandbox else ""
            print(f"{p}: ok{mode}, entry points:")
            for key, doc in sorted(info.entries.items()):
                print(f"  {key}  {doc}")
    return status

"""Vet strategy files before anything runs: every error, as :class:`~reasoner.run.strategy.Problem` records.

:func:`vet_files` vets in this process's engine, each file on its own as
``tacnav run`` would load it (the loader of :func:`reasoner.run.strategy.vet_strategy`,
with ``exclusive=True``). A process that must never hold an engine (the batch's
parent, whose fork server forks run processes) calls :func:`vet_files_apart`:
the same function in a child process (``python -m reasoner.run.vet``), whose
answer is the list of problems as JSON in a file, not text to read back.

>>> [str(pr) for pr in vet_files_apart(["strategies/reactive.pl"])]
[]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from dataclasses import asdict
from pathlib import Path
from typing import Sequence

from planning.errors import StrategyError

from .strategy import Problem, vet_strategy

__all__ = ["vet_files", "vet_files_apart"]


def vet_files(files: Sequence, *, sandbox: bool = False) -> list[Problem]:
    """The errors of every strategy file (warnings left out), in file order, vetted in this process.

    A file the loader itself cannot load gives one error at line 0 naming it.
    """
    from reasoner.bridge.engine import Engine, PrologError

    engine = Engine.instance()
    out = []
    for f in files:
        try:
            _, problems = vet_strategy(engine, f, sandbox=sandbox, exclusive=True)
        except PrologError as exc:  # the loader itself failed
            problems = [Problem("error", str(Path(f).resolve()), 0, str(exc))]
        out += [pr for pr in problems if pr.kind == "error"]
    return out


def vet_files_apart(files: Sequence, *, sandbox: bool = False, timeout: float = 600.0) -> list[Problem]:
    """:func:`vet_files` in a child process (this one starts no engine); raise :class:`StrategyError`
    if the child cannot answer (it crashed, or ran out of ``timeout`` seconds)."""
    with tempfile.TemporaryDirectory(prefix="tacnav-vet-") as tmp:
        answer = Path(tmp) / "problems.json"
        cmd = [sys.executable, "-m", "reasoner.run.vet", "--answer", str(answer),
               *(["--sandbox"] if sandbox else []), *map(str, files)]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise StrategyError(f"vetting the strategy files took more than {timeout:g} s") from None
        if proc.returncode != 0 or not answer.is_file():
            tail = proc.stderr.strip().splitlines()[-1:] or [f"exit code {proc.returncode}"]
            raise StrategyError(f"the strategy files could not be vetted: {tail[0][:300]}")
        return [Problem(**d) for d in json.loads(answer.read_text())]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m reasoner.run.vet", description=vet_files_apart.__doc__)
    p.add_argument("--answer", required=True, help="write the problems here, as a JSON list")
    p.add_argument("--sandbox", action="store_true")
    p.add_argument("files", nargs="+")
    args = p.parse_args(argv)
    problems = vet_files(args.files, sandbox=args.sandbox)
    Path(args.answer).write_text(json.dumps([asdict(pr) for pr in problems]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

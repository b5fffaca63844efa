"""Vetting strategy files in a child process (the batch's parent never holds an engine): a structured answer."""

from __future__ import annotations

from pathlib import Path

from reasoner.run.strategy import Problem
from reasoner.run.vet import vet_files_apart

ROOT = Path(__file__).resolve().parent.parent
BROKEN = ROOT / "tests" / "data" / "batch" / "broken.pl"


def test_the_child_answers_with_the_problems_not_text_to_grep():
    problems = vet_files_apart([ROOT / "strategies" / "reactive.pl", BROKEN])
    assert problems and all(isinstance(pr, Problem) and pr.kind == "error" for pr in problems)
    first = problems[0]
    assert (Path(first.file), first.line) == (BROKEN.resolve(), 9)
    assert first.message.startswith("Syntax error")


def test_a_file_that_is_fine_gives_no_problem_and_a_missing_one_is_named():
    assert vet_files_apart([ROOT / "strategies" / "reactive.pl"], sandbox=True) == []
    (pr,) = vet_files_apart([ROOT / "nonesuch.pl"])
    assert (pr.kind, pr.line, pr.message) == ("error", 0, f"no such strategy file: {ROOT / 'nonesuch.pl'}")

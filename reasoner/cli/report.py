"""``tacnav report``: the summary of a batch, rebuilt from its results store."""

from __future__ import annotations

import sys
from pathlib import Path

HELP = "rebuild a batch's summary.md, summary.png and index.html from DIR/results.sqlite and print it"
DESCRIPTION = (
    "Read the runs recorded in DIR/results.sqlite (by tacnav batch, even one still going or "
    "interrupted), print the summary table per strategy and per scenario family, and rewrite "
    "DIR/summary.md, DIR/summary.png, DIR/index.html (the summary and every run, with a link to its run.html "
    "where its pictures were made; sortable and filterable) and DIR/results.csv. The store is only read (a read-only "
    "directory or copy works: the summary is printed, and the files that cannot be written are "
    "named). When rows of a damaged store cannot be read, the summary is made from the others and "
    "says how many were left out. Exit code 0; 1 when some rows could not be read; 2 when DIR holds "
    "no results or its store cannot be read at all."
)


def add_arguments(p):
    p.add_argument("directory", metavar="DIR", help="a batch directory, e.g. runs/batch-irst_disturbed")


def _say(line: str) -> None:
    print(f"tacnav report: {line}", file=sys.stderr)


def main(args) -> int:
    from reasoner.batch.store import ResultStore, StoreError
    from reasoner.batch.summary import summary_markdown, write_summary

    d = Path(args.directory)
    if not (d / "results.sqlite").is_file():
        _say(f"{d}: no results.sqlite here (not a batch directory)")
        return 2
    try:
        with ResultStore(d, readonly=True) as store:
            rows = store.rows()
            problem = store.problem()
            note = store.note
            missing = store.missing() or 0
    except StoreError as exc:
        _say(str(exc))
        return 2
    if note:
        _say(f"{d}: {note}")
    if not rows:
        _say(problem or f"{d}: no runs recorded yet")
        return 2
    print(summary_markdown(rows, undone=missing, unreadable=problem))
    unwritten = []
    try:
        md, png = write_summary(d, rows, undone=missing, unreadable=problem)
    except OSError as exc:
        unwritten.append(f"summary.md, summary.png, index.html ({exc.strerror or exc})")
    try:
        ResultStore.write_csv_rows(d / "results.csv", rows)
    except StoreError as exc:
        unwritten.append(str(exc))
    if unwritten:
        _say(f"{d}: the summary is printed above, but could not write {'; '.join(unwritten)}")
    else:
        print(f"wrote {md}, {png}, {d / 'index.html'}, {d / 'results.csv'}", file=sys.stderr)
    if problem:
        _say(problem)
        return 1
    return 0

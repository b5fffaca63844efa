"""``tacnav report``: the summary of a batch, rebuilt from its results store."""

from __future__ import annotations

import sys
from pathlib import Path

HELP = "rebuild a batch's summary.md and summary.png from DIR/results.sqlite and print it"
DESCRIPTION = (
    "Read the runs recorded in DIR/results.sqlite (by tacnav batch, even one still going or "
    "interrupted), print the summary table per strategy and per scenario family, and rewrite "
    "DIR/summary.md, DIR/summary.png and DIR/results.csv. Exit code 0, or 2 when DIR holds no results."
)


def add_arguments(p):
    p.add_argument("directory", metavar="DIR", help="a batch directory, e.g. runs/batch-irst_disturbed")


def main(args) -> int:
    from ..batch_store import ResultStore, StoreError
    from ..batch_summary import summary_markdown, write_summary

    d = Path(args.directory)
    if not (d / "results.sqlite").is_file():
        print(f"tacnav report: {d}: no results.sqlite here (not a batch directory)", file=sys.stderr)
        return 2
    try:
        with ResultStore(d) as store:
            rows = store.rows()
            store.write_csv()
    except StoreError as exc:
        print(f"tacnav report: {exc}", file=sys.stderr)
        return 2
    if not rows:
        print(f"tacnav report: {d}: no runs recorded yet", file=sys.stderr)
        return 2
    md, png = write_summary(d, rows)
    print(summary_markdown(rows))
    print(f"wrote {md}, {png}", file=sys.stderr)
    return 0

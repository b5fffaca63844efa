"""The results store of a batch: ``DIR/results.sqlite`` (the truth) and ``DIR/results.csv``.

One row per run, keyed by its ``run_id``. A row holds every field of the run's
``result.json`` (lists and mappings as JSON text), the trace text, the
specification the run was made from (so that ``tacnav replay`` can make it
again) and a fingerprint of its inputs (so that a rerun notices a scenario or
strategy file that changed since).

Each row is committed as soon as its run ends, in WAL mode: killing the batch
(Ctrl-C, SIGTERM, SIGKILL) loses no finished run, and a reader may look at the
store while a batch writes it.

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> store = ResultStore(d)
>>> store.put({"run_id": "a-b-1", "scenario": "a", "strategy": "b", "seed": 1,
...            "outcome": "success", "history": ["x", "y"], "trace_text": "ok"})
>>> row = store.get("a-b-1")
>>> row["history"], row["trace"], row["outcome"]
(['x', 'y'], 'ok', 'success')
>>> store.done_ids()
{'a-b-1'}
>>> store.close()
"""

from __future__ import annotations

import csv
import json
import re
import sqlite3
import time
from pathlib import Path
from typing import Iterable

__all__ = [
    "COLUMNS",
    "JSON_COLUMNS",
    "CSV_COLUMNS",
    "StoreError",
    "ResultStore",
    "row_from_result",
    "natural_key",
]

#: Scalar columns, in order, with their SQLite types.
_SCALARS = [
    ("run_id", "TEXT PRIMARY KEY"),
    ("scenario", "TEXT"),
    ("family", "TEXT"),
    ("strategy", "TEXT"),
    ("seed", "INTEGER"),
    ("outcome", "TEXT"),
    ("reason", "TEXT"),
    ("goal", "TEXT"),
    ("final_node", "TEXT"),
    ("sim_time", "REAL"),
    ("wall_time", "REAL"),
    ("distance", "REAL"),
    ("replans", "INTEGER"),
    ("navigations", "INTEGER"),
]
#: Columns holding JSON text (decoded by :meth:`ResultStore.get` and :meth:`ResultStore.rows`).
JSON_COLUMNS = ("failures", "history", "result", "spec")
_OTHER = [
    ("failures", "TEXT"),  # JSON list of {kind, at, arc|node}
    ("history", "TEXT"),  # JSON list of node ids
    ("result", "TEXT"),  # JSON: the complete result.json, every field
    ("spec", "TEXT"),  # JSON: what the run was made from (see reasoner.batch.RunSpec)
    ("fingerprint", "TEXT"),  # hash of the run's inputs
    ("code_version", "TEXT"),  # hash of the tacnav sources that made the run
    ("trace", "TEXT"),  # the tactic trace (trace.txt)
    ("finished_at", "REAL"),  # Unix time the row was written
]
COLUMNS = tuple(name for name, _ in _SCALARS + _OTHER)
#: The columns of results.csv: everything but the trace, the spec and the full result.
CSV_COLUMNS = tuple(c for c in COLUMNS if c not in ("trace", "spec", "result"))


def natural_key(run_id: str) -> list:
    """Sort key putting ``x_2`` before ``x_10``.

    >>> sorted(["a_10-s-10", "a_2-s-2", "a_1-s-1"], key=natural_key)
    ['a_1-s-1', 'a_2-s-2', 'a_10-s-10']
    """
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", run_id)]


class StoreError(Exception):
    """The results directory cannot be used (not writable, not a tacnav store)."""


def row_from_result(result: dict, *, run_id: str, family: str | None = None, spec: dict | None = None,
                    fingerprint: str | None = None, code_version: str | None = None) -> dict:
    """The store row for one run's result dict (as ``run_scenario`` returns it).

    ``trace_text`` goes to the ``trace`` column; the other fields of ``result``
    are kept whole in ``result`` and the known ones are also spread into columns.
    """
    full = {k: v for k, v in result.items() if k != "trace_text"}
    row = {name: full.get(name) for name, _ in _SCALARS}
    row.update(run_id=run_id, family=family if family is not None else full.get("family"))
    row["failures"] = full.get("failures") or []
    row["history"] = full.get("history") or []
    row["result"] = full
    row["spec"] = spec or {}
    row["fingerprint"] = fingerprint
    row["code_version"] = code_version
    row["trace"] = result.get("trace_text") or ""
    return row


class ResultStore:
    """The SQLite results store of one batch directory (created on first use).

    Parameters
    ----------
    directory : path
        The batch directory; the store is ``directory/results.sqlite``.
    """

    def __init__(self, directory):
        self.directory = Path(directory)
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(f"{self.directory}: cannot create the results directory ({exc.strerror})") from None
        self.path = self.directory / "results.sqlite"
        self.csv_path = self.directory / "results.csv"
        try:
            self.db = sqlite3.connect(self.path, timeout=30.0)
            self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            cols = ", ".join(f"{n} {t}" for n, t in _SCALARS + _OTHER)
            self.db.execute(f"CREATE TABLE IF NOT EXISTS runs ({cols})")
            self.db.commit()
            have = {r[1] for r in self.db.execute("PRAGMA table_info(runs)")}
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: not a usable results store ({exc})") from None
        missing = [c for c in COLUMNS if c not in have]
        if missing:
            raise StoreError(f"{self.path}: results table lacks columns {', '.join(missing)}")

    # -- writing ----------------------------------------------------------------
    def put(self, row: dict) -> None:
        """Insert or replace one row and commit it at once."""
        if not row.get("run_id"):
            raise StoreError("a results row needs a run_id")
        values = []
        for c in COLUMNS:
            v = row.get(c)
            if c in JSON_COLUMNS:
                v = json.dumps(v if v is not None else ([] if c in ("failures", "history") else {}), sort_keys=True,
                               default=str)
            elif c == "finished_at" and v is None:
                v = time.time()
            elif c == "trace" and v is None:
                v = row.get("trace_text", "")
            values.append(v)
        marks = ", ".join("?" for _ in COLUMNS)
        with self.db:
            self.db.execute(f"INSERT OR REPLACE INTO runs ({', '.join(COLUMNS)}) VALUES ({marks})", values)

    # -- reading ----------------------------------------------------------------
    def _decode(self, rec) -> dict:
        row = dict(zip(COLUMNS, rec))
        for c in JSON_COLUMNS:
            row[c] = json.loads(row[c]) if row[c] else ([] if c in ("failures", "history") else {})
        return row

    def get(self, run_id: str) -> dict | None:
        """The row of ``run_id``, decoded, or None."""
        rec = self.db.execute(f"SELECT {', '.join(COLUMNS)} FROM runs WHERE run_id = ?", (run_id,)).fetchone()
        return self._decode(rec) if rec else None

    def rows(self) -> list[dict]:
        """Every row, decoded, in :func:`natural_key` order of run_id."""
        recs = self.db.execute(f"SELECT {', '.join(COLUMNS)} FROM runs").fetchall()
        return sorted((self._decode(r) for r in recs), key=lambda r: natural_key(r["run_id"]))

    def done_ids(self) -> set[str]:
        """The run ids that have a row."""
        return {r[0] for r in self.db.execute("SELECT run_id FROM runs")}

    def fingerprints(self) -> dict[str, tuple[str | None, str]]:
        """run_id -> (fingerprint, outcome) for every stored row."""
        return {r[0]: (r[1], r[2]) for r in self.db.execute("SELECT run_id, fingerprint, outcome FROM runs")}

    def run_ids(self) -> list[str]:
        """Every stored run id, in :func:`natural_key` order."""
        return sorted((r[0] for r in self.db.execute("SELECT run_id FROM runs")), key=natural_key)

    def __len__(self):
        return self.db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]

    # -- CSV --------------------------------------------------------------------
    @staticmethod
    def _csv_values(row: dict) -> list:
        out = []
        for c in CSV_COLUMNS:
            v = row.get(c)
            if c in JSON_COLUMNS:
                v = json.dumps(v if v is not None else [], sort_keys=True)
            out.append("" if v is None else v)
        return out

    def write_csv(self) -> Path:
        """Rewrite ``results.csv`` from the store (every row, in run id order)."""
        tmp = self.csv_path.with_suffix(".csv.tmp")
        with tmp.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(CSV_COLUMNS)
            for row in self.rows():
                w.writerow(self._csv_values(row))
        tmp.replace(self.csv_path)
        return self.csv_path

    def append_csv(self, rows: Iterable[dict]) -> None:
        """Append rows to ``results.csv`` (the batch rewrites it whole at start and end)."""
        new = not self.csv_path.exists()
        with self.csv_path.open("a", newline="") as f:
            w = csv.writer(f)
            if new:
                w.writerow(CSV_COLUMNS)
            for row in rows:
                w.writerow(self._csv_values(row))

    def close(self) -> None:
        """Close the database connection."""
        self.db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return f"ResultStore({str(self.path)!r})"


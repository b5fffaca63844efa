"""The results store of a batch: ``DIR/results.sqlite`` (the truth) and ``DIR/results.csv``.

One row per run, keyed by its ``run_id``. A row holds every field of the run's
``result.json`` (lists and mappings as JSON text), the trace text, the
specification the run was made from (so that ``tacnav replay`` can make it
again) and a fingerprint of its inputs (so that a rerun notices a scenario or
strategy file that changed since).

Each row is committed as soon as its run ends, in WAL mode with
``synchronous=FULL`` (:data:`PRAGMAS`): a commit returns once the row is on
disk, so killing the batch (Ctrl-C, SIGTERM, SIGKILL) or an operating-system
crash loses no finished run, and a reader may look at the store while a batch
writes it. A store opened with ``readonly=True`` never writes (``mode=ro``, or
``immutable=1`` for a read-only directory without a write-ahead log), so
``tacnav report`` works on a read-only copy. A store whose file is damaged is
refused for writing (:class:`StoreError`, one line naming the file); for
reading, :meth:`ResultStore.rows` returns the rows that are intact and counts
the others in :attr:`ResultStore.unreadable`.

Stores written before a column was added (:data:`ADDED_COLUMNS`: the
structured failure reason, the planner calls) stay usable: a batch that writes
to one adds the columns (``ALTER TABLE``), a read-only store reads them as
empty (``NULL``).

The ``plan`` table holds the run ids (and fingerprints) of the last batch
made in the directory, so that :meth:`ResultStore.missing` can tell how many
of its runs have no result yet (left undone, or still running).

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

import contextlib
import csv
import json
import re
import sqlite3
import time
from pathlib import Path
from typing import Iterable
from urllib.parse import quote

from planning.errors import BatchError

__all__ = [
    "PRAGMAS",
    "COLUMNS",
    "ADDED_COLUMNS",
    "JSON_COLUMNS",
    "CSV_COLUMNS",
    "StoreError",
    "ResultStore",
    "row_from_result",
    "natural_key",
]

#: The PRAGMAs a writing store sets (docs/batch.md states them): a write-ahead log, and a
#: sync of it at every commit, so that a committed run survives an operating-system crash.
PRAGMAS = (("journal_mode", "WAL"), ("synchronous", "FULL"))
_SYNC_LEVELS = {"OFF": 0, "NORMAL": 1, "FULL": 2, "EXTRA": 3}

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
    ("planner_calls", "INTEGER"),
    ("navigations", "INTEGER"),
    ("learn_index", "INTEGER"),  # the run's place in its strategy's sequence (batch --learn), else NULL
]
#: Columns holding JSON text (decoded by :meth:`ResultStore.get` and :meth:`ResultStore.rows`).
JSON_COLUMNS = ("failures", "history", "result", "spec", "reason_term")
_OTHER = [
    ("reason_term", "TEXT"),  # JSON: the failure reason as {functor, args}, or null
    ("failures", "TEXT"),  # JSON list of {kind, at, arc|node}
    ("history", "TEXT"),  # JSON list of node ids
    ("result", "TEXT"),  # JSON: the complete result.json, every field
    ("spec", "TEXT"),  # JSON: what the run was made from (see reasoner.batch.plan.RunSpec)
    ("fingerprint", "TEXT"),  # hash of the run's inputs
    ("code_version", "TEXT"),  # hash of the tacnav sources that made the run
    ("trace", "TEXT"),  # the tactic trace (trace.txt)
    ("finished_at", "REAL"),  # Unix time the row was written
]
COLUMNS = tuple(name for name, _ in _SCALARS + _OTHER)
#: Columns that stores written by earlier versions lack: added when such a store is written to,
#: read as NULL from a read-only one.
ADDED_COLUMNS = {"planner_calls": "INTEGER", "reason_term": "TEXT", "learn_index": "INTEGER"}
#: The columns of results.csv: everything but the trace, the spec and the full result.
CSV_COLUMNS = tuple(c for c in COLUMNS if c not in ("trace", "spec", "result"))


def natural_key(run_id: str) -> list:
    """Sort key putting ``x_2`` before ``x_10``.

    >>> sorted(["a_10-s-10", "a_2-s-2", "a_1-s-1"], key=natural_key)
    ['a_1-s-1', 'a_2-s-2', 'a_10-s-10']
    """
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", run_id)]


class StoreError(BatchError):
    """The results directory cannot be used (not writable, not a tacnav store, damaged, full)."""


def _why(exc: BaseException) -> str:
    """An SQLite or OS error in a few words."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return str(exc) or type(exc).__name__


def row_from_result(result: dict, *, run_id: str, family: str | None = None, spec: dict | None = None,
                    fingerprint: str | None = None, code_version: str | None = None) -> dict:
    """The store row for one run's result dict (as ``run_scenario`` returns it).

    ``trace_text`` goes to the ``trace`` column; the other fields of ``result``
    are kept whole in ``result`` and the known ones are also spread into columns.
    """
    full = {k: v for k, v in result.items() if k != "trace_text"}
    row = {name: full.get(name) for name, _ in _SCALARS}
    row.update(run_id=run_id, family=family if family is not None else full.get("family"))
    if isinstance(row["goal"], list):  # a list of stops, as the entry point is called with it
        row["goal"] = "[" + ", ".join(str(g) for g in row["goal"]) + "]"
    row["reason_term"] = full.get("reason_term")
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

    def __init__(self, directory, *, readonly: bool = False):
        self.directory = Path(directory)
        self.readonly = readonly
        self.path = self.directory / "results.sqlite"
        self.csv_path = self.directory / "results.csv"
        #: Rows that :meth:`rows` could not read (a damaged page, a row that does not decode).
        self.unreadable = 0
        #: Why, in a few words (the first problem met), or "".
        self.unreadable_reason = ""
        #: For a read-only store: a note when the write-ahead log could not be read.
        self.note = ""
        if readonly:
            self._open_readonly()
            return
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(f"{self.directory}: cannot create the results directory ({exc.strerror})") from None
        db = None
        try:
            db = sqlite3.connect(self.path, timeout=30.0)
            for name, value in PRAGMAS:
                db.execute(f"PRAGMA {name}={value}")
            check = db.execute("PRAGMA quick_check(5)").fetchall()
            if check != [("ok",)]:
                raise sqlite3.DatabaseError("; ".join(str(r[0]) for r in check)[:300])
            cols = ", ".join(f"{n} {t}" for n, t in _SCALARS + _OTHER)
            db.execute(f"CREATE TABLE IF NOT EXISTS runs ({cols})")
            db.execute("CREATE TABLE IF NOT EXISTS plan (run_id TEXT PRIMARY KEY, fingerprint TEXT)")
            have = {r[1] for r in db.execute("PRAGMA table_info(runs)")}
            for name, kind in ADDED_COLUMNS.items():  # a store of an earlier version: add what it lacks
                if name not in have:
                    db.execute(f"ALTER TABLE runs ADD COLUMN {name} {kind}")
                    have.add(name)
            db.commit()
        except sqlite3.DatabaseError as exc:
            if db is not None:
                db.close()
            if (getattr(exc, "sqlite_errorname", None) or "SQLITE_CORRUPT") in ("SQLITE_CORRUPT", "SQLITE_NOTADB"):
                raise StoreError(
                    f"{self.path}: the results store is damaged ({_why(exc)}); nothing was written to it: "
                    f"`tacnav report {self.directory}` shows the rows that are intact; give another --out, "
                    "or move the file away to make every run again") from None
            raise StoreError(f"{self.path}: cannot use the results store ({_why(exc)})") from None
        self.db = db
        self._check_columns(have)

    def _check_columns(self, have) -> None:
        #: what each column is read as: itself, or NULL for an added column an old store lacks
        self._select = ", ".join(c if c in have else f"NULL AS {c}" for c in COLUMNS)
        missing = [c for c in COLUMNS if c not in have and c not in ADDED_COLUMNS]
        if missing:
            self.db.close()
            raise StoreError(f"{self.path}: results table lacks columns {', '.join(missing)}")

    def _open_readonly(self) -> None:
        """Open without ever writing: ``mode=ro``; where that cannot work (a read-only
        directory, where SQLite cannot make the WAL index), ``immutable=1``."""
        if not self.path.is_file():
            raise StoreError(f"{self.path}: no such results store")
        uri = f"file:{quote(str(self.path.resolve()))}"
        wal = self.path.with_name(self.path.name + "-wal")
        problem = None
        for how in ("mode=ro", "immutable=1"):
            db = None
            try:
                db = sqlite3.connect(f"{uri}?{how}", uri=True, timeout=30.0)
                have = {r[1] for r in db.execute("PRAGMA table_info(runs)")}
                self.db = db
                break
            except sqlite3.DatabaseError as exc:
                problem = problem or exc
                if db is not None:
                    db.close()
        else:
            raise StoreError(f"{self.path}: cannot read the results store ({_why(problem)})") from None
        if how == "immutable=1" and wal.is_file() and wal.stat().st_size > 0:
            self.note = (f"{wal.name} holds runs that are not merged into {self.path.name} yet and cannot be "
                         "read in this read-only directory; the summary leaves them out")
        if not have:
            self.db.close()
            raise StoreError(f"{self.path}: not a tacnav results store (no table runs)")
        self._check_columns(have)

    def _fail(self, what: str, exc: BaseException) -> StoreError:
        return StoreError(f"{self.path}: {what} ({_why(exc)})")

    # -- writing ----------------------------------------------------------------
    def put(self, row: dict) -> None:
        """Insert or replace one row and commit it at once."""
        if not row.get("run_id"):
            raise StoreError("a results row needs a run_id")
        values = []
        for c in COLUMNS:
            v = row.get(c)
            if c == "reason_term":
                v = json.dumps(v, sort_keys=True, default=str)
            elif c in JSON_COLUMNS:
                v = json.dumps(v if v is not None else ([] if c in ("failures", "history") else {}), sort_keys=True,
                               default=str)
            elif c == "finished_at" and v is None:
                v = time.time()
            elif c == "trace" and v is None:
                v = row.get("trace_text", "")
            values.append(v)
        marks = ", ".join("?" for _ in COLUMNS)
        try:
            with self.db:
                self.db.execute(f"INSERT OR REPLACE INTO runs ({', '.join(COLUMNS)}) VALUES ({marks})", values)
        except (sqlite3.Error, OverflowError) as exc:  # the transaction is rolled back: earlier rows intact
            raise self._fail(f"cannot record run {row['run_id']}", exc) from None

    def set_plan(self, runs: Iterable[tuple[str, str]]) -> None:
        """Record the (run_id, fingerprint) pairs of the batch about to be made (replacing the last)."""
        try:
            with self.db:
                self.db.execute("DELETE FROM plan")
                self.db.executemany("INSERT OR REPLACE INTO plan (run_id, fingerprint) VALUES (?, ?)", list(runs))
        except sqlite3.Error as exc:
            raise self._fail("cannot record the batch's plan", exc) from None

    # -- reading ----------------------------------------------------------------
    def _decode(self, rec) -> dict:
        row = dict(zip(COLUMNS, rec))
        for c in JSON_COLUMNS:
            if c == "reason_term":
                row[c] = json.loads(row[c]) if row[c] else None
            else:
                row[c] = json.loads(row[c]) if row[c] else ([] if c in ("failures", "history") else {})
        if not isinstance(row["run_id"], str) or not row["run_id"]:
            raise ValueError(f"run_id {row['run_id']!r} is not a run id")
        return row

    def _query(self, sql: str, args=()) -> list:
        try:
            return self.db.execute(sql, args).fetchall()
        except sqlite3.DatabaseError as exc:
            raise self._fail("cannot read the results store", exc) from None

    def get(self, run_id: str) -> dict | None:
        """The row of ``run_id``, decoded, or None."""
        recs = self._query(f"SELECT {self._select} FROM runs WHERE run_id = ?", (run_id,))
        if not recs:
            return None
        try:
            return self._decode(recs[0])
        except (ValueError, TypeError) as exc:
            raise StoreError(f"{self.path}: the row of run {run_id!r} is damaged ({exc})") from None

    def rows(self) -> list[dict]:
        """Every row that can be read, decoded, in :func:`natural_key` order of run_id.

        A damaged page makes the table unreadable as a whole; then each row is read
        on its own, by its rowid, and the rows that cannot be read or decoded are
        left out and counted in :attr:`unreadable` (:attr:`unreadable_reason` says why).
        """
        self.unreadable, self.unreadable_reason = 0, ""
        select = f"SELECT {self._select} FROM runs"
        try:
            recs = self.db.execute(select).fetchall()
        except sqlite3.DatabaseError as exc:
            recs = self._salvage(select, exc)
        out = []
        for rec in recs:
            try:
                out.append(self._decode(rec))
            except (ValueError, TypeError) as exc:
                self._unreadable(f"a row that does not decode: {exc}")
        return sorted(out, key=lambda r: natural_key(r["run_id"]))

    def _unreadable(self, why: str, n: int = 1) -> None:
        self.unreadable += n
        self.unreadable_reason = self.unreadable_reason or why[:200]

    def _salvage(self, select: str, exc: sqlite3.DatabaseError) -> list:
        """The rows of a damaged table, one by one (see :meth:`rows`)."""
        why = _why(exc)
        try:  # the rowids, from the run_id index (a b-tree of its own, often intact)
            rowids = [r[0] for r in self.db.execute(
                "SELECT rowid FROM runs INDEXED BY sqlite_autoindex_runs_1 ORDER BY run_id")]
        except sqlite3.DatabaseError:
            try:  # else every rowid up to the largest: the gaps make the count an upper bound
                top = self.db.execute("SELECT max(rowid) FROM runs").fetchone()[0] or 0
            except sqlite3.DatabaseError:
                self._unreadable(why, 0)
                return []
            rowids = range(1, top + 1)
        recs, lost = [], 0
        for rowid in rowids:
            try:
                rec = self.db.execute(f"{select} WHERE rowid = ?", (rowid,)).fetchone()
            except sqlite3.DatabaseError:
                lost += 1
                continue
            if rec is not None:
                recs.append(rec)
        self._unreadable(why, lost)
        if not lost:
            self.unreadable_reason = why  # damaged, though every row was found: say so anyway
        return recs

    def problem(self) -> str:
        """One line on what :meth:`rows` could not read (or "" when it read everything)."""
        if not self.unreadable and not self.unreadable_reason:
            return ""
        n = self.unreadable
        rows = f"{n} row{'s' if n != 1 else ''}" if n else "some rows"
        return f"{self.path}: {rows} could not be read ({self.unreadable_reason}) and are left out"

    def done_ids(self) -> set[str]:
        """The run ids that have a row."""
        return {r[0] for r in self._query("SELECT run_id FROM runs")}

    def fingerprints(self) -> dict[str, tuple[str | None, str]]:
        """run_id -> (fingerprint, outcome) for every stored row."""
        return {r[0]: (r[1], r[2]) for r in self._query("SELECT run_id, fingerprint, outcome FROM runs")}

    def undecodable(self) -> set[str]:
        """The run ids whose row does not decode (a JSON column that is not JSON): a batch makes them again."""
        bad = set()
        cols = [c for c in JSON_COLUMNS if f"NULL AS {c}" not in self._select]
        for rec in self._query(f"SELECT run_id, {', '.join(cols)} FROM runs"):
            try:
                for v in rec[1:]:
                    if v:
                        json.loads(v)
            except (ValueError, TypeError):
                bad.add(rec[0])
        return bad

    def run_ids(self) -> list[str]:
        """Every stored run id, in :func:`natural_key` order."""
        return sorted((r[0] for r in self._query("SELECT run_id FROM runs")), key=natural_key)

    def missing(self) -> int | None:
        """How many runs of the last batch's plan have no result with their inputs' fingerprint
        (left undone, interrupted, or still running); None when the store holds no plan."""
        try:
            if not self.db.execute("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'plan'").fetchone():
                return None
            return self.db.execute(
                "SELECT COUNT(*) FROM plan p LEFT JOIN runs r ON r.run_id = p.run_id "
                "AND r.fingerprint IS p.fingerprint WHERE r.run_id IS NULL").fetchone()[0]
        except sqlite3.DatabaseError:
            return None

    def __len__(self):
        return self._query("SELECT COUNT(*) FROM runs")[0][0]

    # -- CSV --------------------------------------------------------------------
    @staticmethod
    def _csv_values(row: dict) -> list:
        out = []
        for c in CSV_COLUMNS:
            v = row.get(c)
            if c in JSON_COLUMNS and not (c == "reason_term" and v is None):
                v = json.dumps(v if v is not None else [], sort_keys=True)
            out.append("" if v is None else v)
        return out

    def write_csv(self, rows: Iterable[dict] | None = None) -> Path:
        """Rewrite ``results.csv`` from the store (every row, in run id order), or from ``rows``."""
        return self.write_csv_rows(self.csv_path, self.rows() if rows is None else rows)

    @classmethod
    def write_csv_rows(cls, path, rows: Iterable[dict]) -> Path:
        """Write ``rows`` to the CSV file ``path`` (atomically: a reader sees the old file or the new)."""
        path = Path(path)
        tmp = path.with_suffix(".csv.tmp")
        try:
            with tmp.open("w", newline="") as f:
                w = csv.writer(f)
                w.writerow(CSV_COLUMNS)
                for row in rows:
                    w.writerow(cls._csv_values(row))
            tmp.replace(path)
        except OSError as exc:
            with contextlib.suppress(OSError):
                tmp.unlink()
            raise StoreError(f"{path}: cannot write ({_why(exc)})") from None
        return path

    def append_csv(self, rows: Iterable[dict]) -> None:
        """Append rows to ``results.csv`` (the batch rewrites it whole at start and end)."""
        new = not self.csv_path.exists()
        try:
            with self.csv_path.open("a", newline="") as f:
                w = csv.writer(f)
                if new:
                    w.writerow(CSV_COLUMNS)
                for row in rows:
                    w.writerow(self._csv_values(row))
        except OSError as exc:
            raise StoreError(f"{self.csv_path}: cannot write ({_why(exc)})") from None

    def close(self) -> None:
        """Close the database connection."""
        with contextlib.suppress(sqlite3.Error):
            self.db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return f"ResultStore({str(self.path)!r})"


"""The experience store: what a map learns during navigation, persisted in SQLite.

A :class:`~planning.map.TopoMap` acquires knowledge while the robot navigates:
failure descriptions on arcs, explicit ``set_arc_(in)accessible`` beliefs, the
learned crowding costs, and the navigation sessions themselves (where the robot
went and how it ended). :class:`ExperienceStore` keeps all of it in one SQLite
file (``sqlite3`` from the standard library; in memory by default), so that a
later run loads the map from its YAML file and then the experience on top:

>>> from planning.map import load_map, arc_add_failure_description, set_arc_inaccessible, arc_accessible
>>> store = ExperienceStore()                       # ":memory:"
>>> m = load_map("scenarios/maps/irst.yaml")
>>> m.now = 40.0
>>> _ = arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle")
>>> set_arc_inaccessible(m, "x_wc", "west_n1")
>>> store.save(m, session=Session(0.0, ("reception", "west_s", "x_wc"), "failure"))
1
>>> later = load_map("scenarios/maps/irst.yaml")
>>> store.load_into(later)                          # returns the arcs whose belief changed
[('west_n1', 'x_wc')]
>>> arc_accessible(later, "x_wc", "west_n1")
False

One store holds the experience of one map (by name); using it with another
map raises :class:`ExperienceError` naming both.

Time line
---------
Every run starts its simulated clock at 0, so the store keeps its own time
line: the first save puts the map's clock on it unchanged, and ``clock`` (in
the ``meta`` table) is the store time when the last save happened. Loading
shifts the stored records so that the last save lies ``elapsed`` simulated
seconds before the map's ``now`` (default: the map's ``crowding_expiry``, so
temporary beliefs such as crowding have expired while a fixed obstacle
stays); saving shifts the map's new records back. Saving a map that was not
loaded from the store appends its records after the store's clock, with the
same gap.

Schema (version :data:`SCHEMA_VERSION`)
---------------------------------------
``meta(key, value)``
    ``schema_version``, ``store_id`` (a random id given at creation),
    ``map_name``, ``clock``.
``sessions(id, start, path, outcome, details, recorded_at)``
    ``path`` and ``details`` are JSON; ``recorded_at`` is the UTC wall-clock
    time of the save.
``failures(id, seq, session, a, b, kind, time, term, details)``
    One row per :class:`~planning.map.Failure`; ``details`` is JSON.
``overrides(id, seq, session, a, b, kind, time)``
    One row per :class:`~planning.map.Override`.
``obstacles(id, seq, session, area, entry, exit, kind, time, term)``
    One row per located obstacle, :class:`~planning.map.Obstacle` (schema
    version 2): its belief follows the arcs' time line and revision rules.
``learned_costs(a, b, kind, value)``
    The learned part of an arc's cost (today only ``crowding``).
``crowding_by_hour(a, b, hour, value, count)``
    The crowding observed on an arc in each hour of the day (``hour`` 0-23,
    :data:`CROWDING_BIN`): the mean of ``count`` observations. Saved only for
    runs that know their time of day (a scenario's ``start_time``): each
    crowding failure is an observation of its crowd, each crossing of an arc
    without one an observation of 0 (at the hour the session started).
    Created at the first such save (a store without it reads as empty).

Arcs are stored with ``a < b``; ``seq`` orders failures and overrides
together; ``session`` is the session saved with the record, if any.

Learned costs are merged, not overwritten: at each save the map's new
``crowding`` failures are folded, in time order, into the stored learned cost
with the map's update rule (:func:`planning.map.learn_crowding`). For a map
loaded from the store this gives exactly the map's own learned cost.

Several writers
---------------
Processes may save into one store file at once. Each save is one
``BEGIN IMMEDIATE`` transaction that reads the clock, the record sequence and
the learned costs *inside* it, so that no save is lost nor folded twice: the
stored learned cost is the fold of every saved crowding observation in the
order the saves committed (their ``seq``). A writer that finds the file locked
waits for the others (up to ``timeout`` seconds, SQLite's busy timeout) instead
of failing.

A damaged store
---------------
Every value read back is checked (types, finite times, costs >= 0, JSON): a
row that is not what this module writes raises :class:`ExperienceError` naming
the file, the table, the row and what is wrong, e.g.
``e.sqlite: table failures, row 3: time nan is not a finite number``.
"""

from __future__ import annotations

import json
import math
import sqlite3
import uuid
from contextlib import contextmanager
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any, Mapping

from . import validate
from .errors import MapError, MapValueError, WrongType
from .map import (
    OVERRIDE_KINDS,
    Failure,
    Obstacle,
    Override,
    TopoMap,
    arc_records,
    crowding_observation,
    revise_arcs_accessibility,
)

__all__ = [
    "SCHEMA_VERSION", "FIXED_EXPIRY", "ExperienceError", "Session", "ExperienceStore",
    "open_experience", "passed_arcs", "record_passes", "arc_experience", "failure_probability",
    "CROWDING_BIN", "hour_of", "expected_crowding",
]

#: The version of the store's schema that this module reads and writes (2: located obstacles;
#: a version-1 store is upgraded when opened, by adding the ``obstacles`` table).
SCHEMA_VERSION = 2

#: Simulated seconds (on the store's time line) after which a fixed-obstacle belief that nothing
#: confirmed since is forgotten when the store is loaded (one hour: a dozen runs of a learning batch).
FIXED_EXPIRY = 3600.0

#: Seconds of a time-of-day bin of the crowding learned by the hour (one hour: 24 bins a day).
CROWDING_BIN = 3600.0

#: The records whose belief blocks an arc until something clears it.
_BLOCKING = ("fixed_obstacle", "set_inaccessible")

_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE sessions (
    id INTEGER PRIMARY KEY,
    start REAL NOT NULL,
    path TEXT NOT NULL,
    outcome TEXT NOT NULL,
    details TEXT NOT NULL,
    recorded_at TEXT NOT NULL
);
CREATE TABLE failures (
    id INTEGER PRIMARY KEY,
    seq INTEGER NOT NULL,
    session INTEGER REFERENCES sessions(id),
    a TEXT NOT NULL,
    b TEXT NOT NULL,
    kind TEXT NOT NULL,
    time REAL NOT NULL,
    term TEXT NOT NULL,
    details TEXT NOT NULL
);
CREATE TABLE overrides (
    id INTEGER PRIMARY KEY,
    seq INTEGER NOT NULL,
    session INTEGER REFERENCES sessions(id),
    a TEXT NOT NULL,
    b TEXT NOT NULL,
    kind TEXT NOT NULL,
    time REAL NOT NULL
);
CREATE TABLE obstacles (
    id INTEGER PRIMARY KEY,
    seq INTEGER NOT NULL,
    session INTEGER REFERENCES sessions(id),
    area TEXT NOT NULL,
    entry TEXT NOT NULL,
    exit TEXT NOT NULL,
    kind TEXT NOT NULL,
    time REAL NOT NULL,
    term TEXT NOT NULL
);
CREATE TABLE learned_costs (
    a TEXT NOT NULL,
    b TEXT NOT NULL,
    kind TEXT NOT NULL,
    value REAL NOT NULL,
    PRIMARY KEY (a, b, kind)
);
"""

_TABLES = {"meta", "sessions", "failures", "overrides", "obstacles", "learned_costs"}
_OBSTACLES_TABLE = _SCHEMA[_SCHEMA.index("CREATE TABLE obstacles"):_SCHEMA.index("CREATE TABLE learned_costs")]

_BY_HOUR = """CREATE TABLE IF NOT EXISTS crowding_by_hour (
    a TEXT NOT NULL,
    b TEXT NOT NULL,
    hour INTEGER NOT NULL,
    value REAL NOT NULL,
    count INTEGER NOT NULL,
    PRIMARY KEY (a, b, hour)
)"""


def hour_of(seconds_of_day: float) -> int:
    """The hour bin (0-23) of a time of day in seconds after midnight (past midnight wraps).

    >>> hour_of(9.5 * 3600), hour_of(23.99 * 3600 + 60), hour_of(-1.0)
    (9, 0, 23)
    """
    return int((float(seconds_of_day) % 86400.0) // CROWDING_BIN)

#: seconds a writer waits for another writer's transaction before giving up (SQLite's busy timeout)
BUSY_TIMEOUT = 60.0


class ExperienceError(MapError):
    """An experience store that cannot be used: unreadable, another schema, another map, unknown arcs."""

    kind = "experience"


@dataclass(frozen=True)
class Session:
    """One navigation session: where it started, the path it followed, how it ended.

    ``start`` is a simulated time: give it in the map's clock when saving;
    :meth:`ExperienceStore.sessions` returns it on the store's time line.
    ``outcome`` is a short word (e.g. ``success``, ``failure``); ``details``
    is any JSON-serialisable mapping.
    """

    start: float
    path: tuple
    outcome: str
    details: dict = field(default_factory=dict)
    id: int | None = None
    recorded_at: str | None = None


def _arc(a: str, b: str) -> tuple[str, str]:
    return (a, b) if a <= b else (b, a)


def _show(value, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


class _Row:
    """Checks the columns of one stored row; each problem is an ExperienceError naming file, table and row."""

    def __init__(self, store, table, rid):
        self.store, self.table, self.rid = store, table, rid

    def bad(self, what):
        return ExperienceError(f"{self.store.path}: table {self.table}, row {self.rid}: {what}")

    def text(self, col, v, *, empty=True):
        if not isinstance(v, str) or (not empty and not v):
            raise self.bad(f"{col} {_show(v)} is not {'a' if empty else 'a non-empty'} string")
        return v

    def integer(self, col, v, *, none=False):
        if (v is None and none) or _is_int(v):
            return v
        raise self.bad(f"{col} {_show(v)} is not an integer")

    def finite(self, col, v, *, nonneg=False):
        if not _is_finite(v) or (nonneg and v < 0):
            raise self.bad(f"{col} {_show(v)} is not a finite number{' >= 0' if nonneg else ''}")
        return float(v)

    def json(self, col, v, kind):
        if not isinstance(v, str):
            raise self.bad(f"{col} {_show(v)} is not JSON text")
        try:
            out = json.loads(v)
        except ValueError as exc:
            raise self.bad(f"{col} is not valid JSON ({getattr(exc, 'msg', exc)}): {_show(v)}") from None
        if not isinstance(out, kind):
            raise self.bad(f"{col} {_show(v)} is not a JSON {'list' if kind is list else 'object'}")
        return out


class ExperienceStore:
    """A SQLite file holding the experience of one map.

    Parameters
    ----------
    path : str or os.PathLike, default ":memory:"
        The SQLite file (created if missing). ``":memory:"`` keeps the store in
        this process only.
    timeout : float, default :data:`BUSY_TIMEOUT`
        Seconds a save waits for another process's save to finish before it
        gives up with :class:`ExperienceError` ("database is locked").

    Raises
    ------
    ExperienceError
        The file cannot be opened, is not a SQLite database, is another
        program's database, or was written with another schema version. Later,
        any read or save that meets a damaged row (see "A damaged store").
    """

    def __init__(self, path=":memory:", *, timeout: float = BUSY_TIMEOUT):
        self.path = str(path)
        self._conn = None
        try:
            # isolation_level=None: no implicit transactions; every write is an explicit BEGIN IMMEDIATE
            self._conn = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
            tables = self._tables()
            if not tables:
                with self._write():
                    if not self._tables():  # another process may have created it meanwhile
                        for statement in filter(str.strip, _SCHEMA.split(";")):
                            self._conn.execute(statement)
                        self._set_meta("schema_version", str(SCHEMA_VERSION))
                        self._set_meta("store_id", uuid.uuid4().hex)
                tables = self._tables()
        except sqlite3.Error as exc:
            if self._conn is not None:
                self._conn.close()
            raise ExperienceError(f"{self.path}: cannot open experience store ({exc})") from None
        if "meta" not in tables:
            self._conn.close()
            raise ExperienceError(f"{self.path}: not a tacnav experience store (no meta table)")
        try:
            version = self._meta("schema_version")
            if version == "1" and _TABLES - {"obstacles"} <= tables:  # before located obstacles: upgrade
                version, tables = self._upgrade_from_1(), self._tables()
            if version != str(SCHEMA_VERSION) or not _TABLES <= tables:
                raise ExperienceError(
                    f"{self.path}: experience store has schema version {version}, "
                    f"this tacnav reads version {SCHEMA_VERSION}"
                )
            #: identifies this store in the maps it was loaded into or saved from (``TopoMap.store_marks``)
            self.key = self._meta("store_id")
            if not isinstance(self.key, str) or not self.key:
                raise ExperienceError(f"{self.path}: table meta, key 'store_id': {_show(self.key)} is not a store id")
        except ExperienceError:
            self._conn.close()
            raise

    def _upgrade_from_1(self) -> str:
        """Add the ``obstacles`` table to a version-1 store; the new version."""
        try:
            with self._write():
                if self._meta("schema_version") == "1":
                    self._conn.execute(_OBSTACLES_TABLE)
                    self._set_meta("schema_version", str(SCHEMA_VERSION))
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot upgrade the experience store to version "
                                  f"{SCHEMA_VERSION} ({exc})") from None
        return self._meta("schema_version")

    def _tables(self) -> set:
        return {r[0] for r in self._conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}

    @contextmanager
    def _write(self):
        """One write transaction, holding SQLite's write lock from its start (``BEGIN IMMEDIATE``)."""
        self._conn.execute("BEGIN IMMEDIATE")
        try:
            yield
            self._conn.execute("COMMIT")
        except BaseException:
            if self._conn.in_transaction:
                self._conn.execute("ROLLBACK")
            raise

    @contextmanager
    def _read(self):
        """A read transaction: the reads inside it see one snapshot of the file."""
        try:
            self._conn.execute("BEGIN")
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot read the experience store ({exc})") from None
        try:
            yield
        finally:
            if self._conn.in_transaction:
                self._conn.execute("COMMIT")

    def _select(self, table: str, sql: str) -> list:
        try:
            return self._conn.execute(sql).fetchall()
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot read table {table} ({exc})") from None

    def __repr__(self):
        return f"ExperienceStore({self.path!r}, map={self.map_name!r})"

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self) -> None:
        """Close the SQLite connection (an in-memory store is then gone)."""
        self._conn.close()

    # -- meta -----------------------------------------------------------------
    def _meta(self, key):
        try:
            row = self._conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot read table meta ({exc})") from None
        return row[0] if row else None

    def _set_meta(self, key, value):
        self._conn.execute("INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)", (key, str(value)))

    @property
    def map_name(self) -> str | None:
        """The name of the map whose experience this store holds (None while empty)."""
        name = self._meta("map_name")
        if name is not None and (not isinstance(name, str) or not name):
            raise ExperienceError(f"{self.path}: table meta, key 'map_name': {_show(name)} is not a map name")
        return name

    @property
    def clock(self) -> float | None:
        """The store time of the last save (None while empty)."""
        value = self._meta("clock")
        if value is None:
            return None
        try:
            clock = float(value)
        except (TypeError, ValueError):
            clock = math.nan
        if not math.isfinite(clock):
            raise ExperienceError(f"{self.path}: table meta, key 'clock': {_show(value)} is not a finite number")
        return clock

    def _check_map(self, m: TopoMap) -> None:
        name = self.map_name
        if name is not None and name != m.name:
            raise ExperienceError(
                f"{self.path}: experience store holds the experience of map {name!r}, not of map {m.name!r}"
            )

    def _gap(self, m: TopoMap, elapsed) -> float:
        gap = m.crowding_expiry if elapsed is None else elapsed
        what = "a finite number of seconds >= 0"
        return validate.number(gap, "elapsed", low=0, what=what, bound=what, sep=" ", error=MapValueError)

    # -- reading --------------------------------------------------------------
    def sessions(self) -> list[Session]:
        """The recorded sessions, oldest first (``start`` on the store's time line)."""
        rows = self._select("sessions", "SELECT id, start, path, outcome, details, recorded_at FROM sessions ORDER BY id")
        out = []
        for sid, start, path, outcome, details, recorded_at in rows:
            r = _Row(self, "sessions", sid)
            nodes = r.json("path", path, list)
            for node in nodes:
                r.text("a node of path", node, empty=False)
            out.append(Session(
                r.finite("start", start), tuple(nodes), r.text("outcome", outcome, empty=False),
                r.json("details", details, dict), sid, r.text("recorded_at", recorded_at),
            ))
        return out

    def failures(self) -> list[tuple[str, str, Failure]]:
        """Every stored failure as ``(a, b, Failure)``, in record order (store time line)."""
        rows = self._select(
            "failures", "SELECT id, seq, session, a, b, kind, time, term, details FROM failures ORDER BY seq, id"
        )
        out = []
        for rid, seq, session, a, b, kind, t, term, det in rows:
            r = _Row(self, "failures", rid)
            r.integer("session", session, none=True)
            failure = Failure(
                r.text("kind", kind, empty=False), r.finite("time", t), r.text("term", term, empty=False),
                tuple(r.json("details", det, list)), r.integer("seq", seq),
            )
            out.append((r.text("a", a, empty=False), r.text("b", b, empty=False), failure))
        return out

    def overrides(self) -> list[tuple[str, str, Override]]:
        """Every stored override as ``(a, b, Override)``, in record order (store time line)."""
        rows = self._select("overrides", "SELECT id, seq, session, a, b, kind, time FROM overrides ORDER BY seq, id")
        out = []
        for rid, seq, session, a, b, kind, t in rows:
            r = _Row(self, "overrides", rid)
            r.integer("session", session, none=True)
            if kind not in OVERRIDE_KINDS:
                raise r.bad(f"unknown override kind {_show(kind)} (known: {', '.join(OVERRIDE_KINDS)})")
            out.append((r.text("a", a, empty=False), r.text("b", b, empty=False),
                        Override(kind, r.finite("time", t), r.integer("seq", seq))))
        return out

    def obstacles(self) -> list[Obstacle]:
        """Every stored located obstacle, in record order (store time line)."""
        rows = self._select(
            "obstacles", "SELECT id, seq, session, area, entry, exit, kind, time, term FROM obstacles ORDER BY seq, id"
        )
        out = []
        for rid, seq, session, area, entry, exit_, kind, t, term in rows:
            r = _Row(self, "obstacles", rid)
            r.integer("session", session, none=True)
            out.append(Obstacle(
                r.text("area", area, empty=False), r.text("entry", entry, empty=False),
                r.text("exit", exit_, empty=False), r.text("kind", kind, empty=False), r.finite("time", t),
                r.text("term", term, empty=False), r.integer("seq", seq),
            ))
        return out

    def learned_costs(self) -> dict[tuple[str, str, str], float]:
        """The learned costs, ``{(a, b, kind): value}`` with ``a < b``."""
        rows = self._select("learned_costs", "SELECT rowid, a, b, kind, value FROM learned_costs ORDER BY a, b, kind")
        out = {}
        for rid, a, b, kind, value in rows:
            r = _Row(self, "learned_costs", rid)
            if kind != "crowding":
                raise r.bad(f"unknown learned cost kind {_show(kind)} (known: crowding)")
            key = (r.text("a", a, empty=False), r.text("b", b, empty=False), kind)
            out[key] = r.finite("value", value, nonneg=True)
        return out

    def crowding_by_hour(self) -> dict[tuple[str, str, int], tuple[float, int]]:
        """The crowding learned by the hour, ``{(a, b, hour): (mean, count)}`` with ``a < b``."""
        if "crowding_by_hour" not in self._tables():
            return {}
        rows = self._select("crowding_by_hour",
                            "SELECT rowid, a, b, hour, value, count FROM crowding_by_hour ORDER BY a, b, hour")
        out = {}
        for rid, a, b, hour, value, count in rows:
            r = _Row(self, "crowding_by_hour", rid)
            h = r.integer("hour", hour)
            if not 0 <= h < 24:
                raise r.bad(f"hour {h} is not an hour of the day (0-23)")
            n = r.integer("count", count)
            if n < 1:
                raise r.bad(f"count {n} is not a number of observations >= 1")
            out[r.text("a", a, empty=False), r.text("b", b, empty=False), h] = (r.finite("value", value, nonneg=True), n)
        return out

    # -- writing --------------------------------------------------------------
    def save(self, m: TopoMap, *, session: Session | Mapping[str, Any] | None = None, elapsed=None,
             start_time: float | None = None) -> int | None:
        """Persist what the map learned since it was loaded from (or last saved to) this store.

        Parameters
        ----------
        m : TopoMap
            The map; its new failures and overrides are appended, its new
            crowding observations folded into the learned costs.
        session : Session or mapping, optional
            A navigation session to record (``start``, ``path``, ``outcome``,
            optional ``details``); the records saved with it point to it.
        elapsed : float, optional
            Only for a map not loaded from this store that is saved into a
            non-empty one: the simulated gap between the store's clock and the
            map's time 0 (default ``m.crowding_expiry``).
        start_time : float, optional
            The time of day (seconds after midnight) of the map's time 0: the
            new crowding failures, and the session's crossings without one,
            are folded into ``crowding_by_hour``.

        Returns
        -------
        int or None
            The new session's id, or None without a session.

        The whole save is one transaction: on any error nothing is written.
        """
        self._check_map(m)
        sess = self._session(m, session)
        mark = m.store_marks.get(self.key)
        try:
            with self._write():  # everything read from here on is read under the write lock
                self._check_map(m)
                clock = self.clock
                if mark is None:
                    offset = 0.0 if clock is None else -(clock + self._gap(m, elapsed))
                    known: set = set()
                else:
                    offset, known = mark
                new = []
                for a, b, e in m.graph.edges(data=True):
                    for rec in arc_records(e):
                        if rec.seq not in known:
                            new.append((rec.time, rec.seq, *_arc(a, b), rec))
                for rec in m.obstacles:
                    if rec.seq not in known:
                        new.append((rec.time, rec.seq, rec.area, rec.area, rec))
                new.sort(key=lambda r: (r[0], r[1]))
                learned = self.learned_costs()
                changed = set()
                sid = None
                if sess is not None:
                    cur = self._conn.execute(
                        "INSERT INTO sessions (start, path, outcome, details, recorded_at) VALUES (?, ?, ?, ?, ?)",
                        (
                            sess.start - offset,
                            json.dumps(list(sess.path)),
                            sess.outcome,
                            json.dumps(sess.details, default=str),
                            datetime.now(timezone.utc).isoformat(timespec="seconds"),
                        ),
                    )
                    sid = cur.lastrowid
                seq = self._next_seq()
                for _, _, a, b, rec in new:
                    if isinstance(rec, Obstacle):
                        self._conn.execute(
                            "INSERT INTO obstacles (seq, session, area, entry, exit, kind, time, term)"
                            " VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                            (seq, sid, rec.area, rec.entry, rec.exit, rec.kind, rec.time - offset, rec.term),
                        )
                    elif isinstance(rec, Failure):
                        self._conn.execute(
                            "INSERT INTO failures (seq, session, a, b, kind, time, term, details)"
                            " VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                            (seq, sid, a, b, rec.kind, rec.time - offset, rec.term,
                             json.dumps(list(rec.details), default=str)),
                        )
                        if rec.kind == "crowding":
                            old = learned.get((a, b, "crowding"), 0.0)
                            learned[a, b, "crowding"] = old + m.learning_rate * (
                                crowding_observation(m, rec.term) - old
                            )
                            changed.add((a, b, "crowding"))
                    else:
                        self._conn.execute(
                            "INSERT INTO overrides (seq, session, a, b, kind, time) VALUES (?, ?, ?, ?, ?, ?)",
                            (seq, sid, a, b, rec.kind, rec.time - offset),
                        )
                    seq += 1
                self._conn.executemany(
                    "INSERT OR REPLACE INTO learned_costs (a, b, kind, value) VALUES (?, ?, ?, ?)",
                    [(a, b, kind, learned[a, b, kind]) for a, b, kind in sorted(changed)],
                )
                if start_time is not None:
                    self._save_by_hour(m, new, sess, float(start_time))
                self._set_meta("map_name", m.name)
                now = m.now - offset
                self._set_meta("clock", repr(now if clock is None else max(clock, now)))
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot save the experience of map {m.name!r} ({exc})") from None
        m.store_marks[self.key] = (offset, known | {r[1] for r in new})
        return sid

    def _save_by_hour(self, m: TopoMap, new, sess, start_time: float) -> None:
        """Fold this save's crowding observations into ``crowding_by_hour`` (inside save's transaction)."""
        seen = []  # (a, b, hour, observed)
        crowded = set()
        for t, _, a, b, rec in new:
            if isinstance(rec, Failure) and rec.kind == "crowding":
                seen.append((a, b, hour_of(start_time + t), crowding_observation(m, rec.term)))
                crowded.add((a, b))
        if sess is not None:
            hour = hour_of(start_time + sess.start)
            for a, b in dict.fromkeys(passed_arcs(m, sess.path)):
                if (a, b) not in crowded:
                    seen.append((a, b, hour, 0.0))
        if not seen:
            return
        self._conn.execute(_BY_HOUR)
        table = self.crowding_by_hour()
        for a, b, hour, observed in seen:
            mean, n = table.get((a, b, hour), (0.0, 0))
            table[a, b, hour] = (mean + (observed - mean) / (n + 1), n + 1)
        touched = sorted({(a, b, hour) for a, b, hour, _ in seen})
        self._conn.executemany(
            "INSERT OR REPLACE INTO crowding_by_hour (a, b, hour, value, count) VALUES (?, ?, ?, ?, ?)",
            [(a, b, h, *table[a, b, h]) for a, b, h in touched])

    def _next_seq(self) -> int:
        top = 0
        for table in ("failures", "overrides", "obstacles"):
            bad = self._select(table, f"SELECT id, seq FROM {table} WHERE typeof(seq) != 'integer' LIMIT 1")
            if bad:
                raise _Row(self, table, bad[0][0]).bad(f"seq {_show(bad[0][1])} is not an integer")
            row = self._select(table, f"SELECT MAX(seq) FROM {table}")
            top = max(top, row[0][0] or 0)
        return top + 1

    def _session(self, m: TopoMap, session) -> Session | None:
        if session is None:
            return None
        if isinstance(session, Mapping):
            unknown = set(session) - {"start", "path", "outcome", "details"}
            if unknown:
                raise MapValueError(f"session: unknown keys {sorted(unknown)} (known: start, path, outcome, details)")
            try:
                session = Session(
                    session["start"], tuple(session["path"]), session["outcome"], dict(session.get("details") or {})
                )
            except KeyError as exc:
                raise MapValueError(f"session: missing key {exc.args[0]!r}") from None
        if not isinstance(session, Session):
            raise WrongType(f"session must be a Session or a mapping, not {type(session).__name__}",
                            expected="session", culprit=session)
        if isinstance(session.start, bool) or not isinstance(session.start, (int, float)):
            raise MapValueError(f"session start must be a simulated time in seconds, not {session.start!r}")
        if not isinstance(session.outcome, str) or not session.outcome:
            raise MapValueError(f"session outcome must be a non-empty string, not {session.outcome!r}")
        for node in session.path:
            m.check_node(node)
        try:
            json.dumps(session.details)
        except (TypeError, ValueError) as exc:
            raise MapValueError(f"session details must be JSON-serialisable ({exc})") from None
        return session

    # -- loading --------------------------------------------------------------
    def load_into(self, m: TopoMap, *, elapsed=None, fixed_expiry: float = FIXED_EXPIRY,
                  start_time: float | None = None) -> list[tuple[str, str]]:
        """Apply the stored experience on top of a freshly loaded map, then revise its beliefs.

        In order: the learned costs, the failures and overrides (shifted onto
        the map's clock, see the module's "Time line"), then
        :func:`~planning.map.revise_arcs_accessibility` at ``m.now``.

        Parameters
        ----------
        m : TopoMap
            The map, usually just loaded with :func:`~planning.map.load_map`.
        elapsed : float, optional
            Simulated seconds between the last save and ``m.now``; default
            ``m.crowding_expiry``, so that temporary beliefs have expired.
        fixed_expiry : float, default :data:`FIXED_EXPIRY`
            A fixed-obstacle belief (a ``fixed_obstacle`` failure or a
            ``set_arc_inaccessible``) whose last blocking record is older than
            this (on the map's clock, at ``m.now``) is forgotten: a
            ``cleared(expired)`` failure is added at its expiry (and saved
            with the map's other new records).
        start_time : float, optional
            The time of day (seconds after midnight) of the map's time 0. The
            crowding learned by the hour is kept on each arc
            (``crowding_by_hour``: hour -> (mean, count)) and, for an arc
            observed in the hour the run starts, its ``crowding`` cost is the
            prior plus that hour's mean instead of the learned average: what
            ``least_crowded_path`` plans with.

        What is never carried: a crowding belief. Crowding failures expire
        with ``elapsed``; a ``set_arc_inaccessible`` that follows a
        ``crowding`` failure on its arc (no ``fixed_obstacle`` in between) is
        a cut made because of the crowd and is not loaded (the store keeps
        it). The learned crowding cost is carried.

        Returns
        -------
        list of (str, str)
            The arcs whose accessibility changed (see ``revise_arcs_accessibility``).

        Raises
        ------
        ExperienceError
            The store holds another map's experience, or refers to an arc the
            map does not have, or was already loaded into this map. Nothing is
            applied then.
        """
        self._check_map(m)
        expiry = validate.number(fixed_expiry, "fixed_expiry", positive=True, sep=" ", error=MapValueError)
        if self.key in m.store_marks:
            raise ExperienceError(f"{self.path}: experience already loaded into (or saved from) map {m.name!r}")
        with self._read():  # one snapshot, even while other processes save
            failures, overrides, learned = self.failures(), self.overrides(), self.learned_costs()
            obstacles = self.obstacles()
            sessions = self.sessions()
            by_hour = self.crowding_by_hour()
            clock = self.clock
        offset = 0.0 if clock is None else m.now - self._gap(m, elapsed) - clock
        for a, b, *_ in [*failures, *overrides, *learned, *by_hour]:
            if not m.graph.has_edge(a, b):
                raise ExperienceError(
                    f"{self.path}: the experience refers to arc {a}-{b}, which map {m.name!r} "
                    f"(from {m.source}) does not have"
                )
        for rec in obstacles:
            for n in (rec.entry, rec.exit):
                if not m.graph.has_edge(rec.area, n):
                    raise ExperienceError(
                        f"{self.path}: the experience refers to arc {rec.area}-{n} (a located obstacle), which "
                        f"map {m.name!r} (from {m.source}) does not have"
                    )
        stats = _session_stats(m, sessions, offset)
        for (a, b, _), value in learned.items():
            e = m.graph.edges[a, b]
            e["learned_crowding"] = value
            e["crowding"] = e["prior_crowding"] + value
        hours: dict = {}
        for (a, b, hour), value in by_hour.items():
            hours.setdefault((a, b), {})[hour] = value
        if start_time is not None:
            m.graph.graph["start_time"] = float(start_time)
            now_hour = hour_of(float(start_time) + m.now)
        for (a, b), table in hours.items():
            e = m.graph.edges[a, b]
            e["crowding_by_hour"] = dict(sorted(table.items()))
            if start_time is not None and now_hour in table:
                e["crowding"] = e["prior_crowding"] + table[now_hour][0]
        known = set()
        records = sorted([*failures, *overrides, *((o.area, o.area, o) for o in obstacles)], key=lambda r: r[2].seq)
        last_failure: dict = {}  # arc -> kind of its last failure (crowding cuts are not carried)
        last_block: dict = {}  # arc -> time of its last blocking record on the map's clock, None once cleared
        for a, b, rec in records:
            if isinstance(rec, Obstacle):  # a located obstacle: revised by the map's own rules
                seq = m.next_seq()
                known.add(seq)
                m.obstacles.append(Obstacle(rec.area, rec.entry, rec.exit, rec.kind, rec.time + offset, rec.term, seq))
                continue
            e = m.graph.edges[a, b]
            arc = _arc(a, b)
            if isinstance(rec, Failure):
                seq = m.next_seq()
                e["failures"].append(Failure(rec.kind, rec.time + offset, rec.term, rec.details, seq))
                if rec.kind != "cleared":
                    last_failure[arc] = rec.kind
            elif rec.kind == "set_inaccessible" and last_failure.get(arc) == "crowding":
                continue  # a cut because of a crowd: a temporary belief
            else:
                seq = m.next_seq()
                e["overrides"].append(Override(rec.kind, rec.time + offset, seq))
            known.add(seq)
            if rec.kind in _BLOCKING:
                last_block[arc] = rec.time + offset
            elif rec.kind in ("cleared", "set_accessible"):
                last_block[arc] = None
                last_failure.pop(arc, None)
        for (a, b), t in sorted(last_block.items()):
            if t is not None and t + expiry <= m.now:
                m.graph.edges[a, b]["failures"].append(
                    Failure("cleared", t + expiry, "cleared(expired)", ("expired",), m.next_seq()))
        for (a, b), st in stats.items():
            m.graph.edges[a, b]["experience"] = st
        m.store_marks[self.key] = (offset, known)
        return revise_arcs_accessibility(m)

    @property
    def records_known(self) -> int:
        """How many failure, override and located-obstacle records the store holds."""
        return sum(self._select(t, f"SELECT COUNT(*) FROM {t}")[0][0] for t in ("failures", "overrides", "obstacles"))


# -- a run's experience: what the runner and the shell call ------------------------------------------


def _session_stats(m: TopoMap, sessions, offset: float) -> dict:
    """Per arc (sorted pair) of the map: ``(passes, ((kind, count), ...), last_seen)`` over the sessions.

    A pass is a step of a session's path between two nodes an arc joins; a
    failure is one of the navigation failures its details list (``failures``:
    ``kind``, ``at``, ``arc``); ``last_seen`` is the map-clock time of the
    latest of the session ends and failures that concern the arc.
    """
    passes: dict = {}
    kinds: dict = {}
    seen: dict = {}
    for sess in sessions:
        end = sess.start + offset + _seconds(sess.details.get("sim_time"))
        for arc in passed_arcs(m, sess.path):
            passes[arc] = passes.get(arc, 0) + 1
            seen[arc] = max(seen.get(arc, -math.inf), end)
        for f in sess.details.get("failures") or ():
            arc = f.get("arc") if isinstance(f, dict) else None
            kind = f.get("kind") if isinstance(f, dict) else None
            if not (isinstance(arc, list) and len(arc) == 2 and all(isinstance(n, str) for n in arc)
                    and isinstance(kind, str) and kind and m.graph.has_edge(*arc)):
                continue  # a failure that names no arc of the map (a lost robot, a node)
            arc = _arc(*arc)
            kinds.setdefault(arc, {})
            kinds[arc][kind] = kinds[arc].get(kind, 0) + 1
            seen[arc] = max(seen.get(arc, -math.inf), sess.start + offset + _seconds(f.get("at")))
    return {arc: (passes.get(arc, 0), tuple(sorted(kinds.get(arc, {}).items())), seen[arc]) for arc in seen}


def _seconds(v) -> float:
    return float(v) if _is_finite(v) else 0.0


def passed_arcs(m: TopoMap, path) -> list[tuple[str, str]]:
    """The arcs (sorted pairs) a navigation history crossed, once per crossing, in order.

    >>> from planning.map import load_map
    >>> passed_arcs(load_map("scenarios/maps/irst.yaml"), ["reception", "west_s", "x_wc", "x_wc"])
    [('reception', 'west_s'), ('west_s', 'x_wc')]
    """
    return [_arc(a, b) for a, b in zip(path, path[1:]) if a != b and m.graph.has_edge(a, b)]


def record_passes(m: TopoMap, history, *, start: float = 0.0) -> list[tuple[str, str]]:
    """A navigation that passed a place again clears the fixed-obstacle beliefs of earlier runs there.

    For every arc of ``history`` (the run's navigation history) that a
    blocking record older than ``start`` (the run's start, so loaded from a
    store) blocks, add a ``cleared(passed)`` failure just before ``start``:
    it forgets the earlier beliefs and none of this run's own. Returns the
    arcs cleared.
    """
    out = []
    t = math.nextafter(float(start), -math.inf)
    for a, b in dict.fromkeys(passed_arcs(m, history)):
        e = m.graph.edges[a, b]
        blocked = False
        for rec in arc_records(e):
            if rec.time >= start:
                break
            if rec.kind in _BLOCKING:
                blocked = True
            elif rec.kind in ("cleared", "set_accessible"):
                blocked = False
        if blocked:
            e["failures"].append(Failure("cleared", t, "cleared(passed)", ("passed",), m.next_seq()))
            out.append((a, b))
    return out


def open_experience(path, m: TopoMap, *, start_time: float | None = None) -> tuple["ExperienceStore", int]:
    """Open the store at ``path`` and load it into the freshly loaded map ``m``; ``(store, records loaded)``.

    What ``--experience FILE`` does at a run's start. :class:`ExperienceError`
    (one line naming the file) when the file is not a store, is damaged, or
    holds another map's experience; nothing is applied to ``m`` then.
    """
    store = ExperienceStore(path)
    try:
        store.load_into(m, start_time=start_time)
    except BaseException:
        store.close()
        raise
    return store, len(m.store_marks[store.key][1])


def save_run(store: "ExperienceStore", m: TopoMap, *, outcome: str, history, details: dict,
             start: float = 0.0, start_time: float | None = None) -> int:
    """Save a run's session and what its map learned into ``store``; the number of records saved.

    ``history`` is the navigation history (the session's path; the arcs it
    crossed clear the earlier runs' fixed-obstacle beliefs, see
    :func:`record_passes`); ``details`` the session's details (``failures``,
    ``sim_time``, ...).
    """
    record_passes(m, history, start=start)
    before = len(m.store_marks.get(store.key, (0.0, set()))[1])
    store.save(m, session=Session(start, tuple(history), outcome, details), start_time=start_time)
    return len(m.store_marks[store.key][1]) - before


def arc_experience(m: TopoMap, a: str, b: str, *, history=(), failures=()) -> dict:
    """What the map knows from experience about the arc a-b.

    ``passes``: the crossings of the arc by the stored sessions plus this
    run's ``history``; ``failures``: the navigation failures reported on the
    arc, by kind (stored sessions, plus this run's ``failures``, dicts with
    ``kind`` and ``arc``); ``descriptions``: the failure descriptions the
    map holds on the arc, by kind (loaded and this run's; ``cleared`` left
    out); ``last_seen``: the map-clock time of the latest evidence (None if none).

    >>> from planning.map import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> arc_experience(m, "x_wc", "west_n1", history=["x_wc", "west_n1"])["passes"]
    1
    """
    e = m.check_arc(a, b)
    arc = _arc(a, b)
    passes, kinds, seen = e.get("experience", (0, (), None))
    kinds = dict(kinds)
    now_seen = False
    n = passed_arcs(m, list(history)).count(arc)
    if n:
        passes += n
        now_seen = True
    for f in failures:
        fa = f.get("arc") or ()
        if len(fa) == 2 and _arc(*fa) == arc:
            kinds[f["kind"]] = kinds.get(f["kind"], 0) + 1
            now_seen = True
    descriptions: dict = {}
    for rec in e["failures"]:
        if rec.kind != "cleared":
            descriptions[rec.kind] = descriptions.get(rec.kind, 0) + 1
            seen = rec.time if seen is None else max(seen, rec.time)
    if now_seen:
        seen = m.now
    return {"passes": passes, "failures": dict(sorted(kinds.items())),
            "descriptions": dict(sorted(descriptions.items())), "last_seen": seen}


def failure_probability(m: TopoMap, a: str, b: str, **kw) -> float:
    """The estimated probability that a navigation over a-b fails: Laplace-smoothed ``(F + 1) / (P + F + 2)``.

    ``P`` the passes and ``F`` the navigation failures of :func:`arc_experience`
    (the keyword arguments are its own): 0.5 for an arc never tried, falling
    towards 0 as the arc keeps being passed, towards 1 as it keeps failing.

    >>> from planning.map import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> failure_probability(m, "x_wc", "west_n1")
    0.5
    >>> failure_probability(m, "x_wc", "west_n1", history=["x_wc", "west_n1", "x_wc", "west_n1"])
    0.2
    """
    st = arc_experience(m, a, b, **kw)
    f = sum(st["failures"].values())
    return (f + 1) / (st["passes"] + f + 2)


def expected_crowding(m: TopoMap, a: str, b: str, hour: int | None = None) -> tuple[float, int]:
    """The crowding expected on the arc at ``hour`` (hours after midnight, ``0 <= hour < 24``, in the bin of
    its whole hour; default: the hour now, when the map knows its
    time of day) and the number of observations behind it: ``(prior + that hour's mean, count)``, or the
    arc's ``crowding`` cost and 0 when that hour was never observed.

    >>> from planning.map import load_map
    >>> expected_crowding(load_map("scenarios/maps/irst.yaml"), "central", "x_wc", 9)
    (1.0, 0)
    """
    e = m.check_arc(a, b)
    if hour is None:
        start = m.graph.graph.get("start_time")
        if start is None:
            return e["crowding"], 0
        hour = hour_of(start + m.now)
    if isinstance(hour, bool) or not isinstance(hour, (int, float)) or not 0 <= hour < 24:
        raise MapValueError(f"hour must be a number of hours after midnight, 0 =< hour < 24, not {hour!r}",
                            domain="hour_of_day", culprit=hour)
    found = e.get("crowding_by_hour", {}).get(int(hour))
    if found is None:
        return e["crowding"], 0
    return e["prior_crowding"] + found[0], found[1]

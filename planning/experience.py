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

__all__ = ["SCHEMA_VERSION", "ExperienceError", "Session", "ExperienceStore"]

#: The version of the store's schema that this module reads and writes (2: located obstacles;
#: a version-1 store is upgraded when opened, by adding the ``obstacles`` table).
SCHEMA_VERSION = 2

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

    # -- writing --------------------------------------------------------------
    def save(self, m: TopoMap, *, session: Session | Mapping[str, Any] | None = None, elapsed=None) -> int | None:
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
                self._set_meta("map_name", m.name)
                now = m.now - offset
                self._set_meta("clock", repr(now if clock is None else max(clock, now)))
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot save the experience of map {m.name!r} ({exc})") from None
        m.store_marks[self.key] = (offset, known | {r[1] for r in new})
        return sid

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
    def load_into(self, m: TopoMap, *, elapsed=None) -> list[tuple[str, str]]:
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
        if self.key in m.store_marks:
            raise ExperienceError(f"{self.path}: experience already loaded into (or saved from) map {m.name!r}")
        with self._read():  # one snapshot, even while other processes save
            failures, overrides, learned = self.failures(), self.overrides(), self.learned_costs()
            obstacles = self.obstacles()
            clock = self.clock
        offset = 0.0 if clock is None else m.now - self._gap(m, elapsed) - clock
        for a, b, *_ in [*failures, *overrides, *learned]:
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
        for (a, b, _), value in learned.items():
            e = m.graph.edges[a, b]
            e["learned_crowding"] = value
            e["crowding"] = e["prior_crowding"] + value
        known = set()
        records = sorted([*failures, *overrides, *((o.area, o.area, o) for o in obstacles)], key=lambda r: r[2].seq)
        for a, b, rec in records:
            seq = m.next_seq()
            known.add(seq)
            if isinstance(rec, Obstacle):
                m.obstacles.append(Obstacle(rec.area, rec.entry, rec.exit, rec.kind, rec.time + offset, rec.term, seq))
                continue
            e = m.graph.edges[a, b]
            if isinstance(rec, Failure):
                e["failures"].append(Failure(rec.kind, rec.time + offset, rec.term, rec.details, seq))
            else:
                e["overrides"].append(Override(rec.kind, rec.time + offset, seq))
        m.store_marks[self.key] = (offset, known)
        return revise_arcs_accessibility(m)

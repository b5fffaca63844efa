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
``learned_costs(a, b, kind, value)``
    The learned part of an arc's cost (today only ``crowding``).

Arcs are stored with ``a < b``; ``seq`` orders failures and overrides
together; ``session`` is the session saved with the record, if any.

Learned costs are merged, not overwritten: at each save the map's new
``crowding`` failures are folded, in time order, into the stored learned cost
with the map's update rule (:func:`planning.map.learn_crowding`). For a map
loaded from the store this gives exactly the map's own learned cost.
"""

from __future__ import annotations

import json
import math
import sqlite3
import uuid
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any, Mapping

from .errors import MapError
from .map import (
    OVERRIDE_KINDS,
    Failure,
    Override,
    TopoMap,
    arc_records,
    crowding_observation,
    revise_arcs_accessibility,
)

__all__ = ["SCHEMA_VERSION", "ExperienceError", "Session", "ExperienceStore"]

#: The version of the store's schema that this module reads and writes.
SCHEMA_VERSION = 1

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
CREATE TABLE learned_costs (
    a TEXT NOT NULL,
    b TEXT NOT NULL,
    kind TEXT NOT NULL,
    value REAL NOT NULL,
    PRIMARY KEY (a, b, kind)
);
"""

_TABLES = {"meta", "sessions", "failures", "overrides", "learned_costs"}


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


class ExperienceStore:
    """A SQLite file holding the experience of one map.

    Parameters
    ----------
    path : str or os.PathLike, default ":memory:"
        The SQLite file (created if missing). ``":memory:"`` keeps the store in
        this process only.

    Raises
    ------
    ExperienceError
        The file cannot be opened, is not a SQLite database, is another
        program's database, or was written with another schema version.
    """

    def __init__(self, path=":memory:"):
        self.path = str(path)
        try:
            self._conn = sqlite3.connect(self.path)
            tables = {r[0] for r in self._conn.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot open experience store ({exc})") from None
        if not tables:
            with self._conn:
                self._conn.executescript(_SCHEMA)
                self._set_meta("schema_version", str(SCHEMA_VERSION))
                self._set_meta("store_id", uuid.uuid4().hex)
            self.key = self._meta("store_id")
            return
        if "meta" not in tables:
            self._conn.close()
            raise ExperienceError(f"{self.path}: not a tacnav experience store (no meta table)")
        version = self._meta("schema_version")
        if version != str(SCHEMA_VERSION) or not _TABLES <= tables:
            self._conn.close()
            raise ExperienceError(
                f"{self.path}: experience store has schema version {version}, this tacnav reads version {SCHEMA_VERSION}"
            )
        #: identifies this store in the maps it was loaded into or saved from (``TopoMap.store_marks``)
        self.key = self._meta("store_id")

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
        row = self._conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return row[0] if row else None

    def _set_meta(self, key, value):
        self._conn.execute("INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)", (key, str(value)))

    @property
    def map_name(self) -> str | None:
        """The name of the map whose experience this store holds (None while empty)."""
        return self._meta("map_name")

    @property
    def clock(self) -> float | None:
        """The store time of the last save (None while empty)."""
        value = self._meta("clock")
        return None if value is None else float(value)

    def _check_map(self, m: TopoMap) -> None:
        name = self.map_name
        if name is not None and name != m.name:
            raise ExperienceError(
                f"{self.path}: experience store holds the experience of map {name!r}, not of map {m.name!r}"
            )

    def _gap(self, m: TopoMap, elapsed) -> float:
        gap = m.crowding_expiry if elapsed is None else elapsed
        if isinstance(gap, bool) or not isinstance(gap, (int, float)) or not gap >= 0 or math.isinf(gap):
            raise ValueError(f"elapsed must be a finite number of seconds >= 0, not {elapsed!r}")
        return float(gap)

    # -- reading --------------------------------------------------------------
    def sessions(self) -> list[Session]:
        """The recorded sessions, oldest first (``start`` on the store's time line)."""
        rows = self._conn.execute(
            "SELECT id, start, path, outcome, details, recorded_at FROM sessions ORDER BY id"
        ).fetchall()
        return [
            Session(start, tuple(json.loads(path)), outcome, json.loads(details), sid, recorded_at)
            for sid, start, path, outcome, details, recorded_at in rows
        ]

    def failures(self) -> list[tuple[str, str, Failure]]:
        """Every stored failure as ``(a, b, Failure)``, in record order (store time line)."""
        rows = self._conn.execute("SELECT a, b, kind, time, term, details, seq FROM failures ORDER BY seq").fetchall()
        return [(a, b, Failure(kind, t, term, tuple(json.loads(det)), seq)) for a, b, kind, t, term, det, seq in rows]

    def overrides(self) -> list[tuple[str, str, Override]]:
        """Every stored override as ``(a, b, Override)``, in record order (store time line)."""
        rows = self._conn.execute("SELECT a, b, kind, time, seq FROM overrides ORDER BY seq").fetchall()
        return [(a, b, Override(kind, t, seq)) for a, b, kind, t, seq in rows]

    def learned_costs(self) -> dict[tuple[str, str, str], float]:
        """The learned costs, ``{(a, b, kind): value}`` with ``a < b``."""
        rows = self._conn.execute("SELECT a, b, kind, value FROM learned_costs ORDER BY a, b, kind").fetchall()
        return {(a, b, kind): value for a, b, kind, value in rows}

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
        new.sort(key=lambda r: (r[0], r[1]))
        learned = self.learned_costs()
        try:
            with self._conn:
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
                    if isinstance(rec, Failure):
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
                    else:
                        self._conn.execute(
                            "INSERT INTO overrides (seq, session, a, b, kind, time) VALUES (?, ?, ?, ?, ?, ?)",
                            (seq, sid, a, b, rec.kind, rec.time - offset),
                        )
                    seq += 1
                self._conn.executemany(
                    "INSERT OR REPLACE INTO learned_costs (a, b, kind, value) VALUES (?, ?, ?, ?)",
                    [(a, b, kind, v) for (a, b, kind), v in learned.items()],
                )
                self._set_meta("map_name", m.name)
                now = m.now - offset
                self._set_meta("clock", repr(now if clock is None else max(clock, now)))
        except sqlite3.Error as exc:
            raise ExperienceError(f"{self.path}: cannot save the experience of map {m.name!r} ({exc})") from None
        m.store_marks[self.key] = (offset, known | {r[1] for r in new})
        return sid

    def _next_seq(self) -> int:
        row = self._conn.execute(
            "SELECT MAX(s) FROM (SELECT MAX(seq) AS s FROM failures UNION ALL SELECT MAX(seq) FROM overrides)"
        ).fetchone()
        return (row[0] or 0) + 1

    def _session(self, m: TopoMap, session) -> Session | None:
        if session is None:
            return None
        if isinstance(session, Mapping):
            unknown = set(session) - {"start", "path", "outcome", "details"}
            if unknown:
                raise ValueError(f"session: unknown keys {sorted(unknown)} (known: start, path, outcome, details)")
            try:
                session = Session(
                    session["start"], tuple(session["path"]), session["outcome"], dict(session.get("details") or {})
                )
            except KeyError as exc:
                raise ValueError(f"session: missing key {exc.args[0]!r}") from None
        if not isinstance(session, Session):
            raise TypeError(f"session must be a Session or a mapping, not {type(session).__name__}")
        if isinstance(session.start, bool) or not isinstance(session.start, (int, float)):
            raise ValueError(f"session start must be a simulated time in seconds, not {session.start!r}")
        if not isinstance(session.outcome, str) or not session.outcome:
            raise ValueError(f"session outcome must be a non-empty string, not {session.outcome!r}")
        for node in session.path:
            m.check_node(node)
        try:
            json.dumps(session.details)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"session details must be JSON-serialisable ({exc})") from None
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
        failures, overrides, learned = self.failures(), self.overrides(), self.learned_costs()
        clock = self.clock
        offset = 0.0 if clock is None else m.now - self._gap(m, elapsed) - clock
        for a, b, *_ in [*failures, *overrides, *learned]:
            if not m.graph.has_edge(a, b):
                raise ExperienceError(
                    f"{self.path}: the experience refers to arc {a}-{b}, which map {m.name!r} "
                    f"(from {m.source}) does not have"
                )
        for (a, b, kind), value in learned.items():
            if kind != "crowding":
                raise ExperienceError(f"{self.path}: arc {a}-{b}: unknown learned cost kind {kind!r}")
        for a, b, ov in overrides:
            if ov.kind not in OVERRIDE_KINDS:
                raise ExperienceError(f"{self.path}: arc {a}-{b}: unknown override kind {ov.kind!r}")
        for (a, b, _), value in learned.items():
            e = m.graph.edges[a, b]
            e["learned_crowding"] = value
            e["crowding"] = e["prior_crowding"] + value
        known = set()
        records = sorted([*failures, *overrides], key=lambda r: r[2].seq)
        for a, b, rec in records:
            e = m.graph.edges[a, b]
            seq = m.next_seq()
            known.add(seq)
            if isinstance(rec, Failure):
                e["failures"].append(Failure(rec.kind, rec.time + offset, rec.term, rec.details, seq))
            else:
                e["overrides"].append(Override(rec.kind, rec.time + offset, seq))
        m.store_marks[self.key] = (offset, known)
        return revise_arcs_accessibility(m)

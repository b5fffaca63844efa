"""The experience store: SQLite round trips, two sessions that learn, clear errors."""

from __future__ import annotations

import multiprocessing
import re
import sqlite3
from pathlib import Path

import networkx as nx
import pytest

from planning.errors import UnknownNode
from planning.experience import SCHEMA_VERSION, ExperienceError, ExperienceStore, Session
from planning.map import (
    arc_accessible,
    arc_add_failure_description,
    arc_get_crowding,
    arc_get_failure_descriptions,
    crowding_observation,
    load_map,
    map_from_dict,
    revise_arcs_accessibility,
    set_arc_accessible,
    set_arc_inaccessible,
)

IRST = Path(__file__).resolve().parent.parent / "scenarios" / "maps" / "irst.yaml"
WEST = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
AROUND = ["reception", "west_s", "x_wc", "central", "x_ec", "east_n", "x_ne", "north", "x_nw", "west_n2", "printer_room"]
VIA_CENTRAL = ["x_wc", "central", "x_ec"]
VIA_NORTH = ["x_wc", "west_n1", "west_n2", "x_nw", "north", "x_ne", "east_n", "x_ec"]


def plan(m, a, b, weight):
    """Reference planner: networkx dijkstra over the arcs believed accessible."""
    g = nx.Graph()
    g.add_nodes_from(m.graph.nodes)
    g.add_edges_from((u, v, {weight: e[weight]}) for u, v, e in m.graph.edges(data=True) if e["accessible"])
    return nx.dijkstra_path(g, a, b, weight=weight)


def first_session(m):
    """The robot meets a push-cart after x_wc and crowds in the central corridor."""
    m.now = 35.0
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle(push_cart)")
    set_arc_inaccessible(m, "x_wc", "west_n1")
    for t in (60.0, 90.0, 150.0):
        arc_add_failure_description(m, "x_wc", "central", "crowding(4)", time=t)
        arc_add_failure_description(m, "central", "x_ec", "crowding(4)", time=t + 5)
    revise_arcs_accessibility(m, 160.0)


def test_two_sessions_the_second_plans_around_what_the_first_learned(tmp_path):
    db = tmp_path / "experience.sqlite"
    m1 = load_map(IRST)
    assert plan(m1, "reception", "printer_room", "geometric") == WEST
    assert plan(m1, "x_wc", "x_ec", "crowding") == VIA_CENTRAL
    first_session(m1)
    with ExperienceStore(db) as store:
        sid = store.save(m1, session=Session(0.0, tuple(AROUND), "success", {"replans": 1}))
    assert sid == 1

    m2 = load_map(IRST)  # a new run: fresh from the YAML file, clock at 0
    assert m2.now == 0.0 and arc_accessible(m2, "x_wc", "west_n1")
    with ExperienceStore(db) as store:
        changed = store.load_into(m2)
        assert [s.outcome for s in store.sessions()] == ["success"]
    assert changed == [("west_n1", "x_wc")]
    assert not arc_accessible(m2, "x_wc", "west_n1")  # the push-cart is still believed there
    assert arc_accessible(m2, "x_wc", "central") and arc_accessible(m2, "central", "x_ec")  # crowds went home
    assert arc_get_crowding(m2, "x_wc", "central") == pytest.approx(arc_get_crowding(m1, "x_wc", "central"))
    assert arc_get_crowding(m2, "x_wc", "central") == pytest.approx(1.0 + 3.5)
    assert plan(m2, "reception", "printer_room", "geometric") == AROUND
    set_arc_accessible(m2, "x_wc", "west_n1")  # even with the cart gone, the central corridor is avoided
    assert plan(m2, "x_wc", "x_ec", "crowding") == VIA_NORTH
    fresh = load_map(IRST)
    assert plan(fresh, "reception", "printer_room", "geometric") == WEST  # the YAML file itself is untouched


def test_round_trip_keeps_records_in_order_with_relative_times(tmp_path):
    db = tmp_path / "e.sqlite"
    m1 = load_map(IRST)
    first_session(m1)
    ExperienceStore(db).save(m1)
    m2 = load_map(IRST)
    m2.now = 1000.0
    store = ExperienceStore(db)
    store.load_into(m2, elapsed=500.0)
    for a, b, e in m1.graph.edges(data=True):
        got = arc_get_failure_descriptions(m2, a, b)
        want = e["failures"]
        assert [(f.kind, f.term, f.details) for f in got] == [(f.kind, f.term, f.details) for f in want]
        assert [f.time for f in got] == pytest.approx([f.time - 160.0 + 500.0 for f in want])
        assert [o.kind for o in m2.graph.edges[a, b]["overrides"]] == [o.kind for o in e["overrides"]]
        assert m2.graph.edges[a, b]["learned_crowding"] == pytest.approx(e["learned_crowding"])
    assert store.clock == 160.0 and store.map_name == "irst"
    assert store.learned_costs() == pytest.approx(
        {("central", "x_ec", "crowding"): 3.5, ("central", "x_wc", "crowding"): 3.5}
    )


def test_crowding_from_the_end_of_a_session_is_still_active_with_no_elapsed_time(tmp_path):
    db = tmp_path / "e.sqlite"
    m1 = load_map(IRST)
    first_session(m1)
    assert not arc_accessible(m1, "x_wc", "central")
    ExperienceStore(db).save(m1)
    m2 = load_map(IRST)
    ExperienceStore(db).load_into(m2, elapsed=0.0)  # continue the same day
    assert not arc_accessible(m2, "x_wc", "central")
    revise_arcs_accessibility(m2, 150.0 + 120.0 - 160.0)  # the last crowding, at 150, expires at 270
    assert arc_accessible(m2, "x_wc", "central")


def test_learning_carries_on_across_sessions_as_in_one_long_run(tmp_path):
    db = tmp_path / "e.sqlite"
    observations = [3, 6, 2, 8, 5, 7]
    one_run = load_map(IRST)
    for i, obs in enumerate(observations):
        arc_add_failure_description(one_run, "east_n", "x_ec", f"crowding({obs})", time=10.0 * i)
    for part in (observations[:2], observations[2:5], observations[5:]):
        m = load_map(IRST)
        with ExperienceStore(db) as store:
            store.load_into(m)
            for obs in part:
                m.now += 10.0
                arc_add_failure_description(m, "east_n", "x_ec", f"crowding({obs})")
            store.save(m, session={"start": 0.0, "path": ["east_n", "x_ec"], "outcome": "failure"})
    assert arc_get_crowding(m, "east_n", "x_ec") == pytest.approx(arc_get_crowding(one_run, "east_n", "x_ec"))
    with ExperienceStore(db) as store:
        assert len(store.failures()) == len(observations)
        assert len(store.sessions()) == 3
        starts = [s.start for s in store.sessions()]
        assert starts == sorted(starts) and len(set(starts)) == 3  # later sessions follow on the time line


def test_saving_twice_writes_each_record_once(tmp_path):
    db = tmp_path / "e.sqlite"
    m = load_map(IRST)
    store = ExperienceStore(db)
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle", time=1.0)
    store.save(m)
    store.save(m)
    arc_add_failure_description(m, "x_wc", "west_s", "crowding", time=2.0)
    set_arc_inaccessible(m, "x_wc", "west_s", time=3.0)
    store.save(m)
    assert [(a, b, f.kind) for a, b, f in store.failures()] == [
        ("west_n1", "x_wc", "fixed_obstacle"),
        ("west_s", "x_wc", "crowding"),
    ]
    assert [(a, b, o.kind, o.time) for a, b, o in store.overrides()] == [("west_s", "x_wc", "set_inaccessible", 3.0)]
    assert store.learned_costs() == {("west_s", "x_wc", "crowding"): 2.5}


def test_a_map_not_loaded_from_the_store_is_appended_after_its_clock(tmp_path):
    db = tmp_path / "e.sqlite"
    a = load_map(IRST)
    arc_add_failure_description(a, "east_n", "x_ec", "crowding(4)", time=10.0)
    a.now = 50.0
    ExperienceStore(db).save(a)
    b = load_map(IRST)  # not loaded from the store
    arc_add_failure_description(b, "east_n", "x_ec", "crowding(4)", time=10.0)
    store = ExperienceStore(db)
    store.save(b)
    times = [f.time for *_, f in store.failures()]
    assert times == [10.0, 50.0 + b.crowding_expiry + 10.0]
    assert store.learned_costs()[("east_n", "x_ec", "crowding")] == pytest.approx(3.0)  # 2 then 2 + (4 - 2) / 2


def test_in_memory_store_is_the_default_and_records_sessions():
    store = ExperienceStore()
    assert store.path == ":memory:" and store.map_name is None and store.clock is None
    m = load_map(IRST)
    m.now = 42.0
    assert store.save(m) is None
    sid = store.save(m, session=Session(5.0, ("reception", "west_s"), "success", {"note": "short"}))
    [s] = store.sessions()
    assert (s.id, s.start, s.path, s.outcome, s.details) == (sid, 5.0, ("reception", "west_s"), "success", {"note": "short"})
    assert s.recorded_at and s.recorded_at.endswith("+00:00")
    with pytest.raises(UnknownNode, match="'nowhere'"):
        store.save(m, session=Session(0.0, ("reception", "nowhere"), "failure"))
    with pytest.raises(ValueError, match="missing key 'outcome'"):
        store.save(m, session={"start": 0.0, "path": []})
    assert len(store.sessions()) == 1  # nothing written by the failed saves


def test_empty_store_loads_nothing():
    m = load_map(IRST)
    assert ExperienceStore().load_into(m) == []
    assert all(arc_accessible(m, a, b) for a, b in m.graph.edges)


def test_a_store_of_another_map_is_refused_naming_both(tmp_path):
    db = tmp_path / "e.sqlite"
    ExperienceStore(db).save(load_map(IRST))
    other = map_from_dict({"name": "wing_b", "nodes": {"a": {"type": "room", "x": 0, "y": 0, "size": [2, 2]}}})
    store = ExperienceStore(db)
    msg = rf"{db}: experience store holds the experience of map 'irst', not of map 'wing_b'"
    with pytest.raises(ExperienceError, match=msg):
        store.load_into(other)
    with pytest.raises(ExperienceError, match=msg):
        store.save(other)


def test_an_arc_unknown_to_the_map_is_refused_and_nothing_is_applied(tmp_path):
    db = tmp_path / "e.sqlite"
    m = load_map(IRST)
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle", time=1.0)
    arc_add_failure_description(m, "central", "lab", "crowding", time=2.0)
    ExperienceStore(db).save(m)
    trimmed = tmp_path / "irst.yaml"  # the same map without the lab
    lines = [ln for ln in IRST.read_text().splitlines() if "lab" not in ln]
    trimmed.write_text("\n".join(lines) + "\n")
    smaller = load_map(trimmed)
    with pytest.raises(ExperienceError, match=r"refers to arc central-lab, which map 'irst' \(from .*irst\.yaml\) does not have"):
        ExperienceStore(db).load_into(smaller)
    assert arc_get_failure_descriptions(smaller, "x_wc", "west_n1") == []
    assert arc_accessible(smaller, "x_wc", "west_n1")


def test_loading_twice_into_one_map_is_refused(tmp_path):
    store = ExperienceStore(tmp_path / "e.sqlite")
    m = load_map(IRST)
    store.load_into(m)
    with pytest.raises(ExperienceError, match="already loaded into"):
        store.load_into(m)


def test_a_file_that_is_not_a_store_is_refused(tmp_path):
    junk = tmp_path / "notes.sqlite"
    junk.write_text("these are my notes, not a database\n" * 50)
    with pytest.raises(ExperienceError, match=rf"{junk}: cannot open experience store \(file is not a database\)"):
        ExperienceStore(junk)
    other = tmp_path / "other.sqlite"
    with sqlite3.connect(other) as conn:
        conn.execute("CREATE TABLE songs (title TEXT)")
    with pytest.raises(ExperienceError, match=rf"{other}: not a tacnav experience store \(no meta table\)"):
        ExperienceStore(other)
    with pytest.raises(ExperienceError, match="cannot open experience store"):
        ExperienceStore(tmp_path / "no" / "such" / "dir.sqlite")


def test_another_schema_version_is_refused(tmp_path):
    db = tmp_path / "e.sqlite"
    ExperienceStore(db).close()
    with sqlite3.connect(db) as conn:
        conn.execute("UPDATE meta SET value = '99' WHERE key = 'schema_version'")
    with pytest.raises(ExperienceError, match=rf"schema version 99, this tacnav reads version {SCHEMA_VERSION}"):
        ExperienceStore(db)


def test_one_map_saved_into_two_stores_fills_both(tmp_path):
    m = load_map(IRST)
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle", time=1.0)
    first, second = ExperienceStore(tmp_path / "a.sqlite"), ExperienceStore(tmp_path / "b.sqlite")
    first.save(m)
    arc_add_failure_description(m, "x_wc", "central", "crowding", time=2.0)
    first.save(m)
    second.save(m)
    assert first.key != second.key
    assert [f.kind for *_, f in first.failures()] == [f.kind for *_, f in second.failures()] == ["fixed_obstacle", "crowding"]


# -- several writers at once ----------------------------------------------------------------

ARC = ("east_n", "x_ec")


def _writer(db, map_file, observations, barrier):
    """One process: wait for the others, then save one crowding observation at a time."""
    m = load_map(map_file)
    barrier.wait(timeout=120)
    with ExperienceStore(db) as store:
        for obs in observations:
            m.now += 1.0
            arc_add_failure_description(m, *ARC, f"crowding({obs})")
            store.save(m, session={"start": m.now, "path": list(ARC), "outcome": "failure"})


def test_concurrent_writers_lose_no_crowding_observation(tmp_path):
    # a slow learning rate, so that the learned cost depends on every observation, not on the last few
    map_file = tmp_path / "irst.yaml"
    map_file.write_text(IRST.read_text().replace("crowding_expiry: 120\n", "crowding_expiry: 120\nlearning_rate: 0.05\n"))
    db = tmp_path / "e.sqlite"
    ExperienceStore(db).close()
    writers, saves = 4, 25
    ctx = multiprocessing.get_context("spawn")
    barrier = ctx.Barrier(writers)
    procs = [
        ctx.Process(target=_writer, args=(str(db), str(map_file), [2 * k + 1 + (i % 3) for i in range(saves)], barrier))
        for k in range(writers)
    ]
    for p in procs:
        p.start()
    for p in procs:
        p.join(timeout=300)
    for p in procs:
        if p.is_alive():
            p.kill()
    assert [p.exitcode for p in procs] == [0] * writers

    m = load_map(map_file)
    with ExperienceStore(db) as store:
        failures = store.failures()
        assert len(failures) == writers * saves and len(store.sessions()) == writers * saves
        assert [f.seq for *_, f in failures] == list(range(1, writers * saves + 1))
        # the documented rule: every crowding observation folded in, in the order the saves committed (seq)
        expected = 0.0
        for *_, f in failures:
            expected += m.learning_rate * (crowding_observation(m, f.term) - expected)
        assert store.learned_costs() == {(*ARC, "crowding"): pytest.approx(expected)}
        store.load_into(m)
    assert arc_get_crowding(m, *ARC) == pytest.approx(m.graph.edges[ARC]["prior_crowding"] + expected)


def test_a_writer_waits_for_another_writers_transaction(tmp_path):
    db = tmp_path / "e.sqlite"
    m = load_map(IRST)
    arc_add_failure_description(m, *ARC, "crowding(4)", time=1.0)
    other = sqlite3.connect(db, isolation_level=None)
    ExperienceStore(db).close()
    other.execute("BEGIN IMMEDIATE")  # another process holds the write lock ...
    store = ExperienceStore(db, timeout=0.2)
    with pytest.raises(ExperienceError, match=rf"^{re.escape(str(db))}: cannot save the experience of map 'irst' "
                                              r"\(database is locked\)$"):
        store.save(m)  # ... longer than this writer waits
    other.execute("ROLLBACK")
    store.save(m)
    assert store.learned_costs() == {(*ARC, "crowding"): 2.0}


# -- a damaged store ---------------------------------------------------------------------------


def _saved_store(db):
    m = load_map(IRST)
    m.now = 40.0
    arc_add_failure_description(m, "x_wc", "west_n1", "fixed_obstacle(box)", time=10.0)
    arc_add_failure_description(m, *ARC, "crowding(4)", time=20.0)
    set_arc_inaccessible(m, "x_wc", "west_n1", time=30.0)
    with ExperienceStore(db) as store:
        store.save(m, session=Session(0.0, ("reception", "west_s"), "success", {"note": "ok"}))


TAMPERING = [
    ("UPDATE meta SET value = 'nan' WHERE key = 'clock'", "table meta, key 'clock': 'nan' is not a finite number"),
    ("UPDATE meta SET value = 'noon' WHERE key = 'clock'", "table meta, key 'clock': 'noon' is not a finite number"),
    ("UPDATE learned_costs SET value = -3", "table learned_costs, row 1: value -3.0 is not a finite number >= 0"),
    ("UPDATE learned_costs SET value = 9e999", "table learned_costs, row 1: value inf is not a finite number >= 0"),
    ("UPDATE learned_costs SET kind = 'speed'", "table learned_costs, row 1: unknown learned cost kind 'speed'"),
    ("UPDATE failures SET details = '[1,' WHERE id = 2", "table failures, row 2: details is not valid JSON"),
    ("UPDATE failures SET details = '{\"x\": 1}' WHERE id = 2",
     "table failures, row 2: details '{\"x\": 1}' is not a JSON list"),
    ("UPDATE failures SET time = 'soon' WHERE id = 1", "table failures, row 1: time 'soon' is not a finite number"),
    ("UPDATE failures SET time = 9e999 WHERE id = 1", "table failures, row 1: time inf is not a finite number"),
    ("UPDATE failures SET seq = 'first' WHERE id = 1", "table failures, row 1: seq 'first' is not an integer"),
    ("UPDATE failures SET a = x'00' WHERE id = 2", "table failures, row 2: a b'\\x00' is not a non-empty string"),
    ("UPDATE overrides SET kind = 'teleport'", "table overrides, row 1: unknown override kind 'teleport'"),
    ("UPDATE overrides SET session = 'one'", "table overrides, row 1: session 'one' is not an integer"),
    ("UPDATE sessions SET path = 'reception'", "table sessions, row 1: path is not valid JSON"),
    ("UPDATE sessions SET path = '[1, 2]'", "table sessions, row 1: a node of path 1 is not a non-empty string"),
    ("UPDATE sessions SET details = '[1]'", "table sessions, row 1: details '[1]' is not a JSON object"),
    ("UPDATE sessions SET start = 'dawn'", "table sessions, row 1: start 'dawn' is not a finite number"),
]


@pytest.mark.parametrize("sql,message", TAMPERING, ids=[t[0] for t in TAMPERING])
def test_a_tampered_row_is_a_one_line_error_naming_file_table_and_row(tmp_path, sql, message):
    db = tmp_path / "e.sqlite"
    _saved_store(db)
    with sqlite3.connect(db) as conn:
        conn.execute(sql)
    conn.close()
    table = sql.split()[1]
    read = {"meta": "clock", "learned_costs": "learned_costs", "failures": "failures", "overrides": "overrides",
            "sessions": "sessions"}[table]
    want = rf"^{re.escape(str(db))}: {re.escape(message)}"
    with ExperienceStore(db) as store:
        with pytest.raises(ExperienceError, match=want) as info:
            value = getattr(store, read)
            value() if callable(value) else None
        assert "\n" not in str(info.value)
        if table != "sessions":  # loading reads everything but the sessions
            m = load_map(IRST)
            with pytest.raises(ExperienceError, match=want):
                store.load_into(m)
            assert m.store_marks == {} and arc_accessible(m, "x_wc", "west_n1")  # nothing applied


ON_SAVE = [t for t in TAMPERING if t[0].split()[1] in ("meta", "learned_costs") or "seq" in t[0]]


@pytest.mark.parametrize("sql,message", ON_SAVE, ids=[t[0] for t in ON_SAVE])
def test_saving_into_a_tampered_store_is_refused_and_writes_nothing(tmp_path, sql, message):
    db = tmp_path / "e.sqlite"
    _saved_store(db)
    with sqlite3.connect(db) as conn:
        conn.execute(sql)
    conn.close()
    m = load_map(IRST)
    arc_add_failure_description(m, *ARC, "crowding(6)", time=5.0)
    with ExperienceStore(db) as store:
        with pytest.raises(ExperienceError, match=rf"^{re.escape(str(db))}: {re.escape(message)}"):
            store.save(m, session=Session(0.0, ("reception",), "success"))
    with sqlite3.connect(db) as conn:
        assert conn.execute("SELECT COUNT(*) FROM failures").fetchone()[0] == 2
        assert conn.execute("SELECT COUNT(*) FROM sessions").fetchone()[0] == 1
    conn.close()


# -- located obstacles ---------------------------------------------------------------------------


def test_a_located_fixed_obstacle_persists_a_crowded_one_expires(tmp_path):
    from planning.map import block_transit, located_obstacles, transit_blocked

    path = tmp_path / "e.sqlite"
    m = load_map(IRST)
    m.now = 30.0
    block_transit(m, "north", "x_ne", "office_n1")
    block_transit(m, "central", "x_wc", "lab", "crowding(4)")
    with ExperienceStore(path) as store:
        store.save(m, session=Session(0.0, ("office_c1", "central"), "failure"))
    later = load_map(IRST)
    with ExperienceStore(path) as store:
        assert [(o.area, o.entry, o.exit, o.kind) for o in store.obstacles()] == [
            ("north", "x_ne", "office_n1", "fixed_obstacle"), ("central", "x_wc", "lab", "crowding")]
        store.load_into(later)
    assert transit_blocked(later, "north", "x_ne", "office_n1")
    assert not transit_blocked(later, "central", "x_wc", "lab")  # the crowd has gone (expired)
    assert len(located_obstacles(later)) == 2
    # saved again from the loaded map: nothing twice
    with ExperienceStore(path) as store:
        store.save(later)
        assert len(store.obstacles()) == 2


def test_a_version_1_store_is_upgraded_with_the_obstacles_table(tmp_path):
    import sqlite3

    path = tmp_path / "old.sqlite"
    with ExperienceStore(path) as store:
        m = load_map(IRST)
        set_arc_inaccessible(m, "x_wc", "west_n1")
        store.save(m)
    with sqlite3.connect(path) as conn:  # as version 1 left it
        conn.execute("DROP TABLE obstacles")
        conn.execute("UPDATE meta SET value = '1' WHERE key = 'schema_version'")
    with ExperienceStore(path) as store:
        assert store.obstacles() == []
        later = load_map(IRST)
        assert store.load_into(later) == [("west_n1", "x_wc")]
    with sqlite3.connect(path) as conn:
        assert conn.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone() == (str(SCHEMA_VERSION),)

"""query_experience/3 and arc_get_failure_probability/3, through the engine, over a real experience store."""

from __future__ import annotations

import pytest

from planning.experience import ExperienceStore, Session, open_experience
from planning.map import load_map

from conftest import IRST


@pytest.fixture
def learned(tmp_path):
    """A store with three sessions: two crossed x_wc-west_n1, one failed there on an obstacle."""
    db = tmp_path / "e.sqlite"
    m = load_map(IRST)
    with ExperienceStore(db) as store:
        for t, path, failures in (
            (0.0, ("reception", "west_s", "x_wc", "west_n1", "west_n2"), []),
            (100.0, ("reception", "west_s", "x_wc", "west_n1"), []),
            (200.0, ("reception", "west_s", "x_wc"), [{"kind": "obstacle", "at": 20.0, "arc": ["x_wc", "west_n1"]}]),
        ):
            m.now = t + 50.0  # the session's end
            store.save(m, session=Session(t, path, "success", {"sim_time": 50.0, "failures": failures}))
    return db


def test_query_experience_counts_passes_failures_by_kind_and_last_seen(engine, scripted, irst_map, learned):
    store, _ = open_experience(learned, irst_map)
    store.close()
    scripted()
    text = engine.query_once("query_experience(west_n1, x_wc, S), "
                             "memberchk(passes-P, S), memberchk(failures-F, S), memberchk(by_kind-K, S), "
                             "memberchk(last_seen-T, S), format(atom(A), '~w', [K])")
    assert (text["P"], text["F"], text["A"]) == (2, 1, "[obstacle-1]")
    assert text["T"] < 0  # an earlier run: before this run's clock started
    fresh = engine.query_once("query_experience(central, x_ec, S), memberchk(passes-P, S), memberchk(last_seen-T, S)")
    assert (fresh["P"], fresh["T"]) == (0, "none")


def test_failure_probability_is_laplace_smoothed_over_passes_and_failures(engine, scripted, irst_map, learned):
    store, _ = open_experience(learned, irst_map)
    store.close()
    scripted()
    p = engine.query_once("arc_get_failure_probability(x_wc, west_n1, P)")["P"]
    assert p == pytest.approx((1 + 1) / (2 + 1 + 2))
    assert engine.query_once("arc_get_failure_probability(central, x_ec, P)")["P"] == pytest.approx(0.5)
    # a prefer-what-works strategy: the arc that usually works is the less likely to fail
    assert engine.query_once("arc_get_failure_probability(reception, west_s, P1), "
                             "arc_get_failure_probability(x_wc, west_n1, P2), P1 < P2") is not None


def test_this_runs_own_navigation_counts(engine, scripted):
    nav = scripted()
    before = engine.query_once("arc_get_failure_probability(reception, west_s, P)")["P"]
    nav.history = ["reception", "west_s", "x_wc"]
    after = engine.query_once("arc_get_failure_probability(reception, west_s, P)")["P"]
    assert (before, after) == (pytest.approx(0.5), pytest.approx(1 / 3))


def test_an_unknown_arc_is_an_existence_error(engine, scripted):
    scripted()
    err = engine.query_once("catch(query_experience(reception, printer_room, _), error(E, _), true)")["E"]
    assert err == "existence_error(arc,reception-printer_room)"

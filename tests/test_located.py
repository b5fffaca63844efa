"""Located obstacles: the map's record of an obstacle inside an area, and the planners that respect it.

A small building, every cost computed by hand (metres, baricenter to baricenter):

    wn (-1, 5) -- top (5, 7) -- en (11, 5)          the way round: 4 + 6.325 + 6.325 + 4
     |                           |
     w (-1, 1) ---- c (5, 1) ---- e (11, 1)          the corridor c: 6 + 6
                     |
                     r (7, 3)                        a room off c, door at x = 7: 2.828

The passages of c lie along x: to w at x = 0, to r at x = 7, to e at x = 10. An
obstacle that stops a robot coming from w before r's door stands somewhere in
0 < x < 7: it cuts w-r and w-e, not r-e.
"""

import math

import pytest

from planning.errors import NoPath, TooManyPaths, UnknownArc
from planning.map import (
    block_transit,
    blocked_transits,
    located_obstacles,
    map_from_dict,
    revise_arcs_accessibility,
    revise_transits,
    set_arc_inaccessible,
    transit_blocked,
    transits_crossing,
    unblock_transit,
)
from planning.planners import (
    all_paths,
    easiest_path,
    least_cost_path,
    least_crowded_path,
    ord_constrained_paths,
    path_cost,
    shortest_ord_constrained_path,
    shortest_path,
    shortest_path_avoiding,
    shortest_unord_constrained_path,
    unord_constrained_paths,
)

ROUND = 4 + 2 * math.hypot(6, 2) + 4  # w -> wn -> top -> en -> e
DOOR = math.hypot(2, 2)  # c -> r


def building():
    node = lambda t, x, y, dx, dy: {"type": t, "x": x, "y": y, "size": [dx, dy]}  # noqa: E731
    return map_from_dict({
        "name": "small",
        "nodes": {
            "w": node("cross", -1, 1, 2, 2), "c": node("corridor", 5, 1, 10, 2), "e": node("cross", 11, 1, 2, 2),
            "r": node("room", 7, 3, 2, 2), "wn": node("corridor", -1, 5, 2, 6), "top": node("corridor", 5, 7, 10, 2),
            "en": node("corridor", 11, 5, 2, 6),
        },
        "arcs": [
            {"from": "w", "to": "c", "type": "open"}, {"from": "c", "to": "e", "type": "open"},
            {"from": "c", "to": "r", "type": "door"}, {"from": "w", "to": "wn", "type": "open"},
            {"from": "wn", "to": "top", "type": "open"}, {"from": "top", "to": "en", "type": "open"},
            {"from": "en", "to": "e", "type": "open"},
        ],
    })


@pytest.fixture
def m():
    return building()


@pytest.fixture
def blocked(m):
    block_transit(m, "c", "w", "r")
    return m


# -- the record and its geometry --------------------------------------------------------------


def test_an_obstacle_before_the_door_cuts_the_transits_from_its_near_side_to_its_far_side(m):
    assert transits_crossing(m, "c", "w", "r") == {frozenset("wr"), frozenset("we")}
    assert transits_crossing(m, "c", "r", "w") == transits_crossing(m, "c", "w", "r")  # either direction
    # coming from e, stopped before the door: r-e only (w lies beyond the door)
    assert transits_crossing(m, "c", "e", "r") == {frozenset("er"), frozenset("ew")}
    # between w and e, the door's side is not known: its transits stay open
    assert transits_crossing(m, "c", "w", "e") == {frozenset("we")}


def test_block_transit_changes_no_arc_and_is_believed_at_once(m):
    rec = block_transit(m, "c", "w", "r")
    assert (rec.area, rec.entry, rec.exit, rec.kind) == ("c", "w", "r", "fixed_obstacle")
    assert all(e["accessible"] for *_, e in m.graph.edges(data=True))
    assert transit_blocked(m, "c", "r", "w") and transit_blocked(m, "c", "e", "w")
    assert not transit_blocked(m, "c", "e", "r")
    assert blocked_transits(m) == [("c", "e", "w"), ("c", "r", "w")]
    assert located_obstacles(m, "c") == [rec] and located_obstacles(m, "e") == []


def test_a_transit_must_join_two_passages_of_the_area(m):
    with pytest.raises(UnknownArc):
        block_transit(m, "c", "wn", "r")
    with pytest.raises(ValueError, match="two different passages"):
        block_transit(m, "c", "r", "r")
    assert m.obstacles == [] and m.blocked == {}


# -- the revision rules: an arc's ---------------------------------------------------------------


def test_a_crowding_obstacle_expires_a_fixed_one_stays(m):
    m.now = 10.0
    block_transit(m, "c", "w", "r", "crowding(4)")
    block_transit(m, "c", "e", "r", ("fixed_obstacle", "box"))
    assert revise_transits(m, 20.0) == []
    assert transit_blocked(m, "c", "w", "r") and transit_blocked(m, "c", "e", "r")
    # at 130 s the crowding record (10 s + 120 s) has expired; the fixed one holds (and still cuts e-w)
    assert revise_transits(m, 130.0) == [("c", "r", "w")]
    assert not transit_blocked(m, "c", "w", "r")
    assert transit_blocked(m, "c", "e", "r") and transit_blocked(m, "c", "e", "w")


def test_revise_transits_lists_what_changed(m):
    m.now = 10.0
    block_transit(m, "c", "w", "r", "crowding")
    assert revise_transits(m, 129.0) == []
    assert revise_transits(m, 130.0) == [("c", "e", "w"), ("c", "r", "w")]


def test_revise_arcs_accessibility_revises_transits_too(m):
    m.now = 0.0
    block_transit(m, "c", "w", "r", "crowding")
    revise_arcs_accessibility(m, 200.0)
    assert m.blocked == {}


def test_unblock_forgets_the_earlier_records_and_a_record_of_the_future_waits(m):
    m.now = 5.0
    block_transit(m, "c", "w", "r")
    unblock_transit(m, "c", "r", "w")
    assert m.blocked == {}
    block_transit(m, "c", "w", "r", time=50.0)  # not yet happened
    assert m.blocked == {}
    revise_transits(m, 50.0)
    assert transit_blocked(m, "c", "w", "r")


# -- the planners: hand-computed walks ------------------------------------------------------------


def test_shortest_path_leaves_the_corridor_and_enters_it_again_by_its_other_end(blocked):
    m = blocked
    walk = shortest_path(m, "c", "r", came_from="w")
    assert walk == ["c", "w", "wn", "top", "en", "e", "c", "r"]
    assert path_cost(m, walk) == pytest.approx(6 + ROUND + 6 + DOOR)
    assert shortest_path(m, "w", "r") == ["w", "wn", "top", "en", "e", "c", "r"]
    assert shortest_path(m, "w", "e") == ["w", "wn", "top", "en", "e"]
    # from the door's side, or from a side not known, the door is right there
    assert shortest_path(m, "c", "r", came_from="e") == ["c", "r"]
    assert shortest_path(m, "c", "r") == ["c", "r"]
    assert shortest_path(m, "e", "r") == ["e", "c", "r"]


def test_without_the_obstacle_the_corridor_is_the_way(m):
    assert shortest_path(m, "w", "r") == ["w", "c", "r"]
    assert shortest_path(m, "c", "r", came_from="w") == ["c", "r"]


def test_a_room_between_the_passages_is_no_way_through_the_obstacle(m):
    block_transit(m, "c", "w", "e")  # the door of r lies between: its side is not known
    # popping into r and out again would put the robot back where it was: not taken
    assert shortest_path(m, "c", "e", came_from="w") == ["c", "w", "wn", "top", "en", "e"]
    assert shortest_path(m, "c", "r", came_from="w") == ["c", "r"]  # the door itself is believed open


def test_every_best_path_planner_respects_blocked_transits(blocked):
    m = blocked
    walk = ["c", "w", "wn", "top", "en", "e", "c", "r"]
    assert least_crowded_path(m, "c", "r", came_from="w") == walk
    assert least_cost_path(m, "c", "r", {"geometric": 1.0, "crowding": 2.0}, came_from="w") == walk
    assert easiest_path(m, "c", "r", came_from="w") == walk
    with pytest.raises(NoPath):
        shortest_path_avoiding(m, "w", "r", ["top"])  # the way round is avoided, the corridor blocked
    assert shortest_ord_constrained_path(m, "w", "r", ["e"]) == ["w", "wn", "top", "en", "e", "c", "r"]
    assert shortest_unord_constrained_path(m, "c", "r", ["top"], came_from="w") == walk


def test_the_enumerators_return_the_simple_paths_that_cross_no_blocked_transit(blocked):
    m = blocked
    assert all_paths(m, "w", "r") == [["w", "wn", "top", "en", "e", "c", "r"]]
    assert all_paths(m, "w", "r", max_paths=5) == [["w", "wn", "top", "en", "e", "c", "r"]]
    assert all_paths(m, "e", "w") == [["e", "en", "top", "wn", "w"]]
    assert ord_constrained_paths(m, "w", "r", ["top"]) == [["w", "wn", "top", "en", "e", "c", "r"]]
    assert unord_constrained_paths(m, "w", "r", ["e"]) == [["w", "wn", "top", "en", "e", "c", "r"]]
    # no simple path from c on w's side reaches r: it must pass c twice
    with pytest.raises(NoPath):
        all_paths(m, "c", "r", came_from="w")
    # from the other side, both ways
    assert all_paths(m, "c", "w", came_from="e") == [["c", "e", "en", "top", "wn", "w"]]


def test_all_paths_within_a_ratio_of_the_cheapest_that_crosses_nothing(m):
    block_transit(m, "c", "e", "r")  # blocks e-r and e-w through c
    # from e: the only simple way to w is round (c is cut); to r round and through c from w
    assert all_paths(m, "e", "w", max_cost_ratio=1.5) == [["e", "en", "top", "wn", "w"]]
    assert all_paths(m, "e", "r", max_cost_ratio=1.0) == [["e", "en", "top", "wn", "w", "c", "r"]]


def test_came_from_must_be_a_neighbour(blocked):
    with pytest.raises(UnknownArc):
        shortest_path(blocked, "c", "r", came_from="top")


def test_an_arc_cut_and_a_transit_blocked_together(blocked):
    m = blocked
    set_arc_inaccessible(m, "en", "e")
    with pytest.raises(NoPath):
        shortest_path(m, "w", "r")
    assert shortest_path(m, "r", "e") == ["r", "c", "e"]


# -- the primitives and the idioms, on the scripted navigation level ---------------------------------


def _failed_on(scripted, start, path, a, b):
    from planning.interface import FailureDescription

    nav = scripted(start=start, outcomes=[FailureDescription("obstacle", a, b)], fixed=True)
    nav.start_navigation(path)
    nav.wait_navigation()
    assert (nav.position, nav.history[-2:]) == (a, [path[path.index(a) - 1], a])
    return nav


def test_handle_failure_records_the_obstacle_inside_the_corridor_and_plans_from_the_robots_side(engine, scripted):
    nav = _failed_on(scripted, "x_wc", ["x_wc", "central", "lab"], "central", "lab")
    engine.query_once("handle_failure")
    m = nav.map
    assert blocked_transits(m) == [("central", "lab", "x_wc"), ("central", "office_c1", "x_wc"),
                                   ("central", "x_ec", "x_wc")]
    assert all(e["accessible"] for *_, e in m.graph.edges(data=True))
    # the robot is in central, entered from x_wc: the plan starts on that side
    answer = engine.query_once("shortest_path(central, lab, P)")
    assert answer["P"] == ["central", "x_wc", "west_n1", "west_n2", "x_nw", "north", "x_ne", "east_n", "x_ec",
                           "central", "lab"]
    assert engine.query_once("area_get_blocked_transits(central, T)")["T"] is not None
    assert engine.query_once("transit_blocked(central, lab, x_wc)") is not None
    assert engine.query_once("transit_blocked(central, lab, x_ec)") is None


def test_record_obstacle_in_a_cross_cuts_the_arc(engine, scripted):
    nav = _failed_on(scripted, "west_s", ["west_s", "x_wc", "west_n1"], "x_wc", "west_n1")
    engine.query_once("handle_failure")
    assert not nav.map.graph.edges["x_wc", "west_n1"]["accessible"]
    assert nav.map.blocked == {}


def test_revise_arcs_accessibility_1_says_what_changed(engine, scripted):
    nav = scripted(start="central")
    m = nav.map
    engine.query_once("arc_add_failure_description(central, x_ec, crowding)")
    engine.query_once("block_transit(north, x_nw, office_n1, crowding)")
    assert engine.query_once("revise_arcs_accessibility(R)")["R"] == ["arc(central,x_ec,inaccessible)"]
    nav.sim_time = 200.0
    assert engine.query_once("revise_arcs_accessibility(R)")["R"] == [
        "arc(central,x_ec,accessible)", "transit(north,office_n1,x_nw,open)", "transit(north,office_n2,x_nw,open)",
        "transit(north,x_ne,x_nw,open)"]
    assert m.blocked == {}


def test_block_transit_with_a_bad_transit_is_a_domain_error(engine, scripted):
    scripted(start="central")
    from reasoner.bridge.engine import PrologError

    with pytest.raises(PrologError, match="two different passages"):
        engine.query_once("block_transit(central, lab, lab)")
    with pytest.raises(PrologError, match="arc"):
        engine.query_once("block_transit(central, north, lab)")


# -- on a generated building: what the planners give crosses nothing, and costs no more ----------------


def _crosses(m, walk, came_from=None):
    prev = [came_from] + walk[:-1]
    return any(p and frozenset((p, u)) in m.blocked.get(v, ())
               for p, v, u in zip(prev, walk, walk[1:]))


def test_on_building300_with_random_obstacles_no_plan_crosses_one():
    import random

    from planning.map import load_map

    m = load_map("scenarios/maps/building300.yaml")
    rng = random.Random(11)
    corridors = [n for n, t in m.graph.nodes(data="type") if t == "corridor" and m.graph.degree(n) >= 2]
    for area in rng.sample(corridors, 25):
        p, q = rng.sample(sorted(m.graph.adj[area]), 2)
        block_transit(m, area, p, q)
    nodes = sorted(m.graph.nodes)
    checked, compared = 0, []
    for _ in range(40):
        a, b = rng.sample(nodes, 2)
        try:
            walk = shortest_path(m, a, b)
        except NoPath:
            continue
        assert walk[0] == a and walk[-1] == b and not _crosses(m, walk)
        try:
            simple = all_paths(m, a, b, max_cost_ratio=1.5, max_paths=5)
        except NoPath:
            simple = []
        for s in simple:  # simple paths that cross nothing, cheapest first, none cheaper than the walk
            assert not _crosses(m, s) and len(set(s)) == len(s)
            assert path_cost(m, s) >= path_cost(m, walk) - 1e-9
        assert [path_cost(m, s) for s in simple] == sorted(path_cost(m, s) for s in simple)
        try:  # Yen's over blocked transits against the plain enumeration within the same ratio
            every = all_paths(m, a, b, max_cost_ratio=1.2)
        except (NoPath, TooManyPaths):
            every = None
        if every is not None:
            yen = all_paths(m, a, b, max_cost_ratio=1.2, max_paths=5)
            assert [round(path_cost(m, s), 9) for s in yen] == [round(path_cost(m, s), 9) for s in every[:5]]
            compared.append(len(every))
        assert not _crosses(m, easiest_path(m, a, b))
        checked += 1
    assert checked >= 20 and len(compared) >= 10 and max(compared) > 1


def test_the_round_loop_gives_up_after_its_bound_and_passes_other_reasons_on(engine, scripted, tmp_path):
    from reasoner.run.strategy import load_strategy, run_entry

    p = tmp_path / "rounds.pl"
    p.write_text(':- strategy(again/1, "Always again.").\n'
                 ':- strategy(stuck/1, "No path.").\n'
                 ':- strategy(there/1, "One navigation.").\n'

                 'again(G) :- rounds_to(round, G, 3).\n'
                 'round(_) :- tactic_fail(again).\n'
                 'stuck(G) :- rounds_to(noway, G).\n'
                 'noway(G) :- tactic_fail(no_path(here, G)).\n'
                 'there(G) :- rounds_to(go, G).\n'
                 'go(G) :- query_position(H) then shortest_path(H, G, P) then start_navigation(P) '
                 'then wait_navigation(_) then tactic_fail(again).\n')
    scripted(start="reception")
    load_strategy(engine, p, exclusive=True)
    out = run_entry(engine, "again(printer_room)")
    assert (out.outcome, out.reason) == ("failure", "gave_up(3)")
    out = run_entry(engine, "stuck(printer_room)")
    assert (out.outcome, out.reason) == ("failure", "no_path(here, printer_room)")
    nav = scripted(start="reception")
    out = run_entry(engine, "there(printer_room)")  # the second round finds the robot there: done
    assert out.outcome == "success" and len(nav.started) == 1

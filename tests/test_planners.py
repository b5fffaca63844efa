"""The library of planners against independent references: networkx on the same graph, brute force."""

import itertools
import math
import random

import networkx as nx
import pytest

from planning.errors import NoPath, TooManyPaths, UnknownNode, UnknownPlanner
from planning.generate import generate_building
from planning.map import arc_add_failure_description, load_map, map_from_dict, set_arc_inaccessible
from planning.planners import (
    EXACT_WAYPOINT_LIMIT,
    MAX_PATHS,
    PLANNERS,
    shortest_path_avoiding,
    HeuristicWarning,
    all_paths,
    easiest_path,
    get_planner,
    least_cost_path,
    least_crowded_path,
    ord_constrained_paths,
    path_cost,
    shortest_ord_constrained_path,
    shortest_path,
    shortest_unord_constrained_path,
    turn_cost,
    unord_constrained_paths,
)

IRST = "scenarios/maps/irst.yaml"


@pytest.fixture
def irst():
    return load_map(IRST)


@pytest.fixture(scope="module")
def b300():
    return generate_building(300, seed=11)


@pytest.fixture(scope="module")
def b40():
    return generate_building(40, seed=4)


def accessible_graph(m):
    g = m.graph
    return g.edge_subgraph([(u, v) for u, v, a in g.edges(data="accessible") if a]).copy()


def is_path(m, p):
    return all(m.graph.has_edge(u, v) and m.graph.edges[u, v]["accessible"] for u, v in zip(p, p[1:]))


def pairs(m, n, seed=0):
    rng = random.Random(seed)
    nodes = sorted(m.graph)
    return [tuple(rng.sample(nodes, 2)) for _ in range(n)]


def simple_paths(m, a, b):
    return [list(p) for p in nx.all_simple_paths(accessible_graph(m), a, b)]


def easiest_cost(m, p):
    return path_cost(m, p, "navigation") + turn_cost(m, p)


# -- the IRST map: the paper's example --------------------------------------------------


def test_shortest_path_irst_and_replanning(irst):
    assert shortest_path(irst, "reception", "printer_room") == [
        "reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"
    ]
    set_arc_inaccessible(irst, "x_wc", "west_n1")
    assert shortest_path(irst, "reception", "printer_room") == [
        "reception", "west_s", "x_wc", "central", "x_ec", "east_n", "x_ne", "north", "x_nw", "west_n2",
        "printer_room",
    ]


def test_errors_name_the_nodes(irst):
    with pytest.raises(UnknownNode, match="'west_n9'"):
        shortest_path(irst, "west_n9", "x_wc")
    set_arc_inaccessible(irst, "west_n2", "printer_room")
    for planner in (shortest_path, least_crowded_path, easiest_path, all_paths):
        with pytest.raises(NoPath, match="'reception'.*'printer_room'"):
            planner(irst, "reception", "printer_room")
    with pytest.raises(NoPath, match="'reception'.*'printer_room'"):
        least_cost_path(irst, "reception", "printer_room", {"geometric": 1.0})


def test_registry(irst):
    assert set(PLANNERS) == {
        "shortest_path", "shortest_path_avoiding", "least_crowded_path", "easiest_path", "least_cost_path", "all_paths",
        "ord_constrained_paths", "unord_constrained_paths", "shortest_ord_constrained_path",
        "shortest_unord_constrained_path",
    }
    for name, fn in PLANNERS.items():
        assert get_planner(name) is fn and fn.__name__ == name
    with pytest.raises(UnknownPlanner, match=r"unknown planner 'fastest_path' \(known: all_paths, easiest_path"):
        get_planner("fastest_path")


def test_shortest_path_avoiding_against_networkx(irst):
    g = irst.graph
    records = [(e["failures"], e["overrides"]) for *_, e in g.edges(data=True)]
    for a, b, avoid in [("x_wc", "x_ec", ["central"]), ("reception", "printer_room", ["west_n1"]),
                        ("lab", "office_n2", ["x_nw"])]:
        view = nx.subgraph_view(g, filter_node=lambda n, avoid=avoid: n not in avoid)
        assert shortest_path_avoiding(irst, a, b, avoid) == nx.dijkstra_path(view, a, b, weight="geometric")
    assert all(e["accessible"] for *_, e in g.edges(data=True))  # no belief about the map changed
    assert records == [(e["failures"], e["overrides"]) for *_, e in g.edges(data=True)]
    with pytest.raises(NoPath, match="avoiding central, west_n1"):
        shortest_path_avoiding(irst, "x_wc", "north", ["central", "west_n1"])
    with pytest.raises(NoPath, match="an end is among the nodes to avoid"):
        shortest_path_avoiding(irst, "x_wc", "north", ["x_wc"])
    with pytest.raises(UnknownNode, match="west_n9"):
        shortest_path_avoiding(irst, "x_wc", "north", ["west_n9"])


def test_one_node_paths(irst):
    assert shortest_path(irst, "lab", "lab") == ["lab"]
    assert easiest_path(irst, "lab", "lab") == ["lab"]
    assert all_paths(irst, "lab", "lab") == [["lab"]]
    assert path_cost(irst, ["lab"]) == 0.0


# -- against networkx on generated maps --------------------------------------------------


def test_shortest_path_matches_networkx(b300):
    g = b300.graph
    for a, b in pairs(b300, 40):
        p = shortest_path(b300, a, b)
        assert p[0] == a and p[-1] == b and is_path(b300, p)
        assert path_cost(b300, p) == pytest.approx(nx.dijkstra_path_length(g, a, b, weight="geometric"))


def test_inaccessible_arcs_are_ignored():
    m = generate_building(300, seed=12)
    rng = random.Random(3)
    for u, v in rng.sample(sorted(m.graph.edges), 60):
        set_arc_inaccessible(m, u, v)
    ref = accessible_graph(m)
    ref.add_nodes_from(m.graph)
    reached = unreached = 0
    for a, b in pairs(m, 60, seed=5):
        if nx.has_path(ref, a, b):
            p = shortest_path(m, a, b)
            assert is_path(m, p)
            assert path_cost(m, p) == pytest.approx(nx.dijkstra_path_length(ref, a, b, weight="geometric"))
            reached += 1
        else:
            with pytest.raises(NoPath, match=f"'{a}'.*'{b}'"):
                shortest_path(m, a, b)
            unreached += 1
    assert reached and unreached


def test_tie_breaking_is_documented_rule_and_independent_of_file_order():
    # A square: a-b-d and a-c-d are equally long; d's predecessor is the settled neighbour
    # with the least cost so far, then the smaller id: b.
    nodes = {
        "a": {"type": "cross", "x": 0.0, "y": 0.0, "size": [2.0, 2.0]},
        "b": {"type": "corridor", "x": 2.0, "y": 0.0, "size": [2.0, 2.0]},
        "c": {"type": "corridor", "x": 0.0, "y": 2.0, "size": [2.0, 2.0]},
        "d": {"type": "cross", "x": 2.0, "y": 2.0, "size": [2.0, 2.0]},
    }
    arcs = [("a", "b"), ("a", "c"), ("b", "d"), ("c", "d")]
    for order in (arcs, arcs[::-1]):
        m = map_from_dict({"name": "sq", "nodes": dict(reversed(list(nodes.items()))),
                           "arcs": [{"from": u, "to": v, "type": "open"} for u, v in order]})
        assert shortest_path(m, "a", "d") == ["a", "b", "d"]
        assert shortest_path(m, "d", "a") == ["d", "b", "a"]
        assert all_paths(m, "a", "d") == [["a", "b", "d"], ["a", "c", "d"]]


def test_least_cost_path_matches_networkx(b300):
    cost = {"geometric": 1.0, "crowding": 4.0, "navigation": 0.5}
    g = b300.graph

    def w(u, v, e):
        return e["geometric"] + 4.0 * e["crowding"] + 0.5 * e["navigation"]

    for a, b in pairs(b300, 25, seed=1):
        p = least_cost_path(b300, a, b, cost)
        assert is_path(b300, p)
        assert path_cost(b300, p, cost) == pytest.approx(nx.dijkstra_path_length(g, a, b, weight=w))
        # the Prolog form, as the reasoner passes it
        assert least_cost_path(b300, a, b, [("geometric", 1.0), ("crowding", 4.0), ("navigation", 0.5)]) == p


def test_cost_specifications(irst):
    p = ["x_wc", "central", "x_ec", "east_n"]
    assert path_cost(irst, p, "crowding") == pytest.approx(3.5)
    assert path_cost(irst, p, [("geometric", 2.0), ("crowding", 1.0)]) == pytest.approx(2 * 27.0 + 3.5)
    with pytest.raises(ValueError, match="unknown cost kind 'speed'"):
        path_cost(irst, p, {"speed": 1.0})
    with pytest.raises(ValueError, match="non-negative"):
        least_cost_path(irst, "x_wc", "lab", {"geometric": -1.0})


def test_least_crowded_path_brute_force(irst, b40):
    arc_add_failure_description(irst, "west_n1", "west_n2", "crowding(6)")  # learned: 3.0 on that arc
    for m in (irst, b40):
        for a, b in pairs(m, 12, seed=2):
            p = least_crowded_path(m, a, b)
            ref = min((path_cost(m, q, "crowding"), path_cost(m, q, "geometric")) for q in simple_paths(m, a, b))
            got = (path_cost(m, p, "crowding"), path_cost(m, p, "geometric"))
            assert got == pytest.approx(ref)


def test_least_crowded_path_learns(irst):
    before = least_crowded_path(irst, "reception", "printer_room")
    assert "west_n1" in before
    for _ in range(3):
        arc_add_failure_description(irst, "west_n1", "west_n2", "crowding(6)")
    after = least_crowded_path(irst, "reception", "printer_room")
    assert "west_n1" not in after and after[-3:] == ["x_nw", "west_n2", "printer_room"]


def test_easiest_path_brute_force(irst, b40):
    for m in (irst, b40):
        for a, b in pairs(m, 12, seed=3):
            p = easiest_path(m, a, b)
            assert is_path(m, p) and len(set(p)) == len(p)
            ref = min(easiest_cost(m, q) for q in simple_paths(m, a, b))
            assert easiest_cost(m, p) == pytest.approx(ref)


def test_easiest_path_prefers_fewer_turns():
    # A staircase (many turns) is as short as the L (one turn); the easiest path takes the L.
    nodes, arcs = {}, []
    for i in range(4):
        for j in range(4):
            nodes[f"n{i}{j}"] = {"type": "cross", "x": 2.0 * i, "y": 2.0 * j, "size": [2.0, 2.0]}
            if i:
                arcs.append({"from": f"n{i - 1}{j}", "to": f"n{i}{j}", "type": "open"})
            if j:
                arcs.append({"from": f"n{i}{j - 1}", "to": f"n{i}{j}", "type": "open"})
    m = map_from_dict({"name": "grid", "nodes": nodes, "arcs": arcs})
    p = easiest_path(m, "n00", "n33")
    assert turn_cost(m, p) == pytest.approx(5.0)  # one right-angle turn
    assert p in (["n00", "n10", "n20", "n30", "n31", "n32", "n33"], ["n00", "n01", "n02", "n03", "n13", "n23", "n33"])


# -- enumeration -----------------------------------------------------------------------------


def test_all_paths_unbounded_is_every_simple_path(irst):
    for a, b in [("reception", "printer_room"), ("lab", "office_e1"), ("office_n1", "x_wc")]:
        got = all_paths(irst, a, b)
        ref = simple_paths(irst, a, b)
        assert sorted(map(tuple, got)) == sorted(map(tuple, ref))
        costs = [path_cost(irst, p) for p in got]
        assert costs == sorted(costs)


def test_all_paths_ratio_matches_shortest_simple_paths():
    m = generate_building(100, seed=21)
    g = m.graph
    for a, b in pairs(m, 6, seed=4):
        best = nx.dijkstra_path_length(g, a, b, weight="geometric")
        ref = []
        for p in nx.shortest_simple_paths(g, a, b, weight="geometric"):
            if path_cost(m, p) > 1.3 * best + 1e-9:
                break
            ref.append(tuple(p))
        got = all_paths(m, a, b, max_cost_ratio=1.3)
        assert set(map(tuple, got)) == set(ref)
        assert len(got) == len(ref)
        assert all_paths(m, a, b, max_cost_ratio=1.3, max_paths=3) == got[:3]
        # best-first with max_paths alone: the cheapest paths, in order
        top = all_paths(m, a, b, max_paths=5)
        ref_top = list(itertools.islice(nx.shortest_simple_paths(g, a, b, weight="geometric"), 5))
        assert [path_cost(m, p) for p in top] == pytest.approx([path_cost(m, p) for p in ref_top])


def _yen_reference(m, a, b, k, ratio):
    """networkx's Yen: the k cheapest within the ratio, and every path tied with the k-th."""
    g = m.graph
    best = nx.dijkstra_path_length(g, a, b, weight="geometric")
    out = []
    for p in nx.shortest_simple_paths(g, a, b, weight="geometric"):
        c = path_cost(m, p)
        if c > ratio * best * (1 + 1e-9) or (len(out) >= k and c > out[k - 1][0] + 1e-9):
            break
        out.append((c, tuple(p)))
    return out


@pytest.mark.parametrize("a, b", [("h0_0a", "x7_7"), ("hall1_6", "x7_1"), ("hall6_6", "x0_0")])
def test_all_paths_with_a_ratio_and_max_paths_are_yens_cheapest(a, b):
    # branch_perceive.pl's bounds; the landed code enumerated every path within 3x (millions)
    m = load_map("scenarios/maps/building300.yaml")
    got = all_paths(m, a, b, max_cost_ratio=3.0, max_paths=20)
    ref = _yen_reference(m, a, b, 20, 3.0)
    assert len(got) == 20 and len(set(map(tuple, got))) == 20
    costs = [path_cost(m, p) for p in got]
    assert costs == sorted(costs) and costs == pytest.approx([c for c, _ in ref[:20]], abs=1e-9)
    # the same set, but for the paths tied with the 20th, which may be any of them
    last = costs[-1]
    assert {tuple(p) for p, c in zip(got, costs) if c < last - 1e-9} == {p for c, p in ref if c < last - 1e-9}
    assert {tuple(p) for p, c in zip(got, costs) if c >= last - 1e-9} <= {p for c, p in ref if c >= last - 1e-9}
    # and ties come in the documented order (cost, then node ids)
    assert got == sorted(got, key=lambda p: (round(path_cost(m, p), 9), p))


def test_all_paths_with_max_paths_is_the_prefix_of_the_whole_enumeration():
    m = generate_building(100, seed=21)
    for a, b in pairs(m, 8, seed=7):
        every = all_paths(m, a, b, max_cost_ratio=1.6)
        for k in (1, 4, 25, len(every) + 3):
            assert all_paths(m, a, b, max_cost_ratio=1.6, max_paths=k) == every[:k]


def test_all_paths_without_max_paths_stops_at_the_cap_with_an_error():
    m = load_map("scenarios/maps/building300.yaml")
    assert len(all_paths(m, "h0_0a", "x7_7", max_cost_ratio=1.1)) == 8297  # under MAX_PATHS: all of them
    with pytest.raises(TooManyPaths, match=rf"more than {MAX_PATHS} simple paths from 'h0_0a' to 'x7_7' within 1.15 "
                                           r"times the shortest: give max_paths"):
        all_paths(m, "h0_0a", "x7_7", max_cost_ratio=1.15)  # 44,937 paths
    with pytest.raises(TooManyPaths, match="give max_paths"):
        all_paths(m, "h0_0a", "x7_7")  # every simple path
    assert len(all_paths(m, "h0_0a", "x7_7", max_cost_ratio=1.15, max_paths=50)) == 50  # a limit given: no error


def test_too_many_paths_is_a_prolog_error_term():
    from reasoner.bridge.engine import Engine, PrologError

    eng = Engine.instance()
    eng.set_context(map=load_map("scenarios/maps/building300.yaml"), nav=None, log=lambda line: None)
    try:
        got = eng.query_once("catch(all_paths(h0_0a, x7_7, [max_cost_ratio(1.15)], _), error(E, _), true)")
        assert got["E"].startswith('tacnav_error(too_many_paths,"more than 10000 simple paths from \'h0_0a\'')
        with pytest.raises(PrologError, match="give max_paths"):
            eng.query_once("all_paths(h0_0a, x7_7, Ps)")
        got = eng.query_once("all_paths(h0_0a, x7_7, [max_cost_ratio(3.0), max_paths(20)], Ps), length(Ps, N)")
        assert got["N"] == 20
    finally:
        eng.set_context()


def test_all_paths_bounds_are_checked(irst):
    with pytest.raises(ValueError, match="max_cost_ratio"):
        all_paths(irst, "reception", "lab", max_cost_ratio=0.5)
    with pytest.raises(ValueError, match="max_paths"):
        all_paths(irst, "reception", "lab", max_paths=0)


def _walks_ref(m, stops):
    """Every walk along ``stops`` made of one simple path per leg (networkx), each walk once."""
    legs = [simple_paths(m, u, v) for u, v in zip(stops, stops[1:])]
    return {tuple([stops[0]] + [n for leg in combo for n in leg[1:]]) for combo in itertools.product(*legs)}


def _unord_ref(m, a, b, via):
    return set().union(*(_walks_ref(m, [a, *order, b]) for order in itertools.permutations(via)))


def test_ord_constrained_paths_brute_force(irst):
    # the walks of simple legs, every one of them, cheapest first, the first the shortest walk
    a, b, via = "reception", "printer_room", ["central", "north"]
    ref = _walks_ref(irst, [a, *via, b])
    got = ord_constrained_paths(irst, a, b, via)
    assert sorted(map(tuple, got)) == sorted(ref) and len(got) == len(ref)
    assert [path_cost(irst, p) for p in got] == sorted(path_cost(irst, p) for p in got)
    assert got[0] == shortest_ord_constrained_path(irst, a, b, via)
    assert ord_constrained_paths(irst, a, b, via, max_paths=1) == got[:1]
    assert ord_constrained_paths(irst, a, b, via, max_paths=7) == got[:7]
    walk = path_cost(irst, shortest_ord_constrained_path(irst, a, b, via))
    bounded = ord_constrained_paths(irst, a, b, via, max_cost_ratio=1.2)
    assert bounded == [p for p in got if path_cost(irst, p) <= 1.2 * walk + 1e-9]
    set_arc_inaccessible(irst, "central", "x_ec")
    set_arc_inaccessible(irst, "central", "x_wc")
    with pytest.raises(NoPath, match="'reception'.*'central'"):
        ord_constrained_paths(irst, a, b, via)


def test_constrained_paths_a_room_is_a_waypoint():
    # figure 4: r1 and r2 are rooms with one door each; a simple path never goes through one
    m = load_map("tests/data/maps/figure4.yaml")
    got = ord_constrained_paths(m, "c1", "w1", ["r1"])
    assert got[0] == ["c1", "x1", "c2", "x2", "c3", "r1", "c3", "x2", "c2", "x1", "w1"]
    assert got == [list(w) for w in sorted(_walks_ref(m, ["c1", "r1", "w1"]))] == [got[0]]
    both = unord_constrained_paths(m, "c1", "w1", ["r1", "r2"])
    assert sorted(map(tuple, both)) == sorted(_unord_ref(m, "c1", "w1", ["r1", "r2"]))
    assert both[0] == shortest_unord_constrained_path(m, "c1", "w1", ["r1", "r2"])
    assert all("r1" in w and "r2" in w for w in both)
    # from a room to itself through another room
    assert ord_constrained_paths(m, "r1", "r1", ["r2"]) == [["r1", "c3", "r2", "c3", "r1"]]


def test_unord_constrained_paths_brute_force(irst):
    a, b, via = "office_w1", "office_e1", ["north", "lab"]  # the lab is a dead end: in and out
    ref = _unord_ref(irst, a, b, via)
    got = unord_constrained_paths(irst, a, b, via)
    assert sorted(map(tuple, got)) == sorted(ref) and len(got) == len(ref)
    assert [path_cost(irst, p) for p in got] == sorted(path_cost(irst, p) for p in got)
    assert got[0] == shortest_unord_constrained_path(irst, a, b, via)
    for bounds in ({"max_paths": 3}, {"max_cost_ratio": 1.5}):
        part = unord_constrained_paths(irst, a, b, via, **bounds)
        assert part == got[: len(part)] and part


@pytest.mark.parametrize("a, b, via", [
    ("reception", "printer_room", ["lab"]),
    ("printer_room", "lab", ["office_e1", "office_n2"]),
    ("office_w1", "reception", ["printer_room", "lab", "x_ec"]),
    ("lab", "lab", ["printer_room"]),
    ("x_wc", "north", ["west_n1", "central"]),
])
def test_first_constrained_walk_is_the_shortest(irst, a, b, via):
    assert ord_constrained_paths(irst, a, b, via, max_paths=5)[0] == shortest_ord_constrained_path(irst, a, b, via)
    assert ord_constrained_paths(irst, a, b, via)[0] == shortest_ord_constrained_path(irst, a, b, via)
    assert unord_constrained_paths(irst, a, b, via, max_paths=5)[0] == shortest_unord_constrained_path(
        irst, a, b, via)


def test_constrained_paths_are_bounded_on_a_large_building(b300):
    # every walk of the building: more than MAX_PATHS of them, an error, not minutes of enumeration
    rng = random.Random(3)
    for _ in range(3):
        a, b, *via = rng.sample(sorted(b300.graph), 4)
        for planner, best in ((ord_constrained_paths, shortest_ord_constrained_path),
                              (unord_constrained_paths, shortest_unord_constrained_path)):
            with pytest.raises(TooManyPaths, match=f"more than {MAX_PATHS} walks"):
                planner(b300, a, b, via)
            got = planner(b300, a, b, via, max_paths=20)
            assert len(got) == 20 and got[0] == best(b300, a, b, via)
            costs = [path_cost(b300, p) for p in got]
            assert costs == sorted(costs)


def test_unord_constrained_paths_orders(irst):
    a, b, via = "reception", "x_ec", ["west_n2", "east_n"]
    got = unord_constrained_paths(irst, a, b, via, max_paths=10)
    ref = sorted((path_cost(irst, p), p) for p in _unord_ref(irst, a, b, via))
    assert [path_cost(irst, p) for p in got] == pytest.approx([c for c, _ in ref][:10])


def test_shortest_ord_constrained_path(b300):
    g = b300.graph
    rng = random.Random(9)
    for _ in range(10):
        a, b, *via = rng.sample(sorted(g), 5)
        p = shortest_ord_constrained_path(b300, a, b, via)
        stops = [a, *via, b]
        ref = sum(nx.dijkstra_path_length(g, u, v, weight="geometric") for u, v in zip(stops, stops[1:]))
        assert path_cost(b300, p) == pytest.approx(ref)
        assert p[0] == a and p[-1] == b and is_path(b300, p) and _walk_in_order(p, via)


def _walk_in_order(p, via):
    i = 0
    for v in via:
        try:
            i = p.index(v, i)
        except ValueError:
            return False
    return True


def _brute_unord(m, a, b, via):
    d = {(u, v): nx.dijkstra_path_length(m.graph, u, v, weight="geometric") for u in [a, *via] for v in [*via, b]}
    return min(
        d[a, o[0]] + sum(d[u, v] for u, v in zip(o, o[1:])) + d[o[-1], b] for o in itertools.permutations(via)
    )


def test_shortest_unord_constrained_path_brute_force(b300):
    rng = random.Random(10)
    for k in (1, 2, 4, 6):
        a, b, *via = rng.sample(sorted(b300.graph), k + 2)
        p = shortest_unord_constrained_path(b300, a, b, via)
        assert p[0] == a and p[-1] == b and is_path(b300, p) and all(v in p for v in via)
        assert path_cost(b300, p) == pytest.approx(_brute_unord(b300, a, b, via))


def test_shortest_unord_constrained_path_exact_limit_and_fallback(b300):
    rng = random.Random(12)
    nodes = rng.sample(sorted(b300.graph), EXACT_WAYPOINT_LIMIT + 4)
    a, b = nodes[:2]
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # exact: no warning up to the limit
        p = shortest_unord_constrained_path(b300, a, b, nodes[2 : 2 + 12])
    assert all(v in p for v in nodes[2:14])
    with pytest.warns(HeuristicWarning, match=f"exceed the exact limit of {EXACT_WAYPOINT_LIMIT}"):
        q = shortest_unord_constrained_path(b300, a, b, nodes[2:])
    assert q[0] == a and q[-1] == b and is_path(b300, q) and all(v in q for v in nodes[2:])


def test_shortest_unord_is_order_independent_and_ignores_ends(irst):
    p1 = shortest_unord_constrained_path(irst, "reception", "lab", ["office_n2", "printer_room", "office_e1"])
    p2 = shortest_unord_constrained_path(irst, "reception", "lab", ["office_e1", "office_n2", "printer_room", "lab"])
    assert p1 == p2
    assert math.isfinite(path_cost(irst, p1))


# -- the one search core -----------------------------------------------------------------------


def test_core_a_weight_returning_none_hides_the_arc(irst):
    from planning.planners.core import adjacency, dijkstra, walk_back
    from planning.planners.weights import ArcCost

    def hide(u, v, e):
        if {u, v} == {"x_wc", "west_n1"}:
            return None
        return e["geometric"] if e["accessible"] else None

    dist, pred = dijkstra(adjacency(irst), ["reception"], hide, target="printer_room")
    detour = walk_back(pred, "printer_room")
    assert ("x_wc", "west_n1") not in set(zip(detour, detour[1:]))
    assert all(e["accessible"] for *_, e in irst.graph.edges(data=True))  # the map's beliefs are untouched
    set_arc_inaccessible(irst, "x_wc", "west_n1")  # the same arc, hidden by belief, through ArcCost's fast path
    assert detour == shortest_path(irst, "reception", "printer_room")
    dist2, pred2 = dijkstra(adjacency(irst), ["reception"], ArcCost("geometric"), target="printer_room")
    assert dist2["printer_room"] == dist["printer_room"] == path_cost(irst, detour)
    # every arc hidden: nothing but the source is reached
    dist, _ = dijkstra(adjacency(irst), ["reception"], lambda u, v, e: None)
    assert dist == {"reception": 0.0}


def test_core_fast_paths_give_what_calling_the_weight_gives():
    from planning.planners.core import WeightedAdjacency, adjacency, dijkstra
    from planning.planners.weights import ArcCost, GivenCost, avoiding

    m = generate_building(300, seed=12)
    rng = random.Random(3)
    for u, v in rng.sample(sorted(m.graph.edges), 60):
        set_arc_inaccessible(m, u, v)
    nodes, arcs = set(rng.sample(sorted(m.graph), 20)), set(rng.sample(sorted(m.graph.edges), 20))
    fast = avoiding(ArcCost("navigation"), nodes=nodes, arcs=arcs)
    assert type(fast) is ArcCost  # still the fast path

    def called(u, v, e):  # not an ArcCost: the core calls it for every arc
        return fast(u, v, e)

    rows = WeightedAdjacency(adjacency(m), ArcCost("navigation"))
    given = GivenCost(nodes=nodes, arcs=arcs)
    hidden = sum(called(u, v, e) is None and e["accessible"] for u, v, e in m.graph.edges(data=True))
    assert hidden > 20  # the hidden nodes and arcs do hide accessible arcs
    for a, b in pairs(m, 30, seed=2):
        ref = dijkstra(adjacency(m), [a], called, target=b)
        assert dijkstra(adjacency(m), [a], fast, target=b) == ref
        assert dijkstra(rows, [a], given, target=b) == ref


def test_core_multi_source_is_the_nearest_source(b300):
    from planning.planners.core import adjacency, dijkstra
    from planning.planners.weights import ArcCost

    sources = sorted(b300.graph)[:3]
    dist, _ = dijkstra(adjacency(b300), sources, ArcCost("geometric"))
    ref = nx.multi_source_dijkstra_path_length(b300.graph, set(sources), weight="geometric")
    assert dist.keys() == ref.keys() and all(dist[v] == pytest.approx(ref[v]) for v in ref)


def test_no_module_of_planning_runs_a_search_loop_of_its_own():
    """Only the core settles nodes from a heap; the two enumerators that pop a heap order whole paths."""
    import ast
    from pathlib import Path

    allowed = {
        ("planning/planners/core.py", "search"),
        ("planning/planners/paths.py", "_k_cheapest"),  # Yen's candidate paths
        ("planning/planners/paths.py", "_transit_spur"),  # best-first over simple partial paths
        ("planning/planners/constrained.py", "_walks"),  # best-first over sequences of legs (whole walks)
    }
    root = Path(__file__).resolve().parent.parent
    popping = set()
    for f in sorted((root / "planning").rglob("*.py")):
        tree = ast.parse(f.read_text(), str(f))
        for fn in ast.walk(tree):
            if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for node in ast.walk(fn):
                    if isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", None)) in (
                            "heappop", "heappushpop", "heapreplace"):
                        popping.add((f.relative_to(root).as_posix(), fn.name))
    assert popping <= allowed, sorted(popping - allowed)

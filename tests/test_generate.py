"""The building generator: exact sizes, determinism, validity of the buildings."""

import itertools

import networkx as nx
import pytest

from planning.generate import MIN_NODES, building_dict, generate_building
from planning.map import map_from_dict, rect


@pytest.mark.parametrize("n", [MIN_NODES, 13, 57, 100, 300, 1000, 10000])
def test_exact_node_count_and_connected(n):
    m = generate_building(n, seed=n)
    assert m.graph.number_of_nodes() == n
    assert nx.is_connected(m.graph)


def test_deterministic_for_a_seed():
    assert building_dict(300, seed=4) == building_dict(300, seed=4)
    assert building_dict(300, seed=4) != building_dict(300, seed=5)
    a, b = generate_building(300, seed="x"), generate_building(300, seed="x")
    assert sorted(a.graph.edges) == sorted(b.graph.edges)


def test_buildings_are_valid_multi_corridor_buildings():
    m = generate_building(300, seed=9)
    g = m.graph
    types = {t for _, t in g.nodes(data="type")}
    assert {"cross", "corridor", "room", "open_space"} <= types
    # rings of corridors: cycles through crosses and corridors only
    core = g.subgraph(n for n, t in g.nodes(data="type") if t in ("cross", "corridor"))
    assert nx.is_connected(core) and len(nx.cycle_basis(core)) >= 5
    # every room is entered by a door, every door leads to a room
    for n, t in g.nodes(data="type"):
        if t == "room":
            assert g.degree(n) >= 1 and all(g.edges[n, u]["type"] == "door" for u in g[n])
    # crosses join corridors by open arcs
    for n, t in g.nodes(data="type"):
        if t == "cross":
            assert g.degree(n) >= 1 and all(g.nodes[u]["type"] == "corridor" for u in g[n])
    # no two areas overlap (brute force over all pairs)
    rects = {n: rect(d) for n, d in g.nodes(data=True)}
    for (a, ra), (b, rb) in itertools.combinations(rects.items(), 2):
        overlap_x = min(ra[2], rb[2]) - max(ra[0], rb[0])
        overlap_y = min(ra[3], rb[3]) - max(ra[1], rb[1])
        assert overlap_x <= 1e-9 or overlap_y <= 1e-9, (a, b)
    # the dictionary passes the map-file validation again, unchanged
    again = map_from_dict(building_dict(300, seed=9))
    assert sorted(again.graph.edges) == sorted(g.edges)


def test_some_arcs_crowded_and_objects_unique():
    m = generate_building(1000, seed=1)
    crowded = [e for *_, e in m.graph.edges(data="crowding") if e > 0]
    assert 0 < len(crowded) < m.graph.number_of_edges()
    assert len(m.objects) == len(set(m.objects)) > 0


def test_bad_requests():
    with pytest.raises(ValueError, match=f"at least {MIN_NODES}, not 5"):
        generate_building(5)
    with pytest.raises(ValueError, match="halls must be a probability"):
        generate_building(100, halls=1.5)


def test_map_file_round_trip(tmp_path, capsys):
    from planning.generate import building_yaml, main
    from planning.map import load_map

    path = tmp_path / "b.yaml"
    assert main(["120", "--seed", "3", "-o", str(path)]) == 0
    assert path.read_text() == building_yaml(120, seed=3)
    loaded, made = load_map(path), generate_building(120, seed=3)
    assert dict(loaded.graph.nodes(data=True)) == dict(made.graph.nodes(data=True))
    assert sorted(loaded.graph.edges(data="crowding")) == sorted(made.graph.edges(data="crowding"))
    assert main(["3"]) == 2
    assert "at least 12" in capsys.readouterr().err

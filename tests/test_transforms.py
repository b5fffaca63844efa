"""Path transforms: common_subpath, rectify_path, path_to_end."""

import random

import pytest

from planning.errors import PlanningError, UnknownNode
from planning.generate import generate_building
from planning.map import load_map
from planning.planners import all_paths, shortest_path
from planning.transforms import TURN_ANGLE, common_subpath, path_to_end, rectify_path, turn_angle


@pytest.fixture(scope="module")
def irst():
    return load_map("scenarios/maps/irst.yaml")


def test_common_subpath_of_all_paths(irst):
    # every path from the reception starts along the west corridor to x_wc (the paper's section 4 idiom)
    paths = all_paths(irst, "reception", "north", max_cost_ratio=2.0)
    assert len(paths) >= 2
    assert common_subpath(paths) == ["reception", "west_s", "x_wc"]


def test_common_subpath_brute_force():
    rng = random.Random(1)
    for _ in range(200):
        paths = [[rng.choice("abc") for _ in range(rng.randint(0, 5))] for _ in range(rng.randint(1, 4))]
        got = common_subpath(paths)
        # the longest prefix shared by all: brute force over prefix lengths
        best = max(k for k in range(0, min(map(len, paths)) + 1) if all(p[:k] == paths[0][:k] for p in paths))
        assert got == paths[0][:best]
    with pytest.raises(ValueError, match="at least one path"):
        common_subpath([])


def test_turn_angle_signs(irst):
    assert turn_angle(irst, "west_s", "x_wc", "central") == pytest.approx(-90.0)  # north, then east: right
    assert turn_angle(irst, "central", "x_ec", "east_n") == pytest.approx(90.0)  # east, then north: left
    assert turn_angle(irst, "west_s", "x_wc", "west_n1") == pytest.approx(0.0)
    assert abs(turn_angle(irst, "x_wc", "west_n1", "x_wc")) == pytest.approx(180.0)


def test_rectify_path_irst(irst):
    set_path = ["reception", "west_s", "x_wc", "central", "x_ec", "east_n", "x_ne", "north", "office_n2"]
    assert rectify_path(irst, set_path) == [
        ["reception", "west_s", "x_wc"],
        ["x_wc", "central", "x_ec"],
        ["x_ec", "east_n", "x_ne"],
        ["x_ne", "north"],
        ["north", "office_n2"],  # baricenter to baricenter, the office is behind-left: a turn
    ]
    assert rectify_path(irst, ["lab"]) == [["lab"]]
    assert rectify_path(irst, ["lab", "central"]) == [["lab", "central"]]
    with pytest.raises(UnknownNode):
        rectify_path(irst, ["lab", "nowhere"])
    with pytest.raises(ValueError):
        rectify_path(irst, [])


def test_rectify_path_properties_on_generated_map():
    m = generate_building(300, seed=3)
    nodes = sorted(m.graph)
    rng = random.Random(2)
    for _ in range(40):
        p = shortest_path(m, *rng.sample(nodes, 2))
        pieces = rectify_path(m, p)
        # consecutive pieces share their end/start node, and rebuild the path
        rebuilt = pieces[0][:]
        for prev, piece in zip(pieces, pieces[1:]):
            assert prev[-1] == piece[0]
            rebuilt += piece[1:]
        assert rebuilt == p
        # no turn inside a piece, a turn at every cut
        for piece in pieces:
            assert all(abs(turn_angle(m, *piece[i - 1 : i + 2])) <= TURN_ANGLE for i in range(1, len(piece) - 1))
        for prev, piece in zip(pieces, pieces[1:]):
            assert abs(turn_angle(m, prev[-2], prev[-1], piece[1])) > TURN_ANGLE


def test_path_to_end(irst):
    p = shortest_path(irst, "reception", "printer_room")
    assert path_to_end(p, "west_n1") == ["west_n1", "west_n2", "printer_room"]
    assert path_to_end(p, "reception") == p
    with pytest.raises(PlanningError, match="node 'lab' is not on the path reception, west_s"):
        path_to_end(p, "lab")

"""Move operations: the paper's figure 4, IRST routes, impossible moves, and the round trip."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from planning.errors import MoveError, UnknownArc, UnknownNode
from planning.generate import generate_building
from planning.map import load_map
from planning.moves import (
    FollowTo,
    TurnTo,
    describe_moves,
    follow_to,
    moves_to_path,
    parse_move,
    path_to_moves,
    turn_to,
)

IRST = load_map("scenarios/maps/irst.yaml")
MAPS = {
    "irst": IRST,
    "figure4": load_map("tests/data/maps/figure4.yaml"),   # the shape of the paper's figure 4
    "building100": generate_building(100, seed=2),
    "building300": generate_building(300, seed=8),
    "building1000": generate_building(1000, seed=5),
}
TO_PRINTER = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]


def test_paper_figure4():
    m = MAPS["figure4"]
    moves = [follow_to(2, "corridor", "left"), turn_to("left"), follow_to(1, "door")]
    assert moves_to_path(m, "c1", "x1", moves) == ["c1", "x1", "c2", "x2", "c3"]
    assert describe_moves(moves) == (
        "Follow the corridor to the second corridor on the left, turn left, follow it to the first door."
    )
    # the doors of c3: r1 on the right (north side) comes first, r2 on the left
    assert moves_to_path(m, "c1", "x1", moves[:2] + [follow_to(1, "room", "left"), turn_to("left"),
                                                      follow_to(1, "room", "ahead")])[-2:] == ["c3", "r2"]


def test_irst_route_to_the_printer():
    moves = path_to_moves(IRST, TO_PRINTER)
    assert [str(mv) for mv in moves] == ["follow_to(2,room,left)", "turn_to(left)", "follow_to(1,room,ahead)"]
    assert moves_to_path(IRST, "reception", "west_s", moves) == TO_PRINTER
    assert describe_moves(moves) == (
        "Follow the corridor to the second room on the left, turn left, follow it to the first room ahead."
    )
    # the same route, told as a person would count doors instead of rooms, from a compass heading
    told = [follow_to(2, "door", "left"), turn_to("left"), follow_to(1, "door", "ahead")]
    assert moves_to_path(IRST, "reception", "north", told) == TO_PRINTER


def test_counting_crosses_corridors_and_sides():
    # from x_wc facing east: central, then x_ec, where east_n leaves on the left
    assert moves_to_path(IRST, "x_wc", "central", [follow_to(1, "cross", "ahead")]) == ["x_wc", "central", "x_ec"]
    assert moves_to_path(IRST, "x_wc", "east", [follow_to(1, "corridor", "left")]) == ["x_wc", "central", "x_ec"]
    # central's doors: office_c1 on the right (south) at x=10, the lab on the left at x=10: left first
    assert moves_to_path(IRST, "x_wc", "central", [follow_to(2, "door", "any"), turn_to("right"),
                                                   follow_to(1, "room", "ahead")]) == ["x_wc", "central", "office_c1"]
    # a move that stays in its node: beside the next door of the same corridor
    assert moves_to_path(IRST, "office_n1", "north", [follow_to(1, "corridor", "ahead"), turn_to("left"),
                                                      follow_to(1, "door", "left"), turn_to("left"),
                                                      follow_to(1, "room", "ahead")]) == ["office_n1", "north",
                                                                                           "office_n2"]


def test_impossible_moves_say_which_and_why():
    with pytest.raises(MoveError, match=r"move 2 follow_to\(2,corridor,left\): no 2nd corridor on the left after x_wc"):
        moves_to_path(IRST, "west_s", "x_wc", [follow_to(1, "cross", "ahead"), follow_to(2, "corridor", "left")])
    with pytest.raises(MoveError, match=r"move 1 follow_to\(1,room,ahead\): no 1st room ahead after reception "
                                        r"\(found 0 before the way ahead ends at x_nw\)"):
        moves_to_path(IRST, "reception", "west_s", [follow_to(1, "room", "ahead")])
    with pytest.raises(MoveError, match="move 3 follow_to.*no 11th door after west_s"):
        moves_to_path(IRST, "west_s", "north", [turn_to("right"), turn_to("left"), follow_to(11, "door")])
    with pytest.raises(MoveError, match="facing 'lab' is neither a neighbour of 'reception' nor a compass"):
        moves_to_path(IRST, "reception", "lab", [])
    with pytest.raises(UnknownNode, match="'hall'"):
        moves_to_path(IRST, "hall", "north", [])


def test_bad_moves_are_errors():
    with pytest.raises(MoveError, match="unknown kind 'staircase'"):
        follow_to(1, "staircase", "left")
    with pytest.raises(MoveError, match="unknown side 'up'"):
        follow_to(1, "door", "up")
    with pytest.raises(MoveError, match="positive integer, not 0"):
        follow_to(0, "door", "left")
    with pytest.raises(MoveError, match="left or right, not 'ahead'"):
        turn_to("ahead")
    with pytest.raises(MoveError, match="is not a move"):
        moves_to_path(IRST, "reception", "west_s", ["jump(3)"])


def test_parse_move_forms():
    assert parse_move("follow_to(2, corridor, left)") == FollowTo(2, "corridor", "left")
    assert parse_move(("follow_to", 1, "door")) == FollowTo(1, "door", "any")
    assert parse_move(["turn_to", "right"]) == TurnTo("right")
    assert str(FollowTo(3, "open_space", "right")) == "follow_to(3,open_space,right)"


def test_describe_moves_words():
    text = describe_moves([turn_to("right"), follow_to(12, "open_space", "right"), follow_to(3, "open", "ahead")])
    assert text == "Turn right, follow it to the 12th open space on the right, continue to the third opening ahead."


def test_path_to_moves_errors_and_trivial():
    assert path_to_moves(IRST, ["lab"]) == []
    with pytest.raises(UnknownArc, match="'lab' and 'north'"):
        path_to_moves(IRST, ["lab", "north"])
    with pytest.raises(MoveError, match="empty"):
        path_to_moves(IRST, [])


def test_path_to_moves_is_shortest_on_small_cases():
    # one move is enough when the path runs straight to a landmark; the side description is preferred
    assert [str(mv) for mv in path_to_moves(IRST, ["reception", "west_s", "x_wc"])] == ["follow_to(1,corridor,right)"]
    # no single move describes a path with a turn in it
    assert len(path_to_moves(IRST, ["west_s", "x_wc", "central"])) == 3


@st.composite
def simple_paths(draw, name):
    g = MAPS[name].graph
    nodes = sorted(g)
    path = [draw(st.sampled_from(nodes))]
    length = draw(st.integers(min_value=2, max_value=25))
    while len(path) < length:
        nbrs = [u for u in sorted(g[path[-1]]) if u not in path]
        if not nbrs:
            break
        path.append(draw(st.sampled_from(nbrs)))
    return path


@pytest.mark.parametrize("name", sorted(MAPS))
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_round_trip(name, data):
    m = MAPS[name]
    p = data.draw(simple_paths(name))
    if len(p) < 2:
        return
    moves = path_to_moves(m, p)
    assert moves_to_path(m, p[0], p[1], moves) == p
    assert describe_moves(moves).endswith(".")


def test_round_trip_on_a_walk_through_a_room_and_back():
    from planning.planners import shortest_ord_constrained_path

    walk = shortest_ord_constrained_path(IRST, "reception", "lab", ["printer_room"])
    assert walk.count("west_n2") == 2  # into the printer room and back out
    moves = path_to_moves(IRST, walk)
    assert moves_to_path(IRST, walk[0], walk[1], moves) == walk
    assert "turn left, turn left" in describe_moves(moves)  # the U-turn out of the room

"""The navigation level in the real simulator (pybullet DIRECT, seeded, a few simulated minutes at most)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planning import load_map
from planning.interface import FailureDescription, NavigationInterface, NavState
from planning.map import rect
from navlevel import Crowd, EmergencyStop, FixedObstacle, LandmarkMiss, Simulation
from navlevel.world import WALL_THICKNESS, pybullet, wall_boxes, wall_segments
from navlevel.events import SONAR_HEIGHT

PRINTER = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
TO_C1 = ["reception", "west_s", "x_wc", "central", "office_c1"]


@pytest.fixture(scope="module")
def irst():
    return load_map("scenarios/maps/irst.yaml")


def run(m, path, *, seed=7, timeout=200.0, **kw):
    sim = Simulation(m, path[0], seed=seed, **kw)
    sim.start_navigation(path)
    sim.wait_navigation(timeout=timeout)
    return sim


def assert_never_inside(sim):
    """Check every trajectory pose with pybullet's own distance query: a probe cylinder of the
    robot's size against every wall and obstacle body must never penetrate."""
    c = sim.client_id
    col = pybullet.createCollisionShape(pybullet.GEOM_CYLINDER, radius=0.25, height=0.5, physicsClientId=c)
    probe = pybullet.createMultiBody(0, col, basePosition=[0, 0, 0.25], physicsClientId=c)
    ids = sim.body_ids()
    since = [0.0] * len(ids["walls"]) + [o["at"] for o in sim.record()["obstacles"]]
    bodies = list(zip(ids["walls"] + ids["obstacles"], since))

    def penetrating(x, y, t=math.inf):
        pybullet.resetBasePositionAndOrientation(probe, (x, y, 0.25), (0, 0, 0, 1), physicsClientId=c)
        for b, t0 in bodies:
            if t0 > t:  # not there yet
                continue
            for pt in pybullet.getClosestPoints(probe, b, 0.0, physicsClientId=c):
                if pt[8] < -1e-4:
                    return b
        return None

    # the probe is not blind: at a wall's centre it does penetrate
    w = sim.record()["walls"][0]
    assert penetrating((w[0] + w[2]) / 2, (w[1] + w[3]) / 2) is not None
    for t, x, y, _ in sim.trajectory[::2]:
        assert penetrating(x, y, t) is None, f"robot inside a body at t={t} ({x:.2f}, {y:.2f})"
    pybullet.removeBody(probe, physicsClientId=c)


# -- the world -------------------------------------------------------------------------


def test_walls_close_every_side_except_the_passages(irst):
    segs = wall_segments(irst)

    def walled(x, y):  # on some wall's centre line
        return any(min(x1, x2) - 1e-9 <= x <= max(x1, x2) + 1e-9 and min(y1, y2) - 1e-9 <= y <= max(y1, y2) + 1e-9
                   for (x1, y1), (x2, y2) in segs)

    passages = [e["passage"] for _, _, e in irst.graph.edges(data=True)]

    def in_passage(x, y):
        for (x1, y1), (x2, y2) in passages:
            if abs(y1 - y2) < 1e-9 and abs(y - y1) < 1e-9 and min(x1, x2) + 1e-6 < x < max(x1, x2) - 1e-6:
                return True
            if abs(x1 - x2) < 1e-9 and abs(x - x1) < 1e-9 and min(y1, y2) + 1e-6 < y < max(y1, y2) - 1e-6:
                return True
        return False

    checked = 0
    for _, attrs in irst.graph.nodes(data=True):
        x0, y0, x1, y1 = rect(attrs)
        for s in np.linspace(0.013, 0.987, 37):
            for x, y in ((x0 + s * (x1 - x0), y0), (x0 + s * (x1 - x0), y1), (x0, y0 + s * (y1 - y0)), (x1, y0 + s * (y1 - y0))):
                assert walled(x, y) != in_passage(x, y), f"wall wrong at ({x:.3f}, {y:.3f})"
                checked += 1
    assert checked > 2000
    boxes = wall_boxes(irst)
    assert len(boxes) == len(segs)
    for ((x1, y1), (x2, y2)), b in zip(segs, boxes):  # each box is its segment, WALL_THICKNESS thick
        h = WALL_THICKNESS / 2
        assert b == pytest.approx((min(x1, x2) - h * (x1 == x2), min(y1, y2) - h * (y1 == y2),
                                   max(x1, x2) + h * (x1 == x2), max(y1, y2) + h * (y1 == y2)))


def test_shared_walls_are_built_once(irst):
    boxes = wall_boxes(irst)
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            ox = min(a[2], b[2]) - max(a[0], b[0])
            oy = min(a[3], b[3]) - max(a[1], b[1])
            same_orientation = (a[2] - a[0] > a[3] - a[1]) == (b[2] - b[0] > b[3] - b[1])
            assert not (same_orientation and ox > 1e-6 and oy > 1e-6), f"walls {a} and {b} overlap"


def _first_hit(boxes, fr, to):
    """The fraction along each segment fr -> to (n, 2) where it first meets one of the boxes, or 1."""
    b = np.asarray(boxes, dtype=float)
    d = to - fr
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (b[None, :, 0:2] - fr[:, None, :]) / d[:, None, :]
        t1 = (b[None, :, 2:4] - fr[:, None, :]) / d[:, None, :]
    lo = np.maximum(np.minimum(t0, t1).max(axis=2), 0.0)
    hi = np.minimum(np.maximum(t0, t1).min(axis=2), 1.0)
    return np.where(lo <= hi, lo, 1.0).min(axis=1)


@pytest.mark.parametrize("which", ["irst", "building300"])
def test_walls_are_a_few_meshes_and_rays_meet_them_exactly(irst, which):
    from navlevel.world import World

    m = irst if which == "irst" else load_map("scenarios/maps/building300.yaml")
    world = World(m)
    walls = np.array(world.walls)
    assert 1 <= len(world.wall_ids) <= max(4, len(walls) // 20)
    rng = np.random.default_rng(5)
    x0, y0, x1, y1 = world.bounds
    fr = np.column_stack([rng.uniform(x0, x1, 4000), rng.uniform(y0, y1, 4000)])
    dx = np.maximum(np.maximum(walls[None, :, 0] - fr[:, None, 0], fr[:, None, 0] - walls[None, :, 2]), 0)
    dy = np.maximum(np.maximum(walls[None, :, 1] - fr[:, None, 1], fr[:, None, 1] - walls[None, :, 3]), 0)
    fr = fr[np.hypot(dx, dy).min(axis=1) > 0.25]  # where a sonar ray can start (the robot's rim)
    ang = rng.uniform(-math.pi, math.pi, len(fr))
    to = fr + 5.0 * np.column_stack([np.cos(ang), np.sin(ang)])
    z = np.full((len(fr), 1), 0.3)
    got = []
    for k in range(0, len(fr), 500):
        got += [r[2] for r in world.client.rayTestBatch(np.hstack([fr, z])[k : k + 500], np.hstack([to, z])[k : k + 500])]
    want = _first_hit(walls, fr, to)
    assert (want < 1).sum() > len(fr) / 4  # many rays do meet a wall
    # to 1e-9 m: one box body per wall was off by up to 1.3 mm near the boxes' corners
    assert np.abs(np.array(got) - want).max() * 5.0 < 1e-9
    world.close()


def test_a_body_that_appears_is_seen_at_once_even_by_a_grazing_ray(irst):
    # The ray passes 3e-5 m inside the corner of an obstacle that appears at 0.5 s. pybullet
    # gives a body just created its exact bounding box as broadphase box, which this ray misses;
    # a collision detection pass (the simulation's refresh of the world) grows it.
    ob = FixedObstacle(at=0.5, point=(1.5, 1.0), size=(0.4, 2.0), height=1.0)
    sim = Simulation(irst, "reception", seed=0, events=[ob])
    sim.wait(1.0)
    (body,) = sim.body_ids()["obstacles"]
    fr, to = (2.8661382, 1.66432065, 0.3), (-1.93802178, 3.04997821, 0.3)
    hit = pybullet.rayTest(fr, to, physicsClientId=sim.client_id)[0]
    assert hit[0] == body and hit[2] == pytest.approx((2.8661382 - 1.7) / (2.8661382 + 1.93802178), abs=1e-12)
    sim.close()


def test_no_physics_is_stepped_and_rays_see_the_people_where_they_walked(irst):
    sim = Simulation(irst, "reception", seed=3, events=[Crowd(at=0.0, node="lab", people=4, duration=100.0)])
    before = sim.people.positions().copy()
    sim.wait(5.0)
    assert sim.physics_steps == 0
    now = sim.people.positions()
    assert np.hypot(*(now - before).T).min() > 0.05  # everyone walked
    for i, (x, y) in zip(sim.people.active_ids, now.tolist()):
        # straight down onto the person's head (1.7 m)
        hit = pybullet.rayTest((x, y, 2.0), (x, y, 1.0), physicsClientId=sim.client_id)[0]
        assert hit[0] == sim.people.ids[i] and hit[2] == pytest.approx(0.3)
    sim.close()


def test_bodies_out_of_the_sonars_sight_may_lag_and_the_run_is_the_same(irst):
    """People out of the sonar's sight keep their pybullet bodies where they stood; the robot,
    which drives past them, reads and does exactly what it does when every body is moved."""
    path = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "x_nw", "north", "x_ne", "east_n"]
    events = [Crowd(at=0.0, node="lab", people=6, duration=1000.0), Crowd(at=0.0, node="reception", people=3, duration=1000.0)]
    runs = []
    for lazy in (True, False):
        sim = Simulation(irst, "reception", seed=5, events=events)
        if not lazy:
            sim._sight = None  # every body moved at every update
        sim.start_navigation(path)
        readings, lagged = [], 0
        while sim.query_state() is NavState.NAVIGATING and sim.sim_time < 120:
            sim.wait(0.1)
            readings.append(sim.sonar.ranges.tolist())
            lagged += bool(sim.people._behind)
        runs.append((str(sim.query_state()), sim.trajectory, readings, sim.people.tracks, lagged))
        sim.close()
    (s1, traj1, read1, tracks1, lagged1), (s2, traj2, read2, tracks2, lagged2) = runs
    assert lagged1 > 0 and lagged2 == 0  # some bodies did lag behind
    assert s1 == s2 == "success"
    assert traj1 == traj2 and read1 == read2 and tracks1 == tracks2


def test_the_grids_give_the_answers_of_the_whole_building():
    from navlevel.grid import RectGrid
    from planning.map import node_at

    m = load_map("scenarios/maps/building300.yaml")
    sim = Simulation(m, "hall1_6", seed=0)
    walls = sim.world.wall_array
    grid = RectGrid(walls, cell=4.0)
    rng = np.random.default_rng(2)
    x0, y0, x1, y1 = sim.world.bounds
    for x, y in zip(rng.uniform(x0 - 5, x1 + 5, 300).tolist(), rng.uniform(y0 - 5, y1 + 5, 300).tolist()):
        assert sim._node_at(x, y) == node_at(m, x, y)
        dx = np.maximum(np.maximum(walls[:, 0] - x, x - walls[:, 2]), 0.0)
        dy = np.maximum(np.maximum(walls[:, 1] - y, y - walls[:, 3]), 0.0)
        assert grid.nearest_distance(x, y) == float(np.sqrt((dx * dx + dy * dy).min()))
        near = set(grid.around(x, y, 1.5).tolist())
        assert {i for i in range(len(walls)) if math.hypot(dx[i], dy[i]) <= 1.5} <= near
    sim.close()



def test_the_nearest_wall_is_exact_round_corners_and_doors(irst):
    """Many points close together round wall ends and door gaps (where the nearest wall changes)
    get the whole building's answer."""
    from navlevel.grid import RectGrid
    from navlevel.world import World

    world = World(irst)
    walls = world.wall_array
    world.close()
    grid = RectGrid(walls, cell=4.0)
    rng = np.random.default_rng(4)
    corners = [(b[0], b[1]) for b in walls[::3].tolist()] + [(b[2], b[3]) for b in walls[1::3].tolist()]
    for cx, cy in corners:
        for x, y in zip(rng.uniform(cx - 1.5, cx + 1.5, 60).tolist(), rng.uniform(cy - 1.5, cy + 1.5, 60).tolist()):
            dx = np.maximum(np.maximum(walls[:, 0] - x, x - walls[:, 2]), 0.0)
            dy = np.maximum(np.maximum(walls[:, 1] - y, y - walls[:, 3]), 0.0)
            assert grid.nearest_distance(x, y) == float(np.sqrt((dx * dx + dy * dy).min())), (x, y)

# -- nominal navigation ----------------------------------------------------------------------


def test_reception_to_printer_room(irst):
    sim = run(irst, PRINTER)
    assert isinstance(sim, NavigationInterface)
    assert sim.query_state() is NavState.SUCCESS
    assert sim.query_failure_description() is None
    assert sim.query_position() == "printer_room"
    assert sim.query_navigation_history() == PRINTER
    assert sim.sim_time < 60.0
    assert 23.0 < sim.distance < 32.0
    x, y, _ = sim.pose
    assert math.hypot(x + 3.0, y - 22.0) <= 0.5  # at the room's baricenter
    # odometry drifts, but not wildly over 25 m
    ox, oy, _ = sim.odometry
    assert math.hypot(ox - x, oy - y) < 1.5
    # trajectory at 10 Hz, ground truth, continuous at 0.7 m/s at most
    ts = [t for t, *_ in sim.trajectory]
    assert ts[0] == 0.0 and ts[-1] == pytest.approx(sim.sim_time)
    assert np.allclose(np.diff(ts), 0.1)
    steps = [math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(sim.trajectory, sim.trajectory[1:])]
    assert max(steps) <= 0.07 + 1e-9
    assert sum(steps) == pytest.approx(sim.distance)
    assert_never_inside(sim)
    sim.close()


def test_suspend_restart_and_kill(irst):
    sim = Simulation(irst, "reception", seed=3)
    sim.start_navigation(PRINTER)
    sim.wait(5.0)
    sim.suspend_navigation()
    assert sim.query_state() is NavState.SUSPENDED
    here = sim.pose
    sim.wait(3.0)
    assert sim.pose == here
    with pytest.raises(ValueError, match="cannot suspend"):
        sim.suspend_navigation()
    sim.restart_navigation()
    assert sim.wait_navigation(timeout=5.0) is NavState.NAVIGATING  # the timeout ends the wait
    sim.kill_navigation()
    assert sim.query_state() is NavState.IDLE
    with pytest.raises(ValueError, match="cannot restart"):
        sim.restart_navigation()
    pos = sim.query_position()
    with pytest.raises(ValueError, match="robot is in"):
        sim.start_navigation(["west_n2", "printer_room"])
    sim.start_navigation(PRINTER[PRINTER.index(pos):])
    assert sim.wait_navigation() is NavState.SUCCESS
    assert sim.query_navigation_history() == PRINTER
    sim.close()


# -- disturbances ------------------------------------------------------------------------


def test_fixed_obstacle_blocks_the_arc_and_is_perceived(irst):
    sim = run(irst, PRINTER, events=[FixedObstacle(arc=("x_wc", "west_n1"), where=0.3)])
    assert sim.query_state() is NavState.FAILURE
    assert sim.query_failure_description() == FailureDescription("obstacle", "x_wc", "west_n1")
    assert sim.query_position() == "x_wc"
    assert sim.perceive_fixed_obstacle() is True
    assert sim.perceive_crowding() is False
    rec = sim.record()
    assert rec["obstacles"][0]["rect"] == pytest.approx((-1.0, 12.0, 1.0, 12.4))
    assert rec["failures"][-1]["kind"] == "obstacle" and rec["failures"][-1]["arc"] == ["x_wc", "west_n1"]
    assert_never_inside(sim)
    sim.close()


def test_low_obstacle_is_invisible_and_bumped(irst):
    sim = run(irst, PRINTER, events=[FixedObstacle(arc=("west_n1", "west_n2"), where=0.4, height=0.15)])
    assert sim.query_failure_description() == FailureDescription("bumper", "west_n1", "west_n2")
    assert sim.perceive_fixed_obstacle() is False  # below the sonar plane
    assert_never_inside(sim)
    sim.close()


def test_small_obstacle_is_driven_around(irst):
    sim = run(irst, PRINTER, events=[FixedObstacle(arc=("west_s", "x_wc"), where=0.4, size=(0.5, 0.4))])
    assert sim.query_state() is NavState.SUCCESS
    assert sim.query_navigation_history() == PRINTER
    assert_never_inside(sim)
    sim.close()


def test_crowd_is_perceived_and_the_beeper_clears_the_way(irst):
    sim = run(irst, PRINTER, seed=0, events=[Crowd(at=0.0, node="west_n1", people=6, duration=300.0)])
    assert sim.query_failure_description() == FailureDescription("obstacle", "west_n1", "west_n2")
    assert sim.perceive_crowding() is True
    assert sim.perceive_fixed_obstacle() is False
    sim.signal_robot_presence()
    sim.restart_navigation()
    assert sim.wait_navigation(timeout=120) is NavState.SUCCESS
    assert sim.query_position() == "printer_room"
    rec = sim.record()
    assert len(rec["people"]) == 6 and rec["person_radius"] == 0.3
    # nobody ever overlapped the robot or another person
    poses = {round(t * 10): (x, y) for t, x, y, _ in sim.trajectory}
    tracks = rec["people"]
    for tick in range(0, round(sim.sim_time * 10), 5):
        here = [(tr[tick][1], tr[tick][2]) for tr in tracks.values() if tick < len(tr)]
        rx, ry = poses[tick]
        for i, (x, y) in enumerate(here):
            assert math.hypot(x - rx, y - ry) >= 0.55 - 1e-9
            for x2, y2 in here[i + 1:]:
                assert math.hypot(x - x2, y - y2) >= 0.6 - 1e-9
    sim.close()


def test_emergency_stop_fails_then_restart_completes(irst):
    sim = run(irst, PRINTER, events=[EmergencyStop(at=10.0, duration=5.0)])
    assert sim.query_state() is NavState.FAILURE
    fd = sim.query_failure_description()
    assert fd.kind == "emergency_stop" and fd.arc == ("west_s", "x_wc")
    assert sim.sim_time == pytest.approx(10.1)
    sim.restart_navigation()  # still pressed
    assert sim.query_failure_description().kind == "emergency_stop"
    sim.wait(5.0)
    sim.restart_navigation()
    assert sim.wait_navigation() is NavState.SUCCESS
    assert sim.query_navigation_history() == PRINTER
    sim.close()


def test_missed_landmark_smart_level_is_lost_and_recovers(irst):
    sim = run(irst, TO_C1, events=[LandmarkMiss(node="x_wc", probability=1.0, times=1)])
    assert sim.query_failure_description() == FailureDescription("lost", "central", "west_n1")
    assert sim.query_position() == "west_n1"
    sim.restart_navigation()  # back through x_wc, then on along the path
    assert sim.wait_navigation() is NavState.SUCCESS
    assert sim.query_navigation_history() == ["reception", "west_s", "x_wc", "west_n1", "x_wc", "central", "office_c1"]
    sim.close()


def test_missed_landmark_dumb_level_believes_it_arrived(irst):
    sim = run(irst, TO_C1, navlevel="dumb", events=[LandmarkMiss(node="x_wc")])
    assert sim.query_state() is NavState.SUCCESS
    assert sim.query_position() == "x_nw"  # straight on up the west corridor to its end
    assert sim.query_navigation_history() == ["reception", "west_s", "x_wc", "west_n1", "west_n2", "x_nw"]
    sim.close()


def test_landmark_miss_probability_zero_changes_nothing(irst):
    sim = run(irst, TO_C1, events=[LandmarkMiss(node="x_wc", probability=0.0)])
    assert sim.query_state() is NavState.SUCCESS
    assert sim.query_navigation_history() == TO_C1
    sim.close()


# -- determinism and isolation --------------------------------------------------------


def test_same_seed_same_trajectory_and_two_sims_do_not_interfere(irst):
    events = [Crowd(at=0.0, node="west_s", people=3, duration=100.0)]
    alone = run(irst, PRINTER, seed=5, timeout=25.0, events=events)
    ref_traj, ref_people = list(alone.trajectory), alone.record()["people"]
    alone.close()
    a = Simulation(irst, "reception", seed=5, events=events)
    b = Simulation(irst, "reception", seed=5, events=events)
    other = Simulation(irst, "reception", seed=6, events=events)
    for s in (a, b, other):
        s.start_navigation(PRINTER)
    for _ in range(50):  # interleaved in one process
        for s in (a, other, b):
            s.wait(0.5)
    assert a.trajectory == ref_traj == b.trajectory
    assert a.record()["people"] == ref_people
    assert other.trajectory != ref_traj
    for s in (a, b, other):
        s.close()


# -- errors, records ---------------------------------------------------------------------


def test_bad_arguments_are_named(irst):
    with pytest.raises(ValueError, match="unknown navigation level 'clever'"):
        Simulation(irst, "reception", navlevel="clever")
    with pytest.raises(ValueError, match="Crowd.node: unknown node 'hall'"):
        Simulation(irst, "reception", events=[Crowd(node="hall")])
    with pytest.raises(ValueError, match="no arc between 'reception' and 'lab'"):
        Simulation(irst, "reception", events=[FixedObstacle(arc=("reception", "lab"))])
    with pytest.raises(ValueError, match="Crowd.people"):
        Crowd(node="lab", people=0)
    with pytest.raises(ValueError, match="EmergencyStop.duration"):
        EmergencyStop(at=1.0, duration=-2)
    sim = Simulation(irst, "reception")
    with pytest.raises(Exception, match="no arc between 'reception' and 'lab'"):
        sim.start_navigation(["reception", "lab"])
    with pytest.raises(ValueError, match="negative"):
        sim.wait(-1)
    sim.close()
    sim.close()  # idempotent


def test_record_and_frames(irst):
    sim = run(irst, ["reception", "west_s"], events=[Crowd(at=0.0, node="reception", people=2, duration=3.0)])
    rec = sim.record()
    assert set(rec) == {"walls", "obstacles", "people", "person_radius", "robot_radius", "sonar_height", "failures"}
    assert rec["sonar_height"] == SONAR_HEIGHT  # the pictures hatch what is below it
    assert rec["walls"] == wall_boxes(irst) and rec["robot_radius"] == 0.25
    frames = sim.frames(every=0.5)
    assert frames[0]["t"] == 0.0 and len(frames) == int(sim.sim_time / 0.5) + 1
    assert all(len(f["people"]) == 2 for f in frames if f["t"] < 3.0)
    assert all(len(f["people"]) == 0 for f in frames if f["t"] > 3.05)
    assert frames[-1]["robot"] == sim.trajectory[round(frames[-1]["t"] * 10)][1:]
    sim.close()


# -- perception on synthetic echoes (no simulator) ---------------------------------------------


def _scans(frames, pose=(0.0, 0.0, 0.0)):
    return [(np.array(f, dtype=float).reshape(-1, 2), pose) for f in frames]


def _arc(cx, cy, r=0.3, n=6):
    """Echoes on the near side (towards the origin) of a person of radius r at (cx, cy)."""
    base = math.atan2(-cy, -cx)
    return [(cx + r * math.cos(base + a), cy + r * math.sin(base + a)) for a in np.linspace(-0.8, 0.8, n)]


NO_WALLS = np.zeros((0, 4))


def test_perception_static_box_ahead_is_fixed_not_crowding():
    face = [(1.5, y) for y in np.linspace(-0.4, 0.4, 7)]
    rng = np.random.default_rng(0)
    frames = [[(x + rng.normal(0, 0.02), y) for x, y in face] for _ in range(10)]
    scans = _scans(frames)
    from navlevel import perception as P
    assert P.fixed_obstacle(scans, NO_WALLS, ahead=0.0) is True
    assert P.fixed_obstacle(scans, NO_WALLS, ahead=math.pi) is False  # behind the robot
    assert P.crowding(scans, NO_WALLS) is False
    # the same box is a wall of the map: explained, so nothing
    wall = np.array([[1.45, -1.0, 1.55, 1.0]])
    assert P.fixed_obstacle(scans, wall, ahead=0.0) is False


def test_perception_people_walking_are_crowding_not_fixed():
    from navlevel import perception as P
    frames = []
    for k in range(10):  # two people crossing in front at 0.5 m/s, 1.5 m apart
        frames.append(_arc(1.5, -0.8 + 0.05 * k) + _arc(2.0, 0.9 - 0.05 * k))
    scans = _scans(frames)
    assert P.crowding(scans, NO_WALLS) is True
    assert P.fixed_obstacle(scans, NO_WALLS, ahead=0.0) is False
    one = _scans([_arc(1.5, -0.8 + 0.05 * k) for k in range(10)])  # a single person is no crowd
    assert P.crowding(one, NO_WALLS) is False


def test_dumb_level_blocked_reports_obstacle_and_restart_rules(irst):
    sim = run(irst, PRINTER, navlevel="dumb", events=[FixedObstacle(arc=("x_wc", "west_n1"), where=0.3)])
    assert sim.query_failure_description() == FailureDescription("obstacle", "x_wc", "west_n1")
    sim.kill_navigation()
    sim.start_navigation(["x_wc", "central", "office_c1"])
    assert sim.wait_navigation() is NavState.SUCCESS
    with pytest.raises(ValueError, match="cannot restart: the navigation is success"):
        sim.restart_navigation()
    assert sim.query_navigation_history() == ["reception", "west_s", "x_wc", "central", "office_c1"]
    sim.close()


def test_an_obstacle_waits_until_its_place_is_free(irst):
    # it should appear where the robot stands: it appears once the robot has left
    sim = run(irst, ["reception", "west_s"], events=[FixedObstacle(at=0.0, point=(0.0, 0.0), size=(0.4, 0.4))])
    assert sim.query_state() is NavState.SUCCESS
    (ob,) = sim.record()["obstacles"]
    assert ob["rect"] == pytest.approx((-0.2, -0.2, 0.2, 0.2)) and ob["at"] > 0.0
    assert_never_inside(sim)
    sim.close()


def test_a_crowd_that_ignores_the_beeper_stays_in_the_way(irst):
    crowd = Crowd(at=0.0, node="west_n1", people=6, duration=300.0, ignores_beeper=True)
    sim = run(irst, PRINTER, seed=0, events=[crowd])
    assert sim.query_failure_description() == FailureDescription("obstacle", "west_n1", "west_n2")
    aside_before = sim.people.aside_until.copy()
    sim.signal_robot_presence()
    assert (sim.people.aside_until == aside_before).all()  # nobody reacted
    sim.close()

"""The run pictures: trajectory.png, run.gif and the map, read back as pixels.

World coordinates are mapped to pixels through the figure's own axes
transform (the PNG is checked to be pixel-identical to that figure), so the
assertions say "at the place where the robot was at time t, the picture has
the time colour map's colour for t".
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib import colormaps
from matplotlib.colors import Normalize, to_rgb
from PIL import Image

from planning.errors import UnknownArc, UnknownNode
from planning.map import load_map, rect
from reasoner.run import pictures
from reasoner.run.pictures import (
    DOOR_COLOUR,
    FAILURE_STYLES,
    NODE_COLOURS,
    OBSTACLE_COLOUR,
    PEOPLE_COLOUR,
    ROBOT_COLOUR,
    TIME_CMAP,
    WALL_COLOUR,
    map_figure,
    map_png,
    plan_polyline,
    run_gif,
    trajectory_figure,
    trajectory_png,
)

ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "scenarios" / "maps" / "irst.yaml"

PLAN1 = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
PLAN2 = ["x_wc", "central", "x_ec", "east_n", "x_ne", "north", "x_nw", "west_n2", "printer_room"]
OBSTACLE = (-1.0, 13.8, 1.0, 14.2)
FAILURE = {"kind": "obstacle", "at": 0.0, "x": 0.0, "y": 13.5, "arc": ["x_wc", "west_n1"]}


def _rgb255(colour):
    return np.asarray(to_rgb(colour)) * 255.0


def _drive(waypoints, speed=0.5, dt=0.1):
    """A trajectory (t, x, y, yaw) at constant speed through the waypoints."""
    out, t = [], 0.0
    for (x0, y0), (x1, y1) in zip(waypoints, waypoints[1:]):
        n = max(1, int(round(math.hypot(x1 - x0, y1 - y0) / (speed * dt))))
        yaw = math.atan2(y1 - y0, x1 - x0)
        for i in range(n):
            a = i / n
            out.append((round(t, 6), x0 + a * (x1 - x0), y0 + a * (y1 - y0), yaw))
            t += dt
    out.append((round(t, 6), *waypoints[-1], out[-1][3]))
    return out


# The section 6 story, by hand: up the west corridor, stopped before the obstacle
# past x_wc, back, then round by central, east, north and west to the printer.
TRAJ = _drive([(0, 0), (0, 11), (0, 13.5), (0, 11), (20, 11), (20, 25), (0, 25), (0, 22), (-3, 22)])
FAILURE["at"] = next(t for t, x, y, _ in TRAJ if y >= 13.5)
LAB_TRACK = [(0.1 * k, 10 + 2 * math.cos(k / 20), 16 + 2 * math.sin(k / 20)) for k in range(130)]
RECORD = {
    "walls": [(-4.1, -3.1, 4.1, -2.9), (-1.1, 3.0, -1.0, 10.0)],
    "obstacles": [{"rect": OBSTACLE, "at": 0.0, "height": 1.0}],
    "people": {0: LAB_TRACK, 1: [(0.1 * k, 10 + 0.5 * math.sin(k / 9), 11.2) for k in range(80)]},
    "person_radius": 0.2,
    "robot_radius": 0.25,
    "failures": [FAILURE],
}


@pytest.fixture(scope="module")
def irst():
    return load_map(MAP)


@pytest.fixture(scope="module")
def drawn(irst, tmp_path_factory):
    """trajectory.png written by trajectory_png, and the figure behind it, drawn."""
    png = tmp_path_factory.mktemp("pictures") / "out" / "trajectory.png"
    written = trajectory_png(png, irst, RECORD, TRAJ, [PLAN1, PLAN2], title="section 6")
    fig = trajectory_figure(irst, RECORD, TRAJ, [PLAN1, PLAN2], title="section 6")
    fig.canvas.draw()
    pixels = np.asarray(Image.open(written).convert("RGB"), dtype=float)
    return written, fig, pixels


def _to_px(fig, x, y):
    """(row, column) of the pixel showing world point (x, y) on the figure's map axes."""
    X, Y = fig.axes[0].transData.transform((x, y))
    return int(fig.bbox.height - Y), int(X)


def _nearest(pixels, row, col, colour, radius=2):
    """The smallest RGB distance (0-255 units) to ``colour`` in the pixel's neighbourhood."""
    patch = pixels[max(0, row - radius) : row + radius + 1, max(0, col - radius) : col + radius + 1]
    return float(np.min(np.linalg.norm(patch - np.asarray(colour, dtype=float), axis=2)))


def test_png_has_the_size_and_is_not_blank(drawn):
    path, _, pixels = drawn
    assert path.is_file() and path.name == "trajectory.png"
    assert Image.open(path).size == pictures.PNG_SIZE == (1200, 900)
    assert pixels.std() > 30
    colours = np.unique(pixels.reshape(-1, 3).astype(np.uint8), axis=0)
    assert len(colours) > 200
    white = np.all(pixels > 250, axis=2).mean()
    assert 0.2 < white < 0.9


def test_png_is_the_figure(drawn):
    _, fig, pixels = drawn
    canvas = np.asarray(fig.canvas.buffer_rgba())[:, :, :3].astype(float)
    assert canvas.shape == pixels.shape
    assert np.array_equal(canvas, pixels)


def _time_colours_checked(fig, pixels, trajectory, avoid, every=7):
    """Check the time colour at sampled trajectory points; return how many were checked.

    A point is skipped when a later part of the run passes within 0.8 m (drawn
    over it) or when it is within 1.5 m of a marker in ``avoid``.
    """
    pts = np.asarray(trajectory)
    t_end = pts[-1, 0]
    cmap = colormaps[TIME_CMAP]
    norm = Normalize(pts[0, 0], t_end)
    checked = 0
    for i in range(5, len(pts) - 5, every):
        t, x, y, _ = pts[i]
        later = pts[(pts[:, 0] > t + 4.0), 1:3]  # from 4 s later on
        if len(later) and np.min(np.hypot(later[:, 0] - x, later[:, 1] - y)) < 0.8:
            continue
        if min(math.hypot(x - ax, y - ay) for ax, ay in avoid) < 1.5:
            continue
        row, col = _to_px(fig, x, y)
        here = np.asarray(cmap(norm(t))[:3]) * 255
        assert _nearest(pixels, row, col, here) < 12, f"no time colour for t={t:.1f} at ({x:.2f}, {y:.2f})"
        # and the colour says *when*: right there, the colour of t is much nearer than that of a far-off time
        other = np.asarray(cmap(norm((t + t_end / 2) % t_end))[:3]) * 255
        assert _nearest(pixels, row, col, other, radius=1) > _nearest(pixels, row, col, here, radius=1) + 15
        checked += 1
    return checked


def test_trajectory_is_coloured_by_time_where_the_robot_was(drawn):
    _, fig, pixels = drawn
    avoid = [(0.0, 0.0), (-3.0, 22.0), (FAILURE["x"], FAILURE["y"])]  # start, end, failure markers
    assert _time_colours_checked(fig, pixels, TRAJ, avoid) > 40


def test_obstacle_failure_walls_and_plans_are_drawn(drawn):
    _, fig, pixels = drawn
    row, col = _to_px(fig, -0.7, 14.0)  # the obstacle, beside the failure marker
    assert _nearest(pixels, row, col, _rgb255(OBSTACLE_COLOUR), radius=1) < 10
    row, col = _to_px(fig, FAILURE["x"], FAILURE["y"])
    assert _nearest(pixels, row, col, _rgb255(FAILURE_STYLES["obstacle"][1]), radius=2) < 10
    row, col = _to_px(fig, 0.0, -3.0)  # the wall box under the reception
    assert _nearest(pixels, row, col, _rgb255(WALL_COLOUR), radius=0) < 10
    # plan 1 is dashed, shifted diagonally by 0.3 m: along reception -> west_s, many of its pixels
    colour = _rgb255(pictures._PLAN_COLOURS[0])
    hits = sum(_nearest(pixels, *_to_px(fig, 0.3, y), colour, radius=1) < 30 for y in np.linspace(0.8, 2.8, 40))
    assert 10 <= hits < 40  # there, but with gaps


def test_legend_names_each_plan_the_failure_and_the_map(drawn):
    _, fig, _ = drawn
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "plan 1: reception \u2192 printer_room" in texts
    assert "plan 2: x_wc \u2192 printer_room" in texts
    assert "failure: obstacle" in texts
    assert {"corridor", "room", "cross", "open space", "door", "wall", "obstacle"} <= set(texts)
    assert fig.axes[1].get_ylabel() == "simulated time (s)"
    assert fig.axes[0].get_title() == "section 6"


def test_crowd_tracks_are_faint(drawn, irst):
    _, fig, pixels = drawn
    fill = _rgb255(NODE_COLOURS["room"])
    pink = _rgb255(PEOPLE_COLOUR)
    t, x, y = LAB_TRACK[40]
    row, col = _to_px(fig, x, y)
    patch = pixels[row - 2 : row + 3, col - 2 : col + 3].reshape(-1, 3)
    # the pixel on the track nearest to the people colour is a blend: between the fill and the pink
    best = patch[np.argmin(np.linalg.norm(patch - pink, axis=1))]
    assert np.linalg.norm(best - pink) > 15
    assert np.linalg.norm(best - fill) > 15
    assert np.linalg.norm(best - pink) < np.linalg.norm(fill - pink)


def test_plan_polyline_runs_through_baricentres_and_passages(irst):
    pts = plan_polyline(irst, PLAN1)
    assert len(pts) == 2 * len(PLAN1) - 1
    for i, node in enumerate(PLAN1):
        assert tuple(pts[2 * i]) == (irst.graph.nodes[node]["x"], irst.graph.nodes[node]["y"])
    for i, (a, b) in enumerate(zip(PLAN1, PLAN1[1:])):
        (x0, y0), (x1, y1) = irst.graph.edges[a, b]["passage"]
        assert tuple(pts[2 * i + 1]) == ((x0 + x1) / 2, (y0 + y1) / 2)
    with pytest.raises(UnknownNode, match="west_n9"):
        plan_polyline(irst, ["west_n1", "west_n9"])
    with pytest.raises(UnknownArc, match="reception.*lab"):
        plan_polyline(irst, ["reception", "lab"])


def test_map_picture_shows_every_node_door_and_wall(irst, tmp_path):
    walls = [(-1.1, 3.0, -1.0, 10.0)]
    path = map_png(tmp_path / "map.png", irst, walls)
    fig = map_figure(irst, walls)
    fig.canvas.draw()
    pixels = np.asarray(Image.open(path).convert("RGB"), dtype=float)
    assert pixels.shape[0] == 900 and 700 < pixels.shape[1] < 1200  # as wide as the map needs
    assert np.array_equal(pixels, np.asarray(fig.canvas.buffer_rgba())[:, :, :3])
    # the legend stays in the picture
    legend_box = fig.legends[0].get_window_extent()
    assert legend_box.x1 <= pixels.shape[1] and legend_box.x0 > fig.axes[0].get_window_extent().x1
    ax = fig.axes[0]
    assert sorted(t.get_text() for t in ax.texts) == sorted(irst.graph.nodes)
    for nid, attrs in irst.graph.nodes(data=True):
        row, col = _to_px(fig, attrs["x"], attrs["y"])
        assert _nearest(pixels, row, col, _rgb255(NODE_COLOURS[attrs["type"]]), radius=0) < 3, nid
        # the label sits inside the node's rectangle
        label = next(t for t in ax.texts if t.get_text() == nid)
        x0, y0, x1, y1 = rect(attrs)
        lx, ly = label.get_position()
        assert x0 <= lx <= x1 and y0 <= ly <= y1, nid
    doors = [(a, b, e) for a, b, e in irst.graph.edges(data=True) if e["type"] == "door"]
    assert len(doors) == 7  # the doors of scenarios/maps/irst.yaml
    (door_marks,) = [c for c in ax.collections if c.get_label() == "doors"]  # one collection of them all
    assert len(door_marks.get_segments()) == len(doors)
    assert np.allclose(door_marks.get_colors(), [(*to_rgb(DOOR_COLOUR), 1.0)])
    for a, b, e in doors:
        (x0, y0), (x1, y1) = e["passage"]
        row, col = _to_px(fig, (x0 + x1) / 2, (y0 + y1) / 2)
        assert _nearest(pixels, row, col, _rgb255(DOOR_COLOUR), radius=0) < 3, (a, b)
    row, col = _to_px(fig, -1.05, 6.5)
    assert _nearest(pixels, row, col, _rgb255(WALL_COLOUR), radius=0) < 3


def _frames(n=60):
    """n animation frames along TRAJ, the obstacle appearing halfway, people in the lab."""
    idx = np.linspace(0, len(TRAJ) - 1, n).round().astype(int)
    out = []
    for k, i in enumerate(idx):
        t, x, y, yaw = TRAJ[i]
        out.append(
            {
                "t": t,
                "robot": (x, y, yaw),
                "people": [(10 + 2 * math.cos(k / 5), 16 + 2 * math.sin(k / 5))],
                "obstacles": [OBSTACLE] if k >= n // 2 else [],
            }
        )
    return out


def _colour_mask(frame, colour, tol=30):
    return np.linalg.norm(frame - _rgb255(colour), axis=2) < tol


def _robot_track_in_gif(gif, frames):
    """Per frame: the robot's pixel centroid fitted to its world position; returns per-frame colour counts.

    One scale for x and y (equal axes), rows grow downwards:
    col = s*x + c0, row = -s*y + r0; every frame must fit within 2 pixels.
    """
    assert gif.format == "GIF" and gif.n_frames == len(frames)
    world, seen, people_px, obstacle_px = [], [], [], []
    for k, fr in enumerate(frames):
        gif.seek(k)
        img = np.asarray(gif.convert("RGB"), dtype=float)
        robot = np.argwhere(_colour_mask(img, ROBOT_COLOUR))
        assert len(robot) >= 6, f"frame {k}: no robot"
        world.append(fr["robot"][:2])
        seen.append(robot.mean(axis=0))  # (row, col) centroid
        people_px.append(_colour_mask(img, PEOPLE_COLOUR).sum())
        obstacle_px.append(_colour_mask(img, OBSTACLE_COLOUR, tol=20).sum())
    world, seen = np.asarray(world), np.asarray(seen)
    A = np.zeros((2 * len(world), 3))
    A[0::2, 0], A[0::2, 1] = world[:, 0], 1.0
    A[1::2, 0], A[1::2, 2] = -world[:, 1], 1.0
    b = np.empty(2 * len(world))
    b[0::2], b[1::2] = seen[:, 1], seen[:, 0]
    (s, c0, r0), *_ = np.linalg.lstsq(A, b, rcond=None)
    resid = np.abs(A @ np.array([s, c0, r0]) - b)
    assert 6 < s < 40  # pixels per metre for a ~35 m map in 480 rows
    assert resid.max() < 2.0
    assert np.ptp(seen, axis=0).max() > 10  # and it did move
    return np.asarray(people_px), np.asarray(obstacle_px)


def test_gif_has_one_frame_per_frame_and_shows_the_robot_moving(irst, tmp_path):
    frames = _frames(60)
    path = run_gif(tmp_path / "anim" / "run.gif", irst, RECORD, frames, fps=10)
    gif = Image.open(path)
    assert gif.size == pictures.GIF_SIZE == (640, 480)
    assert gif.info["duration"] == 100
    people_px, obstacle_px = _robot_track_in_gif(gif, frames)
    assert people_px.min() >= 4  # one person in every frame
    # the obstacle is there only from the frame it appears in
    half = len(frames) // 2
    assert obstacle_px[:half].max() + 8 < obstacle_px[half:].min()


def test_gif_is_large_enough_to_read_and_time_stamped(irst, tmp_path):
    frames = _frames(12)
    gif = Image.open(run_gif(tmp_path / "run.gif", irst, RECORD, frames, fps=10))
    corners = []
    for k in (0, len(frames) - 1):
        gif.seek(k)
        img = np.asarray(gif.convert("RGB"), dtype=float)
        corner = img[: img.shape[0] // 12, : img.shape[1] // 4]  # the time stamp's place, top left
        corners.append(corner)
        dark = np.all(corner < 90, axis=2)
        rows = np.flatnonzero(dark.any(axis=1))
        assert dark.sum() > 100 and np.ptp(rows) >= 10  # glyphs 10 pixels and more high, not a speck
    assert not np.array_equal(*corners)  # the stamp changes with the time


def test_many_plans_auto_draws_the_first_and_the_last_and_names_the_rest(irst):
    plans = [PLAN1] * 12 + [PLAN2]
    fig = trajectory_figure(irst, RECORD, TRAJ, plans)
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    drawn = [t for t in texts if t.startswith("plan ")]
    assert drawn == ["plan 1: reception \u2192 printer_room"] + [
        f"plan {n}: reception \u2192 printer_room" for n in range(9, 13)] + ["plan 13: x_wc \u2192 printer_room"]
    assert "7 of 13 plans not drawn\n   (--plans all)" in texts
    for choice, want in (("all", 13), ("last", 1), ("none", 0)):
        fig = trajectory_figure(irst, RECORD, TRAJ, plans, plans=choice)
        assert sum(t.get_text().startswith("plan ") for t in fig.legends[0].get_texts()) == want, choice
    with pytest.raises(ValueError, match="plans: one of auto, all, last, none"):
        trajectory_figure(irst, RECORD, TRAJ, plans, plans="some")


def test_legend_and_labels_are_not_cut_and_cover_no_marker(irst):
    long_plan = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]
    m = irst.copy() if hasattr(irst, "copy") else irst
    # a failure label that, written where it used to be (up and right), covers the end marker
    end = TRAJ[-1][1:3]
    failures = [dict(FAILURE), {"kind": "bumper", "at": 60.0, "x": end[0] - 0.6, "y": end[1] - 0.4,
                                "arc": ["west_n2", "printer_room"]},
                {"kind": "emergency_stop", "at": 61.0, "x": end[0] - 0.9, "y": end[1] - 0.2,
                 "arc": ["west_n2", "printer_room"]}]
    record = dict(RECORD, failures=failures)
    title_paths = [long_plan] * 3
    fig = trajectory_figure(m, record, TRAJ, title_paths)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    whole = fig.bbox
    legend = fig.legends[0].get_window_extent(r)
    assert whole.x0 <= legend.x0 and legend.x1 <= whole.x1 and whole.y0 <= legend.y0 and legend.y1 <= whole.y1
    ax = fig.axes[0]
    marks = [ax.transData.transform(p) for p in [(f["x"], f["y"]) for f in failures] + [TRAJ[0][1:3], end]]
    labels = [t for t in ax.texts if " t=" in t.get_text()]
    assert len(labels) == 3
    boxes = [t.get_window_extent(r) for t in labels]
    for box in boxes:
        assert not any(box.x0 - 6 < X < box.x1 + 6 and box.y0 - 6 < Y < box.y1 + 6 for X, Y in marks)
    assert not any(p.overlaps(q) for i, p in enumerate(boxes) for q in boxes[i + 1:])


def test_a_long_map_uses_the_figures_width(tmp_path):
    from planning.map import map_from_dict

    hall = map_from_dict({"name": "hall", "nodes": {
        f"h{i}": {"type": "open_space", "x": 8.0 * i, "y": 0.0, "size": [8.0, 10.0]} for i in range(10)},
        "arcs": [{"from": f"h{i}", "to": f"h{i + 1}", "type": "open"} for i in range(9)]})
    traj = _drive([(0, 0), (72, 0)])
    fig = trajectory_figure(hall, {}, traj, [[f"h{i}" for i in range(10)]] * 3)
    fig.canvas.draw()
    box = fig.axes[0].get_window_extent(fig.canvas.get_renderer())
    assert box.width > 0.85 * fig.bbox.width  # the map spans the figure, the legend below it
    legend = fig.legends[0].get_window_extent(fig.canvas.get_renderer())
    assert legend.y1 <= box.y0 and legend.y0 >= 0
    path = trajectory_png(tmp_path / "t.png", hall, {}, traj, [])
    assert Image.open(path).size[0] == pictures.PNG_SIZE[0]


def test_pictures_of_a_real_simulation(irst, tmp_path):
    """A short DIRECT run: stopped by an obstacle on west_n1-west_n2, then back to central, among people."""
    from navlevel import Crowd, FixedObstacle, Simulation

    events = [
        FixedObstacle(at=0.0, arc=("west_n1", "west_n2"), where=0.5),
        Crowd(at=0.0, node="central", people=3, duration=60.0),
    ]
    plans = [["x_wc", "west_n1", "west_n2", "printer_room"], ["west_n1", "x_wc", "central"]]
    with Simulation(irst, "x_wc", seed=7, events=events) as sim:
        sim.start_navigation(plans[0])
        assert str(sim.wait_navigation(timeout=60)) == "failure"
        assert sim.query_failure_description().kind == "obstacle"
        sim.kill_navigation()
        sim.start_navigation(plans[1])
        assert str(sim.wait_navigation(timeout=60)) == "success"
        record, trajectory, frames = sim.record(), list(sim.trajectory), sim.frames(every=0.5)
    png = trajectory_png(tmp_path / "trajectory.png", irst, record, trajectory, plans)
    fig = trajectory_figure(irst, record, trajectory, plans)
    fig.canvas.draw()
    pixels = np.asarray(Image.open(png).convert("RGB"), dtype=float)
    assert pixels.shape == (900, 1200, 3)
    assert np.array_equal(pixels, np.asarray(fig.canvas.buffer_rgba())[:, :, :3])
    (failure,) = record["failures"]
    assert failure["kind"] == "obstacle"
    row, col = _to_px(fig, failure["x"], failure["y"])
    assert _nearest(pixels, row, col, _rgb255(FAILURE_STYLES["obstacle"][1])) < 10
    (ob,) = record["obstacles"]
    x0, y0, x1, y1 = ob["rect"]
    row, col = _to_px(fig, x0 + 0.1, (y0 + y1) / 2)
    assert _nearest(pixels, row, col, _rgb255(OBSTACLE_COLOUR), radius=0) < 10
    avoid = [trajectory[0][1:3], trajectory[-1][1:3], (failure["x"], failure["y"])]
    assert _time_colours_checked(fig, pixels, trajectory, avoid, every=3) > 10
    gif = Image.open(run_gif(tmp_path / "run.gif", irst, record, frames))
    people_px, _ = _robot_track_in_gif(gif, frames)
    assert people_px.min() >= 3 * 4  # three people in every frame


def test_bad_input_is_named(irst, tmp_path):
    with pytest.raises(ValueError, match="trajectory"):
        trajectory_png(tmp_path / "a.png", irst, RECORD, [(0.0, 1.0, 2.0)], [])
    with pytest.raises(ValueError, match=r"record\['obstacles'\]\[0\]"):
        trajectory_png(tmp_path / "a.png", irst, {"obstacles": [{"rect": (1, 2, 0, 3)}]}, TRAJ, [])
    with pytest.raises(ValueError, match=r"record\['failures'\]\[0\]"):
        trajectory_png(tmp_path / "a.png", irst, {"failures": [{"kind": "bumper"}]}, TRAJ, [])
    with pytest.raises(UnknownNode, match="west_n9"):
        trajectory_png(tmp_path / "a.png", irst, RECORD, TRAJ, [["x_wc", "west_n9"]])
    with pytest.raises(ValueError, match="no frames"):
        run_gif(tmp_path / "a.gif", irst, RECORD, [])
    with pytest.raises(ValueError, match=r"frames\[1\]"):
        run_gif(tmp_path / "a.gif", irst, RECORD, [{"t": 0, "robot": (0, 0, 0)}, {"t": 1}])
    with pytest.raises(ValueError, match="fps"):
        run_gif(tmp_path / "a.gif", irst, RECORD, _frames(3), fps=0)
    assert not list(tmp_path.iterdir())


def test_a_low_obstacle_is_hatched_and_named(irst):
    from navlevel.events import SONAR_HEIGHT

    record = {"obstacles": [{"rect": (-1.0, 17.2, 1.0, 17.6), "at": 0.0, "height": 0.2}],
              "sonar_height": SONAR_HEIGHT}
    fig = trajectory_figure(irst, record, TRAJ[:50], [])
    fig.canvas.draw()
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "low obstacle (under the sonar)" in texts and "obstacle" not in texts
    pixels = np.asarray(fig.canvas.buffer_rgba())[:, :, :3].astype(float)
    row0, col0 = _to_px(fig, -0.9, 17.55)
    row1, col1 = _to_px(fig, -0.1, 17.25)
    box = pixels[row0:row1, col0:col1].reshape(-1, 3)
    dark = np.linalg.norm(box - _rgb255(OBSTACLE_COLOUR), axis=1) < 60
    assert 0.05 < dark.mean() < 0.6  # hatched: thin dark lines on white, not a solid box


def test_an_empty_run_still_draws(irst, tmp_path):
    path = trajectory_png(tmp_path / "t.png", irst, {}, [], [])
    pixels = np.asarray(Image.open(path).convert("RGB"), dtype=float)
    assert pixels.shape == (900, 1200, 3) and pixels.std() > 20


def test_matplotlib_is_imported_only_to_draw(tmp_path):
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from reasoner.run.runner import run_scenario\n"
        "run_scenario(sys.argv[1], out_dir=sys.argv[2], pictures=sys.argv[3] == 'yes')\n"
        "print(sorted({m.split('.')[0] for m in sys.modules} & {'matplotlib', 'PIL'}))\n"
    )
    for pictures_wanted, imported in (("no", "[]"), ("yes", "['PIL', 'matplotlib']")):
        out = subprocess.run(
            [sys.executable, "-c", code, str(ROOT / "scenarios" / "plain.yaml"), str(tmp_path / pictures_wanted),
             pictures_wanted],
            capture_output=True, text=True, timeout=300, cwd=ROOT,
        )
        assert out.returncode == 0, out.stderr
        assert out.stdout.strip().splitlines()[-1] == imported
    assert not (tmp_path / "no" / "trajectory.png").exists() and (tmp_path / "yes" / "trajectory.png").is_file()


def test_a_big_building_is_drawn_as_collections_with_no_illegible_labels(tmp_path):
    from planning.generate import generate_building

    m = generate_building(1000, seed=1)
    fig = pictures.map_figure(m)
    ax = fig.axes[0]
    # one collection per layer, not a patch per area
    assert not ax.patches and len(ax.collections) == 2
    nodes = next(c for c in ax.collections if c.get_label() == "nodes")
    assert len(nodes.get_paths()) == 1000
    # only the halls (10 m) have room for their names at this scale; rooms (5 m) and crosses do not
    labelled = {t.get_text() for t in ax.texts}
    assert labelled and all(m.graph.nodes[n]["type"] == "open_space" for n in labelled)
    fig = pictures.trajectory_figure(generate_building(10000, seed=1), {}, [], [])
    assert not fig.axes[0].texts

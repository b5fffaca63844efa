"""Perception from range data alone: echoes compared with the map's walls and tracked over time.

Both functions take the scans of an observation window (the simulation takes
one reading per 0.1 s tick for 1 s): a list of ``(points, pose)`` where
``points`` is the (k, 2) array of world-frame echoes of one reading and
``pose`` the robot's (x, y, yaw). No pybullet object id is ever looked at.

- An echo is *explained* by the map when it lies within :data:`WALL_TOLERANCE`
  (0.12 m) of a known wall box; the others are *unexplained*.
- *Moving* echoes: an unexplained echo of scan ``k`` that no unexplained
  echo of scan ``k - 5`` (0.5 s earlier, :data:`MOTION_LAG`) lies within
  :data:`STATIC_TOLERANCE` (0.12 m) of (a person walking at 0.3 m/s has moved
  0.15 m). An echo of the last scan is *stirred* when a moving echo of the
  window lies within :data:`MOTION_NEIGHBOURHOOD` (0.3 m) of it.
- Echoes are grouped into clusters by single linkage at :data:`CLUSTER_GAP`
  (0.4 m).

:func:`fixed_obstacle`: the unexplained echoes of the last scan that lie ahead
(within :data:`AHEAD_RANGE`, 2.5 m, of the robot and 60 degrees of the
direction ahead) and are *steady* (an unexplained echo of each of the scans 0,
3 and 6 of the window lies within 0.12 m of them) form a cluster of at least
:data:`FIXED_POINTS` (2) echoes, fewer than half of which are stirred.

:func:`crowding`: the clusters of unexplained echoes of the last scan (each of
at least 2 echoes) within :data:`CROWD_RANGE` (4 m) of the robot that are
stirred (something in them moved during the window) number at least
:data:`CROWD_CLUSTERS` (2); a stirred cluster wider than
:data:`TWO_PEOPLE_EXTENT` (0.75 m, more than a person) counts as two (people
walking close together make one cluster).

:func:`arc_view` (``perceive_arc``): the same tests over one arc's *lane*
(:func:`arc_lane`: the passage's strip from the robot to at most
:data:`LANE_DEPTH` (3 m) into the next area, never beyond its middle), plus what
the last reading's rays reach: ``fixed`` when steady echoes leave the robot no
gap across the lane, ``crowded`` when moving echoes are in it, ``clear`` when at
least :data:`CLEAR_FRACTION` of its points are seen, else ``unknown``.

The thresholds were tuned with ``bench/perception.py`` (randomized placements
against the simulator's ground truth; see BENCHMARKS.md).

A person standing still looks exactly like a fixed obstacle to these tests (as
it would to a real sonar): people who have stepped aside stand still.
"""

from __future__ import annotations

import math

import numpy as np

from planning.interface import ARC_VIEWS

__all__ = [
    "WALL_TOLERANCE",
    "STATIC_TOLERANCE",
    "CLUSTER_GAP",
    "AHEAD_RANGE",
    "AHEAD_ANGLE",
    "CROWD_RANGE",
    "CROWD_CLUSTERS",
    "MOTION_LAG",
    "MOTION_NEIGHBOURHOOD",
    "TWO_PEOPLE_EXTENT",
    "STEADY_EVERY",
    "FIXED_POINTS",
    "wall_distance",
    "unexplained",
    "clusters",
    "fixed_obstacle",
    "crowding",
    "ARC_VIEWS",
    "LANE_DEPTH",
    "LANE_STEP",
    "SEEN_TOLERANCE",
    "CLEAR_FRACTION",
    "GAP_MARGIN",
    "arc_lane",
    "lane_samples",
    "arc_view",
]

WALL_TOLERANCE = 0.12
STATIC_TOLERANCE = 0.12
CLUSTER_GAP = 0.4
AHEAD_RANGE = 2.5
AHEAD_ANGLE = math.radians(60)
CROWD_RANGE = 4.0
CROWD_CLUSTERS = 2
MOTION_LAG = 5
TWO_PEOPLE_EXTENT = 0.75
STEADY_EVERY = 3
FIXED_POINTS = 2
MOTION_NEIGHBOURHOOD = 0.3


def wall_distance(points: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """Distance from each point (k, 2) to the nearest wall box (n, 4)."""
    if len(points) == 0:
        return np.zeros(0)
    if len(walls) == 0:
        return np.full(len(points), np.inf)
    px = points[:, 0:1]
    py = points[:, 1:2]
    dx = np.maximum(np.maximum(walls[None, :, 0] - px, px - walls[None, :, 2]), 0.0)
    dy = np.maximum(np.maximum(walls[None, :, 1] - py, py - walls[None, :, 3]), 0.0)
    return np.sqrt((dx * dx + dy * dy).min(axis=1))


def unexplained(points: np.ndarray, walls: np.ndarray) -> np.ndarray:
    """The points the map's walls do not explain."""
    if len(points) == 0:
        return points
    return points[wall_distance(points, walls) > WALL_TOLERANCE]


def _near(a: np.ndarray, b: np.ndarray, tol: float) -> np.ndarray:
    """For each point of ``a``, whether some point of ``b`` is within ``tol``."""
    if len(a) == 0:
        return np.zeros(0, dtype=bool)
    if len(b) == 0:
        return np.zeros(len(a), dtype=bool)
    d2 = ((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2)
    return d2.min(axis=1) <= tol * tol


def clusters(points: np.ndarray, gap: float = CLUSTER_GAP) -> list[np.ndarray]:
    """Single-linkage clusters of points at distance ``gap``, as index arrays, largest first.

    >>> pts = np.array([[0, 0], [0.3, 0], [2, 0], [2.2, 0.1], [5, 5]])
    >>> [sorted(c.tolist()) for c in clusters(pts)]
    [[0, 1], [2, 3], [4]]
    """
    n = len(points)
    if n == 0:
        return []
    d2 = ((points[:, None, :] - points[None, :, :]) ** 2).sum(axis=2)
    adj = d2 <= gap * gap
    label = np.full(n, -1)
    out = []
    for s in range(n):
        if label[s] >= 0:
            continue
        label[s] = len(out)
        stack, members = [s], [s]
        while stack:
            i = stack.pop()
            for j in np.flatnonzero(adj[i] & (label < 0)):
                label[j] = label[s]
                stack.append(j)
                members.append(j)
        out.append(np.array(sorted(members)))
    out.sort(key=lambda c: (-len(c), c[0]))
    return out


def _window(scans, walls, radius):
    """Unexplained echoes within ``radius`` of the robot, per scan; and the moving echoes of the
    window (each scan's echoes that the scan MOTION_LAG readings earlier does not explain), stacked."""
    un = []
    for pts, (x, y, _) in scans:
        u = unexplained(pts, walls)
        if len(u):
            rel = u - (x, y)
            u = u[rel[:, 0] ** 2 + rel[:, 1] ** 2 <= radius * radius]
        un.append(u)
    lag = min(MOTION_LAG, len(scans) - 1)
    moving = [u[~_near(u, un[k - lag], STATIC_TOLERANCE)] for k, u in enumerate(un) if lag > 0 and k >= lag]
    return un, moving


def fixed_obstacle(scans, walls: np.ndarray, ahead: float) -> bool:
    """Whether an unexplained, steady cluster of echoes lies ahead (see the module doc)."""
    un, moving = _window(scans, walls, AHEAD_RANGE)
    u1 = un[-1]
    x, y, _ = scans[-1][1]
    if len(u1) < FIXED_POINTS:
        return False
    rel = u1 - (x, y)
    ang = np.abs((np.arctan2(rel[:, 1], rel[:, 0]) - ahead + math.pi) % (2 * math.pi) - math.pi)
    pts = u1[ang <= AHEAD_ANGLE]
    steady = np.ones(len(pts), dtype=bool)
    for k in range(0, len(un) - 1, STEADY_EVERY):
        steady &= _near(pts, un[k], STATIC_TOLERANCE)
    pts = pts[steady]
    if len(pts) < FIXED_POINTS:
        return False
    mv = np.vstack(moving) if moving else np.zeros((0, 2))
    stirred = _near(pts, mv, MOTION_NEIGHBOURHOOD)
    return any(len(c) >= FIXED_POINTS and stirred[c].mean() < 0.5 for c in clusters(pts))


def crowding(scans, walls: np.ndarray) -> bool:
    """Whether several distinct moving clusters of echoes are near the robot (see the module doc)."""
    un, moving = _window(scans, walls, CROWD_RANGE)
    u1 = un[-1]
    if len(u1) == 0 or not moving:
        return False
    mv = np.vstack(moving)
    stirred = _near(u1, mv, MOTION_NEIGHBOURHOOD)
    n = 0
    for c in clusters(u1):
        if len(c) >= 2 and stirred[c].any():
            p = u1[c]
            extent = math.sqrt(float(((p[:, None, :] - p[None, :, :]) ** 2).sum(axis=2).max()))
            n += 2 if extent > TWO_PEOPLE_EXTENT else 1
    return n >= CROWD_CLUSTERS


# -- perception along one arc ----------------------------------------------------------------------

#: How far past the passage, into the next area, the lane of an arc reaches (metres).
LANE_DEPTH = 3.0
#: The step between the lane's sample points (metres), along and across it.
LANE_STEP = 0.25
#: A sample point is seen when the ray nearest it in bearing reaches it, less this (metres).
SEEN_TOLERANCE = 0.1
#: The share of the lane's sample points that must be seen for the lane to be ``clear``.
CLEAR_FRACTION = 0.8
#: Something fixed blocks the lane when it leaves no lateral gap this much wider than the robot.
GAP_MARGIN = 0.1


def arc_lane(passage, rect_a, rect_b, robot, *, in_a: bool, depth: float = LANE_DEPTH):
    """The lane of the arc from area A to area B, as the robot would drive it: the passage's strip,
    from the robot's own distance to it (when the robot is in A, else from the passage) to
    ``depth`` into B, and never beyond the middle of B (what lies farther belongs to B's own
    next arc: an obstacle on B's far side does not keep the robot from entering B).

    ``passage`` is ((x1, y1), (x2, y2)); ``rect_a``, ``rect_b`` are (xmin, ymin, xmax, ymax).
    Returns a dict: ``mid`` (the passage's midpoint), ``u`` (unit vector along it), ``n`` (unit
    normal into B), ``half`` (half its length), ``back`` (how far the lane reaches into A) and
    ``fwd`` (into B); a point p of the plane has lane coordinates ``s = (p - mid) . u`` (across)
    and ``t = (p - mid) . n`` (along), and is in the lane when ``|s| <= half`` and
    ``-back <= t <= fwd``.

    >>> L = arc_lane(((-1, 12), (1, 12)), (-1, 10, 1, 12), (-1, 12, 1, 18), (0, 11), in_a=True)
    >>> L["n"], L["back"], L["fwd"], L["half"]
    ((0.0, 1.0), 1.0, 3.0, 1.0)
    >>> arc_lane(((-1, 10), (1, 10)), (-1, 3, 1, 10), (-1, 10, 1, 12), (0, 7), in_a=True)["fwd"]
    1.0
    """
    (x1, y1), (x2, y2) = passage
    mx, my = (x1 + x2) / 2, (y1 + y2) / 2
    length = math.hypot(x2 - x1, y2 - y1)
    ux, uy = (x2 - x1) / length, (y2 - y1) / length
    nx, ny = -uy, ux
    bx, by = (rect_b[0] + rect_b[2]) / 2, (rect_b[1] + rect_b[3]) / 2
    if (bx - mx) * nx + (by - my) * ny < 0:
        nx, ny = -nx, -ny

    def reach(r, sign):  # how far the rectangle r extends from the passage line along sign * n
        xs = (r[0], r[2]) if abs(nx) > 0.5 else (mx,)
        ys = (r[1], r[3]) if abs(ny) > 0.5 else (my,)
        return max(sign * ((x - mx) * nx + (y - my) * ny) for x in xs for y in ys)

    fwd = max(0.0, min(depth, reach(rect_b, 1.0) / 2))
    back = 0.0
    if in_a:
        t = (robot[0] - mx) * nx + (robot[1] - my) * ny
        back = max(0.0, min(-t, reach(rect_a, -1.0)))
    clean = lambda v: float(round(v, 12)) + 0.0  # noqa: E731  (no -0.0)
    return {"mid": (mx, my), "u": (clean(ux), clean(uy)), "n": (clean(nx), clean(ny)),
            "half": length / 2, "back": back, "fwd": fwd}


def _lane_coords(points: np.ndarray, lane) -> tuple[np.ndarray, np.ndarray]:
    rel = points - lane["mid"]
    return rel @ np.array(lane["u"]), rel @ np.array(lane["n"])


def _in_lane(points: np.ndarray, lane, grow: float = 0.0) -> np.ndarray:
    if len(points) == 0:
        return np.zeros(0, dtype=bool)
    s, t = _lane_coords(points, lane)
    return (np.abs(s) <= lane["half"] + grow) & (t >= -lane["back"] - grow) & (t <= lane["fwd"] + grow)


def lane_samples(lane, inset: float) -> np.ndarray:
    """Sample points of the lane (every :data:`LANE_STEP` along and across it), ``inset`` from its
    sides: where the robot's centre would pass."""
    half = max(lane["half"] - inset, 0.0)
    ns = max(1, int(math.ceil(2 * half / LANE_STEP)) + 1)
    ss = np.linspace(-half, half, ns) if ns > 1 else np.zeros(1)
    lo, hi = -lane["back"], lane["fwd"]
    nt = max(1, int(math.ceil((hi - lo) / LANE_STEP)) + 1)
    ts = np.linspace(lo, hi, nt) if nt > 1 else np.array([lo])
    S, T = np.meshgrid(ss, ts)
    u, n = np.array(lane["u"]), np.array(lane["n"])
    return np.array(lane["mid"]) + S.reshape(-1, 1) * u + T.reshape(-1, 1) * n


def arc_view(scans, walls: np.ndarray, lane, rays, *, rim: float, area_b=None) -> str:
    """What the sonar shows of one arc's lane (see :func:`arc_lane`): ``fixed``, ``crowded``,
    ``clear`` or ``unknown``.

    ``scans`` as for :func:`fixed_obstacle`; ``rays`` is the last reading's rays: their
    world-frame angles (k,), the distance of each ray's echo from the robot's centre (k,; a ray
    with no echo reads the sonar's reach) and its reach (the range plus the rim, a float).
    ``area_b`` is B's rectangle, where people are looked for too.

    - ``fixed``: unexplained echoes of the last scan in the lane, steady over the window and
      not stirred (as for :func:`fixed_obstacle`), leave no gap across the lane wider than the
      robot (``2 * rim + GAP_MARGIN``): something that does not move blocks the way;
    - ``crowded``: within :data:`CROWD_RANGE`, a stirred cluster (at least half of its echoes
      near one that moved during the window: unlike :func:`crowding`, a wide steady thing
      flickering at its edges is not people) has echoes in the lane (the lane is the robot's
      way: one person walking in it is in the way, and hides what is behind), or at least
      :data:`CROWD_CLUSTERS` stirred clusters have echoes in the lane or in B's area;
    - ``clear``: neither, and at least :data:`CLEAR_FRACTION` of the lane's sample points are
      seen: the ray nearest each in bearing reaches it (no echo before it, but one of something
      standing in the lane), and it is within the sonar's reach;
    - ``unknown``: otherwise (too far, or hidden behind a corner).
    """
    x, y, _ = scans[-1][1]
    angles, dists, reach = rays
    un, moving = _window(scans, walls, reach)
    u1 = un[-1]
    mv = np.vstack(moving) if moving else np.zeros((0, 2))
    # fixed: steady, unstirred echoes in the lane that leave the robot no way across
    inl = u1[_in_lane(u1, lane, grow=0.05)]
    if len(inl) >= FIXED_POINTS:
        steady = np.ones(len(inl), dtype=bool)
        for k in range(0, len(un) - 1, STEADY_EVERY):
            steady &= _near(inl, un[k], STATIC_TOLERANCE)
        pts = inl[steady]
        if len(pts) >= FIXED_POINTS:
            stirred = _near(pts, mv, MOTION_NEIGHBOURHOOD)
            keep = [c for c in clusters(pts) if len(c) >= FIXED_POINTS and stirred[c].mean() < 0.5]
            if keep:
                s, _ = _lane_coords(pts[np.concatenate(keep)], lane)
                edges = np.concatenate(([-lane["half"]], np.sort(np.clip(s, -lane["half"], lane["half"])),
                                        [lane["half"]]))
                if float(np.diff(edges).max()) < 2 * rim + GAP_MARGIN:
                    return "fixed"
    # crowded: moving clusters in the lane or in B's area, near enough
    if len(u1) and len(mv):
        rel = u1 - (x, y)
        near = rel[:, 0] ** 2 + rel[:, 1] ** 2 <= CROWD_RANGE * CROWD_RANGE
        where = _in_lane(u1, lane, grow=MOTION_NEIGHBOURHOOD)
        if area_b is not None:
            g = MOTION_NEIGHBOURHOOD
            where |= ((u1[:, 0] >= area_b[0] - g) & (u1[:, 0] <= area_b[2] + g)
                      & (u1[:, 1] >= area_b[1] - g) & (u1[:, 1] <= area_b[3] + g))
        inlane = _in_lane(u1, lane)
        cand, cand_lane = u1[near & where], inlane[near & where]
        if len(cand):
            stirred = _near(cand, mv, MOTION_NEIGHBOURHOOD)
            n, in_way = 0, False
            for c in clusters(cand):
                if len(c) >= 2 and stirred[c].mean() >= 0.5:  # mostly moving: not something fixed
                    p = cand[c]
                    extent = math.sqrt(float(((p[:, None, :] - p[None, :, :]) ** 2).sum(axis=2).max()))
                    n += 2 if extent > TWO_PEOPLE_EXTENT else 1
                    in_way |= bool(cand_lane[c].any())
            if n >= CROWD_CLUSTERS or in_way:
                return "crowded"
    # clear or unknown: how much of the lane the last reading sees
    pts = lane_samples(lane, inset=min(rim, lane["half"] / 2))
    rel = pts - (x, y)
    d = np.hypot(rel[:, 0], rel[:, 1])
    bearing = np.arctan2(rel[:, 1], rel[:, 0])
    diff = np.abs((bearing[:, None] - angles[None, :] + math.pi) % (2 * math.pi) - math.pi)
    nearest = diff.argmin(axis=1)
    seen = (d <= rim) | ((d <= reach) & (dists[nearest] >= d - SEEN_TOLERANCE))
    # a point behind something that stands in the lane is accounted for: the lane holds that thing
    if len(inl):
        hid = ~seen & (d <= reach)
        if hid.any():
            echo = np.array([x, y]) + np.column_stack((np.cos(angles[nearest[hid]]),
                                                      np.sin(angles[nearest[hid]]))) * dists[nearest[hid]][:, None]
            seen[np.flatnonzero(hid)] = _in_lane(echo, lane, grow=0.05) & _near(echo, inl, 0.2)
    return ARC_VIEWS[0] if seen.mean() >= CLEAR_FRACTION else ARC_VIEWS[3]  # clear, unknown

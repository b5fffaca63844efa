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

The thresholds were tuned with ``bench/perception.py`` (randomized placements
against the simulator's ground truth; see BENCHMARKS.md).

A person standing still looks exactly like a fixed obstacle to these tests (as
it would to a real sonar): people who have stepped aside stand still.
"""

from __future__ import annotations

import math

import numpy as np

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

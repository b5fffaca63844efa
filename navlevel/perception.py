"""Perception from range data alone: echoes compared with the map's walls and tracked over time.

Both functions take the scans of an observation window (the simulation takes
one reading per 0.1 s tick for 1 s): a list of ``(points, pose)`` where
``points`` is the (k, 2) array of world-frame echoes of one reading and
``pose`` the robot's (x, y, yaw). No pybullet object id is ever looked at.

- An echo is *explained* by the map when it lies within :data:`WALL_TOLERANCE`
  (0.12 m) of a known wall box; the others are *unexplained*.
- An unexplained echo of the last scan is *static* when an unexplained echo of
  the first scan lies within :data:`STATIC_TOLERANCE` (0.1 m) of it (something
  moving at 0.3 m/s or more has moved 0.3 m in the window); otherwise it is
  *moving*.
- Echoes are grouped into clusters by single linkage at :data:`CLUSTER_GAP`
  (0.4 m).

:func:`fixed_obstacle`: some cluster of at least 3 static echoes lies ahead:
within :data:`AHEAD_RANGE` (2.5 m) of the robot and 60 degrees of the
direction ahead, and at least 70 % of that cluster's echoes are static.

:func:`crowding`: at least :data:`CROWD_CLUSTERS` (2) distinct clusters of
moving echoes, each of at least 2 echoes, lie within :data:`CROWD_RANGE`
(4 m) of the robot.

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
    "wall_distance",
    "unexplained",
    "clusters",
    "fixed_obstacle",
    "crowding",
]

WALL_TOLERANCE = 0.12
STATIC_TOLERANCE = 0.1
CLUSTER_GAP = 0.4
AHEAD_RANGE = 2.5
AHEAD_ANGLE = math.radians(60)
CROWD_RANGE = 4.0
CROWD_CLUSTERS = 2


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


def _split(scans, walls):
    first_pts, _ = scans[0]
    last_pts, pose = scans[-1]
    u0 = unexplained(first_pts, walls)
    u1 = unexplained(last_pts, walls)
    return u0, u1, pose


def fixed_obstacle(scans, walls: np.ndarray, ahead: float) -> bool:
    """Whether an unexplained, static cluster of echoes lies ahead (see the module doc)."""
    u0, u1, (x, y, _) = _split(scans, walls)
    if len(u1) == 0:
        return False
    rel = u1 - (x, y)
    dist = np.hypot(rel[:, 0], rel[:, 1])
    ang = np.abs((np.arctan2(rel[:, 1], rel[:, 0]) - ahead + math.pi) % (2 * math.pi) - math.pi)
    front = (dist <= AHEAD_RANGE) & (ang <= AHEAD_ANGLE)
    pts = u1[front]
    if len(pts) < 3:
        return False
    static = _near(pts, u0, STATIC_TOLERANCE)
    for c in clusters(pts):
        if len(c) >= 3 and static[c].sum() >= 3 and static[c].mean() >= 0.7:
            return True
    return False


def crowding(scans, walls: np.ndarray) -> bool:
    """Whether several distinct moving clusters of echoes are near the robot (see the module doc)."""
    u0, u1, (x, y, _) = _split(scans, walls)
    if len(u1) == 0:
        return False
    rel = u1 - (x, y)
    pts = u1[np.hypot(rel[:, 0], rel[:, 1]) <= CROWD_RANGE]
    moving = pts[~_near(pts, u0, STATIC_TOLERANCE)]
    n = sum(1 for c in clusters(moving) if len(c) >= 2)
    return n >= CROWD_CLUSTERS

"""The reactive controller: it drives through a sequence of areas, avoiding what the sonar sees.

Path following (from the area specifications of :func:`planning.interface.path_to_areas`)
---------------------------------------------------------------------------------------
While the robot is in area ``k`` it heads for the passage into area ``k + 1``:

- an ``open`` passage (a shared boundary) is crossed at the robot's own
  position along it, clamped to keep :data:`PASSAGE_MARGIN` from its ends; the
  aim is a point :data:`THROUGH` (0.8 m) beyond the passage, into the next area;
- a ``door`` is taken in two stages: first the point :data:`APPROACH` (0.6 m)
  in front of the door's centre, then (once the robot is within 0.1 m of the
  door's centre line, or already in the doorway) the point 0.8 m beyond it;
  the second stage is kept until the robot changes area.

In the last area the aim is the goal point (the area's baricenter, or the
point where a straight run ends, see :mod:`navlevel.sim`).

Obstacle avoidance: VFH+ style free-direction selection
-------------------------------------------------------
A binary polar histogram of :data:`N_DIRECTIONS` (120) directions is built from
the sonar echoes, each echo enlarged by the robot's radius plus
:data:`SAFETY` (0.06 m): a direction is blocked when an echo lies within that
enlarged radius of the segment the robot would sweep along it over the
look-ahead distance (between 0.4 and 1.0 m, never beyond the aim). The
direction nearest the aim is taken whenever it is free; otherwise, among the
free directions within 90 degrees of the aim's direction, the controller
takes the one that minimises ``|angle to aim| + 0.3 |angle to previous choice|``
(the second term damps oscillation). When none is free, it tries again with a
look-ahead of :data:`SHORT_LOOK` (0.45 m), which lets it get round an
obstacle it stands close to; with still no free direction it stops and turns
towards the aim. When the robot is already closer than the enlarged radius to
an echo (rays are sparse at grazing angles, so this happens beside an
obstacle), the radius shrinks to that distance: directions that come no
closer stay free, and the robot can slide along the obstacle.

Speed: the turn rate is ``2 * heading error`` clipped to 1.5 rad/s; the forward
speed is :data:`MAX_SPEED` (0.7 m/s) times ``cos(error)**2`` (zero beyond 60
degrees of error), times a slow-down factor near obstacles
``clip((d - 0.15) / 0.8, 0.15, 1)`` where ``d`` is how far the robot can go
straight ahead before its disc (plus 2 cm) meets an echo, and never more than
``1.2 * distance`` to the final goal.
"""

from __future__ import annotations

import math

import numpy as np

from planning.interface import AreaSpec

__all__ = [
    "MAX_SPEED",
    "MAX_TURN",
    "SAFETY",
    "N_DIRECTIONS",
    "PASSAGE_MARGIN",
    "APPROACH",
    "THROUGH",
    "SHORT_LOOK",
    "passage_frame",
    "Controller",
]

MAX_SPEED = 0.7
MAX_TURN = 1.5
SAFETY = 0.06
N_DIRECTIONS = 120
PASSAGE_MARGIN = 0.45
APPROACH = 0.6
THROUGH = 0.8
SHORT_LOOK = 0.45
_TWO_PI = 2 * math.pi
try:  # the C function itself (np.count_nonzero is a Python wrapper): cheaper than ndarray.any()
    from numpy._core.multiarray import count_nonzero as _count
except ImportError:  # numpy < 2
    _count = np.count_nonzero
_amin = np.minimum.reduce
_ZERO = np.array(0.0)  # an array operand costs numpy about half what a Python float does
_SLOW_REACH = 1.25  # an echo farther than this from the centre leaves the speed alone
_STEP = _TWO_PI / N_DIRECTIONS
_STOP_ERROR = math.pi / 3  # a heading error beyond which the robot turns on the spot


def _wrap(a):
    return (a + math.pi) % _TWO_PI - math.pi


def passage_frame(spec: AreaSpec):
    """(mid, u, n, half) of the passage into ``spec``: its midpoint, unit vector along it,
    unit normal pointing into the area, and half its length."""
    (x1, y1), (x2, y2) = spec.entry
    mx, my = (x1 + x2) / 2, (y1 + y2) / 2
    length = math.hypot(x2 - x1, y2 - y1)
    ux, uy = (x2 - x1) / length, (y2 - y1) / length
    nx, ny = -uy, ux
    if (spec.centre[0] - mx) * nx + (spec.centre[1] - my) * ny < 0:
        nx, ny = -nx, -ny
    return (mx, my), (ux, uy), (nx, ny), length / 2


class Controller:
    """Turns a pose, an aim and the sonar echoes into wheel commands (v, w).

    Parameters
    ----------
    radius : float
        The robot's radius.
    """

    def __init__(self, radius: float):
        self.radius = radius
        self.rr = radius + SAFETY
        a = np.arange(N_DIRECTIONS) * (_TWO_PI / N_DIRECTIONS)
        self.dir_angles = a
        self.dirs = np.stack([np.cos(a), np.sin(a)], axis=1)  # (K, 2)
        self._conj = np.exp(-1j * a)  # conj of the directions as complex numbers: z * conj = frame of d
        self._conj_g = [np.array(c) for c in self._conj.tolist()]  # the same, one 0-d array each
        # this command's bounds as 0-d arrays (written, then used as operands: see _ZERO)
        self._wide, self._reach, self._r2 = np.array(0.0), np.array(0.0), np.array(0.0)
        half = N_DIRECTIONS // 4  # +-90 degrees
        self._window = np.arange(-half, half + 1)
        self._centre = half  # the window's index of the aim's own direction
        self._offsets = self._window * (_TWO_PI / N_DIRECTIONS)
        self._angles = a.tolist()  # the directions' angles as floats
        self._slow_r2 = (radius + 0.02) ** 2
        #: the farthest echo (from the robot's centre) that matters: the longest look-ahead plus
        #: the enlarged radius, or the reach of the slow-down (see :meth:`command`)
        self.reach = max(1.0 + self.rr, _SLOW_REACH)
        self._ahead_for, self._ahead = None, None  # see _ahead_limits
        self.prev_choice: float | None = None
        self._frames: dict = {}  # id(AreaSpec) -> (spec, passage frame), a cache
        self.blocked = False
        self.through = False  # door stage latch for the current target area

    def reset(self):
        self.prev_choice = None
        self.blocked = False
        self.through = False

    # -- path following -------------------------------------------------------
    def aim(self, x: float, y: float, target: AreaSpec | None, goal: tuple[float, float]):
        """The point to head for: through ``target``'s entry passage, or ``goal`` when ``target`` is None."""
        if target is None or target.entry is None:
            return goal
        frame = self._frames.get(id(target))
        if frame is None or frame[0] is not target:
            frame = self._frames[id(target)] = (target, passage_frame(target))
        (mx, my), (ux, uy), (nx, ny), half = frame[1]
        rx, ry = x - mx, y - my
        s = rx * ux + ry * uy
        dn = rx * nx + ry * ny
        lim = max(0.0, half - PASSAGE_MARGIN)
        sc = min(max(s, -lim), lim)
        cx, cy = mx + ux * sc, my + uy * sc
        if target.arc_type == "door" and not self.through:
            if abs(s - sc) < 0.1 or dn > -0.15:
                self.through = True
            else:
                return (cx - nx * APPROACH, cy - ny * APPROACH)
        return (cx + nx * THROUGH, cy + ny * THROUGH)

    # -- avoidance ------------------------------------------------------------
    def _ahead_limits(self, bearings):
        """Per ray, the distance under which its echo may lie in the band ahead that slows the
        robot down (|lateral| < radius + 2 cm, in front; within :attr:`reach`): nearer than
        ``(radius + 0.02) / |sin(bearing)|``, and never for a ray pointing backwards, with a
        margin far above the rounding of the echoes' coordinates (1e-15 m)."""
        if self._ahead_for is not bearings:
            b = np.asarray(bearings, dtype=float)
            side = np.abs(np.sin(b))
            with np.errstate(divide="ignore"):
                limit = (math.sqrt(self._slow_r2) + 1e-9) / side
            limit = np.minimum(limit, self.reach)
            limit[np.cos(b) < -1e-9] = 0.0
            self._ahead_for, self._ahead = bearings, limit
        return self._ahead


    def command(self, x, y, yaw, aim, dirs, dists, *, final: bool = False, bearings=None):
        """Wheel command (v, w) towards ``aim`` given the sonar's rays: their world-frame unit
        directions ``dirs`` (complex numbers ``dx + 1j * dy``) and the distance ``dists`` from the
        robot's centre of each ray's echo (a ray with no echo must read farther than
        :attr:`reach`, as the sonar's ``MAX_RANGE`` plus its rim does). Only the echoes within
        :attr:`reach` matter: beyond it an echo neither blocks a direction nor slows the robot down.

        ``bearings``, the rays' angles from the heading (the same array every call), lets the
        slow-down test be skipped when no echo lies where it could slow the robot down."""
        ax, ay = aim[0] - x, aim[1] - y
        dist = math.hypot(ax, ay)
        goal_angle = math.atan2(ay, ax)
        look = 0.4 if dist < 0.4 else (1.0 if dist > 1.0 else dist)  # min(1.0, max(0.4, dist))
        rr = self.rr
        step = _STEP
        # the candidate directions: within 90 degrees of the aim (a contiguous, wrapped index range)
        g = int(round(goal_angle / step)) % N_DIRECTIONS
        reach = look + rr  # the echoes that may block a direction
        # the echoes that may slow it down: within _SLOW_REACH (farther, ``front`` below is over 0.95)
        wide = reach if reach >= _SLOW_REACH else _SLOW_REACH
        nearest = float(_amin(dists))
        seen = nearest < wide
        fast = True
        if nearest < reach:
            # the direction nearest the aim is taken whenever it is free: test it alone first,
            # over every ray (the same numbers as over the echoes within reach, masked by
            # ``dists < reach``, in fewer array operations than selecting them first)
            r = nearest - 0.005
            if r > rr:
                r = rr
            r2 = r * r
            self._r2[()] = r2
            self._reach[()] = reach
            tg = (dirs * dists * self._conj_g[g]).real  # along the aim's direction
            fast = not _count((tg > _ZERO) & (dists * dists - tg * tg < self._r2) & (dists < self._reach))
        if fast:
            best = self._centre
            idx = None
        else:
            self._reach[()] = reach
            m = dists < self._reach
            nd = dists[m]
            near = dirs[m] * nd  # the echoes within reach, as points relative to the robot's centre
            nd2 = nd * nd
            idx = (self._window + g) % N_DIRECTIONS
            cost = np.abs(self._offsets - _wrap(goal_angle - g * step))
            if self.prev_choice is not None:
                cost += 0.3 * np.abs(self._offsets - _wrap(self.prev_choice - g * step))
            t = (near[:, None] * self._conj[idx][None, :]).real  # (k, n) along each candidate
            # (r: already closer than rr to an echo (sonar rays are sparse at grazing angles)? allow
            # the directions that come no closer than now, so that the robot can slide along it)
            hit = (t > 0.0) & (nd2[:, None] - t * t < r2)
            c = np.where(hit.any(axis=0), np.inf, cost)  # near holds nothing beyond the look-ahead
            best = int(np.argmin(c))
            if c[best] == np.inf:  # second chance: a shorter look-ahead, to get round things
                c = np.where((hit & (t < SHORT_LOOK)).any(axis=0), np.inf, cost)
                best = int(np.argmin(c))
            if c[best] == np.inf:
                self.blocked = True
                self.prev_choice = None
                err = _wrap(goal_angle - yaw)
                return 0.0, max(-MAX_TURN, min(MAX_TURN, 2.0 * err))
        self.blocked = False
        choice = self._angles[g if idx is None else int(idx[best])]
        self.prev_choice = choice
        err = (choice - yaw + math.pi) % _TWO_PI - math.pi  # _wrap
        w = 2.0 * err
        w = MAX_TURN if w > MAX_TURN else (-MAX_TURN if w < -MAX_TURN else w)
        if abs(err) > _STOP_ERROR:
            return 0.0, w
        v = MAX_SPEED * math.cos(err) ** 2
        if seen and (bearings is None or _count(dists < self._ahead_limits(bearings))):
            self._wide[()] = wide
            sel = dists < self._wide
            echoes = dirs[sel] * dists[sel]  # the echoes within reach of the slow-down
            local = echoes * complex(math.cos(yaw), -math.sin(yaw))  # robot frame: x ahead
            ta, la = local.real, local.imag
            r2 = self._slow_r2
            sel = (ta > 0) & (la * la < r2)
            if _count(sel):  # free travel along the heading before the disc (+2 cm) meets an echo
                front = float(_amin(ta[sel] - np.sqrt(r2 - la[sel] ** 2)))
                v *= min(1.0, max(0.15, (front - 0.15) / 0.8))
        if final:
            v = min(v, 1.2 * dist)
        return v, w

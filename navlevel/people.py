"""People: kinematic cylinders milling about in an area, who step aside when the robot beeps.

Behaviour (all randomness from the simulation's seeded generator):

- A :class:`~navlevel.events.Crowd` puts its people at random free places in
  its node's area (kept :data:`MARGIN` from the area's sides, so nobody ever
  touches a wall) at its start time, and takes them away at its end.
- *Milling*: each person walks at a speed drawn in [0.3, 0.6] m/s towards a
  random point of the area, and draws a new point on arrival. When the next
  step would bring them within 0.02 m of another person or an obstacle, or
  within 0.05 m of the robot, they try up to three new random points at once
  (moving towards the first that is free) and otherwise stay put for that
  tick. People never walk into the robot, each other, walls or obstacles.
- *Stepping aside* (:meth:`People.step_aside`, the robot's beeper): everyone
  within :data:`SIGNAL_RADIUS` (5 m) of the robot walks at 0.8 m/s to the side
  of their area away from the robot's line of travel (the same side for all
  the people of an area: the one farther from the robot), spaced at least
  0.65 m apart along it (when the straight way there is blocked, they try
  moving sideways only, then along the side only), and stands there for :data:`ASIDE_TIME` (20 s)
  before milling again.
- People are moved at the 10 Hz control rate (one ``resetBasePositionAndOrientation``
  per moving person per tick), not at the 240 Hz physics rate: at 0.6 m/s a
  person moves 6 cm a tick.
"""

from __future__ import annotations

import math

import numpy as np

from planning.map import rect

from .world import pybullet

__all__ = ["PERSON_RADIUS", "PERSON_HEIGHT", "MARGIN", "SIGNAL_RADIUS", "ASIDE_TIME", "People"]

PERSON_RADIUS = 0.3
PERSON_HEIGHT = 1.7
MARGIN = 0.4  # person centre to area side: radius + half wall + 0.05
SIGNAL_RADIUS = 5.0
ASIDE_TIME = 20.0
ASIDE_SPEED = 0.8
_PARK = -1000.0
_TICK = 0.1


class People:
    """Every person of a simulation, as arrays; bodies are created when a crowd starts."""

    def __init__(self, world, rng: np.random.Generator):
        self.world = world
        self.cid = world.client._client
        self.rng = rng
        self.ids: list[int] = []  # body ids
        self.pos = np.zeros((0, 2))
        self.target = np.zeros((0, 2))
        self.speed = np.zeros(0)
        self.active = np.zeros(0, dtype=bool)
        self.area = np.zeros((0, 4))  # rect the person mills in (already shrunk by MARGIN)
        self.aside_until = np.zeros(0)
        self.aside_axis = np.zeros(0, dtype=int)
        self.ends = np.zeros(0)
        self.tracks: dict[int, list] = {}
        self.crowd_of: list[int] = []

    @property
    def count(self) -> int:
        return int(self.active.sum())

    def positions(self) -> np.ndarray:
        """The active people's positions, (n, 2)."""
        return self.pos[self.active]

    def _free(self, p, robot, obstacles, others):
        x, y = p
        if robot is not None and math.hypot(x - robot[0], y - robot[1]) < PERSON_RADIUS + robot[2] + 0.1:
            return False
        for q in others:
            if math.hypot(x - q[0], y - q[1]) < 2 * PERSON_RADIUS + 0.05:
                return False
        for b in obstacles:
            dx = max(b[0] - x, 0.0, x - b[2])
            dy = max(b[1] - y, 0.0, y - b[3])
            if math.hypot(dx, dy) < PERSON_RADIUS + 0.05:
                return False
        return True

    def spawn(self, m, crowd, t: float, robot, obstacles) -> int:
        """Start a crowd; returns how many people could be placed."""
        x0, y0, x1, y1 = rect(m.graph.nodes[crowd.node])
        area = (x0 + MARGIN, y0 + MARGIN, x1 - MARGIN, y1 - MARGIN)
        placed = []
        others = [tuple(p) for p in self.positions()]
        for _ in range(crowd.people):
            for _try in range(200):
                p = (self.rng.uniform(area[0], area[2]), self.rng.uniform(area[1], area[3]))
                if self._free(p, robot, obstacles, others + placed):
                    placed.append(p)
                    break
        for p in placed:
            pid = len(self.ids)
            self.ids.append(self.world.add_cylinder(p[0], p[1], radius=PERSON_RADIUS, height=PERSON_HEIGHT))
            self.tracks[pid] = [(t, p[0], p[1])]
        n = len(placed)
        if n:
            pts = np.array(placed)
            self.pos = np.vstack([self.pos, pts])
            self.target = np.vstack([self.target, self._random_points(area, n)])
            self.speed = np.concatenate([self.speed, self.rng.uniform(0.3, 0.6, n)])
            self.active = np.concatenate([self.active, np.ones(n, dtype=bool)])
            self.area = np.vstack([self.area, np.tile(area, (n, 1))])
            self.aside_until = np.concatenate([self.aside_until, np.full(n, -1.0)])
            self.aside_axis = np.concatenate([self.aside_axis, np.zeros(n, dtype=int)])
            self.ends = np.concatenate([self.ends, np.full(n, t + crowd.duration)])
        return n

    def _random_points(self, area, n):
        return np.stack(
            [self.rng.uniform(area[0], area[2], n), self.rng.uniform(area[1], area[3], n)], axis=1
        )

    def update(self, t: float, robot, obstacle_array: np.ndarray) -> None:
        """Move everyone by one 10 Hz tick. ``robot`` is (x, y, radius)."""
        if not self.active.any():
            return
        gone = self.active & (self.ends <= t + 1e-9)
        if gone.any():
            for i in np.flatnonzero(gone):
                self.active[i] = False
                self.pos[i] = (_PARK - 10 * i, _PARK)
                pybullet.resetBasePositionAndOrientation(
                    self.ids[i], (self.pos[i, 0], self.pos[i, 1], -5.0), (0, 0, 0, 1), physicsClientId=self.cid
                )
        act = np.flatnonzero(self.active)
        if act.size == 0:
            return
        pos = self.pos[act]
        tgt = self.target[act]
        aside = self.aside_until[act] > t
        speed = np.where(aside, ASIDE_SPEED, self.speed[act])
        d = tgt - pos
        dist = np.hypot(d[:, 0], d[:, 1])
        step = np.minimum(speed * _TICK, dist)
        with np.errstate(invalid="ignore", divide="ignore"):
            prop = pos + d * np.where(dist > 1e-9, step / dist, 0.0)[:, None]
        # collisions: others (current and proposed places), robot, obstacles
        ok = np.ones(act.size, dtype=bool)
        n = act.size
        if n > 1:
            lim = 2 * PERSON_RADIUS + 0.02
            dd = np.hypot(prop[:, None, 0] - pos[None, :, 0], prop[:, None, 1] - pos[None, :, 1])
            de = np.hypot(prop[:, None, 0] - prop[None, :, 0], prop[:, None, 1] - prop[None, :, 1])
            np.fill_diagonal(dd, np.inf)
            np.fill_diagonal(de, np.inf)
            ok &= (dd.min(axis=1) >= lim) & (de.min(axis=1) >= lim)
        rx, ry, rr = robot
        ok &= np.hypot(prop[:, 0] - rx, prop[:, 1] - ry) >= PERSON_RADIUS + rr + 0.05
        if len(obstacle_array):
            b = obstacle_array
            dx = np.maximum(np.maximum(b[None, :, 0] - prop[:, None, 0], prop[:, None, 0] - b[None, :, 2]), 0.0)
            dy = np.maximum(np.maximum(b[None, :, 1] - prop[:, None, 1], prop[:, None, 1] - b[None, :, 3]), 0.0)
            ok &= np.hypot(dx, dy).min(axis=1) >= PERSON_RADIUS + 0.02
        new = np.where(ok[:, None], prop, pos)
        # new targets for the millers who arrived; the blocked ones try up to two other
        # directions at once (so that a crowd keeps milling instead of jamming)
        for j in np.flatnonzero((~aside) & ((dist <= step + 1e-9) | ~ok)):
            i = act[j]
            a = self.area[i]
            for _try in range(3 if not ok[j] else 1):
                tgt = (self.rng.uniform(a[0], a[2]), self.rng.uniform(a[1], a[3]))
                self.target[i] = tgt
                if ok[j]:
                    break
                q = self._step_towards(pos[j], tgt, self.speed[i] * _TICK)
                if self._free_move(j, q, new, robot, obstacle_array):
                    new[j] = q
                    ok[j] = True
                    break
        # the blocked ones stepping aside try moving along one axis only (sideways, then along)
        for j in np.flatnonzero(aside & ~ok):
            i = act[j]
            length = ASIDE_SPEED * _TICK
            for axis in (self.aside_axis[i], 1 - self.aside_axis[i]):
                q = pos[j].copy()
                delta = self.target[i, axis] - q[axis]
                if abs(delta) < 1e-9:
                    continue
                q[axis] += max(-length, min(length, delta))
                if self._free_move(j, q, new, robot, obstacle_array):
                    new[j] = q
                    ok[j] = True
                    break
        moved = ok & (np.abs(new - pos).sum(axis=1) > 1e-12)
        self.pos[act] = new
        for j in np.flatnonzero(moved):
            i = act[j]
            pybullet.resetBasePositionAndOrientation(
                self.ids[i], (new[j, 0], new[j, 1], PERSON_HEIGHT / 2), (0, 0, 0, 1), physicsClientId=self.cid
            )
        tt = round(t + _TICK, 6)
        for j, i in enumerate(act):
            self.tracks[int(i)].append((tt, float(new[j, 0]), float(new[j, 1])))

    @staticmethod
    def _step_towards(p, tgt, length):
        dx, dy = tgt[0] - p[0], tgt[1] - p[1]
        d = math.hypot(dx, dy)
        if d <= length or d < 1e-9:
            return np.array(tgt, dtype=float)
        return np.array((p[0] + dx * length / d, p[1] + dy * length / d))

    @staticmethod
    def _free_move(j, q, placed, robot, obstacle_array):
        """Whether person ``j`` may stand at ``q`` given the others' places ``placed``."""
        d = np.hypot(placed[:, 0] - q[0], placed[:, 1] - q[1])
        d[j] = np.inf
        if len(d) and d.min() < 2 * PERSON_RADIUS + 0.02:
            return False
        if math.hypot(q[0] - robot[0], q[1] - robot[1]) < PERSON_RADIUS + robot[2] + 0.05:
            return False
        for b in obstacle_array:
            dx = max(b[0] - q[0], 0.0, q[0] - b[2])
            dy = max(b[1] - q[1], 0.0, q[1] - b[3])
            if math.hypot(dx, dy) < PERSON_RADIUS + 0.02:
                return False
        return True

    def step_aside(self, t: float, robot_xy, direction) -> int:
        """The beeper: people within SIGNAL_RADIUS go to the side of their area away from the robot's line.

        ``direction`` is the robot's direction of travel (unit vector). Returns how many people react.
        """
        act = np.flatnonzero(self.active)
        if act.size == 0:
            return 0
        rx, ry = robot_xy
        near = [i for i in act if math.hypot(self.pos[i, 0] - rx, self.pos[i, 1] - ry) <= SIGNAL_RADIUS]
        by_area: dict[tuple, list] = {}
        for i in near:
            by_area.setdefault(tuple(self.area[i]), []).append(i)
        ux, uy = direction
        for a, members in by_area.items():
            x0, y0, x1, y1 = a
            if abs(uy) >= abs(ux):  # travelling north/south: step to the west or east side
                side_axis, along_axis = 0, 1
                lo, hi, robot_c = x0, x1, rx
                along_lo, along_hi = y0, y1
            else:
                side_axis, along_axis = 1, 0
                lo, hi, robot_c = y0, y1, ry
                along_lo, along_hi = x0, x1
            side = lo if abs(robot_c - lo) > abs(robot_c - hi) else hi
            members.sort(key=lambda i: self.pos[i, along_axis])
            last = -math.inf
            for i in members:
                al = max(self.pos[i, along_axis], last + 2 * PERSON_RADIUS + 0.05, along_lo)
                al = min(al, along_hi)
                last = al
                tgt = [0.0, 0.0]
                tgt[side_axis] = side
                tgt[along_axis] = al
                self.target[i] = tgt
                self.aside_until[i] = t + ASIDE_TIME
                self.aside_axis[i] = side_axis
        return len(near)

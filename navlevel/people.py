"""People: kinematic cylinders milling about in an area, who step aside when the robot beeps.

Behaviour (all randomness from the simulation's seeded generator):

- A :class:`~navlevel.events.Crowd` puts its people at random free places in
  its node's area (kept :data:`MARGIN` from the area's sides, so nobody ever
  touches a wall) at its start time, and takes them away at its end.
- *Milling*: each person walks at a speed drawn in [0.3, 0.6] m/s towards a
  random point of the area (at least :data:`MIN_WALK`, 1 m, away when four
  draws find one), and draws a new point on arrival. When the next step would
  bring them within 0.02 m of another person or an obstacle, or within 0.05 m
  of the robot, they try up to :data:`RETRIES` (5) random directions at once
  (walking up to 1.5 m along the first whose step is free) and otherwise stay
  put for that tick. People never walk into the robot, each other, walls or obstacles.
- *Stepping aside* (:meth:`People.step_aside`, the robot's beeper): everyone
  within :data:`SIGNAL_RADIUS` (5 m) of the robot walks at 0.8 m/s to the side
  of their area away from the robot's line of travel (the same side for all
  the people of an area: the one farther from the robot), spaced at least
  0.65 m apart along it (when the straight way there is blocked, they try
  moving sideways only, then along the side only, then along the side away
  from the robot, to get round it), and stands there for :data:`ASIDE_TIME` (20 s)
  before milling again. The people of a crowd that ignores the beeper go on
  milling.
- People are moved at 5 Hz, every other 10 Hz control tick (one
  ``resetBasePositionAndOrientation`` per moving person), not at the 240 Hz
  physics rate: at 0.6 m/s a person moves 12 cm an update. Their tracks are
  still logged at 10 Hz. The body of a person out of the sonar's sight (and whose
  body is out of it too) is left where it stood until they come into it: no ray can
  tell, and :meth:`People.sync` moves every body when something else looks.
"""

from __future__ import annotations

import math

import numpy as np

from planning.map import rect

from .world import TICK

__all__ = ["PERSON_RADIUS", "PERSON_HEIGHT", "MARGIN", "SIGNAL_RADIUS", "ASIDE_TIME", "UPDATE_PERIOD", "People"]

PERSON_RADIUS = 0.3
PERSON_HEIGHT = 1.7
MARGIN = 0.4  # person centre to area side: radius + half wall + 0.05
SIGNAL_RADIUS = 5.0
ASIDE_TIME = 20.0
ASIDE_SPEED = 0.8
MIN_WALK = 1.0
RETRIES = 5
_PARK = -1000.0
_UPRIGHT = (0.0, 0.0, 0.0, 1.0)
_DRAWS = 256  # the people's random draws taken at once
try:  # the C function itself (np.count_nonzero is a Python wrapper)
    from numpy._core.multiarray import count_nonzero as _count
except ImportError:  # numpy < 2
    _count = np.count_nonzero
_amin = np.minimum.reduce
# constants as 0-d arrays: an array operand costs numpy less than a Python float (the same values)
_TINY = np.array(1e-12)
_ZERO = np.array(0.0)
_ARRIVED = np.array(1e-9)
#: People are moved every other control tick (5 Hz): at 0.6 m/s a person moves 12 cm an update.
UPDATE_PERIOD = 0.2


def _uniforms(rng: np.random.Generator):
    """The draws of ``rng.random()``, taken :data:`_DRAWS` at a time: the same numbers in the same
    order as one call per draw (numpy's ``uniform(a, b)`` is ``a + (b - a) * random()``)."""
    while True:
        yield from rng.random(_DRAWS).tolist()


class People:
    """Every person of a simulation, as arrays; bodies are created when a crowd starts.

    Positions are held as complex numbers ``x + 1j * y`` (one array operation per
    distance instead of three): the update loop runs at 10 Hz for every person.
    """

    def __init__(self, world, rng: np.random.Generator):
        self.world = world
        self._reset_pose = world.client.resetBasePositionAndOrientation  # through the world's client
        self.rng = rng
        self._u = _uniforms(rng).__next__  # every draw of ``rng`` goes through it, in order
        self.ids: list[int] = []  # body ids
        self.z = np.zeros(0, dtype=complex)
        self.target = np.zeros(0, dtype=complex)
        self.speed = np.zeros(0)
        self.active = np.zeros(0, dtype=bool)
        self.area = np.zeros((0, 4))  # rect the person mills in (already shrunk by MARGIN)
        self.aside_until = np.zeros(0)
        self._aside_max = -math.inf  # no one stands aside after this time
        self.aside_axis = np.zeros(0, dtype=int)
        self.ends = np.zeros(0)
        self.starts = np.zeros(0)
        self.deaf = np.zeros(0, dtype=bool)  # the crowd ignores the beeper
        self._act = np.zeros(0, dtype=int)
        self._next_end = math.inf
        self._pos = np.zeros((0, 2))
        self._log: list = []  # (t, active indices, positions) per tick, for the tracks
        self._last = np.zeros(0, dtype=complex)
        self._limits_for, self._limits_arr, self._limit_robot = None, None, math.inf
        self._walk_for, self._walk_len = None, None
        self._act_list: list[int] = []
        #: where each person's pybullet body stands (x + 1j * y); it lags behind ``z`` while the
        #: person is out of the sonar's sight (see :meth:`update`), :meth:`sync` catches up
        self.body: list[complex] = []
        self._body_z = np.zeros(0, dtype=complex)  # the same, as an array
        self._robot_z = np.zeros(1, dtype=complex)  # where the robot is, at an update
        self._bodies_from = None  # (a point, the nearest body's distance from it) while no body moves
        self._behind: set[int] = set()  # the people whose body lags

    @property
    def count(self) -> int:
        """How many people are about."""
        return int(self._act.size)

    @property
    def active_ids(self) -> list[int]:
        """The indices of the people about (into ``ids``, ``z``, ...), in the order of :meth:`positions`."""
        return list(self._act_list)

    def clearance(self, x: float, y: float) -> float:
        """The distance from the point to the nearest person's disc (``inf`` when nobody is about)."""
        if not self._act.size:
            return math.inf
        return float(np.abs(self.z[self._act] - complex(x, y)).min()) - PERSON_RADIUS

    def positions(self) -> np.ndarray:
        """The active people's positions, (n, 2) (do not modify)."""
        if self._pos is None:
            z = self.z[self._act]
            self._pos = np.column_stack((z.real, z.imag)) if z.size else np.zeros((0, 2))
        return self._pos

    @property
    def tracks(self) -> dict[int, list]:
        """Person id -> [(t, x, y), ...] at 10 Hz while the person is about."""
        out: dict[int, list] = {}
        for t, act, z in self._log:
            for i, p in zip(act.tolist(), z.tolist()):
                out.setdefault(i, []).append((t, p.real, p.imag))
        return out

    def snapshots(self):
        """``(t, positions)`` at 10 Hz while anyone is about, positions a complex array (do not modify)."""
        return [(t, z) for t, _, z in self._log]

    def _refresh(self):
        self._act = np.flatnonzero(self.active)
        self._act_list = self._act.tolist()
        self._next_end = float(self.ends[self._act].min()) if self._act.size else math.inf
        self._cache_pos()

    def _cache_pos(self):
        self._pos = None  # computed when asked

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
        """Start a crowd; returns how many people could be placed (at most 200 tries each)."""
        x0, y0, x1, y1 = rect(m.graph.nodes[crowd.node])
        area = (x0 + MARGIN, y0 + MARGIN, x1 - MARGIN, y1 - MARGIN)
        placed = []
        others = [tuple(p) for p in self.positions()]
        for _ in range(crowd.people):
            for _try in range(200):
                # rng.uniform(a, b) is a + (b - a) * (a draw in [0, 1)), the same numbers
                p = (area[0] + (area[2] - area[0]) * self._u(), area[1] + (area[3] - area[1]) * self._u())
                if self._free(p, robot, obstacles, others + placed):
                    placed.append(p)
                    break
        for p in placed:
            self.ids.append(self.world.add_cylinder(p[0], p[1], radius=PERSON_RADIUS, height=PERSON_HEIGHT))
        n = len(placed)
        if n:
            self.z = np.concatenate([self.z, [complex(x, y) for x, y in placed]])
            self.body.extend(self.z[-n:].tolist())
            self._body_z = np.array(self.body)
            self._bodies_from = None
            tg = [self._random_point(area) for _ in range(n)]
            self.target = np.concatenate([self.target, tg])
            self.speed = np.concatenate([self.speed, [0.3 + (0.6 - 0.3) * self._u() for _ in range(n)]])
            self.active = np.concatenate([self.active, np.ones(n, dtype=bool)])
            self.area = np.vstack([self.area, np.tile(area, (n, 1))])
            self.aside_until = np.concatenate([self.aside_until, np.full(n, -1.0)])
            self.aside_axis = np.concatenate([self.aside_axis, np.zeros(n, dtype=int)])
            self.ends = np.concatenate([self.ends, np.full(n, t + crowd.duration)])
            self.starts = np.concatenate([self.starts, np.full(n, t)])
            self.deaf = np.concatenate([self.deaf, np.full(n, bool(crowd.ignores_beeper))])
            self._refresh()
            self._last = self.z[self._act].copy()
            first = len(self.ids) - n
            self._log.append((round(t, 6), np.arange(first, first + n), self.z[first:].copy()))
        return n

    def _random_point(self, a, near: complex | None = None) -> complex:
        """A random point of the area; at least MIN_WALK from ``near`` if that takes few draws."""
        u = self._u
        draws = [(u(), u()) for _ in range(4)]  # always four: the stream stays the same
        x0, y0, x1, y1 = a
        for ux, uy in draws:
            z = complex(x0 + (x1 - x0) * ux, y0 + (y1 - y0) * uy)
            if near is None or abs(z - near) >= MIN_WALK:
                break
        return z

    def hold(self, t: float) -> None:
        """A control tick without a people update: log them where they stand."""
        if self._act.size:
            self._log.append((round(t + TICK, 6), self._act, self._last))

    def update(
        self, t: float, robot, obstacle_array: np.ndarray, dt: float = UPDATE_PERIOD, *, sight: float | None = None
    ) -> None:
        """Move everyone by ``dt`` seconds of walking. ``robot`` is (x, y, radius).

        ``sight``: how far from the robot's centre a body may meet a ray of the sonar before
        the next update (None: everywhere). The body of a person who stays farther than that,
        and whose body does too, is left where it was; :meth:`sync` moves it."""
        if self._act.size == 0:
            return
        if t + 1e-9 >= self._next_end:
            for i in np.flatnonzero(self.active & (self.ends <= t + 1e-9)):
                self.active[i] = False
                self._reset_pose(self.ids[i], (_PARK - 10 * i, _PARK, -5.0), (0, 0, 0, 1))
                self.body[i] = self._body_z[i] = complex(_PARK - 10 * i, _PARK)  # parked: out of every ray's way
                self._bodies_from = None
                self._behind.discard(int(i))
            self._refresh()
            self._last = self.z[self._act].copy()
            if self._act.size == 0:
                return
        act = self._act
        n = act.size
        everyone = n == self.z.size  # the common case: plain views instead of gathered copies
        pos = self.z if everyone else self.z[act]  # never written in place (see below)
        tgt = self.target if everyone else self.target[act]
        any_aside = t < self._aside_max
        if any_aside:
            aside = (self.aside_until if everyone else self.aside_until[act]) > t
            any_aside = bool(_count(aside))
        reach = self._walk(dt)  # speed * dt
        if not everyone:
            reach = reach[act]
        if any_aside:
            reach = np.where(aside, ASIDE_SPEED * dt, reach)
        d = tgt - pos
        dist = np.abs(d)
        step = np.minimum(reach, dist)
        prop = pos + d * (step / np.maximum(dist, _TINY))
        # collisions with the others (their current and proposed places) and the robot, in one
        # (n, 2n + 1) matrix of distances less the least allowed (a - b >= 0 exactly when a >= b;
        # a person's own places are allowed at any distance: their limit is -inf)
        rx, ry, rr = robot
        rz = complex(rx, ry)
        robot_z = self._robot_z
        robot_z[0] = rz
        others = np.concatenate((pos, prop, robot_z))
        gap = np.abs(prop[:, None] - others)
        gap -= self._limits(n, rr)
        ok = _amin(gap, axis=1) >= _ZERO
        if len(obstacle_array):
            b = obstacle_array
            px, py = prop.real[:, None], prop.imag[:, None]
            dx = np.maximum(np.maximum(b[None, :, 0] - px, px - b[None, :, 2]), 0.0)
            dy = np.maximum(np.maximum(b[None, :, 1] - py, py - b[None, :, 3]), 0.0)
            ok &= (dx * dx + dy * dy).min(axis=1) >= (PERSON_RADIUS + 0.02) ** 2
        # new targets for the millers who arrived; the blocked ones try up to three other
        # directions at once (so that a crowd keeps milling instead of jamming)
        free = _count(ok) == n
        if free:
            new = prop
            redo = dist <= step + _ARRIVED
        else:
            new = np.where(ok, prop, pos)
            redo = ~ok | (dist <= step + _ARRIVED)
        if any_aside:
            redo &= ~aside
        actl = self._act_list
        for j in redo.nonzero()[0].tolist():
            i = actl[j]
            a = self.area[i]
            for _try in range(RETRIES if not ok[j] else 1):
                if ok[j]:
                    tz = self._random_point(a, pos[j])
                else:  # blocked: a random direction, walked up to 1.5 m (inside the area)
                    ang = -math.pi + (math.pi - -math.pi) * self._u()  # rng.uniform(-pi, pi)
                    tz = pos[j] + 1.5 * complex(math.cos(ang), math.sin(ang))
                    tz = complex(min(max(tz.real, a[0]), a[2]), min(max(tz.imag, a[1]), a[3]))
                self.target[i] = tz
                if ok[j]:
                    break
                q = self._step_towards(pos[j], tz, self.speed[i] * dt)
                if self._free_move(j, q, new, robot, obstacle_array):
                    new[j] = q
                    ok[j] = True
                    break
        if any_aside:
            # the blocked ones stepping aside try moving along one axis only (sideways, then along)
            length = ASIDE_SPEED * dt
            for j in (aside & ~ok).nonzero()[0].tolist():
                i = act[j]
                cur, tg = pos[j], self.target[i]
                side = self.aside_axis[i]
                # sideways, then along the side, then along the side away from the robot
                away = (cur.imag - robot[1]) if side == 0 else (cur.real - robot[0])
                moves = (
                    (side, (tg.real - cur.real) if side == 0 else (tg.imag - cur.imag)),
                    (1 - side, (tg.imag - cur.imag) if side == 0 else (tg.real - cur.real)),
                    (1 - side, math.copysign(length, away)),
                )
                for axis, delta in moves:
                    if abs(delta) < 1e-9:
                        continue
                    delta = max(-length, min(length, delta))
                    q = cur + (delta if axis == 0 else 1j * delta)
                    if self._free_move(j, q, new, robot, obstacle_array):
                        new[j] = q
                        ok[j] = True
                        break
        if everyone:
            self.z = new  # a new array: the logged ones are never modified
        else:
            z = self.z.copy()
            z[act] = new
            self.z = z
        self._pos = None
        self._last = new
        self._log.append((round(t + TICK, 6), act, new))
        behind = self._behind
        if (
            free and sight is not None
            and _amin(gap[:, -1]) >= sight - self._limit_robot + 1e-6
            and self._bodies_beyond(rz, sight)
        ):
            # everyone walked (to ``prop``) out of sight, where every body stands too: no ray
            # can tell, the bodies may lag (|prop - robot| less its limit is the last column of
            # ``gap``; the margin covers the rounding of that difference)
            if len(behind) < n:  # (it only ever holds active people)
                behind.update(actl)
            return
        reset = self._reset_pose
        ids, body, body_z = self.ids, self.body, self._body_z
        h = PERSON_HEIGHT / 2
        for i, q, p in zip(actl, new.tolist(), pos.tolist()):
            if q != p:
                # out of sight, where the body stands too: no ray can tell, the body may lag
                if sight is not None and abs(q - rz) >= sight and abs(body[i] - rz) >= sight:
                    behind.add(i)
                    continue
                reset(ids[i], (q.real, q.imag, h), _UPRIGHT)
                body[i] = body_z[i] = q
                behind.discard(i)
                self._bodies_from = None

    def _bodies_beyond(self, rz: complex, sight: float) -> bool:
        """Whether every body stands at least ``sight`` from ``rz``: known without looking while
        the robot is nearer the point where the nearest body was last measured than that
        body's distance less ``sight`` (no body has moved since: each move forgets it)."""
        known = self._bodies_from
        if known is not None and known[1] - abs(rz - known[0]) >= sight + 1e-9:
            return True
        nearest = float(_amin(np.abs(self._body_z - self._robot_z)))
        if nearest < sight:
            return False
        self._bodies_from = (rz, nearest)
        return True

    def _limits(self, n, rr):
        """The (n, 2n + 1) least distances from each person's proposed place to the others'
        places, current and proposed, and to the robot (radius ``rr``): -inf to their own."""
        if self._limits_for != (n, rr):
            lim = np.full((n, 2 * n + 1), 2 * PERSON_RADIUS + 0.02)
            r = np.arange(n)
            lim[r, r] = lim[r, r + n] = -math.inf
            self._limit_robot = lim[:, -1] = PERSON_RADIUS + rr + 0.05
            self._limits_for, self._limits_arr = (n, rr), lim
        return self._limits_arr

    def sync(self) -> None:
        """Move every body that lags behind its person (see :meth:`update`) to where they are."""
        if not self._behind:
            return
        h = PERSON_HEIGHT / 2
        for i in sorted(self._behind):
            q = complex(self.z[i])
            self._reset_pose(self.ids[i], (q.real, q.imag, h), _UPRIGHT)
            self.body[i] = self._body_z[i] = q
        self._behind.clear()
        self._bodies_from = None

    def _walk(self, dt):
        """How far each person walks in ``dt`` at their milling speed (``speed * dt``, kept)."""
        key = self._walk_for
        if key is None or key[0] != dt or key[1] is not self.speed:
            self._walk_for, self._walk_len = (dt, self.speed), self.speed * dt
        return self._walk_len

    @staticmethod
    def _step_towards(p: complex, tgt: complex, length: float) -> complex:
        d = tgt - p
        a = abs(d)
        if a <= length or a < 1e-9:
            return tgt
        return p + d * (length / a)

    @staticmethod
    def _free_move(j, q: complex, placed: np.ndarray, robot, obstacle_array) -> bool:
        """Whether person ``j`` may stand at ``q`` given the others' places ``placed``."""
        d = np.abs(placed - q)
        d[j] = np.inf
        if d.min() < 2 * PERSON_RADIUS + 0.02:
            return False
        if abs(q - complex(robot[0], robot[1])) < PERSON_RADIUS + robot[2] + 0.05:
            return False
        for b in obstacle_array:
            dx = max(b[0] - q.real, 0.0, q.real - b[2])
            dy = max(b[1] - q.imag, 0.0, q.imag - b[3])
            if math.hypot(dx, dy) < PERSON_RADIUS + 0.02:
                return False
        return True

    def step_aside(self, t: float, robot_xy, direction) -> int:
        """The beeper: people within SIGNAL_RADIUS go to the side of their area away from the robot's line.

        ``direction`` is the robot's direction of travel (unit vector). Returns how many people react.
        """
        act = self._act
        if act.size == 0:
            return 0
        rx, ry = robot_xy
        rz = complex(rx, ry)
        near = [int(i) for i in act if abs(self.z[i] - rz) <= SIGNAL_RADIUS and not self.deaf[i]]
        by_area: dict[tuple, list] = {}
        for i in near:
            by_area.setdefault(tuple(self.area[i]), []).append(i)
        ux, uy = direction
        for a, members in by_area.items():
            x0, y0, x1, y1 = a
            if abs(uy) >= abs(ux):  # travelling north/south: step to the west or east side
                side_axis = 0
                lo, hi, robot_c = x0, x1, rx
                along_lo, along_hi = y0, y1
            else:
                side_axis = 1
                lo, hi, robot_c = y0, y1, ry
                along_lo, along_hi = x0, x1
            side = lo if abs(robot_c - lo) > abs(robot_c - hi) else hi
            along = (lambda i: self.z[i].imag) if side_axis == 0 else (lambda i: self.z[i].real)
            members.sort(key=along)
            last = -math.inf
            for i in members:
                al = min(max(along(i), last + 2 * PERSON_RADIUS + 0.05, along_lo), along_hi)
                last = al
                self.target[i] = complex(side, al) if side_axis == 0 else complex(al, side)
                self.aside_until[i] = t + ASIDE_TIME
                self._aside_max = max(self._aside_max, t + ASIDE_TIME)
                self.aside_axis[i] = side_axis
        return len(near)

"""The simulation: world, robot, sonar, people and the navigation shell behind the interface.

The loop
--------
Time advances in control ticks of 0.1 s (10 Hz). A tick: fire the events that
are due (so events take effect at a 0.1 s resolution); move the people (every
other tick, 5 Hz); take a sonar reading (one ``rayTestBatch`` of 80 rays); let
the controller choose wheel speeds (if navigating); move the robot along the 24
physics steps of the tick (1/240 s each), stopping before the first step that
would make it touch a wall, obstacle or person (the bumper); update the shell;
sample the trajectory. ``sim_time`` is the number of ticks / :data:`TICKS_PER_SECOND`, so it is exact.
Only :meth:`Simulation.wait`, :meth:`Simulation.wait_navigation` and the two
perception calls advance time; commands and queries return at once.

No physics is stepped: nothing in the world is dynamic. The walls and obstacles
are static, the robot and the people are kinematic (placed with
``resetBasePositionAndOrientation``, which ray casts see at once), and contacts
are computed analytically (below), never read from pybullet. 24
``stepSimulation`` calls a tick over that world changed nothing and cost more
than everything else at 1,000 areas (they grow with the number of wall
bodies); :attr:`Simulation.physics_steps` counts the steps taken (none). A
dynamic body added one day must step the physics in :meth:`Simulation._tick`.
Bodies created during a run (obstacles, people) get their broadphase boxes from
one collision detection pass before the next ray cast (see :mod:`navlevel.world`).

The robot model
---------------
A kinematic differential-drive base: a cylinder of radius 0.25 m whose pose is
integrated exactly (unicycle arcs) from the wheel speeds the controller sets.
Its pybullet body is in collision group 0 (neither the physics nor the sonar
rays see it: a ray starting on the robot's own surface costs 4x more) and is
written with ``resetBasePositionAndOrientation`` every tick in the GUI, and on
request (:meth:`Simulation.robot_body`) otherwise. Contacts
(the bumper) are computed on the swept poses analytically, disc against the
wall and obstacle boxes and the people's discs, which are exactly the shapes
pybullet holds (tests check the trajectory against pybullet's own
``getClosestPoints``); the 24 swept poses are only checked when the robot is
closer to something than it can travel in a tick (a free-distance bound that
shrinks with the robot's and the people's motion). Odometry integrates the
wheel speeds of every tick with 1 % Gaussian noise (``Simulation.odometry``,
computed on demand from the recorded commands); the controller itself uses the
true pose (localisation is assumed to come from the landmarks).

The shell
---------
States and failure descriptions are those of :mod:`planning.interface`.

- Position: the node whose area holds the robot's centre, with 0.1 m of
  hysteresis at area boundaries (the robot is still in an area until its centre
  is 0.1 m beyond it), so the position does not flicker on a boundary.
- History: the nodes the robot has been in since the simulation started, in
  order, without consecutive repeats.
- Success: the robot is in the last area of the path, within
  :data:`GOAL_TOLERANCE` (0.5 m) of the goal point (the area's baricenter).
- ``obstacle(From, To)``: no progress for :data:`NO_PROGRESS_TIME` (6 s), where
  progress is reaching a later area of the path or getting 0.5 m closer to the
  next passage's midpoint (or to the goal) than ever before.
- ``bumper(From, To)``: the robot touched something.
- ``emergency_stop(From, To)``: the button was pressed (see
  :class:`navlevel.events.EmergencyStop`).
- ``lost(Expected, Actual)`` (smart level only): the robot entered an area that is
  not on the path; ``Expected`` is the path's next node.
- ``From, To`` is the arc being driven: the area the robot is in (on the
  path) and the next one; in the last area, the path's last arc.

Faults (:mod:`navlevel.faults`, the ``faults`` argument): at the crosses a
navigation passes (and at its start, standing in a cross) the robot may miss
the landmark (where the path turns: straight on; where it ends: on to the
next cross; straight through: no odometry fix) or turn the wrong way; between
recognised landmarks its dead reckoning may drift. The controller, the success
test and the progress test then use the estimate (:attr:`Simulation.estimate`);
the position, the history, the bumper and the sonar the truth. Without faults
the estimate is the truth and nothing is drawn.

Smart and dumb levels (:data:`NAVLEVELS`): the dumb level does no
self-monitoring. After a missed landmark it drives straight on, through every
passage that lies on its line, until it runs out of way (a wall ahead), and
there reports ``success``; if it is stuck before that, ``obstacle`` on the arc
it is really driving.

Commands: ``start_navigation(path)`` needs the robot's node on the path and
drives from there (normally it is the first node); it replaces a navigation
under way. While the emergency button is pressed, starting or restarting fails
at once with ``emergency_stop``. ``suspend_navigation`` only applies to a
navigation under way; ``kill_navigation`` always applies (state ``idle``).

Restart: after ``suspended``, the navigation goes on where it was. After a
failure, it is retried along the remaining path from the robot's area: if the
robot is on the path, from there; after ``lost``, back through the arc it came
by to the last path node it passed, then on along the path; otherwise
``restart_navigation`` raises ``ValueError``.

Perception: :meth:`Simulation.perceive_fixed_obstacle`,
:meth:`Simulation.perceive_crowding` and :meth:`Simulation.perceive_arc` observe for :data:`OBSERVATION_WINDOW`
(1 s of simulated time, during which everything goes on as usual) and then
decide from the sonar echoes alone (see :mod:`navlevel.perception`);
``perceive_arc(a, b)`` judges the lane of one arc (:func:`navlevel.perception.arc_lane`),
with the ray geometry of the last reading for what the sonar can see (5 m
from the rim; a point is seen when the ray nearest it in bearing reaches it).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from planning.errors import NavigationStateError, NavigationValueError
from planning.interface import NAVLEVELS, AreaSpec, FailureDescription, NavState, path_to_areas
from planning.map import EPS, TopoMap, node_at, rect

from . import perception
from .controller import MAX_SPEED, Controller
from .events import SONAR_HEIGHT, Crowd, EmergencyStop, FixedObstacle, LandmarkMiss, validate_events
from .faults import Faults
from .grid import RectGrid
from .people import ASIDE_SPEED, PERSON_RADIUS, UPDATE_PERIOD, People
from .sensors import MAX_RANGE, Sonar
from .world import TICK, TICKS_PER_SECOND, TIME_STEP, World

__all__ = [
    "NAVLEVELS",
    "ROBOT_RADIUS",
    "ROBOT_HEIGHT",
    "TICK",
    "TICKS_PER_SECOND",
    "STEPS_PER_TICK",
    "GOAL_TOLERANCE",
    "NO_PROGRESS_TIME",
    "OBSERVATION_WINDOW",
    "Simulation",
]

ROBOT_RADIUS = 0.25
ROBOT_HEIGHT = 0.5
STEPS_PER_TICK = round(TICK / TIME_STEP)
GOAL_TOLERANCE = 0.5
NO_PROGRESS_TIME = 6.0
PROGRESS_STEP = 0.5
OBSERVATION_WINDOW = 1.0
HYSTERESIS = 0.1
_PEOPLE_EVERY = round(UPDATE_PERIOD / TICK)
_PEOPLE_REACH = ASIDE_SPEED * UPDATE_PERIOD + 1e-6  # how far a person may come closer in one update
_OPPOSITE = {"S": "N", "N": "S", "W": "E", "E": "W"}
_WALL_CELL = 4.0  # metres: the grid of wall boxes (the robot asks about 0.3-6 m around it)
_AREA_CELL = 8.0  # metres: the grid of the areas' rectangles


def _unicycle(x, y, th, v, w, t):
    """The pose after ``t`` s at linear speed ``v`` and turn rate ``w`` (an exact arc)."""
    if abs(w) > 1e-9:
        th2 = th + w * t
        return x + (v / w) * (math.sin(th2) - math.sin(th)), y - (v / w) * (math.cos(th2) - math.cos(th)), th2
    return x + v * t * math.cos(th), y + v * t * math.sin(th), th


@dataclass
class _Nav:
    path: list  # the commanded path (node ids), from the node the robot was in
    areas: list  # the AreaSpecs the controller drives through (the path's, or a detour's)
    goal: tuple
    idx: int = 1  # index into areas of the area to reach next (len(areas): in the last one)
    mode: str = "path"  # path | detour (smart, after a missed landmark) | straight (dumb, after one)
    expected: str = ""  # the path's next node when the robot left it (for lost)
    checked: tuple = ()  # (node, number of areas) when the shell last looked at the plan
    ref: tuple = (0.0, 0.0)  # the point progress is measured to (next passage's midpoint, or goal)
    best: tuple = (0, math.inf)
    progress_at: float = 0.0
    end: tuple | None = None  # the point the path ends at, when one was given (else the last area's centre)


def _side_of(r, seg):
    (x1, y1), (x2, y2) = seg
    x0, y0, x1r, y1r = r
    if abs(y1 - y2) < 1e-6:
        return "S" if abs(y1 - y0) < 1e-6 else "N"
    return "W" if abs(x1 - x0) < 1e-6 else "E"


class Simulation:
    """A pybullet simulation of the robot in a building, behind :class:`planning.interface.NavigationInterface`.

    Parameters
    ----------
    m : TopoMap
        The map; the world's walls are built from it.
    start : str or tuple
        The node whose baricenter the robot starts at, or a pose (x, y) or (x, y, yaw).
    seed : int
        Seeds every random choice (sonar noise, odometry, people, landmark misses).
    navlevel : str
        ``smart`` (self-monitoring, the default) or ``dumb``.
    gui : bool
        Open a pybullet window (and run in real time) instead of DIRECT mode.
    events : sequence of events
        :mod:`navlevel.events` instances, validated against the map.
    faults : Faults, optional
        The robot's own faults (:mod:`navlevel.faults`), drawn from their own seeded stream;
        None (the default) or no probability above 0: none, and nothing is drawn.

    Examples
    --------
    >>> from planning import load_map
    >>> sim = Simulation(load_map("scenarios/maps/irst.yaml"), "reception", seed=1)
    >>> sim.start_navigation(["reception", "west_s"])
    >>> str(sim.wait_navigation()), sim.query_position(), sim.query_navigation_history()
    ('success', 'west_s', ['reception', 'west_s'])
    >>> sim.close()
    """

    def __init__(
        self,
        m: TopoMap,
        start="reception",
        *,
        seed: int = 0,
        navlevel: str = "smart",
        gui: bool = False,
        events: Sequence = (),
        realtime: bool | None = None,
        faults: Faults | None = None,
    ):
        if navlevel not in NAVLEVELS:
            raise NavigationValueError(f"unknown navigation level {navlevel!r} (known: {', '.join(NAVLEVELS)})")
        self.map = m
        self.navlevel = navlevel
        self._monitors = NAVLEVELS[navlevel]["monitors"]
        self.seed = seed
        events = validate_events(m, list(events))
        if isinstance(start, str):
            attrs = m.check_node(start)
            x, y, yaw = attrs["x"], attrs["y"], math.pi / 2
        else:
            if len(start) not in (2, 3):
                raise NavigationValueError(f"start must be a node id or (x, y[, yaw]), not {start!r}")
            x, y = float(start[0]), float(start[1])
            yaw = float(start[2]) if len(start) == 3 else math.pi / 2
            if node_at(m, x, y) is None:
                raise NavigationValueError(f"start point ({x:g}, {y:g}) is in no area of map {m.name}")
        streams = np.random.SeedSequence(seed).spawn(5)  # the first four as with spawn(4): same streams
        self._rng_sonar, self._rng_people, self._rng_landmark, self._rng_odo, self._rng_fault = (
            np.random.default_rng(s) for s in streams
        )
        if faults is not None and not isinstance(faults, Faults):
            raise NavigationValueError(f"faults must be a navlevel.faults.Faults, not {faults!r}")
        #: the robot's own faults (None: none, and nothing is drawn for them)
        self.faults = faults if faults is not None and faults.any else None
        self._err = (0.0, 0.0)  # dead-reckoning error: the estimate less the true position
        self._drift = None  # (dx, dy) of error per metre driven on a drifting leg, else None
        self.world = World(m, gui=gui)
        self.gui = gui
        self.realtime = gui if realtime is None else realtime
        client = self.world.client
        # every pybullet call goes through the world's client (bound once: the loop runs at 10 Hz)
        self._reset_pose = client.resetBasePositionAndOrientation
        self._quaternion = client.getQuaternionFromEuler
        self._walls = self.world.wall_array
        # the per-tick geometry only looks at the walls and areas near the robot (exact: see grid.py)
        self._wall_grid = RectGrid(self._walls, cell=_WALL_CELL)
        self._area_ids = list(m.graph.nodes)
        self._area_grid = RectGrid([rect(a) for _, a in m.graph.nodes(data=True)], cell=_AREA_CELL, grow=EPS)
        self._obstacles: list[dict] = []
        self._obstacle_array = np.zeros((0, 4))
        self.robot_id = self.world.add_cylinder(x, y, radius=ROBOT_RADIUS, height=ROBOT_HEIGHT, color=(0.9, 0.6, 0.1, 1))
        # Collision group 0: neither the physics nor the sonar rays see the robot's own body (a ray
        # test starting on the robot's surface costs 4x more); getClosestPoints still works on it.
        self.world.client.setCollisionFilterGroupMask(self.robot_id, -1, 0, 0)
        if self._clearance(x, y) < ROBOT_RADIUS:
            self.world.close()
            raise NavigationValueError(f"start pose ({x:g}, {y:g}) is inside a wall (the robot's radius is {ROBOT_RADIUS} m)")
        self.sonar = Sonar(self.world.client, ROBOT_RADIUS, self._rng_sonar)
        self.controller = Controller(ROBOT_RADIUS)
        # the controller is given every ray, a missed one at MAX_RANGE + rim: beyond its reach
        assert self.controller.reach < MAX_RANGE + ROBOT_RADIUS
        self.people = People(self.world, self._rng_people)
        # how far from the robot a person's body may meet a ray before the people's next update:
        # the rays' reach, a person's radius and the robot's travel until then (the people out
        # of it are moved in pybullet when they come into it; in the GUI, always)
        self._sight = None if gui else (
            ROBOT_RADIUS + MAX_RANGE + PERSON_RADIUS + _PEOPLE_EVERY * MAX_SPEED * TICK + 0.05
        )
        self._x, self._y, self._yaw = x, y, yaw
        # distances the robot can surely travel before it touches a wall or obstacle, and a person
        # (each shrinks by what the robot moves; the second also by how far a person may come
        # closer at each of their updates): the exact check of a tick's 24 steps is only needed
        # when one runs out (see _move)
        self._free_static = 0.0
        self._free_people = 0.0
        self._odometry = (x, y, yaw)
        self._commands: list = []  # (v, w, steps) of every tick the robot moved, for the odometry
        self._odo_done = 0
        self.distance = 0.0
        self._ticks = 0
        #: pybullet physics steps taken: none, nothing in the world is dynamic (see the module doc)
        self.physics_steps = 0
        self._k = np.arange(1, STEPS_PER_TICK + 1) * TIME_STEP
        self._timed = sorted(
            (e for e in events if not isinstance(e, LandmarkMiss)), key=lambda e: e.at
        )
        self._pending_obstacles: list[FixedObstacle] = []
        self._misses = {e.node: [e, 0] for e in events if isinstance(e, LandmarkMiss)}
        self._estops: list[tuple[float, float]] = []
        self._state = NavState.IDLE
        self._failure: FailureDescription | None = None
        self._nav: _Nav | None = None
        self._failures: list[dict] = []
        #: every fault drawn (:mod:`navlevel.faults`), in order: {"kind", "node", "at"} (+ "rate" for drift)
        self._fault_log: list[dict] = []
        self._node = node_at(m, x, y)
        self._node_box = None  # (node, its rectangle grown by the hysteresis)
        self._history = [self._node]
        self._aim = (x, y + 1.0)
        self.trajectory: list[tuple[float, float, float, float]] = [(0.0, x, y, yaw)]
        self._place_robot()
        if self.faults is not None:
            self._fix()
        self._fire_events(0.0)

    # -- geometry -----------------------------------------------------------------
    def _clearance(self, x, y):
        """The distance from the point to the nearest wall, obstacle or person (their discs)."""
        d = self._static_clearance(x, y)
        if hasattr(self, "people"):
            d = min(d, self._people_clearance(x, y))
        return d

    def _static_clearance(self, x, y):
        """The distance from the point to the nearest wall or obstacle."""
        d = self._wall_grid.nearest_distance(x, y)
        b = self._obstacle_array
        if len(b):
            dx = np.maximum(np.maximum(b[:, 0] - x, x - b[:, 2]), 0.0)
            dy = np.maximum(np.maximum(b[:, 1] - y, y - b[:, 3]), 0.0)
            d = min(d, float(np.sqrt((dx * dx + dy * dy).min())))
        return d

    def _people_clearance(self, x, y):
        """The distance from the point to the nearest person's disc (``inf`` when nobody is about)."""
        if not self.people.count:
            return math.inf
        return self.people.clearance(x, y)

    @property
    def client_id(self) -> int:
        """The pybullet physics client id of this simulation (for ground-truth checks), with
        every body where it is: the bodies of people out of the sonar's sight lag behind them
        between ticks (no ray can tell), so ask again after time has passed."""
        self.people.sync()
        return self.world.client_id

    def body_ids(self) -> dict[str, list[int]]:
        """The pybullet body ids of the walls, obstacles and people (ground truth for tests and
        benchmarks; the navigation level itself never looks at them), every body where it is."""
        self.people.sync()
        return {
            "walls": list(self.world.wall_ids),
            "obstacles": [o["id"] for o in self._obstacles],
            "people": list(self.people.ids),
        }

    def robot_body(self) -> int:
        """The robot's pybullet body id, placed at the current pose (outside the GUI it is only
        moved when asked, since nothing in the simulation looks at it)."""
        self._place_robot()
        return self.robot_id

    def _place_robot(self):
        q = self._quaternion((0, 0, self._yaw))
        self._reset_pose(self.robot_id, (self._x, self._y, ROBOT_HEIGHT / 2), q)

    # -- events -----------------------------------------------------------------
    def _estop_pressed(self, t=None) -> bool:
        t = self.sim_time if t is None else t
        return any(a <= t + 1e-9 < a + d for a, d in self._estops)

    def _fire_events(self, t):
        while self._timed and self._timed[0].at <= t + 1e-9:
            ev = self._timed.pop(0)
            if isinstance(ev, FixedObstacle):
                self._pending_obstacles.append(ev)
            elif isinstance(ev, Crowd):
                self.people.spawn(self.map, ev, t, (self._x, self._y, ROBOT_RADIUS), list(map(tuple, self._obstacle_array)))
                self._free_people = 0.0
            elif isinstance(ev, EmergencyStop):
                self._estops.append((ev.at, ev.duration))
                if self._state is NavState.NAVIGATING:
                    self._fail("emergency_stop", *self._arc())
        if self._pending_obstacles:
            still = []
            for ev in self._pending_obstacles:
                box = self.obstacle_box(ev)
                if self._box_free(box):
                    self._add_obstacle(box, ev, t)
                else:
                    still.append(ev)
            self._pending_obstacles = still

    def obstacle_box(self, ev: FixedObstacle) -> tuple[float, float, float, float]:
        """Where a :class:`FixedObstacle` stands: (xmin, ymin, xmax, ymax)."""
        m = self.map
        if ev.point is not None:
            px, py = ev.point
            axis = None
        else:
            a, b = ev.arc
            na, nb = m.graph.nodes[a], m.graph.nodes[b]
            px = na["x"] + ev.where * (nb["x"] - na["x"])
            py = na["y"] + ev.where * (nb["y"] - na["y"])
            (x1, y1), (x2, y2) = m.graph.edges[a, b]["passage"]
            axis = "y" if abs(y1 - y2) < 1e-6 else "x"  # the arc's direction: the passage's normal
        node = self._node_at(px, py)
        r = rect(m.graph.nodes[node])
        if ev.size is not None:
            dx, dy = ev.size
            box = (px - dx / 2, py - dy / 2, px + dx / 2, py + dy / 2)
        elif axis == "y" or (axis is None and (r[2] - r[0]) <= (r[3] - r[1])):
            box = (r[0], max(r[1], py - 0.2), r[2], min(r[3], py + 0.2))
        else:
            box = (max(r[0], px - 0.2), r[1], min(r[2], px + 0.2), r[3])
        return tuple(float(v) for v in box)

    def _box_free(self, box):
        x0, y0, x1, y1 = box
        dx = max(x0 - self._x, 0.0, self._x - x1)
        dy = max(y0 - self._y, 0.0, self._y - y1)
        if math.hypot(dx, dy) < ROBOT_RADIUS + 0.02:
            return False
        for px, py in self.people.positions():
            dx = max(x0 - px, 0.0, px - x1)
            dy = max(y0 - py, 0.0, py - y1)
            if math.hypot(dx, dy) < PERSON_RADIUS + 0.02:
                return False
        return True

    def _add_obstacle(self, box, ev, t):
        bid = self.world.add_box(box, height=ev.height)
        self._obstacles.append({"rect": box, "at": t, "height": ev.height, "id": bid})
        self._obstacle_array = np.array([o["rect"] for o in self._obstacles], dtype=float)
        self._free_static = 0.0

    # -- the loop ---------------------------------------------------------------
    @property
    def sim_time(self) -> float:
        """Simulated seconds since the start."""
        return self._ticks / TICKS_PER_SECOND

    def _tick(self, observe: list | None = None):
        t0 = _time.perf_counter() if self.realtime else 0.0
        t = self._ticks / TICKS_PER_SECOND
        if self._timed or self._pending_obstacles:
            self._fire_events(t)
        if self._ticks % _PEOPLE_EVERY == 0:
            self.people.update(t, (self._x, self._y, ROBOT_RADIUS), self._obstacle_array, sight=self._sight)
            self._free_people -= _PEOPLE_REACH
        else:
            self.people.hold(t)
        if self.world.stale:  # an obstacle or people appeared
            self.world.refresh()
        self.sonar.read(self._x, self._y, self._yaw)
        if observe is not None:
            observe.append((self.sonar.points(), (self._x, self._y, self._yaw)))
        v = w = 0.0
        nav = self._nav
        if self._state is NavState.NAVIGATING:
            final = nav.idx >= len(nav.areas)
            target = None if final else nav.areas[nav.idx]
            ex, ey = self._err  # the controller steers by the estimate (the truth without faults)
            self._aim = aim = self.controller.aim(self._x + ex, self._y + ey, target, nav.goal)
            sonar = self.sonar
            v, w = self.controller.command(
                self._x + ex, self._y + ey, self._yaw, aim, sonar.unit_dirs, sonar.centre_distances(),
                final=final, bearings=sonar.angles,
            )
        if self._drift is not None:
            x0, y0 = self._x, self._y
            bumped = self._move(v, w) if (v or w) else False
            moved = math.hypot(self._x - x0, self._y - y0)
            self._err = (self._err[0] + moved * self._drift[0], self._err[1] + moved * self._drift[1])
        else:
            bumped = self._move(v, w) if (v or w) else False
        self._ticks += 1
        self.trajectory.append((self._ticks / TICKS_PER_SECOND, self._x, self._y, self._yaw))
        self._update_node()
        if self._state is NavState.NAVIGATING:
            if bumped:
                self._fail("bumper", *self._arc())
            else:
                self._shell()
        if self.realtime:
            left = TICK - (_time.perf_counter() - t0)
            if left > 0:
                _time.sleep(left)

    def _move(self, v, w) -> bool:
        """Move the robot along this tick's 24 steps; True if it had to stop on a contact."""
        x0, y0, th0 = self._x, self._y, self._yaw
        k = self._k
        travel = abs(v) * TICK
        last = k.size - 1
        bumped = False
        # the exact check of the 24 steps is only needed when a free distance runs out (both
        # ways give the same pose when nothing is touched: the same formula, step 24 of 24)
        if v:
            if self._free_static < travel:
                self._free_static = self._static_clearance(x0, y0) - ROBOT_RADIUS
            if self._free_people < travel:
                self._free_people = self._people_clearance(x0, y0) - ROBOT_RADIUS
        if not v or (self._free_static >= travel and self._free_people >= travel):
            # the whole tick is free: its end pose only
            x, y, yaw = _unicycle(x0, y0, th0, v, w, TICK)
            return self._commit(x0, y0, x, y, yaw, v, w, last)
        if abs(w) > 1e-9:
            th = th0 + w * k
            xs = x0 + (v / w) * (np.sin(th) - math.sin(th0))
            ys = y0 - (v / w) * (np.cos(th) - math.cos(th0))
        else:
            th = np.full(k.size, th0)
            xs = x0 + v * math.cos(th0) * k
            ys = y0 + v * math.sin(th0) * k
        # the boxes the robot's disc may touch this tick: within its travel plus its radius
        reach = travel + ROBOT_RADIUS + 0.01
        b = self._wall_grid.boxes_near(x0 - reach, y0 - reach, x0 + reach, y0 + reach)
        if len(self._obstacle_array):
            b = np.vstack([b, self._obstacle_array])
        dx = np.maximum(np.maximum(b[None, :, 0] - xs[:, None], xs[:, None] - b[None, :, 2]), 0.0)
        dy = np.maximum(np.maximum(b[None, :, 1] - ys[:, None], ys[:, None] - b[None, :, 3]), 0.0)
        d2 = (dx * dx + dy * dy).min(axis=1)
        hit = d2 < ROBOT_RADIUS * ROBOT_RADIUS
        pp = self.people.positions()
        if len(pp):
            dp = np.hypot(xs[:, None] - pp[None, :, 0], ys[:, None] - pp[None, :, 1]).min(axis=1)
            hit |= dp < ROBOT_RADIUS + PERSON_RADIUS
        if hit.any():
            bumped = True
            last = int(np.argmax(hit)) - 1
        if last >= 0:
            x, y, yaw = float(xs[last]), float(ys[last]), float(th[last])
        else:  # not even the first step is free
            x, y, yaw = x0, y0, th0
        return self._commit(x0, y0, x, y, yaw, v, w, last, bumped)

    def _commit(self, x0, y0, x, y, yaw, v, w, last, bumped=False) -> bool:
        moved = math.hypot(x - x0, y - y0)
        self.distance += moved
        self._free_static -= moved
        self._free_people -= moved
        self._commands.append((v, w, last + 1))
        self._x, self._y = x, y
        self._yaw = (yaw + math.pi) % (2 * math.pi) - math.pi
        if self.gui:
            self._place_robot()
        return bumped

    # -- the shell --------------------------------------------------------------
    def _update_node(self):
        cur = self._node
        box = self._node_box
        if box is None or box[0] != cur:
            x0, y0, x1, y1 = rect(self.map.graph.nodes[cur])
            h = HYSTERESIS
            box = self._node_box = (cur, x0 - h, y0 - h, x1 + h, y1 + h)
        if box[1] <= self._x <= box[3] and box[2] <= self._y <= box[4]:
            return cur
        new = self._node_at(self._x, self._y)
        if new is not None and new != cur:
            self._node = new
            self._history.append(new)
        return self._node

    def _node_at(self, x, y):
        """:func:`planning.map.node_at` over the areas near the point only (the same answer)."""
        best, best_area = None, math.inf
        ids, rects = self._area_ids, self._area_grid.rects
        for i in self._area_grid.near(x, y, x, y).tolist():
            x0, y0, x1, y1 = rects[i].tolist()
            if x0 - EPS <= x <= x1 + EPS and y0 - EPS <= y <= y1 + EPS:
                area = (x1 - x0) * (y1 - y0)
                nid = ids[i]
                if area < best_area or (area == best_area and nid < best):
                    best, best_area = nid, area
        return best

    def _walls_near(self, scans) -> np.ndarray:
        """The wall boxes that may explain an echo of the scans (within the perception's tolerance)."""
        pts = [p for p, _ in scans if len(p)]
        if not pts:
            return self._walls[:0]
        p = np.vstack(pts)
        g = perception.WALL_TOLERANCE + 0.01
        lo, hi = p.min(axis=0), p.max(axis=0)
        return self._wall_grid.boxes_near(lo[0] - g, lo[1] - g, hi[0] + g, hi[1] + g)

    def _arc(self) -> tuple[str, str]:
        nav = self._nav
        if nav is None:
            return (self._node, self._node)
        areas = nav.areas
        if len(areas) == 1:
            return (areas[0].node, areas[0].node)
        i = min(max(nav.idx, 1), len(areas) - 1)
        return (areas[i - 1].node, areas[i].node)

    def _fail(self, kind, a, b):
        self._state = NavState.FAILURE
        self._failure = FailureDescription(kind, a, b)
        self._failures.append(
            {"kind": kind, "at": self.sim_time, "x": self._x, "y": self._y, "arc": [a, b]}
        )
        self.controller.reset()

    def _shell(self):
        nav = self._nav
        cur = self._node
        if nav.checked != (cur, len(nav.areas)):  # the robot changed area (or the plan changed)
            nav.checked = (cur, len(nav.areas))
            if self._monitors and cur not in nav.path:
                expected = nav.path[min(nav.idx, len(nav.path) - 1)] if nav.mode == "path" else nav.expected
                self._fail("lost", expected, cur)
                return
            nodes = [a.node for a in nav.areas]
            # the first place of this area from the one being left on: a walk may pass an area twice
            later = [i for i in range(max(nav.idx - 1, 0), len(nodes)) if nodes[i] == cur]
            if later:
                k = later[0]
                if k + 1 > nav.idx:
                    nav.idx = k + 1
                    self.controller.through = False
                    if nav.mode == "path":
                        self._landmark(k)
            final = nav.idx >= len(nav.areas)
            nav.ref = nav.goal if final else nav.areas[nav.idx].entry_midpoint
        ex, ey = self._err  # arrival and progress as the robot estimates them (the truth without faults)
        # success
        if nav.idx >= len(nav.areas):
            if math.hypot(self._x + ex - nav.goal[0], self._y + ey - nav.goal[1]) <= GOAL_TOLERANCE:
                self._state = NavState.SUCCESS
                self.controller.reset()
                return
        # progress
        ref = nav.ref
        d = math.hypot(self._x + ex - ref[0], self._y + ey - ref[1])
        bi, bd = nav.best
        t = self.sim_time
        if nav.idx > bi or (nav.idx == bi and d < bd - PROGRESS_STEP):
            nav.best = (nav.idx, d)
            nav.progress_at = t
        elif t - nav.progress_at >= NO_PROGRESS_TIME:
            self._fail("obstacle", *self._arc())

    def _landmark(self, k):
        """The robot has just entered areas[k]: at a cross, maybe miss its landmark (the scenario's
        faults, then its landmark_miss events, which only act where the path turns)."""
        nav = self._nav
        areas = nav.areas
        spec = areas[k]
        if spec.node_type != "cross" or k == 0:
            return
        if self.faults is not None and self._fault_at(k):
            return
        if k + 1 >= len(areas):
            return
        rule = self._misses.get(spec.node)
        if rule is None:
            return
        ev, count = rule
        if ev.times is not None and count >= ev.times:
            return
        r = spec.rect
        entry_side = _side_of(r, areas[k].entry)
        exit_side = _side_of(r, areas[k + 1].entry)
        if exit_side == _OPPOSITE[entry_side]:
            return  # going straight: nothing to recognise
        if not (self._rng_landmark.random() < ev.probability):
            return
        found = self._exit_on(k, (_OPPOSITE[entry_side], _OPPOSITE[exit_side]))
        if found is None:
            return
        rule[1] += 1
        self._divert(k, *found, expected=areas[k + 1].node)

    def _exit_on(self, k, sides):
        """The first exit of the cross areas[k] (not back where the robot came from) on one of
        ``sides``, tried in order: (node, side), or None."""
        m = self.map
        areas = self._nav.areas
        spec = areas[k]
        r = spec.rect
        back = areas[k - 1].node if k > 0 else None
        for side in sides:
            cands = sorted(
                n for n in m.graph.adj[spec.node]
                if n != back and _side_of(r, m.graph.edges[spec.node, n]["passage"]) == side
            )
            if cands:
                return cands[0], side
        return None

    def _divert(self, k, wrong, wrong_side, *, expected, to_landmark=False):
        """Leave the path at the cross areas[k] through ``wrong``: a smart level heads into it (and
        finds itself lost there); a dumb one drives straight on through it until the way ends (or,
        ``to_landmark``, to the next cross), where it believes it has arrived."""
        m = self.map
        nav = self._nav
        areas = nav.areas
        spec = areas[k]
        if self._monitors:
            nav.areas = areas[: k + 1] + path_to_areas(m, [spec.node, wrong])[1:]
            nav.goal = nav.areas[-1].centre
            nav.mode = "detour"
        else:
            run, goal = self._straight_run(spec, wrong, wrong_side)
            if to_landmark:
                crosses = [i for i, n in enumerate(run) if m.graph.nodes[n]["type"] == "cross"]
                if crosses:
                    run = run[: crosses[0] + 1]
                    goal = (m.graph.nodes[run[-1]]["x"], m.graph.nodes[run[-1]]["y"])
            nav.areas = areas[: k + 1] + path_to_areas(m, [spec.node] + run)[1:]
            nav.goal = goal
            nav.mode = "straight"
        nav.expected = expected
        nav.checked = ()
        nav.best = (nav.idx, math.inf)
        nav.progress_at = self.sim_time

    def _fault_at(self, k) -> bool:
        """The scenario's faults at the cross areas[k] the robot has just entered on its path (see
        :mod:`navlevel.faults`); True when one took the robot off its path."""
        f = self.faults
        rng = self._rng_fault
        areas = self._nav.areas
        spec = areas[k]
        last = k + 1 >= len(areas)
        entry_side = _side_of(spec.rect, spec.entry)
        exit_side = None if last else _side_of(spec.rect, areas[k + 1].entry)
        missed = f.landmark_miss > 0 and rng.random() < f.landmark_miss
        if missed:
            self._log_fault("landmark_miss", spec.node)
        else:
            self._fix()
        if last:
            if not missed:
                return False
            # the end of the path: not recognised, the robot drives on to the next cross
            found = self._exit_on(k, (_OPPOSITE[entry_side],))
            if found is None:
                return False
            self._divert(k, *found, expected=spec.node, to_landmark=True)
            return True
        if exit_side == _OPPOSITE[entry_side]:
            return False  # straight through: the route does not change
        if missed:
            sides = (_OPPOSITE[entry_side], _OPPOSITE[exit_side])
        elif f.wrong_turn > 0 and rng.random() < f.wrong_turn:
            self._log_fault("wrong_turn", spec.node)
            sides = (_OPPOSITE[exit_side], _OPPOSITE[entry_side])
        else:
            return False
        found = self._exit_on(k, sides)
        if found is None:
            return False
        self._divert(k, *found, expected=areas[k + 1].node)
        return True

    def _start_turn(self):
        """Starting in a cross, on a path that turns there (relative to the robot's heading): the
        wrong turn of :mod:`navlevel.faults` may take the exit on the other side."""
        nav = self._nav
        spec, nxt = nav.areas[0], nav.areas[1]
        exit_side = _side_of(spec.rect, nxt.entry)
        c, s_ = math.cos(self._yaw), math.sin(self._yaw)
        facing = ("E" if c > 0 else "W") if abs(c) >= abs(s_) else ("N" if s_ > 0 else "S")
        if exit_side in (facing, _OPPOSITE[facing]):
            return  # straight on (or back): no turn to get wrong
        if not self._rng_fault.random() < self.faults.wrong_turn:
            return
        self._log_fault("wrong_turn", spec.node)
        found = self._exit_on(0, (_OPPOSITE[exit_side], facing))
        if found is not None:
            self._divert(0, *found, expected=nxt.node)

    def _fix(self):
        """A landmark recognised (or the start): the dead reckoning is exact again, and whether
        it drifts until the next landmark is drawn."""
        f = self.faults
        self._err = (0.0, 0.0)
        self._drift = None
        if f.drift > 0 and f.drift_rate > 0 and self._rng_fault.random() < f.drift:
            a = float(self._rng_fault.uniform(0.0, 2 * math.pi))
            self._drift = (f.drift_rate * math.cos(a), f.drift_rate * math.sin(a))
            self._log_fault("drift", self._node, rate=f.drift_rate)

    def _log_fault(self, kind: str, node: str, **more) -> None:
        self._fault_log.append({"kind": kind, "node": node, "at": round(self.sim_time, 3), **more})

    def _straight_run(self, cross: AreaSpec, first: str, side: str):
        """The areas a robot passes going straight on from ``cross`` through ``first``, and where it stops."""
        m = self.map
        vertical = side in ("N", "S")
        lateral = cross.centre[0] if vertical else cross.centre[1]
        run = [first]
        seen = {cross.node, first}
        cur = first
        while True:
            nxt = None
            r = rect(m.graph.nodes[cur])
            for n in sorted(m.graph.adj[cur]):
                if n in seen:
                    continue
                seg = m.graph.edges[cur, n]["passage"]
                if _side_of(r, seg) != side:
                    continue
                (x1, y1), (x2, y2) = seg
                lo, hi = (min(x1, x2), max(x1, x2)) if vertical else (min(y1, y2), max(y1, y2))
                if lo + ROBOT_RADIUS + 0.1 <= lateral <= hi - ROBOT_RADIUS - 0.1:
                    nxt = n
                    break
            if nxt is None:
                break
            run.append(nxt)
            seen.add(nxt)
            cur = nxt
        x0, y0, x1, y1 = rect(m.graph.nodes[cur])
        cx, cy = m.graph.nodes[cur]["x"], m.graph.nodes[cur]["y"]
        stop = 0.6
        if side == "N":
            goal = (lateral, max(cy, y1 - stop))
        elif side == "S":
            goal = (lateral, min(cy, y0 + stop))
        elif side == "E":
            goal = (max(cx, x1 - stop), lateral)
        else:
            goal = (min(cx, x0 + stop), lateral)
        return run, goal

    # -- commands ---------------------------------------------------------------
    def start_navigation(self, path: Sequence[str], end: tuple[float, float] | None = None) -> None:
        """Start navigating along ``path``; the robot must be in one of its nodes (normally the first).

        The navigation ends at ``end`` (a point inside the last area), or at the last area's centre.
        """
        path = list(path)
        areas = path_to_areas(self.map, path)
        cur = self._node
        if cur not in path:
            raise NavigationStateError(f"path starts at {path[0]!r} but the robot is in {cur!r}")
        if end is not None:
            x0, y0, x1, y1 = areas[-1].rect
            if not (x0 <= end[0] <= x1 and y0 <= end[1] <= y1):
                raise NavigationValueError(f"end point {tuple(end)} is outside the area of {path[-1]!r}")
            end = (float(end[0]), float(end[1]))
        k = path.index(cur)
        self._begin(path[k:], areas[k:], end)

    def _begin(self, path, areas, end=None):
        self._nav = _Nav(path=path, areas=areas, goal=end or areas[-1].centre, best=(1, math.inf),
                         progress_at=self.sim_time, end=end)
        here = self.map.graph.nodes[self._node]
        if self.faults is not None and (here["type"] == "cross" or here.get("landmarks")):
            # starting where a landmark is: the robot looks for it first (and may miss it)
            f = self.faults
            if not (f.landmark_miss > 0 and self._rng_fault.random() < f.landmark_miss):
                self._fix()
            else:
                self._log_fault("landmark_miss", self._node)
            if here["type"] == "cross" and len(areas) > 1 and f.wrong_turn > 0:
                self._start_turn()
        self._nav.expected = path[min(1, len(path) - 1)]
        self._failure = None
        self.controller.reset()
        self._state = NavState.NAVIGATING
        if self._estop_pressed():
            self._fail("emergency_stop", *self._arc())

    def suspend_navigation(self) -> None:
        """Stop the robot where it is; :meth:`restart_navigation` goes on."""
        if self._state is not NavState.NAVIGATING:
            raise NavigationStateError(f"cannot suspend: the navigation is {self._state}, not navigating")
        self._state = NavState.SUSPENDED

    def restart_navigation(self) -> None:
        """Go on with a suspended navigation, or retry a failed one along its remaining path (see the module doc)."""
        st = self._state
        if st is NavState.SUSPENDED:
            nav = self._nav
            nav.progress_at = self.sim_time
            nav.best = (nav.idx, math.inf)
            self._state = NavState.NAVIGATING
            if self._estop_pressed():
                self._fail("emergency_stop", *self._arc())
            return
        if st is not NavState.FAILURE:
            raise NavigationStateError(f"cannot restart: the navigation is {st}, neither suspended nor failed")
        nav = self._nav
        path = nav.path
        cur = self._node
        if cur in path:
            k = path.index(cur)
            self._begin(path[k:], path_to_areas(self.map, path[k:]), nav.end)
            return
        passed = [n for n in self._history if n in path]
        back = passed[-1] if passed else None
        if back is not None and self.map.graph.has_edge(cur, back):
            k = path.index(back)
            new = [cur] + path[k:]
            self._begin(new, path_to_areas(self.map, new), nav.end)
            return
        raise NavigationStateError(f"cannot restart: the robot is in {cur!r}, off the path {path}")

    def kill_navigation(self) -> None:
        """End the current navigation (if any); the state becomes ``idle``."""
        self._nav = None
        self._failure = None
        self._state = NavState.IDLE
        self.controller.reset()

    def signal_robot_presence(self) -> None:
        """Beep: people within 5 m step out of the robot's way for 20 s (see :mod:`navlevel.people`)."""
        ax, ay = self._aim[0] - self._x, self._aim[1] - self._y
        n = math.hypot(ax, ay)
        if n < 1e-6:
            ax, ay, n = math.cos(self._yaw), math.sin(self._yaw), 1.0
        self.people.step_aside(self.sim_time, (self._x, self._y), (ax / n, ay / n))

    def _observe(self, window: float):
        scans: list = []
        for _ in range(max(1, round(window / TICK))):
            self._tick(scans)
        self.last_observation = scans  # (points, pose) per reading, for inspection
        return scans

    def _ahead(self) -> float:
        if self._nav is not None:
            return math.atan2(self._aim[1] - self._y, self._aim[0] - self._x)
        return self._yaw

    def perceive_fixed_obstacle(self) -> bool:
        """Observe for 1 s; whether the echoes ahead show something that is not a wall and does not move."""
        scans = self._observe(OBSERVATION_WINDOW)
        return perception.fixed_obstacle(scans, self._walls_near(scans), self._ahead())

    def perceive_crowding(self) -> bool:
        """Observe for 1 s; whether the echoes show several distinct moving obstacles near the robot."""
        scans = self._observe(OBSERVATION_WINDOW)
        return perception.crowding(scans, self._walls_near(scans))

    def perceive_arc(self, a: str, b: str) -> str:
        """Observe for 1 s; what the echoes show of the lane from area ``a`` through the passage
        into ``b`` (:func:`navlevel.perception.arc_lane`): ``clear``, ``fixed``, ``crowded`` or
        ``unknown`` (:func:`navlevel.perception.arc_view`). The robot may be anywhere; the lane
        starts at its own distance from the passage when it is in ``a``."""
        m = self.map
        edge = m.check_arc(a, b)
        ra, rb = rect(m.graph.nodes[a]), rect(m.graph.nodes[b])
        scans = self._observe(OBSERVATION_WINDOW)
        lane = perception.arc_lane(edge["passage"], ra, rb, (self._x, self._y), in_a=self._node == a)
        sonar = self.sonar
        d = sonar.unit_dirs
        rays = (np.angle(d), sonar.centre_distances(), MAX_RANGE + ROBOT_RADIUS)
        return perception.arc_view(scans, self._walls_near(scans), lane, rays, rim=ROBOT_RADIUS, area_b=rb)

    # -- queries ----------------------------------------------------------------
    def query_position(self) -> str:
        """The node whose area holds the robot's centre (0.1 m hysteresis on boundaries)."""
        return self._node

    def query_state(self) -> NavState:
        return self._state

    def query_failure_description(self) -> FailureDescription | None:
        return self._failure if self._state is NavState.FAILURE else None

    def query_navigation_history(self) -> list[str]:
        return list(self._history)

    @property
    def odometry(self) -> tuple[float, float, float]:
        """The pose the wheel encoders give: the wheel speeds of every moving tick with 1 %
        Gaussian noise each, integrated from the start pose (it drifts from :attr:`pose`)."""
        ox, oy, oth = self._odometry
        for v, w, steps in self._commands[self._odo_done :]:
            dt = steps * TIME_STEP
            if dt > 0:
                n1, n2 = self._rng_odo.standard_normal(2).tolist()
                vv, ww = v * (1 + 0.01 * n1), w * (1 + 0.01 * n2)
                mid = oth + ww * dt / 2
                ox, oy, oth = ox + vv * dt * math.cos(mid), oy + vv * dt * math.sin(mid), oth + ww * dt
        self._odo_done = len(self._commands)
        self._odometry = (ox, oy, oth)
        return self._odometry

    @property
    def estimate(self) -> tuple[float, float]:
        """Where the robot believes it is (x, y): its true position plus the dead-reckoning error of
        a drifting leg (:mod:`navlevel.faults`); the true position without faults."""
        return (self._x + self._err[0], self._y + self._err[1])

    @property
    def pose(self) -> tuple[float, float, float]:
        """The robot's true pose (x, y, yaw)."""
        return (self._x, self._y, self._yaw)

    @property
    def failures(self) -> list[dict]:
        """The navigation failures so far, oldest first, as in :meth:`record` (do not modify)."""
        return self._failures

    @property
    def obstacles(self) -> list[dict]:
        """The fixed obstacles standing so far (``rect``, ``at``, ``height``), as in :meth:`record` (do not modify)."""
        return self._obstacles

    # -- time -------------------------------------------------------------------
    def wait_navigation(self, timeout: float | None = None, *, stop=None) -> NavState:
        """Advance time until the navigation is no longer ``navigating`` (or ``timeout`` s have passed).

        ``stop``, a function of no arguments, is asked before every tick; once it
        returns true the call returns at once (a caller's wall-clock deadline).
        """
        end = None if timeout is None else self._ticks + max(0, math.ceil(timeout * TICKS_PER_SECOND - 1e-9))
        while self._state is NavState.NAVIGATING and (end is None or self._ticks < end):
            if stop is not None and stop():
                break
            self._tick()
        return self._state

    def wait(self, seconds: float, *, stop=None) -> None:
        """Let ``seconds`` of simulated time pass (in 0.1 s ticks); ``stop`` as for :meth:`wait_navigation`."""
        if seconds < 0:
            raise NavigationValueError(f"cannot wait a negative time ({seconds:g} s)")
        for _ in range(math.ceil(seconds * TICKS_PER_SECOND - 1e-9)):
            if stop is not None and stop():
                break
            self._tick()

    # -- records ----------------------------------------------------------------
    def record(self) -> dict:
        """What happened, for pictures (see the contract in the navlevel package doc)."""
        return {
            "walls": [tuple(b) for b in self.world.walls],
            "obstacles": [{"rect": o["rect"], "at": o["at"], "height": o["height"]} for o in self._obstacles],
            "people": {pid: list(tr) for pid, tr in self.people.tracks.items()},
            "person_radius": PERSON_RADIUS,
            "robot_radius": ROBOT_RADIUS,
            "sonar_height": SONAR_HEIGHT,
            "failures": [dict(f) for f in self._failures],
            # only with faults (navlevel.faults): each one drawn, even one that changed nothing
            **({"faults": [dict(f) for f in self._fault_log]} if self.faults is not None else {}),
        }

    def frames(self, every: float = 0.5) -> list[dict]:
        """Snapshots every ``every`` s: robot pose, people positions, obstacles standing."""
        if every <= 0:
            raise NavigationValueError(f"frames: every must be > 0, not {every!r}")
        by_tick = {}
        for t, z in self.people.snapshots():
            by_tick[round(t * TICKS_PER_SECOND)] = [(p.real, p.imag) for p in z.tolist()]
        out = []
        step = max(1, round(every * TICKS_PER_SECOND))
        for tick in range(0, self._ticks + 1, step):
            _, x, y, yaw = self.trajectory[tick]
            t = tick / TICKS_PER_SECOND
            out.append({
                "t": t,
                "robot": (x, y, yaw),
                "people": by_tick.get(tick, []),
                "obstacles": [o["rect"] for o in self._obstacles if o["at"] <= t + 1e-9],
            })
        return out

    def close(self) -> None:
        """Release the pybullet client (idempotent)."""
        self.world.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return (
            f"Simulation({self.map.name!r}, {self.navlevel}, t={self.sim_time:.1f}s, "
            f"in {self._node}, {self._state})"
        )

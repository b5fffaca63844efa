"""The simulated building: walls computed from the map, and the pybullet world holding them.

Walls
-----
Every node's rectangle is walled on its four sides, except where an arc opens
it: the whole shared boundary for an ``open`` arc, a door-width gap centred on
it for a ``door`` (the arc's ``passage``). Sides that touch another area with no
arc between them stay closed. The walls of all areas are collected per line and
merged, so a boundary shared by two areas is built once. Each merged interval
is a box :data:`WALL_THICKNESS` thick (centred on the boundary line) and
:data:`WALL_HEIGHT` high. Wall ends are not extended: perpendicular walls
still overlap at the corners, and door gaps keep their full width.

pybullet
--------
Every :class:`World` holds its own ``BulletClient`` (DIRECT unless ``gui``), so
several simulations in one process never share state; the time step is fixed
at 1/240 s and gravity is irrelevant (every body is static or moved
kinematically). Visual shapes are only built for the GUI.

The wall boxes are not one body each: they are merged into a few static
triangle-mesh bodies, one per square tile of :data:`WALL_TILE` metres (a box
belongs to the tile of its centre; at most :data:`MESH_BOXES` boxes a mesh),
each box's 8 corners and 12 triangles, built once. A ray meets the same faces
as it would meet on the boxes, so the sonar reads the same (to rounding), and a
10,000-area building has some 80 wall bodies instead of 30,000: building the
world and every ray cast cost less, and nothing depends on the number of walls.

Nothing steps the physics (see :mod:`navlevel.sim`), but a body's broadphase
box as pybullet makes it on creation is its exact bounding box, which a ray
grazing the body's edge can miss, while a collision detection pass (what every
``stepSimulation`` begins with) grows it by the contact threshold. So a world
whose bodies changed is :attr:`World.stale` until :meth:`World.refresh` runs that
pass (``performCollisionDetection``, once; the simulation calls it before a ray
cast); bodies moved with ``resetBasePositionAndOrientation`` get their grown box
at once.

Examples
--------
>>> from planning import load_map
>>> m = load_map("scenarios/maps/irst.yaml")
>>> boxes = wall_boxes(m)
>>> len(boxes) > 20
True
>>> any(b[1] < 12.0 < b[3] and b[0] < 0.0 < b[2] for b in boxes)  # no wall across x_wc-west_n1
False
"""

from __future__ import annotations

import contextlib
import math
import os
from collections import defaultdict

import numpy as np

from planning.map import TopoMap, rect

__all__ = [
    "pybullet",
    "bullet_client",
    "TIME_STEP",
    "TICK",
    "TICKS_PER_SECOND",
    "WALL_HEIGHT",
    "WALL_THICKNESS",
    "WALL_TILE",
    "MESH_BOXES",
    "wall_segments",
    "wall_boxes",
    "wall_mesh",
    "wall_tiles",
    "World",
]


@contextlib.contextmanager
def _quiet_fds(*fds):
    """Point file descriptors at /dev/null for a while (C code writing to them is silenced)."""
    import sys

    for f in (sys.stdout, sys.stderr):
        try:
            f.flush()
        except (AttributeError, ValueError):
            pass
    saved = [os.dup(fd) for fd in fds]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in fds:
            os.dup2(devnull, fd)
        yield
    finally:
        for fd, s in zip(fds, saved):
            os.dup2(s, fd)
            os.close(s)
        os.close(devnull)


def _quiet_import():
    """Import pybullet with its "pybullet build time" line (written to fd 2) silenced."""
    import sys

    if "pybullet" in sys.modules:
        import pybullet as pb
        from pybullet_utils import bullet_client as bc

        return pb, bc
    with _quiet_fds(2):
        import pybullet as pb
        from pybullet_utils import bullet_client as bc
    return pb, bc


pybullet, bullet_client = _quiet_import()

#: The fixed physics time step (seconds).
TIME_STEP = 1.0 / 240.0
#: The simulation's control tick: sensors, controller, people and the clock advance in ticks of
#: :data:`TICK` seconds. Simulated time is a count of ticks / :data:`TICKS_PER_SECOND` (exact).
TICKS_PER_SECOND = 10
TICK = 1 / TICKS_PER_SECOND
#: Wall height and thickness (metres).
WALL_HEIGHT = 2.5
WALL_THICKNESS = 0.1
#: The side (metres) of the square tiles whose walls make one triangle-mesh body.
WALL_TILE = 48.0
#: The most wall boxes in one mesh body (pybullet refuses meshes of much over 100,000 vertices).
MESH_BOXES = 4096
_EPS = 1e-6
# A box's corners: bottom (z = 0) 0-3 counter-clockwise from (x0, y0), top 4-7 above them.
_CORNERS = np.array([(0, 1, 0), (2, 1, 0), (2, 3, 0), (0, 3, 0), (0, 1, 1), (2, 1, 1), (2, 3, 1), (0, 3, 1)])
# Its 12 triangles, outward: four sides, then bottom and top.
_TRIANGLES = np.array([
    (0, 1, 5), (0, 5, 4), (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7),
    (0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7),
]).ravel()


def _subtract(interval, cuts):
    lo, hi = interval
    pieces = [(lo, hi)]
    for c0, c1 in cuts:
        nxt = []
        for a, b in pieces:
            if c1 <= a + _EPS or c0 >= b - _EPS:
                nxt.append((a, b))
                continue
            if c0 > a + _EPS:
                nxt.append((a, c0))
            if c1 < b - _EPS:
                nxt.append((c1, b))
        pieces = nxt
    return pieces


def _merge(intervals):
    out = []
    for a, b in sorted(intervals):
        if out and a <= out[-1][1] + _EPS:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return [(a, b) for a, b in out if b - a > _EPS]


def wall_segments(m: TopoMap) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The merged wall segments ((x1, y1), (x2, y2)) of the map, horizontal ones first, sorted."""
    lines: dict[tuple[str, float], list] = defaultdict(list)
    for nid, attrs in m.graph.nodes(data=True):
        x0, y0, x1, y1 = rect(attrs)
        openings = defaultdict(list)
        for _, _, e in m.graph.edges(nid, data=True):
            (px1, py1), (px2, py2) = e["passage"]
            if abs(py1 - py2) < _EPS:
                openings[("h", round(py1, 6))].append((min(px1, px2), max(px1, px2)))
            else:
                openings[("v", round(px1, 6))].append((min(py1, py2), max(py1, py2)))
        for key, span in (
            (("h", round(y0, 6)), (x0, x1)),
            (("h", round(y1, 6)), (x0, x1)),
            (("v", round(x0, 6)), (y0, y1)),
            (("v", round(x1, 6)), (y0, y1)),
        ):
            lines[key].extend(_subtract(span, openings.get(key, ())))
    segs = []
    for (orient, c), intervals in sorted(lines.items()):
        for a, b in _merge(intervals):
            segs.append(((a, c), (b, c)) if orient == "h" else ((c, a), (c, b)))
    return segs


def wall_boxes(m: TopoMap, thickness: float = WALL_THICKNESS) -> list[tuple[float, float, float, float]]:
    """The wall boxes seen from above, (xmin, ymin, xmax, ymax), one per merged wall segment."""
    h = thickness / 2
    out = []
    for (x1, y1), (x2, y2) in wall_segments(m):
        if abs(y1 - y2) < _EPS:
            out.append((min(x1, x2), y1 - h, max(x1, x2), y1 + h))
        else:
            out.append((x1 - h, min(y1, y2), x1 + h, max(y1, y2)))
    return out


def wall_mesh(boxes, height: float = WALL_HEIGHT) -> tuple[np.ndarray, np.ndarray]:
    """The triangle mesh of wall boxes (xmin, ymin, xmax, ymax), standing on z = 0: its
    vertices (8 per box, (8n, 3)) and its triangles' vertex indices (36 per box, (36n,))."""
    b = np.asarray(boxes, dtype=float).reshape(-1, 4)
    cols = np.concatenate([b, np.zeros((len(b), 1)), np.full((len(b), 1), float(height))], axis=1)
    # corner (i, j, k): x = column i, y = column j, z = column 4 + k of the box's row
    vertices = np.stack(
        [cols[:, _CORNERS[:, 0]], cols[:, _CORNERS[:, 1]], cols[:, 4 + _CORNERS[:, 2]]], axis=-1
    ).reshape(-1, 3)
    indices = (np.arange(len(b))[:, None] * 8 + _TRIANGLES[None, :]).ravel()
    return vertices, indices


def wall_tiles(boxes, tile: float = WALL_TILE, most: int = MESH_BOXES) -> list[list[int]]:
    """The indices of the boxes of each mesh body: by the tile of their centre (row by row from
    the south-west), in chunks of at most ``most``."""
    by_tile: dict[tuple[int, int], list[int]] = defaultdict(list)
    for i, (x0, y0, x1, y1) in enumerate(boxes):
        by_tile[(math.floor((y0 + y1) / 2 / tile), math.floor((x0 + x1) / 2 / tile))].append(i)
    return [ix[k : k + most] for _, ix in sorted(by_tile.items()) for k in range(0, len(ix), most)]


class World:
    """A pybullet world built from a map: floor and walls, plus the bodies added later.

    Parameters
    ----------
    m : TopoMap
        The map.
    gui : bool
        Open a window (pybullet GUI) instead of the DIRECT (headless) mode.
    """

    def __init__(self, m: TopoMap, *, gui: bool = False):
        self.map = m
        self.gui = gui
        #: bodies were created since the last :meth:`refresh`
        self.stale = True
        mode = pybullet.GUI if gui else pybullet.DIRECT
        with _quiet_fds(1, 2):  # pybullet prints "argv[0]=" on connecting
            self.client = bullet_client.BulletClient(connection_mode=mode)
        c = self.client
        c.setTimeStep(TIME_STEP)
        c.setGravity(0, 0, -9.81)
        if gui:
            c.configureDebugVisualizer(c.COV_ENABLE_GUI, 0)
        self.walls = wall_boxes(m)
        self.wall_array = np.array(self.walls, dtype=float).reshape(-1, 4)
        xs = [b[0] for b in self.walls] + [b[2] for b in self.walls]
        ys = [b[1] for b in self.walls] + [b[3] for b in self.walls]
        self.bounds = (min(xs), min(ys), max(xs), max(ys))
        cx, cy = (self.bounds[0] + self.bounds[2]) / 2, (self.bounds[1] + self.bounds[3]) / 2
        hx, hy = (self.bounds[2] - self.bounds[0]) / 2 + 1, (self.bounds[3] - self.bounds[1]) / 2 + 1
        self.floor = self.add_box((cx - hx, cy - hy, cx + hx, cy + hy), height=0.02, z0=-0.02, color=(0.9, 0.9, 0.9, 1))
        #: the static triangle-mesh bodies holding the walls (see the module doc)
        self.wall_ids = [self._add_walls([self.walls[i] for i in ix]) for ix in wall_tiles(self.walls)]
        self.refresh()

    @property
    def client_id(self) -> int:
        """The pybullet physics client id of this world (what its client passes to every call)."""
        return self.client._client

    def refresh(self) -> None:
        """Give the bodies created since the last call their broadphase boxes (see the module doc)."""
        self.client.performCollisionDetection()
        self.stale = False

    def _add_walls(self, boxes) -> int:
        c = self.client
        self.stale = True
        vertices, indices = wall_mesh(boxes)
        vertices, indices = vertices.tolist(), indices.tolist()
        col = c.createCollisionShape(c.GEOM_MESH, vertices=vertices, indices=indices)
        vis = (
            c.createVisualShape(c.GEOM_MESH, vertices=vertices, indices=indices, rgbaColor=(0.6, 0.6, 0.7, 1))
            if self.gui
            else -1
        )
        return c.createMultiBody(baseMass=0, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis)

    def add_box(self, box, *, height: float, z0: float = 0.0, color=(0.8, 0.3, 0.2, 1)) -> int:
        """A static box over ``box`` = (xmin, ymin, xmax, ymax), from ``z0`` up ``height``; its body id."""
        c = self.client
        self.stale = True
        x0, y0, x1, y1 = box
        half = [(x1 - x0) / 2, (y1 - y0) / 2, height / 2]
        col = c.createCollisionShape(c.GEOM_BOX, halfExtents=half)
        vis = c.createVisualShape(c.GEOM_BOX, halfExtents=half, rgbaColor=color) if self.gui else -1
        return c.createMultiBody(
            baseMass=0,
            baseCollisionShapeIndex=col,
            baseVisualShapeIndex=vis,
            basePosition=[(x0 + x1) / 2, (y0 + y1) / 2, z0 + height / 2],
        )

    def add_cylinder(self, x: float, y: float, *, radius: float, height: float, color=(0.2, 0.4, 0.9, 1)) -> int:
        """A cylinder standing on the floor at (x, y), moved kinematically later; its body id."""
        c = self.client
        self.stale = True
        col = c.createCollisionShape(c.GEOM_CYLINDER, radius=radius, height=height)
        vis = c.createVisualShape(c.GEOM_CYLINDER, radius=radius, length=height, rgbaColor=color) if self.gui else -1
        return c.createMultiBody(
            baseMass=0, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis, basePosition=[x, y, height / 2]
        )

    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if self.client is not None:
            try:
                self.client.disconnect()
            except Exception:  # already gone (e.g. the GUI window was closed)
                pass
            self.client = None

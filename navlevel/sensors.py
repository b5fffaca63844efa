"""The robot's ultrasound ring, simulated with one pybullet ``rayTestBatch`` per reading.

Geometry: :data:`N_SONARS` = 16 sensors evenly spaced on the robot's rim
(sensor ``i`` looks at ``i * 22.5`` degrees from the heading, counter-clockwise),
:data:`SONAR_HEIGHT` = 0.3 m above the floor. Each sensor is a cone of
:data:`CONE` = 25 degrees simulated by :data:`RAYS_PER_SONAR` = 5 rays spread
evenly across it; all 80 rays go in one batch. A ray starts on the robot's rim
and reaches :data:`MAX_RANGE` = 5 m.

Readings (10 Hz, taken by the simulation): a ray's echo is its hit distance
plus Gaussian noise of standard deviation ``0.01 + 0.01 * range`` metres
(1 cm plus 1 %), clipped to [:data:`MIN_RANGE`, :data:`MAX_RANGE`]; a ray with
no hit has no echo (it reads ``MAX_RANGE``). A sensor reads the nearest echo
of its cone (a sonar hears the first echo). Perception uses the individual
echoes as points in the plane (:meth:`Sonar.points`); the controller uses
them too, for its free-direction test.
"""

from __future__ import annotations

import math
from operator import itemgetter

import numpy as np

from .events import SONAR_HEIGHT

__all__ = [
    "N_SONARS",
    "RAYS_PER_SONAR",
    "CONE",
    "SONAR_HEIGHT",
    "MIN_RANGE",
    "MAX_RANGE",
    "noise_sigma",
    "Sonar",
]

N_SONARS = 16
RAYS_PER_SONAR = 5
CONE = math.radians(25.0)
MIN_RANGE = 0.05
MAX_RANGE = 5.0


_FRACTION = itemgetter(2)
_POOL_READINGS = 64  # readings' worth of noise drawn at once
try:  # the ufunc itself, without np.clip's Python wrapper
    from numpy._core.umath import clip as _clip
except ImportError:  # numpy < 2
    _clip = np.clip  # of a rayTestBatch result: (body, link, hit fraction, position, normal)
# Operands of the per-reading array operations as 0-d arrays: numpy takes an array operand in
# about half the time it takes a Python float (the same values, so the same results).
_ONE = np.array(1.0)
_RANGE = np.array(MAX_RANGE)
_LEAST = np.array(MIN_RANGE)
_PERCENT = np.array(0.01)  # the noise's 1 cm, and its 1 % of the range


def noise_sigma(r):
    """Standard deviation (metres) of the range noise at range ``r``."""
    return 0.01 + 0.01 * r


class Sonar:
    """The ring of sensors of one robot in one pybullet client.

    Parameters
    ----------
    client : pybullet_utils.bullet_client.BulletClient
        The world's client (every call goes through it).
    rim : float
        The robot's radius: rays start on the rim.
    rng : numpy.random.Generator
        The source of the range noise.
    """

    def __init__(self, client, rim: float, rng: np.random.Generator):
        self._ray_test_batch = client.rayTestBatch
        self.rim = rim
        self.rng = rng
        sensor = np.arange(N_SONARS) * (2 * math.pi / N_SONARS)
        spread = np.linspace(-CONE / 2, CONE / 2, RAYS_PER_SONAR)
        #: ray angles relative to the heading, shape (80,), sensor-major
        self.angles = (sensor[:, None] + spread[None, :]).ravel()
        #: which sensor each ray belongs to
        self.sensor_of_ray = np.repeat(np.arange(N_SONARS), RAYS_PER_SONAR)
        #: sensor axis angles relative to the heading
        self.sensor_angles = sensor
        n = self.angles.size
        # the rays' start and end points, one (n, 3) array each, in one buffer
        ends = np.empty((2, n, 3))
        ends[:, :, 2] = SONAR_HEIGHT
        self._from, self._to = ends[0], ends[1]
        # their (x, y) columns seen as one complex number per ray (x + 1j * y), written in place
        self._ends_c = ends[:, :, :2].view(np.complex128)[:, :, 0]  # (2, n)
        self._from_c, self._to_c = self._ends_c[0], self._ends_c[1]
        self._reach = np.array([[complex(rim)], [complex(MAX_RANGE)]])  # where each end lies along its ray
        self.ranges = np.full(n, MAX_RANGE)  # per ray, last reading
        self.hit = np.zeros(n, dtype=bool)
        self._unit = np.exp(1j * self.angles)  # ray directions in the robot's frame, as complex numbers
        self._dirs_c = self._unit.copy()
        self.origin = (0.0, 0.0)
        self.casts = 0
        self._pool = np.zeros(0)  # standard normal draws, taken from ``rng`` a block at a time
        self._used = 0
        self._rot = np.array(0j)  # this reading's rotation and position, as 0-d arrays (see above)
        self._at = np.array(0j)
        self._rim = np.array(float(rim))
        self._dists = np.full(n, MAX_RANGE + rim)

    def rays(self, x: float, y: float, yaw: float):
        """The ray start and end points (two (80, 3) arrays) for a robot pose."""
        self._rot[()] = complex(math.cos(yaw), math.sin(yaw))
        d = self._unit * self._rot  # world-frame directions
        self._dirs_c = d
        start, end = self._from_c, self._to_c  # complex views of the (x, y) columns
        np.multiply(d, self._reach, self._ends_c)  # d * rim, d * MAX_RANGE
        self._at[()] = complex(x, y)
        start += self._at
        end += start
        return self._from, self._to

    def _noise(self, n: int) -> np.ndarray:
        """The next ``n`` standard normal draws of ``rng`` (drawn a few readings at a time: the
        same numbers, in the same order, as one ``standard_normal(n)`` call per reading)."""
        i = self._used
        if i + n > self._pool.size:
            self._pool = self.rng.standard_normal(n * _POOL_READINGS)
            i = 0
        self._used = i + n
        return self._pool[i : i + n]

    @property
    def dirs(self) -> np.ndarray:
        """World-frame unit vectors of the last reading's rays, (80, 2)."""
        d = self._dirs_c
        return np.column_stack((d.real, d.imag))

    @property
    def readings(self) -> np.ndarray:
        """The last reading, per sensor (the nearest echo of its cone), (16,)."""
        return self.ranges.reshape(N_SONARS, RAYS_PER_SONAR).min(axis=1)

    def read(self, x: float, y: float, yaw: float) -> np.ndarray:
        """Cast the rays from a pose; update the readings and return the per-ray ranges."""
        fr, to = self.rays(x, y, yaw)
        res = self._ray_test_batch(fr, to)
        self.casts += 1
        n = len(res)
        r = np.fromiter(map(_FRACTION, res), float, n)
        hit = r < _ONE
        r *= _RANGE
        sigma = r * _PERCENT
        sigma += _PERCENT
        sigma *= hit  # no noise where nothing was hit: those rays read MAX_RANGE exactly
        i = self._used  # the next n draws of the pool (see _noise), inline: one call less a reading
        if i + n > self._pool.size:
            noise = self._noise(n)
        else:
            self._used = i + n
            noise = self._pool[i : i + n]
        noise *= sigma
        r += noise
        _clip(r, _LEAST, _RANGE, r)
        self.hit = hit
        self.ranges = r
        self._dists = r + self._rim
        self.origin = (x, y)
        return r

    @property
    def unit_dirs(self) -> np.ndarray:
        """World-frame unit vectors of the last reading's rays as complex numbers, (80,) (do not modify)."""
        return self._dirs_c

    def centre_distances(self) -> np.ndarray:
        """Per ray, the distance of the last reading's echo from the robot's centre, (80,); a
        ray with no echo reads ``MAX_RANGE`` plus the rim (do not modify)."""
        return self._dists

    def relative_points(self) -> np.ndarray:
        """The echoes of the last reading as points relative to the robot's centre, world axes, (k, 2)."""
        return self.echoes()[0]

    def echoes(self):
        """(points, distances): the last reading's echoes relative to the robot's centre (world
        axes, (k, 2)) and their distances from it (k,)."""
        z, d = self.echoes_complex()
        return np.column_stack((z.real, z.imag)), d

    def echoes_complex(self):
        """Like :meth:`echoes`, with the points as complex numbers ``x + 1j * y``."""
        hit = self.hit
        d = self.ranges[hit] + self.rim
        return self._dirs_c[hit] * d, d

    def points(self) -> np.ndarray:
        """The echoes of the last reading as world-frame points, (k, 2)."""
        p = self.relative_points()
        p[:, 0] += self.origin[0]
        p[:, 1] += self.origin[1]
        return p

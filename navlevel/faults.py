"""The navigation level's own faults: missed landmarks, wrong turns and odometry drift.

Unlike the events of :mod:`navlevel.events` (a disturbance placed in the world
at one place), a :class:`Faults` is how reliable the robot is everywhere: each
fault is a probability, drawn from the simulation's own seeded stream each
time it may happen, so one scenario and one seed give one run. A simulation
without faults (``faults=None``, or every probability 0) draws nothing and
behaves exactly as before they existed.

The navigation shell drives from landmark to landmark: every cross has one
(the IRST map names them), and the robot recognises it when it enters the
cross during a navigation, or when it starts a navigation standing in a cross
(or in another area the map gives landmarks). Between two recognised
landmarks it steers by dead reckoning.

``landmark_miss``
    Each time the robot enters a cross on its path (any cross, not only where
    the path turns), the probability that it does not recognise the
    landmark. What follows depends on what the cross was for:

    - the path **turns** there: the robot goes straight on (where there is no
      straight exit, it takes the one on the wrong side), as
      :class:`navlevel.events.LandmarkMiss` does;
    - the path **ends** there (a piece of a rectified path ends at its turning
      cross): the robot does not know it has arrived and drives on straight
      through the passages on its line to the next cross (or until the way
      ends);
    - the path goes **straight through**: the route is unaffected, but the
      odometry is not corrected there (a drift goes on growing).

``wrong_turn``
    Each time the robot recognises the landmark of a cross where its path
    turns, the probability that it turns the wrong way: it takes the exit on
    the opposite side (or, if there is none, the one straight on).

``drift``
    At the start and at each recognised landmark, the probability that the
    dead reckoning until the next one is miscalibrated. A drifting leg adds
    ``drift_rate`` metres of position error per metre driven, in one
    direction drawn for the leg: the controller and the shell's arrival test
    see the drifted estimate, while ``query_position`` (the area the robot is
    really in) and the sonar see the truth. Recognising a landmark resets the
    error.

After a fault, a **smart** level notices that it has left its path (``lost``
as soon as it enters an area not on it); a **dumb** one drives on and reports
``success`` where it stops (see :mod:`navlevel.sim`).

Examples
--------
>>> Faults(landmark_miss=0.2, drift=0.5)
Faults(landmark_miss=0.2, wrong_turn=0.0, drift=0.5, drift_rate=0.05)
>>> Faults(wrong_turn=1.5)
Traceback (most recent call last):
...
ValueError: Faults.wrong_turn: must be between 0 and 1, not 1.5
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

__all__ = ["Faults", "FAULT_KEYS", "MAX_DRIFT_RATE"]

#: The largest drift rate: one metre of error per metre driven.
MAX_DRIFT_RATE = 1.0


@dataclass(frozen=True)
class Faults:
    """The probabilities of the robot's own faults (see the module doc)."""

    landmark_miss: float = 0.0
    wrong_turn: float = 0.0
    drift: float = 0.0
    drift_rate: float = 0.05

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"Faults.{f.name}: must be a number, not {v!r}")
            high = MAX_DRIFT_RATE if f.name == "drift_rate" else 1.0
            if not 0.0 <= v <= high:
                raise ValueError(f"Faults.{f.name}: must be between 0 and {high:g}, not {v!r}")
            object.__setattr__(self, f.name, float(v))

    @property
    def any(self) -> bool:
        """Whether some fault can happen at all."""
        return bool(self.landmark_miss or self.wrong_turn or (self.drift and self.drift_rate))


#: The keys of a scenario's ``faults:`` mapping.
FAULT_KEYS = tuple(f.name for f in fields(Faults))

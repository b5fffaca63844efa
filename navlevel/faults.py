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
planning.errors.EventError: Faults.wrong_turn: must be between 0 and 1, not 1.5
>>> faults_from_spec({"landmark_miss": 0.2, "drift": 2}, element="faults")
Traceback (most recent call last):
...
planning.errors.EventError: faults.drift: must be between 0 and 1, not 2
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields

from planning import validate
from planning.errors import EventError
from planning.yamlio import shown

__all__ = ["Faults", "FAULT_KEYS", "MAX_DRIFT_RATE", "faults_from_spec"]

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
            object.__setattr__(self, f.name, _check(f.name, getattr(self, f.name), f"Faults.{f.name}"))

    @property
    def any(self) -> bool:
        """Whether some fault can happen at all."""
        return bool(self.landmark_miss or self.wrong_turn or (self.drift and self.drift_rate))


#: The keys of a scenario's ``faults:`` mapping.
FAULT_KEYS = tuple(f.name for f in fields(Faults))


def _check(key: str, value, element: str) -> float:
    high = MAX_DRIFT_RATE if key == "drift_rate" else 1.0
    return validate.number(value, element, low=0, high=high, bound=f"between 0 and {high:g}",
                           error=lambda msg: EventError(msg, key=key))


def faults_from_spec(spec: Mapping, *, element: str = "faults") -> Faults:
    """The :class:`Faults` a scenario file's ``faults:`` mapping describes. ``element`` names the
    mapping in messages; an :class:`~planning.errors.EventError`'s ``key`` is the key at fault
    (None: the mapping), for the caller to add the line."""
    if not isinstance(spec, Mapping):
        raise EventError(f"{element}: must be a mapping like {{landmark_miss: 0.2, drift: 0.3}}, not {shown(spec)}")
    for k in spec:
        if k not in FAULT_KEYS:
            raise EventError(f"{element}: unknown key {shown(k)} (known: {', '.join(FAULT_KEYS)})", key=k)
    return Faults(**{k: _check(k, v, f"{element}.{k}") for k, v in spec.items()})

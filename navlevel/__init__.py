"""The navigation level of tacnav: a pybullet-simulated robot behind the navigation-planning interface.

This is the paper's "lower level": the reasoner never sees pybullet, only
:class:`planning.interface.NavigationInterface`, which :class:`Simulation`
implements.

- :mod:`navlevel.world`: walls from the map (openings for arcs, shared walls
  built once), one pybullet client per simulation (DIRECT unless ``gui``),
  fixed step 1/240 s.
- The robot: a **kinematic** differential-drive model, a cylinder of radius
  0.25 m whose pose is integrated exactly from the wheel speeds in the
  simulation loop and written to pybullet. Why not velocity-controlled wheel
  joints: measured, a kinematic robot runs about 3x faster (55,000 against
  17,000 physics steps per second) and it is exactly reproducible, while
  wheels on a floor add contact dynamics the paper's level does not need.
  Contacts (the bumper) are computed on the swept poses against the boxes and
  discs that pybullet holds; the robot stops before the step that would touch.
- :mod:`navlevel.sensors`: 16 sonars x 5 rays in one ``rayTestBatch``, 0.05-5 m,
  Gaussian noise ``0.01 + 0.01 r`` m, read at 10 Hz.
- :mod:`navlevel.controller`: path following through the area specifications,
  VFH+-style free-direction obstacle avoidance, slowing near obstacles,
  0.7 m/s at most.
- :mod:`navlevel.sim`: the loop and the navigation shell (states, failure
  descriptions, smart and dumb levels, restart rules).
- :mod:`navlevel.people`, :mod:`navlevel.events`: crowds, fixed and low
  obstacles, the emergency button, missed landmarks.
- :mod:`navlevel.perception`: ``perceive_fixed_obstacle`` and ``perceive_crowding``
  from sonar echoes only.

Everything random comes from one seeded ``numpy`` generator family: one
scenario and one seed give a bit-identical trajectory.

``python -m navlevel`` (or :func:`demo_main`) drives the robot from the
reception to the printer room of the IRST map and prints what happened.
"""

from .events import Crowd, EmergencyStop, FixedObstacle, LandmarkMiss
from .sim import NAVLEVELS, Simulation

__all__ = [
    "Simulation",
    "FixedObstacle",
    "Crowd",
    "EmergencyStop",
    "LandmarkMiss",
    "NAVLEVELS",
    "demo_main",
]


def demo_main(argv=None) -> int:
    """Drive reception -> printer_room on the IRST map and print what happened."""
    from .demo import main

    return main(argv)

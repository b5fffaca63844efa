"""The navigation level of tacnav: a pybullet-simulated robot behind the navigation-planning interface.

This is the paper's "lower level": the reasoner never sees pybullet, only
:class:`planning.interface.NavigationInterface`, which :class:`Simulation`
implements::

    from navlevel import Simulation, FixedObstacle, Crowd, EmergencyStop, LandmarkMiss
    sim = Simulation(m, start="reception", seed=7, navlevel="smart", gui=False,
                     events=[FixedObstacle(arc=("x_wc", "west_n1"), where=0.3)])
    sim.start_navigation(path); sim.wait_navigation()
    sim.query_state(), sim.query_failure_description()   # failure, obstacle(x_wc,west_n1)

Design, module by module:

- :mod:`navlevel.world`: walls from the map (boxes 2.5 m high, 0.1 m
  thick, centred on the area boundaries; openings for arcs: the whole shared
  boundary for ``open``, a door-width gap for ``door``; boundaries shared by
  two areas merged and built once), held as a few static triangle meshes (one
  per 48 m tile). One ``BulletClient`` per simulation (DIRECT unless ``gui``);
  no physics is stepped (nothing is dynamic); "pybullet build time" and
  "argv[0]=" are silenced.
- The robot: a **kinematic** differential-drive model, a cylinder of radius
  0.25 m whose pose is integrated exactly from the wheel speeds in the
  simulation loop. Why not velocity-controlled wheel joints: measured, a
  kinematic robot runs about 3x faster (55,000 against 17,000 physics steps per
  second), it is exactly reproducible, and wheels on a floor add contact
  dynamics the paper's level does not need. Contacts (the bumper) are computed
  on the swept poses against the boxes and discs pybullet holds; the robot
  stops before the step that would touch, so it never ends inside anything.
  Odometry from the wheel speeds with 1 % noise.
- :mod:`navlevel.sensors`: 16 sonars x 5 rays (25 degree cones) in one
  ``rayTestBatch``, 0.05-5 m, Gaussian noise ``0.01 + 0.01 r`` m, read at 10 Hz.
- :mod:`navlevel.controller`: path following through the area specifications
  of :func:`planning.interface.path_to_areas` (through each passage; doors in
  two stages), **VFH+-style** free-direction obstacle avoidance (binary polar
  histogram of echoes enlarged by the robot's radius), slowing near obstacles,
  0.7 m/s at most (reception to printer_room, 25 m, in about 35 s).
- :mod:`navlevel.sim`: the 10 Hz loop and the navigation shell: states and
  failure descriptions (``obstacle`` after 6 s without progress, ``bumper``,
  ``emergency_stop``, ``lost``), the **smart** (self-monitoring) and **dumb**
  levels, restart rules, position with 0.1 m hysteresis, history since the
  start.
- :mod:`navlevel.events`: fixed obstacles (blocking by default, smaller with a
  size, invisible to the sonar below 0.3 m), crowds, the emergency button,
  missed landmarks at crosses (straight on instead of turning; the wrong side's
  exit where there is no straight one).
- :mod:`navlevel.faults`: the robot's own faults, each a probability: missed
  landmarks at any cross it passes, wrong turns, odometry drift growing with
  the distance driven between landmarks.
- :mod:`navlevel.people`: people (r = 0.3 m) milling about in an area at 5 Hz,
  stepping aside for 20 s when the robot beeps (everyone within 5 m).
- :mod:`navlevel.perception`: ``perceive_fixed_obstacle`` and ``perceive_crowding``
  from sonar echoes only (compared with the map's walls, tracked over a 1 s
  window); accuracy measured by ``bench/perception.py``.

Everything random comes from one seeded ``numpy`` generator family (separate
streams for sonar, people, landmarks, odometry and faults): one scenario and one seed
give a bit-identical trajectory, and several simulations in one process do not
interfere.

``python -m navlevel`` (or :func:`demo_main`) drives the robot from the
reception to the printer room of the IRST map and prints what happened.
"""

from .events import Crowd, EmergencyStop, FixedObstacle, LandmarkMiss
from .faults import Faults
from .sim import NAVLEVELS, Simulation

__all__ = [
    "Simulation",
    "FixedObstacle",
    "Crowd",
    "EmergencyStop",
    "LandmarkMiss",
    "Faults",
    "NAVLEVELS",
    "demo_main",
]


def demo_main(argv=None) -> int:
    """Drive reception -> printer_room on the IRST map and print what happened (``python -m navlevel``)."""
    from .demo import main

    return main(argv)

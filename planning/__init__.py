"""The planning level of tacnav: the map, the library of planners, the interface.

Everything is re-exported flat: ``from planning import load_map, shortest_path``.
"""

from .errors import *  # noqa: F401,F403
from .experience import ExperienceError, ExperienceStore, Session
from .generate import *  # noqa: F401,F403
from .map import *  # noqa: F401,F403
from .moves import *  # noqa: F401,F403
from .planners import *  # noqa: F401,F403
from .transforms import *  # noqa: F401,F403
from . import errors, generate, map, moves, planners, transforms  # noqa: E402  (for __all__ below)

__all__ = (
    list(errors.__all__)
    + list(map.__all__)
    + ["ExperienceError", "ExperienceStore", "Session"]
    + list(planners.__all__)
    + list(transforms.__all__)
    + list(moves.__all__)
    + list(generate.__all__)
)

"""The planning level of tacnav: the map, the library of planners, the interface.

Everything is re-exported flat: ``from planning import load_map, shortest_path``.
"""

from .errors import *  # noqa: F401,F403
from .errors import __all__ as _errors_all
from .map import *  # noqa: F401,F403
from .map import __all__ as _map_all

__all__ = list(_errors_all) + list(_map_all)

from .experience import ExperienceError, ExperienceStore, Session  # noqa: E402

__all__ += ["ExperienceError", "ExperienceStore", "Session"]

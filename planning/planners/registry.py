"""The registry of planners: each planner's function by the name the strategies use.

>>> get_planner("shortest_path").__name__
'shortest_path'
"""

from __future__ import annotations

from typing import Callable

from ..errors import UnknownPlanner
from .constrained import (
    ord_constrained_paths,
    shortest_ord_constrained_path,
    shortest_unord_constrained_path,
    unord_constrained_paths,
)
from .paths import all_paths
from .shortest import easiest_path, least_cost_path, least_crowded_path, shortest_path, shortest_path_avoiding

__all__ = ["PLANNERS", "get_planner"]

#: Every planner, by name (the names the strategies use).
PLANNERS: dict[str, Callable] = {
    f.__name__: f
    for f in (
        shortest_path,
        shortest_path_avoiding,
        least_crowded_path,
        easiest_path,
        least_cost_path,
        all_paths,
        ord_constrained_paths,
        unord_constrained_paths,
        shortest_ord_constrained_path,
        shortest_unord_constrained_path,
    )
}


def get_planner(name: str) -> Callable:
    """The planner registered under ``name``; :class:`UnknownPlanner` (naming the known ones) otherwise.

    >>> get_planner("fastest_path")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    planning.errors.UnknownPlanner: unknown planner 'fastest_path' (known: all_paths, easiest_path, ...)
    """
    try:
        return PLANNERS[name]
    except (KeyError, TypeError):
        raise UnknownPlanner(name, PLANNERS) from None

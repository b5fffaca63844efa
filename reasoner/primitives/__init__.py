"""The primitives: the Python bodies of the foreign predicates a strategy calls.

One module per group, each primitive declared next to its function with
:func:`~reasoner.primitives.registry.primitive` (the one registry):

=====================  ============================================================
:mod:`.map`            the map: node and arc queries, failure descriptions, beliefs
:mod:`.experience`     what experience says about an arc (passes, failures, probability)
:mod:`.planners`       the library of planners (:mod:`planning.planners`)
:mod:`.transforms`     path transformations and move operations
:mod:`.navigation`     the navigation-planning interface: commands and queries
:mod:`.registry`       :class:`Primitive`, the decorator, :data:`PRIMITIVES`
:mod:`.context`        the :class:`Context` every primitive receives first
=====================  ============================================================

Importing this package fills :data:`PRIMITIVES` (in the order above, which is
the order of the documentation). Nothing here talks to SWI-Prolog: the bridge
(:mod:`reasoner.bridge`) reads the arguments, calls these functions and builds
their answers.
"""

from . import map, experience, planners, transforms, navigation  # noqa: F401  (each fills the registry, in this order)
from .registry import BY_KEY, PRIMITIVES

__all__ = ["PRIMITIVES", "BY_KEY"]

"""The Prolog side of tacnav: the files the engine consults, in order.

=====================  ============================================================
``primitives.pl``      loaded into ``user``: the PlDoc header and the sandbox
                       declaration of every primitive (generated from the
                       registry), the error messages, ``help/1``, the engine's
                       helpers ``'$tacnav_query'/3`` and ``'$tacnav_consult'/2``
``tactics.pl``         module ``tactics``: the tactic language, the trace, runs
                       and limits, the strategy loader and vetter
``idioms.pl``          module ``idioms``: derived patterns built from the tacticals
=====================  ============================================================
"""

from pathlib import Path

__all__ = ["DIR", "PRIMITIVES_PL", "TACTICS_PL", "IDIOMS_PL", "FILES"]

DIR = Path(__file__).resolve().parent
PRIMITIVES_PL = DIR / "primitives.pl"
TACTICS_PL = DIR / "tactics.pl"
IDIOMS_PL = DIR / "idioms.pl"
#: the files with PlDoc headers a user may ask help/1 about, in load order
FILES = (PRIMITIVES_PL, TACTICS_PL, IDIOMS_PL)

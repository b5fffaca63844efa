"""The Prolog side of tacnav: the files the engine consults, in order.

=====================  ============================================================
``primitives.pl``      loaded into ``user``: the PlDoc header and the sandbox
                       declaration of every primitive (generated from the
                       registry), the error messages, ``help/1``, the engine's
                       helpers ``'$tacnav_query'/3`` and ``'$tacnav_consult'/2``
``messages.pl``        module ``tacnav_messages``: messages collected instead of
                       printed while a file loads (the one ``user:message_hook/3``)
``tactics.pl``         module ``tactics``: the tacticals, what a strategy sees;
                       it loads the three modules of the engine's plumbing:
``trace.pl``           module ``tactic_trace``: the trace store, terms as bounded text
``runs.pl``            module ``tactic_runs``: the wrapper of every tactic
                       application, runs of an entry point under limits
``loader.pl``          module ``strategy_loader``: strategy files loaded and vetted
``idioms.pl``          module ``idioms``: derived patterns built from the tacticals
=====================  ============================================================
"""

from pathlib import Path

__all__ = ["DIR", "PRIMITIVES_PL", "TACTICS_PL", "IDIOMS_PL", "FILES"]

DIR = Path(__file__).resolve().parent
PRIMITIVES_PL = DIR / "primitives.pl"
TACTICS_PL = DIR / "tactics.pl"
IDIOMS_PL = DIR / "idioms.pl"
#: every file, in load order (the engine consults PRIMITIVES_PL, TACTICS_PL and IDIOMS_PL; the others
#: are loaded by them); help/1 reads their PlDoc headers
FILES = tuple(DIR / f for f in ("messages.pl", "primitives.pl", "trace.pl", "loader.pl", "runs.pl", "tactics.pl",
                                "idioms.pl"))

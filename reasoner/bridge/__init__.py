"""The bridge between SWI-Prolog and Python: everything that talks to libswipl.

=====================  ============================================================
:mod:`.terms`          Prolog terms read and built through libswipl directly
:mod:`.engine`         the embedded engine: queries, consulting files, every
                       primitive of :mod:`reasoner.primitives` registered, Python
                       exceptions raised in Prolog as ISO error terms
=====================  ============================================================

The bridge imports the primitives (:mod:`reasoner.primitives`) and the planning
level's errors; it never imports :mod:`reasoner.run`, :mod:`reasoner.batch` or
:mod:`reasoner.cli`.
"""

"""One run: a scenario's three levels composed, and what the user gets to see.

=====================  ============================================================
:mod:`.scenario`       scenario files: read, checked, resolved (map, strategy, events)
:mod:`.strategy`       strategy files loaded and vetted; an entry point run under limits
:mod:`.runner`         :func:`~.runner.run_scenario`: one run and its output folder
:mod:`.display`        the trace as text and DOT (pure functions)
:mod:`.pictures`       the trajectory picture and the animation (matplotlib)
=====================  ============================================================
"""

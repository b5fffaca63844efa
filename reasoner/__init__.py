"""tacnav's strategical level: strategies in SWI-Prolog over the planning and navigation levels.

One package per concern (``docs/architecture.md`` draws them and what each may import):

=====================  ============================================================
:mod:`.primitives`     the Python bodies of the foreign predicates, and their registry
:mod:`.bridge`         SWI-Prolog: terms, the engine, readers and writers, errors
``prolog/``            the Prolog side: tactic language, trace, runs, loader, help
:mod:`.run`            one run: scenario files, strategies, the runner, display, pictures
:mod:`.batch`          many runs: families, plans, worker processes, results, summaries
:mod:`.cli`            the ``tacnav`` command, one module per sub-command
=====================  ============================================================
"""

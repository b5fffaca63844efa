"""Many runs: scenario families, plans, one process per run, results, summaries.

=====================  ============================================================
:mod:`.family`         scenario families: distributions to draw scenarios from
:mod:`.plan`           ``tacnav batch``: plan the runs, run them, record, summarise
:mod:`.pool`           the run processes: local (a fork server) or on a Dask cluster
:mod:`.worker`         one run process (``python -m reasoner.batch.worker``)
:mod:`.preload`        what the cold fork server imports once (never pyswip)
:mod:`.warm`           what the warm fork server loads once: the preload and a started engine
:mod:`.supervised`     one run in a supervised child process (``tacnav run``, ``replay``)
:mod:`.store`          the results: SQLite, CSV, run folders
:mod:`.summary`        success rates and times, per strategy and family (markdown, PNG)
=====================  ============================================================
"""

"""What the batch's *warm* fork server loads once: the preload, then a started Prolog engine.

A local batch forks each run's process from a fork server (:mod:`reasoner.batch.pool`).
The cold server (:mod:`reasoner.batch.preload`, ``tacnav batch --run-start cold``)
has the heavy Python modules imported and no engine: each run's process starts
its own (pyswip, SWI-Prolog, the primitives registered, tacnav's Prolog files
consulted: about 0.15-0.3 s a run). The warm server, the default, imports this
module: the same preload, and then the engine, started once and never used for a
run in the server. Each run's process is a fork of it, so each starts with a
*copy* of a fresh engine, exactly what a process that has just started one has;
nothing a run does (clauses asserted, flags set, hooks defined, modules loaded,
global variables, the trace store) reaches the server nor any other run, and a
crash, a hang, a cap or a halt ends only that run's process, as with a cold start.

Why a fork per run, not many runs in one process: measured on the IRST demo
(2 cores at a quiet moment, 10 runs each way, interleaved), a run made in a
process that made runs before took about 8 ms more than its in-run time, a run
forked from a warm engine about 30 ms more, and a run whose process starts its
engine about 0.2 s more (with the machine's load at 8, the batch's own figures:
about 70 ms warm, 0.5-0.8 s cold; BENCHMARKS.md, ``batch``). The 20 ms a run saved by re-use would buy isolation that cannot be had:
a trusted strategy is plain Prolog and can change any module (redefine a
tactical, add ``user:prolog_exception_hook/4``, which keeps the next runs' limits
away), set flags and operators, install signal handlers, change the working
directory; resetting all of that, or even noticing it, takes longer than the
fork. So the worker that lives long is the fork server, and every run still has
a process, and an engine state, of its own.

Safe to fork: SWI-Prolog runs no thread of its own here (9.0.4 as pyswip starts
it has ``gc_thread`` off, and a collector thread that another version runs is
stopped before the first fork; no alarm is scheduled before a run starts), and the server is
single-threaded Python (OpenBLAS's threads are forked today already, with their
``pthread_atfork`` handlers). Should the engine fail to start here, the server
goes on without it, and each run's process starts its own (a cold start). The
objects loaded here are frozen (``gc.freeze()``): a run's collections skip them,
so the pages a run shares with the server stay shared.
"""

from __future__ import annotations

import gc

from . import preload  # noqa: F401 - the heavy Python modules first, with pyswip kept out
from .worker import warm_engine

__all__ = ["started"]

#: Whether this process holds a started engine (False: each run's process starts its own).
started = warm_engine()
# What the server holds now is never freed: out of the collector's sight, a run's process
# does not touch (and so copy) the pages of these objects each time it collects.
gc.freeze()

"""The caps of a run's process: how much memory and CPU time one run may take.

A run that explodes (a strategy that builds a huge list, a planner asked for
millions of paths, a busy loop in a thread) must be that run's ``error``, never
the machine's: the kernel's OOM killer could as well pick the batch's parent or
the other runs. Every run process goes through
:func:`reasoner.batch.worker.execute` (``tacnav run``, ``tacnav replay``, each
batch run, locally or on a Dask worker), which first sets two caps on itself
(:func:`apply`) with ``setrlimit``; the process that started it is untouched.

**Memory** is ``RLIMIT_AS``, the run process's address space: an allocation
past the cap fails, Python raises ``MemoryError`` and SWI-Prolog a resource
error. The address space counts every mapping (heap, arrays, thread stacks,
shared libraries, regions reserved and not yet used), so it bounds what the
run can take from the machine, whatever allocates it (Python, numpy, pybullet,
SWI-Prolog). Measured on a 2-core machine, a run process needs about 350 MB of
it (``VmPeak``; 180 MB of it at the start: the preloaded modules), on the IRST
map as on the 300-area building; its resident memory stays below 140 MB.
``RLIMIT_DATA`` would leave out the libraries and the reserved regions but not
the allocations that matter, and a cgroup needs privileges the user may not
have: the address space is the bound that works everywhere (numpy's OpenBLAS
adds a thread with about 40 MB per core, counted by both). Default
(:func:`default_memory_limit`): the machine's memory (or its cgroup's
``memory.max``, if lower) less :data:`PARENT_MARGIN` for the batch's parent
and the system, shared among the runs made at once, at least
:data:`MIN_DEFAULT_MEMORY`; on a Dask worker, the worker's own
``memory_limit`` shared among its threads. The Prolog stacks are sized under
the cap (:func:`reasoner.batch.worker.arm_engine`: ``stack_limit`` at most half of what the process
has left when the engine starts, and never above SWI-Prolog's own 1 GB), so
that a Prolog blow-up is a clean resource error and not a failed ``malloc``.

**CPU time** is ``RLIMIT_CPU`` (whole seconds, the process's threads together):
at the soft limit the kernel sends SIGXCPU, which aborts the run inside the
engine (as its wall-clock limit does: a strategy cannot catch it; a busy
Python primitive is aborted when it returns); :data:`CPU_GRACE` CPU seconds
later the hard limit kills the process. Default (:func:`default_cpu_limit`):
the run's wall-clock limit plus the hard timeout's grace, which a
single-threaded run cannot reach before its hard timeout: it bounds a run
whose threads burn more CPU than wall time.

A run that reaches a cap ends as ``error`` with the cap as its reason,
``memory_limit(2.0 GB)`` or ``cpu_limit(30 s)`` (:func:`memory_reason`,
:func:`cpu_reason`): written by the run's process where it can (a
``MemoryError``, a Prolog resource error, SIGXCPU in the engine), else by the
process that started it, from how the run's process died (:func:`death_reason`).

Sizes are written ``2G``, ``500M``, ``1.5GB``, ``512MiB``; the units are powers
of 1024 (as for ``ulimit``, Slurm and Docker); ``none`` means no cap.

Examples
--------
>>> parse_size("2G"), parse_size("500M"), parse_size("1.5GB") == 3 * 2**29, parse_size("none")
(2147483648, 524288000, True, 0)
>>> memory_reason(parse_size("2G")), memory_reason(parse_size("500M")), cpu_reason(30)
('memory_limit(2.0 GB)', 'memory_limit(500 MB)', 'cpu_limit(30 s)')
>>> parse_size("2000")
Traceback (most recent call last):
...
reasoner.batch.caps.CapError: --memory-limit: '2000' has no unit: write a size like 2G, 500M or 1.5GB (or none)
"""

from __future__ import annotations

import math
import os
import re
import resource
import signal
import sys
from pathlib import Path

from planning.errors import RunError

from reasoner.run.runner import DEFAULT_LIMITS

__all__ = [
    "HARD_TIMEOUT_GRACE",
    "CapError",
    "CapExceeded",
    "parse_size",
    "parse_cpu",
    "format_size",
    "memory_reason",
    "cpu_reason",
    "cap_kind",
    "machine_memory",
    "default_memory_limit",
    "default_cpu_limit",
    "resolve",
    "apply",
    "address_space",
    "cpu_seconds",
    "death_reason",
    "PARENT_MARGIN",
    "MIN_DEFAULT_MEMORY",
    "MIN_MEMORY",
    "MAX_MEMORY",
    "MAX_CPU",
    "CPU_GRACE",
    "START_HEADROOM",
    "EXIT_MEMORY",
]

#: Extra seconds past the wall limit before the run's process is killed (a run stuck
#: inside Python, where the engine's limits cannot reach it); also the CPU cap's margin.
HARD_TIMEOUT_GRACE = 30.0
#: Memory left to the batch's parent, its fork server and the system, bytes.
PARENT_MARGIN = 1 << 30
#: The default memory cap is never below this, bytes (a run needs about 350 MB of address space).
MIN_DEFAULT_MEMORY = 1 << 30
#: The smallest ``--memory-limit`` accepted, bytes (a cap below what a run needs to start is the run's error).
MIN_MEMORY = 1 << 20
#: The largest ``--memory-limit`` accepted, bytes (1024 TB).
MAX_MEMORY = 1 << 50
#: The largest ``--cpu-limit`` accepted, seconds (a day).
MAX_CPU = 86_400
#: CPU seconds between the soft limit (SIGXCPU: the run is aborted) and the hard one (the kernel's SIGKILL).
CPU_GRACE = 5
#: A run process must have at least this much address space left under its cap when it starts, bytes.
START_HEADROOM = 64 << 20
#: The exit status of a run process that ran out of memory before it could write its result.
EXIT_MEMORY = 86

_UNITS = {"K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}
_SIZE = re.compile(r"\s*(?P<n>[0-9]+(?:\.[0-9]*)?|\.[0-9]+)\s*(?P<u>[KMGT])?(?:I?B)?\s*", re.IGNORECASE)
_NONE = ("none", "unlimited")
#: What a run process's log says when an allocation failed in C or C++ code that could not raise.
_OUT_OF_MEMORY = ("MemoryError", "std::bad_alloc", "Cannot allocate memory", "Could not allocate memory",
                  "out of memory")


class CapError(RunError):
    """A cap given as an option or in a specification is not one (bad input)."""

    kind = "cap"


class CapExceeded(RunError):
    """A run process is over its cap before its run starts: ``reason`` is the cap, ``detail`` says why."""

    kind = "cap"

    def __init__(self, reason: str, detail: str):
        self.reason = reason
        self.detail = detail
        super().__init__(f"{reason}: {detail}")


def parse_size(text, what: str = "--memory-limit") -> int:
    """Bytes from a size like ``2G``, ``500M``, ``1.5GB`` or ``512MiB`` (powers of 1024); ``none`` is 0.

    A number without a unit is refused (``2000`` bytes is never meant), and so is
    a size below :data:`MIN_MEMORY` or above :data:`MAX_MEMORY`.
    """
    s = str(text).strip()
    if s.lower() in _NONE:
        return 0
    m = _SIZE.fullmatch(s)
    if m is None:
        raise CapError(f"{what}: {text!r} is not a size like 2G, 500M or 1.5GB (or none)")
    if m["u"] is None:
        raise CapError(f"{what}: {text!r} has no unit: write a size like 2G, 500M or 1.5GB (or none)")
    n = float(m["n"]) * _UNITS[m["u"].upper()]
    if not MIN_MEMORY <= n <= MAX_MEMORY:
        raise CapError(f"{what}: {text!r} must be from 1M to 1024T")
    return int(n)


def parse_cpu(text, what: str = "--cpu-limit") -> int:
    """Whole seconds of CPU time from ``30`` (1 to :data:`MAX_CPU`); ``none`` is 0.

    >>> parse_cpu("30"), parse_cpu("none")
    (30, 0)
    >>> parse_cpu("2.5")
    Traceback (most recent call last):
    ...
    reasoner.batch.caps.CapError: --cpu-limit: must be a whole number of seconds from 1 to 86400 (or none), not '2.5'
    """
    s = str(text).strip()
    if s.lower() in _NONE:
        return 0
    if not re.fullmatch(r"[0-9]+", s) or not 1 <= int(s) <= MAX_CPU:
        raise CapError(f"{what}: must be a whole number of seconds from 1 to {MAX_CPU} (or none), not {text!r}")
    return int(s)


def format_size(n: int) -> str:
    """``2.0 GB`` from 2**31, ``500 MB`` from 500 * 2**20 (powers of 1024)."""
    if n >= 1 << 30:
        return f"{n / (1 << 30):.1f} GB"
    if n >= 1 << 20:
        return f"{n / (1 << 20):.0f} MB"
    return f"{n / (1 << 10):.0f} KB"


def memory_reason(n: int) -> str:
    """The reason of a run that reached a memory cap of ``n`` bytes: ``memory_limit(2.0 GB)``."""
    return f"memory_limit({format_size(n)})"


def cpu_reason(seconds: int) -> str:
    """The reason of a run that reached a CPU cap of ``seconds``: ``cpu_limit(30 s)``."""
    return f"cpu_limit({int(seconds)} s)"


def cap_kind(reason) -> str | None:
    """``"memory"`` or ``"cpu"`` when a run's reason says it reached that cap, else None.

    >>> cap_kind("memory_limit(2.0 GB)"), cap_kind("cpu_limit(30 s)"), cap_kind("no_path")
    ('memory', 'cpu', None)
    """
    text = str(reason or "")
    if re.match(r"memory_limit\([0-9.]+ [KMG]B\)", text):
        return "memory"
    if re.match(r"cpu_limit\([0-9]+ s\)", text):
        return "cpu"
    return None


# -- defaults ------------------------------------------------------------------------


def machine_memory() -> int:
    """The memory of this machine, bytes: physical memory, or the cgroup's ``memory.max`` if lower."""
    total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    for f in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            text = Path(f).read_text().strip()
        except OSError:
            continue
        if text.isdigit():
            total = min(total, int(text))
    return total


def _dask_share() -> int | None:
    """On a Dask worker with a memory limit: that limit shared among its threads."""
    if "distributed" not in sys.modules:
        return None
    try:
        from distributed import get_worker

        w = get_worker()
    except (ImportError, ValueError, AttributeError):
        return None
    limit = getattr(getattr(w, "memory_manager", None), "memory_limit", None)
    threads = getattr(getattr(w, "state", None), "nthreads", None) or 1
    return int(limit) // threads if limit else None


def default_memory_limit(workers: int = 1) -> int:
    """The memory cap of a run when none is given, bytes (see the module doc).

    On a Dask worker with a ``memory_limit``, that limit shared among the worker's
    threads; else ``(machine_memory() - PARENT_MARGIN) / workers``. Never below
    :data:`MIN_DEFAULT_MEMORY`.
    """
    share = _dask_share()
    if share is None:
        share = (machine_memory() - PARENT_MARGIN) // max(1, int(workers))
    return max(MIN_DEFAULT_MEMORY, share) >> 20 << 20  # whole MB


def default_cpu_limit(wall_limit: float) -> int:
    """The CPU cap of a run when none is given, seconds: its wall-clock limit plus the hard timeout's grace."""
    return min(MAX_CPU + int(HARD_TIMEOUT_GRACE), math.ceil(float(wall_limit)) + int(HARD_TIMEOUT_GRACE))


def resolve(spec: dict, workers: int = 1) -> dict:
    """The caps of the run of ``spec`` on this machine: ``{"memory": bytes, "cpu": seconds}``, None for no cap.

    ``spec["memory_limit"]`` and ``spec["cpu_limit"]`` are what was asked (None:
    the default; 0: no cap); ``workers`` is how many runs this machine makes at once.
    """
    mem = spec.get("memory_limit")
    cpu = spec.get("cpu_limit")
    if mem is None:
        mem = default_memory_limit(workers)
    if cpu is None:
        cpu = default_cpu_limit(spec.get("wall_limit") or DEFAULT_LIMITS.wall)
    return {"memory": int(mem) or None, "cpu": int(cpu) or None}


# -- in the run's process --------------------------------------------------------------


def _status(field: str, pid="self") -> int | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def address_space() -> int:
    """This process's address space now, bytes (``VmSize``; 0 where /proc has none)."""
    return _status("VmSize") or 0


def apply(caps: dict) -> None:
    """Set ``caps`` (from :func:`resolve`) on this process: the first thing a run process does.

    Raises :class:`CapExceeded` (and sets nothing) when the process already uses
    more address space than its memory cap leaves room for
    (:data:`START_HEADROOM`): its run cannot start.
    """
    mem, cpu = caps.get("memory"), caps.get("cpu")
    if mem:
        used = address_space()
        if used + START_HEADROOM > mem:
            raise CapExceeded(memory_reason(mem), f"the run's process already uses {format_size(used)} of "
                              f"address space when it starts, and needs {format_size(START_HEADROOM)} more at "
                              f"least: its run cannot start under a memory cap of {format_size(mem)}")
        _lower(resource.RLIMIT_AS, mem, mem)
    if cpu:
        signal.signal(signal.SIGXCPU, signal.SIG_DFL)  # until the engine's handler: the process ends
        _lower(resource.RLIMIT_CPU, cpu, cpu + CPU_GRACE)


def _lower(which, soft: int, hard: int) -> None:
    old_soft, old_hard = resource.getrlimit(which)
    if old_hard != resource.RLIM_INFINITY:
        hard = min(hard, old_hard)
        soft = min(soft, hard)
    resource.setrlimit(which, (soft, hard))


# -- in the process that started the run -------------------------------------------------


_TICK = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def cpu_seconds(pid: int) -> float | None:
    """The CPU time process ``pid`` has used so far (user + system, all its threads); None if unknown."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        fields = stat[stat.rindex(")") + 2:].split()
        return (int(fields[11]) + int(fields[12])) / _TICK
    except (OSError, ValueError, IndexError):
        return None


def death_reason(caps: dict, code: int, *, cpu_seen: float | None = None, log_tail: str = "") -> str | None:
    """The cap a run process reached, from how it ended without a result; None if no cap explains it.

    ``code`` is its exit code (a signal is negative), ``cpu_seen`` the most CPU time
    it was seen to have used, ``log_tail`` the end of its output. SIGXCPU is the CPU
    cap's; SIGKILL is its hard limit's when the process was seen past the soft one;
    :data:`EXIT_MEMORY`, or a log that says an allocation failed, is the memory cap's.
    """
    mem, cpu = caps.get("memory"), caps.get("cpu")
    if cpu and (code == -signal.SIGXCPU or (code == -signal.SIGKILL and cpu_seen is not None
                                             and cpu_seen >= cpu)):
        return cpu_reason(cpu)
    if mem and (code == EXIT_MEMORY or (code != 0 and any(s in log_tail for s in _OUT_OF_MEMORY))):
        return memory_reason(mem)
    return None

"""Running the runs of a batch, each in a fresh process, locally or on a Dask cluster.

:class:`RunProcess` starts one run in a process of its own (its own session,
stdout and stderr in ``worker.log`` next to the run's files): forked from the
batch's fork server, which has the heavy modules imported and a Prolog engine
started (:mod:`reasoner.batch.warm`: each run process gets a copy of that fresh
engine), or only the modules (:mod:`reasoner.batch.preload`, ``--run-start cold``:
each run process initialises its own engine), or, for a Dask task and where there is no fork server, a fresh
``python -m reasoner.batch.worker``. Then it watches the process:
:meth:`RunProcess.poll` returns the result once the process has ended, and
kills it once it passes its hard timeout, which is then the run's result
(outcome ``timeout``). A process that ends without a result
file (a crash, ``halt/0``) gives outcome ``error`` with its exit status and the
end of its log. A forked process says when its result is written (a pipe); its
result is then taken at once and the next run started while it exits (it is
killed if it lingers :data:`EXIT_GRACE` seconds).

:func:`run_local` keeps up to ``workers`` such processes going and yields each
result as it comes; :func:`run_isolated` is one run from start to end, which is
what a Dask task does on a cluster worker (:func:`run_dask`).

A run that the infrastructure failed to make (its process could not be started;
its Dask task was lost with the scheduler, or failed :data:`DASK_RETRIES` + 1
times) is no result of the run: it comes back as :class:`Undone`, which the
batch does not record, so that the same batch later makes it.
"""

from __future__ import annotations

import contextlib
import importlib.machinery
import json
import logging
import math
import multiprocessing
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import uuid
from dataclasses import dataclass
from multiprocessing import forkserver
from pathlib import Path
from typing import Iterable, Iterator

from planning.errors import BatchError

from . import caps
from .worker import code_version, error_result, run_child

__all__ = [
    "RunProcess",
    "Undone",
    "ClusterError",
    "fork_server",
    "fork_context",
    "RUN_STARTS",
    "DEFAULT_RUN_START",
    "run_isolated",
    "run_local",
    "check_scheduler_address",
    "connect_dask",
    "close_client",
    "run_dask",
    "POLL_INTERVAL",
    "LOG_TAIL",
    "CPU_WATCH",
    "DASK_RETRIES",
    "CONNECT_TIMEOUT",
    "EXIT_GRACE",
]

#: How often the pool looks at its processes where it cannot wait on them (no pidfd), seconds.
POLL_INTERVAL = 0.05
#: How many characters of a dead worker's log go into its trace.
LOG_TAIL = 4000
#: How often the pool looks at the CPU time of processes with a CPU cap, seconds (see
#: :func:`reasoner.batch.caps.death_reason`: the cap's hard limit kills with SIGKILL).
CPU_WATCH = 1.0
#: How many more times a Dask task that failed (its worker lost, the task raised) is
#: submitted while the scheduler is still there, before its run is left undone.
DASK_RETRIES = 2
#: Seconds a run's process may take to exit once its result is taken, before it is killed.
EXIT_GRACE = 10.0
#: Seconds to wait for a Dask scheduler to answer.
CONNECT_TIMEOUT = 10.0


@dataclass(frozen=True)
class Undone:
    """What a run pool yields instead of a result for a run that the infrastructure
    failed to make: not the run's outcome, never recorded; ``reason`` says what failed."""

    reason: str


class ClusterError(BatchError, RuntimeError):
    """The Dask scheduler cannot be reached."""


class RunProcess:
    """One run in its own process (see the module docstring).

    Parameters
    ----------
    spec : dict
        The run specification (:meth:`reasoner.batch.plan.RunSpec.to_dict`), with ``out_dir`` set.
    hard_timeout : float
        Wall seconds after which the process is killed and the run recorded as ``timeout``.
    forkserver : multiprocessing context, optional
        Fork the process from this fork server (:func:`fork_server`), or from this
        process with a plain ``fork`` context (:func:`fork_context`); without it, start
        a fresh interpreter.
    log : bool
        Send the process's output to ``worker.log`` in the run's folder (the default);
        with False it goes where this process's own output goes (``tacnav run`` shows
        the steps on the terminal as they happen), its standard error through this
        process, which keeps the end of it (it tells a failed ``malloc`` under the
        memory cap, see :func:`reasoner.batch.caps.death_reason`).
    workers : int
        How many runs this machine makes at once: the default memory cap is the
        machine's memory shared among them (:func:`reasoner.batch.caps.resolve`; the caps
        travel in ``spec["caps"]``, and the process sets them on itself).
    """

    def __init__(self, spec: dict, hard_timeout: float, *, forkserver=None, log: bool = True, workers: int = 1,
                 ahead: bool = False):
        self.forkserver = forkserver
        self.original = spec  # as given: what run_local yields back
        self.spec = dict(spec)
        self.hard_timeout = float(hard_timeout)
        out = Path(self.spec["out_dir"])
        out.mkdir(parents=True, exist_ok=True)
        self.result_path = out / "batch_result.json"
        self.spec["result_path"] = str(self.result_path)
        self.spec["parent_pid"] = os.getpid()
        self.caps = self.spec["caps"] = caps.resolve(self.spec, workers)
        self.cpu_seen: float | None = None  # the most CPU time the process was seen to use
        self.log_path = out / "worker.log" if log else None
        self.spec["log_path"] = str(self.log_path) if log else None
        self.proc: subprocess.Popen | None = None
        self.child = None  # the multiprocessing.Process, when started from the fork server
        self.started = None
        self.pidfd: int | None = None  # readable once the process has ended (Linux >= 5.3)
        self.relay: int | None = None  # with log=False: the read end of the process's standard error
        self.ready = None  # forked processes: told once the result file is written (worker.run_child)
        self.ahead = bool(ahead and forkserver is not None)  # made ahead of its turn: waits for release()
        self.go = None  # with ahead: tells the process that its turn has come
        self.exiting = False  # the result was taken before the process had ended (see poll)
        self._relayed = b""  # the end of what came through it

    @property
    def run_id(self) -> str:
        return self.spec["run_id"]

    def start(self) -> "RunProcess":
        """Start the worker process."""
        for stale in (self.result_path, self.result_path.with_name(self.result_path.name + ".tmp")):
            stale.unlink(missing_ok=True)  # a run killed before must not lend its result
        err = None
        if self.log_path is None:
            self.relay, err = os.pipe()
            os.set_blocking(self.relay, False)
            self.spec["stderr_fd"] = err
        try:
            return self._start(err)
        finally:
            if err is not None:
                os.close(err)  # the child has its own copy

    def _start(self, err: int | None) -> "RunProcess":
        if self.forkserver is not None:
            self.ready, told = self.forkserver.Pipe(duplex=False)
            turn = None
            if self.ahead:
                turn, self.go = self.forkserver.Pipe(duplex=False)
            self.child = self.forkserver.Process(target=run_child, args=(self.spec, told, turn), name=self.run_id)
            try:
                with _worker_as_main():
                    self.child.start()
            finally:
                told.close()  # the child has its own ends
                if turn is not None:
                    turn.close()
            if not self.ahead:
                self.started = time.monotonic()
            return self
        env = dict(os.environ, PYTHONUNBUFFERED="1", MPLBACKEND="Agg")
        with (self.log_path.open("wb") if self.log_path else contextlib.nullcontext()) as log:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "reasoner.batch.worker"],
                stdin=subprocess.PIPE, stdout=log, stderr=subprocess.STDOUT if log else err,
                start_new_session=True, env=env, cwd=os.getcwd(),
            )
        self.started = time.monotonic()
        try:
            self.pidfd = os.pidfd_open(self.proc.pid)
        except (AttributeError, OSError):
            self.pidfd = None
        try:
            self.proc.stdin.write(json.dumps(self.spec).encode())
            self.proc.stdin.close()
        except BrokenPipeError:
            pass  # died at once: poll() reports it
        return self

    @property
    def wait_fd(self) -> int | None:
        """A file descriptor that becomes readable when the process ends (None if there is none)."""
        return self.child.sentinel if self.child is not None else self.pidfd

    def release(self) -> "RunProcess":
        """Give a process made ahead its turn: it starts its run now (its hard timeout counts from now)."""
        self.started = time.monotonic()
        if self.go is not None:
            try:
                self.go.send_bytes(b"go")
            except OSError:  # it died while it waited: poll() tells how
                pass
            self.go.close()
            self.go = None
        return self

    @property
    def ready_fd(self) -> int | None:
        """A file descriptor that becomes readable once the result is written (None if there is none)."""
        return self.ready.fileno() if self.ready is not None and not self.ready.closed else None

    def _result_ready(self) -> bool:
        if self.ready is None or self.ready.closed:
            return False
        try:
            return self.ready.poll() and self.ready.recv_bytes() == b"done"
        except (EOFError, OSError):  # the process ended (or died) without saying it: wait for its end
            self.ready.close()
            return False

    @property
    def time_left(self) -> float:
        """Wall seconds until the hard timeout (a process made ahead and not yet released has no clock)."""
        if self.started is None:
            return math.inf
        return self.hard_timeout - (time.monotonic() - self.started)

    def close(self) -> None:
        """Release the process's pidfd and what relays its standard error."""
        if self.pidfd is not None:
            os.close(self.pidfd)
            self.pidfd = None
        if self.relay is not None:
            self._pass_on()
            os.close(self.relay)
            self.relay = None
        if self.ready is not None:
            self.ready.close()
        if self.go is not None:
            self.go.close()
            self.go = None

    def _pass_on(self) -> None:
        """Copy what the process wrote to its standard error so far to this process's."""
        if self.relay is None:
            return
        while True:
            try:
                data = os.read(self.relay, 65536)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                return
            if not data:
                return
            self._relayed = (self._relayed + data)[-LOG_TAIL:]
            try:
                sys.stderr.flush()
                os.write(sys.stderr.fileno(), data)
            except (OSError, ValueError, AttributeError):  # no usable stderr here: keep the tail only
                pass

    def _exitcode(self) -> int | None:
        if self.child is not None:
            return self.child.exitcode
        return self.proc.poll()

    @property
    def pid(self) -> int | None:
        return self.child.pid if self.child is not None else (self.proc.pid if self.proc is not None else None)

    def _watch_cpu(self) -> None:
        """Note the CPU time the process has used (to tell its CPU cap's SIGKILL from another)."""
        if self.caps.get("cpu") and self.pid is not None:
            seen = caps.cpu_seconds(self.pid)
            if seen is not None:
                self.cpu_seen = max(self.cpu_seen or 0.0, seen)

    def kill(self) -> None:
        """Kill the process and its process group (no-op when it has ended)."""
        if self.child is not None:
            if self.child.exitcode is None:
                try:
                    os.killpg(self.child.pid, signal.SIGKILL)  # the child leads its own session
                except (ProcessLookupError, PermissionError):
                    self.child.kill()
                self.child.join()
            return
        if self.proc is None or self.proc.poll() is not None:
            return
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            self.proc.kill()
        self.proc.wait()

    def _tail(self) -> str:
        if self.log_path is None:
            self._pass_on()
            return self._relayed.decode(errors="replace")
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return ""
        return text[-LOG_TAIL:]

    def poll(self) -> dict | None:
        """The run's result once it has ended (or been killed), else None."""
        self._watch_cpu()
        self._pass_on()
        code = self._exitcode()
        if code is None and self._result_ready():  # written, flushed: the process has only its exit left
            try:
                result = json.loads(self.result_path.read_text())
            except (OSError, ValueError):
                result = None  # never half-written (worker.write_result): wait for the end and see
            if result is not None:
                self.exiting = True
                self.result_path.unlink(missing_ok=True)
                return result
        if code is None:
            if self.time_left >= 0:
                return None
            self.kill()
            return error_result(
                self.spec, "timeout",
                f"killed after {self.hard_timeout:g} s of wall time without a result (hard timeout)",
                self._tail(),
            )
        try:
            result = json.loads(self.result_path.read_text())
        except (OSError, ValueError):
            how = f"killed by signal {-code}" if code < 0 else f"exited with code {code}"
            tail = self._tail()
            cap = caps.death_reason(self.caps, code, cpu_seen=self.cpu_seen, log_tail=tail)
            if cap is not None:  # it reached a cap where it could not write its own result
                how = f"was killed by {signal.Signals(-code).name}" if code < 0 else how
                return error_result(self.spec, "error", cap,
                                    f"(no trace: the run's process {how} at its cap {cap}; its trace "
                                    f"was lost with it)\n{tail}".rstrip("\n"))
            return error_result(self.spec, "error", f"worker process {how} without a result", tail)
        self.result_path.unlink(missing_ok=True)  # handed over: result.json and trace.txt stay
        return result


def run_isolated(spec: dict, hard_timeout: float, *, context=None, log: bool = True, workers: int = 1) -> dict:
    """Make one run in a fresh process, wait for it, and return its result.

    With ``spec["out_dir"]`` None the run's files go to a temporary folder that is
    removed afterwards (a Dask worker on another machine keeps no files).
    ``context``, ``log`` and ``workers`` are :class:`RunProcess`'s ``forkserver``,
    ``log`` and ``workers`` (``tacnav run`` and ``tacnav replay``: forked from the
    command's process, output on the terminal; on a Dask worker, the default memory
    cap is the worker's ``memory_limit`` shared among its threads). An interrupt
    (Ctrl-C) kills the process.
    """
    spec = dict(spec)
    tmp = None
    if not spec.get("out_dir"):
        tmp = tempfile.mkdtemp(prefix=f"tacnav-{spec['run_id']}-")
        spec["out_dir"] = tmp
    rp = RunProcess(spec, hard_timeout, forkserver=context, log=log, workers=workers).start()
    try:
        while True:
            result = rp.poll()
            if result is not None:
                return result
            _wait_any([rp])
    finally:
        rp.kill()
        rp.close()
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)


def fork_context():
    """The ``multiprocessing`` context that forks run processes straight from this process.

    For a single run (``tacnav run``, ``tacnav replay``) from a process that has
    never imported pyswip: the child starts with this process's modules loaded and
    initialises its own Prolog engine. None where there is no ``fork``.
    """
    if "pyswip" in sys.modules:  # an engine must never be inherited through a fork
        return None
    try:
        return multiprocessing.get_context("fork")
    except ValueError:
        return None


@contextlib.contextmanager
def _worker_as_main():
    """Keep a forked run process from importing the caller's main module.

    multiprocessing re-imports the parent's ``__main__`` in every child it starts: the
    caller's script (run again if it lacks an ``if __name__ == "__main__"`` guard), or
    nothing importable at all for a script read from stdin. It skips that for a main
    module named ``*.__main__``; for the moment of the start, the parent's main module
    carries such a name (the child needs nothing from it: its target is
    :func:`reasoner.batch.worker.run_child`).
    """
    main = sys.modules["__main__"]
    had = "__spec__" in main.__dict__
    saved = main.__dict__.get("__spec__")
    main.__spec__ = importlib.machinery.ModuleSpec("tacnav_batch_run.__main__", None)
    try:
        yield
    finally:
        if had:
            main.__spec__ = saved
        else:
            del main.__spec__


_server_version: str | None = None  # code_version() when this process's fork server started
_server_start: str | None = None  # and its kind: "warm" or "cold"

#: How a run's process can start (``tacnav batch --run-start``): forked from a fork server
#: that has the Prolog engine started (:mod:`reasoner.batch.warm`), or one that has only the
#: Python modules imported (:mod:`reasoner.batch.preload`), each run starting its own engine.
RUN_STARTS = {"warm": "reasoner.batch.warm", "cold": "reasoner.batch.preload"}
#: The default of ``--run-start`` (see docs/batch.md, "Start-up", for the measurement).
DEFAULT_RUN_START = "warm"


def fork_server(start: str = DEFAULT_RUN_START):
    """The ``multiprocessing`` fork-server context that run processes are forked from.

    With ``start="warm"`` the server imports :mod:`reasoner.batch.warm`: the heavy
    modules and a started Prolog engine, which every run's process gets a copy of
    (a fork per run: nothing a run does reaches the server or another run); with
    ``"cold"`` it imports :mod:`reasoner.batch.preload` only (never pyswip: each run
    process initialises its own Prolog engine). The server lives as long as this
    process; when tacnav's sources have changed since it started (a long session),
    or another kind of start is asked, it is restarted, so that runs never use
    out-of-date modules. None where there is no fork server (not POSIX) or it
    cannot be restarted: run processes are then fresh interpreters.
    """
    global _server_version, _server_start
    if start not in RUN_STARTS:
        raise ValueError(f"unknown run start {start!r} (known: {', '.join(RUN_STARTS)})")
    try:
        ctx = multiprocessing.get_context("forkserver")
    except ValueError:
        return None
    now = code_version()
    if _server_version is not None and (_server_version != now or _server_start != start):
        stop = getattr(forkserver._forkserver, "_stop", None)
        if stop is None:
            return None
        stop()
    _server_version = now
    _server_start = start
    ctx.set_forkserver_preload([RUN_STARTS[start]])
    return ctx


def run_local(specs: Iterable[dict], *, workers: int, hard_timeout: float,
              preload: bool = True, start: str = DEFAULT_RUN_START) -> Iterator[tuple[dict, dict]]:
    """Run the specs with up to ``workers`` processes at once; yield (spec, result) as each ends.

    With ``preload`` (the default), each run process is forked from a fork server
    (:func:`fork_server`) that has the heavy modules imported, and with ``start="warm"``
    (the default) a started Prolog engine too; otherwise each is a fresh interpreter
    (``python -m reasoner.batch.worker``). Either way, one process per run. With warm
    starts, each slot's next run process is made ahead, while the slot's run goes on:
    forked, its caps set, its scenario built, it waits for its turn
    (:meth:`RunProcess.release`), so that a slot that frees starts its next run at once.
    Closing the generator (or an exception in the consumer, e.g. KeyboardInterrupt)
    kills the processes still running. A run whose process cannot be started
    (OSError: no memory, no space for its folder) is yielded as :class:`Undone`.
    """
    if workers < 1:
        raise ValueError(f"workers must be at least 1, not {workers}")
    server = fork_server(start) if preload else None
    queue = list(specs)
    queue.reverse()
    share = max(1, min(workers, len(queue)))  # the runs at once: they share the machine's memory
    running: list[RunProcess] = []
    ahead: list[RunProcess] = []  # made ahead of their turn, in queue order (warm starts only)
    exiting: list[tuple[RunProcess, float]] = []  # their results taken, their processes not yet gone
    make_ahead = server is not None and start == "warm"
    try:
        while queue or running or ahead:
            ended = []
            for rp in list(running):
                result = rp.poll()
                if result is not None:
                    running.remove(rp)
                    rp.close()
                    ended.append((rp.original, result))
                    if rp.exiting:
                        exiting.append((rp, time.monotonic() + EXIT_GRACE))
            for rp, deadline in list(exiting):
                if rp._exitcode() is not None or time.monotonic() > deadline:
                    rp.kill()  # reaped, or killed: it lingered after its result
                    exiting.remove((rp, deadline))
            # the free slots get their next runs before the ended ones are handed over, so that
            # the consumer's work (recording a row) overlaps the next runs, not delays them
            while (ahead or queue) and len(running) < workers:
                if ahead:
                    running.append(ahead.pop(0).release())
                    continue
                spec = queue.pop()
                try:
                    running.append(RunProcess(spec, hard_timeout, forkserver=server, workers=share).start())
                except OSError as exc:  # no process, no run: not the run's result
                    ended.append((spec, Undone(f"process could not start: {exc.strerror or exc}")))
            while make_ahead and queue and len(ahead) < workers:
                spec = queue.pop()
                try:
                    ahead.append(RunProcess(spec, hard_timeout, forkserver=server, workers=share,
                                            ahead=True).start())
                except OSError as exc:
                    ended.append((spec, Undone(f"process could not start: {exc.strerror or exc}")))
            yield from ended
            if running and not ended:
                _wait_any(running)
    finally:
        for rp in running + ahead:
            rp.kill()
            rp.close()
        for rp, _ in exiting:  # done but for their exit (the last runs): nothing of theirs is lost
            rp.kill()


def _wait_any(running: list[RunProcess]) -> None:
    """Block until one of the processes ends or the nearest hard timeout comes."""
    timeout = max(0.0, min(rp.time_left for rp in running)) + 0.01
    if any(rp.caps.get("cpu") for rp in running):
        timeout = min(timeout, CPU_WATCH)  # look at their CPU time now and then (RunProcess._watch_cpu)
    fds = [rp.wait_fd for rp in running if rp.wait_fd is not None]
    if len(fds) == len(running):
        more = [fd for rp in running for fd in (rp.relay, rp.ready_fd) if fd is not None]
        select.select(fds + more, [], [], min(timeout, 5.0))
    else:  # no pidfd (not Linux): poll
        time.sleep(min(timeout, POLL_INTERVAL))


_HOST = r"[A-Za-z0-9_](?:[A-Za-z0-9_.-]*[A-Za-z0-9_])?|\[[0-9A-Fa-f:.]+\]"
_ADDRESS = re.compile(rf"(?:(?P<scheme>tcp|tls|ws|wss|ucx)://)?(?P<host>{_HOST}):(?P<port>[0-9]{{1,5}})")


def check_scheduler_address(text: str) -> str:
    """``text`` if it is a Dask scheduler address (``[tcp://]HOST:PORT``), else :class:`ClusterError`.

    Checked before any connection: ``distributed`` takes a malformed address
    for a host name and hangs for a minute before it fails.

    >>> check_scheduler_address("tcp://10.0.0.5:8786")
    'tcp://10.0.0.5:8786'
    >>> check_scheduler_address("notaurl!!")
    Traceback (most recent call last):
    ...
    reasoner.batch.pool.ClusterError: 'notaurl!!' is not a Dask scheduler address like tcp://HOST:8786
    """
    m = _ADDRESS.fullmatch(str(text))
    if m is None or not 1 <= int(m["port"]) <= 65535:
        raise ClusterError(f"{text!r} is not a Dask scheduler address like tcp://HOST:8786")
    return str(text)


def connect_dask(address, *, timeout: float = CONNECT_TIMEOUT):
    """A ``distributed.Client`` of ``address`` (a scheduler address or a cluster object).

    Raises :class:`ClusterError` when the address is not one
    (:func:`check_scheduler_address`) or the scheduler does not answer within
    ``timeout`` seconds.
    """
    from distributed import Client

    if isinstance(address, str):
        check_scheduler_address(address)
    try:
        return Client(address, set_as_default=False, timeout=timeout)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        first = (str(exc) or type(exc).__name__).splitlines()[0]
        raise ClusterError(f"cannot reach the Dask scheduler {address}: {first}") from None


def _task_failure(exc: BaseException) -> str:
    """Why a Dask task gave no result, in one line."""
    reason = getattr(exc, "reason", None)  # FutureCancelledError: e.g. scheduler-connection-lost
    if reason:
        return f"Dask task cancelled: {reason}"
    text = str(exc).strip()
    return f"Dask task failed: {type(exc).__name__}" + (f": {text.splitlines()[0][:200]}" if text else "")


def run_dask(specs: Iterable[dict], *, address=None, client=None, hard_timeout: float,
             retries: int = DASK_RETRIES) -> Iterator[tuple[dict, dict | Undone]]:
    """Run the specs as tasks of a Dask distributed cluster; yield (spec, result) as each ends.

    ``client`` is a connected ``distributed.Client`` (:func:`connect_dask`), which
    this closes at the end; without it, one is connected to ``address`` (a
    scheduler address or a ``distributed`` cluster object). Every task runs
    :func:`run_isolated`, so each run still gets its own process on the worker, with
    the same hard timeout; what the run does is its result. A task that gives no
    result is the cluster's failure, not the run's: it is submitted again (at most
    ``retries`` times) while the scheduler is there, and otherwise yielded as
    :class:`Undone` (every task still pending when the scheduler is lost).
    Closing the generator cancels the tasks not yet done.
    """
    from distributed import as_completed

    if client is None:
        client = connect_dask(address)
    futures: dict = {}
    quiet = _Quiet("distributed")  # on once the scheduler is lost: the client's reconnection attempts

    def submit(spec, attempt):
        remote = dict(spec, out_dir=None)
        key = f"tacnav-run-{spec['run_id']}-{uuid.uuid4().hex[:8]}"
        fut = client.submit(run_isolated, remote, hard_timeout, key=key, pure=False, retries=0)
        futures[fut.key] = (fut, spec, attempt)
        return fut

    try:
        for spec in specs:
            submit(spec, 0)
        done = as_completed([f for f, _, _ in futures.values()], loop=client.loop)
        for fut in done:
            _, spec, attempt = futures.pop(fut.key)
            try:
                result = fut.result()
            except Exception as exc:  # noqa: BLE001 - the cluster's failure, never the run's result
                if client.status != "running":
                    quiet.on()  # would fill the terminal with tracebacks
                elif attempt < retries:
                    done.add(submit(spec, attempt + 1))
                    continue
                yield spec, Undone(_task_failure(exc))
                continue
            yield spec, result
    finally:
        pending = [f for f, _, _ in futures.values() if not f.done()]
        try:
            if pending and client.status == "running":
                client.cancel(pending, force=True)
        except Exception:  # noqa: BLE001 - the scheduler went away meanwhile
            pass
        close_client(client)
        quiet.off()


def close_client(client) -> None:
    """Close a ``distributed.Client``, quietly, even one whose scheduler is gone."""
    quiet = _Quiet("distributed")
    quiet.on()
    try:
        client.close(timeout=CONNECT_TIMEOUT)
    except Exception:  # noqa: BLE001 - closing a client whose scheduler is gone
        pass
    finally:
        quiet.off()


class _Quiet:
    """Silence a logger and its children (each may have a level and a handler of its own) for a while."""

    def __init__(self, name: str):
        self.name = name
        self.levels: dict | None = None

    def on(self) -> None:
        if self.levels is not None:
            return
        names = [n for n in list(logging.root.manager.loggerDict) if n == self.name or n.startswith(self.name + ".")]
        loggers = [logging.getLogger(n) for n in names]
        self.levels = {lg: lg.level for lg in loggers}
        for lg in loggers:
            lg.setLevel(logging.CRITICAL + 1)

    def off(self) -> None:
        if self.levels is not None:
            for lg, level in self.levels.items():
                lg.setLevel(level)
            self.levels = None

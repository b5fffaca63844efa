"""The batch scenario runner: every scenario x strategy x seed, in parallel, resumable.

:func:`plan_runs` turns scenario files, scenario families, strategies and seeds
into :class:`RunSpec` objects (validated up front: a mistake is a one-line
:class:`~reasoner.run.scenario.ScenarioError` before anything runs).
:func:`run_batch` makes the runs that the results store of the batch directory
does not hold yet, each in its own process (:mod:`reasoner.batch.pool`), and
records each one as it ends (:mod:`reasoner.batch.store`); at the end it
writes ``results.csv``, ``summary.md`` and ``summary.png``
(:mod:`reasoner.batch.summary`).

Run ids are deterministic: ``<scenario>-<strategy>-<seed>``, e.g.
``irst_printer-reactive-7`` (a family's scenarios are named
``<family>_<seed>``: ``irst_disturbed_3-reactive-3``). A stored row is skipped
when a later batch asks for the same run id with the same inputs (the
fingerprint: the scenario mapping, the seed, the options, and the contents of
the strategy and map files); a run whose inputs changed is made again.

Examples
--------
>>> specs = plan_runs(["scenarios/irst_printer.yaml"], strategies=["plan_execute.pl", "reactive.pl"],
...                   seeds=[1, 2])
>>> [s.run_id for s in specs]
['irst_printer-plan_execute-1', 'irst_printer-plan_execute-2', 'irst_printer-reactive-1', 'irst_printer-reactive-2']
>>> parse_seeds("1-3,7")
[1, 2, 3, 7]
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import math
import os
import shutil
import signal
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Sequence

from planning.errors import BatchError, StrategyError, TacnavError

from reasoner.run.scenario import ScenarioError, load_scenario, resolve_strategy
from reasoner.run.vet import vet_files_apart

from .caps import HARD_TIMEOUT_GRACE, MAX_CPU, MAX_MEMORY, MIN_MEMORY, CapError, format_size, parse_cpu, parse_size
from .family import Family, load_family
from .pool import DEFAULT_RUN_START, RUN_STARTS, ClusterError, Undone, close_client, connect_dask, run_dask, run_local
from .store import ResultStore, StoreError, natural_key, row_from_result
from .summary import summary_markdown, write_summary
from .worker import code_version

__all__ = [
    "BatchError",
    "RunSpec",
    "BatchReport",
    "parse_seeds",
    "plan_runs",
    "run_batch",
    "load_spec",
    "code_version",
    "vet_strategies",
    "DEFAULT_FAMILY_SEEDS",
    "DEFAULT_WALL_LIMIT",
    "HARD_TIMEOUT_GRACE",
    "MAX_SEED",
    "MAX_SEEDS",
    "MAX_WALL_LIMIT",
    "check_seconds",
]

#: Seeds drawn from a family when none are given.
DEFAULT_FAMILY_SEEDS = tuple(range(1, 11))
#: A run's own wall-clock limit (seconds): past it the run ends as ``timeout`` with its trace.
DEFAULT_WALL_LIMIT = 300.0
#: The largest seed (what an SQLite INTEGER column holds).
MAX_SEED = 2**63 - 1
#: The most seeds one batch takes.
MAX_SEEDS = 100_000
#: The longest wall-clock limit or hard timeout of a run, seconds (a day).
MAX_WALL_LIMIT = 86_400.0


@dataclass
class RunSpec:
    """Everything a worker needs to make one run, as plain data (it travels as JSON).

    ``data`` is the scenario mapping (as read from the scenario file, or drawn from
    a family), ``source`` and ``base_dir`` what its paths and messages refer to,
    ``strategy`` the absolute path of the strategy file. ``memory_limit`` (bytes)
    and ``cpu_limit`` (seconds) are the run's caps as asked: None for the default
    of the machine that makes the run, 0 for no cap (:mod:`reasoner.batch.caps`).
    """

    run_id: str
    scenario: str
    family: str | None
    data: dict
    source: str
    base_dir: str
    path: str | None
    strategy: str
    seed: int
    sandbox: bool = False
    wall_limit: float = DEFAULT_WALL_LIMIT
    pictures: bool = False
    out_dir: str | None = None
    memory_limit: int | None = None
    cpu_limit: int | None = None
    #: batch --learn: the run's place in its strategy's sequence (0 first), else None
    learn_index: int | None = None
    #: the experience store the run starts from and saves into (set by :func:`run_batch` in learn mode)
    experience: str | None = None
    fingerprint: str = field(default="", compare=False)

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "RunSpec":
        names = cls.__dataclass_fields__
        return cls(**{k: v for k, v in d.items() if k in names})

    def compute_fingerprint(self) -> str:
        """A hash of the run's inputs: the scenario mapping, seed, options, strategy and map files.

        The caps count only when given (a run made with the defaults keeps the
        fingerprint it had before there were caps).
        """
        h = hashlib.sha256()
        inputs = [self.data, self.seed, self.sandbox, self.wall_limit]
        if self.memory_limit is not None or self.cpu_limit is not None:
            inputs.append({"memory_limit": self.memory_limit, "cpu_limit": self.cpu_limit})
        if self.learn_index is not None:  # the previous run's fingerprint is mixed in by plan_runs
            inputs.append({"learn_index": self.learn_index})
        h.update(json.dumps(inputs, sort_keys=True, default=str).encode())
        for p in (Path(self.strategy), Path(self.base_dir) / str(self.data.get("map", ""))):
            try:
                h.update(p.read_bytes())
            except OSError:
                h.update(b"<missing>")
        return h.hexdigest()[:16]


def parse_seeds(text: str) -> list[int]:
    """Seeds from ``"1-50"``, ``"3"``, ``"1,4,9"`` or ``"1-10,20-25"`` (sorted, without repeats).

    A seed is an integer from 0 to :data:`MAX_SEED`; at most :data:`MAX_SEEDS` of them.
    """
    seeds: set[int] = set()
    for part in str(text).split(","):
        part = part.strip()
        try:
            if "-" in part:
                lo, hi = (int(x) for x in part.split("-", 1))
                if lo > hi or lo < 0:
                    raise ValueError
            else:
                lo = hi = int(part)
                if lo < 0:
                    raise ValueError
        except ValueError:
            raise BatchError(f"--seeds: {part!r} is not a seed or a range like 1-50 (in {text!r})") from None
        if hi > MAX_SEED:
            raise BatchError(f"--seeds: {part!r}: a seed is at most {MAX_SEED} (2**63 - 1)")
        if hi - lo + 1 + len(seeds) > MAX_SEEDS:
            raise BatchError(f"--seeds: {text!r} gives more than {MAX_SEEDS} seeds")
        seeds.update(range(lo, hi + 1))
    return sorted(seeds)


def check_seconds(value, what: str, *, limit: float = MAX_WALL_LIMIT) -> float:
    """``value`` as a float if it is a finite number of seconds in (0, ``limit``], else BatchError.

    >>> check_seconds("2.5", "--wall-limit")
    2.5
    >>> check_seconds(float("nan"), "--wall-limit")
    Traceback (most recent call last):
    ...
    planning.errors.BatchError: --wall-limit: must be a number of seconds above 0 and at most 86400, not nan
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = None
    if v is None or not math.isfinite(v) or v <= 0 or v > limit:
        raise BatchError(f"{what}: must be a number of seconds above 0 and at most {limit:g}, not {value!r}"
                         if v is None else
                         f"{what}: must be a number of seconds above 0 and at most {limit:g}, not {v:g}")
    return v


def _strategy_path(value, base_dir: Path, source: str) -> Path:
    return resolve_strategy(str(value), base_dir, source=source)


def plan_runs(
    scenarios: Sequence = (),
    *,
    families: Sequence = (),
    strategies: Sequence | None = None,
    seeds: Sequence[int] | None = None,
    sandbox: bool = False,
    wall_limit: float = DEFAULT_WALL_LIMIT,
    pictures: bool = False,
    memory_limit: int | None = None,
    cpu_limit: int | None = None,
    learn: bool = False,
    experience=None,
) -> list[RunSpec]:
    """The runs of a batch: each scenario (file or family draw) x strategy x seed.

    With ``learn``, each strategy's runs form a sequence, in seed order (then
    scenario): :attr:`RunSpec.learn_index` numbers them, and each run's
    fingerprint includes the previous one's and, when ``experience`` (a store
    file every sequence starts from) is given, that file's contents, so that a
    change early in a sequence makes the runs after it again
    (:func:`run_batch` makes each sequence whole).

    Without ``strategies``, each scenario's own strategy; without ``seeds``, a
    scenario file's own seed and a family's :data:`DEFAULT_FAMILY_SEEDS`.
    ``memory_limit`` and ``cpu_limit`` are each run's caps (see :class:`RunSpec`).
    Everything is validated here; a mistake raises a ScenarioError naming the
    file and key, a clash of run ids a :class:`BatchError`. So does any other
    failure to load a file (an exception of the YAML reader, a structure the
    run specification cannot hold, such as a recursive alias): it is named, in one
    line, before anything runs.
    """
    wall_limit = check_seconds(wall_limit, "wall limit")
    memory_limit, cpu_limit = _check_caps(memory_limit, cpu_limit)
    for seed in seeds or ():
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
            raise BatchError(f"seed {seed!r}: a seed is an integer from 0 to {MAX_SEED}")
    cwd = Path.cwd()
    strat_paths = None
    if strategies:
        strat_paths = [_strategy_path(s, cwd, "--strategies") for s in strategies]
    specs: list[RunSpec] = []

    def add(name, family, data, source, base_dir, path, seed):
        if strat_paths is None:
            strats = [_strategy_path(data.get("strategy", "reactive.pl"), Path(base_dir), f"{source}: strategy")]
        else:
            strats = strat_paths
        for st in strats:
            spec = RunSpec(
                run_id=f"{name}-{st.stem}-{seed}", scenario=name, family=family, data=data, source=source,
                base_dir=str(base_dir), path=path, strategy=str(st), seed=int(seed), sandbox=sandbox,
                wall_limit=float(wall_limit), pictures=pictures, memory_limit=memory_limit, cpu_limit=cpu_limit,
            )
            spec.fingerprint = spec.compute_fingerprint()
            json.dumps(spec.to_dict())  # it travels as JSON: a recursive or odd structure fails here
            specs.append(spec)

    for file in scenarios:
        with _loading(file):
            sc = load_scenario(file)
            if not 0 <= sc.seed <= MAX_SEED:
                raise BatchError(f"{file}: seed: a seed is at most {MAX_SEED}, not {sc.seed}")
            base = Path(file).resolve().parent
            for seed in (seeds if seeds else [sc.seed]):
                add(sc.name, None, dict(sc.raw), str(file), base, str(Path(file).resolve()), seed)
    for file in families:
        with _loading(file):
            fam: Family = load_family(file)
            for seed in (seeds if seeds else DEFAULT_FAMILY_SEEDS):
                data = fam.draw(seed)
                fam.validate(data, seed)  # every draw, before anything runs
                add(f"{fam.name}_{seed}", fam.name, data, f"{file} (seed {seed})", fam.base_dir.resolve(), None,
                    seed)
    if not specs:
        raise BatchError("no runs: give scenario files and/or --family files")
    seen: dict[str, RunSpec] = {}
    for s in specs:
        other = seen.get(s.run_id)
        if other is not None:
            raise BatchError(
                f"two runs would share the run id {s.run_id!r}: {other.source} with {other.strategy} and "
                f"{s.source} with {s.strategy} (give scenarios and strategies distinct names)"
            )
        seen[s.run_id] = s
    specs.sort(key=lambda s: natural_key(s.run_id))
    if learn:
        _sequence(specs, experience)
    return specs


def _sequence(specs: list[RunSpec], experience) -> None:
    """Number each strategy's runs in seed order and chain their fingerprints (see :func:`plan_runs`)."""
    start = b""
    if experience is not None:
        try:
            start = Path(experience).read_bytes()
        except OSError as exc:
            raise BatchError(f"--experience {experience}: cannot be read ({exc.strerror or exc})") from None
    for seq in learning_sequences(specs, by_index=False).values():
        previous = hashlib.sha256(start).hexdigest()[:16]
        for i, s in enumerate(seq):
            s.learn_index = i
            s.fingerprint = hashlib.sha256((previous + s.compute_fingerprint()).encode()).hexdigest()[:16]
            previous = s.fingerprint


def learning_sequences(specs: Iterable[RunSpec], *, by_index: bool = True) -> dict[str, list[RunSpec]]:
    """The runs of each strategy (by file), in the order a learning batch makes them: by
    :attr:`RunSpec.learn_index` (``by_index``), else by seed, then run id."""
    out: dict[str, list[RunSpec]] = {}
    key = (lambda s: (s.learn_index, natural_key(s.run_id))) if by_index else (
        lambda s: (s.seed, natural_key(s.run_id)))
    for s in sorted(specs, key=key):
        out.setdefault(s.strategy, []).append(s)
    return out


def _check_caps(memory_limit, cpu_limit) -> tuple[int | None, int | None]:
    """The caps as :class:`RunSpec` holds them, or BatchError (a size or seconds as text are parsed)."""
    try:
        if isinstance(memory_limit, str):
            memory_limit = parse_size(memory_limit, "memory limit")
        if isinstance(cpu_limit, str):
            cpu_limit = parse_cpu(cpu_limit, "cpu limit")
    except CapError as exc:
        raise BatchError(str(exc)) from None
    if memory_limit is not None and (isinstance(memory_limit, bool) or not isinstance(memory_limit, int)
                                     or not (memory_limit == 0 or MIN_MEMORY <= memory_limit <= MAX_MEMORY)):
        raise BatchError(f"memory limit: {memory_limit!r} is not a number of bytes from {MIN_MEMORY} to "
                         f"{MAX_MEMORY} (or 0, no cap)")
    if cpu_limit is not None and (isinstance(cpu_limit, bool) or not isinstance(cpu_limit, int)
                                  or not 0 <= cpu_limit <= MAX_CPU):
        raise BatchError(f"cpu limit: {cpu_limit!r} is not a whole number of seconds from 1 to {MAX_CPU} "
                         "(or 0, no cap)")
    return memory_limit, cpu_limit


@contextlib.contextmanager
def _loading(file):
    """Turn any failure to load ``file`` into a one-line :class:`BatchError` naming it
    (a TacnavError, already naming file and key, passes through)."""
    try:
        yield
    except TacnavError:
        raise
    except RecursionError:
        raise BatchError(f"{file}: nested too deeply, or a recursive YAML alias") from None
    except (ValueError, TypeError) as exc:
        if "ircular reference" in str(exc):
            raise BatchError(f"{file}: a recursive YAML alias (a value that contains itself)") from None
        raise BatchError(f"{file}: cannot be loaded ({type(exc).__name__}: {_first_line(exc)})") from None
    except Exception as exc:  # noqa: BLE001 - whatever a loader raises, named in one line
        raise BatchError(f"{file}: cannot be loaded ({type(exc).__name__}: {_first_line(exc)})") from None


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return (text.splitlines()[0] if text else type(exc).__name__)[:300]


def vet_strategies(specs: Sequence[RunSpec], *, sandbox: bool = False) -> None:
    """Vet every distinct strategy file of the batch once, as ``tacnav check`` does, in a child
    process (the batch's parent never holds an engine: :func:`reasoner.run.vet.vet_files_apart`);
    raise :class:`BatchError` with the file:line problems if one has an error.

    Without this, a strategy with a syntax error would give one ``error`` row per run.
    """
    files = sorted({s.strategy for s in specs})
    try:
        problems = vet_files_apart(files, sandbox=sandbox)
    except StrategyError as exc:
        raise BatchError(str(exc)) from None
    if problems:
        raise BatchError(f"a strategy file does not load: {'; '.join(map(str, problems[:5]))}")


@dataclass
class BatchReport:
    """What :func:`run_batch` did."""

    directory: Path
    total: int
    skipped: int
    made: int
    stale: int
    interrupted: bool
    outcomes: dict
    summary: str
    elapsed: float
    #: Runs of this batch without a result: left undone by the infrastructure (see
    #: :class:`reasoner.batch.pool.Undone`) or not reached before an interruption.
    undone: int = 0
    #: Why the infrastructure left runs undone: reason -> runs.
    undone_reasons: dict = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return not self.interrupted and self.made + self.skipped == self.total


class _Stop(Exception):
    """SIGTERM during a batch (handled like Ctrl-C)."""


class _Progress:
    """The progress display: a rich bar on a terminal, one line per run otherwise."""

    def __init__(self, total: int, *, enabled: bool, echo: Callable[[str], None]):
        self.total, self.done, self.bad, self.echo = total, 0, 0, echo
        self.bar = None
        if enabled:
            from rich.console import Console

            console = Console(stderr=True)
            if console.is_terminal:
                from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                                           TimeElapsedColumn, TimeRemainingColumn)

                self.bar = Progress(
                    TextColumn("[bold]batch"), BarColumn(), MofNCompleteColumn(),
                    TextColumn("runs, [red]{task.fields[bad]} not success[/red]"),
                    TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
                    console=console, transient=False,
                )
                self.task = self.bar.add_task("batch", total=total, bad=0)
                self.bar.start()
        self.enabled = enabled

    def update(self, run_id: str, result: dict) -> None:
        self.done += 1
        outcome = result.get("outcome")
        if outcome != "success":
            self.bad += 1
        if self.bar is not None:
            self.bar.update(self.task, advance=1, bad=self.bad)
            if outcome in ("error", "timeout"):
                self.bar.console.print(f"  {run_id}: {outcome}: {result.get('reason', '')}"[:200])
        elif self.enabled:
            sim = result.get("sim_time")
            wall = result.get("wall_time")
            extra = f", {sim:.1f} s simulated, {wall:.1f} s wall" if sim is not None and wall is not None else ""
            why = f" ({result.get('reason')})" if outcome != "success" and result.get("reason") else ""
            self.echo(f"[{self.done}/{self.total}] {run_id}: {outcome}{extra}{why}"[:300])

    def undone(self, run_id: str, reason: str) -> None:
        self.done += 1
        line = f"{run_id}: left undone, not recorded ({reason})"
        if self.bar is not None:
            self.bar.update(self.task, advance=1)
            self.bar.console.print(f"  {line}"[:200])
        elif self.enabled:
            self.echo(f"[{self.done}/{self.total}] {line}"[:300])

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def run_batch(
    specs: Iterable[RunSpec],
    out_dir,
    *,
    workers: int | None = None,
    scheduler=None,
    hard_timeout: float | None = None,
    retry_errors: bool = False,
    progress: bool = True,
    echo: Callable[[str], None] = print,
    run_start: str = DEFAULT_RUN_START,
    learn: bool = False,
    experience=None,
) -> BatchReport:
    """Make the runs not yet in ``out_dir``'s store, record each as it ends, write the summary.

    Parameters
    ----------
    specs : iterable of RunSpec
        From :func:`plan_runs`.
    out_dir : path
        The batch directory (created): ``results.sqlite``, ``results.csv``,
        ``summary.md``, ``summary.png``, and ``runs/<run_id>/`` with each local run's files.
    workers : int, optional
        Processes at once on this machine (default: the number of cores).
    scheduler : str or cluster, optional
        A Dask scheduler address (``tcp://HOST:PORT``) or cluster object: the runs go there.
    hard_timeout : float, optional
        Wall seconds after which a run's process is killed (outcome ``timeout``);
        default: the spec's wall limit plus :data:`HARD_TIMEOUT_GRACE`.
    retry_errors : bool
        Make again the stored runs whose outcome is ``error``.
    progress : bool
        Show progress (a bar on a terminal, else a line per run through ``echo``).
    run_start : str
        How each local run's process starts (:data:`reasoner.batch.pool.RUN_STARTS`):
        ``"warm"`` (the default), forked from a fork server that has the Prolog engine
        started, or ``"cold"``, each run's process starting its own engine. The results
        are the same; a warm start saves each run the engine's start-up.
    learn : bool
        A learning batch (specs from ``plan_runs(..., learn=True)``): each
        strategy's runs are made in their order, one after the other, each
        starting from the experience of the ones before
        (``DIR/experience/<strategy>.sqlite``, one store per strategy, never
        shared); the strategies' sequences go on side by side, one run of each
        at a time. A sequence with any run to make is made whole again, from a
        fresh store. Each run's process gets a copy of the store as it was
        before the run (``runs/<run_id>/experience.sqlite``, what ``tacnav
        replay`` starts from). Not with ``scheduler``.
    experience : path, optional
        With ``learn``: the store every strategy's sequence starts from
        (copied; never written).

    Ctrl-C or SIGTERM stops the batch: the running runs are killed, every finished
    run is already committed, and the same call later makes only the rest. A run
    that the infrastructure failed to make (:class:`reasoner.batch.pool.Undone`: its
    process could not start, its Dask task was lost) is not recorded either: it is
    counted in ``undone`` and the same call later makes it.

    Raises
    ------
    BatchError
        Bad arguments, or the Dask scheduler cannot be reached (before any run).
    StoreError
        The store cannot be used (locked by another batch, damaged, not writable), or
        a row cannot be recorded (the disk is full): the batch stops, its running runs
        are killed, and every row committed before stays intact.
    """
    t0 = time.monotonic()
    if run_start not in RUN_STARTS:
        raise BatchError(f"run start {run_start!r} is not one of {', '.join(RUN_STARTS)}")
    specs = list(specs)
    out_dir = Path(out_dir)
    if hard_timeout is not None:
        hard_timeout = check_seconds(hard_timeout, "hard timeout", limit=MAX_WALL_LIMIT + HARD_TIMEOUT_GRACE)
    store = ResultStore(out_dir)
    lock = None
    client = None
    try:
        lock = _lock(out_dir)
        stored = store.fingerprints()
        damaged = store.undecodable()
        todo, skipped, stale = [], 0, 0
        for s in specs:
            have = stored.get(s.run_id)
            if (have is not None and have[0] == s.fingerprint and s.run_id not in damaged
                    and not (retry_errors and have[1] == "error")):
                skipped += 1
                continue
            stale += have is not None and (have[0] != s.fingerprint or s.run_id in damaged)
            todo.append(s)
        sequences: list[list[RunSpec]] = []
        if learn:
            if scheduler is not None:
                raise BatchError("--learn makes each strategy's runs one after the other on this machine; "
                                 "it does not take --scheduler")
            again = {s.run_id for s in todo}
            todo = []
            for seq in learning_sequences(specs).values():
                if any(s.run_id in again for s in seq):
                    sequences.append(seq)
                    todo.extend(seq)
            skipped = len(specs) - len(todo)
            _fresh_stores(out_dir, sequences, experience)
        if todo and scheduler is not None:
            try:
                client = connect_dask(scheduler)
            except ClusterError as exc:
                raise BatchError(str(exc)) from None
            _check_dask_memory(client, todo, echo)
        store.set_plan((s.run_id, s.fingerprint) for s in specs)
        store.write_csv()
        if skipped:
            echo(f"{out_dir}: {skipped} of {len(specs)} runs already done, {len(todo)} to make"
                 + (f" ({stale} with changed inputs or a damaged row)" if stale else ""))
        by_id = {s.run_id: s for s in todo}
        version = code_version()
        wall = max((s.wall_limit for s in todo), default=DEFAULT_WALL_LIMIT)
        hard = float(hard_timeout) if hard_timeout is not None else wall + HARD_TIMEOUT_GRACE
        dicts = []
        for s in todo:
            d = s.to_dict()
            d["out_dir"] = str((out_dir / "runs" / s.run_id).resolve())
            if learn:
                d["experience"] = str(_store_path(out_dir, s))
            dicts.append(d)
        if learn:
            by_run = {d["run_id"]: d for d in dicts}
            stream = _learning_stream([[by_run[s.run_id] for s in seq] for seq in sequences],
                                      workers=int(workers or os.cpu_count() or 1), hard_timeout=hard,
                                      start=run_start)
        elif client is not None:
            stream = run_dask(dicts, client=client, hard_timeout=hard)
            client = None  # the stream closes it
        else:
            stream = run_local(dicts, workers=int(workers or os.cpu_count() or 1), hard_timeout=hard,
                               start=run_start)
        prog = _Progress(len(todo), enabled=progress and bool(todo), echo=echo)
        made, interrupted, failure = 0, False, None
        undone: dict[str, int] = {}
        old_term = signal.getsignal(signal.SIGTERM)

        def on_term(signum, frame):
            raise _Stop()

        in_main = _in_main_thread()
        if in_main:
            signal.signal(signal.SIGTERM, on_term)
        try:
            for d, result in stream:
                s = by_id[d["run_id"]]
                if isinstance(result, Undone):
                    undone[result.reason] = undone.get(result.reason, 0) + 1
                    prog.undone(s.run_id, result.reason)
                    continue
                if learn:
                    result = dict(result, learn_index=s.learn_index)
                row = row_from_result(result, run_id=s.run_id, family=s.family,
                                      spec=_public_spec(d), fingerprint=s.fingerprint, code_version=version)
                store.put(row)
                made += 1
                store.append_csv([row])
                prog.update(s.run_id, result)
        except (KeyboardInterrupt, _Stop):
            interrupted = True
        except StoreError as exc:  # the disk is full, or the file went bad: stop, keep what is committed
            failure = exc
        finally:
            stream.close()
            prog.close()
            if in_main:
                signal.signal(signal.SIGTERM, old_term)
        left = len(todo) - made
        if failure is not None:
            try:
                n = len(store)
                kept = f"the {n} run{'s' if n != 1 else ''} recorded {'is' if n == 1 else 'are'} intact"
            except StoreError:
                kept = "the runs recorded before are intact"
            raise StoreError(f"{failure}; the batch stopped: {kept}, {left} of the {len(todo)} runs to make "
                             f"{'is' if left == 1 else 'are'} left undone: make room, then run the same command "
                             "again to make them")
        rows = store.rows()
        store.write_csv(rows)
        missing = store.missing() or 0
        unreadable = store.problem()
        if unreadable:
            echo(unreadable)
        outcomes: dict[str, int] = {}
        for r in rows:
            outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
        summary = ""
        if rows:
            try:
                write_summary(out_dir, rows, undone=missing, unreadable=unreadable)
            except OSError as exc:
                raise StoreError(f"{out_dir}: cannot write summary.md and summary.png ({exc.strerror or exc}); "
                                 f"every run is recorded in {store.path}: `tacnav report {out_dir}` writes them "
                                 "again") from None
            summary = summary_markdown(rows, undone=missing, unreadable=unreadable)
        if interrupted:
            echo(f"interrupted: {made} runs made and recorded, {left} not made; "
                 "run the same command again to make the rest")
        elif undone:
            why = "; ".join(f"{r}, {n} run{'s' if n != 1 else ''}"
                            for r, n in sorted(undone.items(), key=lambda kv: -kv[1]))
            echo(f"{left} run{'s' if left != 1 else ''} left undone, not recorded ({why}): "
                 "run the same command again to make them")
        return BatchReport(out_dir, len(specs), skipped, made, stale, interrupted, outcomes, summary,
                           time.monotonic() - t0, left, undone)
    finally:
        if client is not None:
            close_client(client)
        store.close()
        if lock is not None:
            lock.close()


def _store_path(out_dir: Path, spec: RunSpec) -> Path:
    """The experience store of a strategy's learning sequence: ``DIR/experience/<strategy>.sqlite``."""
    return (Path(out_dir) / "experience" / f"{Path(spec.strategy).stem}.sqlite").resolve()


def _fresh_stores(out_dir: Path, sequences, experience) -> None:
    """Start each sequence's store afresh: empty, or a copy of ``experience``."""
    for seq in sequences:
        path = _store_path(out_dir, seq[0])
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            for old in (path, path.with_name(path.name + "-journal"), path.with_name(path.name + "-wal")):
                old.unlink(missing_ok=True)
            if experience is not None:
                shutil.copyfile(experience, path)
        except OSError as exc:
            raise BatchError(f"{path}: cannot start the learning sequence's experience store "
                             f"({exc.strerror or exc})") from None


def _learning_stream(sequences: list[list[dict]], *, workers: int, hard_timeout: float, start: str):
    """Make the sequences side by side: round i makes the i-th run of each, then the next round starts.

    Before each run its store is copied to ``runs/<run_id>/experience.sqlite`` (the run's
    stored spec names that copy, for replay) while the run itself writes the strategy's store.
    """
    rounds = max((len(seq) for seq in sequences), default=0)
    for i in range(rounds):
        batch = []
        for seq in sequences:
            if i < len(seq):
                d = dict(seq[i])
                snapshot = Path(d["out_dir"]) / "experience.sqlite"
                snapshot.parent.mkdir(parents=True, exist_ok=True)
                store = Path(d["experience"])
                if store.exists():
                    shutil.copyfile(store, snapshot)
                else:
                    snapshot.unlink(missing_ok=True)
                d["experience_start"] = str(snapshot)
                batch.append(d)
        sub = run_local(batch, workers=workers, hard_timeout=hard_timeout, start=start)
        try:
            for d, result in sub:
                yield dict(d, experience=d["experience_start"]), result
        finally:
            sub.close()


def _check_dask_memory(client, specs: Sequence[RunSpec], echo) -> None:
    """Say so when a memory cap asked for is above what a Dask worker gives each of its threads.

    A worker's ``memory_limit`` (Dask's own) bounds the worker process, not the run
    processes it starts: the cap bounds each run, and the runs a worker makes at once
    (one per thread) together stay within its ``memory_limit`` only if each cap is at
    most ``memory_limit / nthreads`` (the default cap on a worker, see
    :func:`reasoner.batch.caps.default_memory_limit`).
    """
    asked = max((s.memory_limit for s in specs if s.memory_limit), default=0)
    if not asked:
        return
    try:
        workers = client.scheduler_info().get("workers", {})
    except Exception:  # noqa: BLE001 - only a warning: no information, no warning
        return
    for address, w in sorted(workers.items()):
        limit, threads = w.get("memory_limit") or 0, max(1, int(w.get("nthreads") or 1))
        if limit and asked > limit // threads:
            echo(f"note: the memory cap {format_size(asked)} is above what the Dask worker {address} gives each "
                 f"of its {threads} thread{'s' if threads != 1 else ''} ({format_size(limit)} memory_limit): "
                 "its runs at once may take more memory than its memory_limit")
            return


def _lock(out_dir: Path):
    """Hold ``out_dir/batch.lock`` for the batch: a second batch on the same directory is refused.

    The kernel drops the lock when the process ends, however it ends.
    """
    f = (out_dir / "batch.lock").open("a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.seek(0)
        holder = f.read().strip() or "another process"
        f.close()
        raise StoreError(f"{out_dir}: another tacnav batch ({holder}) is writing this directory; "
                         "wait for it, or give another --out") from None
    f.seek(0)
    f.truncate()
    f.write(f"pid {os.getpid()}")
    f.flush()
    return f


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def _public_spec(d: dict) -> dict:
    """The spec as stored: what replay needs, without this batch's process details."""
    return {k: v for k, v in d.items()
            if k not in ("result_path", "parent_pid", "log_path", "caps", "experience_start")}


def load_spec(row: dict) -> RunSpec:
    """The :class:`RunSpec` a stored row was made from (for replay)."""
    if not row.get("spec"):
        raise StoreError(f"run {row.get('run_id')!r} has no stored specification")
    return RunSpec.from_dict(row["spec"])


"""What a run records for its page (``run.html``) and its live view, beyond the navigation level's record.

The navigation level keeps the robot's pose at every 0.1 s tick
(``Simulation.trajectory``), the people's tracks, the obstacles and the
failures (``Simulation.record()``). A :class:`Recorder` adds, while the run
goes on:

* every :data:`SAMPLE_EVERY` seconds of simulated time, a **sample**: the last
  sonar reading (16 ranges, one per sensor, with the pose it was taken from)
  and the people's positions;
* each **planned path** with the simulated time it was planned at;
* with ``emit``, the run as a stream of **events** for a live view
  (:mod:`reasoner.run.live`): plans, step lines and trace nodes as they
  happen; the new poses, failures and obstacles with each sample and each
  step (so a few events per simulated second, not one per tick).

It only reads: :meth:`Recorder.poll` is called before every tick (the
``stop`` callback the navigation level's waits already take) and with every
step line, and never changes the simulation, the map or the engine; a run
makes the same trajectory and result with or without it. The trace nodes of
a live view come from the hook ``tacnav:trace_watch/1`` of
``reasoner/prolog/trace.pl`` (:func:`start_watch`), told of each node as it
opens and closes: no query is made while the run goes on.

An event is a dict with a kind ``k``::

    {"k": "traj", "rows": [[t, x, y, yaw], ...]}           the poses of the ticks since the last one
    {"k": "sample", "s": [t, x, y, yaw, [r0..r15], [px, py, ...]]}
    {"k": "plan", "at": t, "path": [node, ...]}
    {"k": "failure", "f": {"kind", "at", "x", "y", "arc"}}
    {"k": "obstacle", "o": {"rect", "at", "height"}}
    {"k": "step", "t": t, "text": line}
    {"k": "open", "n": {"id", "parent", "name", "args", "s0"}}
    {"k": "close", "n": {"id", "outcome", "args", "reason", "s1"}}
    {"k": "trace_cut", "after": n}                         no more nodes told (:data:`LIVE_NODES`)
    {"k": "end", "result": {...}}                          the run's result (no trace)
"""

from __future__ import annotations

import contextlib
import json
import math
import threading
from typing import Callable

from reasoner.primitives.registry import foreign

__all__ = ["SAMPLE_EVERY", "DIGITS", "LIVE_NODES", "Recorder", "sonar_geometry", "file_sink", "start_watch", "stop_watch",
           "watch_trace"]

#: Seconds of simulated time between two samples of the sonar and the people.
SAMPLE_EVERY = 0.5
#: Decimals kept of coordinates, ranges and headings (1 mm, 1 mrad).
DIGITS = 3


def _r(v: float) -> float:
    return round(float(v), DIGITS)


class Recorder:
    """Samples of a run as it goes (see the module doc).

    Parameters
    ----------
    sim : navlevel.Simulation
        The navigation level (only read).
    planned : callable
        Returns the list of the paths planned so far (the engine context's
        ``counters["planned_paths"]``); a new entry is recorded with the
        simulated time it was first seen at.
    every : float
        Seconds of simulated time between samples.
    emit : callable, optional
        Receives each event (a live view).
    """

    def __init__(self, sim, planned: Callable[[], list], *, every: float = SAMPLE_EVERY,
                 emit: Callable[[dict], None] | None = None):
        if not every > 0:
            raise ValueError(f"Recorder: every must be > 0, not {every!r}")
        self.sim = sim
        self._planned = planned
        self.every = float(every)
        self.emit = emit
        self.samples: list[list] = []
        self.plans: list[dict] = []
        self._next = 0.0
        self._sent = {"traj": 0, "failures": 0, "obstacles": 0}

    def poll(self, *, flush: bool = False) -> None:
        """Record what is due: new plans, a sample every :attr:`every` s; then (or with ``flush``) emit what is new."""
        t = self.sim.sim_time
        planned = self._planned() or []
        for path in planned[len(self.plans):]:
            plan = {"at": _r(t), "path": list(path)}
            self.plans.append(plan)
            self._send({"k": "plan", **plan})
        due = t + 1e-9 >= self._next and len(self.sim.trajectory) >= 2  # no sonar reading before the first tick
        if due:
            self._sample(t)
            self._next = (math.floor(t / self.every + 1e-9) + 1) * self.every
        if self.emit is not None and (due or flush):
            self._flush()

    def step(self, t: float, text: str) -> None:
        """A step line was printed at simulated time ``t``."""
        self.poll(flush=True)
        self._send({"k": "step", "t": _r(t), "text": text})

    def finish(self) -> None:
        """The run ended: a last sample, and what is new."""
        self._next = 0.0
        self.poll(flush=True)

    def _sample(self, t: float) -> None:
        sim = self.sim
        # the last reading was cast at the start of the last tick, from the pose before it
        pose = sim.trajectory[-2]
        readings = [_r(r) for r in sim.sonar.readings.tolist()]
        people = [_r(v) for v in sim.people.positions().ravel().tolist()]
        s = [_r(t), _r(pose[1]), _r(pose[2]), _r(pose[3]), readings, people]
        self.samples.append(s)
        self._send({"k": "sample", "s": s})

    def _flush(self) -> None:
        sim = self.sim
        traj = sim.trajectory
        sent = self._sent
        if len(traj) > sent["traj"]:
            rows = [[_r(v) for v in pose] for pose in traj[sent["traj"]:]]
            sent["traj"] = len(traj)
            self._send({"k": "traj", "rows": rows})
        for key, kind, field in (("failures", "failure", "f"), ("obstacles", "obstacle", "o")):
            have = getattr(sim, key)
            for item in have[sent[key]:]:
                if kind == "failure":
                    value = {"kind": item["kind"], "at": _r(item["at"]), "x": _r(item["x"]), "y": _r(item["y"]),
                             "arc": list(item.get("arc") or [])}
                else:
                    value = {"rect": [_r(v) for v in item["rect"]], "at": _r(item["at"]), "height": item.get("height")}
                self._send({"k": kind, field: value})
            sent[key] = len(have)

    def _send(self, event: dict) -> None:
        if self.emit is not None:
            self.emit(event)


def sonar_geometry(sim) -> dict:
    """The sonar ring of ``sim`` as the page draws it: sensor angles (rad, from the heading), cone, rim, range."""
    from navlevel.sensors import CONE, MAX_RANGE  # pybullet: only where a simulation runs

    sonar = sim.sonar
    return {"angles": [_r(a) for a in sonar.sensor_angles.tolist()], "cone": _r(CONE), "rim": _r(sonar.rim),
            "max_range": _r(MAX_RANGE)}


def file_sink(path) -> Callable[[dict], None]:
    """An ``emit`` that appends each event as one JSON line to ``path`` (a live view in another process).

    The file is opened for appending, line-buffered, so that a reader sees whole lines.
    """
    f = open(path, "a", buffering=1, encoding="utf-8")  # noqa: SIM115 - it lives as long as the run
    lock = threading.Lock()

    def emit(event: dict) -> None:
        line = json.dumps(event, separators=(",", ":"))
        with lock:
            f.write(line + "\n")

    emit.close = f.close  # type: ignore[attr-defined]
    return emit


#: At most this many trace nodes are told to a live view (then one ``trace_cut`` event): a strategy that
#: applies millions of tactics costs the page and the server bounded memory; run.html has the trace as kept.
LIVE_NODES = 5000

_WATCH: dict = {"fn": None, "registered": False, "told": 0, "last": 0}


def _trace_event(ctx, event):
    fn = _WATCH["fn"]
    if fn is None:
        return None
    try:
        nid = int(event[1])
        if event[0] == "open":
            if nid <= _WATCH["last"]:  # the trace started again: ids from 1
                _WATCH["told"] = 0
            if _WATCH["told"] >= LIVE_NODES:
                if _WATCH["told"] == LIVE_NODES:
                    fn({"k": "trace_cut", "after": LIVE_NODES})
                    _WATCH["told"] += 1
                return None
            _, _, parent, name, args, s0 = event
            _WATCH["told"] += 1
            _WATCH["last"] = nid
            fn({"k": "open", "n": {"id": nid, "parent": int(parent), "name": str(name), "args": str(args or ""),
                                   "s0": _r(s0)}})
        elif nid <= _WATCH["last"]:
            _, _, outcome, args, reason, s1 = event
            fn({"k": "close", "n": {"id": nid, "outcome": str(outcome), "args": str(args or ""),
                                    "reason": str(reason or ""), "s1": _r(s1)}})
    except Exception:  # noqa: BLE001 - a live view never changes the run
        pass
    return None


def start_watch(engine, fn: Callable[[dict], None]) -> None:
    """From now on, ``fn`` receives an ``open`` and a ``close`` event for every trace node (until :func:`stop_watch`).

    Registers ``'$tacnav_trace_event'/1`` and the hook clause of
    ``tacnav:trace_watch/1`` once per engine, and sets the global variable
    ``tacnav_trace_watch``.
    """
    if not _WATCH["registered"]:
        engine.register(foreign("$tacnav_trace_event", _trace_event))
        engine.query_once("assertz((tacnav:trace_watch(E) :- user:'$tacnav_trace_event'(E)))")
        _WATCH["registered"] = True
    _WATCH.update(fn=fn, told=0, last=0)
    engine.query_once("nb_setval(tacnav_trace_watch, true)")


def stop_watch(engine) -> None:
    """No more trace events (see :func:`start_watch`)."""
    engine.query_once("nb_setval(tacnav_trace_watch, false)")
    _WATCH["fn"] = None


@contextlib.contextmanager
def watch_trace(engine, fn: Callable[[dict], None]):
    """While in the block, ``fn`` receives an ``open`` and a ``close`` event for every trace node."""
    start_watch(engine, fn)
    try:
        yield
    finally:
        stop_watch(engine)

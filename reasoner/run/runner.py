"""One run of a scenario: the three levels composed, and what the user gets to see.

:func:`run_scenario` loads the scenario's map afresh, starts the simulated
navigation level, points the embedded Prolog engine's primitives at both, loads
the strategy file, calls its entry point on the goal under the run's limits, and
writes to the output folder:

``result.json``     the outcome and the figures of the run (see :data:`RESULT_FIELDS`);
``trace.txt``       the tactic trace tree, indented; ``trace.dot`` the same in DOT;
``steps.txt``       the lines printed as the run went (one per step that acts or decides);
``trajectory.png``  the map from above with the trajectory, plans, obstacles, crowds, failures;
``run.gif``         with ``animate=True``, the run frame by frame;
``run.html``        with the pictures, the run in a browser (:mod:`reasoner.run.viewer`).

With ``emit``, every change of the run is also given as an event as it happens
(a live view, :mod:`reasoner.run.recording` and :mod:`reasoner.run.live`).

:func:`reasoner.batch.supervised.run_supervised` makes the same run in a child
process of its own, killed if it outlives its limits (what ``tacnav run`` and
``tacnav replay`` do).

Outcomes: ``success`` (the strategy succeeded and the robot is in the goal's
node, within :data:`OBJECT_REACH` of the goal object when the map gives it a
position; for a goal list, every stop was reached: see :func:`stop_reports`),
``failure`` (the strategy failed, or succeeded with the robot elsewhere),
``timeout`` (a limit was exceeded: simulated time, inferences or wall clock),
``error`` (a program error in the strategy, e.g. an unknown node).
"""

from __future__ import annotations

import json
import math
import tempfile
import time
from pathlib import Path

from planning.errors import RunError
from planning.experience import open_experience, save_run
from planning.interface import NavState
from planning.map import blocked_transits, rect

from . import display, viewer
from .recording import Recorder, sonar_geometry, start_watch, stop_watch
from .scenario import Scenario, load_scenario
from .strategy import StrategyError, load_strategy, run_entry

__all__ = [
    "run_scenario",
    "prepare_out_dir",
    "RESULT_FIELDS",
    "RUN_FILES",
    "SimTimeLimit",
    "RunLimits",
    "WallTimeLimit",
    "OutDirError",
    "Limits",
    "DEFAULT_LIMITS",
    "OBJECT_REACH",
    "stop_reports",
]

RESULT_FIELDS = (
    "scenario", "strategy", "seed", "outcome", "reason", "reason_term", "goal", "goal_node", "final_node",
    "goal_distance", "stops", "entry", "args",
    "sim_time", "wall_time", "distance", "replans", "planner_calls", "navigations", "failures", "history",
    "navlevel", "planned_paths", "inaccessible_arcs", "blocked_transits", "revisions",
    "faults",  # only when the scenario has faults
    "experience",  # only with an experience store
)

#: How close (metres, the robot's centre) the robot must come to a goal object that has a position.
OBJECT_REACH = 1.0
#: How far inside a stop's area (metres) the robot's centre must come for a stop without a position.
INSIDE_MARGIN = 0.3


#: the files a run writes to its output folder (run.gif only with ``animate``)
RUN_FILES = ("result.json", "trace.txt", "trace.dot", "steps.txt", "trajectory.png", "run.gif", "run.html")


class SimTimeLimit(RunError):
    """The run used up the scenario's simulated-time limit."""

    kind = "time_limit"


class OutDirError(RunError):
    """A run's output folder cannot be used (checked before the run starts)."""

    kind = "out_dir"


class Limits:
    """The limits of a run besides the scenario's simulated time: Prolog inferences and wall-clock seconds."""

    def __init__(self, inferences: int = 200_000_000, wall: float = 300.0):
        self.inferences = inferences
        self.wall = wall


DEFAULT_LIMITS = Limits()


class WallTimeLimit(RunError):
    """The run used up its wall-clock limit (a primitive called after it fails at once)."""

    kind = "time_limit"


class RunLimits:
    """The run's limits on the navigation level: simulated time and wall clock (the context's ``limits``).

    The primitives reach the navigation level through them
    (:class:`reasoner.primitives.context.Context`): ``wait`` and
    ``wait_navigation`` never run past the simulated-time limit ``limit``;
    reaching it raises :class:`SimTimeLimit`, which ends the run as
    ``timeout``. With ``wall_deadline`` (a :func:`time.monotonic` instant)
    they also stop at that instant, even in the middle of a navigation, and
    raise :class:`WallTimeLimit`; after it, every call of the navigation
    level raises :class:`WallTimeLimit` at once (:meth:`check`; the engine's
    alarm aborts the run as soon as the primitive returns). Each ``query_*``
    takes ``query_tick`` seconds of simulated time first (one sensor tick of
    the navigation level, answered at its end).
    """

    def __init__(self, limit: float, wall_deadline: float | None = None, wall_limit: float | None = None,
                 *, query_tick: float = 0.0, on_tick=None):
        self.limit = limit
        self.query_tick = query_tick
        self._wall_deadline = wall_deadline
        self._wall_limit = wall_limit
        self._on_tick = on_tick  # called before every tick (a Recorder's poll): it only reads

    def _stop(self) -> bool:
        if self._on_tick is not None:
            self._on_tick()
        return self._wall_passed()

    def _wall_passed(self) -> bool:
        return self._wall_deadline is not None and time.monotonic() >= self._wall_deadline

    def check(self) -> None:
        """Raise :class:`WallTimeLimit` once the wall-clock deadline has passed."""
        if self._wall_passed():
            raise WallTimeLimit(f"wall-clock limit of {self._wall_limit:g} s exceeded")

    def _remaining(self, nav) -> float:
        self.check()
        left = self.limit - nav.sim_time
        if left <= 1e-9:
            raise SimTimeLimit(f"simulated time limit of {self.limit:g} s reached")
        return left

    def wait(self, nav, seconds: float) -> None:
        """``nav.wait(seconds)``, stopped at the limits."""
        left = self._remaining(nav)
        nav.wait(min(float(seconds), left), stop=self._stop)
        self.check()
        if float(seconds) > left:
            raise SimTimeLimit(f"simulated time limit of {self.limit:g} s reached while waiting")

    def wait_navigation(self, nav, timeout: float | None = None) -> NavState:
        """``nav.wait_navigation(timeout)``, stopped at the limits."""
        left = self._remaining(nav)
        budget = left if timeout is None else min(float(timeout), left)
        state = nav.wait_navigation(timeout=budget, stop=self._stop)
        self.check()
        if state is NavState.NAVIGATING and (timeout is None or float(timeout) > left):
            raise SimTimeLimit(f"simulated time limit of {self.limit:g} s reached while navigating")
        return state


def run_scenario(
    scenario,
    *,
    strategy=None,
    seed=None,
    out_dir=None,
    gui: bool = False,
    animate: bool = False,
    sandbox: bool = False,
    echo=None,
    limits: Limits = DEFAULT_LIMITS,
    pictures: bool = True,
    experience=None,
    plans: str = "auto",
    emit=None,
) -> dict:
    """Run one scenario; return the result dict (also written to ``out_dir/result.json``).

    ``scenario`` is a :class:`~reasoner.run.scenario.Scenario` or a path to a scenario
    file; ``strategy`` and ``seed`` override the file's. ``echo`` receives each
    step line as it happens; ``emit`` each event of the run as it happens
    (:mod:`reasoner.run.recording`), ending with ``{"k": "end", "result": ...}``. ``experience`` is an
    experience store's file (:mod:`planning.experience`): the map starts from its beliefs (revised for
    the time passed: crowding expired, fixed obstacles kept) and the run's session and what the map
    learned are saved into it at the end; the result's ``experience`` is then ``{file,
    records_loaded, records_saved}`` (the key is there only with ``experience``). ``plans`` chooses the
    planned paths ``trajectory.png`` draws (:data:`reasoner.run.pictures.PLAN_CHOICES`). Bad input raises
    :class:`~reasoner.run.scenario.ScenarioError`
    (or :class:`~reasoner.run.strategy.StrategyError`) before the robot moves.
    """
    from reasoner.bridge.engine import Engine  # pyswip: not in the batch's fork server (reasoner.batch.preload)

    sc: Scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    sc = sc.with_overrides(strategy=strategy, seed=seed)
    out = Path(out_dir) if out_dir is not None else Path("runs") / f"{sc.name}-{sc.seed}"
    steps: list[str] = []
    rec = None

    def log(line: str) -> None:
        stamp = f"[{sim.sim_time:7.1f}s] " if sim is not None else ""
        steps.append(stamp + line)
        if echo is not None:
            echo(stamp + line)
        if rec is not None:
            rec.step(sim.sim_time, line)

    wall0 = time.perf_counter()
    m = sc.fresh_map()
    sim = None
    engine = Engine.instance()
    # Vet the strategy before anything moves (StrategyError propagates as bad input).
    info = load_strategy(engine, sc.strategy, sandbox=sandbox, exclusive=True)
    entry_key = sc.entry_key
    if entry_key not in info.entries:
        declared = ", ".join(sorted(info.entries)) or "none"
        called = (f" (called as {sc.entry}(Goal{''.join(f', Arg{i + 1}' for i in range(len(sc.args)))}): "
                  f"the goal and the {len(sc.args)} argument{'s' * (len(sc.args) != 1)} of args)") if sc.args else ""
        raise StrategyError(f"{sc.strategy}: entry point {entry_key} is not declared{called} (declared: {declared})")
    if sc.start_time is not None:
        m.graph.graph["start_time"] = sc.start_time  # the time of day of the run's time 0
    store, loaded = (None, 0) if experience is None else open_experience(experience, m, start_time=sc.start_time)
    try:
        sim = sc.simulation(m, gui=gui)
    except BaseException:
        if store is not None:
            store.close()
        raise
    try:
        from navlevel.sim import TICK  # pybullet: where the simulation starts

        title = f"{sc.name}, {sc.strategy.name}, seed {sc.seed}"
        if pictures or emit is not None:
            page = viewer.static_data(m, sim.record(), title=title, sonar=sonar_geometry(sim))
            if emit is not None:
                emit({"k": "init", "data": page})
                start_watch(engine, emit)
            rec = Recorder(sim, lambda: engine.context.counters.get("planned_paths", []), emit=emit)
        engine.set_context(map=m, nav=sim, log=log, limits=RunLimits(
            sc.time_limit, time.monotonic() + limits.wall, limits.wall, query_tick=TICK,
            on_tick=rec.poll if rec is not None else None))
        shown_goal = (f"{sc.goal} ({sc.goal_node})" if not isinstance(sc.goal, list)
                      else "[" + ", ".join(f"{g} ({n})" for g, n in zip(sc.goal, sc.goal_node)) + "]")
        log(f"scenario {sc.name}: {sc.start} -> {shown_goal}, strategy {sc.strategy.name}, "
            f"seed {sc.seed}, {sc.navlevel} navigation level")
        if store is not None:
            cut = sorted(f"{a}-{b}" for a, b, acc in m.graph.edges(data="accessible") if not acc)
            log(f"experience {experience}: {loaded} records loaded; believed inaccessible: {', '.join(cut) or 'none'}")
        goal_text = sc.entry_goal()
        outcome = run_entry(
            engine,
            goal_text,
            inference_limit=limits.inferences,
            wall_limit=limits.wall,
            sim_time_limit=sc.time_limit,
        )
        final_node = sim.query_position()
        result_outcome, reason, reason_term = outcome.outcome, outcome.reason, outcome.reason_term
        stops = stop_reports(m, sc, sim.trajectory)
        goal_distance = None
        if isinstance(sc.goal, list):
            missed = [s["goal"] for s in stops if not s["reached"]]
            if result_outcome == "success" and missed:
                result_outcome = "failure"
                reason_term = {"functor": "stops_not_reached", "args": [missed]}
                reason = f"the strategy succeeded but the robot did not reach {', '.join(missed)}"
        else:
            pos = m.object_positions.get(sc.goal)
            if pos is not None:
                _, x, y, _ = sim.trajectory[-1]
                goal_distance = round(math.hypot(x - pos[0], y - pos[1]), 3)
            if result_outcome == "success" and final_node != sc.goal_node:
                result_outcome = "failure"
                reason = f"the strategy succeeded but the robot is in {final_node}, not in {sc.goal_node}"
                reason_term = {"functor": "not_in_goal_node", "args": [final_node, sc.goal_node]}
            elif result_outcome == "success" and goal_distance is not None and goal_distance > OBJECT_REACH:
                result_outcome = "failure"
                reason = (f"the strategy succeeded but the robot is {goal_distance:.2f} m from {sc.goal}, "
                          f"more than {OBJECT_REACH:g} m")
                reason_term = {"functor": "not_near_goal_object", "args": [sc.goal, goal_distance]}
        counters = engine.context.counters
        record = sim.record()
        result = {
            "scenario": sc.name,
            "strategy": sc.strategy.name,
            "seed": sc.seed,
            "outcome": result_outcome,
            "reason": reason or "",
            "reason_term": reason_term,
            "goal": sc.goal,
            "goal_node": sc.goal_node,
            "final_node": final_node,
            "goal_distance": goal_distance,
            "stops": stops if isinstance(sc.goal, list) else None,
            "entry": sc.entry,
            "args": list(sc.args),
            "sim_time": round(sim.sim_time, 3),
            "wall_time": round(time.perf_counter() - wall0, 3),
            "distance": round(sim.distance, 3),
            "replans": counters.get("replans", 0),
            "planner_calls": counters.get("planner_calls", 0),
            "navigations": counters.get("navigations", 0),
            "failures": [
                {"kind": f["kind"], "at": round(f["at"], 3), "arc": list(f.get("arc") or [])}
                for f in record.get("failures", [])
            ],
            "history": list(sim.query_navigation_history()),
            "navlevel": sc.navlevel,
            "planned_paths": [list(p) for p in counters.get("planned_paths", [])],
            "inaccessible_arcs": sorted(
                sorted((a, b)) for a, b, acc in m.graph.edges(data="accessible") if not acc
            ),
            "blocked_transits": [list(t) for t in blocked_transits(m)],
            "revisions": list(counters.get("revisions", [])),
        }
        if "faults" in record:  # the scenario has faults: every one drawn, where and when
            result["faults"] = record["faults"]
        if store is not None:
            saved = save_run(store, m, outcome=result_outcome, history=result["history"], details={
                "scenario": sc.name, "strategy": sc.strategy.name, "seed": sc.seed, "reason": result["reason"],
                "sim_time": result["sim_time"], "failures": result["failures"],
                "planned_paths": result["planned_paths"], "start_time": sc.start_time,
            }, start_time=sc.start_time)
            result["experience"] = {"file": str(experience), "records_loaded": loaded, "records_saved": saved}
        log(f"outcome {result_outcome}" + (f": {reason}" if reason else "")
            + f"; in {final_node} after {sim.sim_time:.1f} s, {sim.distance:.1f} m, "
            f"{result['navigations']} navigations, {result['replans']} replans "
            f"({result['planner_calls']} planner calls)")
        trace_text = display.text_tree(outcome.trace)
        out.mkdir(parents=True, exist_ok=True)
        (out / "result.json").write_text(json.dumps(result, indent=2) + "\n")
        (out / "trace.txt").write_text(trace_text + "\n")
        (out / "trace.dot").write_text(display.dot(outcome.trace) + "\n")
        (out / "steps.txt").write_text("\n".join(steps) + "\n")
        if rec is not None:
            rec.finish()
        if pictures:
            from . import pictures as pics

            viewer.write_run_html(out / "run.html", viewer.run_data(
                page, trajectory=sim.trajectory, samples=rec.samples, plans=rec.plans, record=record,
                trace=outcome.trace, steps=steps, result=result,
            ))

            pics.trajectory_png(
                out / "trajectory.png", m, record, sim.trajectory, result["planned_paths"],
                title=f"{sc.name}, {sc.strategy.name}, seed {sc.seed}: {result_outcome}", plans=plans,
            )
            if animate:
                pics.run_gif(out / "run.gif", m, record, sim.frames(every=0.5))
        if emit is not None:
            emit({"k": "end", "result": dict(result)})
        result["trace_text"] = trace_text
        result["out_dir"] = str(out)
        return result
    finally:
        if emit is not None:
            stop_watch(engine)
        engine.set_context(map=None, nav=None, log=None)
        sim.close()
        if store is not None:
            store.close()


def stop_reports(m, sc: Scenario, trajectory) -> list[dict]:
    """For each stop of the scenario's goal (a list, or the one goal): was it reached during the run?

    A stop that is an object with a position is reached when the robot's centre came within
    :data:`OBJECT_REACH` of it; any other stop (a node, an object without a position: its node) when
    the robot's centre came :data:`INSIDE_MARGIN` inside its node's area (or to its centre, for an
    area too small for that margin): inside the room, not only the nose through the door. Each
    report is ``{goal, node, reached, distance}``, ``distance`` the closest the robot came to the
    object's position or to the area's centre (metres).
    """
    pts = [(x, y) for _, x, y, _ in trajectory]
    out = []
    for goal, node in zip(sc.stops, sc.goal_node if isinstance(sc.goal_node, list) else [sc.goal_node]):
        attrs = m.graph.nodes[node]
        pos = m.object_positions.get(goal)
        ref = pos if pos is not None else (attrs["x"], attrs["y"])
        dist = min(math.hypot(x - ref[0], y - ref[1]) for x, y in pts)
        if pos is not None:
            reached = dist <= OBJECT_REACH
        else:
            x0, y0, x1, y1 = rect(attrs)
            mx, my = min(INSIDE_MARGIN, (x1 - x0) / 2), min(INSIDE_MARGIN, (y1 - y0) / 2)
            reached = any(x0 + mx <= x <= x1 - mx and y0 + my <= y <= y1 - my for x, y in pts)
        out.append({"goal": goal, "node": node, "reached": bool(reached), "distance": round(dist, 3)})
    return out


def prepare_out_dir(path, *, option: str = "--out") -> Path:
    """Check, before a run starts, that ``path`` can take the run's files; create the folder.

    Raise :class:`OutDirError` (one line, naming ``option`` and the path) when the
    path is an existing file, cannot be created, cannot be written to, or holds a
    folder where a run file (:data:`RUN_FILES`) would go.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise OutDirError(f"{option} {p}: exists and is not a directory")
    try:
        p.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=p):
            pass
    except OSError as exc:
        raise OutDirError(f"{option} {p}: cannot write there ({exc.strerror or exc})") from None
    for name in RUN_FILES:
        if (p / name).is_dir():
            raise OutDirError(f"{option} {p}: {name} there is a directory")
    return p

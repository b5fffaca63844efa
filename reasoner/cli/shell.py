"""``tacnav shell``: the real SWI-Prolog toplevel, inside the embedded engine, with every primitive.

What it gives, and how:

* **The toplevel** is SWI-Prolog's own (``'$toplevel':'$toplevel'`` run as a
  query of :class:`reasoner.bridge.engine.Engine`): line editing and history when the
  terminal is a tty, ``;`` for more answers, ``help(Name)`` for a primitive's
  documentation (``reasoner/prolog/primitives.pl`` defines ``help/1`` for primitives
  and tacticals and falls back to SWI-Prolog's own help for the rest).
* **Leaving**: ``halt.`` (or ``halt(N).``) typed at the prompt is rewritten by a
  ``user:expand_query/4`` hook into end-of-file, so it ends the toplevel like
  Ctrl-D does and control returns to Python, which closes the simulation and
  exits with status N (0). A ``halt`` reached inside a goal (a strategy's
  ``navigate_to(printer_ux)`` that calls ``halt(0)``, or ``X = 1, halt(4).``)
  does not end the session: ``reasoner/prolog/runs.pl``'s ``at_halt/1`` hook
  cancels it with a warning, and ``halt`` fails inside the goal. (Should a
  goal end the process some other way, an ``at_halt/1`` hook closes the
  simulation first.)
* **Ctrl-C**: pyswip starts SWI-Prolog with ``--nosignals``, so by default
  SIGINT would reach Python's handler, which only runs when Python gets
  control again: a pure-Prolog loop (``repeat, fail``) could not be
  interrupted. The shell installs Prolog's own handler for the session,
  ``on_signal(int, _, debug)``: Ctrl-C stops the running goal at the next
  inference and shows SWI-Prolog's ``Action (h for help) ?`` menu (``a``
  aborts back to the prompt, ``c`` continues, ``t`` traces). The toplevel is
  run through ``PL_toplevel()``, SWI-Prolog's C query loop, which prints
  uncaught errors and restarts after an abort, as ``swipl`` does. Inside the
  two long primitives that run the simulator in Python (``wait_navigation/1``,
  ``wait/1``) SIGINT is handed to Python for the duration of the call: Ctrl-C
  stops the call at once with ``tacnav_error(interrupted, ...)`` (the robot
  stays where it is; ``query_state/1`` tells what the navigation is doing).
  Any other primitive is short; an interrupt arriving during one acts when it
  returns. Python's SIGINT handler is put back when the session ends.
* **The world**: ``--map`` loads a map (planners and map primitives work;
  interface primitives raise ``tacnav_error(no_navigation, ...)``);
  ``--scenario`` loads a scenario and starts its pybullet simulation (DIRECT
  mode unless ``--gui``) behind the interface, so that
  ``query_position(P), shortest_path(P, printer_room, Path),
  start_navigation(Path), wait_navigation(S).`` drives the robot. Every step
  that acts or decides is echoed as a ``%`` comment line with the simulated
  time. The scenario's strategy file is loaded (and vetted), so its entry
  point can be called at the prompt (``navigate_to(printer_ux).``);
  ``--strategy FILE`` loads more (a file that defines an entry point an
  earlier one defined is warned about; ``help(navigate_to)`` shows the
  entry points' declared docs).
* **Saying what happened** (``reasoner/prolog/primitives.pl``, THE SHELL): a
  failed query whose tactic gave a reason prints ``% why: Reason`` under
  ``false.``; a query calling an unknown predicate is one error line naming
  the similar ones (``did you mean shortest_path/3?``) instead of
  SWI-Prolog's "Correct to:" question, and ``debug_on_error`` is off for the
  session, so no error drops into the tracer; ``trace_show.`` prints the
  trace tree of the last query, ``trajectory('run.png').`` draws the run so
  far (as ``trajectory.png``).
* **The live view**: with ``--scenario`` and ``--view``, the run's page
  (:mod:`reasoner.run.viewer`) is served on ``127.0.0.1`` (a free port,
  printed) and follows the session (:mod:`reasoner.run.live`): the robot
  moving, the trace growing, the steps, as the queries typed at the prompt
  make them. The page only reads; the server stops when the session ends.
"""

from __future__ import annotations

import ctypes
import dataclasses
import signal
import sys
from pathlib import Path

from .run import gui_unavailable

__all__ = ["HELP", "DESCRIPTION", "add_arguments", "main", "run_shell"]

HELP = "interactive Prolog session with every primitive (and a simulated robot with --scenario)"
DESCRIPTION = (
    "Open SWI-Prolog's own toplevel inside the tacnav engine: every primitive is available, "
    "help(Name) shows a primitive's (or a loaded strategy entry point's) documentation, halt. or Ctrl-D "
    "leaves; Ctrl-C stops wait/1 and wait_navigation/1 at once and opens SWI-Prolog's Action menu in any "
    "other goal (a = abort). A failed query says why (% why: Reason); trace_show. prints the last query's "
    "trace tree, trajectory('run.png'). draws the run so far. With --scenario, the scenario's pybullet "
    "simulation runs behind the navigation interface, e.g. "
    "?- query_position(P), shortest_path(P, printer_room, Path), start_navigation(Path), wait_navigation(S)."
)


def add_arguments(parser) -> None:
    parser.add_argument("--map", metavar="MAP", help="a map file (YAML), e.g. scenarios/maps/irst.yaml")
    parser.add_argument("--scenario", metavar="SCENARIO",
                        help="a scenario file: its map, and its simulation behind the interface")
    parser.add_argument("--strategy", metavar="FILE", nargs="+", action="extend", default=[],
                        help="strategy files to load (and vet) before the prompt (repeatable); a file "
                        "defining an entry point another one defined is warned about: the last one loaded wins")
    parser.add_argument("--seed", type=int, default=None, help="the simulation's seed (default: the scenario's)")
    parser.add_argument("--gui", action="store_true", help="show the pybullet GUI (needs a display)")
    parser.add_argument("--experience", metavar="FILE",
                        help="with --scenario: an experience store (SQLite, created if missing); the session "
                        "starts from its beliefs and saves what it learned there when it ends")
    parser.add_argument("--quiet", action="store_true", help="do not echo the steps as %% lines")
    parser.add_argument("--view", action="store_true",
                        help="with --scenario: serve the run's page on http://127.0.0.1:PORT/ (a free port, printed) "
                        "and stream the session to it live (loopback only; the page changes nothing)")


def _error(msg: str) -> int:
    print(f"tacnav shell: {msg}", file=sys.stderr)
    return 2


def main(args) -> int:
    from planning.errors import TacnavError

    from reasoner.bridge.engine import Engine, PrologError
    from reasoner.run.scenario import resolve_strategy

    if args.map and args.scenario:
        return _error("give --map or --scenario, not both (a scenario names its map)")
    if args.experience and not args.scenario:
        return _error("--experience needs --scenario (a session's experience is its robot's)")
    if args.gui and (why := gui_unavailable()):
        return _error(why)
    if args.view and not args.scenario:
        return _error("--view needs --scenario (it shows the simulated robot)")
    engine = Engine.instance()
    strategies = list(args.strategy)
    sim = None
    m = None
    store = None
    banner = []
    try:
        if args.scenario:
            from reasoner.run.scenario import load_scenario

            sc = load_scenario(args.scenario)
            if args.seed is not None:
                sc = sc.with_overrides(seed=args.seed)
            m = sc.fresh_map()
            if sc.start_time is not None:
                m.graph.graph["start_time"] = sc.start_time
            if args.experience:
                from planning.experience import open_experience

                from .run import experience_path

                store, loaded = open_experience(experience_path(args.experience), m, start_time=sc.start_time)
                banner.append(f"experience {args.experience}: {loaded} records loaded")
            sim = sc.simulation(m, gui=args.gui)
            banner.append(f"scenario {sc.name}: robot in {sc.start}, goal {sc.goal} ({sc.goal_node}), "
                          f"seed {sc.seed}, {sc.navlevel} navigation level; try {sc.entry}({sc.goal}).")
            strategies.insert(0, str(sc.strategy))
        elif args.map:
            from planning.map import load_map

            m = load_map(args.map)
        if m is not None:
            banner.insert(0, m.summary().splitlines()[0])
    except (TacnavError, OSError, ValueError) as exc:
        if sim is not None:
            sim.close()
        if store is not None:
            store.close()
        return _error(str(exc))

    view = None
    if args.view:
        view = _LiveView(engine, sim, m, f"{sc.name}, shell session, seed {sc.seed} (live)")
        banner.append(f"live view: {view.server.url} (loopback only)")

    def log(line: str) -> None:
        if not args.quiet:
            stamp = f"[{sim.sim_time:7.1f}s] " if sim is not None else ""
            print(f"% {stamp}{line}", flush=True)
        if view is not None:
            view.recorder.step(sim.sim_time, line)

    limits = _Interruptible(on_tick=view.recorder.poll if view else None) if sim is not None else None
    engine.set_context(map=m, nav=sim, log=log, limits=limits)
    try:
        defined_in: dict[str, str] = {}
        for f in dict.fromkeys(strategies):
            try:
                entries = _load_strategy(engine, resolve_strategy(f, Path.cwd(), source="--strategy"))
            except (TacnavError, PrologError, OSError) as exc:
                return _error(str(exc))
            banner.append(f"strategy {Path(f).name}: entries {', '.join(entries) or 'none'}")
            for e in entries:
                if e in defined_in and defined_in[e] != Path(f).name:
                    banner.append(f"warning: {Path(f).name} defines {e} again ({defined_in[e]} did): "
                                  f"{e} is {Path(f).name}'s now, the last file loaded wins")
                defined_in[e] = Path(f).name
        _register_shell_predicates(engine, m, sim)
        if view is None:
            status = run_shell(engine, banner)
        else:
            with view.watching():
                status = run_shell(engine, banner)
        if store is not None:
            try:
                _save_session(store, m, sim, sc)
            except TacnavError as exc:
                return _error(str(exc))
        return status
    finally:
        engine.set_context()
        if view is not None:
            view.close()
        if sim is not None:
            sim.close()
        if store is not None:
            store.close()


def _save_session(store, m, sim, sc) -> None:
    """Save the session (outcome: whether the robot is in the goal's node) and what the map learned."""
    from planning.experience import save_run

    here = sim.query_position()
    failures = [{"kind": f["kind"], "at": round(f["at"], 3), "arc": list(f.get("arc") or [])}
                for f in sim.record().get("failures", [])]
    m.now = sim.sim_time
    saved = save_run(store, m, outcome="success" if here == sc.goal_node else "failure",
                     history=list(sim.query_navigation_history()),
                     details={"scenario": sc.name, "seed": sc.seed, "shell": True,
                              "sim_time": round(sim.sim_time, 3), "failures": failures,
                              "start_time": sc.start_time}, start_time=sc.start_time)
    print(f"% experience {store.path}: {saved} records saved", flush=True)


class _LiveView:
    """The session's live view: a recorder of the simulation that feeds the page's server."""

    def __init__(self, engine, sim, m, title: str):
        from reasoner.run import viewer
        from reasoner.run.live import Feed, LiveServer
        from reasoner.run.recording import Recorder, sonar_geometry

        self.engine = engine
        self.feed = Feed()
        self.feed.publish({"k": "init", "data": viewer.static_data(m, sim.record(), title=title,
                                                                   sonar=sonar_geometry(sim))})
        self.recorder = Recorder(sim, lambda: engine.context.counters.get("planned_paths", []),
                                 emit=self.feed.publish)
        self.recorder.poll(flush=True)  # the robot where it starts
        self.server = LiveServer(self.feed, title=title)

    def watching(self):
        from reasoner.run.recording import watch_trace

        return watch_trace(self.engine, self.feed.publish)

    def close(self) -> None:
        self.recorder.finish()
        self.feed.publish({"k": "end", "result": {}})
        self.server.close()


class _PythonSigint:
    """While active, SIGINT goes to Python's handler (KeyboardInterrupt), then back to Prolog's.

    The handler in force (Prolog's, from ``on_signal(int, _, debug)``) is saved and
    restored as an opaque ``struct sigaction`` through libc, since Python's
    ``signal`` module only knows about its own handlers.
    """

    _libc = None

    def __enter__(self):
        if _PythonSigint._libc is None:
            _PythonSigint._libc = ctypes.CDLL(None, use_errno=True)
        self._saved = ctypes.create_string_buffer(512)  # larger than any struct sigaction
        self._ok = self._libc.sigaction(signal.SIGINT, None, self._saved) == 0
        signal.signal(signal.SIGINT, signal.default_int_handler)
        return self

    def __exit__(self, *exc):
        if self._ok:
            self._libc.sigaction(signal.SIGINT, self._saved, None)
        return False


class _Interruptible:
    """The shell's bounds on the navigation level (the context's ``limits``): Ctrl-C stops a long call.

    ``wait_navigation`` and ``wait`` run the simulator in Python for as long as
    simulated time needs; there Prolog's signal handler could only act once they
    return. Inside them SIGINT goes to Python instead: the call stops, and the
    bridge turns the KeyboardInterrupt into ``tacnav_error(interrupted, ...)``,
    which the toplevel prints before the next prompt. No time limit, and a
    query takes no simulated time (see :mod:`reasoner.primitives.context`).
    """

    query_tick = 0.0

    def __init__(self, on_tick=None):
        self._on_tick = on_tick  # before every tick (the live view's recorder): it only reads

    def check(self) -> None:
        pass

    def _stop(self) -> bool:
        self._on_tick()
        return False

    def wait_navigation(self, nav, timeout=None):
        stop = self._stop if self._on_tick is not None else None
        with _PythonSigint():
            return nav.wait_navigation(timeout, stop=stop)

    def wait(self, nav, seconds):
        stop = self._stop if self._on_tick is not None else None
        with _PythonSigint():
            return nav.wait(seconds, stop=stop)


_SHELL_PREDICATES = {"done": False, "world": None}


def _register_shell_predicates(engine, m, sim) -> None:
    """``trace_show/0`` and ``trajectory/1``, the shell's own predicates (not primitives: no strategy sees them)."""
    _SHELL_PREDICATES["world"] = (m, sim)
    if _SHELL_PREDICATES["done"]:
        return
    from reasoner.primitives.registry import DomainError, foreign

    def trace_show(ctx):
        from reasoner.run.display import text_tree
        from reasoner.run.strategy import read_trace

        start = engine.query_once("( nb_current('$tacnav_query_trace_from', F) -> true ; F = 0 )")["F"]
        nodes = read_trace(engine)
        last = [n for n in nodes if n.id > start]
        keep = {n.id for n in last}
        tree = [n if n.parent in keep else _as_root(n) for n in last]
        print(text_tree(tree) if tree else "% the last query applied no tactic (trace_reset/0 clears the trace)",
              flush=True)

    def trajectory(ctx, file):
        from reasoner.run import pictures

        m_, sim_ = _SHELL_PREDICATES["world"]
        if sim_ is None:
            raise DomainError("simulation", file, "trajectory/1 draws a simulated run: start the shell with "
                                                   "--scenario")
        if not str(file).endswith(".png"):
            raise DomainError("png_file", file, f"trajectory/1 writes a PNG file: {file!r} does not end in .png")
        try:
            path = pictures.trajectory_png(
                file, m_, sim_.record(), sim_.trajectory, ctx.counters["planned_paths"],
                title=f"the shell's run so far, t = {sim_.sim_time:.1f} s")
        except OSError as exc:
            raise DomainError("png_file", file, f"cannot write {file}: {exc.strerror or exc}") from None
        print(f"% wrote {path}", flush=True)

    engine.register(foreign("trace_show", trace_show))
    engine.register(foreign("trajectory", trajectory))
    _SHELL_PREDICATES["done"] = True


def _as_root(node):
    """A trace node whose parent is not shown, drawn as a root."""
    return dataclasses.replace(node, parent=0)


def _load_strategy(engine, path) -> list[str]:
    from reasoner.run.strategy import load_strategy

    info = load_strategy(engine, path, exclusive=False)
    return sorted(info.entries)


_HOOKS = (
    "retractall(user:'$tacnav_shell_active'), assertz(user:'$tacnav_shell_active'),"
    " nb_setval('$tacnav_shell_status', 0), on_signal(int, Old, debug),"
    # a halt inside a goal is cancelled (tactic_runs:halt_guard/0)
    " nb_setval(tacnav_halt_guard, shell),"
    # paths are long lists: show answers whole (the default cuts lists after 10 elements)
    " set_prolog_flag(answer_write_options, [quoted(true), portray(true), max_depth(0), spacing(next_argument)]),"
    # an error is one line, never the tracer's "Exception: (10) ... ?" (e.g. a mistyped name refused at
    # "Correct to:"); Ctrl-C's menu still traces on request
    " current_prolog_flag(debug_on_error, DebugOnError), set_prolog_flag(debug_on_error, false)"
)


def run_shell(engine, banner=()) -> int:
    """Run the toplevel until ``halt.`` or end of input; return the exit status ``halt(N)`` asked for."""
    print("% tacnav shell: SWI-Prolog with every tacnav primitive. help(Name) documents one; "
          "`tacnav primitives` lists them.")
    for line in banner:
        print(f"% {line}")
    print("% trace_show. prints the last query's trace tree; trajectory('run.png'). draws the run so far.")
    print("% halt. or Ctrl-D to leave. Ctrl-C stops wait/1 and wait_navigation/1 at once (the robot stays where "
          "it is); in any other goal it opens SWI-Prolog's Action menu (a = abort, c = continue).", flush=True)
    saved = engine.query_once("current_prolog_flag(answer_write_options, W)")["W"]
    hooks = engine.query_once(_HOOKS)
    old, debug_on_error = hooks["Old"], hooks["DebugOnError"]
    _install_at_halt(engine)
    try:
        engine.toplevel()
        status = engine.query_once("nb_getval('$tacnav_shell_status', S)")["S"]
    finally:
        engine.query_once(f"retractall(user:'$tacnav_shell_active'), on_signal(int, _, {old}),"
                          " nb_setval(tacnav_halt_guard, none),"
                          f" set_prolog_flag(debug_on_error, {debug_on_error}),"
                          f" set_prolog_flag(answer_write_options, {saved})")
        signal.signal(signal.SIGINT, signal.default_int_handler)
    print()
    return int(status)


_AT_HALT = {"done": False}


def _install_at_halt(engine) -> None:
    """Close the simulation if a goal calls halt/0,1 (the process then ends the Prolog way)."""
    if _AT_HALT["done"]:
        return
    from reasoner.primitives.registry import foreign

    def cleanup(ctx):
        try:
            if ctx.nav is not None:
                ctx.nav.close()
            sys.stdout.flush()
        except BaseException:  # noqa: BLE001
            pass

    engine.register(foreign("$tacnav_shell_cleanup", cleanup))
    engine.query_once("at_halt(user:'$tacnav_shell_cleanup')")
    _AT_HALT["done"] = True

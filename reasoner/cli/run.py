"""``tacnav run``: run one scenario with a strategy in the simulator."""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import ctypes.util
import math
import os
import sys
import tempfile
import threading
from pathlib import Path

HELP = "run a scenario: a strategy navigates the simulated robot; writes result.json, traces and pictures"
DESCRIPTION = (
    "Run SCENARIO (a scenario YAML file): its strategy's entry point is called on the goal, "
    "the simulated robot navigates, and one line is printed per tactic step that acts or decides. "
    "Writes result.json, trace.txt, trace.dot, steps.txt, trajectory.png and run.html (the run in a browser; "
    "run.gif with --animate) to --out. With --view the same page is served on 127.0.0.1 while the run "
    "goes on, and follows it live. The run is made in a child process: past its wall-clock limit the run is aborted "
    "(outcome timeout, with its trace), and a process still there --hard-timeout seconds after it "
    "started is killed (result.json then says so). The child's memory and CPU time are capped "
    "(--memory-limit, --cpu-limit): a run past a cap ends as error, the cap as its reason. "
    "Exit code 0 for success, 1 for another outcome, 2 for bad input."
)


def positive_seconds(text: str) -> float:
    """An argparse type: a finite number of seconds above zero."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive, finite number of seconds")
    return v


def add_experience_argument(p) -> None:
    """``--experience FILE``, as ``tacnav run``, ``replay`` and ``shell`` take it."""
    p.add_argument("--experience", metavar="FILE",
                   help="an experience store (SQLite, created if missing): the run starts from the map plus "
                   "the store's beliefs (crowding expired, fixed obstacles kept until passed again or an "
                   "hour of simulated time) and saves its session and what it learned there at its end")


def experience_path(value):
    """The store's path as the run's process needs it (absolute), or None; ExperienceError if it cannot be one."""
    if value is None:
        return None
    from planning.experience import ExperienceError

    p = Path(value)
    if p.is_dir():
        raise ExperienceError(f"--experience {value}: is a directory, not an experience store file")
    if not p.parent.is_dir():
        raise ExperienceError(f"--experience {value}: no folder {p.parent}")
    return str(p.resolve())


def gui_unavailable() -> str | None:
    """Why ``--gui`` cannot open a window here (no X display on Linux), or None when it can try.

    pybullet's GUI exits the process when it cannot reach the display; the commands ask this first
    and give a one-line error instead.
    """
    if not sys.platform.startswith("linux"):
        return None
    display = os.environ.get("DISPLAY")
    if not display:
        return "--gui needs a display, and DISPLAY is not set (run without --gui; --animate writes run.gif)"
    try:
        x11 = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6")
    except OSError:
        return None  # no Xlib to ask: let pybullet try
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    handle = x11.XOpenDisplay(display.encode())
    if not handle:
        return f"--gui needs a display, and DISPLAY={display} cannot be opened (run without --gui)"
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    x11.XCloseDisplay(handle)
    return None


def non_negative_seconds(text: str) -> float:
    """An argparse type: a finite number of seconds, zero or more."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not math.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number of seconds, zero or more")
    return v


def add_arguments(p):
    from .batch import _one_line_errors, add_cap_arguments

    _one_line_errors(p)
    p.add_argument("scenario", metavar="SCENARIO", help="scenario file, e.g. scenarios/irst_printer.yaml")
    p.add_argument("--strategy", metavar="FILE", help="strategy .pl file instead of the scenario's "
                   "(a bare name means a shipped strategy, e.g. plan_execute.pl)")
    p.add_argument("--seed", type=int, metavar="N", help="seed instead of the scenario's")
    p.add_argument("--entry", metavar="NAME", help="the entry point to call instead of the scenario's "
                   "(called as NAME(Goal) or, with the scenario's args, NAME(Goal, Arg1, ...))")
    p.add_argument("--goal", metavar="G", action="append",
                   help="the goal instead of the scenario's: a node or an object; repeated, or a comma list "
                   "(--goal a,b,c), a list of stops: the entry point is called with the list")
    p.add_argument("--start", metavar="NODE", help="the start node instead of the scenario's")
    p.add_argument("--gui", action="store_true", help="open a pybullet window (needs a display)")
    p.add_argument("--plans", choices=("auto", "all", "last", "none"), default="auto",
                   help="the planned paths trajectory.png draws: auto (default: every plan up to 6, else the "
                   "first and the last 5), all, last, none")
    p.add_argument("--animate", action="store_true", help="also write run.gif, the run seen from above")
    p.add_argument("--view", action="store_true",
                   help="serve the run's page on http://127.0.0.1:PORT/ (a free port, printed) and stream the run "
                   "to it live; loopback only, the page changes nothing in the run, the server stops when it ends")
    p.add_argument("--view-wait", type=non_negative_seconds, default=60.0, metavar="S",
                   help="with --view, start the run once a page follows it, or after S wall seconds (default 60; "
                   "0: at once)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/<scenario>-<seed>/); "
                   "checked before the run starts")
    p.add_argument("--sandbox", action="store_true",
                   help="load the strategy with SWI-Prolog's library(sandbox): refuse unsafe goals")
    p.add_argument("--wall-limit", type=positive_seconds, metavar="S",
                   help="the run's wall-clock limit in seconds: past it the run ends as timeout, "
                   "with its trace (default 300)")
    p.add_argument("--hard-timeout", type=positive_seconds, metavar="S",
                   help="kill the run's process after S wall seconds and record the run as timeout "
                   "(default: the wall limit + 30)")
    add_cap_arguments(p, default_memory="the machine's memory less 1 GB", default_cpu="the wall limit + 30")
    add_experience_argument(p)
    p.add_argument("--quiet", action="store_true", help="print only the summary")


def main(args) -> int:
    from planning.errors import TacnavError

    from reasoner.batch.supervised import run_supervised
    from reasoner.run.runner import DEFAULT_LIMITS, prepare_out_dir
    from reasoner.run.scenario import load_scenario

    if args.gui and (why := gui_unavailable()):
        print(f"tacnav run: {why}", file=sys.stderr)
        return 2
    try:
        sc = load_scenario(args.scenario).with_overrides(
            strategy=args.strategy, seed=args.seed, entry=args.entry, goal=goal_option(args.goal), start=args.start)
        out = prepare_out_dir(Path(args.out) if args.out else Path("runs") / f"{sc.name}-{sc.seed}",
                              option="--out" if args.out else "output folder")
        spec = {
            "scenario": sc.name, "data": dict(sc.raw), "source": str(args.scenario),
            "base_dir": str(Path(args.scenario).resolve().parent), "path": str(Path(args.scenario).resolve()),
            "strategy": str(sc.strategy), "seed": sc.seed, "sandbox": args.sandbox,
            "wall_limit": args.wall_limit or DEFAULT_LIMITS.wall, "pictures": True, "out_dir": str(out),
            "gui": args.gui, "animate": args.animate, "plans": args.plans, "echo": not args.quiet,
            "memory_limit": args.memory_limit, "cpu_limit": args.cpu_limit,
            "experience": experience_path(args.experience),
        }
        with _live_view(spec, f"{sc.name}, {sc.strategy.name}, seed {sc.seed} (live)", args.view_wait) if args.view \
                else contextlib.nullcontext():
            result = run_supervised(spec, sc, hard_timeout=args.hard_timeout)
    except TacnavError as exc:
        print(f"tacnav run: {exc}", file=sys.stderr)
        return 2
    print()
    print(summary(result))
    return 0 if result["outcome"] == "success" else 1


def goal_option(values: list[str] | None):
    """``--goal`` as the scenario's ``goal``: None (not given), one stop, or a list of stops (the option
    repeated, or comma lists).

    >>> goal_option(["a"]), goal_option(["a,b", "c"]), goal_option(None)
    ('a', ['a', 'b', 'c'], None)
    >>> goal_option(["printer_ux,,"])
    Traceback (most recent call last):
    planning.errors.ScenarioError: --goal 'printer_ux,,': stop 2 is empty
    """
    from planning.errors import ScenarioError

    if not values:
        return None
    stops = []
    for v in values:
        for i, g in enumerate(v.split(","), 1):
            if not g.strip():
                raise ScenarioError(f"--goal {v!r}: stop {i} is empty")
            stops.append(g.strip())
    if len(values) == 1 and "," not in values[0]:
        return stops[0] if stops else values[0]
    return stops


@contextlib.contextmanager
def _live_view(spec: dict, title: str, wait: float):
    """Serve the live view while the run (in its child process) writes its events to a file the server reads."""
    from reasoner.run.live import Feed, LiveServer, follow_file

    with tempfile.TemporaryDirectory(prefix="tacnav-live-") as tmp:
        events = Path(tmp) / "events.jsonl"
        events.touch()
        spec["live"] = str(events)
        feed = Feed()
        server = LiveServer(feed, title=title)
        done = threading.Event()
        reader = follow_file(events, feed, done=done)
        print(f"live view: {server.url} (loopback only)", flush=True)
        if wait > 0:
            print(f"waiting for a page to open it (at most {wait:g} s) before the run starts", flush=True)
            server.wait_for_page(wait)
        try:
            yield server
        finally:
            done.set()
            reader.join(10)
            feed.publish({"k": "end", "result": {}})  # for a run killed before it said it ended
            server.close()


def _num(value, fmt: str) -> str:
    return "?" if value is None else format(value, fmt)


def _goal_text(r: dict) -> str:
    goal, node = r["goal"], r["goal_node"]
    if isinstance(goal, list):
        nodes = node if isinstance(node, list) else [None] * len(goal)
        return "[" + ", ".join(g if g == n or n is None else f"{g} ({n})" for g, n in zip(goal, nodes)) + "]"
    text = f"{goal} ({node})"
    if r.get("goal_distance") is not None:
        text += f", {r['goal_distance']:.2f} m from it at the end"
    return text


def summary(r: dict) -> str:
    """The end-of-run summary, a few lines for people (a result written after a kill has no figures)."""
    lines = [
        f"{r['scenario']} with {r['strategy']} (seed {r['seed']}): {r['outcome'].upper()}"
        + (f" - {r['reason']}" if r.get("reason") else ""),
        f"  goal {_goal_text(r)}, robot in {r['final_node'] or '?'}",
        f"  {_num(r['sim_time'], '.1f')} s simulated, {_num(r['wall_time'], '.1f')} s wall, "
        f"{_num(r['distance'], '.1f')} m driven, {_num(r['navigations'], 'd')} navigations, "
        f"{_num(r['replans'], 'd')} replans",
    ]
    if r.get("stops"):
        lines.append("  stops: " + ", ".join(f"{s['goal']} {'reached' if s['reached'] else 'NOT reached'}"
                                             for s in r["stops"]))
    if r["failures"]:
        fails = ", ".join(f"{f['kind']}({','.join(f['arc'])}) at {f['at']:.0f}s" for f in r["failures"])
        lines.append(f"  failures: {fails}")
    if r["history"]:
        lines.append(f"  history: {' -> '.join(r['history'])}")
    if r.get("experience"):
        x = r["experience"]
        lines.append(f"  experience {x['file']}: {x['records_loaded']} records loaded, {x['records_saved']} saved")
    if r.get("note"):
        lines.append(f"  note: {r['note']}")
    from reasoner.run.runner import RUN_FILES

    out = Path(r["out_dir"])
    wrote = [n for n in RUN_FILES if (out / n).is_file()] or ["result.json"]
    lines.append(f"  wrote {r['out_dir']}/ ({', '.join(wrote)})")
    return "\n".join(lines)


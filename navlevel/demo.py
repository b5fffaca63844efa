"""``python -m navlevel``: drive the robot from the reception to the printer room and say what happened."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from planning.errors import TacnavError
from planning.map import load_map

from .sim import NAVLEVELS, Simulation

__all__ = ["main"]

DEFAULT_MAP = Path(__file__).resolve().parent.parent / "scenarios" / "maps" / "irst.yaml"
DEFAULT_PATH = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "printer_room"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m navlevel",
        description="Drive the simulated robot along a path of the IRST map (no planner, no strategy) "
        "and print the navigation level's states, position, history and distance.",
    )
    ap.add_argument("--map", default=str(DEFAULT_MAP), help="map file (default: the IRST map)")
    ap.add_argument("--path", nargs="+", default=DEFAULT_PATH, metavar="NODE",
                    help="the node path to drive (default: reception ... printer_room)")
    ap.add_argument("--seed", type=int, default=7, help="random seed (default 7)")
    ap.add_argument("--navlevel", choices=sorted(NAVLEVELS), default="smart", help="navigation level (default smart)")
    ap.add_argument("--gui", action="store_true", help="open a pybullet window and run in real time")
    args = ap.parse_args(argv)
    try:
        m = load_map(args.map)
        sim = Simulation(m, args.path[0], seed=args.seed, navlevel=args.navlevel, gui=args.gui)
    except (ValueError, OSError, TacnavError) as exc:
        print(f"python -m navlevel: {exc}", file=sys.stderr)
        return 2
    with sim:
        try:
            sim.start_navigation(args.path)
        except (ValueError, TacnavError) as exc:
            print(f"python -m navlevel: {exc}", file=sys.stderr)
            return 2
        print(f"start_navigation({' -> '.join(args.path)}) on map {m.name}, {args.navlevel} level, seed {args.seed}")
        t0 = time.perf_counter()
        last = None
        while sim.query_state().running:
            sim.wait_navigation(timeout=1.0)
            pos = sim.query_position()
            if pos != last:
                x, y, _ = sim.pose
                print(f"[{sim.sim_time:6.1f}s] in {pos:<14} at ({x:6.2f}, {y:6.2f})  {sim.query_state()}")
                last = pos
        wall = time.perf_counter() - t0
        fd = sim.query_failure_description()
        print(f"[{sim.sim_time:6.1f}s] {sim.query_state()}" + (f": {fd}" if fd else "")
              + f"; in {sim.query_position()}, {sim.distance:.1f} m driven")
        print(f"history: {', '.join(sim.query_navigation_history())}")
        print(f"{sim.sim_time:.1f} simulated s in {wall:.2f} wall s ({sim.sim_time / max(wall, 1e-9):.0f}x real time)")
        return 0 if str(sim.query_state()) == "success" else 1

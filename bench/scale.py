"""How the navigation level scales with the building: generated buildings of 100 to 10,000 areas.

At each size (``planning.generate.generate_building(n, seed=1)``):

- the world's build time (``navlevel.world.World``: walls computed, meshes made), against the
  landed build (one box body per wall), in the same run;
- a navigation from the south-west corner cross to the north-east one, with 5 people milling
  in a room next to the start, timed tick by tick against its honest floor (the same ray casts
  and people's pybullet updates, see ``bench/navlevel.py``) for its first
  :data:`SIM_SECONDS` simulated seconds;
- the same navigation with the landed physics (one box body per wall and 24 ``stepSimulation``
  calls a tick, as before the idle steps were dropped) for a few simulated seconds (the landed
  code runs at 0.17x real time at 10,000 areas);

in :data:`ROUNDS` interleaved rounds (every size once a round), medians. The fitted exponent is
the slope of log(cost per simulated second) against log(areas), least squares.

Goals (issue 13): exponent <= 0.2, at least 100x real time at 10,000 areas, and at least 0.8 of
the honest floor.
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench._record import record  # noqa: E402
from bench.navlevel import drive  # noqa: E402
from navlevel import Crowd, Simulation  # noqa: E402
from navlevel import sim as sim_module  # noqa: E402
from navlevel.world import WALL_HEIGHT, World, wall_boxes  # noqa: E402
from planning.generate import generate_building  # noqa: E402
from planning.planners import shortest_path  # noqa: E402

SIZES = (100, 300, 1000, 3000, 10000)
SIM_SECONDS = 60.0
#: simulated seconds of the landed-physics baseline at each size
BASE_SECONDS = {100: 10.0, 300: 10.0, 1000: 4.0, 3000: 2.0, 10000: 1.0}
ROUNDS = 3
QUICK = "--quick" in sys.argv  # a smoke run: two sizes, one round, nothing recorded


class LandedWorld(World):
    """The world as landed: one static box body per wall (the baseline)."""

    def _add_walls(self, boxes) -> int:
        ids = [self.add_box(b, height=WALL_HEIGHT, color=(0.6, 0.6, 0.7, 1)) for b in boxes]
        self.landed_ids = getattr(self, "landed_ids", []) + ids
        return ids[0]


def route(m):
    """The corner-to-corner route and a room next to its start for the crowd."""
    crosses = [v for v in m.graph if v.startswith("x")]
    rows = 1 + max(int(v[1:].split("_")[0]) for v in crosses)
    cols = 1 + max(int(v.split("_")[1]) for v in crosses)
    path = shortest_path(m, "x0_0", f"x{rows - 1}_{cols - 1}")
    x, y = m.graph.nodes[path[0]]["x"], m.graph.nodes[path[0]]["y"]
    rooms = sorted(
        (math.hypot(a["x"] - x, a["y"] - y), v)
        for v, a in m.graph.nodes(data=True)
        if a["type"] == "room" and v not in path
    )
    return path, rooms[0][1]


def navigation(m, path, room, *, landed: bool, until: float) -> dict:
    crowd = Crowd(at=0.0, node=room, people=5, duration=10_000.0)
    if not landed:
        sim = Simulation(m, path[0], seed=1, events=[crowd])
        sim.start_navigation(path)
        try:
            return drive(sim, until=until)
        finally:
            sim.close()
    sim_module.World = LandedWorld
    try:
        sim = Simulation(m, path[0], seed=1, events=[crowd])
    finally:
        sim_module.World = World
    sim.start_navigation(path)
    step = sim.world.client.stepSimulation
    t0 = time.perf_counter()
    while str(sim.query_state()) == "navigating" and sim.sim_time < until - 1e-9:
        sim._tick()
        for _ in range(24):
            step()
    wall = time.perf_counter() - t0
    out = dict(state=str(sim.query_state()), sim_time=sim.sim_time, nav_wall=wall)
    sim.close()
    return out


def build_time(m, cls) -> float:
    t0 = time.perf_counter()
    w = cls(m)
    t = time.perf_counter() - t0
    w.close()
    return t


def fit_exponent(sizes, costs) -> float:
    xs = [math.log(n) for n in sizes]
    ys = [math.log(c) for c in costs]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    sizes = (100, 1000) if QUICK else SIZES
    rounds = 1 if QUICK else ROUNDS
    t_start = time.perf_counter()
    maps = {n: generate_building(n, seed=1) for n in sizes}
    routes = {n: route(maps[n]) for n in sizes}
    rows = {n: {"build": [], "build_landed": [], "nav": [], "floor": [], "landed": [], "runs": []} for n in sizes}
    for _ in range(rounds):
        for n in sizes:
            m, (path, room) = maps[n], routes[n]
            r = rows[n]
            r["build"].append(build_time(m, World))
            r["build_landed"].append(build_time(m, LandedWorld))
            nav = navigation(m, path, room, landed=False, until=SIM_SECONDS)
            r["nav"].append(nav["nav_wall"] / nav["sim_time"])
            r["floor"].append(nav["floor_wall"] / nav["sim_time"])
            r["runs"].append(nav)
            base = navigation(m, path, room, landed=True, until=BASE_SECONDS[n])
            r["landed"].append(base["nav_wall"] / base["sim_time"])
    med = {n: {k: statistics.median(v) for k, v in r.items() if k != "runs"} for n, r in rows.items()}
    exponent = fit_exponent(sizes, [med[n]["nav"] for n in sizes])
    floor_exponent = fit_exponent(sizes, [med[n]["floor"] for n in sizes])
    landed_exponent = fit_exponent(sizes, [med[n]["landed"] for n in sizes])
    walls = {n: len(wall_boxes(maps[n])) for n in sizes}
    lines = [
        f"Generated buildings (`generate_building(n, seed=1)`), a navigation from `x0_0` to the far corner "
        f"cross with 5 people milling in the room nearest the start, its first {SIM_SECONDS:.0f} simulated "
        f"seconds timed tick by tick against the honest floor (the same ray casts and people's pybullet "
        f"updates); the baseline is the landed physics (one box body per wall, 24 `stepSimulation` a tick), "
        f"run in the same process for {', '.join(f'{BASE_SECONDS[n]:g}' for n in sizes)} simulated seconds. "
        f"Medians of {rounds} interleaved rounds (every size once a round).",
        "",
        "| areas | walls | world build | landed build | navigation (x real time) | floor | nav / floor | "
        "landed physics (x real time) | speed-up |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for n in sizes:
        d = med[n]
        lines.append(
            f"| {n:,} | {walls[n]:,} | {d['build'] * 1e3:.0f} ms | {d['build_landed'] * 1e3:.0f} ms | "
            f"**{1 / d['nav']:.0f}x** | {1 / d['floor']:.0f}x | {d['floor'] / d['nav']:.2f} | "
            f"{1 / d['landed']:.2f}x | {d['landed'] / d['nav']:.0f}x |"
        )
    big = sizes[-1]
    speed_big = 1 / med[big]["nav"]
    ratios = [med[n]["floor"] / med[n]["nav"] for n in sizes]
    outcomes = sorted({r["state"] for n in sizes for r in rows[n]["runs"]})
    lines += [
        "",
        f"Fitted exponent of the cost per simulated second against the number of areas: **{exponent:.2f}** "
        f"(goal <= 0.2: {'met' if exponent <= 0.2 else 'NOT met'}); the floor's {floor_exponent:.2f}; "
        f"the landed physics' {landed_exponent:.2f}.",
        f"At {big:,} areas: **{speed_big:.0f}x** real time (goal >= 100x: {'met' if speed_big >= 100 else 'NOT met'}). "
        f"Navigation / honest floor: {min(ratios):.2f} to {max(ratios):.2f} "
        f"(goal >= 0.8: {'met' if min(ratios) >= 0.8 else 'NOT met'}; see the navlevel section for why).",
        f"States at the end of the timed part: {', '.join(outcomes)}. Whole benchmark: "
        f"{time.perf_counter() - t_start:.0f} s. Load average over the last minute at the end: "
        f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.",
    ]
    body = "\n".join(lines)
    print(body)
    if not QUICK and "--no-record" not in sys.argv:
        record("scale", body)
    return 0  # the verdict is in the text: a noisy miss must not stop `make bench`


if __name__ == "__main__":
    sys.exit(main())

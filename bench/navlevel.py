"""Speed of the navigation level: a full navigation on the IRST map with 10 people walking,
against the floor of the same run (the same number of ``stepSimulation`` calls and the same
``rayTestBatch`` casts on the same world, with nothing else).

Goal: the navigation runs at least 0.8 times as fast as its floor (the controller, the shell,
the people and the perception together cost under a quarter of what pybullet itself costs).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench._record import record  # noqa: E402
from planning.map import load_map  # noqa: E402

from navlevel import Crowd, Simulation  # noqa: E402
from navlevel.sim import STEPS_PER_TICK  # noqa: E402
from navlevel.world import pybullet  # noqa: E402

PATH = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "x_nw", "north",
        "x_ne", "east_n", "x_ec", "central", "office_c1"]
EVENTS = [Crowd(at=0.0, node="reception", people=4, duration=1000.0),
          Crowd(at=0.0, node="lab", people=6, duration=1000.0)]


def one_run(m, seed):
    sim = Simulation(m, "reception", seed=seed, events=EVENTS)
    sim.start_navigation(PATH)
    t0 = time.perf_counter()
    state = sim.wait_navigation(timeout=400)
    nav_wall = time.perf_counter() - t0
    ticks = len(sim.trajectory) - 1
    assert sim._steps == ticks * STEPS_PER_TICK and sim.sonar.casts == ticks
    # the floor: the same rays (from the same poses) and the same number of physics steps, same world
    rays = [sim.sonar.rays(x, y, yaw) for _, x, y, yaw in sim.trajectory[:ticks]]
    rays = [(f.copy(), t.copy()) for f, t in rays]
    cid = sim._cid
    step, cast = pybullet.stepSimulation, pybullet.rayTestBatch
    t0 = time.perf_counter()
    for fr, to in rays:
        cast(fr, to, physicsClientId=cid)
        for _ in range(STEPS_PER_TICK):
            step(physicsClientId=cid)
    floor_wall = time.perf_counter() - t0
    out = dict(state=str(state), sim_time=sim.sim_time, nav_wall=nav_wall, floor_wall=floor_wall,
               people=sim.people.count, distance=sim.distance, ticks=ticks)
    sim.close()
    return out


def main():
    m = load_map(ROOT / "scenarios" / "maps" / "irst.yaml")
    runs = [one_run(m, seed) for seed in (1, 2, 3, 1, 2, 3)]
    ratios = [r["floor_wall"] / r["nav_wall"] for r in runs]
    nav_speed = [r["sim_time"] / r["nav_wall"] for r in runs]
    floor_speed = [r["sim_time"] / r["floor_wall"] for r in runs]
    ratio = statistics.median(ratios)
    lines = [
        f"Full navigation reception -> office_c1 round the IRST ring ({len(PATH)} areas), "
        f"10 people walking (4 in the reception, 6 in the lab), seeds 1-3, each run twice.",
        "",
        "| run | outcome | simulated s | distance m | navigation (sim s / wall s) | floor (sim s / wall s) | ratio |",
        "|---|---|---|---|---|---|---|",
    ]
    for i, (r, a, b, q) in enumerate(zip(runs, nav_speed, floor_speed, ratios)):
        lines.append(f"| {i + 1} | {r['state']} | {r['sim_time']:.1f} | {r['distance']:.1f} | {a:.0f}x | {b:.0f}x | {q:.2f} |")
    lines += [
        "",
        f"Median ratio navigation / floor: **{ratio:.2f}** (goal >= 0.8). Median speed: "
        f"{statistics.median(nav_speed):.0f}x real time (floor {statistics.median(floor_speed):.0f}x).",
        "The floor replays the same 80-ray casts from the recorded poses and the same 24 "
        "`stepSimulation` calls per 0.1 s tick on the same world (people standing where the run left them).",
    ]
    body = "\n".join(lines)
    print(body)
    if "--no-record" not in sys.argv:
        record("navlevel", body)
    return 0 if ratio >= 0.8 else 1


if __name__ == "__main__":
    sys.exit(main())

"""Accuracy of the navigation level's perception against the simulator's ground truth.

Randomized placements on the IRST map: a robot standing in a corridor, room or open space
(random pose), with, drawn at random, nothing, a fixed obstacle ahead (random size, 0.6-2 m
ahead, within 40 degrees of the heading), a crowd of 1-6 people milling in the robot's area,
or an obstacle and people together. After 2 s (the people are walking), the robot calls
``perceive_fixed_obstacle()`` then ``perceive_crowding()`` (1 s of observation each).

Ground truth, from the simulator (pybullet body ids, which perception never sees), taken
from the robot's own 80 rays at the end of each observation:

- fixed obstacle: some ray within 60 degrees of the heading and 2.5 m hits an obstacle box;
- crowding: at least 2 distinct people within 4 m are each hit by at least 2 rays.

Goal: at least 95 % correct on each.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench._record import record  # noqa: E402
from planning.map import load_map, rect  # noqa: E402

from navlevel import Crowd, FixedObstacle, Simulation  # noqa: E402
from navlevel import perception  # noqa: E402
from navlevel.sensors import MAX_RANGE  # noqa: E402
from navlevel.world import pybullet  # noqa: E402

AREAS = ["reception", "west_s", "west_n1", "central", "north", "lab", "east_n"]
KINDS = ["nothing", "obstacle", "people", "both"]


def truth(sim):
    """(obstacle ahead, number of distinct people seen within 4 m), from the robot's rays' body ids."""
    x, y, yaw = sim.pose
    fr, to = sim.sonar.rays(x, y, yaw)
    res = pybullet.rayTestBatch(fr, to, physicsClientId=sim.client_id)
    ids = sim.body_ids()
    obstacle_ids = set(ids["obstacles"])
    people_ids = set(ids["people"])
    ahead = False
    hits: dict[int, int] = {}
    for k, r in enumerate(res):
        if r[0] < 0:
            continue
        dist = r[2] * MAX_RANGE + sim.sonar.rim
        ang = abs((sim.sonar.angles[k] + math.pi) % (2 * math.pi) - math.pi)
        if r[0] in obstacle_ids and dist <= perception.AHEAD_RANGE and ang <= perception.AHEAD_ANGLE:
            ahead = True
        if r[0] in people_ids and dist <= perception.CROWD_RANGE:
            hits[r[0]] = hits.get(r[0], 0) + 1
    return ahead, sum(1 for n in hits.values() if n >= 2)


def trial(m, rng, seed):
    node = AREAS[rng.integers(len(AREAS))]
    x0, y0, x1, y1 = rect(m.graph.nodes[node])
    x = rng.uniform(x0 + 0.5, x1 - 0.5)
    y = rng.uniform(y0 + 0.5, y1 - 0.5)
    # in a corridor, face along it (as a navigating robot would)
    if node in ("west_s", "west_n1", "east_n"):
        yaw = rng.choice([math.pi / 2, -math.pi / 2]) + rng.uniform(-0.3, 0.3)
    elif node in ("central", "north"):
        yaw = rng.choice([0.0, math.pi]) + rng.uniform(-0.3, 0.3)
    else:
        yaw = rng.uniform(-math.pi, math.pi)
    kind = KINDS[rng.integers(len(KINDS))]
    events = []
    if kind in ("obstacle", "both"):
        d = rng.uniform(0.6, 2.0)
        a = yaw + rng.uniform(-0.7, 0.7)
        size = (rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0))
        px, py = x + (d + max(size) / 2) * math.cos(a), y + (d + max(size) / 2) * math.sin(a)
        px = min(max(px, x0 + size[0] / 2), x1 - size[0] / 2)
        py = min(max(py, y0 + size[1] / 2), y1 - size[1] / 2)
        events.append(FixedObstacle(point=(px, py), size=size))
    if kind in ("people", "both"):
        attrs = m.graph.nodes[node]
        cap = max(1, int((attrs["size"][0] - 0.8) * (attrs["size"][1] - 0.8) / 0.8))
        events.append(Crowd(at=0.0, node=node, people=int(min(cap, rng.integers(1, 7))), duration=100.0))
    sim = Simulation(m, (x, y, yaw), seed=seed, events=events)
    sim.wait(2.0)
    fixed = sim.perceive_fixed_obstacle()
    fixed_truth, _ = truth(sim)
    if "-vv" in sys.argv and fixed != fixed_truth:
        debug_fixed(sim, kind, node)
    crowd = sim.perceive_crowding()
    _, seen = truth(sim)
    if "-vv" in sys.argv and crowd != (seen >= 2):
        debug_crowd(sim, kind, node, seen)
    sim.close()
    return kind, node, (fixed, fixed_truth), (crowd, seen >= 2), seen


def debug_fixed(sim, kind, node):
    scans = sim.last_observation
    un, moving = perception._window(scans, sim._walls, perception.AHEAD_RANGE)
    x, y, yaw = scans[-1][1]
    u1 = un[-1]
    rel = u1 - (x, y)
    ang = np.abs((np.arctan2(rel[:, 1], rel[:, 0]) - yaw + math.pi) % (2 * math.pi) - math.pi)
    pts = u1[ang <= perception.AHEAD_ANGLE]
    static = perception._near(pts, un[0], perception.STATIC_TOLERANCE)
    mv = np.vstack(moving) if moving else np.zeros((0, 2))
    stirred = perception._near(pts, mv, perception.MOTION_NEIGHBOURHOOD)
    print("MISS", kind, node, "pose", np.round((x, y, yaw), 2), "obstacles", [np.round(o["rect"], 2).tolist() for o in sim._obstacles])
    for c in perception.clusters(pts):
        print("   cluster", len(c), "static", static[c].sum(), "stirred", stirred[c].sum(), np.round(pts[c].mean(axis=0), 2))


def debug_crowd(sim, kind, node, seen):
    scans = sim.last_observation
    un, moving = perception._window(scans, sim._walls, perception.CROWD_RANGE)
    u1 = un[-1]
    mv = np.vstack(moving) if moving else np.zeros((0, 2))
    stirred = perception._near(u1, mv, perception.MOTION_NEIGHBOURHOOD)
    print("CROWD MISS", kind, node, seen, "pose", np.round(sim.pose, 2), "people", np.round(sim.people.positions(), 2).tolist())
    for c in perception.clusters(u1):
        print("   cluster", len(c), "stirred", stirred[c].sum(), np.round(u1[c].mean(axis=0), 2))


def confusion(pairs):
    tp = sum(1 for p, t in pairs if p and t)
    fp = sum(1 for p, t in pairs if p and not t)
    fn = sum(1 for p, t in pairs if not p and t)
    tn = sum(1 for p, t in pairs if not p and not t)
    return tp, fp, fn, tn


def table(name, pairs):
    tp, fp, fn, tn = confusion(pairs)
    acc = (tp + tn) / max(1, len(pairs))
    return acc, [
        f"`{name}` ({len(pairs)} placements): **{100 * acc:.1f} % correct**",
        "",
        "| | truth: yes | truth: no |",
        "|---|---|---|",
        f"| perceived: yes | {tp} | {fp} |",
        f"| perceived: no | {fn} | {tn} |",
        "",
    ]


def main(n=200):
    m = load_map(ROOT / "scenarios" / "maps" / "irst.yaml")
    rng = np.random.default_rng(2024)
    t0 = time.perf_counter()
    results = [trial(m, rng, seed) for seed in range(n)]
    wall = time.perf_counter() - t0
    fixed = [r[2] for r in results]
    crowd = [r[3] for r in results]
    acc_f, lines_f = table("perceive_fixed_obstacle", fixed)
    acc_c, lines_c = table("perceive_crowding", crowd)
    wrong = [(r[0], r[1], r[4]) for r in results if r[2][0] != r[2][1] or r[3][0] != r[3][1]]
    lines = [
        f"{n} randomized placements on the IRST map (robot standing; nothing / a fixed obstacle ahead / "
        "1-6 people milling / both), ground truth from the robot's rays' body ids (see the script).",
        "",
        *lines_f,
        *lines_c,
        f"Goal >= 95 % on each: {'met' if min(acc_f, acc_c) >= 0.95 else 'NOT met'}. "
        f"{len(wrong)} placements had a wrong answer; {wall:.0f} s wall time.",
    ]
    body = "\n".join(lines)
    print(body)
    if "-v" in sys.argv:
        for w in wrong:
            print(w)
    if "--no-record" not in sys.argv:
        record("perception", body)
    return 0  # the verdict is in the text


if __name__ == "__main__":
    sys.exit(main(int(next((a for a in sys.argv[1:] if a.isdigit()), 200))))

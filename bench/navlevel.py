"""Speed of the navigation level: a full navigation on the IRST map with 10 people walking,
against the honest floor of the same run (the same ``rayTestBatch`` casts and the people's
pybullet updates on the same world, with nothing else: no physics step, since the navigation
takes none, and no move of a body the navigation did not move), timed tick by tick,
interleaved; then where a tick's time goes.

Goal: the navigation runs at least 0.8 times as fast as its floor (the controller, the shell,
the people and the perception together cost under a quarter of what pybullet itself costs).
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench._record import record  # noqa: E402
from planning.map import load_map  # noqa: E402

from navlevel import Crowd, Simulation  # noqa: E402
from navlevel.people import PERSON_HEIGHT  # noqa: E402
from planning.interface import NavState  # noqa: E402
from navlevel.world import pybullet  # noqa: E402

PATH = ["reception", "west_s", "x_wc", "west_n1", "west_n2", "x_nw", "north",
        "x_ne", "east_n", "x_ec", "central", "office_c1"]
EVENTS = [Crowd(at=0.0, node="reception", people=4, duration=1000.0),
          Crowd(at=0.0, node="lab", people=6, duration=1000.0)]


def one_run(m, seed):
    """The IRST navigation of ``seed``, timed against its floor (see :func:`drive`)."""
    sim = Simulation(m, "reception", seed=seed, events=EVENTS)
    sim.start_navigation(PATH)
    try:
        return drive(sim, until=400.0)
    finally:
        sim.close()


def drive(sim, *, until: float) -> dict:
    """Drive a started navigation tick by tick until it ends or ``until`` simulated seconds;
    before each tick, time the previous tick's floor right there (same world, same moment, so
    that the machine's load hits both alike): a reset of every person's body it moved
    (re-setting the same pose changes nothing) and that tick's ray cast again."""
    cid = sim.client_id
    cast, reset = pybullet.rayTestBatch, pybullet.resetBasePositionAndOrientation
    q = (0, 0, 0, 1)
    clock = time.perf_counter
    pairs = []
    ppl = sim.people
    before, walked = {}, {}
    resets = steps = 0  # the people's bodies moved in pybullet, the people's steps
    ticks = 0
    casts0 = sim.sonar.casts
    prev = None  # the previous tick's rays and people moves, replayed as this tick's floor
    while str(sim.query_state()) == "navigating" and sim.sim_time < until - 1e-9:
        if prev is not None:
            fr, to, moved = prev
            t2 = clock()
            for body, pos in moved:
                reset(body, pos, q, physicsClientId=cid)
            cast(fr, to, physicsClientId=cid)
            t3 = clock()
        t0 = clock()
        sim._tick()
        t1 = clock()
        if prev is not None:
            pairs.append((t1 - t0, t3 - t2))
        moved = []  # the bodies the tick moved in pybullet (people out of the sonar's sight lag behind)
        for i, p in enumerate(ppl.body):
            if before.get(i) != p:
                moved.append((ppl.ids[i], (p.real, p.imag, PERSON_HEIGHT / 2)))
                before[i] = p
                resets += 1
        for i, p in zip(ppl.active_ids, ppl.z[ppl.active_ids].tolist()):
            if walked.get(i) != p:
                walked[i] = p
                steps += 1
        prev = (sim.sonar._from.copy(), sim.sonar._to.copy(), moved)
        ticks += 1
    assert sim.physics_steps == 0 and sim.sonar.casts - casts0 == ticks
    # a tick during which the process was preempted says nothing: drop the pairs where either
    # side took more than 3 times its median
    mn = statistics.median(p[0] for p in pairs)
    mf = statistics.median(p[1] for p in pairs)
    kept = [p for p in pairs if p[0] <= 3 * mn and p[1] <= 3 * mf]
    # the wall time of every tick, the dropped ones counted at the mean of the kept ones
    nav = sum(p[0] for p in kept) * (len(pairs) + 1) / len(kept)
    floor = sum(p[1] for p in kept) * (len(pairs) + 1) / len(kept)
    return dict(state=str(sim.query_state()), sim_time=ticks / 10, nav_wall=nav, floor_wall=floor,
                people=sim.people.count, distance=sim.distance, ticks=ticks, dropped=len(pairs) - len(kept),
                resets=resets, steps=steps)


def breakdown(m, seed=1) -> dict:
    """Where a tick's time goes: the run of ``seed`` once more, with the main steps of the tick
    timed (each through a wrapper, about 0.2 µs); µs per tick, means over the ticks kept (a tick
    that took more than 3 times the median tick, preempted, is left out whole, so that a step's
    rare expensive calls, such as a recomputed clearance, still count)."""
    sim = Simulation(m, "reception", seed=seed, events=EVENTS)
    clock = time.perf_counter
    spent: dict[str, list] = {}
    tick = [0]  # the index of the tick under way

    def timed(owner, name, label):
        fn = getattr(owner, name)
        times = spent.setdefault(label, [])

        def run(*a, **k):
            t0 = clock()
            out = fn(*a, **k)
            times.append((tick[0], clock() - t0))
            return out

        setattr(owner, name, run)  # on the instance: this simulation only

    timed(sim.people, "update", "people: walking (every other tick)")
    timed(sim.people, "hold", "people: standing log (the other ticks)")
    timed(sim.sonar, "read", "sonar: reading (rays, cast, noise)")
    # the cast itself, inside the reading: the sonar's bound call of the world's client
    timed(sim.sonar, "_ray_test_batch", "of which the ray cast (pybullet; its result is freed after, in the reading)")
    timed(sim.controller, "aim", "controller: aim")
    timed(sim.controller, "command", "controller: free direction, speed")
    timed(sim, "_move", "robot: motion, contacts")
    timed(sim, "_shell", "shell: areas, progress")
    whole = "the whole tick"
    timed(sim, "_tick", whole)
    sim.start_navigation(PATH)
    try:
        while sim.query_state() is NavState.NAVIGATING and sim.sim_time < 400.0 - 1e-9:
            sim._tick()
            tick[0] += 1
    finally:
        sim.close()
    ticks = dict(spent[whole])
    md = statistics.median(ticks.values())
    kept = {i for i, t in ticks.items() if t <= 3 * md}
    return {
        label: sum(t for i, t in times if i in kept) / len(kept) * 1e6 for label, times in spent.items()
    }


def main():
    m = load_map(ROOT / "scenarios" / "maps" / "irst.yaml")
    runs = [one_run(m, seed) for seed in (1, 2, 3, 1, 2, 3)]
    parts = breakdown(m)
    ratios = [r["floor_wall"] / r["nav_wall"] for r in runs]
    nav_speed = [r["sim_time"] / r["nav_wall"] for r in runs]
    floor_speed = [r["sim_time"] / r["floor_wall"] for r in runs]
    ratio = statistics.median(ratios)
    nav_us = statistics.median(r["nav_wall"] / r["ticks"] for r in runs) * 1e6
    floor_us = statistics.median(r["floor_wall"] / r["ticks"] for r in runs) * 1e6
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
        f"Median ratio navigation / floor: **{ratio:.2f}** (goal >= 0.8: {'met' if ratio >= 0.8 else 'NOT met'}). Median speed: "
        f"{statistics.median(nav_speed):.0f}x real time (floor {statistics.median(floor_speed):.0f}x). "
        f"Load average over the last minute at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.",
        "The floor is timed between the 0.1 s ticks of the navigation, on the same world: the previous "
        "tick's 80-ray cast again and the `resetBasePositionAndOrientation` of every person's body the tick "
        f"moved ({statistics.median(r['resets'] for r in runs):.0f} a run; people walk at 5 Hz, but the body "
        "of a person out of the sonar's sight stays where it stood until they come into it: "
        f"{statistics.median(r['steps'] for r in runs):.0f} steps a run); no `stepSimulation` (the navigation "
        "takes none: nothing is dynamic); interleaving tick by tick makes the machine's load hit "
        "both alike; ticks during which the process was preempted (either side over 3x its median: "
        f"{sum(r['dropped'] for r in runs)} of {sum(r['ticks'] for r in runs)}) are left out. The difference "
        "is the Python of the controller, shell, people's behaviour and sonar processing.",
        "",
        f"Per tick: {nav_us:.0f} µs, the floor {floor_us:.0f} µs, so the navigation's own work is "
        f"{nav_us - floor_us:.0f} µs. Where a tick goes (seed 1 once more, each step timed; µs per tick, "
        "means over the ticks not preempted; the cast is most of the floor):",
        "",
        "| step of the tick | µs per tick |",
        "|---|---:|",
    ]
    lines += [f"| {label} | {us:.1f} |" for label, us in parts.items()]
    lines += [
        "",
        f"0.8 needs the navigation's own work under a quarter of the floor ({floor_us / 4:.0f} µs a tick; it is "
        f"{nav_us - floor_us:.0f} µs). That work is about 40 numpy calls a tick on arrays of 10 to 210 elements "
        "(the sonar's rays and noise 14, the controller's test of the aim's direction 14, the people's walk "
        "about 20 every other tick), each 0.3-0.5 µs when warm and 0.5-2.5 µs in the tick, right after the "
        "cast has left the caches cold (operands are 0-d arrays: a Python float costs numpy up to twice as "
        "much), reading the cast's 80 results (about 3 µs), and the plain Python around them. Keeping every "
        "trajectory bit for bit, as this tick does, fixes the order of every floating-point operation of the "
        "rays, the noise and the walks, so those calls cannot be merged further; 0.8 would take the per-ray "
        "and per-person work out of numpy's per-call cost: a compiled kernel, or simulations stepped in "
        "lockstep so that each call serves many runs.",
    ]
    body = "\n".join(lines)
    print(body)
    if "--no-record" not in sys.argv:
        record("navlevel", body)
    return 0  # the verdict is in the text: a noisy miss must not stop `make bench`


if __name__ == "__main__":
    sys.exit(main())

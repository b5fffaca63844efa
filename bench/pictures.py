"""``trajectory.png`` of a run on generated buildings of 1,000 and 10,000 areas, against a bare
matplotlib figure of the same rectangles.

Each size: a real simulated run (60 simulated seconds from ``x0_0`` towards the far corner, 5
people milling next to the start) gives the record, the trajectory and the planned path; then,
in interleaved rounds, ``reasoner.run.pictures.trajectory_png`` and the baseline: a 1200x900 Agg
figure holding one ``PolyCollection`` of the same rectangles (the areas and the wall boxes,
coloured the same) with equal axes, saved as PNG. Times are medians. Memory: the growth of the
peak resident set while drawing, measured in a fresh process for each side.

Goal (issue 13): ``trajectory.png`` at 10,000 areas within 3x of the bare figure.
"""

from __future__ import annotations

import json
import pickle
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench._record import record  # noqa: E402

SIZES = (1000, 10000)
ROUNDS = 3


def run_inputs(n):
    """(map, record, trajectory, planned paths) of a short real run on the n-area building."""
    from bench.scale import route
    from navlevel import Crowd, Simulation
    from planning.generate import generate_building

    m = generate_building(n, seed=1)
    path, room = route(m)
    sim = Simulation(m, path[0], seed=1, events=[Crowd(at=0.0, node=room, people=5, duration=1000.0)])
    sim.start_navigation(path)
    sim.wait_navigation(timeout=60.0)
    out = (m, sim.record(), list(sim.trajectory), [path])
    sim.close()
    return out


def bare(png, m, rec):
    """The baseline: the same rectangles in one PolyCollection, saved as a PNG of the same size."""
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import PolyCollection
    from matplotlib.figure import Figure

    from planning.map import rect
    from reasoner.run.pictures import NODE_COLOURS, WALL_COLOUR

    nodes = sorted(m.graph.nodes)
    boxes = np.array([rect(m.graph.nodes[v]) for v in nodes] + [tuple(w) for w in rec["walls"]], dtype=float)
    colours = [NODE_COLOURS[m.graph.nodes[v]["type"]] for v in nodes] + [WALL_COLOUR] * len(rec["walls"])
    x0, y0, x1, y1 = boxes.T
    corners = np.stack([np.stack([x0, y0], -1), np.stack([x1, y0], -1), np.stack([x1, y1], -1),
                        np.stack([x0, y1], -1)], axis=1)
    fig = Figure(figsize=(12, 9), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.06, 0.06, 0.62, 0.88))
    ax.add_collection(PolyCollection(corners, facecolors=colours, edgecolors="#9a9a9a", linewidths=0.6))
    ax.set_xlim(x0.min() - 1, x1.max() + 1)
    ax.set_ylim(y0.min() - 1, y1.max() + 1)
    ax.set_aspect("equal", adjustable="box")
    fig.savefig(png, dpi=100, format="png")


def ours(png, m, rec, traj, plans):
    from reasoner.run.pictures import trajectory_png

    trajectory_png(png, m, rec, traj, plans, title="bench")


def child(which, pickled):
    """In a fresh process: the peak RSS (MB) of loading the inputs and drawing once (``none``: not drawing)."""
    inputs = pickle.loads(Path(pickled).read_bytes())
    import matplotlib  # noqa: F401  (imported before the measure, on both sides)

    import reasoner.run.pictures  # noqa: F401

    with tempfile.TemporaryDirectory() as tmp:
        png = Path(tmp) / "t.png"
        if which == "ours":
            ours(png, *inputs)
        elif which == "bare":
            bare(png, inputs[0], inputs[1])
        # VmHWM, the peak of this process's memory since its exec (ru_maxrss carries the parent's over)
        status = Path("/proc/self/status").read_text()
        peak = int(next(line.split()[1] for line in status.splitlines() if line.startswith("VmHWM:")))
    print(json.dumps({"mb": peak / 1024}))


def peak_mb(which, inputs) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        pickled = Path(tmp) / "inputs.pickle"
        pickled.write_bytes(pickle.dumps(inputs))
        out = subprocess.run([sys.executable, __file__, "--child", which, str(pickled)], capture_output=True,
                             text=True, check=True, cwd=ROOT)
    return json.loads(out.stdout.strip().splitlines()[-1])["mb"]


def main():
    t_start = time.perf_counter()
    inputs = {n: run_inputs(n) for n in SIZES}
    times = {(n, k): [] for n in SIZES for k in ("ours", "bare")}
    with tempfile.TemporaryDirectory() as tmp:
        png = Path(tmp) / "t.png"
        for n in SIZES:  # warm up (fonts, colour maps)
            ours(png, *inputs[n])
            bare(png, inputs[n][0], inputs[n][1])
        for _ in range(ROUNDS):
            for n in SIZES:
                for k in ("ours", "bare"):
                    t0 = time.perf_counter()
                    if k == "ours":
                        ours(png, *inputs[n])
                    else:
                        bare(png, inputs[n][0], inputs[n][1])
                    times[n, k].append(time.perf_counter() - t0)
    med = {key: statistics.median(v) for key, v in times.items()}
    mem = {(n, k): peak_mb(k, inputs[n]) for n in SIZES for k in ("ours", "bare", "none")}
    lines = [
        "A real 60 s run on `generate_building(n, seed=1)` (see the script); `trajectory_png` against a bare "
        "1200x900 matplotlib figure of the same rectangles (areas and wall boxes in one `PolyCollection`), "
        f"same inputs, medians of {ROUNDS} interleaved rounds; memory: the peak RSS of a fresh process "
        "that loads the inputs (pickled) and draws, against one that draws the bare figure and one that "
        "does not draw.",
        "",
        "| areas | walls | trajectory.png | bare figure | ratio | peak RSS: trajectory.png | bare figure | "
        "no drawing |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for n in SIZES:
        walls = len(inputs[n][1]["walls"])
        r = med[n, "ours"] / med[n, "bare"]
        lines.append(f"| {n:,} | {walls:,} | {med[n, 'ours']:.2f} s | {med[n, 'bare']:.2f} s | **{r:.2f}** | "
                     f"{mem[n, 'ours']:.0f} MB | {mem[n, 'bare']:.0f} MB | {mem[n, 'none']:.0f} MB |")
    big = SIZES[-1]
    r = med[big, "ours"] / med[big, "bare"]
    lines += [
        "",
        f"At {big:,} areas: {r:.2f}x the bare figure (goal <= 3x: {'met' if r <= 3 else 'NOT met'}); "
        "the landed code took 23 s and 344 MB more there (issue 13). Node labels are only written where "
        "legible: none at these scales. Whole benchmark: "
        f"{time.perf_counter() - t_start:.0f} s.",
    ]
    body = "\n".join(lines)
    print(body)
    if "--no-record" not in sys.argv:
        record("pictures", body)
    return 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["--child"]:
        child(sys.argv[2], sys.argv[3])
        sys.exit(0)
    sys.exit(main())

"""Runs of the shipped scenarios compared with recorded references: result.json and the trajectory.

The references in ``tests/data/trajectories/`` were recorded from the code as it was before
the navigation level stopped stepping idle physics (24 ``stepSimulation`` calls per 0.1 s
tick over static walls) and merged the wall boxes into triangle meshes. A run must still give
the same outcome, the same simulated time and the same result fields but ``wall_time`` and
``distance`` (failures and their times, history, plans, ...) exactly.

The distance and the poses are compared to 2 cm (positions) and 0.05 rad (headings). With the
steps skipped and still one box body per wall the 14 runs were bit-identical; but a ray meeting
a box near its corner was off by up to 1.3 mm (pybullet casts rays at boxes by a convex sweep
with a tolerance), where the triangle meshes give the exact hit (``tests/test_navlevel.py``
checks it against the geometry). The echoes of those few rays changed, and 7 of the 14
trajectories moved: by at most 6 mm and 0.02 rad (while turning on the spot), the distances by
at most 2 mm over 40-180 m. Re-recorded from the old physics once queries took a sensor tick
(issue 10): in ``crowd_persist`` a person's path then amplifies the mesh's exact echoes to
17 mm and 0.015 rad, hence the 2 cm tolerance. Headings are compared modulo a full turn. The
result fields of issue 14 (``reason_term``, ``planner_calls``, ``replans`` after a failure only, ...)
were written into the references with their poses and distances kept; ``tour`` and ``rounds`` (the
ward map) were recorded from the code that added them.

Every ``scenarios/*.yaml`` is run (about 5 s together), plus two seeds of the
``building300`` family (a generated 300-area building, several wall meshes).

To re-record after an intended change of behaviour (then say why in the commit)::

    PYTHONPATH=$PWD .venv/bin/python tests/test_trajectories.py --record
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
REFS = ROOT / "tests" / "data" / "trajectories"
SCENARIOS = sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))
FAMILY_SEEDS = [("building300", 1), ("building300", 2)]
CASES = [f"{name}" for name in SCENARIOS] + [f"{fam}-{seed}" for fam, seed in FAMILY_SEEDS]
DIGITS = 6
POSITION_TOLERANCE = 0.02  # metres, see the module doc
YAW_TOLERANCE = 0.05  # radians


def _scenario(case: str):
    from reasoner.batch.family import load_family
    from reasoner.run.scenario import load_scenario

    if case in SCENARIOS:
        return load_scenario(ROOT / "scenarios" / f"{case}.yaml")
    fam, seed = case.rsplit("-", 1)
    return load_family(ROOT / "scenarios" / "families" / f"{fam}.yaml").scenario(int(seed))


def run_case(case: str) -> dict:
    """Run one case; its result fields (no wall time) and its trajectory [x, y, yaw] per tick."""
    import navlevel
    from reasoner.run.runner import run_scenario

    sims = []
    original = navlevel.Simulation

    class Recording(original):
        def __init__(self, *a, **kw):
            super().__init__(*a, **kw)
            sims.append(self)

    navlevel.Simulation = Recording
    try:
        with tempfile.TemporaryDirectory() as out:
            result = run_scenario(_scenario(case), out_dir=out, pictures=False)
    finally:
        navlevel.Simulation = original
    (sim,) = sims
    fields = {k: v for k, v in result.items() if k not in ("wall_time", "trace_text", "out_dir")}
    for i, (t, *_pose) in enumerate(sim.trajectory):
        assert abs(t - i / 10) < 1e-9  # one pose per tick: the time is the index
    trajectory = [[round(v, DIGITS) for v in pose] for _, *pose in sim.trajectory]
    return {"result": fields, "trajectory": trajectory}


def _write(case: str, ref: dict) -> None:
    lines = [
        "{",
        '  "comment": ' + json.dumps(
            "Recorded by `python tests/test_trajectories.py --record`: result.json without wall_time, "
            f"and the robot's pose [x, y, yaw] at every 0.1 s tick (index / 10 = time), rounded to 1e-{DIGITS}."
        ) + ",",
        '  "result": ' + json.dumps(ref["result"], sort_keys=True) + ",",
        '  "trajectory": [',
        ",\n".join("    " + json.dumps(p) for p in ref["trajectory"]),
        "  ]",
        "}",
    ]
    (REFS / f"{case}.json").write_text("\n".join(lines) + "\n")


def _difference(what: str, a: float, b: float) -> float:
    """How far apart two coordinates are; headings modulo a full turn."""
    if what == "heading":
        return abs((a - b + math.pi) % (2 * math.pi) - math.pi)
    return abs(a - b)


@pytest.mark.parametrize("case", CASES)
def test_run_matches_the_recorded_reference(case):
    ref = json.loads((REFS / f"{case}.json").read_text())
    got = run_case(case)
    want = ref["result"]
    assert (got["result"]["outcome"], got["result"]["sim_time"]) == (want["outcome"], want["sim_time"])
    # the fields the reference has (a field added to result.json since is checked by its own tests)
    assert {k: v for k, v in got["result"].items() if k != "distance" and k in want} == {
        k: v for k, v in want.items() if k != "distance"
    }
    assert got["result"]["distance"] == pytest.approx(want["distance"], abs=POSITION_TOLERANCE)
    assert len(got["trajectory"]) == len(ref["trajectory"])
    for what, columns, tolerance in (("position", slice(0, 2), POSITION_TOLERANCE), ("heading", slice(2, 3), YAW_TOLERANCE)):
        worst = max(
            (d, i)
            for i, (p, q) in enumerate(zip(got["trajectory"], ref["trajectory"]))
            for a, b in zip(p[columns], q[columns])
            for d in [_difference(what, a, b)]
        )
        assert worst[0] <= tolerance, f"{what} at t={worst[1] / 10:.1f} s differs by {worst[0]:.3g}"


def main(argv) -> int:
    if argv[1:] != ["--record"]:
        print("usage: python tests/test_trajectories.py --record", file=sys.stderr)
        return 2
    REFS.mkdir(parents=True, exist_ok=True)
    for case in CASES:
        ref = run_case(case)
        _write(case, ref)
        r = ref["result"]
        print(f"{case}: {r['outcome']}, {r['sim_time']} s, {len(ref['trajectory'])} poses")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main(sys.argv))

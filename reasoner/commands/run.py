"""``tacnav run``: run one scenario with a strategy in the simulator."""

from __future__ import annotations

import sys

HELP = "run a scenario: a strategy navigates the simulated robot; writes result.json, traces and pictures"
DESCRIPTION = (
    "Run SCENARIO (a scenario YAML file): its strategy's entry point is called on the goal, "
    "the simulated robot navigates, and one line is printed per tactic step that acts or decides. "
    "Writes result.json, trace.txt, trace.dot, steps.txt and trajectory.png (and run.gif with --animate) "
    "to --out. Exit code 0 for success, 1 for another outcome, 2 for bad input."
)


def add_arguments(p):
    p.add_argument("scenario", metavar="SCENARIO", help="scenario file, e.g. scenarios/irst_printer.yaml")
    p.add_argument("--strategy", metavar="FILE", help="strategy .pl file instead of the scenario's "
                   "(a bare name means a shipped strategy, e.g. plan_execute.pl)")
    p.add_argument("--seed", type=int, metavar="N", help="seed instead of the scenario's")
    p.add_argument("--gui", action="store_true", help="open a pybullet window (needs a display)")
    p.add_argument("--animate", action="store_true", help="also write run.gif, the run seen from above")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/<scenario>-<seed>/)")
    p.add_argument("--sandbox", action="store_true",
                   help="load the strategy with SWI-Prolog's library(sandbox): refuse unsafe goals")
    p.add_argument("--quiet", action="store_true", help="print only the summary")


def main(args) -> int:
    from planning.errors import TacnavError

    from ..runner import run_scenario

    echo = None if args.quiet else print
    try:
        result = run_scenario(
            args.scenario, strategy=args.strategy, seed=args.seed, out_dir=args.out,
            gui=args.gui, animate=args.animate, sandbox=args.sandbox, echo=echo,
        )
    except TacnavError as exc:
        print(f"tacnav run: {exc}", file=sys.stderr)
        return 2
    print()
    print(summary(result))
    return 0 if result["outcome"] == "success" else 1


def summary(r: dict) -> str:
    """The end-of-run summary, a few lines for people."""
    lines = [
        f"{r['scenario']} with {r['strategy']} (seed {r['seed']}): {r['outcome'].upper()}"
        + (f" - {r['reason']}" if r.get("reason") else ""),
        f"  goal {r['goal']} ({r['goal_node']}), robot in {r['final_node']}",
        f"  {r['sim_time']:.1f} s simulated, {r['wall_time']:.1f} s wall, {r['distance']:.1f} m driven, "
        f"{r['navigations']} navigations, {r['replans']} replans",
    ]
    if r["failures"]:
        fails = ", ".join(f"{f['kind']}({','.join(f['arc'])}) at {f['at']:.0f}s" for f in r["failures"])
        lines.append(f"  failures: {fails}")
    lines.append(f"  history: {' -> '.join(r['history'])}")
    lines.append(f"  wrote {r['out_dir']}/ (result.json, trace.txt, trace.dot, steps.txt, trajectory.png)")
    return "\n".join(lines)

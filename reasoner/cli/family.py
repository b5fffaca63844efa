"""``tacnav family``: the scenarios a scenario family draws, printed or written as scenario files."""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import yaml

HELP = "show the scenarios a scenario family draws for some seeds (printed, or written as scenario files)"
DESCRIPTION = (
    "`tacnav family show FAMILY --seeds 1-5` draws the scenario of each seed as `tacnav batch` would "
    "(reasoner/batch/family.py: the same seed, the same scenario), validates it, and prints it as a "
    "scenario file (YAML documents separated by ---); with -o DIR each is written to DIR/NAME.yaml, "
    "a scenario file that `tacnav run` takes (the map and strategy paths made relative to DIR). "
    "Exit code 0; 2 for bad input (a family file or seed list that is not valid, a folder that cannot "
    "be written)."
)

_RANGE = re.compile(r"^\s*(\d+)\s*(?:-\s*(\d+))?\s*$")
#: The most seeds one command shows.
MAX_SEEDS = 10_000


def parse_seeds(text: str) -> list[int]:
    """``"1-5"``, ``"3"``, ``"1,4,9-11"`` as a list of seeds, in order, without repeats.

    >>> parse_seeds("1-3,7,2")
    [1, 2, 3, 7]
    """
    seeds: list[int] = []
    for part in str(text).split(","):
        m = _RANGE.match(part)
        if not m:
            raise ValueError(f"--seeds: {part.strip()!r} is not a seed or a range like 1-5")
        lo, hi = int(m.group(1)), int(m.group(2) or m.group(1))
        if hi < lo:
            raise ValueError(f"--seeds: the range {lo}-{hi} goes down")
        if hi - lo + len(seeds) >= MAX_SEEDS:
            raise ValueError(f"--seeds: more than {MAX_SEEDS} seeds")
        seeds += [s for s in range(lo, hi + 1) if s not in seeds]
    return seeds


def add_arguments(p):
    sub = p.add_subparsers(dest="family_command", metavar="ACTION")
    s = sub.add_parser("show", help="print or write the scenarios a family draws",
                       description="Draw, validate and print (or with -o write) the scenario of each seed.")
    s.add_argument("family", metavar="FAMILY", help="a scenario family file, e.g. scenarios/families/irst_disturbed.yaml")
    s.add_argument("--seeds", default="0", metavar="SEEDS",
                   help="the seeds: a seed, a range 1-5, or a comma list of both (default: 0)")
    s.add_argument("-o", "--out", metavar="DIR", default=None,
                   help="write each scenario to DIR/NAME.yaml instead of printing them")
    p.set_defaults(_family_parser=p)


def _relative(target: Path, base: Path) -> str:
    return Path(os.path.relpath(target.resolve(), base.resolve())).as_posix()


def _rebased(data: dict, fam, base: Path) -> dict:
    """The drawn scenario with its map and strategy paths relative to ``base`` (where it is written)."""
    from reasoner.run.scenario import SHIPPED_STRATEGIES, resolve_strategy

    out = dict(data)
    out["map"] = _relative(fam.base_dir / data["map"], base)
    if "strategy" in data:
        found = resolve_strategy(data["strategy"], fam.base_dir, source=str(fam.path))
        if found.parent != SHIPPED_STRATEGIES.resolve():
            out["strategy"] = _relative(found, base)
    return out


def main(args) -> int:
    from planning.errors import TacnavError
    from reasoner.batch.family import load_family

    if getattr(args, "family_command", None) is None:
        args._family_parser.print_help()
        return 2
    try:
        seeds = parse_seeds(args.seeds)
    except ValueError as exc:
        print(f"tacnav family show: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else None
    try:
        fam = load_family(args.family)
        drawn = []
        for seed in seeds:
            data = fam.draw(seed)
            fam.validate(data, seed)
            drawn.append(_rebased(data, fam, out if out is not None else Path.cwd()))
    except TacnavError as exc:  # a family file (BatchError), a drawn scenario (ScenarioError)
        print(f"tacnav family show: {exc}", file=sys.stderr)
        return 2
    texts = [yaml.safe_dump(d, sort_keys=False, default_flow_style=None) for d in drawn]
    if out is None:
        for i, (d, text) in enumerate(zip(drawn, texts)):
            if i:
                print("---")
            print(f"# {d['name']}: family {fam.name}, seed {d['seed']}")
            sys.stdout.write(text)
        return 0
    try:
        out.mkdir(parents=True, exist_ok=True)
        for d, text in zip(drawn, texts):
            path = out / f"{d['name']}.yaml"
            tmp = path.with_name(f".{path.name}.tmp")
            tmp.write_text(f"# {d['name']}: family {fam.name}, seed {d['seed']}\n{text}", encoding="utf-8")
            os.replace(tmp, path)
            print(f"wrote {path}")
    except OSError as exc:
        print(f"tacnav family show: cannot write {exc.filename or out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0

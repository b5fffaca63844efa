"""The paper's claims, measured: run the batches of docs/experiments.md and rewrite its tables.

Each table of docs/experiments.md sits between ``<!-- experiments:NAME -->`` and
``<!-- /experiments:NAME -->``; this script owns the text between the two
markers and nothing else (the prose around the tables is written by hand). A
doc missing a marker is refused before any run is made, in one line, exit
code 2, and the doc is not touched.

The batches (:data:`BATCHES`) are ordinary ``tacnav batch`` runs over the
experiment families ``scenarios/families/exp_*.yaml``, seeds 1 to N (the seed
counts are in :data:`BATCHES`; ``--seeds N`` makes every batch use seeds 1-N).
Each batch is made in a fresh directory, ``runs/experiments/<batch>/`` (a
previous one there is removed first: ``tacnav batch`` would otherwise keep runs
made by older code), so the tables are those of the code checked out. Runs are
deterministic for their seed, so the tables are too.

Usage::

    .venv/bin/python bench/experiments.py                  # every batch (make experiments)
    .venv/bin/python bench/experiments.py --only quiet --seeds 2
    .venv/bin/python bench/experiments.py --only quiet --seeds 1 --strategies plan_execute.pl reactive.pl
    .venv/bin/python bench/experiments.py --doc /tmp/experiments.md --out /tmp/exp

Exit code 0 when the tables were written, 1 when a batch had runs in error or
left undone (the tables are written all the same, and count them), 2 for bad
input (an unknown batch, a doc without its markers).
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import sqlite3
import statistics
import subprocess
import sys
import time
from collections import Counter
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

ROOT = Path(__file__).resolve().parent.parent
# run as a script, bench/ comes first on the path, where bench/navlevel.py would hide the package
sys.path[:] = [str(ROOT)] + [p for p in sys.path if Path(p or ".").resolve() not in (ROOT, ROOT / "bench")]

from reasoner.batch.summary import reason_kind, strategy_label, wilson_interval  # noqa: E402

DOC = ROOT / "docs" / "experiments.md"
FAMILIES = ROOT / "scenarios" / "families"
OUT = ROOT / "runs" / "experiments"


@dataclass(frozen=True)
class Batch:
    """One ``tacnav batch``: families x strategies x seeds 1..seeds."""

    name: str
    families: tuple[str, ...]
    strategies: tuple[str, ...]
    seeds: int


#: The batches, by name (what ``--only`` takes).
BATCHES: dict[str, Batch] = {
    b.name: b
    for b in (
        Batch("unpredictable", ("exp_unpredictable.yaml",),
              ("plan_execute.pl", "branch_perceive_paper.pl", "branch_perceive_paper_arc.pl", "branch_perceive.pl",
               "reactive.pl"), 30),
        Batch("quiet", ("exp_quiet.yaml",),
              ("plan_execute.pl", "branch_perceive_paper.pl", "branch_perceive_paper_arc.pl", "branch_perceive.pl"), 15),
        Batch("navlevel", ("exp_faults_smart.yaml", "exp_faults_dumb.yaml"),
              ("plan_execute.pl", "monitored.pl", "reactive.pl", "branch_perceive.pl"), 20),
        Batch("building", ("exp_faults_b300_smart.yaml", "exp_faults_b300_dumb.yaml"),
              ("plan_execute.pl", "monitored.pl"), 25),
    )
}


class MarkerError(ValueError):
    """A doc lacks the markers of a table (or has them twice, or in the wrong order)."""


def markers(name: str) -> tuple[str, str]:
    """The opening and closing marker of the table ``name``."""
    return f"<!-- experiments:{name} -->", f"<!-- /experiments:{name} -->"


def check_markers(text: str, names: Iterable[str], *, where: str = "the doc") -> None:
    """Raise :class:`MarkerError` unless each table of ``names`` has its two markers once, in order."""
    for name in names:
        start, end = markers(name)
        for m in (start, end):
            n = text.count(m)
            if n != 1:
                raise MarkerError(f"{where}: marker {m} {'is missing' if n == 0 else f'appears {n} times'}")
        if text.index(start) > text.index(end):
            raise MarkerError(f"{where}: marker {end} comes before {start}")


def replace_tables(text: str, tables: Mapping[str, str], *, where: str = "the doc") -> str:
    """``text`` with the region between each table's markers replaced by its body; nothing else changes.

    >>> doc = "a\\n<!-- experiments:t -->\\nold\\n<!-- /experiments:t -->\\nb\\n"
    >>> replace_tables(doc, {"t": "| new |"})
    'a\\n<!-- experiments:t -->\\n| new |\\n<!-- /experiments:t -->\\nb\\n'
    """
    check_markers(text, tables, where=where)
    for name, body in tables.items():
        start, end = markers(name)
        i = text.index(start) + len(start)
        j = text.index(end)
        text = text[:i] + "\n" + body.strip("\n") + "\n" + text[j:]
    return text


# -- reading a batch ------------------------------------------------------------------


def read_rows(directory: Path) -> list[dict]:
    """The runs of a batch directory, each with its result and the commands of its steps.txt."""
    with sqlite3.connect(f"file:{directory / 'results.sqlite'}?mode=ro", uri=True) as db:
        db.row_factory = sqlite3.Row
        rows = [dict(r) for r in db.execute(
            "SELECT run_id, scenario, family, strategy, seed, outcome, reason, sim_time, navigations, replans, "
            "result FROM runs")]
    for r in rows:
        r["label"] = strategy_label(r["strategy"])
        try:
            result = json.loads(r.pop("result") or "{}")
        except ValueError:
            result = {}
        #: the robot's own faults drawn in the run (navlevel/faults.py), by kind
        r["faults"] = Counter(f.get("kind", "?") for f in result.get("faults") or [] if isinstance(f, dict))
        steps = directory / "runs" / r["run_id"] / "steps.txt"
        text = steps.read_text() if steps.exists() else ""
        r["commands"] = commands(text)
        r["saw_fixed"] = bool(SAW_FIXED.search(text))
        r["answers"] = Counter(f"{m.group(1) or m.group(2) or 'arc'} {m.group(3)}" for m in ANSWER.finditer(text))
    return sorted(rows, key=lambda r: (r["family"] or "", r["label"], r["seed"]))


#: What a line of steps.txt says the strategy commanded of the navigation level.
COMMANDS = {
    "start": "navigation started",
    "restart": "navigation restarted",
    "suspend": "navigation suspended",
    "kill": "navigation killed",
    "perceive": "perceive ",
    "signal": "robot presence signalled",
}


#: A step-log line saying that a perception call saw a fixed obstacle.
SAW_FIXED = re.compile(r"\] perceive (?:fixed obstacle: yes|arc \S+: fixed)$", re.M)


#: A step-log line with a perception call's answer: (fixed obstacle|crowding|arc A-B): answer.
ANSWER = re.compile(r"\] perceive (?:(fixed obstacle)|(crowding)|arc \S+): (\w+)$", re.M)


def commands(steps: str) -> Counter:
    """The commands a run's step log shows, by kind (:data:`COMMANDS`).

    >>> commands("[ 0.1s] navigation started along [a, b]\\n[ 2.0s] perceive crowding: no\\n")
    Counter({'start': 1, 'perceive': 1})
    """
    out = Counter()
    for line in steps.splitlines():
        text = line.split("] ", 1)[-1]
        for kind, prefix in COMMANDS.items():
            if text.startswith(prefix):
                out[kind] += 1
    return out


def why(reason: str | None) -> str:
    """A failed run's reason, with like reasons spelt alike."""
    if reason and reason.startswith("the strategy succeeded but the robot is in"):
        return "believed success elsewhere"
    return reason_kind(reason)


# -- tables ---------------------------------------------------------------------------


def _pct(k: int, n: int) -> str:
    return f"{k}/{n} ({100 * k / n:.0f}%)" if n else "-"


def _ci(k: int, n: int) -> str:
    if not n:
        return "-"
    lo, hi = wilson_interval(k, n)
    return f"{100 * lo:.0f}%-{100 * hi:.0f}%"


def _med_mean(values: Sequence[float], digits: int = 1) -> str:
    vals = [float(v) for v in values if v is not None]
    if not vals:
        return "-"
    return f"{statistics.median(vals):.{digits}f} / {statistics.fmean(vals):.{digits}f}"


def _reasons(rows: Sequence[dict]) -> str:
    c = Counter(why(r["reason"]) for r in rows if r["outcome"] != "success")
    return ", ".join(f"`{k}` {n}" for k, n in c.most_common(4)) or "-"


def _by(rows: Iterable[dict], key: str) -> dict:
    out: dict = {}
    for r in rows:
        out.setdefault(r[key], []).append(r)
    return out


def _caption(batch: Batch, rows: Sequence[dict]) -> str:
    seeds = sorted({r["seed"] for r in rows})
    span = f"{seeds[0]}-{seeds[-1]}" if seeds else "-"
    fams = ", ".join(f"`{f[:-5]}`" for f in batch.families)
    return (f"*{len(rows)} runs: {fams} x {len(batch.strategies)} strategies x seeds {span}.*\n")


def success_table(batch: Batch, rows: Sequence[dict], *, faults: bool = False) -> str:
    """Per family and strategy: success with its 95% interval, simulated time, why the others failed;
    with ``faults``, also the runs in which the robot missed a landmark or turned wrong."""
    lines = [_caption(batch, rows),
             "| family | strategy | success | 95% CI | sim time s (successful: median / mean) "
             + ("| runs with a missed landmark or a wrong turn | navigations (median / mean) " if faults else "")
             + "| failure / timeout / error | why the others did not succeed |",
             "|---|---|---|---|---|---|---|" + ("---|---|" if faults else "")]
    for fam, frows in sorted(_by(rows, "family").items()):
        for label, srows in sorted(_by(frows, "label").items()):
            ok = [r for r in srows if r["outcome"] == "success"]
            o = Counter(r["outcome"] for r in srows)
            lines.append(
                f"| {fam} | {label} | {_pct(len(ok), len(srows))} | {_ci(len(ok), len(srows))} "
                f"| {_med_mean([r['sim_time'] for r in ok])} "
                + (f"| {sum(bool(r['faults']['landmark_miss'] + r['faults']['wrong_turn']) for r in srows)} "
                   f"| {_med_mean([r['navigations'] for r in srows])} " if faults else "")
                + f"| {o['failure']} / {o['timeout']} / {o['error']} | {_reasons(srows)} |")
    return "\n".join(lines)


def level_table(batch: Batch, rows: Sequence[dict]) -> str:
    """One row per strategy, one column pair per family (the navigation levels), same seeds."""
    fams = sorted(_by(rows, "family"))
    head = "| strategy | " + " | ".join(f"{f}: success | 95% CI" for f in fams) + " | runs in error |"
    lines = [_caption(batch, rows), head, "|---|" + "---|---|" * len(fams) + "---|"]
    for label, srows in sorted(_by(rows, "label").items()):
        cells = []
        for f in fams:
            frows = [r for r in srows if r["family"] == f]
            k = sum(r["outcome"] == "success" for r in frows)
            cells += [_pct(k, len(frows)), _ci(k, len(frows))]
        errors = sum(r["outcome"] == "error" for r in srows)
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {errors} |")
    return "\n".join(lines)


def interaction_table(batch: Batch, rows: Sequence[dict]) -> str:
    """Per strategy: the commands given to the navigation level (from each run's steps.txt)."""
    lines = [_caption(batch, rows),
             "| strategy | success | navigations started | perception calls | commands in all "
             "| sim time s (successful) |",
             "|---|---|---|---|---|---|"]
    for label, srows in sorted(_by(rows, "label").items()):
        ok = [r for r in srows if r["outcome"] == "success"]
        lines.append(
            f"| {label} | {_pct(len(ok), len(srows))} "
            f"| {_med_mean([r['commands']['start'] for r in srows])} "
            f"| {_med_mean([r['commands']['perceive'] for r in srows])} "
            f"| {_med_mean([sum(r['commands'].values()) for r in srows])} "
            f"| {_med_mean([r['sim_time'] for r in ok])} |")
    lines += ["", "Median / mean over every run of the strategy (the commands), and over its successful "
              "runs (the time). Queries (`query_position/1`, `query_state/1`, ...) are not in a run's "
              "step log and are not counted."]
    return "\n".join(lines)


#: Where a seed's fixed obstacle stands, relative to the branching point of the paths
#: branch_perceive_paper.pl plans: the names used in the table.
PLACES = {
    "common": "on the common subpath",
    "next": "on an arc leaving the branching point",
    "beyond": "further on",
}


def obstacle_place(family_file: Path, seeds: Iterable[int]) -> dict[int, str]:
    """Per seed of a family, where its fixed obstacle stands (:data:`PLACES`), computed on the map
    as branch_perceive_paper.pl plans (all_paths, max_cost_ratio 3, 20 paths, their common subpath):
    ``common`` (the robot meets it before it can look), ``next`` (on the first arc of a path after
    the branching point: the arc the robot may face when it looks) or ``beyond``."""
    from planning.planners import all_paths
    from planning.transforms import common_subpath
    from reasoner.batch.family import load_family

    fam = load_family(family_file)
    out = {}
    for seed in seeds:
        sc = fam.scenario(seed)
        paths = all_paths(fam.map, sc.start, sc.goal_node, max_cost_ratio=3.0, max_paths=20)
        common = common_subpath(paths)
        on_common = {frozenset(p) for p in zip(common, common[1:])}
        k = len(common)
        leaving = {frozenset(p[k - 1:k + 1]) for p in paths if len(p) > k}
        arcs = [frozenset(e["fixed_obstacle"]["arc"]) for e in fam.draw(seed).get("events", [])
                if "fixed_obstacle" in e and "arc" in e["fixed_obstacle"]]
        out[seed] = ("common" if any(a in on_common for a in arcs)
                     else "next" if any(a in leaving for a in arcs) else "beyond")
    return out


def place_table(batch: Batch, rows: Sequence[dict]) -> str:
    """Success split by where the obstacle stands relative to the branching point."""
    place = obstacle_place(FAMILIES / batch.families[0], sorted({r["seed"] for r in rows}))
    n = Counter(place.values())
    lines = [_caption(batch, rows),
             "| strategy | " + " | ".join(f"obstacle {text} ({n[k]} seeds)" for k, text in PLACES.items())
             + " | runs where a look saw a fixed obstacle | what its perception calls answered |",
             "|---|" + "---|" * (len(PLACES) + 2)]
    for label, srows in sorted(_by(rows, "label").items()):
        cells = []
        for where in PLACES:
            wrows = [r for r in srows if place[r["seed"]] == where]
            k = sum(r["outcome"] == "success" for r in wrows)
            cells.append(f"{_pct(k, len(wrows))}, {_ci(k, len(wrows))}" if wrows else "-")
        looked = [r for r in srows if r["commands"]["perceive"]]
        cells.append(f"{sum(r['saw_fixed'] for r in looked)} of the {len(looked)} that looked" if looked else "-")
        answers = sum((r["answers"] for r in srows), Counter())
        cells.append(", ".join(f"{k} {n}" for k, n in sorted(answers.items())) or "-")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _only(strategies: Sequence[str], make: Callable) -> Callable:
    def table(batch: Batch, rows: Sequence[dict]) -> str:
        return make(batch, [r for r in rows if r["label"] in strategies])
    return table


#: The tables: marker name -> (batch, the function that writes it from the batch's runs).
TABLES: dict[str, tuple[str, Callable[[Batch, Sequence[dict]], str]]] = {
    "claim1": ("unpredictable", success_table),
    "claim1_place": ("unpredictable", place_table),
    "claim2": ("building", partial(success_table, faults=True)),
    "claim2_irst": ("navlevel", _only(("plan_execute", "monitored"), partial(success_table, faults=True))),
    "claim3": ("navlevel", level_table),
    "claim4": ("unpredictable", interaction_table),
    "claim4_quiet": ("quiet", interaction_table),
}


# -- running --------------------------------------------------------------------------


def run_batch(batch: Batch, out: Path, *, seeds: int | None, workers: int) -> tuple[list[dict], int]:
    """Make ``batch`` in a fresh ``out``; return its rows and the batch command's exit code."""
    if (out / "results.sqlite").exists():
        shutil.rmtree(out)
    cmd = [sys.executable, "-m", "reasoner.cli", "batch"]
    for fam in batch.families:
        cmd += ["--family", str(FAMILIES / fam)]
    cmd += ["--strategies", *batch.strategies, "--seeds", f"1-{seeds or batch.seeds}",
            "--workers", str(workers), "--out", str(out), "--quiet"]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if proc.returncode not in (0, 1):
        raise SystemExit(f"bench/experiments.py: batch {batch.name} failed (exit {proc.returncode}): "
                         f"{proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else ''}")
    return read_rows(out), proc.returncode


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="bench/experiments.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", nargs="+", metavar="BATCH", choices=sorted(BATCHES),
                    help=f"make only these batches and rewrite only their tables ({', '.join(BATCHES)})")
    ap.add_argument("--seeds", type=int, metavar="N", help="seeds 1-N for every batch (default: each batch's own)")
    ap.add_argument("--strategies", nargs="+", metavar="FILE",
                    help="only these of each batch's strategies (e.g. plan_execute.pl), for a quick look")
    ap.add_argument("--workers", type=int, default=2, help="runs at once (default 2)")
    ap.add_argument("--doc", type=Path, default=DOC, help="the doc whose tables are rewritten (default docs/experiments.md)")
    ap.add_argument("--out", type=Path, default=OUT, help="where the batches are made (default runs/experiments)")
    args = ap.parse_args(argv)
    if args.seeds is not None and args.seeds < 1:
        ap.error("--seeds: must be at least 1")
    names = args.only or list(BATCHES)
    if args.strategies:
        unknown = sorted(set(args.strategies) - {s for n in names for s in BATCHES[n].strategies})
        if unknown:
            ap.error(f"--strategies: {', '.join(unknown)} is in none of the batches {', '.join(names)}")
    tables = {t: spec for t, spec in TABLES.items() if spec[0] in names}
    try:
        text = args.doc.read_text()
        check_markers(text, tables, where=str(args.doc))
    except (OSError, MarkerError) as exc:
        print(f"bench/experiments.py: {exc if isinstance(exc, MarkerError) else f'{args.doc}: {exc.strerror}'}",
              file=sys.stderr)
        return 2
    code = total = 0
    bodies = {}
    t0 = time.perf_counter()
    for name in names:
        batch = BATCHES[name]
        if args.strategies:
            batch = replace(batch, strategies=tuple(s for s in batch.strategies if s in args.strategies))
            if not batch.strategies:
                continue
        t1 = time.perf_counter()
        rows, rc = run_batch(batch, args.out / name, seeds=args.seeds, workers=args.workers)
        code = max(code, rc)
        total += len(rows)
        print(f"batch {name}: {len(rows)} runs in {time.perf_counter() - t1:.0f} s", file=sys.stderr)
        for table, (bname, make) in tables.items():
            if bname == name:
                bodies[table] = make(batch, rows)
    new = replace_tables(args.doc.read_text(), bodies, where=str(args.doc))
    tmp = args.doc.with_name(args.doc.name + ".tmp")
    tmp.write_text(new)
    tmp.replace(args.doc)
    print(f"wrote {len(bodies)} tables of {args.doc} from {total} runs in {time.perf_counter() - t0:.0f} s",
          file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main())

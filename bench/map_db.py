"""Benchmark the map database: loading and validation, belief revision, the experience store.

Baselines: plain YAML parsing of the same text with the same parser (libyaml's
``CSafeLoader`` when PyYAML has it: what loading would cost without line
tracking and validation), and a map with no records (for revision).

At 10,000 areas (a generated building written to a file): ``load_map`` against the bare
libyaml parse as one calls it (garbage collector on) and with the collector off (``load_map``
pauses it: goal, within 1.2x of the bare parse), its parse and its validation alone, the
careful path that files which are not plain data take, and what a run pays for its map now
(parsed once for the scenario, then copied with ``copy_map``) against before (parsed twice).
"""

from __future__ import annotations

import gc
import random
import statistics
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from _record import median_time, record  # noqa: E402

from planning.experience import ExperienceStore  # noqa: E402
from planning.generate import building_yaml  # noqa: E402
from planning.map import (  # noqa: E402
    arc_add_failure_description,
    copy_map,
    load_map,
    map_from_dict,
    parse_yaml,
    revise_arcs_accessibility,
)

PLAIN = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
BASE = f"yaml {PLAIN.__name__}"
MAPS = {name: ROOT / "scenarios" / "maps" / f"{name}.yaml" for name in ("irst", "building300")}


def with_records(path, n, seed=1):
    m = load_map(path)
    rng = random.Random(seed)
    arcs = list(m.graph.edges)
    for i in range(n):
        a, b = rng.choice(arcs)
        kind = rng.choice(["crowding", "crowding(3)", "fixed_obstacle", "cleared"])
        arc_add_failure_description(m, a, b, kind, time=float(i))
    m.now = float(n)
    return m


def main():
    rows = ["| operation | map | median | baseline (median) | ratio |", "|---|---|---|---|---|"]
    for name, path in MAPS.items():
        text = path.read_text()
        base = median_time(lambda: yaml.load(text, Loader=PLAIN), repeat=5)
        parse = median_time(lambda: parse_yaml(text, str(path)), repeat=5)
        full = median_time(lambda: load_map(path), repeat=5)
        rows.append(f"| parse with line tracking | {name} | {parse * 1e3:.2f} ms | {BASE} {base * 1e3:.2f} ms "
                    f"| {parse / base:.2f} |")
        rows.append(f"| load_map (parse + validate) | {name} | {full * 1e3:.2f} ms | {BASE} {base * 1e3:.2f} ms "
                    f"| {full / base:.2f} |")
        empty = load_map(path)
        busy = with_records(path, 1000)
        t0 = median_time(lambda: revise_arcs_accessibility(empty), repeat=5, number=10)
        t1 = median_time(lambda: revise_arcs_accessibility(busy), repeat=5, number=10)
        rows.append(f"| revise_arcs_accessibility, 1000 records | {name} | {t1 * 1e3:.2f} ms | no records "
                    f"{t0 * 1e3:.2f} ms | {t1 / t0:.1f} |")
        with tempfile.TemporaryDirectory() as tmp:
            db = Path(tmp) / "e.sqlite"

            def save():
                db.unlink(missing_ok=True)
                ExperienceStore(db).save(with_records(path, 1000))

            def build():
                with_records(path, 1000)

            def load():
                with ExperienceStore(db) as store:
                    store.load_into(load_map(path))

            tb = median_time(build, repeat=3)
            ts = median_time(save, repeat=3)
            tl = median_time(load, repeat=3)
            rows.append(f"| build map + 1000 records + save to SQLite | {name} | {ts * 1e3:.1f} ms | build only "
                        f"{tb * 1e3:.1f} ms | {ts / tb:.2f} |")
            rows.append(f"| load_map + load_into (1000 records) | {name} | {tl * 1e3:.1f} ms | load_map "
                        f"{full * 1e3:.2f} ms | {tl / full:.2f} |")
    rows += big_map()
    body = "\n".join(rows)
    print(body)
    if "--no-record" not in sys.argv:
        record("map_db", body)


def careful_load(path):
    """``load_map`` before the one-pass reader: the limits checked on the events, then PyYAML's
    construction (what every file that is not plain data still goes through), then validation."""
    from planning.errors import MapFormatError
    from planning.yamlio import SafeYamlLoader, _check_limits

    text = path.read_text()

    def fail(message, line=None):
        raise MapFormatError(f"{path}:{line}: {message}")

    _check_limits(text, fail)
    loader = SafeYamlLoader(text)
    try:
        data = loader.get_single_data()
    finally:
        loader.dispose()
    return map_from_dict(data, source=str(path))


def big_map(n=10_000, rounds=5):
    """The rows of the 10,000-area map, medians of interleaved rounds."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.yaml"
        path.write_text(building_yaml(n, seed=1))
        text = path.read_text()
        m = load_map(path)
        data = parse_yaml(text, str(path))

        def nogc(fn):
            def run():
                gc.disable()
                try:
                    fn()
                finally:
                    gc.enable()
            return run

        fns = {
            "bare": lambda: yaml.load(text, Loader=PLAIN),
            "bare_nogc": nogc(lambda: yaml.load(text, Loader=PLAIN)),
            "load": lambda: load_map(path),
            "parse": nogc(lambda: parse_yaml(path.read_text(), str(path))),
            "validate": nogc(lambda: map_from_dict(data, source=str(path))),
            "careful": nogc(lambda: careful_load(path)),
            "copy": lambda: copy_map(m),
            # load_map as landed: the careful parse and validation, with the collector on
            "landed": lambda: careful_load(path),
        }
        times = {k: [] for k in fns}
        for _ in range(rounds):
            for k, fn in fns.items():
                times[k].append(median_time(fn, repeat=1))
        t = {k: statistics.median(v) for k, v in times.items()}
    big = f"{n // 1000}k areas"
    goal = t["load"] / t["bare_nogc"]
    rows = [
        f"| load_map (parse + validate) | {big} | {t['load']:.2f} s | {BASE} {t['bare']:.2f} s "
        f"| {t['load'] / t['bare']:.2f} |",
        f"| load_map (parse + validate) | {big} | {t['load']:.2f} s | {BASE}, collector off, {t['bare_nogc']:.2f} s "
        f"| **{goal:.2f}** |",
        f"| of which: parse (one pass, line tracking) | {big} | {t['parse']:.2f} s | {BASE}, collector off, "
        f"{t['bare_nogc']:.2f} s | {t['parse'] / t['bare_nogc']:.2f} |",
        f"| of which: validate (map_from_dict) | {big} | {t['validate']:.2f} s | {BASE}, collector off, "
        f"{t['bare_nogc']:.2f} s | {t['validate'] / t['bare_nogc']:.2f} |",
        f"| careful path (limits on the events, PyYAML's construction) + validate, collector off | {big} | "
        f"{t['careful']:.2f} s | {BASE}, collector off, {t['bare_nogc']:.2f} s | {t['careful'] / t['bare_nogc']:.2f} |",
        f"| load_map (parse + validate) | {big} | {t['load']:.2f} s | as landed (careful, collector on) "
        f"{t['landed']:.2f} s | {t['load'] / t['landed']:.2f} |",
        f"| copy_map | {big} | {t['copy']:.2f} s | load_map {t['load']:.2f} s | {t['copy'] / t['load']:.2f} |",
        f"| a run's map: load_map + copy_map | {big} | {t['load'] + t['copy']:.2f} s | as landed: load_map twice "
        f"{2 * t['landed']:.2f} s | {(t['load'] + t['copy']) / (2 * t['landed']):.2f} |",
        "",
        f"At 10,000 areas `load_map` takes **{goal:.2f}x** a bare libyaml parse with the collector off "
        f"(goal <= 1.2x: {'met' if goal <= 1.2 else 'NOT met'}); medians of {rounds} interleaved rounds. "
        "A map (every map tacnav ships and generates) is plain data: no anchor, alias, tag or merge key, "
        "so `planning.yamlio` builds it in the one pass over libyaml's events that also checks the "
        "limits, lines and keys written twice, with PyYAML's own resolver and scalar constructors, and "
        "skips PyYAML's generic node-by-node construction (most of a bare `yaml.load`); any other "
        "file, or any error, goes the careful way (the careful path row: the limits on the events, then "
        "PyYAML's construction), which is what the landed `load_map` did.",
    ]
    return rows


if __name__ == "__main__":
    main()

"""Benchmark the map database: loading and validation, belief revision, the experience store.

Baselines: plain YAML parsing of the same text with the same parser (libyaml's
``CSafeLoader`` when PyYAML has it: what loading would cost without line
tracking and validation), and a map with no records (for revision).
"""

from __future__ import annotations

import random
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from _record import median_time, record  # noqa: E402

from planning.experience import ExperienceStore  # noqa: E402
from planning.map import (  # noqa: E402
    arc_add_failure_description,
    load_map,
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
    body = "\n".join(rows)
    print(body)
    record("map_db", body)


if __name__ == "__main__":
    main()

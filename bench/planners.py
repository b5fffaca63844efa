"""Benchmark the library of planners on generated buildings of 100, 1,000 and 10,000 nodes.

Three measurements, each against its baseline in the same run:

* ``shortest_path`` against a bare ``networkx.dijkstra_path(G, a, b, weight="geometric")``
  on the same graph and the same pairs: the ratio of medians (goal: at most 1.2);
* ``all_paths(max_cost_ratio=1.3)`` against ``networkx.shortest_simple_paths`` consumed
  until the cost passes the same bound: both sets must be equal; the speed-up
  (goal: at least 10x on the 1,000-node map);
* ``all_paths(max_cost_ratio=3.0, max_paths=20)`` (``branch_perceive.pl``'s bounds) against
  networkx's first 20 ``shortest_simple_paths`` (Yen's 20 cheapest) on the same pairs of the
  ``building300`` family map and a 1,000-node building: the same paths (but for which of the
  paths tied with the 20th) and the time ratio (goal: at most 3);
* ``shortest_unord_constrained_path`` with 12 waypoints on the 1,000-node map: the
  median time (goal: under 0.5 s), and its cost against a brute-force minimum over
  all orders for 1 to 8 waypoints.
"""

from __future__ import annotations

import gc
import itertools
import random
import statistics
import sys
import time
from pathlib import Path

import networkx as nx

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from _record import median_time, record  # noqa: E402

from planning.generate import generate_building  # noqa: E402
from planning.map import load_map  # noqa: E402
from planning.planners import all_paths, path_cost, shortest_path, shortest_unord_constrained_path  # noqa: E402

SIZES = (100, 1000, 10000)
SEED = 1


def pick_pairs(m, count, rng, min_hops=0, max_hops=None):
    g = m.graph
    nodes = sorted(g)
    out = []
    while len(out) < count:
        a = rng.choice(nodes)
        if max_hops is None:
            b = rng.choice(nodes)
        else:
            hops = nx.single_source_shortest_path_length(g, a, cutoff=max_hops)
            cands = sorted(v for v, d in hops.items() if d >= min_hops)
            if not cands:
                continue
            b = rng.choice(cands)
        if a != b:
            out.append((a, b))
    return out


def bench_shortest(m, rng):
    g = m.graph
    pairs = pick_pairs(m, 40 if len(g) < 10000 else 15, rng)
    for a, b in pairs:  # same answers first
        ours = path_cost(m, shortest_path(m, a, b))
        ref = nx.dijkstra_path_length(g, a, b, weight="geometric")
        assert abs(ours - ref) < 1e-9 * max(1.0, ref), (a, b, ours, ref)

    def ours():
        for a, b in pairs:
            shortest_path(m, a, b)

    def base():
        for a, b in pairs:
            nx.dijkstra_path(g, a, b, weight="geometric")

    rounds = []
    gc.disable()  # as timeit does: a collection of the big maps must not land in one side's timing
    try:
        for _ in range(7):  # interleaved, so that both see the same machine load
            rounds.append((median_time(ours, repeat=1), median_time(base, repeat=1)))
    finally:
        gc.enable()
    t_ours = statistics.median(r[0] for r in rounds) / len(pairs)
    t_base = statistics.median(r[1] for r in rounds) / len(pairs)
    return t_ours, t_base


def bench_all_paths(m, rng, count, min_hops, max_hops):
    g = m.graph
    rows = []
    for a, b in pick_pairs(m, count, rng, min_hops, max_hops):
        got = all_paths(m, a, b, max_cost_ratio=1.3)
        t_ours = median_time(lambda: all_paths(m, a, b, max_cost_ratio=1.3), repeat=5)
        bound = 1.3 * path_cost(m, got[0]) * (1 + 1e-9)
        t0 = time.perf_counter()
        ref = []
        for p in nx.shortest_simple_paths(g, a, b, weight="geometric"):
            if path_cost(m, p) > bound:
                break
            ref.append(tuple(p))
        t_nx = time.perf_counter() - t0
        rows.append((a, b, len(got), set(map(tuple, got)) == set(ref), t_ours, t_nx))
    return rows


def bench_bounded(m, pairs, k=20, ratio=3.0):
    """Our bounded all_paths against networkx's first k simple paths, pair by pair."""
    g = m.graph
    rows = []
    for a, b in pairs:
        got = all_paths(m, a, b, max_cost_ratio=ratio, max_paths=k)
        t_ours = median_time(lambda: all_paths(m, a, b, max_cost_ratio=ratio, max_paths=k), repeat=5)
        t0 = time.perf_counter()
        ref = list(itertools.islice(nx.shortest_simple_paths(g, a, b, weight="geometric"), k))
        t_nx = time.perf_counter() - t0
        # networkx goes on for the paths tied with the k-th (either may keep any of them)
        costs = [path_cost(m, p) for p in got]
        last = costs[-1]
        more = []
        for p in itertools.islice(nx.shortest_simple_paths(g, a, b, weight="geometric"), k, 10 * k):
            if path_cost(m, p) > last + 1e-9:
                break
            more.append(p)
        best = path_cost(m, ref[0])
        ref_costs = [path_cost(m, p) for p in ref if path_cost(m, p) <= ratio * best * (1 + 1e-9)]
        below = {tuple(p) for p, c in zip(got, costs) if c < last - 1e-9}
        same = (
            len(costs) == len(ref_costs)
            and all(abs(x - y) <= 1e-9 for x, y in zip(costs, ref_costs))
            and below == {tuple(p) for p in ref if path_cost(m, p) < last - 1e-9}
            and {tuple(p) for p, c in zip(got, costs) if c >= last - 1e-9}
            <= {tuple(p) for p in ref + more if abs(path_cost(m, p) - last) <= 1e-9}
        )
        rows.append((a, b, len(got), same, t_ours, t_nx))
    return rows


def brute_unord(m, a, b, via):
    g = m.graph
    d = {
        (u, v): nx.dijkstra_path_length(g, u, v, weight="geometric")
        for u in [a, *via]
        for v in [*via, b]
        if u != v
    }
    return min(
        d[a, o[0]] + sum(d[u, v] for u, v in zip(o, o[1:])) + d[o[-1], b] for o in itertools.permutations(via)
    )


def main():
    t_start = time.perf_counter()
    maps = {n: generate_building(n, seed=SEED) for n in SIZES}
    gc.collect()
    gc.freeze()  # the maps live for the whole run: keep them out of the collector's scans
    rng = random.Random(2026)
    lines = [
        f"Generated buildings (`planning.generate.generate_building(n, seed={SEED})`), all arcs accessible; "
        "pairs of nodes drawn with a fixed seed; `shortest_path` timings with the garbage collector off "
        "(as `timeit` does), both sides interleaved over 7 rounds.",
        "",
        "### shortest_path against networkx.dijkstra_path (same graph, same pairs, same run)",
        "",
        "| nodes | arcs | shortest_path | networkx.dijkstra_path | ratio (goal <= 1.2) |",
        "|---|---|---|---|---|",
    ]
    for n, m in maps.items():
        t_ours, t_base = bench_shortest(m, rng)
        ratio = t_ours / t_base
        lines.append(
            f"| {n:,} | {m.graph.number_of_edges():,} | {t_ours * 1e3:.3f} ms | {t_base * 1e3:.3f} ms | "
            f"**{ratio:.2f}** {'(met)' if ratio <= 1.2 else '(NOT met)'} |"
        )
        print(f"shortest_path {n}: ratio {ratio:.2f}", flush=True)
    lines += [
        "",
        "### all_paths(max_cost_ratio=1.3) against networkx.shortest_simple_paths",
        "",
        "networkx's generator is consumed, cheapest first, until a path costs more than 1.3 times the "
        "shortest; the two sets of paths are compared. Pairs 10 to 14 arcs apart (networkx needs seconds "
        "per pair beyond that; `all_paths` stays output-sensitive).",
        "",
        "| nodes | pairs | paths (total) | sets equal | all_paths (total) | networkx (total) | speed-up |",
        "|---|---|---|---|---|---|---|",
    ]
    speedups = {}
    for n, m in maps.items():
        count, lo, hi = (6, 10, 14) if n < 10000 else (4, 10, 14)
        rows = bench_all_paths(m, rng, count, lo, hi)
        t_ours = sum(r[4] for r in rows)
        t_nx = sum(r[5] for r in rows)
        speedups[n] = t_nx / t_ours
        equal = all(r[3] for r in rows)
        lines.append(
            f"| {n:,} | {len(rows)} | {sum(r[2] for r in rows)} | {'yes' if equal else 'NO'} | "
            f"{t_ours * 1e3:.1f} ms | {t_nx * 1e3:.1f} ms | **{speedups[n]:.0f}x** |"
        )
        print(f"all_paths {n}: speed-up {speedups[n]:.0f}x, equal {equal}", flush=True)
    goal = "met" if speedups[1000] >= 10 else "NOT met"
    lines += ["", f"Goal, at least 10x on the 1,000-node map: {goal} ({speedups[1000]:.0f}x)."]

    lines += [
        "",
        "### all_paths(max_cost_ratio=3.0, max_paths=20) against networkx's 20 first shortest_simple_paths",
        "",
        "`branch_perceive.pl`'s bounds. The landed code enumerated every path within the ratio before "
        "keeping 20 (millions: 2 of 4 pairs of the `building300` family did not return within 20 s); now "
        "Yen's algorithm cut at the bound. Same pair, same run; networkx is timed once per pair, ours is "
        "the median of 5. Same paths: the same costs, the same paths below the 20th cost, and ours at that "
        "cost among networkx's (ties may be kept either way).",
        "",
        "| map | from | to | paths | same paths | all_paths | networkx | ratio (goal <= 3) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    fam = load_map(ROOT / "scenarios" / "maps" / "building300.yaml")
    cases = [(fam, "building300", [("h0_0a", "x7_7"), ("hall1_6", "x7_1"), ("hall4_1", "r0_6_2"),
                                   ("hall6_6", "x0_0"), ("hall1_6", "r6_1_0"), ("hall4_1", "x0_7")]),
             (maps[1000], "1,000 nodes", [("x0_0", "x11_11"), ("x0_11", "x11_0"), ("x5_0", "x6_11")])]
    bounded = []
    for m, label, prs in cases:
        for a, b, n, same, t_ours, t_nx in bench_bounded(m, prs):
            bounded.append((same, t_ours / t_nx))
            lines.append(f"| {label} | {a} | {b} | {n} | {'yes' if same else 'NO'} | {t_ours * 1e3:.1f} ms | "
                         f"{t_nx * 1e3:.1f} ms | **{t_ours / t_nx:.2f}** |")
        print(f"bounded all_paths {label}: done", flush=True)
    worst = max(r for _, r in bounded)
    lines += ["", f"Worst ratio {worst:.2f} (goal <= 3: {'met' if worst <= 3 else 'NOT met'}); "
                  f"same paths in {sum(s for s, _ in bounded)} of {len(bounded)} pairs."]

    m = maps[1000]
    nodes = sorted(m.graph)
    inst = [rng.sample(nodes, 14) for _ in range(5)]
    times = [median_time(lambda s=s: shortest_unord_constrained_path(m, s[0], s[1], s[2:]), repeat=3) for s in inst]
    med = statistics.median(times)
    lines += [
        "",
        "### shortest_unord_constrained_path on the 1,000-node map",
        "",
        f"12 waypoints (Held-Karp, exact), 5 random instances: median **{med * 1e3:.0f} ms** "
        f"(min {min(times) * 1e3:.0f}, max {max(times) * 1e3:.0f}); goal under 500 ms: "
        f"{'met' if med < 0.5 else 'NOT met'}.",
        "",
        "Against a brute-force minimum over every order of the waypoints (pairwise distances by networkx):",
        "",
        "| waypoints | orders | shortest_unord_constrained_path cost | brute-force cost | equal |",
        "|---|---|---|---|---|",
    ]
    for k in range(1, 9):
        a, b, *via = rng.sample(nodes, k + 2)
        ours = path_cost(m, shortest_unord_constrained_path(m, a, b, via))
        ref = brute_unord(m, a, b, via)
        equal = abs(ours - ref) <= 1e-9 * ref
        lines.append(f"| {k} | {len(list(itertools.permutations(range(k))))} | {ours:.3f} | {ref:.3f} | "
                     f"{'yes' if equal else 'NO'} |")
        print(f"unord {k}: equal {equal}", flush=True)
    lines += ["", f"Whole benchmark: {time.perf_counter() - t_start:.0f} s."]
    record("planners", "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()

"""A generator of multi-corridor buildings, for tests and benchmarks.

:func:`generate_building` lays out a grid of crosses 12 m apart; corridors 2 m
wide join neighbouring crosses (a random spanning tree of the grid, so the building
is connected, plus a random part of the other links, which closes rings of
corridors); some corridors are split in two corridor nodes. Each block between four
crosses is either a hall (an ``open_space`` of 10 x 10 m joined by open arcs to the
corridors around it) or up to four rooms of 5 x 5 m, each with a door onto one or
both of the corridors it touches, some with a door to the next room. A few arcs get
a prior crowding cost and a few rooms hold an object.

The map has exactly the number of nodes asked for, and the same seed gives the same
map. It is built with :func:`planning.map.map_from_dict`, so it passes the same
validation as a map file.

Node ids: crosses ``x{row}_{col}``; corridors ``h{row}_{col}`` (from cross
(row, col) east) and ``v{row}_{col}`` (from cross (row, col) north), with a suffix
``a``/``b`` when split; halls ``hall{row}_{col}``; rooms ``r{row}_{col}_{q}`` with
q = 0 (south-west), 1 (south-east), 2 (north-west), 3 (north-east) in the block
north-east of cross (row, col).

A map file of a generated building (for a scenario)::

    python -m planning.generate 300 --seed 1 -o scenarios/maps/building300.yaml

Examples
--------
>>> m = generate_building(100, seed=1)
>>> m.graph.number_of_nodes(), m.name
(100, 'building_100_s1')
>>> import networkx as nx
>>> nx.is_connected(m.graph)
True
"""

from __future__ import annotations

import argparse
import math
import random
import sys
from pathlib import Path

import yaml

from . import validate
from .errors import MapValueError
from .map import TopoMap, map_from_dict

__all__ = ["MIN_NODES", "SPACING", "generate_building", "building_dict", "building_yaml"]

#: The smallest building: a ring of four crosses and four corridors, with four rooms.
MIN_NODES = 12
#: Distance between neighbouring crosses (metres).
SPACING = 12.0
_HALF = 1.0  # half the corridor width
_INNER = SPACING - 2 * _HALF  # a block's interior side, and a corridor's length


def _grid_edges(rows, cols):
    edges = []
    for r in range(rows):
        for c in range(cols):
            if c + 1 < cols:
                edges.append(("h", r, c))
            if r + 1 < rows:
                edges.append(("v", r, c))
    return edges


def _ends(edge):
    kind, r, c = edge
    return ((r, c), (r, c + 1)) if kind == "h" else ((r, c), (r + 1, c))


def _layout(rows, cols, rng, extra, split, hall):
    """The random structure of a rows x cols grid: kept corridors, splits, halls."""
    edges = _grid_edges(rows, cols)
    order = edges[:]
    rng.shuffle(order)
    parent = {}

    def find(x):
        while parent.get(x, x) != x:
            parent[x] = parent.get(parent[x], parent[x])
            x = parent[x]
        return x

    kept = set()
    rest = []
    for e in order:
        u, v = _ends(e)
        ru, rv = find(u), find(v)
        if ru != rv:
            parent[ru] = rv
            kept.add(e)
        else:
            rest.append(e)
    for e in rest:
        if rng.random() < extra:
            kept.add(e)
    splits = {e for e in sorted(kept) if rng.random() < split}
    halls = set()
    for r in range(rows - 1):
        for c in range(cols - 1):
            around = [("h", r, c), ("h", r + 1, c), ("v", r, c), ("v", r, c + 1)]
            if any(e in kept for e in around) and rng.random() < hall:
                halls.add((r, c))
    return kept, splits, halls


def _corridor_nodes(edge, split):
    """[(id, x, y, dx, dy)] of the corridor node(s) for a kept grid link."""
    kind, r, c = edge
    x0, y0 = c * SPACING, r * SPACING
    name = f"{kind}{r}_{c}"
    if kind == "h":
        if not split:
            return [(name, x0 + SPACING / 2, y0, _INNER, 2 * _HALF)]
        half = _INNER / 2
        return [
            (name + "a", x0 + _HALF + half / 2, y0, half, 2 * _HALF),
            (name + "b", x0 + _HALF + 1.5 * half, y0, half, 2 * _HALF),
        ]
    if not split:
        return [(name, x0, y0 + SPACING / 2, 2 * _HALF, _INNER)]
    half = _INNER / 2
    return [
        (name + "a", x0, y0 + _HALF + half / 2, 2 * _HALF, half),
        (name + "b", x0, y0 + _HALF + 1.5 * half, 2 * _HALF, half),
    ]


def _room_corridors(r, c, q, kept, splits):
    """The corridor node ids a room of block (r, c), quadrant q, touches (existing ones only)."""
    south, west = q in (0, 1), q in (0, 2)
    h = ("h", r if south else r + 1, c)
    v = ("v", r, c if west else c + 1)
    out = []
    # the room touches the south/north corridor on its western or eastern half
    if h in kept:
        out.append(f"h{h[1]}_{h[2]}" + (("a" if west else "b") if h in splits else ""))
    if v in kept:
        out.append(f"v{v[1]}_{v[2]}" + (("a" if south else "b") if v in splits else ""))
    return out


def _capacity(rows, cols, kept, splits, halls):
    base = rows * cols + sum(2 if e in splits else 1 for e in kept) + len(halls)
    slots = [
        (r, c, q)
        for r in range(rows - 1)
        for c in range(cols - 1)
        if (r, c) not in halls
        for q in range(4)
        if _room_corridors(r, c, q, kept, splits)
    ]
    return base, slots


def building_dict(
    n_nodes: int,
    *,
    seed: int = 0,
    extra_corridors: float = 0.5,
    split_corridors: float = 0.25,
    halls: float = 0.06,
    name: str | None = None,
) -> dict:
    """The map-file structure of a generated building (see :func:`generate_building`)."""
    what = f"an integer of at least {MIN_NODES}"
    n_nodes = validate.number(n_nodes, "n_nodes", integer=True, low=MIN_NODES, what=what, bound=what, sep=" ",
                              error=MapValueError)
    for label, p in (("extra_corridors", extra_corridors), ("split_corridors", split_corridors), ("halls", halls)):
        validate.number(p, label, low=0, high=1, what="a probability in [0, 1]", bound="a probability in [0, 1]",
                        sep=" ", error=MapValueError)
    # Smallest grid (square or one column wider) whose capacity reaches n_nodes.
    side = max(2, int(math.sqrt(n_nodes / 7.5)))
    while True:
        for rows, cols in ((side, side), (side, side + 1)):
            rng = random.Random(f"{seed}:{rows}x{cols}")
            kept, splits, hall_set = _layout(rows, cols, rng, extra_corridors, split_corridors, halls)
            base, slots = _capacity(rows, cols, kept, splits, hall_set)
            if base <= n_nodes <= base + len(slots):
                return _assemble(n_nodes, seed, rows, cols, rng, kept, splits, hall_set, slots, base, name)
            if base > n_nodes:
                # too big already (only for tiny requests): drop halls and splits
                rng = random.Random(f"{seed}:{rows}x{cols}:plain")
                kept, splits, hall_set = _layout(rows, cols, rng, extra_corridors, 0.0, 0.0)
                base, slots = _capacity(rows, cols, kept, splits, hall_set)
                if base <= n_nodes <= base + len(slots):
                    return _assemble(n_nodes, seed, rows, cols, rng, kept, splits, hall_set, slots, base, name)
        side += 1


def _assemble(n_nodes, seed, rows, cols, rng, kept, splits, hall_set, slots, base, name):
    nodes: dict[str, dict] = {}
    arcs: list[dict] = []

    def crowd():
        return {"costs": {"crowding": round(rng.uniform(0.5, 3.0), 1)}} if rng.random() < 0.2 else {}

    for r in range(rows):
        for c in range(cols):
            nodes[f"x{r}_{c}"] = {"type": "cross", "x": c * SPACING, "y": r * SPACING, "size": [2.0, 2.0]}
    for e in sorted(kept):
        parts = _corridor_nodes(e, e in splits)
        for nid, x, y, dx, dy in parts:
            nodes[nid] = {"type": "corridor", "x": x, "y": y, "size": [dx, dy]}
        (r0, c0), (r1, c1) = _ends(e)
        chain = [f"x{r0}_{c0}"] + [p[0] for p in parts] + [f"x{r1}_{c1}"]
        for u, v in zip(chain, chain[1:]):
            arcs.append({"from": u, "to": v, "type": "open", **crowd()})
    for r, c in sorted(hall_set):
        hid = f"hall{r}_{c}"
        nodes[hid] = {
            "type": "open_space",
            "x": c * SPACING + SPACING / 2,
            "y": r * SPACING + SPACING / 2,
            "size": [_INNER, _INNER],
        }
        for e in (("h", r, c), ("h", r + 1, c), ("v", r, c), ("v", r, c + 1)):
            if e in kept:
                for nid, *_ in _corridor_nodes(e, e in splits):
                    arcs.append({"from": nid, "to": hid, "type": "open", **crowd()})
    chosen = sorted(rng.sample(slots, n_nodes - base))
    chosen_set = set(chosen)
    n_objects = 0
    side = _INNER / 2
    for r, c, q in chosen:
        rid = f"r{r}_{c}_{q}"
        x = c * SPACING + _HALF + side / 2 + (side if q in (1, 3) else 0)
        y = r * SPACING + _HALF + side / 2 + (side if q in (2, 3) else 0)
        node = {"type": "room", "x": x, "y": y, "size": [side, side]}
        if rng.random() < 0.1:
            node["objects"] = [f"obj{n_objects}"]
            n_objects += 1
        nodes[rid] = node
        corridors = _room_corridors(r, c, q, kept, splits)
        doors = corridors if len(corridors) > 1 and rng.random() < 0.3 else [rng.choice(corridors)]
        for cid in doors:
            arcs.append({"from": cid, "to": rid, "type": "door", "width": rng.choice([0.9, 1.0, 1.2])})
    # doors between neighbouring rooms of a block: 0-1 and 2-3 share a vertical wall, 0-2 and 1-3 a horizontal one
    for r, c, q in chosen:
        for q2 in ((q + 1,) if q in (0, 2) else ()) + ((q + 2,) if q in (0, 1) else ()):
            if (r, c, q2) in chosen_set and rng.random() < 0.15:
                arcs.append({"from": f"r{r}_{c}_{q}", "to": f"r{r}_{c}_{q2}", "type": "door", "width": 0.9})
    return {"name": name or f"building_{n_nodes}_s{seed}", "nodes": nodes, "arcs": arcs}


def generate_building(n_nodes: int, *, seed: int = 0, name: str | None = None, **options) -> TopoMap:
    """A valid, connected multi-corridor building of exactly ``n_nodes`` nodes, the same for a seed.

    Parameters
    ----------
    n_nodes
        The number of nodes (at least :data:`MIN_NODES`), e.g. 100, 300, 1000, 10000.
    seed
        Any hashable seed; the same seed and options give the same map.
    options
        ``extra_corridors`` (probability of keeping a grid link beyond the spanning
        tree, default 0.5: rings), ``split_corridors`` (probability of splitting a
        corridor in two nodes, 0.25), ``halls`` (probability that a block is a hall,
        0.06).

    Raises
    ------
    ValueError
        On a node count below :data:`MIN_NODES` or a probability outside [0, 1].
    """
    data = building_dict(n_nodes, seed=seed, name=name, **options)
    return map_from_dict(data, source=f"<generated {data['name']}>")


def building_yaml(n_nodes: int, *, seed: int = 0, **options) -> str:
    """The map file (YAML, one line per node and per arc) of a generated building."""
    data = building_dict(n_nodes, seed=seed, **options)
    flow = lambda v: yaml.safe_dump(v, default_flow_style=True, width=10**6, sort_keys=False).strip()  # noqa: E731
    lines = [
        f"# A generated building: python -m planning.generate {n_nodes} --seed {seed}",
        f"name: {data['name']}",
        "nodes:",
    ]
    lines += [f"  {nid}: {flow(attrs)}" for nid, attrs in data["nodes"].items()]
    lines.append("arcs:")
    lines += [f"  - {flow(arc)}" for arc in data["arcs"]]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    """``python -m planning.generate N [--seed S] [-o FILE]``: write a generated building's map file."""
    ap = argparse.ArgumentParser(prog="python -m planning.generate", description="Write the map file of a generated building.")
    ap.add_argument("n_nodes", type=int, help=f"number of nodes (at least {MIN_NODES})")
    ap.add_argument("--seed", type=int, default=0, help="random seed (default 0); the same seed gives the same map")
    ap.add_argument("-o", "--output", help="file to write (default: standard output)")
    args = ap.parse_args(argv)
    try:
        text = building_yaml(args.n_nodes, seed=args.seed)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

"""The cost of a primitive call from Prolog that returns a path of 20 nodes, against the raw-ctypes floor.

Measured in one run, one engine, each goal called N times by a failure-driven
loop inside Prolog (so that the Python-to-Prolog query round trip is paid once,
not per call):

* ``floor``: a foreign predicate written directly against libswipl with ctypes
  (``PL_unify_list`` / ``PL_unify_atom`` on pre-made atom handles, arguments not
  even read), as the issue defines it; and the ``text floor``, the same with
  the technique the bridge uses (one ``PL_put_term_from_chars`` of the list's
  text, made once).
* ``bridge``: a primitive made by the engine's own machinery
  (:meth:`reasoner.bridge.engine.Engine.register`: read two atom arguments, call the Python
  function with the context, unify the returned 20-node list, error wrapper
  around it all) whose Python function returns a path computed beforehand.
  This is the bridge's overhead, the figure the goal (at most 2x the floor) is about.
* ``pyswip``: the same answer through pyswip's ``register_foreign`` and its generic
  conversion (``Variable.unify`` of a list of ``Atom``), for comparison.
* ``shortest_path``: the real primitive on a generated building, for a pair of
  nodes whose shortest path has 20 nodes, next to the planner called from
  Python directly (the difference is the bridge plus the log and counters).

Writes the ``bridge`` section of BENCHMARKS.md.
"""

from __future__ import annotations

import ctypes
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench._record import record  # noqa: E402

N_CALLS = 4000
REPEAT = 9
PATH_LEN = 20


def _pair_with_path(m, length):
    """A deterministic (a, b) whose shortest path has exactly ``length`` nodes."""
    from planning.planners import shortest_path

    nodes = sorted(m.graph.nodes)
    for a in nodes:
        for b in reversed(nodes):
            if a != b:
                p = shortest_path(m, a, b)
                if len(p) == length:
                    return a, b, p
    raise RuntimeError(f"no shortest path of {length} nodes in {m}")


def main() -> None:
    from pyswip import Atom, Prolog

    from planning.generate import generate_building
    from planning.planners import shortest_path
    from reasoner.bridge import terms as cv
    from reasoner.bridge.engine import Engine
    from reasoner.primitives.registry import foreign

    eng = Engine.instance()
    m = generate_building(300, seed=3)
    a, b, path = _pair_with_path(m, PATH_LEN)
    eng.set_context(map=m)

    # the floor: raw ctypes, atom handles made once
    handles = [cv.new_atom(n) for n in path]
    unify_list, unify_atom, unify_nil = cv.PL_unify_list, cv.PL_unify_atom, cv.PL_unify_nil
    new_ref, copy_ref = cv.PL_new_term_ref, cv.PL_copy_term_ref

    def floor(t0, arity, control):
        lst = copy_ref(t0 + 2)
        head = new_ref()
        for h in handles:
            if not unify_list(lst, head, lst) or not unify_atom(head, h):
                return 0
        return unify_nil(lst)

    keep = [cv.register_foreign("user", "bench_floor", 3, floor)]  # the callbacks must stay alive

    # the text floor: raw ctypes, the list's text made once, one PL_put_term_from_chars
    raw = ("[" + ",".join(cv.quote_atom(n) for n in path) + "]").encode()
    put_chars, unify = cv.PL_put_term_from_chars, cv.PL_unify

    def text_floor(t0, arity, control):
        tmp = new_ref()
        put_chars(tmp, cv.REP_UTF8, len(raw), raw)
        return unify(t0 + 2, tmp)

    keep.append(cv.register_foreign("user", "bench_text_floor", 3, text_floor))

    # the bridge: the engine's own registration, a constant path
    fixed = list(path)
    eng.register(foreign("bench_bridge", "+From:node, +To:node, -Path:path", lambda ctx, x, y: fixed))

    # pyswip's generic conversion
    atoms = [Atom(n) for n in path]

    def bench_pyswip(x, y, out):
        out.unify(atoms)
        return True

    Prolog.register_foreign(bench_pyswip, arity=3)

    # receiving a 20-node path: the bridge's reader, the cell-by-cell reader, pyswip's conversion
    eng.register(foreign("bench_recv", "+Path:path", lambda ctx, p: None))
    get_cells = cv.CVT_ATOM | cv.BUF_STACK | cv.REP_UTF8

    def recv_cells(t0, arity, control):
        return 1 if [cv._chars(h, get_cells) for h in cv.walk_list(t0, "list(atom)")] else 0

    keep.append(cv.register_foreign("user", "bench_recv_cells", 1, recv_cells))

    def bench_recv_pyswip(p):
        return [a.value for a in p] is not None

    Prolog.register_foreign(bench_recv_pyswip, arity=1)
    plist = "[" + ",".join(path) + "]"

    check = eng.query_once(f"bench_floor({a}, {b}, P1), bench_bridge({a}, {b}, P2), bench_pyswip({a}, {b}, P3),"
                           f" shortest_path({a}, {b}, P4), bench_text_floor({a}, {b}, P5)")
    assert check["P1"] == check["P2"] == check["P3"] == check["P4"] == check["P5"] == path, check

    goals = {
        "empty": "true",
        "floor": f"bench_floor({a}, {b}, _)",
        "text_floor": f"bench_text_floor({a}, {b}, _)",
        "bridge": f"bench_bridge({a}, {b}, _)",
        "pyswip": f"bench_pyswip({a}, {b}, _)",
        "shortest_path": f"shortest_path({a}, {b}, _)",
        "recv_empty": f"L = {plist}",
        "recv": f"L = {plist}, bench_recv(L)",
        "recv_cells": f"L = {plist}, bench_recv_cells(L)",
        "recv_pyswip": f"L = {plist}, bench_recv_pyswip(L)",
    }
    n_planner = N_CALLS // 10
    times = {k: [] for k in list(goals) + ["python_sp"]}
    for _ in range(REPEAT):  # interleaved rounds: drift on a shared machine hits every row alike
        for name, goal in goals.items():
            n = n_planner if name == "shortest_path" else N_CALLS
            eng.set_context(map=m)  # fresh counters (the planner primitive records every path)
            text = f"( between(1, {n}, _), {goal}, fail ; true )"
            t0 = time.perf_counter()
            eng.query_once(text)
            times[name].append((time.perf_counter() - t0) / n)
        t0 = time.perf_counter()
        for _ in range(n_planner):
            shortest_path(m, a, b)
        times["python_sp"].append((time.perf_counter() - t0) / n_planner)
    med = {k: statistics.median(v) for k, v in times.items()}
    rows = {k: med[k] - med["empty"] for k in goals if k != "empty" and not k.startswith("recv")}
    rows.update({k: med[k] - med["recv_empty"] for k in goals if k.startswith("recv") and k != "recv_empty"})
    python_sp = med["python_sp"]
    us = {k: v * 1e6 for k, v in rows.items()}
    ratio = us["bridge"] / us["floor"]
    body = f"""
A primitive returning a path of {PATH_LEN} nodes, called {N_CALLS} times ({n_planner} for the planner rows) by a
failure-driven loop inside Prolog (the empty loop's time subtracted); median of {REPEAT} interleaved rounds; same
run, same engine.

| call | µs per call | vs floor |
|---|---:|---:|
| floor: raw ctypes `PL_unify_list`/`PL_unify_atom` on pre-made atoms | {us['floor']:.2f} | 1.00x |
| text floor: raw ctypes, one `PL_put_term_from_chars` of the list's pre-made text + `PL_unify` | {us['text_floor']:.2f} | {us['text_floor'] / us['floor']:.2f}x |
| bridge: the engine's callback (read 2 atoms, call Python, unify the 20-atom list, error wrapper) | {us['bridge']:.2f} | {ratio:.2f}x |
| pyswip `register_foreign` + `Variable.unify` of 20 `Atom`s | {us['pyswip']:.2f} | {us['pyswip'] / us['floor']:.2f}x |
| `shortest_path/3` on a generated 300-node building ({a} -> {b}) | {us['shortest_path']:.2f} | {us['shortest_path'] / us['floor']:.2f}x |
| `planning.planners.shortest_path` called from Python, same pair | {python_sp * 1e6:.2f} | |

Receiving a path of {PATH_LEN} nodes (an input argument, e.g. `start_navigation(+Path)`):

| call | µs per call |
|---|---:|
| bridge reader: the list's `writeq` text in one call, split in Python (plain atoms) | {us['recv']:.2f} |
| cell by cell: `PL_get_list` + `PL_get_nchars` per element | {us['recv_cells']:.2f} |
| pyswip `register_foreign` (generic `getTerm`) | {us['recv_pyswip']:.2f} |

Bridge / floor: **{ratio:.2f}x** (goal: at most 2x). The bridge beats the issue's floor because it does not
unify cell by cell: each ctypes call costs about as much as parsing a short atom, so it writes the
list's text (atoms quoted once, cached) and parses it in one call; against the floor of that technique (text
made once, no Python function, no argument reading) it costs {us['bridge'] / us['text_floor']:.2f}x. `shortest_path/3` minus the Python planner
alone: {us['shortest_path'] - python_sp * 1e6:.2f} µs (the bridge, the log line and the counters).
"""
    print(body)
    record("bridge", body)


if __name__ == "__main__":
    t0 = time.perf_counter()
    main()
    print(f"bench/bridge.py took {time.perf_counter() - t0:.1f} s")

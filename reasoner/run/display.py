"""Display of a tactic execution trace: pure functions over its records, like py_trees' display module.

A trace is a list of :class:`TraceNode` in start order (what
:func:`reasoner.run.strategy.read_trace` reads from the engine). Nothing here talks
to Prolog or changes a trace: :func:`text_tree` renders it as an indented tree,
one line per tactic application with its outcome, reason and times;
:func:`dot` as a Graphviz digraph; :func:`to_dicts` as plain dicts for JSON.

Node outcomes:

``success``  the tactic succeeded (its arguments are shown with their bindings);
``failure``  the tactic failed; ``reason`` is its failure reason;
``error``    an exception went through it (a program error, or a limit of the run);
``running``  it had not finished when the trace was read.

>>> t = [TraceNode(1, 0, "then", "", "failure", "no_path(a, b)", 0.0, 2.0, 0.0, 0.001),
...      TraceNode(2, 1, "query_position", "a", "success", "", 0.0, 0.0, 0.0, 0.0),
...      TraceNode(3, 1, "tactic_fail", "no_path(a, b)", "failure", "no_path(a, b)", 0.0, 2.0, 0.0, 0.0)]
>>> print(text_tree(t, times=False))
then: failure (no_path(a, b))
├── query_position(a): success
└── tactic_fail(no_path(a, b)): failure (no_path(a, b))
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Iterable, Mapping, Sequence

__all__ = [
    "NODE_OUTCOMES",
    "TraceNode",
    "nodes_from_rows",
    "children",
    "roots",
    "elided_text",
    "text_tree",
    "dot",
    "to_dicts",
]

#: the outcomes of a trace node (see the module doc)
NODE_OUTCOMES = ("success", "failure", "error", "running")

# Prolog control constructs and operators shown as the goal itself, not name(args)
_OPERATOR_NAMES = {",", ";", "->", "*->", "\\+", "=", "==", "\\=", "\\==", "is", "<", ">", "=<", ">=",
                   "=:=", "=\\=", "@<", "@>", "@=<", "@>=", "=.."}


@dataclass(frozen=True)
class TraceNode:
    """One tactic application.

    ``parent`` is 0 for a root; ``args`` is the text of the goal's arguments
    (shortened); ``reason`` the failure reason or error, as text (empty on
    success); times are simulated seconds and wall-clock seconds (epoch).
    """

    id: int
    parent: int
    name: str
    args: str
    outcome: str
    reason: str
    sim_start: float
    sim_end: float
    wall_start: float
    wall_end: float

    def __post_init__(self):
        if self.outcome not in NODE_OUTCOMES:
            raise ValueError(f"unknown trace outcome {self.outcome!r} for node {self.id} "
                             f"(known: {', '.join(NODE_OUTCOMES)})")

    @property
    def label(self) -> str:
        """The tactic as a person would write it: ``shortest_path(a, b, [a, b])``, ``then``."""
        if not self.args:
            return self.name
        if self.name in _OPERATOR_NAMES:
            parts = self.args.split(", ", 1)
            if self.name in {",", ";", "->", "*->"} or len(parts) != 2:
                return f"({self.args})" if self.name == "," else f"{self.name}({self.args})"
            return f"{parts[0]} {self.name} {parts[1]}"
        return f"{self.name}({self.args})"

    @property
    def wall_ms(self) -> float:
        """Wall-clock duration in milliseconds."""
        return (self.wall_end - self.wall_start) * 1000.0


_ROW_KEYS = ("Id", "Parent", "Name", "Args", "Outcome", "Reason", "S0", "S1", "W0", "W1")


def nodes_from_rows(rows: Iterable[Mapping | Sequence]) -> list[TraceNode]:
    """TraceNodes from the engine's answers for ``tactic_trace:trace_record(Id, Parent, Name, Args, Outcome, Reason, S0, S1, W0, W1)``.

    Each row is a mapping of those variable names, or a sequence of the ten values in that order.
    """
    out = []
    for r in rows:
        v = [r[k] for k in _ROW_KEYS] if isinstance(r, Mapping) else list(r)
        out.append(TraceNode(int(v[0]), int(v[1]), str(v[2]), str(v[3] or ""), str(v[4]), str(v[5] or ""),
                             float(v[6]), float(v[7]), float(v[8]), float(v[9])))
    return out


def children(trace: Sequence[TraceNode]) -> dict[int, list[TraceNode]]:
    """Parent id -> its child nodes, in start order (0 -> the roots)."""
    kids: dict[int, list[TraceNode]] = {}
    for n in trace:
        kids.setdefault(n.parent, []).append(n)
    return kids


def roots(trace: Sequence[TraceNode]) -> list[TraceNode]:
    """The nodes whose parent is not in the trace (normally the one entry tactic)."""
    ids = {n.id for n in trace}
    return [n for n in trace if n.parent not in ids]


def elided_text(count: int) -> str:
    """The line that stands for ``count`` tactic applications the trace did not keep.

    >>> elided_text(99987000)
    '... 99,987,000 tactic applications elided ...'
    """
    return f"... {count:,} tactic application{'' if count == 1 else 's'} elided ..."


def _line(n: TraceNode, times: bool) -> str:
    text = f"{n.label}: {n.outcome}"
    if n.reason and n.outcome != "success":
        text += f" ({n.reason})"
    if times:
        text += f"  [sim {n.sim_start:.1f}-{n.sim_end:.1f} s, wall {n.wall_ms:.1f} ms]"
    return text


#: levels deeper than this are drawn at this indentation, their depth written out
MAX_INDENT = 40


def text_tree(trace: Sequence[TraceNode], *, times: bool = True, max_depth: int | None = None) -> str:
    """The trace as an indented tree, one line per node: ``label: outcome (reason)  [sim a-b s, wall c ms]``.

    Node ids are given in start order, so a gap in the ids is a run of tactic
    applications the trace did not keep (see ``trace_bounds/3`` in
    ``reasoner/prolog/trace.pl``): a line ``... N tactic applications elided ...``
    stands for them, before the next node kept. Nodes deeper than
    :data:`MAX_INDENT` levels are drawn at that indentation, with
    ``[depth N]`` before them. No recursion: any depth and length will do.

    Parameters
    ----------
    trace : sequence of TraceNode
    times : bool
        Show simulated and wall-clock times.
    max_depth : int, optional
        Do not show nodes deeper than this (roots are depth 0); a hidden
        subtree is summarised as ``... (N more)``.
    """
    if not trace:
        return "(empty trace)"
    kids = children(trace)
    size, last_id = _subtrees(trace, kids)
    lines: list[str] = []
    prev = None
    # (node, prefix, last among its siblings, depth, a root)
    todo = [(r, "", True, 0, True) for r in reversed(roots(trace))]
    while todo:
        n, prefix, last, depth, top = todo.pop()
        if prev is not None and n.id - prev > 1:
            lines.append(prefix + ("" if top else "├── ") + elided_text(n.id - prev - 1))
        prev = n.id
        branch = "" if top else ("└── " if last else "├── ")
        deep = f"[depth {depth}] " if depth > MAX_INDENT else ""
        lines.append(prefix + branch + deep + _line(n, times))
        sub = kids.get(n.id, [])
        if top or depth >= MAX_INDENT:
            child_prefix = prefix
        else:
            child_prefix = prefix + ("    " if last else "│   ")
        if max_depth is not None and depth >= max_depth and sub:
            lines.append(child_prefix + f"└── ... ({size[n.id] - 1} more)")
            prev = last_id[n.id]
            continue
        for i in range(len(sub) - 1, -1, -1):
            todo.append((sub[i], child_prefix, i == len(sub) - 1, depth + 1, False))
    return "\n".join(lines)


def _subtrees(trace: Sequence[TraceNode], kids: dict[int, list[TraceNode]]) -> tuple[dict[int, int], dict[int, int]]:
    """Node id -> the number of nodes of its subtree, and -> the largest id in it (no recursion)."""
    order: list[TraceNode] = []
    todo = list(reversed(roots(trace)))
    while todo:
        n = todo.pop()
        order.append(n)
        todo.extend(reversed(kids.get(n.id, [])))
    size = {n.id: 1 for n in order}
    last_id = {n.id: n.id for n in order}
    for n in reversed(order):
        if n.parent in size:
            size[n.parent] += size[n.id]
            last_id[n.parent] = max(last_id[n.parent], last_id[n.id])
    return size, last_id


_COLOURS = {"success": "#c8e6c9", "failure": "#ffcdd2", "error": "#ef9a9a", "running": "#e0e0e0"}


def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def dot(trace: Sequence[TraceNode], *, name: str = "trace") -> str:
    """The trace as a Graphviz digraph: one box per node (label, outcome, reason, sim times), coloured by outcome.

    A gap in the ids (tactic applications the trace did not keep) is a
    dashed edge to a plain-text node ``... N tactic applications elided ...``
    under the parent of the next node kept.

    >>> print(dot([TraceNode(1, 0, "try", "", "success", "", 0.0, 1.5, 0.0, 0.0)]))
    digraph trace {
      node [shape=box, style="rounded,filled", fontname="Helvetica"];
      n1 [label="try\\nsuccess\\nsim 0.0-1.5 s", fillcolor="#c8e6c9"];
    }
    """
    ids = {n.id for n in trace}
    out = [f"digraph {name} {{", '  node [shape=box, style="rounded,filled", fontname="Helvetica"];']
    for n in trace:
        parts = [n.label, n.outcome]
        if n.reason and n.outcome != "success":
            parts.append(n.reason)
        parts.append(f"sim {n.sim_start:.1f}-{n.sim_end:.1f} s")
        label = "\\n".join(_dot_escape(p) for p in parts)
        out.append(f'  n{n.id} [label="{label}", fillcolor="{_COLOURS[n.outcome]}"];')
    prev = None
    for n in sorted(trace, key=lambda n: n.id):
        if prev is not None and n.id - prev > 1:
            out.append(f'  e{n.id} [label="{elided_text(n.id - prev - 1)}", shape=plaintext, style=""];')
            if n.parent in ids:
                out.append(f"  n{n.parent} -> e{n.id} [style=dashed];")
        prev = n.id
    for n in trace:
        if n.parent in ids:
            out.append(f"  n{n.parent} -> n{n.id};")
    out.append("}")
    return "\n".join(out)


def to_dicts(trace: Sequence[TraceNode]) -> list[dict]:
    """The trace as a list of plain dicts (for JSON)."""
    return [asdict(n) for n in trace]

"""Display of a tactic execution trace: pure functions over its records, like py_trees' display module.

A trace is a list of :class:`TraceNode` in start order (what
:func:`reasoner.strategy.read_trace` reads from the engine). Nothing here talks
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
    """TraceNodes from the engine's answers for ``tactics:trace_record(Id, Parent, Name, Args, Outcome, Reason, S0, S1, W0, W1)``.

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


def _line(n: TraceNode, times: bool) -> str:
    text = f"{n.label}: {n.outcome}"
    if n.reason and n.outcome != "success":
        text += f" ({n.reason})"
    if times:
        text += f"  [sim {n.sim_start:.1f}-{n.sim_end:.1f} s, wall {n.wall_ms:.1f} ms]"
    return text


def text_tree(trace: Sequence[TraceNode], *, times: bool = True, max_depth: int | None = None) -> str:
    """The trace as an indented tree, one line per node: ``label: outcome (reason)  [sim a-b s, wall c ms]``.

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
    lines: list[str] = []

    def count(n: TraceNode) -> int:
        return sum(1 + count(c) for c in kids.get(n.id, []))

    def walk(n: TraceNode, prefix: str, last: bool, depth: int, top: bool) -> None:
        branch = "" if top else ("└── " if last else "├── ")
        lines.append(prefix + branch + _line(n, times))
        sub = kids.get(n.id, [])
        child_prefix = prefix if top else prefix + ("    " if last else "│   ")
        if max_depth is not None and depth >= max_depth and sub:
            lines.append(child_prefix + f"└── ... ({count(n)} more)")
            return
        for i, c in enumerate(sub):
            walk(c, child_prefix, i == len(sub) - 1, depth + 1, False)

    for r in roots(trace):
        walk(r, "", True, 0, True)
    return "\n".join(lines)


_COLOURS = {"success": "#c8e6c9", "failure": "#ffcdd2", "error": "#ef9a9a", "running": "#e0e0e0"}


def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def dot(trace: Sequence[TraceNode], *, name: str = "trace") -> str:
    """The trace as a Graphviz digraph: one box per node (label, outcome, reason, sim times), coloured by outcome.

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
    for n in trace:
        if n.parent in ids:
            out.append(f"  n{n.parent} -> n{n.id};")
    out.append("}")
    return "\n".join(out)


def to_dicts(trace: Sequence[TraceNode]) -> list[dict]:
    """The trace as a list of plain dicts (for JSON)."""
    return [asdict(n) for n in trace]

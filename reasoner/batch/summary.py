"""Summary statistics of a batch, as a table (``summary.md``), plots (``summary.png``) and a page (``index.html``).

Runs are grouped per strategy, and per scenario family and strategy (a run made
from a plain scenario file counts as its own family, named after the scenario).
For each group:

- the success rate with its 95% Wilson score interval (:func:`wilson_interval`),
  which stays inside [0, 1] and is sensible for small samples and for rates of
  0 or 1, where the normal approximation is not;
- the median and mean simulated time, distance driven, replans and
  navigations, **over the successful runs** (a run that failed early would
  otherwise look fast);
- the outcome counts (success, failure, timeout, error) and the navigation
  failures by kind, over every run (a run's ``failures`` list).

The runs that did not succeed are counted by their reason's functor and arity
(:func:`reason_group`, from the structured ``reason_term`` of the result, so
that runs whose reasons differ only in their arguments, a time stamp or a
node, count together), with the whole text of one of them as an example.

A learning batch (``tacnav batch --learn``: rows with a ``learn_index``) adds
a **learning curve** per strategy (:func:`learning_curves`): after each run of
the strategy's sequence, over the last :data:`LEARNING_WINDOW` runs (fewer at
the start), the success rate with its Wilson interval and the median simulated
time of the successful runs with its distribution-free 95% interval
(:func:`median_interval`).

The runs that a cap of their process ended (:mod:`reasoner.batch.caps`: reason
``memory_limit(...)`` or ``cpu_limit(...)``, outcome ``error``) are counted apart
among the errors: "killed by the memory cap", "killed by the CPU cap".

``index.html`` (:func:`write_index`) is the summary and every run, with its
outcome, reason and a link to its ``run.html`` where the run's pictures were
made (``tacnav batch --pictures``: ``runs/RUN_ID/``; ``tacnav replay``:
``replay/RUN_ID/``), sortable and filterable by strategy, outcome and reason.

Examples
--------
>>> lo, hi = wilson_interval(8, 10)
>>> round(lo, 4), round(hi, 4)
(0.4902, 0.9433)
>>> rows = [{"strategy": "strategies/a.pl", "scenario": "s", "outcome": "success", "sim_time": 10.0,
...          "distance": 5.0, "replans": 0, "navigations": 1, "failures": []},
...         {"strategy": "strategies/a.pl", "scenario": "s", "outcome": "failure", "sim_time": 3.0,
...          "distance": 1.0, "replans": 1, "navigations": 2, "failures": [{"kind": "obstacle"}]}]
>>> g = summarize(rows)[0]
>>> g.label, g.runs, g.successes, g.sim_time.median, dict(g.failure_kinds)
('a', 2, 1, 10.0, {'obstacle': 1})
"""

from __future__ import annotations

import math
import re
import statistics
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

from reasoner.run import viewer

from .caps import cap_kind
from .store import natural_key

__all__ = [
    "OUTCOMES",
    "Z95",
    "CAP_KILLED",
    "cap_counts",
    "wilson_interval",
    "Stat",
    "GroupStats",
    "strategy_label",
    "family_of",
    "summarize",
    "summary_markdown",
    "summary_png",
    "reason_kind",
    "reason_group",
    "write_summary",
    "LEARNING_WINDOW",
    "CurvePoint",
    "median_interval",
    "learning_curves",
    "index_runs",
    "write_index",
    "RUN_PAGE_DIRS",
]

#: Where a batch directory holds the runs' files (and so their run.html), in the order looked at.
RUN_PAGE_DIRS = ("runs", "replay")

#: The outcomes of a run, in display order.
OUTCOMES = ("success", "failure", "timeout", "error")
#: The standard normal quantile for a two-sided 95% interval.
Z95 = 1.959963984540054
#: How the summary names the runs a cap ended (see :func:`reasoner.batch.caps.cap_kind`).
CAP_KILLED = {"memory": "killed by the memory cap", "cpu": "killed by the CPU cap"}


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval for a binomial proportion.

    Parameters
    ----------
    successes, n : int
        ``0 <= successes <= n``; for ``n == 0`` the interval is ``(0.0, 1.0)``.
    z : float
        The normal quantile (default: 95% two-sided).

    Returns
    -------
    (low, high) : tuple of float

    Examples
    --------
    >>> [round(v, 4) for v in wilson_interval(0, 10)]
    [0.0, 0.2775]
    >>> [round(v, 4) for v in wilson_interval(5, 10)]
    [0.2366, 0.7634]
    """
    if n < 0 or successes < 0 or successes > n:
        raise ValueError(f"wilson_interval needs 0 <= successes <= n, not successes={successes}, n={n}")
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    z2 = z * z
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = (z / denom) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    lo = 0.0 if successes == 0 else max(0.0, centre - half)  # exact ends, free of rounding
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


@dataclass(frozen=True)
class Stat:
    """Median, mean, quartiles and count of one quantity (None when there is no value)."""

    n: int
    median: float | None
    mean: float | None
    q1: float | None
    q3: float | None

    @classmethod
    def of(cls, values: Iterable) -> "Stat":
        vals = sorted(float(v) for v in values if v is not None)
        if not vals:
            return cls(0, None, None, None, None)
        if len(vals) == 1:
            q1 = q3 = vals[0]
        else:
            q1, _, q3 = statistics.quantiles(vals, n=4, method="inclusive")
        return cls(len(vals), statistics.median(vals), statistics.fmean(vals), q1, q3)

    def text(self, digits: int = 1) -> str:
        """``median / mean``, or ``-`` when there is no value."""
        if self.n == 0:
            return "-"
        return f"{self.median:.{digits}f} / {self.mean:.{digits}f}"


@dataclass
class GroupStats:
    """The statistics of one group of runs (see the module docstring)."""

    strategy: str
    family: str | None
    runs: int
    outcomes: Counter
    sim_time: Stat
    distance: Stat
    replans: Stat
    navigations: Stat
    failure_kinds: Counter = field(default_factory=Counter)

    @property
    def label(self) -> str:
        return strategy_label(self.strategy)

    @property
    def successes(self) -> int:
        return self.outcomes.get("success", 0)

    @property
    def success_rate(self) -> float:
        return self.successes / self.runs if self.runs else 0.0

    @property
    def ci(self) -> tuple[float, float]:
        return wilson_interval(self.successes, self.runs)


#: The runs a point of a learning curve is computed over (the last ones of the sequence up to it).
LEARNING_WINDOW = 10


def median_interval(values: Sequence[float], level: float = 0.95) -> tuple[float, float] | None:
    """A distribution-free interval for the median: the order statistics ``x(j)`` and ``x(n+1-j)``, with
    ``j`` the largest rank such that ``P(Bin(n, 1/2) < j) <= (1 - level) / 2`` (exact binomial); with
    fewer than 6 values no such rank exists and the interval is the sample's range (less than 95%).

    >>> median_interval([5.0, 1.0, 3.0])
    (1.0, 5.0)
    >>> median_interval([float(v) for v in range(1, 101)])
    (40.0, 61.0)
    >>> median_interval([]) is None
    True
    """
    vals = sorted(float(v) for v in values)
    n = len(vals)
    if not n:
        return None
    tail = (1 - level) / 2
    j, below = 0, 0.0  # below = P(X < j + 1) as j grows
    while j < n // 2:
        below += math.comb(n, j) / 2**n
        if below > tail:
            break
        j += 1
    j = max(1, j)
    return vals[j - 1], vals[n - j]


@dataclass(frozen=True)
class CurvePoint:
    """One point of a learning curve: after run ``index`` (0 first), over the runs ``start``..``index``."""

    index: int
    start: int
    runs: int
    successes: int
    ci: tuple
    median_time: float | None
    time_ci: tuple | None

    @property
    def success_rate(self) -> float:
        return self.successes / self.runs if self.runs else 0.0


def learning_curves(rows: Iterable[dict], window: int = LEARNING_WINDOW) -> dict[str, list[CurvePoint]]:
    """Per strategy label, the learning curve of its sequence (rows with a ``learn_index``), in order.

    >>> rows = [{"strategy": "a.pl", "learn_index": i, "outcome": o, "sim_time": t}
    ...         for i, (o, t) in enumerate([("failure", 9.0), ("success", 8.0), ("success", 6.0)])]
    >>> [(p.index, p.runs, p.successes, p.median_time) for p in learning_curves(rows, window=2)["a"]]
    [(0, 1, 0, None), (1, 2, 1, 8.0), (2, 2, 2, 7.0)]
    """
    seqs: dict[str, list[dict]] = {}
    for r in rows:
        if r.get("learn_index") is not None:
            seqs.setdefault(strategy_label(r.get("strategy")), []).append(r)
    out = {}
    for label, rs in sorted(seqs.items()):
        rs.sort(key=lambda r: int(r["learn_index"]))
        points = []
        for i in range(len(rs)):
            win = rs[max(0, i - window + 1): i + 1]
            ok = sorted(float(r["sim_time"]) for r in win if r.get("outcome") == "success"
                        and r.get("sim_time") is not None)
            k = sum(1 for r in win if r.get("outcome") == "success")
            points.append(CurvePoint(int(rs[i]["learn_index"]), int(win[0]["learn_index"]), len(win), k,
                                     wilson_interval(k, len(win)), statistics.median(ok) if ok else None,
                                     median_interval(ok)))
        out[label] = points
    return out


def _curve_lines(rows) -> list[str]:
    curves = learning_curves(rows)
    if not curves:
        return []
    lines = ["", "## Learning curve", "",
             f"Each strategy's runs in the order they were made, each starting from the experience of the ones "
             f"before. After each run, over the last {LEARNING_WINDOW} runs (fewer at the start): the success "
             "rate with its 95% Wilson interval, and the median simulated time of the successful runs with its "
             "95% distribution-free interval.", ""]
    for label, points in curves.items():
        lines += [f"### {label}", "", "| after run | window | success | 95% CI | median sim time s | 95% CI |",
                  "|---|---|---|---|---|---|"]
        for p in points:
            lo, hi = p.ci
            t = "-" if p.median_time is None else f"{p.median_time:.1f}"
            tci = "-" if p.time_ci is None else f"{p.time_ci[0]:.1f}-{p.time_ci[1]:.1f}"
            lines.append(f"| {p.index} | {p.start}-{p.index} | {p.successes}/{p.runs} ({_pct(p.success_rate)}) "
                         f"| {_pct(lo)}-{_pct(hi)} | {t} | {tci} |")
        lines.append("")
    return lines[:-1]


def strategy_label(strategy) -> str:
    """The name a strategy is shown under: its file's stem (``strategies/reactive.pl`` -> ``reactive``)."""
    return Path(str(strategy or "?")).stem


def family_of(row: dict) -> str:
    """The family a run belongs to: its ``family`` column, or its scenario's name."""
    return row.get("family") or row.get("scenario") or "?"


def _group(rows: Sequence[dict], strategy: str, family: str | None) -> GroupStats:
    ok = [r for r in rows if r.get("outcome") == "success"]
    kinds = Counter()
    for r in rows:
        for f in r.get("failures") or []:
            kinds[f.get("kind", "?") if isinstance(f, dict) else str(f)] += 1
    return GroupStats(
        strategy=strategy,
        family=family,
        runs=len(rows),
        outcomes=Counter(r.get("outcome") or "error" for r in rows),
        sim_time=Stat.of(r.get("sim_time") for r in ok),
        distance=Stat.of(r.get("distance") for r in ok),
        replans=Stat.of(r.get("replans") for r in ok),
        navigations=Stat.of(r.get("navigations") for r in ok),
        failure_kinds=kinds,
    )


def summarize(rows: Iterable[dict], *, by_family: bool = False) -> list[GroupStats]:
    """Group the runs per strategy (or per family and strategy) and compute their statistics.

    Groups come sorted by (family, strategy label).
    """
    groups: dict[tuple, list] = {}
    for r in rows:
        key = (family_of(r) if by_family else None, strategy_label(r.get("strategy")), str(r.get("strategy")))
        groups.setdefault(key, []).append(r)
    return [_group(rs, strategy=key[2], family=key[0]) for key, rs in sorted(groups.items())]


_ARGS = re.compile(r"\((?:[a-z0-9_.]+(?:,\s*[a-z0-9_.]+)*)\)")


def reason_kind(reason: str | None) -> str:
    """A run's reason without its atomic arguments, so that like reasons count together.

    >>> reason_kind("navigation(failure, emergency_stop(east_n, x_ne))"), reason_kind("gave_up(6)")
    ('navigation(failure, emergency_stop)', 'gave_up')
    >>> reason_kind("memory_limit(2.0 GB)"), reason_kind("cpu_limit(30 s)")
    ('killed by the memory cap', 'killed by the CPU cap')
    """
    text = (reason or "").strip().splitlines()[0] if reason and reason.strip() else "-"
    if text.startswith("killed after"):
        return "killed (hard timeout)"
    cap = cap_kind(text)
    if cap is not None:
        return CAP_KILLED[cap]
    return _ARGS.sub("", text)[:80]  # one pass: only the innermost argument lists go


#: the reasons whose first argument says more than their functor: grouped by that argument's functor too
_WRAPPERS = ("error", "tacnav_timeout", "tacnav_cap")


def reason_group(row: dict) -> str:
    """The group a run's reason counts in: its functor/arity (``no_path/2``), from ``reason_term``;
    for an error or a limit, with the functor/arity of what it wraps (``error(existence_error/2)``).
    A row without ``reason_term`` (a store of an earlier version, a killed run) falls back on
    :func:`reason_kind` of its text; the caps' kills are named as such.

    >>> reason_group({"reason_term": {"functor": "no_path", "args": ["a", "b"]}, "reason": "no_path(a,b)"})
    'no_path/2'
    >>> reason_group({"reason_term": {"functor": "error", "args": [
    ...     {"functor": "existence_error", "args": ["node", "x"]}, "_"]}, "reason": "Unknown node x"})
    'error(existence_error/2)'
    >>> reason_group({"reason": "gave_up(6)"})
    'gave_up'
    """
    text = row.get("reason") or ""
    term = row.get("reason_term")
    cap = cap_kind(text.strip()) if text.strip() else None
    if cap is not None:
        return CAP_KILLED[cap]
    if not isinstance(term, dict) or "functor" not in term:
        return reason_kind(text)
    args = term.get("args") or []
    key = f"{term['functor']}/{len(args)}"
    if term["functor"] in _WRAPPERS and args and isinstance(args[0], dict) and "functor" in args[0]:
        inner = args[0]
        key = f"{term['functor']}({inner['functor']}/{len(inner.get('args') or [])})"
    return key


def _example(text: str, limit: int = 160) -> str:
    one = " ".join((text or "-").split())
    one = one if len(one) <= limit else one[: limit - 3] + "..."
    return one.replace("|", "\\|").replace("`", "'")


def _reasons(rows) -> list[str]:
    by: dict[tuple[str, str], list] = {}
    for r in rows:
        if r.get("outcome") != "success":
            by.setdefault((strategy_label(r.get("strategy")), reason_group(r)), []).append(r)
    if not by:
        return []
    lines = ["", "## Why runs did not succeed", "",
             "Reasons counted by functor/arity; the example is the whole reason of the first such run.", "",
             "| strategy | reason | runs | example |", "|---|---|---|---|"]
    order = sorted(by, key=lambda k: (k[0], -len(by[k]), k[1]))
    for label, group in order:
        rs = by[(label, group)]
        lines.append(f"| {label} | `{group}` | {len(rs)} | {_example(rs[0].get('reason'))} |")
    return lines


def cap_counts(rows: Iterable[dict]) -> Counter:
    """How many of the runs that ended in ``error`` a cap ended: ``{"memory": n, "cpu": m}``.

    >>> dict(cap_counts([{"outcome": "error", "reason": "memory_limit(2.0 GB)"}, {"outcome": "success"}]))
    {'memory': 1}
    """
    return Counter(k for r in rows if r.get("outcome") == "error" and (k := cap_kind(r.get("reason"))))


def _caps_text(rows) -> str:
    counts = cap_counts(rows)
    if not counts:
        return ""
    parts = [f"{counts[k]} {CAP_KILLED[k]}" for k in ("memory", "cpu") if counts.get(k)]
    return f" (of the errors: {', '.join(parts)})"


def _pct(x: float) -> str:
    return f"{100 * x:.0f}%"


def _kinds(c: Counter) -> str:
    return ", ".join(f"{k} {n}" for k, n in sorted(c.items())) or "-"


def _table(groups: list[GroupStats], with_family: bool) -> list[str]:
    head = (["family"] if with_family else []) + [
        "strategy", "runs", "success", "95% CI", "sim time s", "distance m", "replans",
        "navigations", "failure / timeout / error", "navigation failures by kind",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for g in groups:
        lo, hi = g.ci
        o = g.outcomes
        cells = ([g.family] if with_family else []) + [
            g.label, str(g.runs), f"{g.successes} ({_pct(g.success_rate)})", f"{_pct(lo)}-{_pct(hi)}",
            g.sim_time.text(), g.distance.text(), g.replans.text(), g.navigations.text(),
            f"{o.get('failure', 0)} / {o.get('timeout', 0)} / {o.get('error', 0)}", _kinds(g.failure_kinds),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _n(k: int, one: str, many: str, *, count: bool = True) -> str:
    word = one if k == 1 else many
    return f"{k} {word}" if count else word


def _seed_text(seeds: list[int]) -> str:
    if not seeds:
        return "-"
    parts, start, prev = [], seeds[0], seeds[0]
    for s in seeds[1:] + [None]:
        if s is not None and s == prev + 1:
            prev = s
            continue
        parts.append(f"{start}" if start == prev else f"{start}-{prev}")
        if s is not None:
            start = prev = s
    return ", ".join(parts)


def summary_markdown(rows: Sequence[dict], *, title: str = "Batch summary", undone: int = 0,
                     unreadable: str = "") -> str:
    """The summary of ``rows`` as Markdown: the per-strategy table, then per family and strategy.

    ``undone`` runs of the batch have no row (left undone by the infrastructure, or not
    reached): the summary says so, and that the same batch command makes them.
    ``unreadable`` is a note on rows of the store that could not be read.
    """
    rows = list(rows)
    outcomes = Counter(r.get("outcome") for r in rows)
    families = sorted({family_of(r) for r in rows})
    strategies = sorted({strategy_label(r.get("strategy")) for r in rows})
    seeds = sorted({int(r["seed"]) for r in rows if r.get("seed") is not None})
    lines = [
        f"# {title}",
        "",
        f"{len(rows)} runs: {_n(len(families), 'scenario family', 'scenario families')} "
        f"({', '.join(families) or '-'}) x {_n(len(strategies), 'strategy', 'strategies')} "
        f"({', '.join(strategies) or '-'}), {_n(len(seeds), 'seed', 'seeds', count=False)} {_seed_text(seeds)}. "
        "Outcomes: " + ", ".join(f"{o} {outcomes.get(o, 0)}" for o in OUTCOMES) + _caps_text(rows) + ".",
        "",
        *_undone_note(undone),
        *([f"**Note:** {unreadable}; they are not counted here.", ""] if unreadable else []),
        *_versions_note(rows),
        "Success rate with its 95% Wilson score interval. Simulated time, distance, replans and "
        "navigations are median / mean over the successful runs; navigation failures by kind are "
        "counted over every run.",
        "",
        "## Per strategy",
        "",
        *_table(summarize(rows), with_family=False),
    ]
    if len(families) > 1:
        lines += ["", "## Per scenario family and strategy", "", *_table(summarize(rows, by_family=True), True)]
    lines += _curve_lines(rows)
    lines += _reasons(rows)
    return "\n".join(lines) + "\n"


def _undone_note(undone: int) -> list[str]:
    if not undone:
        return []
    runs = _n(undone, "run", "runs")
    return [f"**Not complete:** {runs} of this batch {'has' if undone == 1 else 'have'} no result yet (left "
            "undone by the cluster or the machine, interrupted, or still running); they are not counted here. "
            "Running the same `tacnav batch` command again makes them.", ""]


def _versions_note(rows) -> list[str]:
    versions = {r.get("code_version") for r in rows if r.get("code_version")}
    if len(versions) < 2:
        return []
    return [f"**Note:** these runs were made by {len(versions)} different versions of the tacnav code "
            "(column `code_version` of results.sqlite); make them again in a fresh directory to compare "
            "like with like.", ""]


#: hatches that tell families apart (the colour tells the strategy)
_FAMILY_HATCHES = (None, "//", "..", "xx", "\\\\", "oo", "++", "--")


def summary_figure(rows: Sequence[dict]):
    """The figure of :func:`summary_png` (a matplotlib Figure, not yet saved). Plot the strategies side by side: success rate (Wilson 95% CI bars) and the median
    simulated time of the successful runs (bars: interquartile range).

    One colour per strategy, the same in both panels whatever runs succeeded (a
    strategy with no successful run has no time bar but keeps its colour, and its
    place says "no success"); several families are told apart by hatches. The
    k/n counts stand at the foot of the bars, upright when a bar is too narrow for
    them lying.
    """
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    rows = list(rows)
    groups = summarize(rows, by_family=True)
    families = sorted({g.family for g in groups})
    labels = sorted({g.label for g in groups})
    palette = colormaps["tab10" if len(labels) <= 10 else "tab20"]
    colour = {lab: palette(j % palette.N) for j, lab in enumerate(labels)}
    hatch = {fam: _FAMILY_HATCHES[i % len(_FAMILY_HATCHES)] for i, fam in enumerate(families)}
    width = 0.8 / max(1, len(families))
    dpi = _DPI
    fig_w = min(16.0, max(8.0, 2.2 * len(labels)))
    curves = learning_curves(rows)
    fig = Figure(figsize=(fig_w, 8.4 if curves else 4.2), dpi=_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    if curves:
        (ax1, ax2), (ax3, ax4) = fig.subplots(2, 2)
        _plot_curves(ax3, ax4, curves, colour)
    else:
        ax1, ax2 = fig.subplots(1, 2)
    # a bar's width in pixels (an axes is a bit less than half the figure), against the k/n text's
    bar_px = 0.42 * fig_w * dpi / max(1, len(labels)) * width
    for i, fam in enumerate(families):
        for j, lab in enumerate(labels):
            g = next((g for g in groups if g.family == fam and g.label == lab), None)
            if g is None:
                continue
            x = j + (i - (len(families) - 1) / 2) * width
            lo, hi = g.ci
            style = {"color": colour[lab], "hatch": hatch[fam], "edgecolor": "white" if hatch[fam] else None}
            ax1.bar([x], [g.success_rate], width, yerr=[[g.success_rate - lo], [hi - g.success_rate]],
                    capsize=3, **style)
            text = f"{g.successes}/{g.runs}"
            upright = bar_px < 0.62 * 8.3 * dpi / 72 * len(text) + 6
            inside = g.success_rate > (0.3 if upright else 0.08)
            ax1.text(x, 0.02, text, ha="center", va="bottom", fontsize="small", rotation=90 if upright else 0,
                     color="white" if inside else "black", zorder=5,
                     bbox={"boxstyle": "square,pad=0.1", "linewidth": 0,
                           "facecolor": colour[lab] if inside else "white"})
            if g.sim_time.n:
                t = g.sim_time
                ax2.bar([x], [t.median], width, yerr=[[t.median - t.q1], [t.q3 - t.median]], capsize=3, **style)
            else:
                ax2.text(x, 0, "no success", ha="center", va="bottom", rotation=90, fontsize="small",
                         color=colour[lab])
    for ax in (ax1, ax2):
        ax.set_xticks(range(len(labels)), labels, rotation=20, ha="right")
        ax.grid(axis="y", alpha=0.3)
        ax.set_xlim(-0.6, len(labels) - 0.4)
    ax1.set_ylim(0, 1.05)
    ax1.set_ylabel("success rate (bars: 95% Wilson CI)")
    ax1.set_title("Success rate")
    ax2.set_ylabel("simulated time, s (bars: interquartile range)")
    ax2.set_title("Median time of successful runs")
    if len(families) > 1:
        ax1.legend(handles=[Patch(facecolor="#888888", edgecolor="white", hatch=hatch[f], label=f) for f in families],
                   fontsize="small", title="family")
    return fig


_DPI = 110


def summary_png(rows: Sequence[dict], path) -> Path:
    """Write :func:`summary_figure` as ``path`` (PNG) and return the path."""
    path = Path(path)
    summary_figure(rows).savefig(path, dpi=_DPI)
    return path


def _plot_curves(ax_rate, ax_time, curves: dict, colour: dict) -> None:
    """The learning curves: success rate and median time after each run, with their 95% bands, each
    strategy in its colour of the bars above."""
    for label, points in curves.items():
        xs = [p.index for p in points]
        line, = ax_rate.plot(xs, [p.success_rate for p in points], marker="o", ms=3, label=label,
                             color=colour.get(label))
        ax_rate.fill_between(xs, [p.ci[0] for p in points], [p.ci[1] for p in points], alpha=0.2,
                             color=line.get_color())
        timed = [p for p in points if p.median_time is not None]
        if timed:
            tx = [p.index for p in timed]
            ax_time.plot(tx, [p.median_time for p in timed], marker="o", ms=3, color=line.get_color(), label=label)
            ax_time.fill_between(tx, [p.time_ci[0] for p in timed], [p.time_ci[1] for p in timed], alpha=0.2,
                                 color=line.get_color())
    ax_rate.set_ylim(0, 1.05)
    ax_rate.set_xlabel("run in the strategy's sequence")
    ax_rate.set_ylabel(f"success rate, last {LEARNING_WINDOW} runs (band: 95% CI)")
    ax_rate.set_title("Learning curve: success rate")
    ax_time.set_xlabel("run in the strategy's sequence")
    ax_time.set_ylabel("median simulated time, s (band: 95% CI)")
    ax_time.set_title("Learning curve: median time (successes)")
    for ax in (ax_rate, ax_time):
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")


def write_summary(directory, rows: Sequence[dict], *, undone: int = 0, unreadable: str = "") -> tuple[Path, Path]:
    """Write ``directory/summary.md``, ``directory/summary.png`` and ``directory/index.html``; return the first two."""
    directory = Path(directory)
    md = directory / "summary.md"
    md.write_text(summary_markdown(rows, undone=undone, unreadable=unreadable))
    png = summary_png(rows, directory / "summary.png")
    write_index(directory, rows, undone=undone, unreadable=unreadable)
    return md, png


def index_runs(directory, rows: Iterable[dict]) -> list[dict]:
    """The runs as ``index.html`` lists them, in run id order, each with the link to its run.html if there is one.

    >>> [r["link"] for r in index_runs("/nonexistent", [{"run_id": "a-1", "outcome": "success"}])]
    ['']
    """
    directory = Path(directory)
    out = []
    for r in sorted(rows, key=lambda r: natural_key(str(r.get("run_id") or ""))):
        rid = str(r.get("run_id") or "")
        link = next((f"{d}/{rid}/run.html" for d in RUN_PAGE_DIRS
                     if rid and (directory / d / rid / "run.html").is_file()), "")
        out.append({
            "run_id": rid, "family": family_of(r), "strategy": strategy_label(r.get("strategy")),
            "seed": r.get("seed"), "outcome": r.get("outcome") or "error", "reason": r.get("reason") or "",
            "reason_kind": reason_kind(r.get("reason")) if r.get("outcome") != "success" else "-",
            "sim_time": r.get("sim_time"), "distance": r.get("distance"), "link": link,
        })
    return out


def write_index(directory, rows: Sequence[dict], *, undone: int = 0, unreadable: str = "") -> Path:
    """Write ``directory/index.html``: the summary and every run (see the module doc); return its path."""
    directory = Path(directory)
    rows = list(rows)
    page = viewer.index_html(index_runs(directory, rows),
                             summary_markdown=summary_markdown(rows, undone=undone, unreadable=unreadable),
                             title=f"tacnav batch {directory.resolve().name}")
    path = directory / "index.html"
    path.write_text(page, encoding="utf-8")
    return path

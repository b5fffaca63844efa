"""The pages of a run and of a batch: ``run.html`` and ``index.html``, self-contained HTML.

Pure functions, like :mod:`reasoner.run.display`: they read a run's record and
return data or text; nothing here runs a simulation, talks to Prolog or opens
a socket (the live view is :mod:`reasoner.run.live`).

``run.html`` is one file with no network access: the page's script and style
(``viewer_assets/run.js``, ``run.css``, package data) and the run's data (JSON)
are inline, so that it opens from the file system. It shows the map as drawn
in ``trajectory.png`` (same colours) with the robot's trajectory, a time
slider and play/pause at a chosen speed; at the selected time the robot's pose,
its sonar readings and the people; the plans and the failures where and when
they happened; the tactic trace tree, each node coloured by its outcome at
the selected time (clicking a node selects its simulated start); and the
steps, the one at the selected time marked.

What the data holds (:func:`run_data`), and how much of it:

``traj``      the robot's pose ``[t, x, y, yaw]`` at every 0.1 s tick (1 mm, 1 mrad);
``samples``   every :data:`reasoner.run.recording.SAMPLE_EVERY` s (0.5 s):
              ``[t, x, y, yaw, ranges[16], people[x0, y0, x1, y1, ...]]``, the
              last sonar reading with the pose it was cast from, and the people;
``plans``     ``{"at", "path"}``, each planned path with its simulated time;
``failures``, ``obstacles``  from the navigation level's record;
``trace``     the kept trace nodes (``reasoner/prolog/trace.pl`` keeps at most
              about 5,000 of a long run), with their simulated start and end;
``steps``     ``[t, text]``, the printed story.

A 10-minute run with 10 people is about 0.55 MB of poses and samples (a
tick's pose is ~32 bytes, 6,000 of them; a sample with 10 people ~290 bytes,
1,200 of them), and under 2 MB with a trace at its bounds (5,000 nodes with
long arguments, ~1.4 MB); ``tests/test_viewer_data.py`` checks the bound.

Examples
--------
>>> parse_steps(["[   25.9s] navigation ended: failure", "no stamp"])
[[25.9, 'navigation ended: failure'], [0.0, 'no stamp']]
>>> run_html({"title": "</script><b>x</b>", "traj": []}).count("</script")  # the page's own two
2
"""

from __future__ import annotations

import html
import json
import re
from importlib import resources
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from planning.map import TopoMap, rect

from .display import TraceNode

__all__ = [
    "ASSETS",
    "map_data",
    "static_data",
    "run_data",
    "parse_steps",
    "trace_data",
    "run_html",
    "write_run_html",
    "index_html",
    "markdown_html",
]

#: The package folder of the pages' script and style.
ASSETS = "viewer_assets"

_STAMP = re.compile(r"^\[\s*(-?[0-9.]+)s\] ?(.*)$", re.S)


def _r(v) -> float:
    return round(float(v), 3)


def _asset(name: str) -> str:
    return resources.files(__package__).joinpath(ASSETS, name).read_text(encoding="utf-8")


def map_data(m: TopoMap, walls: Sequence = ()) -> dict:
    """The map as the page draws it: node rectangles and types, arcs with their passages, wall boxes.

    >>> from planning import load_map
    >>> d = map_data(load_map("scenarios/maps/irst.yaml"))
    >>> d["nodes"][0]["id"], d["nodes"][0]["rect"], len(d["arcs"])
    ('central', [1.0, 10.0, 19.0, 12.0], 18)
    """
    nodes = [{"id": n, "type": a["type"], "rect": [_r(v) for v in rect(a)]}
             for n, a in sorted(m.graph.nodes(data=True))]
    arcs = []
    for a, b, e in sorted(m.graph.edges(data=True), key=lambda abe: tuple(sorted(abe[:2]))):
        (x0, y0), (x1, y1) = e["passage"]
        arcs.append({"a": a, "b": b, "type": e["type"], "passage": [_r(x0), _r(y0), _r(x1), _r(y1)]})
    return {"name": m.name, "nodes": nodes, "arcs": arcs, "walls": [[_r(v) for v in w] for w in walls or ()]}


def static_data(m: TopoMap, record: Mapping, *, title: str, sonar: Mapping | None = None) -> dict:
    """What the page needs before the run moves: the map, the walls, the sizes and colours, the sonar's geometry.

    ``sonar`` is ``{"angles": [rad, ...], "cone": rad, "rim": m, "max_range": m}``
    (:func:`reasoner.run.recording.sonar_geometry`).
    """
    from . import pictures  # its colours: the page draws the map as trajectory.png does

    return {
        "title": title,
        "map": map_data(m, record.get("walls") or ()),
        "robot_radius": float(record.get("robot_radius") or 0.25),
        "person_radius": float(record.get("person_radius") or 0.2),
        "sonar": dict(sonar or {}),
        "colours": {
            "nodes": dict(pictures.NODE_COLOURS), "wall": pictures.WALL_COLOUR, "door": pictures.DOOR_COLOUR,
            "obstacle": pictures.OBSTACLE_COLOUR, "people": pictures.PEOPLE_COLOUR, "robot": pictures.ROBOT_COLOUR,
            "failures": {k: c for k, (_, c) in pictures.FAILURE_STYLES.items()},
            "plans": ["#d62728", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"],
        },
    }


def parse_steps(steps: Iterable[str]) -> list[list]:
    """Step lines as ``[t, text]``; a line's ``[   t s]`` stamp gives its time (0.0 without one)."""
    out = []
    for line in steps:
        mt = _STAMP.match(line)
        out.append([_r(mt.group(1)), mt.group(2)] if mt else [0.0, line])
    return out


def trace_data(trace: Sequence[TraceNode]) -> list[dict]:
    """Trace nodes as the page shows them: id, parent, label, outcome, reason, simulated start and end."""
    return [{"id": n.id, "parent": n.parent, "label": n.label, "outcome": n.outcome, "reason": n.reason,
             "s0": _r(n.sim_start), "s1": _r(n.sim_end)} for n in trace]


def run_data(static: Mapping, *, trajectory: Sequence, samples: Sequence = (), plans: Sequence = (),
             record: Mapping | None = None, trace: Sequence[TraceNode] = (), steps: Iterable[str] = (),
             result: Mapping | None = None) -> dict:
    """The whole data of a run's page: :func:`static_data` and what happened (see the module doc).

    ``trajectory`` is the navigation level's ``(t, x, y, yaw)`` per tick;
    ``samples`` and ``plans`` the :class:`~reasoner.run.recording.Recorder`'s;
    ``record`` the navigation level's ``record()`` (failures, obstacles);
    ``steps`` the printed lines, stamped; ``result`` the run's result dict.
    """
    record = record or {}
    traj = [[_r(v) for v in pose] for pose in trajectory]
    res = {k: v for k, v in (result or {}).items() if k not in ("trace_text", "out_dir")}
    return {
        **static,
        "traj": traj,
        "samples": [list(s) for s in samples],
        "plans": [{"at": _r(p["at"]), "path": list(p["path"])} for p in plans],
        "failures": [{"kind": str(f["kind"]), "at": _r(f["at"]), "x": _r(f["x"]), "y": _r(f["y"]),
                      "arc": list(f.get("arc") or [])} for f in record.get("failures") or ()],
        "obstacles": [{"rect": [_r(v) for v in o["rect"]], "at": _r(o.get("at", 0.0)), "height": o.get("height")}
                      for o in record.get("obstacles") or ()],
        "trace": trace_data(trace),
        "steps": parse_steps(steps),
        "result": res,
        "t_end": traj[-1][0] if traj else 0.0,
    }


def _json_inline(data) -> str:
    """JSON that can sit inside a ``<script>`` element: no ``</`` and no ``<!--`` in it."""
    text = json.dumps(data, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return text.replace("<", "\\u003c").replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")


def _page(title: str, body: str, css: str, data, js: str) -> str:
    return "".join([
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n",
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n",
        f"<title>{html.escape(title)}</title>\n<style>\n{css}</style>\n</head>\n<body>\n",
        body,
        f"\n<script type=\"application/json\" id=\"tacnav-data\">{_json_inline(data)}</script>\n",
        f"<script>\n{js}</script>\n</body>\n</html>\n",
    ])


def run_html(data: Mapping, *, live: Mapping | None = None) -> str:
    """The page of a run, one self-contained HTML text.

    With ``live`` (``{"events": URL}``), the page starts from ``data`` (may be
    empty) and follows the run through server-sent events from that URL
    (:mod:`reasoner.run.live`).
    """
    data = dict(data)
    if live is not None:
        data["live"] = dict(live)
    return _page(str(data.get("title") or "tacnav run"), _asset("run_body.html"), _asset("run.css"), data,
                 _asset("run.js"))


def write_run_html(path, data: Mapping) -> Path:
    """Write :func:`run_html` to ``path`` and return it."""
    path = Path(path)
    path.write_text(run_html(data), encoding="utf-8")
    return path


def markdown_html(text: str) -> str:
    """The little Markdown the batch summary uses, as HTML: headings, paragraphs, tables, ``**bold**``, code.

    >>> print(markdown_html("# T\\n\\n| a | b |\\n|---|---|\\n| `x` | **y** |"))
    <h1>T</h1>
    <table><thead><tr><th>a</th><th>b</th></tr></thead><tbody><tr><td><code>x</code></td><td><b>y</b></td></tr></tbody></table>
    """
    def inline(s: str) -> str:
        s = html.escape(s, quote=False)
        s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
        return re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", s)

    out, para, table = [], [], []

    def flush():
        if para:
            out.append(f"<p>{inline(' '.join(para))}</p>")
            para.clear()
        if table:
            cells = [[c.strip() for c in row.strip().strip("|").split("|")] for row in table]
            head, body = cells[0], [r for r in cells[1:] if not all(set(c) <= {"-", ":"} for c in r)]
            out.append("<table><thead><tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr></thead><tbody>"
                       + "".join("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in r) + "</tr>" for r in body)
                       + "</tbody></table>")
            table.clear()

    for line in text.splitlines():
        if line.startswith("|"):
            if para:
                flush()
            table.append(line)
            continue
        if table:
            flush()
        heading = re.match(r"^(#{1,4}) (.*)$", line)
        if heading:
            flush()
            n = len(heading.group(1))
            out.append(f"<h{n}>{inline(heading.group(2))}</h{n}>")
        elif not line.strip():
            flush()
        else:
            para.append(line.strip())
    flush()
    return "\n".join(out)


def index_html(runs: Sequence[Mapping], *, summary_markdown: str = "", title: str = "tacnav batch") -> str:
    """The page of a batch: its summary, and every run with its outcome, reason and a link to its run.html.

    ``runs`` are dicts with ``run_id``, ``family``, ``strategy``, ``seed``,
    ``outcome``, ``reason``, ``reason_kind``, ``sim_time``, ``distance`` and
    ``link`` (a relative URL of the run's page, or empty). The table sorts by
    any column (click its head) and filters by strategy, outcome and reason.
    """
    keys = ("run_id", "family", "strategy", "seed", "outcome", "reason", "reason_kind", "sim_time", "distance", "link")
    rows = [{k: r.get(k) for k in keys} for r in runs]
    body = _asset("index_body.html").replace("<!--SUMMARY-->", markdown_html(summary_markdown))
    return _page(title, body, _asset("index.css"), {"title": title, "runs": rows}, _asset("index.js"))

"""Pictures of a run: the map from above, ``trajectory.png`` and the ``--animate`` ``run.gif``.

Pure functions over the navigation level's record (see ``navlevel``'s
``Simulation.record()`` and ``Simulation.frames()``); nothing here runs a
simulation or changes the map. Drawing uses matplotlib's object API with the
Agg canvas (no pyplot, no global figure state, no display needed); the GIF is
written with Pillow.

The record is a mapping with the keys (every one optional)::

    walls          [(xmin, ymin, xmax, ymax), ...]   wall boxes seen from above
    obstacles      [{"rect": (xmin, ymin, xmax, ymax), "at": t, "height": h}, ...]
    people         {pid: [(t, x, y), ...]}           tracks of the crowds' people
    person_radius  r (metres)
    robot_radius   r (metres)
    sonar_height   h (metres): an obstacle lower than the sonar plane is drawn hatched
    failures       [{"kind": k, "at": t, "x": x, "y": y, "arc": [a, b]}, ...]

A trajectory is a list of ``(t, x, y, yaw)``; an animation frame is a mapping
``{"t": t, "robot": (x, y, yaw), "people": [(x, y), ...], "obstacles": [rect, ...]}``.

Examples
--------
>>> from planning import load_map
>>> from matplotlib.figure import Figure
>>> m = load_map("scenarios/maps/irst.yaml")
>>> ax = Figure(figsize=(12, 9)).add_subplot()
>>> artists = draw_map(ax, m)
>>> sorted(artists)
['doors', 'labels', 'nodes', 'walls']
>>> len(artists["nodes"].get_paths()), len(artists["doors"].get_segments()), len(artists["labels"])
(18, 7, 18)

Every layer of many shapes is one matplotlib collection (the rectangles of the
nodes, the wall boxes, the doors, the people's tracks), so that a building of
10,000 areas draws in about the time a bare figure of its rectangles takes;
node labels are only written where they are legible (see :func:`draw_map`).
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
from matplotlib import colormaps, patheffects
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import Normalize, to_rgb
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Rectangle
from matplotlib.transforms import Bbox

from planning.map import TopoMap, rect

__all__ = [
    "NODE_COLOURS",
    "WALL_COLOUR",
    "DOOR_COLOUR",
    "OBSTACLE_COLOUR",
    "PEOPLE_COLOUR",
    "ROBOT_COLOUR",
    "TIME_CMAP",
    "FAILURE_STYLES",
    "PNG_SIZE",
    "GIF_SIZE",
    "PLAN_CHOICES",
    "AUTO_PLANS",
    "select_plans",
    "draw_map",
    "map_figure",
    "map_png",
    "plan_polyline",
    "trajectory_figure",
    "trajectory_png",
    "frame_images",
    "run_gif",
]

#: Light fills of the node rectangles, by node type.
NODE_COLOURS = {
    "corridor": "#dbe6f4",
    "open_space": "#dff0da",
    "room": "#f5ead3",
    "cross": "#e9dcf2",
}
WALL_COLOUR = "#3c3c3c"
DOOR_COLOUR = "#a0522d"
OBSTACLE_COLOUR = "#111111"
PEOPLE_COLOUR = "#e377c2"
ROBOT_COLOUR = "#1f4fd6"
#: The colour map of the trajectory's time; nothing else in the pictures uses it.
TIME_CMAP = "viridis"
#: Marker and colour of a failure, by kind; unknown kinds get ``"other"``.
FAILURE_STYLES = {
    "obstacle": ("X", "#e41a1c"),
    "bumper": ("s", "#ff7f00"),
    "emergency_stop": ("P", "#984ea3"),
    "lost": ("D", "#a65628"),
    "crowding": ("o", "#f781bf"),
    "other": ("*", "#e41a1c"),
}
#: Size in pixels of ``trajectory.png`` (a map much wider than high keeps the width and gets the
#: height it needs, its legend below it) and of one ``run.gif`` frame.
PNG_SIZE = (1200, 900)
GIF_SIZE = (640, 480)
#: Which planned paths ``trajectory.png`` draws (``--plans``): ``auto`` every one up to
#: :data:`AUTO_PLANS`, else the first and the last ``AUTO_PLANS - 1``; ``all``; ``last``; ``none``.
PLAN_CHOICES = ("auto", "all", "last", "none")
AUTO_PLANS = 6
#: A legend label longer than this many characters is wrapped.
_LEGEND_CHARS = 36

_PLAN_COLOURS = ("#d62728", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22")
_PLAN_DASHES = ((0, (7, 3)), (0, (2, 2)), (0, (9, 3, 2, 3)), (0, (4, 4)), (0, (1, 3)), (0, (12, 4)))
#: Diagonal shift (metres) of plan i, so that plans sharing arcs stay visible side by side.
_PLAN_SHIFTS = (0.3, -0.3, 0.6, -0.6, 0.0, 0.9, -0.9)
_DPI = 100
#: Obstacles lower than the sonar plane (metres) are invisible to the sonar: drawn hatched.
#: The map axes' box (figure fraction) before it is fitted to the map's aspect.
_MAP_BOX = (0.06, 0.06, 0.62, 0.88)

# z-order of the layers, bottom to top
_Z_NODES, _Z_WALLS, _Z_DOORS, _Z_PEOPLE, _Z_OBSTACLES, _Z_PLANS = 1, 2, 3, 4, 5, 6
_Z_LABELS, _Z_TRAJ, _Z_MARKS, _Z_FAIL = 7, 8, 9, 10


# -- input guards -----------------------------------------------------------------


def _rect4(value, where: str) -> tuple[float, float, float, float]:
    try:
        x0, y0, x1, y1 = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: a box is (xmin, ymin, xmax, ymax), not {value!r}") from None
    if not (x0 <= x1 and y0 <= y1) or not all(map(math.isfinite, (x0, y0, x1, y1))):
        raise ValueError(f"{where}: box {value!r} needs finite xmin <= xmax and ymin <= ymax")
    return x0, y0, x1, y1


def _boxes(values, where: str) -> np.ndarray:
    """Boxes (xmin, ymin, xmax, ymax) as an (n, 4) array, checked at once; a bad one is named."""
    if isinstance(values, np.ndarray) and values.ndim == 2 and values.shape[1] == 4:
        values = values.astype(float, copy=False)
        if np.isfinite(values).all() and (values[:, 0] <= values[:, 2]).all() and (values[:, 1] <= values[:, 3]).all():
            return values
    values = [] if values is None else list(values)
    try:
        arr = np.asarray(values, dtype=float).reshape(-1, 4)
        ok = len(arr) == len(values)
    except (TypeError, ValueError):
        ok = False
    if ok and np.isfinite(arr).all() and (arr[:, 0] <= arr[:, 2]).all() and (arr[:, 1] <= arr[:, 3]).all():
        return arr
    for i, w in enumerate(values):  # the first bad one, named
        _rect4(w, f"{where}[{i}]")
    raise ValueError(f"{where}: boxes are (xmin, ymin, xmax, ymax)")  # pragma: no cover


def _walls(record: Mapping, key: str = "walls") -> np.ndarray:
    return _boxes(record.get(key), f"record[{key!r}]")


def _obstacles(record: Mapping) -> list[dict]:
    out = []
    for i, ob in enumerate(record.get("obstacles") or ()):
        if not isinstance(ob, Mapping) or "rect" not in ob:
            raise ValueError(f"record['obstacles'][{i}]: an obstacle is a mapping with a 'rect', not {ob!r}")
        out.append(
            {
                "rect": _rect4(ob["rect"], f"record['obstacles'][{i}]['rect']"),
                "at": float(ob.get("at", 0.0)),
                "height": None if ob.get("height") is None else float(ob["height"]),
            }
        )
    return out


def _people(record: Mapping) -> dict[Any, np.ndarray]:
    tracks = record.get("people") or {}
    if not isinstance(tracks, Mapping):
        raise ValueError(f"record['people']: a mapping of person id to [(t, x, y), ...], not {type(tracks).__name__}")
    out = {}
    for pid, track in tracks.items():
        arr = np.asarray(track, dtype=float) if len(track) else np.zeros((0, 3))
        if arr.ndim != 2 or arr.shape[1] != 3:
            raise ValueError(f"record['people'][{pid!r}]: a track is a list of (t, x, y)")
        out[pid] = arr
    return out


def _failures(record: Mapping) -> list[dict]:
    out = []
    for i, f in enumerate(record.get("failures") or ()):
        try:
            out.append({"kind": str(f["kind"]), "at": float(f["at"]), "x": float(f["x"]), "y": float(f["y"])})
        except (KeyError, TypeError, ValueError):
            raise ValueError(
                f"record['failures'][{i}]: a failure has kind, at, x and y, not {f!r}"
            ) from None
    return out


def _trajectory(trajectory: Sequence) -> np.ndarray:
    if trajectory is None or len(trajectory) == 0:
        return np.zeros((0, 4))
    arr = np.asarray(trajectory, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise ValueError(f"trajectory: a list of (t, x, y, yaw), not an array of shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0][0])
        raise ValueError(f"trajectory[{bad}]: {tuple(arr[bad])} is not finite")
    return arr


def _frames(frames: Sequence[Mapping]) -> list[dict]:
    out = []
    for i, fr in enumerate(frames):
        try:
            t = float(fr["t"])
            x, y, yaw = (float(v) for v in fr["robot"])
        except (KeyError, TypeError, ValueError):
            raise ValueError(f"frames[{i}]: a frame has 't' and 'robot': (x, y, yaw), not {fr!r}") from None
        people = [(float(px), float(py)) for px, py in (fr.get("people") or ())]
        obstacles = [_rect4(r, f"frames[{i}]['obstacles']") for r in (fr.get("obstacles") or ())]
        out.append({"t": t, "robot": (x, y, yaw), "people": people, "obstacles": obstacles})
    return out


# -- the map ----------------------------------------------------------------------


def _bounds(m: TopoMap, *extra: Iterable[tuple[float, float, float, float]]):
    groups = [np.asarray([rect(a) for _, a in m.graph.nodes(data=True)], dtype=float).reshape(-1, 4)]
    groups += [np.asarray(g, dtype=float).reshape(-1, 4) for g in extra]
    arr = np.concatenate(groups)
    return arr[:, 0].min(), arr[:, 1].min(), arr[:, 2].max(), arr[:, 3].max()


def _corners(boxes: np.ndarray) -> np.ndarray:
    """The boxes (n, 4) as closed rectangles for a PolyCollection, (n, 4, 2)."""
    x0, y0, x1, y1 = boxes.T
    return np.stack([np.stack([x0, y0], -1), np.stack([x1, y0], -1), np.stack([x1, y1], -1),
                     np.stack([x0, y1], -1)], axis=1)


def _pixels_per_metre(ax) -> float:
    """The scale of the map axes as it will be drawn (equal axes)."""
    ax.apply_aspect()
    (ax0, _), (ax1, _) = ax.transData.transform([(0.0, 0.0), (1.0, 0.0)])
    return abs(ax1 - ax0)


#: A label is written when its box, estimated from the font size (a character is about 0.6 em
#: wide), fits in its area on screen (its length up to 1.3 times the area's side along it).
_CHAR_WIDTH, _LABEL_OVERHANG = 0.6, 1.3


def _legible(nid, attrs, spot, px_per_m, dpi) -> bool:
    *_, rotation, size = spot
    em = size * dpi / 72.0  # pixels
    dx, dy = attrs["size"]
    along, across = (dy, dx) if rotation else (dx, dy)
    return len(nid) * _CHAR_WIDTH * em <= _LABEL_OVERHANG * along * px_per_m and em <= across * px_per_m


def _set_view(ax, box, margin=1.0):
    x0, y0, x1, y1 = box
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal", adjustable="box")


def _label_spot(attrs, fontsize):
    """Where a node's label goes: off the centre lines the robot and the plans follow.

    Returns (x, y, ha, va, rotation, fontsize). A cross is labelled in its
    top-left corner; a tall narrow area upright in its left part; any other
    area in its upper part.
    """
    x0, y0, x1, y1 = rect(attrs)
    dx, dy = attrs["size"]
    if attrs["type"] == "cross":
        pad = 0.04 * min(dx, dy)
        return x0 + pad, y1 - pad, "left", "top", 0, fontsize - 1
    if dy > 1.5 * dx:
        return attrs["x"] - 0.3 * dx, attrs["y"], "center", "center", 90, fontsize
    return attrs["x"], attrs["y"] + 0.3 * dy, "center", "center", 0, fontsize


def draw_map(
    ax,
    m: TopoMap,
    walls: Sequence | None = None,
    *,
    labels: bool = True,
    fontsize: float = 7.0,
    door_width: float = 4.0,
) -> dict[str, list]:
    """Draw the map seen from above on a matplotlib axes.

    Every node's rectangle, filled lightly by its type (:data:`NODE_COLOURS`)
    and labelled with its id, off the area's centre lines (upright in tall
    narrow areas, in the top-left corner of a cross); every door
    as a thick mark of :data:`DOOR_COLOUR` on the boundary, its width the
    door's; the wall boxes, when given, in :data:`WALL_COLOUR`. The view is
    fitted to the map and the walls, with equal axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    m : TopoMap
    walls : sequence of (xmin, ymin, xmax, ymax), optional
        Wall boxes, as the navigation level's ``record()["walls"]``.
    labels : bool
        Write the node ids.
    fontsize : float
        Size of the node labels, in points.
    door_width : float
        Line width of the door marks, in points.

    Returns
    -------
    dict
        The artists drawn, by layer: ``nodes`` (a PolyCollection of the node
        rectangles, in node id order), ``walls`` (a PolyCollection of the wall
        boxes, or None), ``doors`` (a LineCollection of the door marks, in arc
        order), ``labels`` (a list of texts: only the node ids legible at the
        axes' scale, i.e. fitting in their area on screen; on a large building
        drawn small, none).
    """
    wall_boxes = _boxes(walls, "walls")
    ids = sorted(m.graph.nodes)
    nodes = m.graph.nodes
    boxes = np.asarray([rect(nodes[n]) for n in ids], dtype=float).reshape(-1, 4)
    out: dict[str, Any] = {}
    out["nodes"] = ax.add_collection(
        PolyCollection(
            _corners(boxes), facecolors=[NODE_COLOURS[nodes[n]["type"]] for n in ids], edgecolors="#9a9a9a",
            linewidths=0.6, zorder=_Z_NODES, label="nodes",
        ),
        autolim=False,
    )
    doors = [e["passage"] for _, _, e in sorted(m.graph.edges(data=True), key=lambda abe: tuple(sorted(abe[:2])))
             if e["type"] == "door"]
    out["doors"] = ax.add_collection(
        LineCollection(np.asarray(doors, dtype=float).reshape(-1, 2, 2), colors=DOOR_COLOUR, linewidths=door_width,
                       capstyle="butt", zorder=_Z_DOORS, label="doors"),
        autolim=False,
    )
    out["walls"] = None
    if len(wall_boxes):
        out["walls"] = ax.add_collection(
            PolyCollection(_corners(wall_boxes), facecolors=WALL_COLOUR, edgecolors="none", zorder=_Z_WALLS,
                           label="walls"),
            autolim=False,
        )
    _set_view(ax, _bounds(m, wall_boxes))
    out["labels"] = []
    if labels:
        px_per_m = _pixels_per_metre(ax)
        dpi = ax.figure.dpi
        stroke = [patheffects.withStroke(linewidth=2, foreground="white", alpha=0.8)]
        for nid in ids:
            attrs = nodes[nid]
            spot = _label_spot(attrs, fontsize)
            if not _legible(nid, attrs, spot, px_per_m, dpi):
                continue
            x, y, ha, va, rotation, size = spot
            out["labels"].append(ax.text(
                x, y, nid, fontsize=size, ha=ha, va=va, rotation=rotation, color="#303030", zorder=_Z_LABELS,
                path_effects=stroke,
            ))
    return out


def _map_legend_handles() -> list:
    handles = [Patch(facecolor=c, edgecolor="#9a9a9a", label=t.replace("_", " ")) for t, c in NODE_COLOURS.items()]
    handles.append(Line2D([], [], color=DOOR_COLOUR, linewidth=4, solid_capstyle="butt", label="door"))
    return handles


def _new_figure(size_px: tuple[int, int]) -> Figure:
    w, h = size_px
    fig = Figure(figsize=(w / _DPI, h / _DPI), dpi=_DPI)
    FigureCanvasAgg(fig)
    return fig


def _save_png(fig: Figure, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=_DPI, format="png")
    return path


def map_figure(m: TopoMap, walls: Sequence | None = None, *, title: str | None = None) -> Figure:
    """A figure of the map alone: :func:`draw_map` and a legend of the node types, doors and walls.

    The figure is 900 pixels high and as wide as the map's aspect needs
    (plus the legend); the map axes is ``fig.axes[0]``.
    """
    wall_boxes = _boxes(walls, "walls")
    x0, y0, x1, y1 = _bounds(m, wall_boxes)
    ratio = (x1 - x0 + 2.0) / (y1 - y0 + 2.0)  # the view has a 1 m margin
    left, bottom, top, legend = 70, 55, 45, 190
    height = 900
    map_w = min(2000, max(300, int(round((height - bottom - top) * ratio))))
    width = left + map_w + 20 + legend
    fig = _new_figure((width, height))
    ax = fig.add_axes((left / width, bottom / height, map_w / width, (height - bottom - top) / height))
    draw_map(ax, m, wall_boxes, fontsize=8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title if title is not None else f"map {m.name}")
    ax.apply_aspect()
    handles = _map_legend_handles()
    if len(wall_boxes):
        handles.append(Patch(facecolor=WALL_COLOUR, label="wall"))
    pos = ax.get_position()
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(pos.x1 + 10 / width, pos.y1), fontsize=9)
    return fig


def map_png(path, m: TopoMap, walls: Sequence | None = None, *, title: str | None = None) -> Path:
    """Write :func:`map_figure` as a PNG file and return its path."""
    return _save_png(map_figure(m, walls, title=title), path)


# -- trajectory.png -----------------------------------------------------------------


def plan_polyline(m: TopoMap, path: Sequence[str]) -> np.ndarray:
    """The points a planned path is drawn through: baricenters joined by the passages' midpoints.

    Raises :class:`planning.errors.UnknownNode` or :class:`planning.errors.UnknownArc`
    for a node or a step the map does not have.

    >>> from planning import load_map
    >>> m = load_map("scenarios/maps/irst.yaml")
    >>> plan_polyline(m, ["west_n2", "printer_room"]).tolist()
    [[0.0, 21.0], [-1.0, 22.0], [-3.0, 22.0]]
    """
    pts = []
    prev = None
    for node in path:
        attrs = m.check_node(node)
        if prev is not None:
            (x0, y0), (x1, y1) = m.check_arc(prev, node)["passage"]
            pts.append(((x0 + x1) / 2, (y0 + y1) / 2))
        pts.append((attrs["x"], attrs["y"]))
        prev = node
    return np.asarray(pts, dtype=float).reshape(-1, 2)


def select_plans(planned_paths: Sequence[Sequence[str]], plans: str = "auto") -> list[tuple[int, list]]:
    """The plans to draw, as (number from 1, path), for a ``plans`` choice of :data:`PLAN_CHOICES`.

    >>> [n for n, _ in select_plans([["a"]] * 9)]
    [1, 5, 6, 7, 8, 9]
    >>> [n for n, _ in select_plans([["a"]] * 9, "last")], select_plans([["a"]] * 9, "none")
    ([9], [])
    """
    if plans not in PLAN_CHOICES:
        raise ValueError(f"plans: one of {', '.join(PLAN_CHOICES)}, not {plans!r}")
    numbered = [(i + 1, list(p)) for i, p in enumerate(planned_paths or ())]
    if plans == "none":
        return []
    if plans == "last":
        return numbered[-1:]
    if plans == "auto" and len(numbered) > AUTO_PLANS:
        return numbered[:1] + numbered[-(AUTO_PLANS - 1):]
    return numbered


def _wrapped(label: str) -> str:
    return textwrap.fill(label, _LEGEND_CHARS, subsequent_indent="   ", break_on_hyphens=False,
                         break_long_words=False)


def _layout(fig, ax, mappable, handles) -> None:
    """Place the map axes, the time colour bar and the legend, none cut (pixel arithmetic).

    The figure is :data:`PNG_SIZE`: the map on the left as large as its aspect
    allows beside the colour bar and the legend, measured. A map much wider than
    high keeps the figure's width: the map spans it, the colour bar lies under
    it and the legend below in columns, and the figure is as high as that needs.
    """
    W, H = PNG_SIZE
    renderer = fig.canvas.get_renderer()
    legend = fig.legend(handles=handles, loc="upper left", fontsize=9, framealpha=0.95)
    lw = legend.get_window_extent(renderer).width
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    ratio = (x1 - x0) / (y1 - y0)
    left, bottom, top, right_pad = 70, 55, 45, 12
    avail_h = H - bottom - top
    avail_w = W - left - 15 - 18 - 62 - lw - right_pad  # map, gap, colour bar and its labels, legend
    map_w = min(avail_w, avail_h * ratio)
    if map_w / ratio >= 0.55 * avail_h or avail_w <= 0:
        map_h = map_w / ratio
        ax.set_position((left / W, (H - top - map_h) / H, map_w / W, map_h / H))
        cax = fig.add_axes(((left + map_w + 15) / W, (H - top - map_h) / H, 18 / W, map_h / H))
        fig.colorbar(mappable, cax=cax).set_label("simulated time (s)")
        legend.set_bbox_to_anchor(((left + map_w + 95) / W, (H - top) / H), transform=fig.transFigure)
        return
    # a wide map: the whole width, the legend below in as many columns as fit
    legend.remove()
    map_w = W - left - 30
    map_h = map_w / ratio
    ncol = max(1, min(len(handles), int((W - 2 * left) // (lw + 12))))
    legend = fig.legend(handles=handles, loc="upper left", fontsize=9, framealpha=0.95, ncol=ncol)
    lh = legend.get_window_extent(renderer).height
    bar_gap, bar_h, bar_label = 50, 14, 42
    H2 = int(math.ceil(top + map_h + bar_gap + bar_h + bar_label + lh + 15))
    fig.set_size_inches(W / _DPI, H2 / _DPI)
    ax.set_position((left / W, (H2 - top - map_h) / H2, map_w / W, map_h / H2))
    bar_y = H2 - top - map_h - bar_gap - bar_h
    cax = fig.add_axes((left / W, bar_y / H2, map_w / W, bar_h / H2))
    fig.colorbar(mappable, cax=cax, orientation="horizontal").set_label("simulated time (s)")
    legend.set_bbox_to_anchor((left / W, (bar_y - bar_label) / H2), transform=fig.transFigure)


#: Where a failure's label may go, tried in order: offset (points) from the marker, alignment.
_LABEL_SPOTS = ((9, 7, "left", "bottom"), (9, -7, "left", "top"), (-9, 7, "right", "bottom"),
                (-9, -7, "right", "top"), (0, 13, "center", "bottom"), (0, -13, "center", "top"),
                (16, 20, "left", "bottom"), (16, -20, "left", "top"), (-16, 20, "right", "bottom"),
                (-16, -20, "right", "top"), (0, 30, "center", "bottom"), (0, -30, "center", "top"))


def _label_failures(ax, failures, marks) -> list:
    """Write each failure's label beside its marker where it covers no marker and no other label.

    ``marks`` are the (x, y) of every marker (start, end, failures); the first
    spot of :data:`_LABEL_SPOTS` inside the axes that overlaps none is taken (the
    first spot when none is free).
    """
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    ax.apply_aspect()
    half = 10.0  # pixels: half a marker (12 points) and a margin
    taken = [Bbox.from_bounds(X - half, Y - half, 2 * half, 2 * half) for X, Y in
             (ax.transData.transform(p) for p in marks)]
    frame = ax.get_window_extent(renderer)
    out = []
    for f in failures:
        kind = f["kind"] if f["kind"] in FAILURE_STYLES else "other"
        colour = FAILURE_STYLES[kind][1]
        chosen = None
        for dx, dy, ha, va in _LABEL_SPOTS:
            ann = ax.annotate(
                f"{f['kind']} t={f['at']:.0f}s", (f["x"], f["y"]), xytext=(dx, dy), textcoords="offset points",
                ha=ha, va=va, fontsize=8, color="black", zorder=_Z_FAIL,
                bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "edgecolor": colour, "alpha": 0.85},
            )
            box = ann.get_window_extent(renderer).expanded(1.0, 1.0).padded(3)
            inside = frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1
            if inside and not any(box.overlaps(t) for t in taken):
                chosen = (ann, box)
                break
            if chosen is None and (dx, dy) == _LABEL_SPOTS[0][:2]:
                first = (dict(xytext=(dx, dy), ha=ha, va=va), box)
            ann.remove()
        if chosen is None:
            kw, box = first
            ann = ax.annotate(
                f"{f['kind']} t={f['at']:.0f}s", (f["x"], f["y"]), textcoords="offset points", fontsize=8,
                color="black", zorder=_Z_FAIL,
                bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "edgecolor": colour, "alpha": 0.85}, **kw,
            )
            chosen = (ann, box)
        taken.append(chosen[1])
        out.append(chosen[0])
    return out


def trajectory_figure(
    m: TopoMap,
    record: Mapping,
    trajectory: Sequence,
    planned_paths: Sequence[Sequence[str]] = (),
    title: str | None = None,
    *,
    plans: str = "auto",
) -> Figure:
    """The run seen from above, as a 1200x900 matplotlib figure (see :func:`trajectory_png`).

    The map axes is ``fig.axes[0]``, the time colour bar ``fig.axes[1]``; draw
    the figure (``fig.canvas.draw()``) before reading ``fig.axes[0].transData``.
    """
    walls = _walls(record)
    obstacles = _obstacles(record)
    people = _people(record)
    failures = _failures(record)
    traj = _trajectory(trajectory)
    chosen = select_plans(planned_paths, plans)
    polylines = [plan_polyline(m, p) for _, p in chosen]

    fig = _new_figure(PNG_SIZE)
    ax = fig.add_axes(_MAP_BOX)
    draw_map(ax, m, walls)
    handles = _map_legend_handles()
    if len(walls):
        handles.append(Patch(facecolor=WALL_COLOUR, label="wall"))

    # crowds: faint tracks of every person
    tracks = [track[:, 1:3] for _, track in sorted(people.items(), key=lambda kv: str(kv[0])) if len(track)]
    if tracks:
        ax.add_collection(
            LineCollection(tracks, colors=PEOPLE_COLOUR, alpha=0.35, linewidths=1.0, zorder=_Z_PEOPLE,
                           label="people"),
            autolim=False,
        )
    if any(len(t) for t in people.values()):
        handles.append(Line2D([], [], color=PEOPLE_COLOUR, alpha=0.6, linewidth=1.5, label="people (tracks)"))

    # obstacles: filled boxes, hatched when below the sonar plane (the record's sonar_height)
    plane = record.get("sonar_height")
    low = [plane is not None and ob["height"] is not None and ob["height"] < float(plane) for ob in obstacles]
    for ob, ob_low in zip(obstacles, low):
        x0, y0, x1, y1 = ob["rect"]
        ax.add_patch(
            Rectangle(
                (x0, y0), x1 - x0, y1 - y0, facecolor="white" if ob_low else OBSTACLE_COLOUR,
                edgecolor=OBSTACLE_COLOUR, hatch="////" if ob_low else None, linewidth=1.0, zorder=_Z_OBSTACLES,
            )
        )
    if not all(low):
        handles.append(Patch(facecolor=OBSTACLE_COLOUR, label="obstacle"))
    if any(low):
        handles.append(Patch(facecolor="white", edgecolor=OBSTACLE_COLOUR, hatch="////",
                             label="low obstacle (under the sonar)"))

    # planned paths, each shifted a little and dashed in its own way
    for i, ((number, path), pts) in enumerate(zip(chosen, polylines)):
        s = _PLAN_SHIFTS[i % len(_PLAN_SHIFTS)]
        (line,) = ax.plot(
            pts[:, 0] + s, pts[:, 1] + s, color=_PLAN_COLOURS[i % len(_PLAN_COLOURS)],
            linestyle=_PLAN_DASHES[i % len(_PLAN_DASHES)], linewidth=1.6, alpha=0.9, zorder=_Z_PLANS,
            label=_wrapped(f"plan {number}: {path[0]} \u2192 {path[-1]}"),
        )
        ax.plot(pts[-1, 0] + s, pts[-1, 1] + s, marker=">", color=line.get_color(), markersize=5, zorder=_Z_PLANS)
        handles.append(line)
    left_out = len(planned_paths or ()) - len(chosen)
    if left_out:
        handles.append(Line2D([], [], linestyle="none",
                              label=f"{left_out} of {len(planned_paths)} plans not drawn\n   (--plans all)"))

    # the actual trajectory, coloured by time
    cmap = colormaps[TIME_CMAP]
    if len(traj):
        t0, t1 = float(traj[0, 0]), float(traj[-1, 0])
    else:
        t0, t1 = 0.0, 1.0
    norm = Normalize(t0, t1 if t1 > t0 else t0 + 1.0)
    lc = LineCollection([], cmap=cmap, norm=norm, linewidths=2.5, zorder=_Z_TRAJ, capstyle="round")
    if len(traj) >= 2:
        segs = np.stack([traj[:-1, 1:3], traj[1:, 1:3]], axis=1)
        lc.set_segments(segs)
        lc.set_array((traj[:-1, 0] + traj[1:, 0]) / 2)
    else:
        lc.set_array(np.zeros(0))
    ax.add_collection(lc)
    if len(traj):
        ax.plot(traj[0, 1], traj[0, 2], marker="o", markersize=8, markerfacecolor="white",
                markeredgecolor="black", zorder=_Z_MARKS, linestyle="none")
        ax.plot(traj[-1, 1], traj[-1, 2], marker="s", markersize=8, markerfacecolor="black",
                markeredgecolor="white", zorder=_Z_MARKS, linestyle="none")
        handles.append(Line2D([], [], color=cmap(0.6), linewidth=2.5, label="trajectory (colour: time)"))
        handles.append(Line2D([], [], marker="o", markerfacecolor="white", markeredgecolor="black",
                              linestyle="none", markersize=8, label="start"))
        handles.append(Line2D([], [], marker="s", markerfacecolor="black", markeredgecolor="white",
                              linestyle="none", markersize=8, label="end"))

    # failures: the markers now, their labels once the layout is known
    seen_kinds = []
    for f in failures:
        kind = f["kind"] if f["kind"] in FAILURE_STYLES else "other"
        marker, colour = FAILURE_STYLES[kind]
        ax.plot(f["x"], f["y"], marker=marker, markersize=12, markerfacecolor=colour,
                markeredgecolor="black", markeredgewidth=0.8, linestyle="none", zorder=_Z_FAIL)
        if f["kind"] not in seen_kinds:
            seen_kinds.append(f["kind"])
            handles.append(Line2D([], [], marker=marker, markerfacecolor=colour, markeredgecolor="black",
                                  linestyle="none", markersize=10, label=f"failure: {f['kind']}"))

    _set_view(ax, _bounds(m, walls, [(x, y, x, y) for x, y in traj[:, 1:3]]))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title if title is not None else f"run on map {m.name}")
    _layout(fig, ax, lc, handles)
    marks = [(f["x"], f["y"]) for f in failures]
    if len(traj):
        marks += [(traj[0, 1], traj[0, 2]), (traj[-1, 1], traj[-1, 2])]
    _label_failures(ax, failures, marks)
    return fig


def trajectory_png(
    path,
    m: TopoMap,
    record: Mapping,
    trajectory: Sequence,
    planned_paths: Sequence[Sequence[str]] = (),
    title: str | None = None,
    *,
    plans: str = "auto",
) -> Path:
    """Write ``trajectory.png``: the run seen from above, 1200x900 pixels (a wide map: higher).

    The map (:func:`draw_map`) with the record's walls; the robot's actual
    trajectory coloured by time (:data:`TIME_CMAP`, with a colour bar) from a
    white circle (start) to a black square (end); each planned path as a
    dashed polyline through baricenters and passages, labelled ``plan 1``,
    ``plan 2``, ... in the legend (shifted diagonally a little so that plans
    sharing arcs stay apart); the obstacles (hatched when below the sonar
    plane); the crowds' people as faint tracks; a marker and a label where each
    failure happened (:data:`FAILURE_STYLES`).

    Parameters
    ----------
    path : str or Path
        The PNG file to write (its directory is created).
    m : TopoMap
    record : mapping
        The navigation level's ``record()`` (module docstring).
    trajectory : sequence of (t, x, y, yaw)
    planned_paths : sequence of node-id lists
        The paths the strategy planned, in order.
    title : str, optional
    plans : str
        Which planned paths to draw, one of :data:`PLAN_CHOICES` (:func:`select_plans`).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        A malformed record or trajectory, naming the offending entry.
    planning.errors.MapError
        A planned path through a node or an arc the map does not have.
    """
    return _save_png(trajectory_figure(m, record, trajectory, planned_paths, title, plans=plans), path)


# -- run.gif ------------------------------------------------------------------------


def frame_images(
    m: TopoMap,
    record: Mapping,
    frames: Sequence[Mapping],
    *,
    size: tuple[int, int] = GIF_SIZE,
) -> list:
    """Render animation frames as Pillow RGB images (see :func:`run_gif`).

    The map and the walls are drawn once; each frame restores that background
    and draws the robot's trail, the robot (a disc with a heading line), the
    people, the obstacles present, the failures that already happened and
    the time stamp (simulated seconds, top left, in a type that reads at the
    frame's size).
    """
    return list(_frame_iter(m, record, frames, size=size))


def _frame_iter(m: TopoMap, record: Mapping, frames: Sequence[Mapping], *, size: tuple[int, int] = GIF_SIZE):
    """The frames of :func:`frame_images`, one at a time (a long run's frames need not all be in memory)."""
    from PIL import Image

    walls = _walls(record)
    failures = _failures(record)
    frs = _frames(frames)
    robot_r = float(record.get("robot_radius") or 0.25)
    person_r = float(record.get("person_radius") or 0.2)

    fig = _new_figure(size)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_axis_off()
    scale = size[1] / 240.0  # type and marks grow with the frame
    draw_map(ax, m, walls, labels=False, door_width=1.5 * scale)
    every_pt = [fr["robot"][:2] for fr in frs] + [p for fr in frs for p in fr["people"]]
    _set_view(ax, _bounds(m, walls, [(x, y, x, y) for x, y in every_pt]), margin=0.5)
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    # a disc smaller than a few pixels would vanish: enforce a visible minimum
    px_per_m = abs(ax.transData.transform((1.0, 0.0))[0] - ax.transData.transform((0.0, 0.0))[0])
    robot_r = max(robot_r, 3.5 / px_per_m)
    person_r = max(person_r, 2.0 / px_per_m)

    trail = Line2D([], [], color=ROBOT_COLOUR, alpha=0.45, linewidth=1.0 * scale, animated=True)
    robot = Circle((0, 0), robot_r, facecolor=ROBOT_COLOUR, edgecolor="black", linewidth=0.5, animated=True)
    heading = Line2D([], [], color="black", linewidth=1.2, animated=True)
    clock = ax.text(0.01, 0.99, "", transform=ax.transAxes, ha="left", va="top", fontsize=6.5 * scale,
                    fontweight="bold", animated=True,
                    bbox={"boxstyle": "square,pad=0.2", "facecolor": "white", "edgecolor": "#606060",
                          "linewidth": 0.5})
    for art in (trail, heading):
        ax.add_line(art)
    ax.add_patch(robot)
    xs, ys = [], []
    for fr in frs:
        canvas.restore_region(background)
        x, y, yaw = fr["robot"]
        xs.append(x)
        ys.append(y)
        for ob in fr["obstacles"]:
            x0, y0, x1, y1 = ob
            patch = Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor=OBSTACLE_COLOUR, animated=True)
            ax.add_patch(patch)
            ax.draw_artist(patch)
            patch.remove()
        for f in failures:
            if f["at"] <= fr["t"]:
                marker, colour = FAILURE_STYLES.get(f["kind"], FAILURE_STYLES["other"])
                (mk,) = ax.plot(f["x"], f["y"], marker=marker, markersize=4 * scale, markerfacecolor=colour,
                                markeredgecolor="black", markeredgewidth=0.4, animated=True)
                ax.draw_artist(mk)
                mk.remove()
        trail.set_data(xs, ys)
        ax.draw_artist(trail)
        for px, py in fr["people"]:
            disc = Circle((px, py), person_r, facecolor=PEOPLE_COLOUR, edgecolor="none", animated=True)
            ax.add_patch(disc)
            ax.draw_artist(disc)
            disc.remove()
        robot.center = (x, y)
        ax.draw_artist(robot)
        heading.set_data([x, x + 2.2 * robot_r * math.cos(yaw)], [y, y + 2.2 * robot_r * math.sin(yaw)])
        ax.draw_artist(heading)
        clock.set_text(f"t = {fr['t']:.1f} s")
        ax.draw_artist(clock)
        buf = np.asarray(canvas.buffer_rgba())
        yield Image.fromarray(buf[:, :, :3].copy(), "RGB")


def _palette_image(first):
    """A palette for every frame: the first frame's colours, the animated artists' colours, and the
    trail's (the robot's colour at alpha 0.45 over each fill)."""
    from PIL import Image

    swatch_colours = [ROBOT_COLOUR, PEOPLE_COLOUR, OBSTACLE_COLOUR, "black", "white", "#606060"]
    swatch_colours += [c for _, c in FAILURE_STYLES.values()]
    robot = np.asarray(to_rgb(ROBOT_COLOUR))
    trail = [tuple(0.45 * robot + 0.55 * np.asarray(to_rgb(c))) for c in [*NODE_COLOURS.values(), "white"]]
    w, h = first.size
    strip = np.zeros((8, w, 3), dtype=np.uint8)
    every = [np.asarray(to_rgb(c)) for c in swatch_colours] + [np.asarray(c) for c in trail]
    band = max(1, w // len(every))
    for i, c in enumerate(every):
        strip[:, i * band : (i + 1) * band] = (c * 255).round().astype(np.uint8)
    sample = np.concatenate([np.asarray(first), strip], axis=0)
    return Image.fromarray(sample, "RGB").quantize(colors=255, method=Image.Quantize.MEDIANCUT)


def run_gif(
    path,
    m: TopoMap,
    record: Mapping,
    frames: Sequence[Mapping],
    fps: float = 10,
    *,
    size: tuple[int, int] = GIF_SIZE,
) -> Path:
    """Write ``run.gif``: the run seen from above, one GIF frame per animation frame (640x480, time stamped).

    The frames are quantised one by one to one palette (the first frame's
    colours and those of the moving things), so a long run's frames are never
    all held as RGB images.

    Parameters
    ----------
    path : str or Path
        The GIF file to write (its directory is created).
    m : TopoMap
    record : mapping
        The navigation level's ``record()``: walls, radii, failures.
    frames : sequence of mappings
        The navigation level's ``frames()``: ``t``, ``robot`` (x, y, yaw),
        ``people`` [(x, y)], ``obstacles`` [rect].
    fps : float
        Frames per second of the GIF.
    size : (int, int)
        Pixels per frame (width, height).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        No frames, a non-positive ``fps``, or a malformed frame (named).
    """
    if not frames:
        raise ValueError("run_gif: no frames to animate")
    if not fps or fps <= 0:
        raise ValueError(f"run_gif: fps must be positive, not {fps!r}")
    from PIL import Image

    images = _frame_iter(m, record, frames, size=size)
    first = next(images)
    palette = _palette_image(first)
    indexed = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in (first, *images)]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    indexed[0].save(
        path, format="GIF", save_all=True, append_images=indexed[1:],
        duration=max(20, int(round(1000 / fps))), loop=0, optimize=False,
    )
    return path

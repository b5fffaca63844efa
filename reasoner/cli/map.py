"""``tacnav map``: check, draw, export and import map files."""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

FORMAT_NAMES = ("nav2-route", "tmap2", "pyrobosim")  # planning.formats.FORMATS (not imported: --help stays fast)

HELP = "check, draw, export (Nav2 route graph, tmap2, pyrobosim) and import map files"
DESCRIPTION = (
    "Work on map files without running anything. "
    "`tacnav map check FILE...` validates each map and prints every problem (FILE:LINE: element: problem), "
    "not only the first; `tacnav map show FILE -o map.png` draws the map as the run pictures do, with its "
    "objects and landmarks labelled; `tacnav map export MAP --format F -o FILE` writes a map as a Nav2 Route "
    "Server graph (GeoJSON), an LCAS tmap2 or a pyrobosim world; `tacnav map import FILE --format F -o MAP.yaml` "
    "reads one back as a tacnav map, validated as a map file is. What each format keeps and loses: "
    "docs/map-format.md. Exit code 0 on success, 2 for bad input (an invalid map, a file that cannot be "
    "read or written); nothing is written when the input is bad."
)


def add_arguments(p):
    sub = p.add_subparsers(dest="map_command", metavar="ACTION")
    c = sub.add_parser("check", help="validate map files, every problem of each",
                       description="Validate each map FILE and print every problem found on stderr, one line "
                                   "each (FILE:LINE: element: problem); a valid file is named on stdout with its "
                                   "size. Exit code 0 when every file is valid, 2 otherwise.")
    c.add_argument("files", nargs="+", metavar="FILE", help="a tacnav map file (YAML)")
    c.add_argument("--format", choices=FORMAT_NAMES, default=None,
                   help="the files are of this format, checked as `map import` reads them (the first problem)")
    s = sub.add_parser("show", help="draw a map to a PNG file",
                       description="Draw the map seen from above as trajectory.png draws it (areas by type, "
                                   "doors, node ids where legible), with every object and landmark labelled "
                                   "in its area.")
    s.add_argument("file", metavar="FILE", help="a tacnav map file (or a file of --format)")
    s.add_argument("-o", "--out", metavar="PNG", default=None, help="the picture to write (default: STEM.png here)")
    s.add_argument("--format", choices=FORMAT_NAMES, default=None, help="FILE is of this format, not a tacnav map")
    e = sub.add_parser("export", help="write a map as a Nav2 route graph, tmap2 or pyrobosim world",
                       description="Write the tacnav map MAP in another tool's format: nav2-route (a Nav2 Route "
                                   "Server GeoJSON graph), tmap2 (an LCAS topological_navigation map) or pyrobosim "
                                   "(a pyrobosim world file).")
    e.add_argument("map", metavar="MAP", help="a tacnav map file (YAML)")
    e.add_argument("--format", required=True, choices=FORMAT_NAMES, help="the format to write")
    e.add_argument("-o", "--out", metavar="FILE", default=None, help="the file to write (default: stdout)")
    i = sub.add_parser("import", help="read a Nav2 route graph, tmap2 or pyrobosim world as a tacnav map",
                       description="Read FILE of the given format, validate it as a tacnav map file is validated "
                                   "(one-line errors naming the element, and for YAML formats the line of FILE) and write it as a "
                                   "tacnav map (YAML). What the reading leaves out is noted on stderr.")
    i.add_argument("file", metavar="FILE", help="the file to read")
    i.add_argument("--format", required=True, choices=FORMAT_NAMES, help="the format of FILE")
    i.add_argument("-o", "--out", metavar="MAP", default=None, help="the map file to write (default: stdout)")
    p.set_defaults(_map_parser=p)


def _say(action: str, line: str) -> None:
    print(f"tacnav map {action}: {line}", file=sys.stderr)


def _write(path, text: str) -> None:
    """Write the whole text or nothing: a temporary file in the same folder, renamed."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent if str(path.parent) else ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _load(path, fmt):
    """The map of a file (a tacnav map, or a file of ``fmt``) and the import's notes."""
    from planning.formats import import_map
    from planning.map import load_map

    if fmt is None:
        return load_map(path), []
    return import_map(path, fmt)


def show_figure(m):
    """The figure ``map show`` draws: :func:`reasoner.run.pictures.map_figure`, objects and landmarks
    labelled in their areas."""
    from reasoner.run.pictures import map_figure

    fig = map_figure(m, title=f"map {m.name}: {m.graph.number_of_nodes()} areas")
    ax = fig.axes[0]
    for nid, a in m.graph.nodes(data=True):
        things = [f"\u25aa {o}" for o in a["objects"]] + [f"\u25b2 {lm}" for lm in a["landmarks"]]
        if not things:
            continue
        ax.text(a["x"], a["y"] - a["size"][1] / 2 + 0.15, "\n".join(things), fontsize=6, ha="center", va="bottom",
                color="#7a3b00", zorder=8, clip_on=True)
    return fig


def _check(args) -> int:
    from planning.errors import MapFormatError
    from planning.formats import check_map_file

    status = 0
    for f in args.files:
        if args.format:
            try:
                m, notes = _load(f, args.format)
                problems = []
            except MapFormatError as exc:
                problems = [str(exc)]
        else:
            problems = check_map_file(f)
            if not problems:
                from planning.map import load_map
                m = load_map(f)
        for p in problems:
            print(p, file=sys.stderr)
        if problems:
            status = 2
            print(f"{f}: {len(problems)} problem{'s' if len(problems) != 1 else ''}", file=sys.stderr)
        else:
            g = m.graph
            print(f"{f}: ok, map {m.name}: {g.number_of_nodes()} nodes, {g.number_of_edges()} arcs, "
                  f"{len(m.objects)} objects")
    return status


def main(args) -> int:
    from planning.errors import MapFormatError

    action = getattr(args, "map_command", None)
    if action is None:
        args._map_parser.print_help()
        return 2
    if action == "check":
        return _check(args)
    source = args.file if action in ("show", "import") else args.map
    fmt = args.format if action in ("show", "import") else None
    try:
        m, notes = _load(source, fmt)
    except MapFormatError as exc:
        _say(action, str(exc))
        return 2
    for note in notes:
        _say(action, f"note: {note}")
    try:
        if action == "show":
            out = Path(args.out) if args.out else Path(Path(source).name.split(".")[0] + ".png")
            fig = show_figure(m)
            fd, tmp = tempfile.mkstemp(suffix=".png", dir=out.parent if str(out.parent) else ".")
            os.close(fd)
            try:
                fig.savefig(tmp, format="png")
                os.replace(tmp, out)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
            print(f"wrote {out}")
            return 0
        if action == "export":
            from planning.formats import export_text

            text = export_text(m, args.format)
        else:
            from planning.formats import dump_map_yaml, map_to_dict

            text = dump_map_yaml(map_to_dict(m), comment=f"imported by tacnav map import from {source} "
                                                         f"({args.format})")
        if args.out is None:
            sys.stdout.write(text)
        else:
            _write(args.out, text)
            print(f"wrote {args.out}", file=sys.stderr)
    except OSError as exc:
        _say(action, f"cannot write {exc.filename or args.out}: {exc.strerror or exc}")
        return 2
    return 0

"""The path transformations: :mod:`planning.transforms` and the move operations of :mod:`planning.moves`."""

from __future__ import annotations

from planning import moves as pmoves
from planning import transforms

from .context import need_map
from .registry import DomainError, primitive


@primitive("common_subpath", "+Paths:paths, -Subpath:nodes", "det", "transform",
           "The longest initial subpath common to all the paths given.")
def common_subpath(ctx, paths):
    return list(transforms.common_subpath(paths))


@primitive("rectify_path", "+Path:path, -Subpaths:paths", "det", "transform",
           "Split the path into straight subpaths (no turns); consecutive ones share their end/start node.")
def rectify_path(ctx, path):
    return [list(p) for p in transforms.rectify_path(need_map(ctx), path)]


@primitive("path_to_end", "+Path:path, +Node:node, -Rest:path", "det", "transform",
           "The part of the path from Node (which must be on it) to its end.",
           errors=("existence_error(node, N) for an unknown node in Path",
                   "domain_error(oneof(Path), Node) for a Node not on the path"))
def path_to_end(ctx, path, node):
    return list(transforms.path_to_end(path, node))


@primitive("path_to_moves", "+Path:path, -Moves:moves", "det", "transform",
           "The shortest list of move operations (follow_to/3, turn_to/1) that describes the path.")
def path_to_moves(ctx, path):
    return pmoves.path_to_moves(need_map(ctx), path)


@primitive("describe_moves", "+Moves:moves, -Text:string", "det", "transform",
           "The moves as an English route description, e.g. \"Follow the corridor to the second corridor on the left, turn left, ...\".")
def describe_moves(ctx, moves):
    return pmoves.describe_moves(moves)


@primitive("moves_to_path", "+Start:node, +Facing:atom, +Moves:moves, -Path:path", "det", "transform",
           "Carry out the move operations from Start facing Facing (a neighbour or north/east/south/west).")
def moves_to_path(ctx, start, facing, moves):
    m = need_map(ctx)
    m.check_node(start)
    if facing not in pmoves.COMPASS and not m.graph.has_edge(start, facing):
        raise DomainError("facing", facing, f"facing {facing!r} is neither a neighbour of {start!r} nor a compass "
                                            f"direction ({', '.join(pmoves.COMPASS)})")
    return list(pmoves.moves_to_path(m, start, facing, moves))

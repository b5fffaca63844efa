"""The map primitives: what a strategy reads and believes about the building.

Each is a :mod:`planning.map` function of the same name, on the context's map
(see :func:`~reasoner.primitives.context.need_map`); those that change a belief
log it as a step.
"""

from __future__ import annotations

from planning import map as pmap

from .context import need_map
from .registry import FAIL, primitive


@primitive("node_get_type", "+Node:node, -Type:atom", "det", "map",
           "The node's type: corridor, open_space, room or cross.")
def node_get_type(ctx, node):
    return pmap.node_get_type(need_map(ctx), node)


@primitive("node_get_objects", "+Node:node, -Objects:nodes", "det", "map", "The objects the node holds.")
def node_get_objects(ctx, node):
    return pmap.node_get_objects(need_map(ctx), node)


@primitive("node_get_landmarks", "+Node:node, -Landmarks:nodes", "det", "map", "The landmarks of the node.")
def node_get_landmarks(ctx, node):
    return pmap.node_get_landmarks(need_map(ctx), node)


@primitive("node_get_geometry", "+Node:node, -Area:term", "det", "map",
           "The node's area as area(X, Y, DX, DY): its centre and its size in metres, as in the map file.")
def node_get_geometry(ctx, node):
    (x, y), (dx, dy) = pmap.node_get_geometry(need_map(ctx), node)
    return ("area", float(x), float(y), float(dx), float(dy))


@primitive("node_get_accessible_nodes", "+Node:node, -Nodes:nodes", "det", "map",
           "The neighbours reached through arcs believed accessible, sorted by id.")
def node_get_accessible_nodes(ctx, node):
    return pmap.node_get_accessible_nodes(need_map(ctx), node)


@primitive("arc_get_type", "+From:node, +To:node, -Type:atom", "det", "map", "The arc's type: open or door.")
def arc_get_type(ctx, a, b):
    return pmap.arc_get_type(need_map(ctx), a, b)


@primitive("arc_get_cost", "+From:node, +To:node, +Kind:cost_kind, -Cost:number", "det", "map",
           "One of the arc's costs: geometric, navigation or crowding (learned included).")
def arc_get_cost(ctx, a, b, kind):
    return pmap.arc_get_cost(need_map(ctx), a, b, kind)


@primitive("arc_get_crowding", "+From:node, +To:node, -Cost:number", "det", "map",
           "The arc's crowding cost: the map's prior plus what was learned.")
def arc_get_crowding(ctx, a, b):
    return pmap.arc_get_crowding(need_map(ctx), a, b)


@primitive("arc_add_failure_description", "+From:node, +To:node, +Description:term", "det", "map",
           "Store a time-stamped failure description (any term) on the arc; crowding ones teach its cost.")
def arc_add_failure_description(ctx, a, b, description):
    m = need_map(ctx)
    rec = pmap.arc_add_failure_description(m, a, b, description)
    ctx.emit(f"map: arc {a}-{b} failure {rec.term} recorded at {rec.time:.1f}s")


@primitive("arc_get_failure_descriptions", "+From:node, +To:node, -Descriptions:timed_terms", "det", "map",
           "The failure descriptions stored on the arc, oldest first, as Time-Description pairs.")
def arc_get_failure_descriptions(ctx, a, b):
    return [(r.time, r.term) for r in pmap.arc_get_failure_descriptions(need_map(ctx), a, b)]


@primitive("set_arc_inaccessible", "+From:node, +To:node", "det", "map",
           "Believe the arc inaccessible (recorded, so belief revision keeps it).")
def set_arc_inaccessible(ctx, a, b):
    pmap.set_arc_inaccessible(need_map(ctx), a, b)
    ctx.emit(f"map: arc {a}-{b} set inaccessible")


@primitive("set_arc_accessible", "+From:node, +To:node", "det", "map",
           "Believe the arc accessible again, forgetting earlier blocking records.")
def set_arc_accessible(ctx, a, b):
    pmap.set_arc_accessible(need_map(ctx), a, b)
    ctx.emit(f"map: arc {a}-{b} set accessible")


@primitive("arc_accessible", "+From:node, +To:node", "semidet", "map",
           "Succeeds if the arc is currently believed accessible, fails otherwise.")
def arc_accessible(ctx, a, b):
    return pmap.arc_accessible(need_map(ctx), a, b)


@primitive("revise_arcs_accessibility", "", "det", "map",
           "Recompute every arc's accessibility from its time-stamped records (belief revision).")
def revise_arcs_accessibility(ctx):
    changed = pmap.revise_arcs_accessibility(need_map(ctx))
    for a, b in changed:
        state = "accessible" if ctx.map.graph.edges[a, b]["accessible"] else "inaccessible"
        ctx.emit(f"map: revision made arc {a}-{b} {state}")


@primitive("object_location", "+Object:atom, -Node:node", "det", "map", "The node that holds the object.")
def object_location(ctx, obj):
    return pmap.object_location(need_map(ctx), obj)


@primitive("object_get_position", "+Object:atom, -Position:term", "semidet", "map",
           "The object's position point(X, Y) in metres; fails when the map gives it none.")
def object_get_position(ctx, obj):
    pos = pmap.object_get_position(need_map(ctx), obj)
    if pos is None:
        return FAIL
    return ("point", float(pos[0]), float(pos[1]))

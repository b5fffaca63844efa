"""The map primitives: what a strategy reads and believes about the building.

Each is a :mod:`planning.map` function of the same name, on the context's map
(see :func:`~reasoner.primitives.context.need_map`); those that change a belief
log it as a step.
"""

from __future__ import annotations

from planning import map as pmap

from .context import need_map
from .registry import FAIL, DomainError, Raw, primitive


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


@primitive("revise_arcs_accessibility", "-Revised:term", "det", "map",
           "Belief revision, as revise_arcs_accessibility/0; Revised lists what changed: arc(A, B, accessible|inaccessible), transit(Area, P, Q, blocked|open).")
@primitive("revise_arcs_accessibility", "", "det", "map",
           "Recompute every arc's and transit's belief from its time-stamped records (belief revision).")
def revise_arcs_accessibility(ctx):
    m = need_map(ctx)
    before = set(pmap.blocked_transits(m))
    changed = pmap.revise_arcs_accessibility(m)
    revisions = ctx.counters.setdefault("revisions", [])
    for a, b in changed:
        state = "accessible" if m.graph.edges[a, b]["accessible"] else "inaccessible"
        revisions.append({"at": round(m.now, 3), "arc": [a, b], "belief": state})
        ctx.emit(f"map: revision made arc {a}-{b} {state}")
    terms = [f"arc({a},{b},{r['belief']})" for (a, b), r in zip(changed, revisions[len(revisions) - len(changed):])]
    for area, p, q in sorted(before ^ set(pmap.blocked_transits(m))):
        state = "blocked" if (area, p, q) not in before else "open"
        revisions.append({"at": round(m.now, 3), "transit": [area, p, q], "belief": state})
        terms.append(f"transit({area},{p},{q},{state})")
        ctx.emit(f"map: revision made transit {p} - {area} - {q} {state}")
    return "[" + ",".join(terms) + "]"  # node ids are identifiers: plain atoms


@primitive("block_transit", "+Area:node, +Entry:node, +Exit:node, +Description:term", "det", "map",
           "Record a located obstacle in Area between its passages to Entry and Exit (e.g. crowding: it expires) and believe the transits it crosses blocked.")
@primitive("block_transit", "+Area:node, +Entry:node, +Exit:node", "det", "map",
           "Record a fixed obstacle inside Area between its passages to Entry (where the robot came in) and Exit (where it was heading): the transits through Area that cross it are believed blocked, its arcs stay accessible.")
def block_transit(ctx, area, frm, to, description="fixed_obstacle"):
    m = need_map(ctx)
    try:
        rec = pmap.block_transit(m, area, frm, to, description)
    except ValueError as exc:
        raise DomainError("transit", Raw(f"{area}-{frm}-{to}"), str(exc)) from None
    shown = ", ".join(f"{p}-{q}" for _, p, q in pmap.blocked_transits(m, area)) or "none"
    ctx.emit(f"map: obstacle {rec.term} in {area} between {frm} and {to} recorded at {rec.time:.1f}s "
             f"(blocked transits of {area}: {shown})")


@primitive("unblock_transit", "+Area:node, +Entry:node, +Exit:node", "det", "map",
           "Believe the transit through Area between Entry and Exit clear again, forgetting its earlier records.")
def unblock_transit(ctx, area, frm, to):
    m = need_map(ctx)
    try:
        pmap.unblock_transit(m, area, frm, to)
    except ValueError as exc:
        raise DomainError("transit", Raw(f"{area}-{frm}-{to}"), str(exc)) from None
    ctx.emit(f"map: transit {frm} - {area} - {to} cleared")


@primitive("transit_blocked", "+Area:node, +Entry:node, +Exit:node", "semidet", "map",
           "Succeeds if Area is believed blocked between its passages to Entry and Exit (a located obstacle).")
def transit_blocked(ctx, area, frm, to):
    try:
        return pmap.transit_blocked(need_map(ctx), area, frm, to)
    except ValueError as exc:
        raise DomainError("transit", Raw(f"{area}-{frm}-{to}"), str(exc)) from None


@primitive("area_get_blocked_transits", "+Area:node, -Pairs:term", "det", "map",
           "The transits through Area believed blocked, as P-Q pairs of its neighbours (P before Q), sorted.")
def area_get_blocked_transits(ctx, area):
    pairs = pmap.blocked_transits(need_map(ctx), area)
    return "[" + ",".join(f"{p}-{q}" for _, p, q in pairs) + "]"  # node ids are identifiers: plain atoms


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

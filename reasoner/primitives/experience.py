"""The experience primitives: what the map knows from earlier runs (and this one) about an arc.

Over :mod:`planning.experience`: the sessions loaded from the run's experience
store (``--experience FILE``) and what the run has seen so far (its navigation
history and the navigation failures the strategy queried). Without a store
they still count this run's own experience.
"""

from __future__ import annotations

import re

from planning import experience as pexp

from .context import need_map
from .registry import primitive

_IDENT = re.compile(r"^[a-z][a-zA-Z0-9_]*$")


def _now(ctx) -> dict:
    """This run's own experience so far: its navigation history and the failures the strategy queried."""
    history = ()
    if ctx.nav is not None:
        history = list(ctx.nav.query_navigation_history())
    return {"history": history, "failures": list(ctx.counters.get("failures") or ())}


def _pairs(counts: dict) -> str:
    return "[" + ",".join(f"{k}-{n}" for k, n in counts.items() if _IDENT.match(str(k))) + "]"


@primitive("query_experience", "+From:node, +To:node, -Stats:term", "det", "map",
           "What experience says about the arc, [passes-P, failures-F, by_kind-[Kind-N, ...], "
           "descriptions-[Kind-N, ...], last_seen-T]: P crossings of the arc by the stored sessions and this "
           "run, F navigation failures reported on it (by kind in by_kind), the failure descriptions the map "
           "holds on it by kind, T the simulated time of the latest evidence (negative: an earlier run) or none.")
def query_experience(ctx, a, b):
    m = need_map(ctx)
    st = pexp.arc_experience(m, a, b, **_now(ctx))
    seen = "none" if st["last_seen"] is None else repr(round(float(st["last_seen"]), 3))
    return (f"[passes-{st['passes']},failures-{sum(st['failures'].values())},by_kind-{_pairs(st['failures'])},"
            f"descriptions-{_pairs(st['descriptions'])},last_seen-({seen})]")


@primitive("arc_get_failure_probability", "+From:node, +To:node, -P:number", "det", "map",
           "The estimated probability that a navigation over the arc fails, Laplace-smoothed: "
           "(F + 1) / (P + F + 2) with P and F the passes and failures of query_experience/3; "
           "0.5 for an arc never tried.")
def arc_get_failure_probability(ctx, a, b):
    return pexp.failure_probability(need_map(ctx), a, b, **_now(ctx))


@primitive("arc_get_expected_crowding", "+From:node, +To:node, +Hour:number, -Crowding:number, -Count:number",
           "det", "map",
           "The crowding expected on the arc at Hour (hours after midnight, 0 =< Hour < 24; 9.5 is 09:30, in "
           "the bin of hour 9) and Count, the observations behind it (runs with a start_time and an "
           "experience store); the arc's crowding cost and 0 when that hour was never observed.")
@primitive("arc_get_expected_crowding", "+From:node, +To:node, -Crowding:number, -Count:number", "det", "map",
           "The same at the run's time of day (the scenario's start_time plus the simulated time); the arc's "
           "crowding cost and 0 when the run has no time of day.")
def arc_get_expected_crowding(ctx, a, b, hour=None):
    return pexp.expected_crowding(need_map(ctx), a, b, hour)

"""Fixtures shared by the tests: the process's engine, the IRST map, and the scripted navigation level
(``tests/scripted_nav.py``) pointed at by the engine."""

from __future__ import annotations

from pathlib import Path

import pytest

from planning import load_map
from scripted_nav import ScriptedNav

ROOT = Path(__file__).resolve().parent.parent
IRST = ROOT / "scenarios" / "maps" / "irst.yaml"


@pytest.fixture(scope="session")
def engine():
    """The process's embedded Prolog engine, every primitive registered."""
    from reasoner.bridge.engine import Engine

    return Engine.instance()


@pytest.fixture
def irst_map():
    """A fresh copy of the IRST map (scenarios/maps/irst.yaml)."""
    return load_map(IRST)


@pytest.fixture
def scripted(engine, irst_map):
    """A factory: ``scripted(**kw)`` is a :class:`ScriptedNav` on the IRST map (its arguments are
    ScriptedNav's but the map), with the engine pointed at both; the context is cleared afterwards."""

    def make(log=None, **kw):
        nav = ScriptedNav(irst_map, **kw)
        engine.set_context(map=irst_map, nav=nav, log=log)
        return nav

    yield make
    engine.set_context()

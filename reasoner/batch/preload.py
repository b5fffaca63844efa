"""What the batch's fork server imports once, so that each run process starts with it loaded.

A local batch starts its run processes from a ``multiprocessing`` fork server
(:mod:`reasoner.batch.pool`): the server imports this module, then forks one
fresh process per run. The modules below (numpy, networkx, PyYAML, pybullet,
the planning and navigation levels, the scenario loader) are about 0.25 s of
imports that a run no longer pays.

pyswip is **not** among them, and cannot be: importing pyswip initialises the
SWI-Prolog engine, which must be created in the run's own process, never
inherited through a fork. While this module loads, importing pyswip raises
ImportError, so a module that starts importing pyswip at load time is simply
left out of the preload (each run imports it itself) rather than smuggling an
engine into the server.
"""

from __future__ import annotations

import importlib
import sys

__all__ = ["MODULES", "FORBIDDEN", "loaded"]

#: Imported by the fork server, in this order (a module that fails to import is skipped).
MODULES = (
    "numpy", "networkx", "yaml", "planning", "planning.planners", "planning.transforms",
    "navlevel", "reasoner.run.scenario", "reasoner.run.runner", "reasoner.batch.worker",
)
#: Never imported by the fork server.
FORBIDDEN = ("pyswip",)


class _Refuse:
    """A meta-path finder that refuses the forbidden modules while the preload runs."""

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in FORBIDDEN:
            raise ImportError(f"{name} is not imported by the batch fork server (one engine per run)")
        return None


def _preload() -> tuple[str, ...]:
    done = []
    guard = _Refuse()
    sys.meta_path.insert(0, guard)
    try:
        for name in MODULES:
            try:
                importlib.import_module(name)
                done.append(name)
            except ImportError:
                pass
    finally:
        sys.meta_path.remove(guard)
    return tuple(done)


#: The modules actually preloaded.
loaded = _preload() if not any(m in sys.modules for m in FORBIDDEN) else ()

"""The commands' import of the CAD kernel (build123d, through `adapter.build`), with the garbage
collector paused.

In a fresh process the import makes some 300,000 objects (modules, classes, functions), all of which
live as long as the process: the collector's passes over them while they are made take 0.5 s of the
import's 3 s of CPU (measured: `python -c "import build123d"` against the same with `gc.disable()`
first), and every later full pass would walk them again. So the import runs with the collector off,
its cyclic garbage is collected in one pass (0.2 s; frozen, the tracebacks among it would keep the
caller's frames and their locals alive for good), and what it made is then frozen out of later
collections (`gc.freeze`), for good: a forked child (a batch's worker, a build's pictures) inherits
them frozen and does not copy their pages either. And what build123d imports only for what the build
never does is deferred (`DEFERRED`).

`import_cad` returns a `KernelImport`: whether OCCT's thread pool is still unstarted, which a
forked child that runs OCCT needs (`adapter.cad.parts_aside`).
"""

from __future__ import annotations

import gc
import importlib
import os
import sys
import types
from dataclasses import dataclass

DEFERRED = {"sklearn.cluster": ("DBSCAN",)}
"""Modules build123d imports at its own import for names the build never calls (DBSCAN: its
STL-to-B-rep primitive detection), with the names it takes: while build123d is imported they
stand in as `Deferred` callables, which import the real module at their first call. scikit-learn
and the scipy.stats it imports are 0.6 s of build123d's 2.5 s import (measured: CPU of `import
build123d` with and without); the build never loads them."""


class Deferred:
    """A stand-in for `module.name` that imports the module when called and calls the real
    thing (the one use build123d makes of DBSCAN)."""

    def __init__(self, module: str, name: str):
        self.module, self.name = module, name

    def __call__(self, *args, **kwargs):
        return getattr(importlib.import_module(self.module), self.name)(*args, **kwargs)


THREADS_DIR = "/proc/self/task"
"""Linux: one entry per thread of this process, named by its id."""


def thread_ids() -> frozenset[str] | None:
    """The ids of this process's threads (None where the platform does not list them)."""
    try:
        return frozenset(os.listdir(THREADS_DIR))
    except OSError:
        return None


@dataclass(frozen=True)
class KernelImport:
    """What `import_cad` knows of the CAD kernel it loaded: `threads`, the ids of this
    process's threads right after a fresh import (None when build123d was loaded before, or
    the platform does not list threads)."""

    threads: frozenset[str] | None

    def pool_unused(self) -> bool:
        """Whether OCCT's thread pool has not started in this process: no thread is newer than
        the import. The pool starts its threads at the first parallel operation (any boolean,
        validity check or mesh of build123d) and keeps them; a child forked after that waits
        forever for them in its own first parallel operation (only the parent has them)."""
        now = thread_ids()
        return self.threads is not None and now is not None and now <= self.threads


def import_cad() -> KernelImport:
    """Import `adapter.build` as the module docstring says; where build123d is imported
    already (a test session, a second call) it is a plain import."""
    if "build123d" in sys.modules:
        importlib.import_module("adapter.build")
        return KernelImport(None)
    enabled = gc.isenabled()
    gc.disable()
    stand_ins = _stand_in()
    try:
        importlib.import_module("adapter.build")
    finally:
        for module in stand_ins:  # from now on an import of it is the real one
            del sys.modules[module]
        # The import's cyclic garbage first (0.2 s): frozen, its tracebacks' frames would
        # keep the caller's frames, and every local they later hold (the built parts and
        # their manifold3d handles), alive for good.
        gc.collect()
        gc.freeze()
        if enabled:
            gc.enable()
    return KernelImport(thread_ids())


def _stand_in() -> list[str]:
    """Put the `DEFERRED` stand-ins in sys.modules (those not imported already)."""
    placed = []
    for module, names in DEFERRED.items():
        if module in sys.modules or module.split(".")[0] in sys.modules:
            continue
        stand_in = types.ModuleType(module, "stand-in while build123d is imported")
        for name in names:
            setattr(stand_in, name, Deferred(module, name))
        sys.modules[module] = stand_in
        placed.append(module)
    return placed

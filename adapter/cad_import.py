"""The commands' import of the CAD kernel (build123d, through `adapter.build`), with the garbage
collector paused.

In a fresh process the import makes some 300,000 objects (modules, classes, functions), all of
which live as long as the process: the collector's passes over them while they are made take
0.5 s of the import's 3 s of CPU (measured: `python -c "import build123d"` against the same
with `gc.disable()` first), and every later full pass would walk them again. So the import
runs with the collector off and what it made is then frozen out of later collections
(`gc.freeze`), for good: a forked child (a batch's worker, a build's pictures) inherits them
frozen and does not copy their pages either.
"""

from __future__ import annotations

import gc
import importlib
import sys


def import_cad() -> None:
    """Import `adapter.build` as the module docstring says; where build123d is imported
    already (a test session, a second call) it is a plain import."""
    if "build123d" in sys.modules:
        importlib.import_module("adapter.build")
        return
    enabled = gc.isenabled()
    gc.disable()
    try:
        importlib.import_module("adapter.build")
    finally:
        gc.freeze()
        if enabled:
            gc.enable()

"""`adapter.cad_import`: the commands' CAD import pauses the collector and freezes what it made
(a fresh process), defers scikit-learn (whose one use still works), and is a plain import
where the CAD is loaded already."""

from __future__ import annotations

import gc
import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.cad  # a fresh process imports build123d

PROBE = """
import gc, sys
from adapter.cad_import import import_cad
collections = []
gc.callbacks.append(lambda phase, info: phase == "stop" and collections.append(info))
import weakref
class Held:
    pass
def caller():
    held = Held()  # a local of the frame that imports, as a build's parts are later
    import_cad()
    return weakref.ref(held)
held = caller()
print(held() is None)
print(gc.get_freeze_count(), gc.isenabled(), len(collections), "adapter.build" in sys.modules)
print("sklearn" in sys.modules, "sklearn.cluster" in sys.modules, "scipy.stats" in sys.modules)
import numpy as np
from build123d import brep_from_stl
points = np.array([[0.0, 0.0], [0.1, 0.0], [5.0, 5.0], [5.1, 5.0]])
labels = brep_from_stl.DBSCAN(eps=0.5, min_samples=1).fit(points).labels_
from sklearn.cluster import DBSCAN
real = DBSCAN(eps=0.5, min_samples=1).fit(points).labels_
print(list(labels) == list(real), sorted(int(x) for x in set(labels)))
"""


def test_a_fresh_import_is_made_without_collections_and_frozen():
    done = subprocess.run(
        [sys.executable, "-c", PROBE], cwd=ROOT, capture_output=True, text=True, check=True
    )
    freed, first, deferred, called = done.stdout.splitlines()
    assert freed == "True"  # the import's frozen garbage keeps no caller's frame alive
    frozen, enabled, collections, imported = first.split()
    assert int(frozen) > 100_000  # the CAD's modules, classes and functions
    # one pass, after the import, for its cyclic garbage; none while it ran
    assert (enabled, collections, imported) == ("True", "1", "True")
    assert deferred == "False False False"  # scikit-learn and scipy.stats are not loaded
    assert called == "True [0, 1]"  # the stand-in calls the real DBSCAN, once needed


def test_where_the_cad_is_loaded_it_is_a_plain_import():
    import build123d  # noqa: F401

    from adapter.cad_import import import_cad

    before = gc.get_freeze_count()
    import_cad()
    assert gc.get_freeze_count() == before and gc.isenabled()


def test_a_build_sharing_the_cores_asks_for_one_blas_thread_unless_told(monkeypatch):
    from adapter.commands.build import _one_blas_thread

    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "3")  # the user's own setting stays
    _one_blas_thread()
    assert [os.environ[v] for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")] == ["1", "3"]
    assert os.environ["MKL_NUM_THREADS"] == "1"

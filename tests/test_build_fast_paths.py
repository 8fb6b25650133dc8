"""The build's fast paths against the plain ones.

`adapter.cad.parts_aside`: the arms and the phone dummy built in a forked child while the cradle
is built here give the very parts (B-rep bytes, joints, datum faces, volumes, meshes) the plain
path gives; the child is forked only while OCCT's thread pool is unstarted (a child forked after
the pool started hangs in its first boolean). The files a build with the child writes are
compared byte for byte with the session's plain build in tests/test_cad_export.py
(`test_rebuild_in_another_process_is_byte_identical_and_quiet`). The STEP assembly's solids
are handles on the built B-reps, not deep copies: the same bytes."""

from __future__ import annotations

import subprocess
import sys
import threading

import numpy as np
import pytest

from adapter.build import parts_aside
from adapter.cad_import import KernelImport, thread_ids
from tests.conftest import ROOT

pytestmark = pytest.mark.cad

PROBE = """
import sys
import numpy as np
from adapter.cad_import import import_cad
kernel = import_cad()
from adapter.build import PARTS_ASIDE_STAGE, parts_aside
from adapter.cad.arm import build_arm, reflecting_plane_pose
from adapter.cad.assembly import build_parts, tessellate_all
from adapter.cad.export import tessellate
from adapter.cad.parts_aside import brep_bytes, read_back, read_back_arm
from adapter.design import resolve
from adapter.profile import load_profile
print("unused at start", kernel.pool_unused())
design = resolve(load_profile("phones/mi_a2.yaml"))
aside = parts_aside(design, True, kernel)
built = build_parts(design, aside)
made_aside = sorted(built.meshes)
tessellate_all(built, tuple(built.meshes))
print("unused after the cradle", kernel.pool_unused(), aside.seconds > 0)
print("made aside", *made_aside)
same = []
for name in ("arm_front", "arm_back"):
    mine, theirs = read_back_arm(build_arm(built.dims, name[4:])), built.arms[name]
    same.append(brep_bytes(mine.part) == brep_bytes(theirs.part))
    same.append(mine.volume_mm3 == theirs.volume_mm3 and mine.part.label == theirs.part.label)
    for off in (-2.0, 0.0, 3.0):
        same.append(bool(np.array_equal(
            reflecting_plane_pose(mine, off), reflecting_plane_pose(theirs, off))))
    same.append([tuple(f.center()) for f in mine.datum_faces]
                == [tuple(f.center()) for f in theirs.datum_faces])
    mesh = tessellate(mine.part)
    same.append(np.array_equal(mesh.vertices, built.meshes[name].vertices)
                and np.array_equal(mesh.faces, built.meshes[name].faces))
from adapter.cad.phone_dummy import build_phone_dummy
phone = read_back(build_phone_dummy(design))
same.append(brep_bytes(phone) == brep_bytes(built.phone) and phone.label == built.phone.label)
same.append(np.array_equal(tessellate(phone).vertices, built.meshes["phone_dummy"].vertices))
print("same", *same)
"""


def test_parts_built_aside_are_the_parts_built_here():
    """In a fresh process (the only place the child may run OCCT): the child's arms and phone
    dummy against the same parts built here afterwards, read back the same way."""
    done = subprocess.run(
        [sys.executable, "-c", PROBE], cwd=ROOT, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    start, after, made, same = done.stdout.splitlines()
    assert start == "unused at start True"
    # the cradle's booleans started the pool: no child may be forked to run OCCT now
    assert after == "unused after the cradle False True"
    assert made == "made aside arm_back arm_front phone_dummy"
    assert same == "same " + " ".join(["True"] * 16)  # 7 per arm, 2 for the phone


def test_the_pool_guard_sees_any_thread_newer_than_the_import():
    kernel = KernelImport(thread_ids())
    assert kernel.pool_unused()
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait)
    worker.start()
    try:
        assert not kernel.pool_unused()  # as a started OCCT pool thread would be
    finally:
        stop.set()
        worker.join()
    assert KernelImport(thread_ids()).pool_unused()


def test_no_child_without_a_fresh_import_or_a_core_to_spare(mi_a2):
    design = mi_a2.design
    assert parts_aside(design, True, KernelImport(None)) is None  # CAD loaded before
    assert parts_aside(design, True, None) is None
    assert parts_aside(design, False, KernelImport(thread_ids())) is None
    # this test process has run booleans: its pool's threads are newer than any record
    assert parts_aside(design, True, KernelImport(frozenset({"1"}))) is None


def test_reading_back_is_stable(mi_a2):
    """The read-back parts the build uses are a fixed point of reading back: the same bytes
    wherever they are read again."""
    from adapter.cad.parts_aside import brep_bytes, read_back

    for name in ("arm_front", "phone_dummy"):
        part = mi_a2.built.solid(name)
        again = read_back(part)
        assert brep_bytes(again) == brep_bytes(part)
        assert again.label == part.label
        assert np.isclose(again.volume, part.volume, rtol=1e-12)


def test_the_step_assembly_of_handles_is_the_one_of_deep_copies(mi_a2, tmp_path):
    """`assembly_solids` places handles on the built B-reps; build123d's `moved` and
    `BuiltArm.placed` deep-copy them first: the same STEP bytes."""
    from adapter.cad.export import write_step
    from adapter.cad.geom import loc

    built = mi_a2.built
    copies = [built.assembled_cradle().moved(loc(np.eye(4)))]
    copies[0].label = "cradle"
    copies += [built.arms[f"arm_{n}"].placed(0.0) for n in ("front", "back")]
    copies.append(built.phone.moved(loc(np.eye(4))))
    copies[-1].label = "phone_dummy"
    handles = built.assembly_solids(0.0)
    assert [h.label for h in handles] == [c.label for c in copies]
    for handle, name in zip(handles[1:3], ("arm_front", "arm_back"), strict=True):
        part = built.arms[name].part.wrapped
        assert handle.wrapped.IsPartner(part)  # the built B-rep itself, placed
        assert not copies[1 if name == "arm_front" else 2].wrapped.IsPartner(part)  # a copy
    write_step(copies, tmp_path / "copies.step")
    write_step(handles, tmp_path / "handles.step")
    assert (tmp_path / "copies.step").read_bytes() == (tmp_path / "handles.step").read_bytes()


def _model_of_poses(built, poses):
    """A stiffness model that reports what it was given: a digest of the mirrors' poses."""
    import hashlib
    import pickle

    from adapter.checks import Check

    digest = hashlib.sha256(pickle.dumps(poses)).hexdigest()
    return [Check("structure.poses", True, digest, "the gate's poses at the design b_m")], None


def test_the_model_started_before_the_gate_gets_the_gates_poses(mi_a2):
    """`start_structure` (forked as soon as the parts are tessellated) hands the model the
    poses the gate reads at the design b_m, and its checks land where the gate's own would."""
    import hashlib
    import pickle

    from adapter.gate.run import start_gate, start_structure

    model = start_structure(mi_a2.built, True, _model_of_poses)
    assert model.in_child or not model.pid  # forked where the platform forks
    gate = start_gate(mi_a2.built, [], structure=model).result()
    names = [c.name for c in gate.checks]
    plain = [c.name for c in mi_a2.gate.checks if not c.name.startswith("structure.")]
    assert names == [*plain[:-1], "structure.poses", plain[-1]]  # before print.parts
    (check,) = [c for c in gate.checks if c.name == "structure.poses"]
    assert check.value == hashlib.sha256(pickle.dumps(gate.poses[0.0])).hexdigest()
    assert gate.seconds["structure"] > 0

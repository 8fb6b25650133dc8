"""The arms and the phone dummy built, and tessellated, in a forked child while the build makes
the cradle: the cradle's booleans are most of the parts stage and the second core is otherwise
idle then (a single build; `adapter.forked`).

The child runs the same builders as `build_parts` and sends each solid back as OCCT's binary
B-rep (`BinTools`), with its label, its B-rep volume and its mesh (the vertex and face arrays).
The binary B-rep keeps every coordinate as the double it was, but reading it rebuilds each
surface's frame from its axis and x direction (`gp_Ax3`), which can flip the sign of a zero
(`(-0.,1.,0.)` in the STEP text) or move a last bit. So the parts are always used as read
back from their B-rep (`read_back`), wherever they were built: in the child (its mesh made
from the read-back solid there) or here (`build_parts` without a child), and a build writes
the same bytes either way (tests/test_build_fast_paths.py, tests/test_cad_export.py). Each arm's
datum faces and reflecting-plane joint are made again on the read-back B-rep by the builder's
own rule (`reflecting_joint`), its dims are this process's own.

OCCT's thread pool does not survive a fork: a child forked after this process has run a
parallel boolean waits forever for the pool's threads, which only the parent has. So the child
is forked only while the pool has not started (`adapter.cad_import.KernelImport.pool_unused`:
no thread of this process is newer than the CAD import), i.e. before the build's first
boolean in a fresh process; otherwise the parts are all built here.
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np
import trimesh
from build123d import Solid
from OCP.BinTools import BinTools, BinTools_FormatVersion
from OCP.TopoDS import TopoDS_Shape

from adapter.cad.arm import BuiltArm, build_arm, reflecting_joint
from adapter.cad.export import tessellate
from adapter.cad.phone_dummy import build_phone_dummy
from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.forked import Forked
from adapter.sizing.parts import PartDims, resolve_dims

ASIDE_PARTS = (*(f"arm_{n}" for n in CAMERA_NAMES), "phone_dummy")
"""The parts the child builds: all but the cradle (the longest, built here meanwhile)."""


@dataclass(frozen=True)
class SentPart:
    """One part as it crosses from the child: its B-rep (`BinTools`, no triangulation), label,
    its B-rep volume (mm^3) and its mesh's arrays (build frame, mm)."""

    brep: bytes
    label: str
    volume_mm3: float
    vertices: np.ndarray
    faces: np.ndarray


def brep_bytes(shape: Solid) -> bytes:
    """The solid's B-rep in OCCT's binary format, without triangulations."""
    out = io.BytesIO()
    BinTools.Write_s(
        shape.wrapped, out, False, False, BinTools_FormatVersion.BinTools_FormatVersion_CURRENT
    )
    return out.getvalue()


def solid_from_brep(data: bytes) -> Solid:
    """The solid written by `brep_bytes`."""
    shape = TopoDS_Shape()
    BinTools.Read_s(shape, io.BytesIO(data))
    return Solid(shape)


def read_back(part: Solid) -> Solid:
    """`part` written as binary B-rep and read back (see the module docstring), its label kept."""
    out = solid_from_brep(brep_bytes(part))
    out.label = part.label
    return out


def read_back_arm(arm: BuiltArm) -> BuiltArm:
    """`arm` on its read-back B-rep: datum faces and joint made again on it; the volume stays
    the built solid's."""
    part = read_back(arm.part)
    return BuiltArm(arm.name, arm.dims, part, reflecting_joint(part, arm.dims), arm.volume_mm3)


def _sent(part: Solid, volume_mm3: float) -> SentPart:
    data = brep_bytes(part)
    mesh = tessellate(solid_from_brep(data))  # the mesh of the solid the parent will read
    return SentPart(data, part.label, volume_mm3, np.asarray(mesh.vertices), np.asarray(mesh.faces))


def made_aside(design: ResolvedDesign) -> dict[str, SentPart]:
    """In the child: the arms and the phone dummy, built and tessellated (`ASIDE_PARTS`)."""
    dims = resolve_dims(design)
    out = {}
    for n in CAMERA_NAMES:
        arm = build_arm(dims, n)
        out[arm.name] = _sent(arm.part, arm.volume_mm3)
    phone = build_phone_dummy(design)
    out["phone_dummy"] = _sent(phone, 0.0)  # the dummy's volume is never asked for
    return out


def _received(sent: SentPart) -> Solid:
    part = solid_from_brep(sent.brep)
    part.label = sent.label
    return part


def received_arm(sent: SentPart, name: str, dims: PartDims) -> BuiltArm:
    """The `BuiltArm` of a sent arm, on this process's `dims`."""
    d = dims.arms[name.removeprefix("arm_")]
    part = _received(sent)
    return BuiltArm(name, d, part, reflecting_joint(part, d), sent.volume_mm3)


def received_mesh(sent: SentPart) -> trimesh.Trimesh:
    """The sent part's mesh, as `tessellate` made it (already processed there)."""
    return trimesh.Trimesh(sent.vertices, sent.faces, process=False)


class PartsAside:
    """The child building `ASIDE_PARTS` (see the module docstring), started at once; where the
    platform does not fork they are built in `result`."""

    def __init__(self, design: ResolvedDesign):
        self._job = Forked(made_aside, design)

    def cancel(self) -> None:
        """Stop the child if it still runs (nothing once `result` has returned)."""
        self._job.cancel()

    @property
    def seconds(self) -> float:
        """The child's run time, once `result` has returned."""
        return self._job.seconds

    def result(
        self, dims: PartDims
    ) -> tuple[dict[str, BuiltArm], Solid, dict[str, trimesh.Trimesh]]:
        """(arms, phone dummy, their meshes by part name) on this process's `dims`. Raises
        what the builders raised (ValueError for a failed boolean)."""
        sent = self._job.result()
        arms = {n: received_arm(sent[n], n, dims) for n in ASIDE_PARTS if n != "phone_dummy"}
        meshes = {n: received_mesh(sent[n]) for n in ASIDE_PARTS}
        return arms, _received(sent["phone_dummy"]), meshes

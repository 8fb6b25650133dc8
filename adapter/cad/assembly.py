"""Build every part from the resolved design, place them (assembled pose for any slider
offset, print pose on the bed) and tessellate each once.

Frames: each part is built in its own frame (cradle and phone dummy: the phone frame; arms:
their camera frame K); `part2phone(name, offset)` places it in the phone frame and
`part2print[name]` lays it on z = 0 in its print orientation.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass, field

import manifold3d
import numpy as np
import trimesh
from build123d import Solid
from OCP.TopoDS import TopoDS_Shape

from adapter.cad.arm import BuiltArm, build_arm, print2part_arm
from adapter.cad.assembled_seat import with_tongue_deflected
from adapter.cad.cradle import build_cradle, print2part_cradle
from adapter.cad.export import tessellate, transformed
from adapter.cad.geom import loc
from adapter.cad.parts_aside import PartsAside, read_back, read_back_arm
from adapter.cad.phone_dummy import build_phone_dummy
from adapter.cad.validity import to_manifold
from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.errors import CheckFailed
from adapter.sizing.parts import PartDims, resolve_dims
from adapter.sizing.seat import PRELOAD_INTERFERENCE_MM

PRINTED_PARTS = ("cradle", "arm_front", "arm_back")
BED_GAP_MM = 10.0
"""Gap between parts on the 3MF plate (and to the bed's edge): room for a brim."""

FDM_OVERHANG_LIMIT_DEG = 55.0
"""Steepest overhang (from vertical) taken as printable without supports: PrusaSlicer's auto
threshold is about 60 deg at 0.2 mm layers; 55 leaves some margin."""


def supports(name: str, design: ResolvedDesign) -> tuple[bool, str]:
    """Whether a printed part needs supports in its print orientation, and why."""
    if name == "cradle":
        return False, (
            "prints on its bed-side wall: plates, end wall, rail webs and the tripod web and "
            "foot stand up; the far wall, windows, nut slot and the tripod screw's 7 mm hole "
            "are bridges under 25 mm"
        )
    beta = design.mirror_angle_deg
    # the pocket's near wall; the pads' and the floor flexures' undersides (seat-parallel)
    wall, under = beta, 90.0 - beta
    steepest = max(wall, under)
    need = steepest > FDM_OVERHANG_LIMIT_DEG
    return need, (
        f"prints on its flat back, pocket up; steepest overhangs: the pocket's near "
        f"wall at {wall:.0f} deg and the datum pads' ({design.mirror_lip_mm:g} mm) and the "
        f"springs' and latch's undersides at {under:.0f} deg from vertical "
        f"(limit {FDM_OVERHANG_LIMIT_DEG:g})"
    )


@dataclass
class BuiltAdapter:
    """All parts of one adapter, built and tessellated (build frames)."""

    design: ResolvedDesign
    dims: PartDims
    cradle: Solid
    arms: dict[str, BuiltArm]
    phone: Solid
    meshes: dict[str, trimesh.Trimesh] = field(default_factory=dict)
    _assembled_cradle: Solid | None = field(default=None, init=False, repr=False)
    _manifolds: dict = field(default_factory=dict, init=False, repr=False)
    _volumes: dict = field(default_factory=dict, init=False, repr=False)

    def solid(self, name: str) -> Solid:
        if name == "cradle":
            return self.cradle
        if name == "phone_dummy":
            return self.phone
        return self.arms[name].part

    def volume_mm3(self, name: str) -> float:
        """The part's B-rep volume (mm^3), computed once per solid (the print checks, the
        written files' checks and the report each ask for it; 30 ms a time for the cradle)."""
        solid = self.solid(name)
        cached = self._volumes.get(name)
        if cached is None or cached[0] is not solid:  # a solid replaced since: computed anew
            cached = (solid, solid.volume)
            self._volumes[name] = cached
        return cached[1]

    def genus(self, name: str) -> int:
        """The designed genus of a printed part."""
        if name == "cradle":
            return self.dims.cradle.genus
        return self.arms[name].dims.genus

    def part2phone(self, name: str, slider_offset_mm: float = 0.0) -> np.ndarray:
        if name in ("cradle", "phone_dummy"):
            return np.eye(4)
        return self.arms[name].dims.arm2phone(slider_offset_mm)

    def part2print(self, name: str) -> np.ndarray:
        """Build frame -> print frame: on z = 0, centred on x = y = 0."""
        if name == "cradle":
            base = print2part_cradle(self.dims)
        else:
            base = print2part_arm(self.arms[name].dims)
        lo, hi = transformed(self.meshes[name], base).bounds
        shift = np.eye(4)
        shift[:3, 3] = (-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2])
        return shift @ base

    def placed_meshes(
        self, slider_offset_mm: float, with_phone: bool = True
    ) -> dict[str, trimesh.Trimesh]:
        names = [*PRINTED_PARTS, "phone_dummy"] if with_phone else list(PRINTED_PARTS)
        return {n: transformed(self.meshes[n], self.part2phone(n, slider_offset_mm)) for n in names}

    def manifold(self, name: str) -> manifold3d.Manifold:
        """The part's mesh (build frame) as a manifold3d solid (`to_manifold`), converted once
        per mesh: the gate's checks ask for each part at every slider offset."""
        mesh = self.meshes[name]
        cached = self._manifolds.get(name)
        if cached is None or cached[0] is not mesh:  # a mesh replaced since: convert anew
            cached = (mesh, to_manifold(mesh))
            self._manifolds[name] = cached
        return cached[1]

    def placed_manifolds(
        self, slider_offset_mm: float, with_phone: bool = True
    ) -> dict[str, manifold3d.Manifold]:
        """`placed_meshes` as manifold3d solids: each part's `manifold` moved to its place."""
        names = [*PRINTED_PARTS, "phone_dummy"] if with_phone else list(PRINTED_PARTS)
        return {
            n: self.manifold(n).transform(self.part2phone(n, slider_offset_mm)[:3, :4])
            for n in names
        }

    def assembly_solids(self, slider_offset_mm: float = 0.0) -> list[Solid]:
        """Labelled solids in the phone frame as assembled, the phone dummy included: the
        cradle's spring tongue bent back by the phone (`assembled_cradle`)."""
        same = loc(np.eye(4)).wrapped
        out = [handle(self.assembled_cradle().wrapped.Moved(same), "cradle")]
        for n in CAMERA_NAMES:
            arm = self.arms[f"arm_{n}"]
            place = loc(arm.dims.arm2phone(slider_offset_mm)).wrapped
            out.append(handle(arm.part.wrapped.Located(place), arm.name))
        out.append(handle(self.phone.wrapped.Moved(same), "phone_dummy"))
        return out

    def assembled_cradle(self) -> Solid:
        """The cradle with a nominal phone in: its spring tongue deflected by the designed
        preload (`adapter.cad.assembled_seat`), so it touches the phone dummy instead of
        reaching into it; the printed cradle (`cradle`) has the free tongue. Raises
        CheckFailed (print.solid) if the booleans do not give one solid."""
        seat = self.dims.cradle.seat
        if seat is None or seat.tongue is None:
            return self.cradle
        if self._assembled_cradle is None:  # 0.5-0.8 s of booleans: made once per build
            try:
                self._assembled_cradle = with_tongue_deflected(
                    self.cradle, seat.tongue, PRELOAD_INTERFERENCE_MM
                )
            except ValueError as exc:  # a boolean that did not give one solid
                raise CheckFailed(
                    [f"print.solid: {exc} (target one valid solid per part, as assembled)"]
                ) from exc
        return self._assembled_cradle


def handle(shape: TopoDS_Shape, label: str) -> Solid:
    """A labelled build123d handle on `shape`, a located view of a built part's B-rep (what
    `moved` and `BuiltArm.placed` give, without their deep copy of the whole B-rep, which
    `moved` then throws away: 0.3-0.4 s a build for the cradle and the phone)."""
    out = Solid.cast(shape)
    out.label = label
    return out


def build_parts(design: ResolvedDesign, aside: PartsAside | None = None) -> BuiltAdapter:
    """Build (not yet tessellate) every part; with `aside` (a child started on the same
    design) the cradle is built here while the child builds and tessellates the others, whose
    meshes come with them (`adapter.cad.parts_aside`). Raises ProfileError for sizes that
    cannot be met and ValueError for a failed boolean."""
    dims = resolve_dims(design)
    if aside is not None:
        cradle = build_cradle(dims)
        arms, phone, meshes = aside.result(dims)
        return BuiltAdapter(design, dims, cradle, arms, phone, meshes)
    # read back from their binary B-rep as the child's are, so both ways give the same bytes
    arms = {f"arm_{n}": read_back_arm(build_arm(dims, n)) for n in CAMERA_NAMES}
    phone = read_back(build_phone_dummy(design))
    return BuiltAdapter(design, dims, build_cradle(dims), arms, phone)


def tessellate_all(built: BuiltAdapter, skip: Collection[str] = ()) -> None:
    """Tessellate every part once, in its build frame; those in `skip` are tessellated
    already (their meshes made with them, `build_parts` with `aside`)."""
    for n in (*PRINTED_PARTS, "phone_dummy"):
        if n not in skip:
            built.meshes[n] = tessellate(built.solid(n))


def bed_layout(
    sizes: dict[str, tuple[float, float]], bed_xy_mm: tuple[float, float]
) -> dict[str, tuple[float, float]] | None:
    """Centres (x, y) of parts of the given footprints on the bed, in rows, left to right,
    `BED_GAP_MM` apart; None if they do not fit."""
    bx, by = bed_xy_mm
    x, y, row_h = BED_GAP_MM, BED_GAP_MM, 0.0
    out = {}
    for name, (sx, sy) in sizes.items():
        if x + sx > bx - BED_GAP_MM and x > BED_GAP_MM:
            x, y, row_h = BED_GAP_MM, y + row_h + BED_GAP_MM, 0.0
        if x + sx > bx - BED_GAP_MM or y + sy > by - BED_GAP_MM:
            return None
        out[name] = (x + sx / 2, y + sy / 2)
        x += sx + BED_GAP_MM
        row_h = max(row_h, sy)
    return out

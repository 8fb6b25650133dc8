"""Small build123d helpers shared by the part builders: boxes between corners, locations
from 4x4 matrices, batched booleans, and the screw clamp (boss + cutters)."""

from __future__ import annotations

import contextlib
import os
import sys

import numpy as np
from build123d import (
    Align,
    Box,
    Circle,
    Cylinder,
    Face,
    Location,
    Plane,
    Pos,
    Rectangle,
    RectangleRounded,
    Shape,
    Shell,
    Sketch,
    SlotOverall,
    Solid,
    Vector,
    Wire,
)
from OCP.BOPAlgo import BOPAlgo_GlueShift
from OCP.BRepAlgoAPI import BRepAlgoAPI_BooleanOperation, BRepAlgoAPI_Cut, BRepAlgoAPI_Fuse
from OCP.collections import List_TopoDS_Shape
from OCP.ShapeFix import ShapeFix_Solid
from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain
from OCP.TopoDS import TopoDS_Shape

from adapter.sizing.parts import CUTTER_OVERLAP_MM, ClampDims

MIN = (Align.MIN, Align.MIN, Align.MIN)


def box(lo, hi) -> Solid:
    """A box between corners `lo` and `hi` (mm) in the current frame."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    size = hi - lo
    if np.any(size <= 0):
        raise ValueError(f"empty box {lo} .. {hi}")
    return Pos(*lo) * Box(*size, align=MIN)


ROUND_END_TOLERANCE_MM = 1e-6
"""A corner radius within this of half the short side makes a fully rounded end (a circle or a
stadium): `RectangleRounded` needs the sides strictly longer than twice the radius."""


def rounded_rectangle(width_mm: float, height_mm: float, radius_mm: float) -> Sketch:
    """A width x height rectangle, centred, with corners of `radius_mm` (0: sharp; half the
    short side: a stadium, or a circle if square). Raises ValueError for a larger radius."""
    short = min(width_mm, height_mm)
    if radius_mm <= 0:
        return Rectangle(width_mm, height_mm)
    if radius_mm > short / 2 + ROUND_END_TOLERANCE_MM:
        raise ValueError(f"corner radius {radius_mm} mm > half of {short} mm")
    if radius_mm < short / 2 - ROUND_END_TOLERANCE_MM:
        return RectangleRounded(width_mm, height_mm, radius_mm)
    if abs(width_mm - height_mm) <= 2 * ROUND_END_TOLERANCE_MM:
        return Circle(short / 2)
    return SlotOverall(max(width_mm, height_mm), short, rotation=0 if width_mm > height_mm else 90)


def loc(matrix: np.ndarray) -> Location:
    """The Location of a rigid 4x4 transform (rotation columns x, y, z and translation)."""
    m = np.asarray(matrix, float)
    return Location(Plane(origin=tuple(m[:3, 3]), x_dir=tuple(m[:3, 0]), z_dir=tuple(m[:3, 2])))


def frame(origin, x_dir, y_dir) -> np.ndarray:
    """4x4 with the given origin and x, y axes (z = x cross y)."""
    out = np.eye(4)
    x, y = np.asarray(x_dir, float), np.asarray(y_dir, float)
    out[:3, 0], out[:3, 1], out[:3, 2] = x, y, np.cross(x, y)
    out[:3, 3] = origin
    return out


def one_solid(shape: Shape, what: str) -> Solid:
    """The single solid of a boolean result; raises ValueError if there is not exactly one."""
    solids = shape.solids()
    if len(solids) != 1:
        raise ValueError(f"{what}: the boolean gave {len(solids)} solids, not 1")
    return solids[0]


def _shape_list(shapes) -> List_TopoDS_Shape:
    out = List_TopoDS_Shape()
    for s in shapes:
        out.Append(s.wrapped)
    return out


def unify_faces(shape: TopoDS_Shape) -> Shape:
    """`shape` with the faces (and edges) that lie on one surface merged into one, as
    build123d's `clean()`, without its record of what became of each sub-shape."""
    upgrader = ShapeUpgrade_UnifySameDomain(shape, True, True, True)
    upgrader.AllowInternalEdges(False)
    try:
        upgrader.Build()
    except Exception:  # noqa: BLE001 - OCP gives OCCT's failures no common base class
        return Shape.cast(shape)  # as build123d does: the uncleaned shape is still right
    return Shape.cast(upgrader.Shape())


def boolean(
    op: BRepAlgoAPI_BooleanOperation, base: Shape, tools: list[Shape], glue: bool = False
) -> Shape:
    """`base` (op) all `tools` in one OCCT boolean on both cores, then `unify_faces`. The
    same result as build123d's `base.cut(*tools).clean()` (or fuse) at less cost: no history
    of the sub-shapes is kept (nothing reads it) and the result is cleaned once, not twice.
    `glue` (OCCT's partial gluing, `BOPAlgo_GlueShift`) is only for tools that touch the base
    or each other along coinciding faces and do not cross any face: it skips the face/face
    intersections, and gives a wrong result if a tool does cross one."""
    op.SetArguments(_shape_list([base]))
    op.SetTools(_shape_list(tools))
    op.SetRunParallel(True)
    op.SetToFillHistory(False)
    if glue:
        op.SetGlue(BOPAlgo_GlueShift)
    op.Build()
    if not op.IsDone():
        raise ValueError("the boolean failed")
    return unify_faces(op.Shape())


def fuse_all(base: Shape, tools: list[Shape], what: str) -> Solid:
    """One batched fuse (much faster than sequential ones)."""
    return one_solid(boolean(BRepAlgoAPI_Fuse(), base, tools), what) if tools else base


def cut_all(base: Shape, tools: list[Shape], what: str) -> Solid:
    """One batched cut."""
    return one_solid(boolean(BRepAlgoAPI_Cut(), base, tools), what) if tools else base


def clamp_solids(
    c: ClampDims,
    clamp2part: np.ndarray,
    boss_y: tuple[float, float] | None = None,
    hole_from_mm: float | None = None,
) -> tuple[Solid, list[Solid]]:
    """(boss, cutters) of a screw clamp placed by `clamp2part` (see `ClampDims` for the clamp
    frame). `boss_y` overrides the boss's extent along the clamp's y axis; `hole_from_mm` starts
    the screw's hole at that clamp x instead of through the wall (a shoe takes the tip)."""
    ov = CUTTER_OVERLAP_MM
    start = -ov if hole_from_mm is None else hole_from_mm
    y0, y1 = boss_y if boss_y is not None else (-c.boss_half_y_mm, c.boss_half_y_mm)
    boss = box((c.wall_mm - ov, y0, -c.boss_half_z_mm), (c.boss_length_mm, y1, c.boss_half_z_mm))
    along_x = Location(Plane(origin=(0, 0, 0), x_dir=(0, 1, 0), z_dir=(1, 0, 0)))
    cutters: list[Solid] = []
    if c.kind == "nut":
        cutters.append(
            along_x
            * Pos(0, 0, start)
            * Cylinder(
                c.screw_hole_mm / 2,
                c.boss_length_mm + ov - start,
                align=(Align.CENTER, Align.CENTER, Align.MIN),
            )
        )
        cutters.append(
            box(
                (c.nut_slot_x_mm[0], y0 - ov, -c.nut_slot_width_mm / 2),
                (c.nut_slot_x_mm[1], c.nut_slot_reach_mm, c.nut_slot_width_mm / 2),
            )
        )
    else:
        x_ins = c.boss_length_mm - c.insert_length_mm
        if x_ins + ov > start:  # else the insert's hole opens straight into the shoe's slot
            cutters.append(
                along_x
                * Pos(0, 0, start)
                * Cylinder(
                    c.screw_hole_mm / 2,
                    x_ins + ov - start,
                    align=(Align.CENTER, Align.CENTER, Align.MIN),
                )
            )
        cutters.append(
            along_x
            * Pos(0, 0, x_ins)
            * Cylinder(
                c.insert_hole_mm / 2,
                c.insert_length_mm + ov,
                align=(Align.CENTER, Align.CENTER, Align.MIN),
            )
        )
    place = loc(clamp2part)
    return place * boss, [place * t for t in cutters]


def mouth_chamfer(
    lo_xy: tuple[float, float], hi_xy: tuple[float, float], z_face: float, into: float, c: float
) -> Solid:
    """Cutter of a 45 deg chamfer `c` wide round the mouth of the rectangular opening lo_xy..hi_xy
    where it meets the face z = `z_face` (the part lies on the `into` side, +-1 along z): a
    tapered block from past the face (grown by c) to `c` inside it (the opening's own size)."""
    ov = CUTTER_OVERLAP_MM
    g = c + ov
    w, h = hi_xy[0] - lo_xy[0] + 2 * g, hi_xy[1] - lo_xy[1] + 2 * g
    centre = ((lo_xy[0] + hi_xy[0]) / 2, (lo_xy[1] + hi_xy[1]) / 2, z_face - into * ov)
    start = Plane(origin=centre, x_dir=(1, 0, 0), z_dir=(0, 0, into))
    return frustum(start, (w, h), (w - 2 * g, h - 2 * g), g)


def frustum(
    base: Plane, base_size: tuple[float, float], top_size: tuple[float, float], height: float
) -> Solid:
    """A rectangular frustum: a `base_size` rectangle (along `base`'s x, y; mm) centred on
    `base`'s origin, a `top_size` one `height` along its normal, joined by four planar faces.
    The same solid as a tapered extrusion, whose sides OCCT makes B-spline surfaces: a cutter
    with them costs a boolean a third more than with planes. Raises ValueError if the faces
    do not close a solid."""

    def corners(size: tuple[float, float], z: float) -> list[Vector]:
        w, h = size[0] / 2, size[1] / 2
        return [base.from_local_coords((x, y, z)) for x, y in ((-w, -h), (w, -h), (w, h), (-w, h))]

    a, b = corners(base_size, 0.0), corners(top_size, height)
    faces = [Face(Wire.make_polygon(a, close=True)), Face(Wire.make_polygon(b, close=True))]
    for i in range(4):
        j = (i + 1) % 4
        faces.append(Face(Wire.make_polygon([a[i], a[j], b[j], b[i]], close=True)))
    fix = ShapeFix_Solid(Solid(Shell(faces)).wrapped)  # orients the shell outward
    fix.Perform()
    out = Solid(fix.Solid())
    if not out.volume > 0:
        raise ValueError(f"frustum {base_size} -> {top_size} over {height} mm is not a solid")
    return out


@contextlib.contextmanager
def native_stderr_silenced():
    """Silence the C libraries' own writes to stderr (fd 2) for the block: OCCT's font manager
    starts fontconfig on the first text, and Debian's fontconfig warns about its own sample
    configuration on every start, which would break `--quiet`. Python's sys.stderr is kept."""
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)

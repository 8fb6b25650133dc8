"""Sizes of the plate doublers (phone frame, mm): a slab on each plate's outer face in front of
its rail's box, under the arm. Pure arithmetic.

A plate is a 2 mm wall between its rail and the side walls. The rail's foot and box hand the
rail's moment to the datum side wall behind the carriage's wedge face (away from the camera);
in front of it the plate was bare, and where the plate is narrow (a view cut-back, a spring
tongue's slot or a keep-out notch in the datum wall leave a strip of it) its bending took much
of the strain energy (the Pixel 8's back plate: 43 %, most of it in the strip between the
tongue's slot and the cut-back, by the datum wall). The doubler thickens that strip: from the
box's end (a `RAIL_BOX_CLEARANCE_MM` short of the wedge face) toward the camera up to the view
cut-back, the reflected view's lower face (the cut-back's line, at every height) and the camera's
ray bundle; from the bed face across the plate up to the first keep-out (the spring tongue, the
screen relief, a window) or the far wall; as high as `PLATE_DOUBLER_HEIGHT_MM` and a clearance
under every piece of the arm's swept volume over it (`arm_envelope`).

It is a prism along the phone's x standing on the bed face (the cradle prints on that side
wall): every layer rests on the one below, so it prints without supports; it lies on solid
plate (off the windows, the tongue's slot and the relief), so it opens nothing and the genus is
unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from adapter.design import CameraName, ResolvedDesign
from adapter.sizing.arm import ArmDims, bundle_section_bbox
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.cradle import Box3, view_cut_start
from adapter.sizing.stiffening import RAIL_BOX_CLEARANCE_MM, Rect, arm_envelope

PLATE_DOUBLER_HEIGHT_MM = 6.0
"""Most a doubler stands above its plate's outer face: a 2 mm plate with 6 mm on it is about
60 times as stiff in bending; higher gains little there (the gate's model, Pixel 8), and the
arm's reach caps it lower on every library phone."""
PLATE_DOUBLER_MIN_HEIGHT_MM = 1.0
"""A doubler lower than this (the arm passes just over the plate) is not made."""
PLATE_DOUBLER_MIN_LENGTH_MM = 2.0
"""A doubler shorter than this along y (the cut-back or the bundle starts just past the box) is
not made: it would be a sliver beside the box."""


@dataclass(frozen=True)
class PlateDoubler:
    """A doubler on one plate's outer face (phone frame, mm): the prism x in `x_mm` over the
    outline `yz_mm` (a simple polygon in (y, z), its base a `CUTTER_OVERLAP_MM` inside the
    plate)."""

    camera: CameraName
    x_mm: tuple[float, float]
    yz_mm: tuple[tuple[float, float], ...]

    def bounds(self) -> Box3:
        ys = [p[0] for p in self.yz_mm]
        zs = [p[1] for p in self.yz_mm]
        return Box3((self.x_mm[0], min(ys), min(zs)), (self.x_mm[1], max(ys), max(zs)))


def _overlaps(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return a[0] < b[1] and b[0] < a[1]


def plate_doubler(
    d: ResolvedDesign,
    arm: ArmDims,
    cut_y_mm: float,
    bed_x_mm: float,
    plate_face_z_mm: float,
    keep_out: list[Rect],
) -> PlateDoubler | None:
    """The doubler on `arm`'s plate (None where there is no room for one). `cut_y_mm` is where
    the plate's view cut-back starts (phone y; inf without one), `bed_x_mm` the bed face's x
    (the doubler runs from it across the plate), `plate_face_z_mm` the plate's outer face and
    `keep_out` the rectangles (phone x0, y0, x1, y1, margins included) it keeps off: the
    windows, the spring tongue, the screen relief."""
    n, s = arm.camera, arm.sign
    centre = tuple(float(v) for v in d.cameras[n].centre_mm)
    face = plate_face_z_mm
    y0 = centre[1] + arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM

    def y_end(height: float) -> float:  # the cut-back and the reflected view's lower face
        return min(cut_y_mm, view_cut_start(d, n, face + s * height))

    y1 = y_end(0.0)
    if y1 - y0 < PLATE_DOUBLER_MIN_LENGTH_MM:
        return None
    inward = -math.copysign(1.0, bed_x_mm)
    far = -bed_x_mm
    for x0, ry0, x1, ry1 in keep_out:  # the first keep-out across the strip stops it
        if not _overlaps((ry0, ry1), (y0, y1)):
            continue
        if not _overlaps((x0, x1), (min(bed_x_mm, far), max(bed_x_mm, far))):
            continue
        if x0 <= bed_x_mm <= x1:
            return None  # on the bed face itself
        far = x1 if inward < 0 else x0  # its edge toward the bed face
    xs = (min(bed_x_mm, far), max(bed_x_mm, far))
    h = PLATE_DOUBLER_HEIGHT_MM
    for (ex0, ex1), (ey0, ey1), low in arm_envelope(arm, centre):
        if _overlaps((ex0, ex1), xs) and _overlaps((ey0, ey1), (y0, y1)):
            h = min(h, s * (centre[2] + s * low - face))
    if h < PLATE_DOUBLER_MIN_HEIGHT_MM:
        return None
    # the camera's bundle over the doubler's height (the window is sized at the plate only)
    face_k = s * (face - centre[2])
    bb = bundle_section_bbox(arm, d.mirrors[n].side_mm, [face_k, face_k + h])
    m = d.camera_window_margin_mm
    bx = sorted(centre[0] + s * x for x in (bb[0], bb[2]))
    if _overlaps((bx[0] - m, bx[1] + m), xs):
        y_cone = centre[1] + bb[1] - m
        y1 = min(y1, y_cone)
        top = min(y_end(h), y_cone)
    else:
        top = y_end(h)
    top = min(top, y1)
    if y1 - y0 < PLATE_DOUBLER_MIN_LENGTH_MM or top - y0 < PLATE_DOUBLER_MIN_LENGTH_MM:
        return None
    base = face - s * CUTTER_OVERLAP_MM
    chamfer = [(y1, face)] if top < y1 - 1e-9 else []  # along the view's lower face
    outline = ((y0, base), (y1, base), *chamfer, (top, face + s * h), (y0, face + s * h))
    return PlateDoubler(
        n,
        (float(xs[0]), float(xs[1])),
        tuple((float(y), float(z)) for y, z in outline),
    )


def plate_doublers(
    d: ResolvedDesign,
    arms: dict[CameraName, ArmDims],
    cut_y_mm: dict[CameraName, float],
    bed_x_mm: float,
    plate_face_z_mm: dict[CameraName, float],
    keep_out: dict[CameraName, list[Rect]],
) -> tuple[PlateDoubler, ...]:
    """Each plate's doubler (`plate_doubler`), for the plates that have room for one; the
    arguments per camera as there (`cut_y_mm` inf for a plate without a cut-back)."""
    out = []
    for n, arm in arms.items():
        doubler = plate_doubler(
            d, arm, cut_y_mm.get(n, math.inf), bed_x_mm, plate_face_z_mm[n], keep_out[n]
        )
        if doubler is not None:
            out.append(doubler)
    return tuple(out)

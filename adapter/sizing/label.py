"""The label: the profile's name and the first 8 hex digits of its digest, so a printed adapter
says which profile (and which version of it) made it. Debossed in the tripod web's inner face,
which is a top face as the cradle prints (on its bed-side wall): a horizontal face prints text
as gaps between top-layer extrusions, a vertical one only as a shallow band (issue 11). Pure
arithmetic.

Sized for a 0.4 mm nozzle (fabrication notes: strokes at least 0.8 mm wide and 0.6 mm deep):
the strokes are `LABEL_STROKE_NOZZLES` nozzle widths, which sets the bold font's size
(`BOLD_STROKE_PER_EM`, measured on the CAD kernel's font); the depth is three 0.2 mm layers. A
blind deboss adds no material (it cannot reach a view) and leaves the genus as it is.
"""

from __future__ import annotations

from dataclasses import dataclass

from adapter.design import ResolvedDesign
from adapter.sizing.arm import ArmDims
from adapter.sizing.cradle import Box3
from adapter.sizing.tripod import TripodDims

LABEL_DEPTH_MM = 0.6
"""Depth of the deboss: three 0.2 mm layers (fabrication notes: at least 0.6 mm)."""
LABEL_STROKE_NOZZLES = 2.0
"""A stroke is at least this many nozzle widths: two extrusions' worth of gap, so the slicer
leaves it open."""
BOLD_STROKE_PER_EM = 0.175
"""Narrowest stroke of the kernel's bold sans per unit of font size: 'l' 0.175, 'I' 0.188
(measured with build123d's `Text`, bold)."""
BOLD_ADVANCE_PER_EM = 0.66
"""Advance of one character per unit of font size, bold ("mi_a2 1a2b3c4d" is 0.637 per
character; a margin for wider names)."""
LABEL_LINE_PITCH = 1.35
"""Line pitch per unit of font size for two lines (the name's descenders clear the digest)."""
LABEL_HEIGHT_PER_EM = 1.0
"""A line's height (ascender to descender) per unit of font size."""
LABEL_MARGIN_MM = 1.0
"""Plain face kept round the label (to the foot, the plate, the rail's web, the edges)."""


@dataclass(frozen=True)
class LabelDims:
    """Debossed bold text on the plane x = `face_x_mm` (phone frame), read from the far side
    (looking along +`into_x` * x) with +z up (or reading up +z, `along_z`): lines centred at
    (y, z) = `centre_mm`."""

    lines: tuple[str, ...]
    font_mm: float
    centre_mm: tuple[float, float]
    face_x_mm: float
    into_x: float  # +-1: the deboss goes into the web along this phone x
    depth_mm: float
    box_mm: tuple[float, float, float, float]  # (y0, z0, y1, z1) the label must stay in
    along_z: bool = False  # the lines read up the face (+z) instead of along y


def label_font_mm(nozzle_mm: float) -> float:
    """The font size whose narrowest stroke is `LABEL_STROKE_NOZZLES` nozzle widths."""
    return LABEL_STROKE_NOZZLES * nozzle_mm / BOLD_STROKE_PER_EM


def label_dims(
    d: ResolvedDesign, t: TripodDims, back: ArmDims, rail_boxes: tuple[Box3, ...] = ()
) -> LabelDims | None:
    """The label on the web's inner face, in the rectangle above the foot, below the back
    plate and short of the back rail's web and of any of `rail_boxes` (the cradle's, phone
    frame) that cross the face; None if the web is too thin for the deboss or no line fits at
    the stroke's font."""
    web_w = t.web_x_mm[1] - t.web_x_mm[0]
    if web_w - LABEL_DEPTH_MM < d.wall_thickness_mm:
        return None
    m = LABEL_MARGIN_MM
    ys = [p[0] for p in t.web_yz_mm]
    zs = [p[1] for p in t.web_yz_mm]
    foot_top = max(
        float((t.tripod2phone @ (x, y, t.foot_height_mm, 1.0))[2])
        for x in t.foot_x_mm
        for y in (-t.foot_half_y_mm, t.foot_half_y_mm)
    )
    rail_web = d.cameras["back"].centre_mm[1] + sum(back.rail_y_mm) / 2 - back.web_half_y_mm
    # the back rail's box (`adapter.sizing.stiffening.rail_box`) crosses the face too
    face = t.web_x_mm[0] if t.bed_side > 0 else t.web_x_mm[1]
    boxes = [b.lo[1] for b in rail_boxes if b.lo[0] < face < b.hi[0] and b.hi[2] < 0]
    y0, y1 = min(ys) + m, min(max(ys), rail_web, *boxes) - m
    z0, z1 = max(min(zs), foot_top) + m, max(zs) - m
    font = label_font_mm(d.printer.nozzle_mm)
    name, digest = d.name, d.profile_digest[:8]
    for lines in ((f"{name} {digest}",), (name, digest), (digest,)):
        width = BOLD_ADVANCE_PER_EM * font * max(len(s) for s in lines)
        height = font * (LABEL_HEIGHT_PER_EM + LABEL_LINE_PITCH * (len(lines) - 1))
        for along_z, (room_w, room_h) in ((False, (y1 - y0, z1 - z0)), (True, (z1 - z0, y1 - y0))):
            if width <= room_w and height <= room_h:
                return LabelDims(
                    lines,
                    font,
                    ((y0 + y1) / 2, (z0 + z1) / 2),
                    face,
                    t.bed_side,
                    LABEL_DEPTH_MM,
                    (y0, z0, y1, z1),
                    along_z,
                )
    return None


def label_stroke_mm(font_mm: float) -> float:
    """The narrowest stroke at `font_mm`."""
    return BOLD_STROKE_PER_EM * font_mm

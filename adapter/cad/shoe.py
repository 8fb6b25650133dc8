"""The slider's shoe (sizes in `adapter.sizing.slider`): the slots that cut it free of the
carriage's clamp-side wall (beside it and behind it) and its nub, in the clamp frame placed by
`clamp2k` (see `ClampDims`)."""

from __future__ import annotations

from build123d import Plane, Polygon, Solid, extrude

from adapter.cad.geom import box, loc
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.parts import ArmDims
from adapter.sizing.slider import ShoeDims


def shoe_cutters(d: ArmDims, s: ShoeDims, clamp2k) -> list[Solid]:
    """The two slots beside the shoe, through the wall, and the one behind it, from the
    carriage's open low end to the shoe's root."""
    ov = CUTTER_OVERLAP_MM
    y0, y1 = s.y_open_mm - ov, s.y_root_mm
    out_x = d.clamp.wall_mm + ov
    hw, sl = s.half_width_mm, s.slot_mm
    cuts = [
        box((-ov, y0, hw), (out_x, y1, hw + sl)),
        box((-ov, y0, -hw - sl), (out_x, y1, -hw)),
        box((s.back_slot_x_mm[0], y0, -hw - sl), (s.back_slot_x_mm[1], y1, hw + sl)),
    ]
    place = loc(clamp2k)
    return [place * c for c in cuts]


def shoe_nub(s: ShoeDims, clamp2k) -> Solid:
    """The nub on the shoe's face (x from -nub to the face, into the wall by the overlap): a
    trapezoid along y with 45 deg ramps, `nub_half_mm` each side of the screw's axis at its
    tip, as wide."""
    ov, n, h = CUTTER_OVERLAP_MM, s.nub_mm, s.nub_half_mm
    outline = [(-n, -h), (-n, h), (0.0, h + n), (ov, h + n), (ov, -h - n), (0.0, -h - n)]
    # the outline in (x, y), extruded across z
    nub = extrude(Plane.XY.offset(-h) * Polygon(*outline, align=None), amount=2 * h, dir=(0, 0, 1))
    return loc(clamp2k) * nub

"""The tripod mount's solids (sizes in `adapter.sizing.tripod`), in the phone frame: the web
and the foot the cradle fuses, and the cutters of the 1/4"-20 socket (the screw's hole and
bore, the captive nut's hex pocket and the slot it slides in by)."""

from __future__ import annotations

from build123d import Align, Cylinder, Plane, Polygon, Pos, RegularPolygon, Solid, extrude

from adapter.cad.geom import box, loc
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.tripod import TripodDims

HALF_SPACE_MM = 1000.0
"""Half-size of the box that stands for the bed side's half-space: larger than any rig."""


def tripod_adds(t: TripodDims) -> list[Solid]:
    """The web and the foot (its bed side cut flush with the cradle's bed face)."""
    x0, x1 = t.web_x_mm
    web = extrude(
        Plane.YZ.offset(x0) * Polygon(*t.web_yz_mm, align=None), amount=x1 - x0, dir=(1, 0, 0)
    )
    fx = t.foot_x_mm
    foot = loc(t.tripod2phone) * box(
        (fx[0], -t.foot_half_y_mm, 0.0), (fx[1], t.foot_half_y_mm, t.foot_height_mm)
    )
    xs = sorted((t.bed_x_mm, t.bed_x_mm - t.bed_side * HALF_SPACE_MM))
    keep = box((xs[0], -HALF_SPACE_MM, -HALF_SPACE_MM), (xs[1], HALF_SPACE_MM, HALF_SPACE_MM))
    return [web, foot.intersect(keep).solids()[0]]


def tripod_cutters(t: TripodDims) -> list[Solid]:
    """The screw's hole from the contact face up through the nut to its bore's top; the nut's
    hex pocket (flats across y_T); the slot from the nut out through the foot's inner end."""
    ov = CUTTER_OVERLAP_MM
    z0, z1 = t.slot_z_mm
    hole = Pos(0, 0, -ov) * Cylinder(
        t.hole_mm / 2, t.bore_height_mm + ov, align=(Align.CENTER, Align.CENTER, Align.MIN)
    )
    corner = t.slot_width_mm / 3**0.5  # circumradius of the pocket's hexagon
    hexagon = Pos(0, 0, z0) * extrude(RegularPolygon(corner, 6), amount=z1 - z0)
    end = t.foot_x_mm[1] if t.slot_dir_x > 0 else t.foot_x_mm[0]
    xs = sorted((0.0, end + t.slot_dir_x * ov))
    slot = box((xs[0], -t.slot_width_mm / 2, z0), (xs[1], t.slot_width_mm / 2, z1))
    place = loc(t.tripod2phone)
    return [place * hole, place * hexagon, place * slot]

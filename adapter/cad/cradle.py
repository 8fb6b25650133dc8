"""Cradle: a cap over the clamped end of the phone that carries the two slider rails.

Built in the phone frame. The cavity is the body (and its case, `phone.case_thickness_mm`) +
`phone_clearance_mm` per side with the body's corner radius followed, its mouth chamfered
(lead-in). The phone seat (`adapter.cad.phone_seat`, sizes in `adapter.sizing.seat`): three
domed datum pads on the front plate touch the screen, a spring tongue cut in the back plate
presses the phone onto them, the end wall stops it along +y, and a screw clamp in a side
wall presses the phone's edge against the opposite wall. A screen relief notch takes the front
plate off the screen where nothing needs it; link strips keep a plate tied to the end wall
where keep-out notches would leave it on a sliver of side wall. Each plate has
a window sized from its camera's ray bundle toward its mirror (both slider ends) plus
`camera_window_margin_mm`, a recess lets a camera bump slide in, keep-out zones are cut free.
Each rail stands on its plate behind its mirror, with a web down to the bed side so the cradle
prints on that side wall without supports; a scale cut in the rail's top face (as printed)
reads the slider against the carriage's lower end, and the clamp screw's tip runs in a closed
groove in that face (the end stops).
"""

from __future__ import annotations

import numpy as np
from build123d import (
    Plane,
    Polygon,
    Pos,
    Solid,
    extrude,
)

from adapter.cad.deboss import debossed
from adapter.cad.geom import (
    box,
    clamp_solids,
    cut_all,
    frame,
    fuse_all,
    rounded_rectangle,
)
from adapter.cad.label import label_deboss
from adapter.cad.phone_seat import lead_in_cutter, relief_box, seat_domes, strip_box, tongue_cutters
from adapter.cad.rail import rail_solids
from adapter.cad.tripod import tripod_adds, tripod_cutters
from adapter.design import CAMERA_NAMES
from adapter.sizing.doubler import PlateDoubler
from adapter.sizing.parts import PartDims
from adapter.sizing.seat import PhoneSeat
from adapter.sizing.stiffening import WallRib

VIEW_CUT_SIZE_MM = 1000.0
"""Half-size of the boxes that stand for half-spaces in the view cuts: larger than any phone."""


def _rounded_slab(width: float, y0: float, y1: float, radius: float, z0: float, z1: float) -> Solid:
    """A slab x in +-width/2, y in [y0, y1], z in [z0, z1] with its vertical edges rounded."""
    h = y1 - y0
    shape = rounded_rectangle(width, h, radius)
    return Pos(0, (y0 + y1) / 2, z0) * extrude(shape, amount=z1 - z0)


def build_cradle(dims: PartDims, layered: bool = True) -> Solid:
    """The cradle with both rails, in the phone frame (mm). `layered` cuts the label and the
    scale's numbers by a glued cut after the others (`adapter.cad.deboss`: the same solid for
    half the booleans' time); False cuts them out past the face with the others. Raises
    ValueError if a boolean does not give one valid solid."""
    c = dims.cradle
    seat = c.seat if c.seat is not None else PhoneSeat((), None, (), {})
    w = c.wall_mm
    z0, z1 = c.plate_z_mm
    out_w = 2 * (c.inner_half_x_mm + w)
    hidden = c.outer_radius_mm + 1.0  # the lower rounded corners lie past the open end
    outer = _rounded_slab(out_w, -c.length_mm - hidden, c.outer_y_max_mm, c.outer_radius_mm, z0, z1)
    outer = outer.intersect(
        box((-out_w, -c.length_mm, z0 - 1), (out_w, c.outer_y_max_mm + 1, z1 + 1))
    ).solids()[0]
    adds, cuts, debosses = [], [], []
    for n in CAMERA_NAMES:
        solids, ticks, numbers = rail_solids(dims.arms[n])
        adds += solids
        cuts += ticks
        debosses += numbers
    clamp2phone = frame(
        (-c.bed_side * c.inner_half_x_mm, c.clamp_y_mm, c.clamp_z_mm),
        (-c.bed_side, 0, 0),
        (0, 1, 0),
    )
    boss, clamp_cut = clamp_solids(c.clamp, clamp2phone)
    adds.append(boss)
    adds += [box(b.lo, b.hi) for b in (*c.rail_feet, *c.rail_boxes)]
    adds += [wall_rib_solid(r) for r in c.wall_ribs]
    adds += [wall_rib_solid(r) for r in c.plate_doublers]
    if c.tripod is not None:
        adds += tripod_adds(c.tripod)
        cuts += tripod_cutters(c.tripod)
    solid = fuse_all(outer, adds, "cradle body")
    cavity = _rounded_slab(
        2 * c.inner_half_x_mm,
        -c.length_mm - hidden,
        c.inner_y_max_mm,
        c.inner_radius_mm,
        -c.inner_half_z_mm,
        c.inner_half_z_mm,
    )
    cuts.append(cavity)
    for b in (*c.bump_recesses, *c.windows.values(), *c.keep_out_cuts):
        cuts.append(box(b.lo, b.hi))
    cuts += clamp_cut
    for vc in c.view_cuts:
        zs = sorted((vc.sign * vc.face_z_mm, vc.sign * VIEW_CUT_SIZE_MM))
        cutter = box(
            (-VIEW_CUT_SIZE_MM, vc.y_start_mm, zs[0]),
            (VIEW_CUT_SIZE_MM, VIEW_CUT_SIZE_MM, zs[1]),
        )
        keep = [strip_box(s) for s in seat.strips if (s.z_mm[0] + s.z_mm[1]) * vc.sign > 0]
        cuts.append(cutter.cut(*keep) if keep else cutter)
    if seat.tongue is not None:
        cuts += tongue_cutters(seat.tongue)
    if seat.lead_in_mm > 0:
        cuts.append(
            lead_in_cutter(seat.lead_in_mm, c.inner_half_x_mm, c.inner_half_z_mm, -c.length_mm)
        )
    if seat.relief is not None:
        cuts.append(relief_box(seat.relief, -c.length_mm - hidden - 1.0))
    if c.label is not None:
        debosses.append(label_deboss(c.label))
    if not layered:  # the plain way: the glyphs out past the face, cut with the rest
        cuts += [k for t in debosses for k in t.cutters()]
        debosses = []
    solid = cut_all(solid, cuts, "cradle cuts")
    solid = debossed(solid, debosses, "cradle text")
    solid = fuse_all(solid, seat_domes(seat), "cradle seat pads")
    if not solid.is_valid:
        raise ValueError("cradle: invalid solid")
    solid.label = "cradle"
    return solid


def wall_rib_solid(rib: WallRib | PlateDoubler) -> Solid:
    """A wall rib (`adapter.sizing.stiffening.wall_rib`) or a plate doubler
    (`adapter.sizing.doubler`): its (y, z) outline extruded over its x range, in the phone
    frame."""
    x0, x1 = rib.x_mm
    outline = Plane.YZ.offset(x0) * Polygon(*rib.yz_mm, align=None)
    return extrude(outline, amount=x1 - x0, dir=(1, 0, 0))


def print2part_cradle(dims: PartDims) -> np.ndarray:
    """4x4 from the phone frame to the cradle's print frame: lying on its bed-side wall
    (z_print = distance from that wall's outer face), the rails' webs standing on the bed."""
    c = dims.cradle
    s = c.bed_side
    out = np.zeros((4, 4))
    out[3, 3] = 1.0
    # x_print = s z, y_print = y, z_print = -s x + (half width): a proper rotation
    out[0, 2] = s
    out[1, 1] = 1.0
    out[2, 0] = -s
    out[2, 3] = c.inner_half_x_mm + c.wall_mm
    return out

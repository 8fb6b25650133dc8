"""Sizes of the cradle's stiffening (phone frame, mm): the foot under each rail. Pure
arithmetic.

A rail is a post standing out of its plate along its camera's axis; the arm's carriage is
clamped to it some way up. Under a load at the arm's tip the post bends and twists at its root
and the plate under it bends (the strain energy of the gate's model sat there: rail 35 %, plate
32 % on the Mi A2). The foot is a block round the rail's root and its web, from the plate's
outer face up to just under the carriage at its lowest slider position, and from the rail's
wedge side down to the cradle's open end: it shortens the free post to the slider's travel and
spreads the rail's moment over the plate and into the datum side wall (the web's wall).

It is a prism along the phone's x (the cradle's print direction: it stands on the bed-side
wall), so every layer rests on the one below: it prints without supports. It lies behind the
rail (away from the camera), below the carriage and beside the mirror's ray bundle, which
starts at the camera, past the rail's wedge face.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from adapter.design import CameraName
from adapter.sizing.arm import ArmDims
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.cradle import Box3
from adapter.sizing.plate_cuts import RELIEF_MARGIN_MM
from adapter.sizing.seat import (
    PRELOAD_INTERFERENCE_MM,
    THICKNESS_TOLERANCE_MM,
    TONGUE_EDGE_MARGIN_MM,
    PhoneSeat,
)
from adapter.sizing.slider import SCALE_FONT_MM, SCALE_MAJOR_MM

SCALE_GLYPH_ADVANCE_PER_HEIGHT = 1.0
"""Length along the rail of one character of the scale's numbers per unit of digit height: a
bold digit of the CAD kernel's default font advances about 0.75 of its height; 1.0 bounds it
(the foot must stay clear of the numbers' deboss, or it would close it into a void)."""

Rect = tuple[float, float, float, float]  # x0, y0, x1, y1 (phone frame)

RAIL_FOOT_CLEARANCE_MM = 1.0
"""Gap between the foot and the arm at the slider's end nearest the plate (the carriage's lower
face and its wedge face): the scale's lowest line, read against the carriage's lower end, stays
in sight, and a clearance-sized gap would fuse when printed (fabrication notes)."""
RAIL_FOOT_MIN_HEIGHT_MM = 1.0
"""A foot lower than this above the plate adds nothing worth a feature: none is made."""
KEEP_OUT_LIFT_MM = PRELOAD_INTERFERENCE_MM + THICKNESS_TOLERANCE_MM + RAIL_FOOT_CLEARANCE_MM
"""Height above the plate's outer face at which a rail's box and foot run on over a keep-out
on the camera's side of the web (the spring tongue and its slot): the tongue's largest outward
deflection (interference + tolerance) plus a clearance a printed gap keeps open. On the iPhone
13 the tongue's keep-out cut the back box and foot to 7.2 of 10.7 mm along y; made rigid in the
model the box alone took the back mirror 0.054 -> 0.034 deg."""


def seat_keep_out(seat: PhoneSeat, name: CameraName) -> list[Rect]:
    """What the foot on `name`'s plate must keep off (phone frame, margins included): on the
    back plate the spring tongue and its slot (the foot would stiffen the spring away), on the
    front plate the screen relief (the foot stands on plate the relief takes away)."""
    out = tongue_keep_out(seat, name)
    r = seat.relief
    if name == "front" and r is not None:
        m = RELIEF_MARGIN_MM
        out.append((r.x_mm[0] - m, -1e9, r.x_mm[1] + m, r.y_top_mm + m))
    return out


def tongue_keep_out(seat: PhoneSeat, name: CameraName) -> list[Rect]:
    """The spring tongue and its slot on `name`'s plate (phone frame, margins included; none on
    the front plate): the tongue bends out of the plate, so a part may pass over it
    `KEEP_OUT_LIFT_MM` off the plate."""
    out = []
    t = seat.tongue
    if name == "back" and t is not None:
        (rx, ry), (ux, uy) = t.root_mm, t.direction
        reach, half = t.length_mm + t.slot_mm, t.width_mm / 2 + t.slot_mm
        ends = [(rx, ry), (rx + ux * reach, ry + uy * reach)]
        xs = sorted(p[0] for p in ends)
        ys = sorted(p[1] for p in ends)
        m = TONGUE_EDGE_MARGIN_MM
        out.append(
            (
                xs[0] - half * abs(uy) - m,
                ys[0] - half * abs(ux) - m,
                xs[1] + half * abs(uy) + m,
                ys[1] + half * abs(ux) + m,
            )
        )
    return out


def _lowest_number_mm(arm: ArmDims) -> tuple[float, float] | None:
    """(Z_K of the lowest scale number's lower end, the web-side edge of the numbers' band
    across the head in X_K) or None when the rail carries no numbers (`adapter.cad.rail`
    cuts them: one per `SCALE_MAJOR_MM` line, `SCALE_FONT_MM` digits along the rail)."""
    band = arm.number_band_mm()
    if band is None:
        return None
    height = min(SCALE_FONT_MM, band[1] - band[0])
    z0 = arm.tick_z_mm[arm.tick_zero_index]
    ends = []
    for z in arm.tick_z_mm:
        k = round((z - z0) / SCALE_MAJOR_MM)
        if abs(k * SCALE_MAJOR_MM - (z - z0)) < 1e-6:
            text = f"{k * SCALE_MAJOR_MM:g}"
            ends.append(z - len(text) * height * SCALE_GLYPH_ADVANCE_PER_HEIGHT / 2)
    return min(ends), -arm.web_dir_x * band[0]


def thick_web(arm: ArmDims, centre_mm: tuple[float, float, float], keep_out: list[Rect]) -> ArmDims:
    """`arm` with its web thick (`web_half_y_mm`) as far toward the bed face as `keep_out`
    (phone frame) allows: all the way when nothing is in its way (then one thickness), else up
    to a 45 deg narrowing that ends short of the nearest rectangle on the web's strip. Never
    less than the part by the head the seat was placed around (`web_thick_x_mm`)."""
    if arm.web_thin_half_y_mm <= 0:
        return arm
    wd, s = arm.web_dir_x, arm.sign
    yc = centre_mm[1] + (arm.rail_y_mm[0] + arm.rail_y_mm[1]) / 2
    end = abs(arm.web_x_end_mm)
    taper = arm.web_half_y_mm - arm.web_thin_half_y_mm
    reach = end
    for x0, y0, x1, y1 in keep_out:
        if y1 <= yc - arm.web_half_y_mm or y0 >= yc + arm.web_half_y_mm:
            continue
        along = sorted(wd * s * (x - centre_mm[0]) for x in (x0, x1))  # |X_K| toward the bed
        if along[1] <= arm.web_thick_x_mm or along[0] >= end:
            continue
        reach = min(reach, along[0] - taper)
    if reach >= end - 1e-9:
        return dataclasses.replace(arm, web_thick_x_mm=0.0, web_thin_half_y_mm=0.0)
    return dataclasses.replace(arm, web_thick_x_mm=max(arm.web_thick_x_mm, reach))


def rail_foot(
    arm: ArmDims,
    open_end_y_mm: float,
    centre_mm: tuple[float, float, float],
    keep_out: list[Rect],
) -> list[Box3]:
    """The foot under `arm`'s rail as boxes in the phone frame (none when the carriage comes
    down too close to the plate for one). `open_end_y_mm` is the cradle's open end (phone y),
    `centre_mm` the camera's centre (the origin of K). Where a `keep_out` rectangle overlaps
    it, the foot keeps to the side of it (along y) that leaves more of the rail's root in it.
    In front of the scale's numbers (on the head's -Y face) the foot stays below the lowest
    number: a second, lower box."""
    hx, wd = arm.rail_half_x_mm, arm.web_dir_x
    z0 = arm.rail_z_mm[0]
    z1 = arm.z_carriage_mm[0] - arm.travel_mm - RAIL_FOOT_CLEARANCE_MM
    if z1 - (z0 + CUTTER_OVERLAP_MM) < RAIL_FOOT_MIN_HEIGHT_MM:
        return []
    y_k = [open_end_y_mm - centre_mm[1], arm.y_wedge_mm - RAIL_FOOT_CLEARANCE_MM]
    full = tuple(y_k)
    root = (arm.rail_y_mm[0], arm.rail_y_mm[1])
    band: list[float] = []  # |X_K| toward the bed of the keep-outs that cut it short
    for x0, y0, x1, y1 in keep_out:
        xs = sorted(centre_mm[0] + arm.sign * x for x in (arm.web_x_end_mm, -wd * hx))
        ys = (centre_mm[1] + y_k[0], centre_mm[1] + y_k[1])
        if x1 <= xs[0] or x0 >= xs[1] or y1 <= ys[0] or y0 >= ys[1]:
            continue
        below = (y_k[0], min(y_k[1], y0 - centre_mm[1]))
        above = (max(y_k[0], y1 - centre_mm[1]), y_k[1])

        def kept(span: tuple[float, float]) -> tuple[float, float]:
            return (min(span[1], root[1]) - max(span[0], root[0]), span[1] - span[0])

        y_k = list(max((below, above), key=kept))
        if y_k[1] < ys[1] - centre_mm[1] - 1e-9:
            band += [wd * arm.sign * (x - centre_mm[0]) for x in (x0, x1)]
    if y_k[1] - y_k[0] < RAIL_FOOT_MIN_HEIGHT_MM:
        return []
    numbers = _lowest_number_mm(arm)
    if numbers is None or numbers[0] - RAIL_FOOT_CLEARANCE_MM >= z1:
        spans = [((arm.web_x_end_mm, -wd * hx), z1)]
    else:
        edge = numbers[1] + wd * RAIL_FOOT_CLEARANCE_MM  # toward the web from the band
        spans = [((arm.web_x_end_mm, edge), z1)]
        low = numbers[0] - RAIL_FOOT_CLEARANCE_MM
        if low - (z0 + CUTTER_OVERLAP_MM) >= RAIL_FOOT_MIN_HEIGHT_MM:
            spans.append(((edge, -wd * hx), low))
    pieces = [(x_k, tuple(y_k), (z0, top)) for x_k, top in spans]
    if y_k[0] == full[0] and y_k[1] < full[1] - 1e-9 and band:  # cut short on the camera's side
        for x_k, top in spans:
            pieces += _past_keep_out(wd, x_k, (min(band), max(band)), (y_k[1], full[1]), (z0, top))
    return [_k_box(arm, *piece) for piece in pieces]


def _past_keep_out(
    wd: float,
    x_k: tuple[float, float],
    band: tuple[float, float],
    y_k: tuple[float, float],
    z_k: tuple[float, float],
) -> list[tuple[tuple[float, float], tuple[float, float], tuple[float, float]]]:
    """The K boxes that carry a box or foot over `y_k` past where a keep-out on the camera's
    side of the web cut it short: over the keep-out's strip (`band`, |X_K| toward the bed face,
    `wd` the web's direction) `KEEP_OUT_LIFT_MM` off the plate, on the plate beside it (from
    the bed face it is printed before the strip; past it the step down is a bridge of the
    lift's height, which the fabrication notes allow to about 25 mm). The gap so left opens
    toward the camera only: no tunnel, the genus is unchanged."""
    u0, u1 = sorted(wd * x for x in x_k)
    out = []
    lifted = (max(u0, band[0]), min(u1, band[1]))
    if (
        lifted[1] > lifted[0] + 1e-6
        and z_k[1] - (z_k[0] + KEEP_OUT_LIFT_MM) >= RAIL_FOOT_MIN_HEIGHT_MM
    ):
        out.append((lifted, y_k, (z_k[0] + KEEP_OUT_LIFT_MM, z_k[1])))
    for side in ((u0, min(u1, band[0])), (max(u0, band[1]), u1)):
        if side[1] > side[0] + 1e-6:
            out.append((side, y_k, z_k))
    return [((wd * a, wd * b), y, z) for (a, b), y, z in out]


def _k_box(arm: ArmDims, xr, yr, zr) -> Box3:
    """The phone-frame box round the K box `xr` x `yr` x `zr` (each a pair, mm)."""
    corners = np.array([(x, y, z, 1.0) for x in xr for y in yr for z in zr])
    p = (arm.k2phone @ corners.T).T[:, :3]
    lo, hi = p.min(axis=0), p.max(axis=0)
    return Box3(tuple(float(v) for v in lo), tuple(float(v) for v in hi))  # type: ignore[arg-type]


RAIL_BOX_CLEARANCE_MM = 1.0
"""Gap between the rail's box and the carriage's side (along the web) and its wedge face (along
y): the same reason as `RAIL_FOOT_CLEARANCE_MM` (a clearance-sized gap would fuse when
printed), and the carriage slides past it over its whole travel."""
RAIL_BOX_MIN_CELL_MM = 2.0
"""Narrowest slot left between the box's outer skin and the web: a narrower one is filled (it
would print as a deep slit whose perimeters touch, and it saves under 4 g)."""


def rail_box(
    arm: ArmDims,
    open_end_y_mm: float,
    centre_mm: tuple[float, float, float],
    wall_mm: float,
    keep_out: list[Rect],
) -> list[Box3]:
    """A torsion box round `arm`'s web, as boxes in the phone frame (none where a `keep_out`
    rectangle lies on its footprint). Under a load at the arm's tip the rail's moment about the
    phone's x (a push along y, or along the camera's axis, at the tip's height) must reach the
    datum side wall along the web; the web and its foot are an open section in that torsion.
    The box closes it: along the web, from `RAIL_BOX_CLEARANCE_MM` past the carriage's side to
    the bed face, a skin `wall_mm` thick at the cradle's open end, the web thickened toward the
    camera up to a clearance short of the carriage's wedge face, a lid at the rail's top and a
    cap on the bed face; a slot narrower than `RAIL_BOX_MIN_CELL_MM` between the skin and the
    web is filled. The box lies behind the carriage's wedge face (away from the camera, out of
    the ray bundles) and beside the carriage (clear of its travel). Each piece is a prism along
    the phone's x, the cradle's print direction, with its cell open upward as printed: it
    prints without supports and opens nothing (the genus is unchanged)."""
    wd, t = arm.web_dir_x, wall_mm
    x_k = (wd * (arm.carriage_half_x_mm + RAIL_BOX_CLEARANCE_MM), arm.web_x_end_mm)
    y0 = open_end_y_mm - centre_mm[1]
    y1 = arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM
    z_k = arm.rail_z_mm
    yc = (arm.rail_y_mm[0] + arm.rail_y_mm[1]) / 2
    web_y0 = yc - arm.web_half_y_mm
    xs = sorted(centre_mm[0] + arm.sign * x for x in x_k)
    y1_full, band = y1, []  # band: |X_K| toward the bed of the keep-outs it runs over
    for r in keep_out:  # the box keeps to the web's side of a keep-out on its footprint
        if r[2] <= xs[0] or r[0] >= xs[1] or r[3] <= centre_mm[1] + y0:
            continue
        if r[1] >= centre_mm[1] + y1:
            continue
        if r[3] <= centre_mm[1] + web_y0 or (
            arm.web_thin_half_y_mm > 0 and r[3] <= centre_mm[1] + yc - arm.web_thin_half_y_mm
        ):  # on the open end's side of the web (of its thin part: `thick_web` keeps the thick
            # part by the head short of a keep-out on the web's strip)
            y0 = max(y0, r[3] - centre_mm[1])
        elif r[1] >= centre_mm[1] + yc + arm.web_half_y_mm or (
            arm.web_thin_half_y_mm > 0 and r[1] >= centre_mm[1] + yc + arm.web_thin_half_y_mm
        ):  # on the camera's side of the web: lifted over it (below)
            y1 = min(y1, r[1] - centre_mm[1])
            band += [wd * arm.sign * (x - centre_mm[0]) for x in (r[0], r[2])]
        else:
            return []
    if abs(x_k[1] - x_k[0]) < 2 * t or y1 - y0 < 2 * t or y1 <= web_y0:
        return []
    pieces = [(x_k, (y0, y1), (z_k[1] - t, z_k[1])), (((x_k[1] - wd * t), x_k[1]), (y0, y1), z_k)]
    if web_y0 - (y0 + t) < RAIL_BOX_MIN_CELL_MM:
        pieces.append((x_k, (y0, y1), z_k))
    else:
        pieces += [(x_k, (y0, y0 + t), z_k), (x_k, (web_y0, y1), z_k)]
    if y1 < y1_full - 1e-9 and band:  # the web's thickening runs on to the wedge line
        pieces += _past_keep_out(wd, x_k, (min(band), max(band)), (y1, y1_full), z_k)
    return [_k_box(arm, *piece) for piece in pieces]


WALL_RIB_END_HEIGHT_MM = 4.0
"""Height of a wall rib above its plate at the end wall, where it has tapered down from the
rail's top: the moment it spreads along the datum wall comes in at the rail's box, and the
taper keeps 40-50 % of a full-height rib's mass off for a few per cent of its gain (the gate's
model, Mi A2 and iPhone 13)."""


ArmReach = tuple[tuple[float, float], tuple[float, float], float]
"""(phone x range, phone y range, Z_K of the lowest reach): one prism of an arm's swept volume."""


def arm_envelope(
    arm: ArmDims, centre_mm: tuple[float, float, float], clearance_mm: float = RAIL_BOX_CLEARANCE_MM
) -> list[ArmReach]:
    """Where `arm` reaches over its whole slider travel, as boxes widened by `clearance_mm`
    (phone x and y, mm) each with its lowest reach in Z_K (the slider at -travel, less the
    clearance): its carriage, its body (the mirror's wedge, extruded over the rim) and its
    hood. Each is a prism along X_K whose section lies, at every slider offset, above that
    reach. The clamp's boss is left out: it stands on the carriage's side away from the web."""
    pieces = [
        (arm.carriage_half_x_mm, arm.carriage_y_mm, arm.z_carriage_mm[0]),
        (arm.rim_half_mm, *_span(arm.profile_yz_mm)),
    ]
    if arm.hood is not None:
        pieces.append((arm.hood.half_x_mm, *_span(arm.hood.profile_yz_mm)))
    out = []
    for half_x, (y0, y1), low in pieces:
        xs = sorted(centre_mm[0] + arm.sign * x for x in (-half_x, half_x))
        out.append(
            (
                (xs[0] - clearance_mm, xs[1] + clearance_mm),
                (centre_mm[1] + y0 - clearance_mm, centre_mm[1] + y1 + clearance_mm),
                low - arm.travel_mm - clearance_mm,
            )
        )
    return out


def _span(yz: tuple[tuple[float, float], ...]) -> tuple[tuple[float, float], float]:
    """((min Y, max Y), min Z) of a (Y, Z) outline."""
    return (min(y for y, _ in yz), max(y for y, _ in yz)), min(z for _, z in yz)


def prism_bounds(x_mm: tuple[float, float], yz_mm: tuple[tuple[float, float], ...]) -> Box3:
    """The box round a prism along x over the (y, z) outline `yz_mm` (phone frame, mm)."""
    ys = [p[0] for p in yz_mm]
    zs = [p[1] for p in yz_mm]
    return Box3((x_mm[0], min(ys), min(zs)), (x_mm[1], max(ys), max(zs)))


@dataclass(frozen=True)
class WallRib:
    """A rib standing on the datum side wall's top edge outside one plate (phone frame, mm):
    the prism x in `x_mm` over the outline `yz_mm` (a simple polygon in (y, z))."""

    camera: CameraName
    x_mm: tuple[float, float]
    yz_mm: tuple[tuple[float, float], ...]

    def bounds(self) -> Box3:
        return prism_bounds(self.x_mm, self.yz_mm)


def wall_rib(
    arm: ArmDims,
    centre_mm: tuple[float, float, float],
    open_end_y_mm: float,
    end_y_mm: float,
    bed_x_mm: float,
    wall_mm: float,
    plate_face_z_mm: float,
) -> WallRib:
    """The rib on the datum side wall's top edge outside `arm`'s plate: `wall_mm` thick inward
    from the bed face `bed_x_mm`, from the cradle's open end to its end wall's outer face
    `end_y_mm`, as high as the rail up to the end of the rail's box (a clearance short of the
    carriage's wedge face, phone y), then tapering to `WALL_RIB_END_HEIGHT_MM` at the end wall;
    over every piece of the arm's swept volume that overhangs the side wall (`arm_envelope`:
    the carriage, the body, the hood, a `RAIL_BOX_CLEARANCE_MM` round each) it keeps under
    that piece's lowest reach at -travel, a clearance lower (down to the plate's face).
    The rail's box delivers the rail's moment about the phone's x to the datum wall over its
    own width only; the rib is a deep beam in the wall's plane that spreads it along the whole
    wall, which the phone holds. It lies on the bed as the cradle prints (its thickness is the
    print's height), outside the phone's width and beside the plate (off the screen), and
    behind the wedge face where it is tall (the bundles start at the camera, past it)."""
    s = arm.sign
    face = plate_face_z_mm
    top = s * (centre_mm[2] + s * arm.rail_z_mm[1] - face)  # heights above the plate's face
    y_box = centre_mm[1] + arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM
    xs = sorted((bed_x_mm, bed_x_mm - np.sign(bed_x_mm) * wall_mm))
    caps = [
        (y0, y1, s * (centre_mm[2] + s * low - face))
        for (x0, x1), (y0, y1), low in arm_envelope(arm, centre_mm)
        if x0 < xs[1] and xs[0] < x1
    ]

    def nominal(y: float) -> float:  # full height to the box's end, then the taper
        if y <= y_box:
            return top
        return top + (WALL_RIB_END_HEIGHT_MM - top) * (y - y_box) / (end_y_mm - y_box)

    def capped(y: float, side: float) -> float:  # just past y on `side` (-1 left, +1 right)
        h = nominal(y)
        for y0, y1, cap in caps:
            if y0 < y + side * 1e-9 < y1:
                h = min(h, cap)
        return max(h, 0.0)

    # breaks: the ends, the taper's start, each cap's ends and where the taper crosses a cap
    breaks = {open_end_y_mm, end_y_mm, y_box}
    for y0, y1, cap in caps:
        breaks |= {y0, y1}
        if WALL_RIB_END_HEIGHT_MM < cap < top:
            breaks.add(y_box + (cap - top) / (WALL_RIB_END_HEIGHT_MM - top) * (end_y_mm - y_box))
    ys = sorted(y for y in breaks if open_end_y_mm <= y <= end_y_mm)
    heights = [(y, h) for y in ys for h in (capped(y, -1.0), capped(y, 1.0))]
    heights = heights[1:-1]  # the outline starts and ends on the base
    # never rising toward the end wall: no tooth past an arm's piece where the taper is higher
    heights = [(y, min(h for _, h in heights[: i + 1])) for i, (y, _) in enumerate(heights)]
    kept: list[tuple[float, float]] = []
    for y, h in heights:  # no repeated point
        if not kept or abs(kept[-1][0] - y) > 1e-9 or abs(kept[-1][1] - h) > 1e-9:
            kept.append((y, h))
    kept = [  # nor a point on the line through its neighbours (the taper crossing a cap's end)
        q
        for i, q in enumerate(kept)
        if i in (0, len(kept) - 1) or not _collinear(kept[i - 1], q, kept[i + 1])
    ]
    base = -CUTTER_OVERLAP_MM
    outline = ((open_end_y_mm, base), *kept, (end_y_mm, base))
    return WallRib(
        arm.camera,
        (float(xs[0]), float(xs[1])),
        tuple((float(y), float(face + s * h)) for y, h in outline),
    )


def _collinear(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> bool:
    return abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) < 1e-9

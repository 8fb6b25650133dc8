"""Solids of the phone seat (phone frame): the datum pads' and the tongue's domes, the slot that
frees the spring tongue from its plate (and the pocket that thins it to a wall's thickness),
and the boxes a link strip keeps out of a view cut-back. Sizes from `adapter.sizing.seat`."""

from __future__ import annotations

from build123d import Align, Cylinder, Plane, Pos, Rot, Solid, Sphere

from adapter.cad.geom import box, frustum
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.plate_cuts import LinkStrip, ScreenRelief
from adapter.sizing.seat import Dome, PhoneSeat, Tongue


def dome_solid(dome: Dome) -> Solid:
    """A shallow spherical cap on a plate face: the sphere through the apex cut to the pad's
    footprint cylinder, sunk `CUTTER_OVERLAP_MM` into the plate so the fuse gives one solid."""
    x, y, z = dome.apex_mm
    s, h, r = dome.sign, dome.height_mm, dome.sphere_radius_mm
    ov = CUTTER_OVERLAP_MM
    # the sphere's poles and seam turned off the apex: a pole there tessellates to slivers
    sphere = Pos(x, y, z - s * r) * Rot(90, 0, 0) * Sphere(r)
    zs = sorted((z - s * (h + ov), z + s * ov))
    foot = Pos(x, y, zs[0]) * Cylinder(
        dome.base_radius_mm, zs[1] - zs[0], align=(Align.CENTER, Align.CENTER, Align.MIN)
    )
    return sphere.intersect(foot).solids()[0]


def _footprint(t: Tongue, along: tuple[float, float], across: float) -> tuple[tuple, tuple]:
    """(x0, y0), (x1, y1) of the rectangle from `along[0]` to `along[1]` along the tongue and
    within +-across of its centre line."""
    (rx, ry), (ux, uy) = t.root_mm, t.direction
    pts = [(rx + ux * a, ry + uy * a) for a in along]
    if ux:
        return (min(p[0] for p in pts), ry - across), (max(p[0] for p in pts), ry + across)
    return (rx - across, min(p[1] for p in pts)), (rx + across, max(p[1] for p in pts))


def tongue_cutters(t: Tongue) -> list[Solid]:
    """The U-shaped slot round the tongue (through the plate) and, where the plate is thicker
    than the tongue, the pocket on its outer face that thins it."""
    ov = CUTTER_OVERLAP_MM
    outer, floor = t.z_mm  # the back plate: outer face (more negative) and inner floor
    half, s = t.width_mm / 2, t.slot_mm
    cuts = []
    zs = (outer - ov, floor + ov)
    for lo_side in (-1.0, 1.0):
        (x0, y0), (x1, y1) = _footprint(t, (0.0, t.length_mm + s), half + s)
        (a0, b0), (a1, b1) = _footprint(t, (0.0, t.length_mm + s), half)
        if t.direction[0]:  # slots on the +-y sides
            ys = (y0, b0) if lo_side < 0 else (b1, y1)
            cuts.append(box((x0, ys[0], zs[0]), (x1, ys[1], zs[1])))
        else:
            xs = (x0, a0) if lo_side < 0 else (a1, x1)
            cuts.append(box((xs[0], y0, zs[0]), (xs[1], y1, zs[1])))
    (x0, y0), (x1, y1) = _footprint(t, (t.length_mm, t.length_mm + s), half + s)
    cuts.append(box((x0, y0, zs[0]), (x1, y1, zs[1])))
    if floor - outer > t.thickness_mm + ov:
        (x0, y0), (x1, y1) = _footprint(t, (0.0, t.length_mm + s), half + s)
        cuts.append(box((x0, y0, outer - ov), (x1, y1, floor - t.thickness_mm)))
    return cuts


def strip_box(strip: LinkStrip) -> Solid:
    """What a link strip keeps out of its plate's view cut-back."""
    ov = CUTTER_OVERLAP_MM
    z0, z1 = strip.z_mm
    return box((strip.x_mm[0], strip.y_mm[0], z0 - ov), (strip.x_mm[1], strip.y_mm[1], z1 + ov))


def seat_domes(seat: PhoneSeat) -> list[Solid]:
    """The datum pads and the tongue's contact dome."""
    domes = [dome_solid(p) for p in seat.pads]
    if seat.tongue is not None:
        domes.append(dome_solid(seat.tongue.dome))
    return domes


def relief_box(relief: ScreenRelief, y_open_mm: float) -> Solid:
    """The screen relief's cutter, from `y_open_mm` (past the cradle's open end) up."""
    ov = CUTTER_OVERLAP_MM
    z0, z1 = relief.z_mm
    return box((relief.x_mm[0], y_open_mm, z0 - ov), (relief.x_mm[1], relief.y_top_mm, z1 + ov))


def lead_in_cutter(lead_in_mm: float, half_x: float, half_z: float, y_open: float) -> Solid:
    """A 45 deg chamfer round the cavity's mouth at y = `y_open` (the open end), `lead_in_mm`
    deep: a frustum from the cavity grown by the lead-in (just past the end) to the cavity."""
    ov = CUTTER_OVERLAP_MM
    grow = lead_in_mm + ov
    mouth = Plane(origin=(0, y_open - ov, 0), x_dir=(1, 0, 0), z_dir=(0, 1, 0))
    return frustum(
        mouth, (2 * (half_x + grow), 2 * (half_z + grow)), (2 * half_x, 2 * half_z), grow
    )

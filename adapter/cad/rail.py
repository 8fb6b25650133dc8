"""A slider rail (built in its camera frame K, placed in the phone frame): the head the
carriage runs on, chamfered toward its web so it prints unsupported, the web down to the
cradle's bed face, the scale and the end-stop groove (`adapter.sizing.slider`). The cradle
fuses the rail and web and cuts the rest (`adapter.cad.cradle`)."""

from __future__ import annotations

from build123d import Compound, FontStyle, Plane, Polygon, Solid, Text, extrude

from adapter.cad.deboss import Deboss, layered_deboss, room_in_plane
from adapter.cad.geom import box, loc, native_stderr_silenced
from adapter.sizing.parts import CUTTER_OVERLAP_MM, ArmDims
from adapter.sizing.slider import SCALE_FONT_MM, SCALE_MAJOR_MM, SCALE_NUMBER_MARGIN_MM

SCALE_NUMBER_GAP_MM = 0.8
"""Least gap between two numbers along the rail (two 0.4 mm lines of plastic)."""


def rail_solids(d: ArmDims) -> tuple[list[Solid], list[Solid], list[Deboss]]:
    """(rail head + web, tick and groove cutters, the scale's numbers) of one rail, in the
    phone frame."""
    hx, (y0, y1), ch = d.rail_half_x_mm, d.rail_y_mm, d.rail_chamfer_mm
    wd = d.web_dir_x
    # head outline in (X, Y), chamfered at 45 deg toward the web so it prints unsupported
    head = [
        (-wd * hx, y0),
        (-wd * hx, y1),
        (wd * (hx - ch), y1),
        (wd * hx, y1 - ch),
        (wd * hx, y0 + ch),
        (wd * (hx - ch), y0),
    ]
    z0, z1 = d.rail_z_mm
    # an explicit direction: the outline's winding flips with the web side
    rail = extrude(Plane.XY.offset(z0) * Polygon(*head, align=None), amount=z1 - z0, dir=(0, 0, 1))
    yc = (y0 + y1) / 2
    web = _web(d, z0, z1, yc)
    ticks = [*scale_cutters(d), stop_groove_cutter(d)]
    place = loc(d.k2phone)
    numbers = [n.moved(place) for n in scale_number_debosses(d)]
    return [place * rail, place * web], [place * t for t in ticks], numbers


def _web(d: ArmDims, z0: float, z1: float, yc: float) -> Solid:
    """The web from inside the head to the bed face (K): `web_half_y_mm` thick out to
    `web_thick_x_mm`, narrowing at 45 deg to `web_thin_half_y_mm` (so it prints: the cradle
    lies on its bed face, X up), or thick all the way."""
    wd, ov = d.web_dir_x, CUTTER_OVERLAP_MM
    x_in, x_end, wh = (
        wd * (d.rail_half_x_mm - d.rail_chamfer_mm - ov),
        d.web_x_end_mm,
        d.web_half_y_mm,
    )
    if d.web_thin_half_y_mm <= 0:
        xs = sorted((x_in, x_end))
        return box((xs[0], yc - wh, z0), (xs[1], yc + wh, z1))
    th, xa, xb = d.web_thin_half_y_mm, wd * d.web_thick_x_mm, wd * d.web_taper_x_mm()
    half = [(x_in, wh), (xa, wh), (xb, th), (x_end, th)]
    outline = [(x, yc - h) for x, h in half] + [(x, yc + h) for x, h in reversed(half)]
    # an explicit direction: the outline's winding flips with the web side
    return extrude(
        Plane.XY.offset(z0) * Polygon(*outline, align=None), amount=z1 - z0, dir=(0, 0, 1)
    )


def scale_cutters(d: ArmDims) -> list[Solid]:
    """The scale's lines, cut `tick_depth_mm` into the rail's screw-side face (the top face
    when the cradle prints): each across the strip between the face's -Y edge and the stop
    groove; the zero line (double width) and every `SCALE_MAJOR_MM` from it across both strips."""
    ov, g, hx = CUTTER_OVERLAP_MM, d.stop, d.rail_half_x_mm
    y0, y1 = d.rail_y_mm
    yc = (y0 + y1) / 2
    xs = sorted((-d.web_dir_x * (hx + ov), -d.web_dir_x * (hx - d.tick_depth_mm)))
    low, high = (y0 - ov, yc - g.half_y_mm + ov), (yc + g.half_y_mm - ov, y1 + ov)
    z0 = d.tick_z_mm[d.tick_zero_index]
    out = []
    for i, z in enumerate(d.tick_z_mm):
        major = abs(round((z - z0) / SCALE_MAJOR_MM) * SCALE_MAJOR_MM - (z - z0)) < 1e-6
        half = d.tick_width_mm * (1.0 if i == d.tick_zero_index else 0.5)
        for ya, yb in (low, high) if major else (low,):
            out.append(box((xs[0], ya, z - half), (xs[1], yb, z + half)))
    return out


def stop_groove_cutter(d: ArmDims) -> Solid:
    """The end-stop groove in the rail's screw-side face (K): the clamp screw's tip runs in it
    and its closed ends stop the arm (`adapter.sizing.slider`)."""
    ov, g = CUTTER_OVERLAP_MM, d.stop
    yc = (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2
    xs = sorted(
        (-d.web_dir_x * (d.rail_half_x_mm + ov), -d.web_dir_x * (d.rail_half_x_mm - g.depth_mm))
    )
    return box((xs[0], yc - g.half_y_mm, g.z_mm[0]), (xs[1], yc + g.half_y_mm, g.z_mm[1]))


def scale_labels(d: ArmDims) -> list[tuple[float, str]]:
    """(Z_K, text) of the scale's numbers: every `SCALE_MAJOR_MM` from the zero line, in mm of
    slider offset ("-5", "0", "5", ...; positive away from the phone)."""
    z0 = d.tick_z_mm[d.tick_zero_index]
    out = []
    for z in d.tick_z_mm:
        k = round((z - z0) / SCALE_MAJOR_MM)
        if abs(k * SCALE_MAJOR_MM - (z - z0)) < 1e-6:
            mm = k * SCALE_MAJOR_MM
            out.append((z, f"{mm:g}"))  # no "+": it would crowd the next number
    return out


def scale_number_glyphs(d: ArmDims) -> list[tuple[Plane, Compound]]:
    """The scale's numbers as 2D glyphs, each with the plane of its deboss's floor (K): their
    digits `SCALE_FONT_MM` tall (bold), on the rail head's -Y face (toward the phone's body,
    seen from outside), each centred on its line, reading along the rail. A number that would
    touch its neighbour is left out (the line still marks the place)."""
    band = d.number_band_mm()
    if band is None:
        return []
    lo, hi = band  # along -web_dir_x from the head's centre
    x_centre, height = -d.web_dir_x * (lo + hi) / 2, min(SCALE_FONT_MM, hi - lo)
    out, last_end = [], -float("inf")
    with native_stderr_silenced():  # fontconfig starts on the first text
        digit = Text("0", font_size=1.0, font_style=FontStyle.BOLD).bounding_box().size.Y
    font = height / digit  # the digits, not the font's em, are this tall
    for z, text in scale_labels(d):
        with native_stderr_silenced():
            glyphs = Text(text, font_size=font, font_style=FontStyle.BOLD)
        half = glyphs.bounding_box().size.X / 2
        if z - half < last_end + SCALE_NUMBER_GAP_MM:
            continue
        last_end = z + half
        face = Plane(
            origin=(x_centre, d.rail_y_mm[0] + d.tick_depth_mm, z),
            x_dir=(0, 0, 1),
            z_dir=(0, -1, 0),
        )
        out.append((face, glyphs))
    return out


def scale_number_cutters(d: ArmDims) -> list[Solid]:
    """The scale's numbers (`scale_number_glyphs`), debossed `tick_depth_mm` into the rail
    head's -Y face (K)."""
    ov = CUTTER_OVERLAP_MM
    return [face * extrude(g, amount=d.tick_depth_mm + ov) for face, g in scale_number_glyphs(d)]


def scale_number_room(d: ArmDims, face: Plane) -> tuple[float, float, float, float]:
    """The flat face a number's layer may take (`adapter.cad.deboss`), in its plane: across,
    the band grown by half its margin to the head's edges; along, the rail less that much at
    each end."""
    lo, hi = d.number_band_mm() or (0.0, 0.0)
    grow = SCALE_NUMBER_MARGIN_MM / 2
    xs = sorted((-d.web_dir_x * (lo - grow), -d.web_dir_x * (hi + grow)))
    z0, z1 = d.rail_z_mm[0] + grow, d.rail_z_mm[1] - grow
    y = face.origin.Y
    return room_in_plane(face, [(xs[0], y, z0), (xs[1], y, z1)])


def scale_number_debosses(d: ArmDims) -> list[Deboss]:
    """The scale's numbers as debosses in K (`adapter.cad.deboss`), each layered where its
    glyphs keep inside the flat face (`scale_number_room`)."""
    return [
        layered_deboss(g.faces(), face, d.tick_depth_mm, scale_number_room(d, face))
        for face, g in scale_number_glyphs(d)
    ]

"""Phone dummy: the body (corner radius followed) with its camera bumps, in the phone frame.
Used in the assembly and the interference checks; never exported as a print."""

from __future__ import annotations

from build123d import Pos, Solid, extrude

from adapter.cad.geom import fuse_all, rounded_rectangle
from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.sizing.parts import CUTTER_OVERLAP_MM


def build_phone_dummy(design: ResolvedDesign) -> Solid:
    """The phone body x in +-W/2, y in [-H, 0], z in +-t/2, plus each camera's bump (mm)."""
    w, h, t, r = (
        design.body_width_mm,
        design.body_height_mm,
        design.body_thickness_mm,
        design.body_corner_radius_mm,
    )
    outline = rounded_rectangle(w, h, r)
    body = Pos(0, -h / 2, -t / 2) * extrude(outline, amount=t)
    bumps = []
    for n in CAMERA_NAMES:
        cam = design.cameras[n]
        b = cam.bump
        if b is None or b.height_mm <= 0:
            continue
        shape = rounded_rectangle(b.size_x_mm, b.size_y_mm, b.corner_radius_mm)
        s = float(cam.axis[2])
        ov = CUTTER_OVERLAP_MM  # sunk into the body so the fuse gives one solid
        z0 = b.centre_mm[2] - s * ov
        bump = extrude(shape, amount=b.height_mm + ov)
        if s < 0:
            bump = Pos(0, 0, -(b.height_mm + ov)) * bump
        bumps.append(Pos(b.centre_mm[0], b.centre_mm[1], z0) * bump)
    solid = fuse_all(body, bumps, "phone dummy")
    solid.label = "phone_dummy"
    return solid

"""Gate checks of the sliders: the end stops, from the built cradle's mesh, and the clamped
play, from the fit clearances and the carriage's length (`adapter.sizing.slider`).

- `slider.end_stop.<camera>`: the clamp screw (a cylinder of its thread diameter, loosened
  until its tip is half way into the stop groove) moved with the arm to each end of the travel
  is clear of the cradle, and 1 mm past either end it runs into the cradle (the groove's end).
- `slider.play.<camera>`: the carriage's tilt on its rail once clamped.
"""

from __future__ import annotations

import manifold3d
import numpy as np

from adapter.cad.assembly import BuiltAdapter
from adapter.cad.validity import to_manifold
from adapter.checks import Check
from adapter.design import CAMERA_NAMES
from adapter.sizing.parts import ArmDims
from adapter.sizing.slider import (
    LOOSENED_ENGAGEMENT_FRACTION,
    SLIDER_PLAY_LIMIT_DEG,
    clamped_play_deg,
)

STOP_PROBE_MM = 1.0
"""How far past each end of the travel the arm is pushed to find its stop."""
COLLISION_LIMIT_MM3 = 1e-3
"""Overlap volumes up to this are mesh noise."""
CIRCLE_SEGMENTS = 24
"""Facets of the screw's cylinder."""


def screw_solid(d: ArmDims, slider_offset_mm: float) -> manifold3d.Manifold:
    """The loosened clamp screw in the phone frame with the arm at `slider_offset_mm`: along
    -web_dir_x from its tip (in the groove) out to the clamp boss's outer face."""
    g = d.stop
    tip = d.rail_half_x_mm - LOOSENED_ENGAGEMENT_FRACTION * g.depth_mm
    head = d.cavity_half_x_mm + d.clamp.boss_length_mm
    cyl = manifold3d.Manifold.cylinder(
        head - tip, g.screw_radius_mm, g.screw_radius_mm, CIRCLE_SEGMENTS
    )
    # the cylinder runs along +z from 0: turn it onto -web_dir_x * X (K), from the tip outward
    wd = d.web_dir_x
    to_k = np.zeros((3, 4))
    to_k[:, 2] = (-wd, 0.0, 0.0)
    to_k[:, 0] = (0.0, 0.0, 1.0)
    to_k[:, 1] = np.cross(to_k[:, 2], to_k[:, 0])
    to_k[:, 3] = (-wd * tip, (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2, d.clamp_z_mm)
    place = d.arm2phone(slider_offset_mm)
    out = place[:3, :3] @ to_k[:, :3]
    full = np.zeros((3, 4))
    full[:, :3] = out
    full[:, 3] = place[:3, :3] @ to_k[:, 3] + place[:3, 3]
    return cyl.transform(full)


def end_stop(d: ArmDims, cradle: manifold3d.Manifold) -> dict[float, float]:
    """Overlap (mm^3) of the screw with the cradle at -travel-probe, -travel, +travel,
    +travel+probe."""
    t = d.travel_mm
    return {
        off: float((cradle ^ screw_solid(d, off)).volume())
        for off in (-t - STOP_PROBE_MM, -t, t, t + STOP_PROBE_MM)
    }


def end_stop_check(camera: str, d: ArmDims, overlap: dict[float, float]) -> Check:
    t = d.travel_mm
    inner = [overlap[-t], overlap[t]]
    outer = [overlap[-t - STOP_PROBE_MM], overlap[t + STOP_PROBE_MM]]
    free_inside = all(v <= COLLISION_LIMIT_MM3 for v in inner)
    stopped = [v > COLLISION_LIMIT_MM3 for v in outer]
    ok = free_inside and all(stopped)
    if ok:
        value = f"stops within {STOP_PROBE_MM:g} mm past both ends of +/-{t:g} mm"
    elif not free_inside:
        value = "the screw hits the groove's end inside the travel"
    else:
        ends = [e for e, s in zip(("-", "+"), stopped, strict=True) if not s]
        value = f"no stop at the {' and '.join(ends)} end: the arm slides off the rail"
    return Check(
        f"slider.end_stop.{camera}",
        ok,
        value,
        f"free over +/-{t:g} mm, blocked {STOP_PROBE_MM:g} mm past each end",
        "screw (loosened, tip half way into the groove) against the cradle: "
        + ", ".join(f"{off:+g} mm {v:.2f} mm^3" for off, v in overlap.items()),
        float(sum(stopped)),
        2.0,
    )


def play_check(camera: str, d: ArmDims) -> Check:
    length = d.z_carriage_mm[1] - d.z_carriage_mm[0]
    clamped, unclamped = clamped_play_deg(
        length,
        d.cavity_half_x_mm - d.rail_half_x_mm,
        (d.rail_y_mm[1] - d.rail_y_mm[0]) / 2,
        d.slot_half_y_mm,
        d.web_half_y_mm,
    )
    return Check(
        f"slider.play.{camera}",
        clamped <= SLIDER_PLAY_LIMIT_DEG,
        f"{clamped:.3f} deg clamped",
        f"<= {SLIDER_PLAY_LIMIT_DEG:g} deg",
        f"{length:.1f} mm carriage; {unclamped:.2f} deg before the screw is tight; the screw "
        "seats the rail's chamfers on the web slot's edges",
        clamped,
        SLIDER_PLAY_LIMIT_DEG,
    )


def slider_checks(built: BuiltAdapter) -> list[Check]:
    cradle = to_manifold(built.meshes["cradle"])
    out = []
    for cam in CAMERA_NAMES:
        d = built.arms[f"arm_{cam}"].dims
        out.append(end_stop_check(cam, d, end_stop(d, cradle)))
        out.append(play_check(cam, d))
    return out

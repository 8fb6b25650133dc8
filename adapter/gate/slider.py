"""Gate checks of the sliders: the end stops, from the built cradle's mesh, and the clamped
play, from the fit clearances and the carriage's length (`adapter.sizing.slider`).

- `slider.end_stop.<camera>`: the shoe's nub (backed out as far as the loosened screw lets
  the shoe give) moved with the arm to each end of the travel is clear of the cradle, and 1 mm
  past either end it runs into the cradle (the groove's end).
- `slider.play.<camera>`: the carriage's tilt on its rail once clamped.
- `slider.shoe.<camera>`: on the arm's mesh, the screw's hole is clear down to the shoe, the
  shoe stands between the screw and the rail, its slots are open (it is free to press) and its
  nub is there; the shoe bears on the rail over several times the screw tip's section and bends
  under the PLA limit when its nub rides over the rail.
"""

from __future__ import annotations

import math

import manifold3d
import numpy as np

from adapter.cad.assembly import BuiltAdapter
from adapter.checks import Check
from adapter.design import CAMERA_NAMES
from adapter.sizing.parts import ArmDims
from adapter.sizing.seat import PLA_STRAIN_LIMIT
from adapter.sizing.slider import (
    LOOSENED_ENGAGEMENT_FRACTION,
    SHOE_AREA_RATIO_MIN,
    SHOE_LOOSENED_MM,
    SLIDER_PLAY_LIMIT_DEG,
    clamped_play_deg,
)

STOP_PROBE_MM = 1.0
"""How far past each end of the travel the arm is pushed to find its stop."""
COLLISION_LIMIT_MM3 = 1e-3
"""Overlap volumes up to this are mesh noise."""
CIRCLE_SEGMENTS = 24
"""Facets of the screw's cylinder."""
PROBE_INSET_MM = 0.1
"""The shoe's probes stand this far inside the slots and the nub they test (mesh noise)."""
NUB_PROBE_FRACTION = 0.8
"""The nub's probe is this share of its tip's half-size."""
SHOE_FILL_MIN = 0.9
"""A probe counts as filled when this share of it is plastic."""


def _clamp_frame(d: ArmDims) -> np.ndarray:
    """4x4 clamp frame -> K (as the arm's builder places its clamp)."""
    wd = d.web_dir_x
    out = np.eye(4)
    out[:3, 0] = (-wd, 0.0, 0.0)
    out[:3, 1] = (0.0, 0.0, 1.0)
    out[:3, 2] = np.cross(out[:3, 0], out[:3, 1])
    out[:3, 3] = (-wd * d.cavity_half_x_mm, (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2, d.clamp_z_mm)
    return out


def _in_phone(m: manifold3d.Manifold, clamp2k: np.ndarray, place: np.ndarray):
    full = place @ clamp2k
    return m.transform(full[:3, :4])


def screw_solid(d: ArmDims, slider_offset_mm: float) -> manifold3d.Manifold:
    """The stop with the screw loosened, in the phone frame with the arm at `slider_offset_mm`:
    the shoe's nub with its ramps, backed `SHOE_LOOSENED_MM` out (as far as the loosened screw
    lets the shoe give: a ramp pushed by the groove's end cannot lift it further); without a
    shoe, the screw from its tip (half way into the groove) out to the clamp boss's outer
    face."""
    place = d.arm2phone(slider_offset_mm)
    c2k = _clamp_frame(d)
    s = d.shoe
    if s is not None:
        h, n, x0 = s.nub_half_mm, s.nub_mm, -s.nub_mm + SHOE_LOOSENED_MM
        thin = 0.01
        tip = _box((x0, -h, -h), (x0 + thin, h, h))
        base = _box((x0 + n - thin, -h - n, -h), (x0 + n, h + n, h))
        return _in_phone(manifold3d.Manifold.batch_hull([tip, base]), c2k, place)
    g = d.stop
    tip = d.rail_half_x_mm - LOOSENED_ENGAGEMENT_FRACTION * g.depth_mm
    head = d.cavity_half_x_mm + d.clamp.boss_length_mm
    cyl = manifold3d.Manifold.cylinder(
        head - tip, g.screw_radius_mm, g.screw_radius_mm, CIRCLE_SEGMENTS
    )
    # the cylinder runs along +z from 0: turn it onto the clamp's x, from the tip outward
    turn = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0]])
    cyl = cyl.transform(turn).translate((tip - d.cavity_half_x_mm, 0.0, 0.0))
    return _in_phone(cyl, c2k, place)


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
        (
            f"the shoe's nub (screw backed {SHOE_LOOSENED_MM:g} mm off the shoe)"
            if d.shoe is not None
            else "screw (loosened, tip half way into the groove)"
        )
        + " against the cradle: "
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


def _box(lo, hi) -> manifold3d.Manifold:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return manifold3d.Manifold.cube(tuple(hi - lo)).translate(tuple(lo))


def shoe_findings(d: ArmDims, arm: manifold3d.Manifold) -> dict[str, float]:
    """Overlaps (mm^3) with the arm (its mesh in K) of: the screw (its thread) in its hole down
    to the shoe's back (`hole`, clear), run on through to the rail's face (`shoe`, the shoe is
    in its way), the slots behind and beside the shoe (`free`: clear, it moves), the nub
    (`nub`, there); the nub's probe volume (`nub_probe`)."""
    s = d.shoe
    assert s is not None
    c2k = _clamp_frame(d)
    r = d.stop.screw_radius_mm
    turn = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0]])

    def screw(x0: float, x1: float) -> manifold3d.Manifold:
        cyl = manifold3d.Manifold.cylinder(x1 - x0, r, r, CIRCLE_SEGMENTS)
        return cyl.transform(turn).translate((x0, 0.0, 0.0)).transform(c2k[:3, :4])

    e = PROBE_INSET_MM
    hw, sl, (b0, b1) = s.half_width_mm, s.slot_mm, s.back_slot_x_mm
    y0, y1 = s.y_open_mm + e, s.y_root_mm - e
    wall = d.clamp.wall_mm
    free = [
        _box((b0 + e, y0, -hw - sl + e), (b1 - e, y1, hw + sl - e)),
        _box((e, y0, hw + e), (wall - e, y1, hw + sl - e)),
        _box((e, y0, -hw - sl + e), (wall - e, y1, -hw - e)),
    ]
    h = s.nub_half_mm * NUB_PROBE_FRACTION
    nub = _box((-s.nub_mm + e, -h, -h), (-e, h, h))
    slider_c = d.cavity_half_x_mm - d.rail_half_x_mm
    return {
        "hole": float((arm ^ screw((b0 + b1) / 2, d.clamp.boss_length_mm)).volume()),
        "shoe": float((arm ^ screw(-slider_c, b0 - e)).volume()),
        "free": float(sum((arm ^ f.transform(c2k[:3, :4])).volume() for f in free)),
        "nub": float((arm ^ nub.transform(c2k[:3, :4])).volume()),
        "nub_probe": float(nub.volume()),
        "shoe_probe": float(math.pi * r * r * (b0 - e + slider_c)),
    }


def shoe_check(camera: str, d: ArmDims, found: dict[str, float]) -> Check:
    s = d.shoe
    assert s is not None
    tip = math.pi * d.stop.screw_radius_mm**2
    ratio = s.bearing_mm2 / tip
    problems = []
    if found["hole"] > COLLISION_LIMIT_MM3:
        problems.append(f"the screw's hole is blocked ({found['hole']:.2f} mm^3)")
    if found["shoe"] < SHOE_FILL_MIN * found["shoe_probe"]:
        problems.append("the screw reaches the rail past the shoe")
    if found["free"] > COLLISION_LIMIT_MM3:
        problems.append(f"the shoe is not cut free ({found['free']:.2f} mm^3 in its slots)")
    if found["nub"] < SHOE_FILL_MIN * found["nub_probe"]:
        problems.append("no nub in the stop groove")
    if ratio < SHOE_AREA_RATIO_MIN:
        problems.append(f"bearing only {ratio:.1f} x the screw tip")
    if s.strain > PLA_STRAIN_LIMIT:
        problems.append(f"the shoe strains {s.strain:.2%} riding over the rail")
    return Check(
        f"slider.shoe.{camera}",
        not problems,
        f"the screw presses a {s.bearing_mm2:.0f} mm^2 shoe ({ratio:.1f} x its tip)"
        if not problems
        else "; ".join(problems),
        f"the screw's hole clear to the shoe, the shoe in its way to the rail and cut free, a "
        f"nub in the groove; bearing >= {SHOE_AREA_RATIO_MIN:g} x the tip's section; strain "
        f"<= {PLA_STRAIN_LIMIT:.0%}",
        f"overlaps with the arm: hole {found['hole']:.3f} mm^3, shoe under the screw "
        f"{found['shoe']:.1f} of {found['shoe_probe']:.1f} mm^3, slots {found['free']:.3f} mm^3, "
        f"nub {found['nub']:.1f} of {found['nub_probe']:.1f} mm^3; the shoe "
        f"{s.y_root_mm - s.y_open_mm:.1f} mm long bends {s.strain:.2%} when its "
        f"{s.nub_mm:g} mm nub rides over the rail (screw backed out)",
        ratio,
        SHOE_AREA_RATIO_MIN,
    )


def slider_checks(built: BuiltAdapter) -> list[Check]:
    cradle = built.manifold("cradle")
    out = []
    for cam in CAMERA_NAMES:
        d = built.arms[f"arm_{cam}"].dims
        out.append(end_stop_check(cam, d, end_stop(d, cradle)))
        out.append(play_check(cam, d))
        if d.shoe is not None:
            arm = built.manifold(f"arm_{cam}")
            out.append(shoe_check(cam, d, shoe_findings(d, arm)))
    return out

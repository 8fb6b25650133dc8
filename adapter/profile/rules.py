"""Cross-field rules: combinations of valid values that still cannot be built or make no sense.

Each rule names the YAML path it is about, the values involved and what to change.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from adapter.errors import Problem
from adapter.profile.schema import Profile
from adapter.profile.schema_phone import Body, Bump, Camera

MIN_ROUND_RADIUS_MM = 0.1
"""A corner radius is 0 (square) or at least this. OCCT's fillet fails (StdFail_NotDone) at
1e-6 mm and below and builds from 1e-5 mm (measured on the Mi A2, body and bump); 0.1 mm, a
quarter of the 0.4 mm nozzle, is the smallest round a print shows, so nothing is lost."""

CORNER_TOLERANCE_MM = 0.01
"""How far a bump may seem to reach past the body's rounded corner and still be taken as on the
face: rounding of measured values (the cradle's cavity clearance, tenths of a mm, takes it)."""


def _radius_problem(path: str, radius_mm: float, say) -> None:
    if 0 < radius_mm < MIN_ROUND_RADIUS_MM:
        say(
            path,
            radius_mm,
            f"must be 0 (square corners) or at least {MIN_ROUND_RADIUS_MM:g} mm: smaller rounds "
            "do not print and the CAD kernel cannot build them",
        )


def bump_past_corner_mm(body: Body, bump: Bump) -> float:
    """How far (mm) a bump's rounded rectangle reaches past the body's rounded corners in plan;
    0 when it lies within them. The bump is its inner rectangle grown by its corner
    radius rb, the body its own grown by r: the bump is inside the body when each corner of its
    inner rectangle lies within r - rb of the body's inner rectangle. Only a corner in a
    body's corner square (both edges nearer than r) can fail that alone; the bump's bounding
    rectangle is checked against the body's edges separately. A bump rounder than the body
    (rb >= r) is inside whenever its rectangle is."""
    r, rb = body.corner_radius_mm, bump.corner_radius_mm
    if rb >= r:
        return 0.0
    hx, hy = bump.width_mm / 2 - rb, bump.length_mm / 2 - rb
    worst = 0.0
    for x in (bump.centre_from_left_mm - hx, bump.centre_from_left_mm + hx):
        for y in (bump.centre_from_top_mm - hy, bump.centre_from_top_mm + hy):
            dx, dy = min(x, body.width_mm - x), min(y, body.height_mm - y)
            if dx < r and dy < r:
                worst = max(worst, math.hypot(r - dx, r - dy) - (r - rb))
    return worst


def _camera_problems(name: str, cam: Camera, profile: Profile, say) -> None:
    body = profile.phone.body
    base = f"cameras.{name}"
    oc = cam.optical_centre
    if oc.from_top_mm >= body.height_mm:
        say(
            f"{base}.optical_centre.from_top_mm",
            oc.from_top_mm,
            f"must be less than the body height ({body.height_mm:g} mm): the camera is off the "
            "phone",
        )
    if oc.from_left_mm >= body.width_mm:
        say(
            f"{base}.optical_centre.from_left_mm",
            oc.from_left_mm,
            f"must be less than the body width ({body.width_mm:g} mm): the camera is off the phone",
        )
    bump = cam.bump
    if bump is not None:
        half_w, half_l = bump.width_mm / 2, bump.length_mm / 2
        if (
            bump.centre_from_top_mm - half_l < 0
            or bump.centre_from_top_mm + half_l > body.height_mm
            or bump.centre_from_left_mm - half_w < 0
            or bump.centre_from_left_mm + half_w > body.width_mm
        ):
            say(f"{base}.bump", None, "the bump reaches past the edge of the body")
        elif (
            body.corner_radius_mm * 2 < body.width_mm  # else the radius itself is refused
            and (past := bump_past_corner_mm(body, bump)) > CORNER_TOLERANCE_MM
        ):
            say(
                f"{base}.bump",
                None,
                f"the bump reaches {past:.2f} mm past the body's rounded corner "
                f"(phone.body.corner_radius_mm = {body.corner_radius_mm:g}): a bump lies on the "
                "face, so give its own corner radius or move it in from the corner",
            )
        if (
            abs(oc.from_top_mm - bump.centre_from_top_mm) > half_l
            or abs(oc.from_left_mm - bump.centre_from_left_mm) > half_w
        ):
            say(f"{base}.bump", None, "the optical centre is not on the bump")
        _radius_problem(f"{base}.bump.corner_radius_mm", bump.corner_radius_mm, say)
        if bump.corner_radius_mm > min(half_w, half_l):
            say(
                f"{base}.bump.corner_radius_mm",
                bump.corner_radius_mm,
                f"must be at most half the bump's smaller side ({min(half_w, half_l):g} mm)",
            )
    h_deg, v_deg = cam.fov.angles_deg(cam.image.width_px / cam.image.height_px)
    if not (5 < v_deg <= h_deg < 170):
        say(
            f"{base}.fov",
            None,
            f"gives {h_deg:.1f} x {v_deg:.1f} deg, which is not a camera "
            "field of view (5 to 170 deg, horizontal >= vertical)",
        )


def _mirror_problems(profile: Profile, say) -> None:
    """The mirror must stay in front of the lens it faces (the same stock for both cameras)."""
    mirror = profile.design.mirror
    beta = math.radians(mirror.angle_deg)
    half_rise = mirror.side_mm * math.sin(beta) / 2
    if 2 * mirror.distance_mm <= mirror.side_mm * math.sin(beta):
        say(
            "design.mirror.distance_mm",
            mirror.distance_mm,
            f"2 b_m must exceed l_m sin(beta) = {2 * half_rise:.2f} mm: the {mirror.side_mm:g} mm "
            f"mirror at {mirror.angle_deg:g} deg would reach behind the camera; increase "
            "distance_mm, lower angle_deg or use a smaller mirror",
        )
        return
    # b_m is measured from the lens (on the bump's top); a back-surface mirror's glass stands in
    # front of its reflecting plane, toward the camera.
    glass = mirror.thickness_mm * math.cos(beta) if mirror.kind == "back_surface" else 0.0
    near_edge = mirror.distance_mm - half_rise - glass
    if near_edge <= 0:
        say(
            "design.mirror.distance_mm",
            mirror.distance_mm,
            f"the {mirror.thickness_mm:g} mm back-surface glass would reach {-near_edge:.2f} mm "
            "behind the lens; increase distance_mm, lower angle_deg or use a smaller or thinner "
            "mirror",
        )


def buildability_problems(profile: Profile, origin_of: Callable[[str], str]) -> list[Problem]:
    """Problems with a schema-valid profile that make it unbuildable or meaningless."""
    problems: list[Problem] = []
    seen: set[tuple[str, str]] = set()

    def say(path: str, value: object, rule: str) -> None:
        if (path, rule) in seen:
            return
        seen.add((path, rule))
        problems.append(Problem(origin_of(path), path, rule, value, value is not None))

    body = profile.phone.body
    _radius_problem("phone.body.corner_radius_mm", body.corner_radius_mm, say)
    if body.corner_radius_mm * 2 >= body.width_mm:
        say(
            "phone.body.corner_radius_mm",
            body.corner_radius_mm,
            f"must be less than half the body width ({body.width_mm / 2:g} mm)",
        )
    for i, zone in enumerate(profile.phone.keep_out):
        edge = body.height_mm if zone.side in ("left", "right") else body.width_mm
        if zone.start_mm + zone.length_mm > edge:
            say(
                f"phone.keep_out[{i}]",
                None,
                f"'{zone.name}' runs past the end of the {zone.side} edge "
                f"({zone.start_mm:g} + {zone.length_mm:g} > {edge:g} mm)",
            )
    for name in ("front", "back"):
        _camera_problems(name, getattr(profile.cameras, name), profile, say)
    _mirror_problems(profile, say)
    return problems

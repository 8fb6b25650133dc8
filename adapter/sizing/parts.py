"""Every derived size of the printed parts, computed once from the resolved design.

Pure arithmetic (no build123d). Builders only read `PartDims`; a size that cannot be met raises
`ProfileError` naming the profile value to change.

Frames (mm):
- phone frame: see `adapter.design` (origin at the centre of the clamped end face, +y out of
  the clamped end, +z the screen normal).
- camera frame K of a camera: origin at the camera centre (lens surface on the axis), Z_K along
  the optical axis, Y_K = phone +y, X_K = Y_K x Z_K (= +x for the front camera, -x for the back).
  In K both arms are the same shape, so one builder makes both. `k2phone` maps K to phone.
- mirror frame (u, v, n): `MirrorDesign`'s; in K, u = -X, v = (0, cos b, sin b),
  n = (0, sin b, -cos b) with b = beta, centred at (0, 0, b_m).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from adapter.design import CAMERA_NAMES, CameraName, ResolvedDesign
from adapter.errors import ProfileError
from adapter.sizing.arm import (  # noqa: F401  (re-exported)
    INSERT_WALL_MM,
    MIN_CARRIAGE_LENGTH_FACTOR,
    NUT_SLOT_CLEARANCE_MM,
    ArmDims,
    ClampDims,
    arm_dims,
    bundle_section_bbox,
    clamp_dims,
    mirror_frame_in_k,
    rail_low_y_mm,
)
from adapter.sizing.base import (  # noqa: F401  (re-exported)
    ANGULAR_TOLERANCE_RAD,
    CHORD_TOLERANCE_MM,
    CUTTER_OVERLAP_MM,
)
from adapter.sizing.base import fail as _fail
from adapter.sizing.cradle import (  # noqa: F401  (re-exported)
    CLAMP_MAX_OFFSET_FRACTION,
    KEEP_OUT_MARGIN_MM,
    Box3,
    ClampPlace,
    CradleDims,
    ViewCut,
    check_end_attached,
    check_plates_attached,
    place_phone_clamp,
    view_cut_start,
)
from adapter.sizing.doubler import plate_doublers
from adapter.sizing.label import label_dims
from adapter.sizing.mount import check_mount
from adapter.sizing.openings import Openings
from adapter.sizing.plate_cuts import link_strips, screen_relief
from adapter.sizing.seat import (
    LEAD_IN_MM,
    PhoneSeat,
    box_rects,
    pad_triangles,
    place_tongue,
    seat_avoid,
)
from adapter.sizing.stiffening import (
    rail_box,
    rail_foot,
    seat_keep_out,
    thick_web,
    tongue_keep_out,
    wall_rib,
)
from adapter.sizing.tripod import NoRoomForMount, tripod_dims


@dataclass(frozen=True)
class CradleSection:
    """The cradle's section as sized before its seat (phone frame, mm): the cavity's half
    thickness, the end wall's outer face, the plates' outer faces (back, front) and the view
    cut-backs. What decides whether the cradle's end edge meets a view."""

    inner_half_z_mm: float
    outer_y_max_mm: float
    plate_z_mm: tuple[float, float]
    view_cuts: tuple[ViewCut, ...]


@dataclass(frozen=True)
class PartDims:
    """All derived sizes: the two arms (with rails) and the cradle."""

    arms: dict[CameraName, ArmDims]
    cradle: CradleDims
    chord_tolerance_mm: float

    @property
    def section(self) -> CradleSection:
        """The cradle's section (what `resolve_dims` gave `before_seat`)."""
        c = self.cradle
        return CradleSection(c.inner_half_z_mm, c.outer_y_max_mm, c.plate_z_mm, c.view_cuts)


def _too_long(by_camera: dict[str, float], length: float) -> tuple[str, str]:
    """(YAML path, rule) for a cradle longer than half the phone: the camera whose rail sets
    the length is what sits too far from the clamped end (not the body's height)."""
    far = max(by_camera, key=lambda n: by_camera[n])
    if by_camera[far] >= length - 1e-9:
        return (
            f"cameras.{far}.optical_centre.from_top_mm",
            f"the {far} camera sits too far from the clamped end: its rail makes the cradle "
            f"{length:.1f} mm long, more than half the phone",
        )
    return (
        "phone.body.height_mm",
        f"the cradle would be {length:.1f} mm long, more than half the phone",
    )


def rail_rects(arm: ArmDims) -> list[tuple[float, float, float, float]]:
    """(x0, y0, x1, y1), phone frame, of the rail's head and of its web (its thick part by the
    head and its thin part on to the bed face) on their plate."""
    hx, (y0, y1) = arm.rail_half_x_mm, arm.rail_y_mm
    yc, hw = (y0 + y1) / 2, arm.web_half_y_mm
    rects = [[(-hx, y0), (hx, y1)]]
    if arm.web_thin_half_y_mm > 0:  # thick by the head, a wall thick on to the bed face
        xb, th = arm.web_dir_x * arm.web_taper_x_mm(), arm.web_thin_half_y_mm
        rects += [[(0.0, yc - hw), (xb, yc + hw)], [(xb, yc - th), (arm.web_x_end_mm, yc + th)]]
    else:
        rects.append([(0.0, yc - hw), (arm.web_x_end_mm, yc + hw)])
    out = []
    for pts in rects:
        xy = np.array([(arm.k2phone @ np.array([x, y, 0.0, 1.0]))[:2] for x, y in pts])
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        out.append((float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])))
    return out


def phone_seat(
    d: ResolvedDesign,
    gaps: list[tuple[str, float, float]],
    steps: dict[CameraName, ViewCut],
    length: float,
    half_x: float,
    plate_z: dict[CameraName, tuple[float, float]],
    outer_y: float,
    windows: dict[CameraName, Box3],
    recesses: list[Box3],
    arms: dict[CameraName, ArmDims],
) -> PhoneSeat:
    """The phone seat: datum pads on the front plate, the spring tongue in the back plate, link
    strips for plates that hang on too little wall (`adapter.sizing.seat`)."""
    avoid = {}
    for n in CAMERA_NAMES:
        s = float(d.cameras[n].axis[2])
        mine = [r for r in recesses if (r.lo[2] + r.hi[2]) * s > 0]
        avoid[n] = seat_avoid(d, s, [windows[n]], mine)
    top = {n: (steps[n].y_start_mm if n in steps else 0.0) for n in CAMERA_NAMES}
    strips, sections = link_strips(d, gaps, steps, length, half_x, plate_z, outer_y, avoid)
    back_recesses = [r for r in recesses if r.lo[2] + r.hi[2] < 0]
    # the tongue's slot goes through the plate: clear of the window and the rail's foot
    keep = box_rects([windows["back"]]) + rail_rects(arms["back"])
    triangles = pad_triangles(d, length, top["front"], avoid["front"], plate_z["front"][0])
    for i, pads in enumerate(triangles):  # the largest triangle the tongue fits in
        try:
            tongue = place_tongue(
                d, length, top["back"], keep, back_recesses, plate_z["back"], pads
            )
        except ProfileError:
            if i == len(triangles) - 1:
                raise
            continue
        pad_rects = [
            (p.apex_mm[0] - r, p.apex_mm[1] - r, p.apex_mm[0] + r, p.apex_mm[1] + r)
            for p in pads
            for r in [p.base_radius_mm]
        ]
        front = avoid["front"] + pad_rects + rail_rects(arms["front"])
        relief = screen_relief(d, length, top["front"], front, plate_z["front"])
        return PhoneSeat(pads, tongue, strips, sections, relief, LEAD_IN_MM)
    raise AssertionError("unreachable")


def resolve_dims(
    d: ResolvedDesign, before_seat: Callable[[CradleSection], None] | None = None
) -> PartDims:
    """All derived sizes of the parts. Raises ProfileError when a size cannot be met.

    `before_seat`, if given, is called with the cradle's section once it is sized, before the
    phone seat (the costliest step) is placed; whatever it raises ends the sizing there (the
    optimizer asks the cradle's end edge of each layout there)."""
    w, c = d.wall_thickness_mm, d.cavity_clearance_mm
    ov = CUTTER_OVERLAP_MM
    if w < 1.2:  # the schema's floor; kept here so the builders never see a thinner wall
        raise _fail(d, "design.wall_thickness_mm", "walls must be at least 1.2 mm")
    half_x, half_z = d.body_width_mm / 2 + c, d.body_thickness_mm / 2 + c
    bump_h = {n: (d.cameras[n].bump.height_mm if d.cameras[n].bump else 0.0) for n in CAMERA_NAMES}
    plate_t = {n: w + bump_h[n] for n in CAMERA_NAMES}
    plate_outer_k = c + w  # in K: -bump (face) + bump + c + w, the same for both cameras
    clamp = clamp_dims(d)

    outer_y = c + w
    margin = d.camera_window_margin_mm
    ends = {n: mirror_frame_in_k(d, n) for n in CAMERA_NAMES}

    # camera windows (phone frame), from the bundle at both slider ends, plus the margin
    win_xy = {}
    for n in CAMERA_NAMES:
        cam, s = d.cameras[n], float(d.cameras[n].axis[2])
        bb = bundle_section_bbox(
            ends[n], d.mirrors[n].side_mm, [max(0.0, -bump_h[n] + c), plate_outer_k]
        )
        xs = sorted((cam.centre_mm[0] + s * bb[0], cam.centre_mm[0] + s * bb[2]))
        win_xy[n] = (
            xs[0] - margin,
            cam.centre_mm[1] + bb[1] - margin,
            xs[1] + margin,
            cam.centre_mm[1] + bb[3] + margin,
        )

    # where the reflected view would graze a plate, the cradle is cut flat to the face plane;
    # a step that starts in or near the window takes the window in (one opening, no sliver)
    steps, merged_window = {}, {}
    for n in CAMERA_NAMES:
        s_n = float(d.cameras[n].axis[2])
        y0 = view_cut_start(d, n, s_n * (half_z + plate_t[n]))
        wy1 = win_xy[n][3]
        merged_window[n] = y0 < wy1 + w
        if merged_window[n]:
            y0 = min(y0, wy1 - ov)
        if y0 < outer_y:  # starts before the end wall, never in it (no sliver)
            steps[n] = ViewCut(min(y0, c - ov), s_n, half_z)
        else:
            merged_window[n] = False

    r = d.body_corner_radius_mm
    hb = clamp.boss_half_y_mm
    rails_length = max(-(d.cameras[n].centre_mm[1] + rail_low_y_mm(d, n)) + w for n in CAMERA_NAMES)
    place = place_phone_clamp(d, clamp, steps, half_z, rails_length)
    clamp_y, bed_side = place.y_mm, -place.side

    arms = {n: arm_dims(d, n, bed_side, plate_outer_k, clamp) for n in CAMERA_NAMES}
    for n in CAMERA_NAMES:
        check_mount(d, arms[n].mount)
    by_camera = {n: -(d.cameras[n].centre_mm[1] + arms[n].rail_y_mm[0]) + w for n in CAMERA_NAMES}
    length = max(max(by_camera.values()), -(clamp_y - hb))
    if length > d.body_height_mm / 2:
        raise _fail(d, *_too_long(by_camera, length))

    # openings of the cavity, merged where they meet: genus = openings - 1 (+ the clamp's)
    openings = Openings("rim")

    recesses, windows = [], {}
    for n in CAMERA_NAMES:
        cam, arm = d.cameras[n], arms[n]
        s = arm.sign
        inner_face = s * half_z
        x0, y0, x1, y1 = win_xy[n]
        if x0 < -half_x or x1 > half_x or y1 > c or y0 < -length + w:
            raise _fail(
                d,
                f"cameras.{n}.optical_centre",
                f"the {n} camera's window ({x0:.1f}..{x1:.1f}, {y0:.1f}..{y1:.1f} mm) "
                "reaches the cradle's walls; the camera is too close to an edge",
            )
        rail_y1 = cam.centre_mm[1] + arm.rail_y_mm[1]
        if y0 < rail_y1 + w or (n in steps and steps[n].y_start_mm < rail_y1 + w):
            raise _fail(d, f"cameras.{n}", f"the {n} camera's window reaches under its rail")
        zs = sorted((inner_face - s * ov, s * (half_z + plate_t[n] + ov)))
        windows[n] = Box3((x0, y0, zs[0]), (x1, y1, zs[1]))
        openings.add(f"window-{n}")
        if n in steps:
            openings.add(f"step-{n}")
            if merged_window[n]:
                openings.union(f"window-{n}", f"step-{n}")
        if cam.bump is not None and cam.bump.centre_mm[1] + cam.bump.size_y_mm / 2 + c > -length:
            b = cam.bump
            z0, z1 = sorted((inner_face - s * ov, inner_face + s * (b.height_mm)))
            recesses.append(
                Box3(  # a groove open to the cavity: no new opening
                    (b.centre_mm[0] - b.size_x_mm / 2 - c, -length - ov, z0),
                    (
                        b.centre_mm[0] + b.size_x_mm / 2 + c,
                        b.centre_mm[1] + b.size_y_mm / 2 + c,
                        z1,
                    ),
                )
            )

    cuts, gaps = [], []
    side_links: list[tuple[str, CameraName, float]] = []
    for i, zone in enumerate(d.keep_out):
        key = f"keep-out-{i}"
        a, b = zone.span_mm[0] - KEEP_OUT_MARGIN_MM, zone.span_mm[1] + KEEP_OUT_MARGIN_MM
        z0, z1 = -half_z, half_z
        if zone.edge in ("+x", "-x"):
            if b < -length:
                continue
            openings.add(key)
            sx = 1.0 if zone.edge == "+x" else -1.0
            if a < -length + w:
                a = -length - ov  # runs out of the open end: a notch, no sliver
                openings.union(key, "rim")
            for n, cut in steps.items():
                if b > cut.y_start_mm - ov:  # nothing above it there: one opening
                    b = max(b, cut.y_start_mm + ov)
                    side_links.append((key, n, sx))
            gaps.append((("left" if sx < 0 else "right"), a, b))
            # deep enough to follow the wall round a rounded corner (inside is cavity anyway)
            xs = sorted((sx * (half_x - max(ov, r)), sx * (half_x + w + ov)))
            cuts.append(Box3((xs[0], a, z0), (xs[1], b, z1)))
        elif zone.edge == "+y":
            a, b = max(a, -half_x + w), min(b, half_x - w)
            if b <= a:
                continue
            openings.add(key)
            for n in steps:  # a step opens the end wall's top above the cut
                openings.union(key, f"step-{n}")
            gaps.append(("end", a, b))
            # from deep enough to follow the wall round a rounded corner
            cuts.append(Box3((a, c - max(ov, r), z0), (b, outer_y + ov, z1)))
    check_plates_attached(d, gaps, steps, length, w)
    plate_z = {
        "back": (-(half_z + plate_t["back"]), -half_z),
        "front": (half_z, half_z + plate_t["front"]),
    }
    if before_seat is not None:
        plates = (plate_z["back"][0], plate_z["front"][1])
        before_seat(CradleSection(half_z, outer_y, plates, tuple(steps[n] for n in sorted(steps))))
    seat = phone_seat(d, gaps, steps, length, half_x, plate_z, outer_y, windows, recesses, arms)
    arms = {
        n: thick_web(arms[n], tuple(d.cameras[n].centre_mm), seat_keep_out(seat, n))
        for n in CAMERA_NAMES
    }
    feet = [
        box
        for n in CAMERA_NAMES
        for box in rail_foot(
            arms[n], -length, tuple(d.cameras[n].centre_mm), seat_keep_out(seat, n)
        )
    ]
    boxes = [
        box
        for n in CAMERA_NAMES
        for box in rail_box(
            arms[n], -length, tuple(d.cameras[n].centre_mm), w, seat_keep_out(seat, n)
        )
    ]
    ribs = tuple(
        wall_rib(
            arms[n],
            tuple(d.cameras[n].centre_mm),
            -length,
            outer_y,
            bed_side * (half_x + w),
            w,
            plate_z[n][1] if arms[n].sign > 0 else plate_z[n][0],
        )
        for n in CAMERA_NAMES
    )
    doublers = plate_doublers(
        d,
        arms,
        {n: cut.y_start_mm for n, cut in steps.items()},
        outer_y,
        bed_side * (half_x + w),
        {n: plate_z[n][1] if arms[n].sign > 0 else plate_z[n][0] for n in CAMERA_NAMES},
        {n: box_rects([windows[n]]) + seat_keep_out(seat, n) for n in CAMERA_NAMES},
        {n: tongue_keep_out(seat, n) for n in CAMERA_NAMES},
    )
    strip_sides = {(s.camera, s.side) for s in seat.strips}
    for key, n, sx in side_links:  # a link strip parts a side notch from its plate's cut-back
        if (n, sx) not in strip_sides:
            openings.union(key, f"step-{n}")
    if len(steps) == 2:
        check_end_attached(d, gaps, max(v.y_start_mm for v in steps.values()), outer_y, half_x)
    genus = openings.count() - 1 + clamp.genus + (seat.tongue is not None)
    inner_r = r + c if r > 0 else 0.0
    outer_r = inner_r + w if r > 0 else 0.0
    cradle = CradleDims(
        inner_half_x_mm=half_x,
        inner_half_z_mm=half_z,
        inner_y_max_mm=c,
        length_mm=length,
        outer_y_max_mm=outer_y,
        wall_mm=w,
        inner_radius_mm=inner_r,
        outer_radius_mm=outer_r,
        plate_z_mm=(-(half_z + plate_t["back"]), half_z + plate_t["front"]),
        bump_recesses=tuple(recesses),
        windows=windows,
        keep_out_cuts=tuple(cuts),
        bed_side=bed_side,
        view_cuts=tuple(steps[n] for n in sorted(steps)),
        clamp=clamp,
        clamp_y_mm=clamp_y,
        clamp_z_mm=place.z_mm,
        genus=genus,
        seat=seat,
        rail_feet=tuple(feet),
        rail_boxes=tuple(boxes),
        wall_ribs=ribs,
        plate_doublers=doublers,
    )
    try:
        tripod = tripod_dims(d, cradle, arms)
    except NoRoomForMount as exc:
        cradle = replace(cradle, tripod_refusal=str(exc))
    else:
        label = label_dims(d, tripod, arms["back"], cradle.rail_boxes)
        cradle = replace(cradle, genus=cradle.genus + tripod.genus, tripod=tripod, label=label)
    return PartDims(arms=arms, cradle=cradle, chord_tolerance_mm=CHORD_TOLERANCE_MM)

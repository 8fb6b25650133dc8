"""Sizes of the tripod mount: a 1/4"-20 UNC socket (a captive hex nut) in a foot under the
phone, on a web that hangs from the cradle's bed-side edge. Pure arithmetic; raises
ProfileError.

In use the rig sits on the tripod head with `up` vertical: the phone's normal (+z) when
`targets.subject_along` is `phone_normal` (the paper's rig lies flat, the back camera looks down
into the back mirror), the virtual cameras' baseline (front above back) when it is `baseline`.
The tripod frame T (`tripod2phone`) has its origin on the socket's axis in the contact plane
(the foot's bottom face, which the tripod head presses), z_T = up, y_T along the phone's length
(+y out of the clamped end), x_T = y_T x z_T.

- The contact plane lies `TRIPOD_CLEARANCE_MM` below everything else of the rig (both arms at
  either slider end, the rails), so the head touches only the foot.
- The socket sits under the rig's centre of mass (phone, parts, glass, nut: `rig_mass`),
  moved only as far as it must to stay clear of the back arm's carriage (which slides down and
  off its rail's free end) and to keep a wall round the nut.
- The foot is a block standing on the cradle's bed plane (the cradle prints on that side
  wall, so the foot and web print as prisms standing on the bed); the nut slides in along x_T
  from the foot's inner end face (the slot opens upward as printed) and the tripod screw, from
  below, pulls it onto the floor under it. The flats hold the nut against the screw's torque.
- The web (a plate in the phone's y-z plane, `TRIPOD_WEB_WIDTH_MM` thick, at the bed-side
  edge) joins the foot to the back plate's outer face and the back rail's web, clear of the back
  arm, its window, the view cut-back and the phone seat's tongue. Its inner face is the top
  face as the cradle prints: the label is cut there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adapter.design import ResolvedDesign
from adapter.sizing.arm import ArmDims
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.cradle import CradleDims

UNC_QUARTER_MAJOR_MM = 6.35
"""Major diameter of the 1/4"-20 UNC camera screw (ASME B1.1; ISO 1222 tripod connection)."""
TRIPOD_NUT_ACROSS_FLATS_MM = 11.11
"""A 1/4"-20 finished hex nut is 7/16" across the flats (ASME B18.2.2; fabrication notes)."""
TRIPOD_NUT_THICKNESS_MM = 5.56
"""and 7/32" thick (ASME B18.2.2)."""
TRIPOD_NUT_MASS_G = 3.3
"""Its mass: the hex less the hole, 5.56 mm of steel at 7.85 g/cm^3."""
TRIPOD_NUT_CLEARANCE_MM = 0.3
"""Extra width and thickness of the nut's slot: ASME allows the flats 0.25 mm under nominal,
and FDM slots print about 0.1 mm narrow; the nut slides in by hand."""
TRIPOD_SCREW_HOLE_MM = 7.0
"""Clearance hole for the tripod screw: 6.35 mm thread, FDM holes print 0.1-0.2 mm small."""
TRIPOD_FLOOR_MM = 1.6
"""Plastic between the contact face and the nut (four 0.4 mm lines: the floor is a vertical wall
as printed): a quick-release plate's screw, 4.5 mm or more proud of the plate, still reaches
three threads into the nut."""
TRIPOD_SCREW_REACH_MM = 13.5
"""The bore above the nut takes a screw this far proud of the head (1/2" screws, and a margin)."""
TRIPOD_NUT_WALL_MM = 2.4
"""Least plastic round the nut's flats and corners (six 0.4 mm lines): the flats carry the hand
torque of the tripod's screw."""
TRIPOD_CLEARANCE_MM = 2.0
"""The contact plane lies this far below the lowest point of the rest of the rig: the head's
plate is flat but its rubber is not."""
TRIPOD_GAP_MM = 1.0
"""Air kept between the foot or web and the back arm (and its carriage's path off the rail)."""
TRIPOD_WEB_WIDTH_MM = 8.0
"""Thickness of the web (along the phone's width): five 0.4 mm lines each side of infill; it
carries a couple of newtons over 40-60 mm in bending about its deep (y-z) section."""
TRIPOD_WEB_MIN_WIDTH_MM = 4.0
"""A web thinner than this is not made: the back arm's carriage leaves it too little room."""
TRIPOD_WEB_MIN_JOINT_MM = 5.0
"""The web is fused to the back plate's outer face over at least this much of the plate's
length (with the back rail's web): less and it hangs on the plate's end edge alone."""
PHONE_DENSITY_G_CM3 = 2.0
"""A phone's mass over its body's volume, when the profile gives no `phone.mass_g`: published
masses of the library phones give 1.9 (Mi A2, 166 g) to 2.2 g/cm^3 (iPhone 13, 174 g)."""
GLASS_DENSITY_G_CM3 = 2.5
"""Float glass."""
ARM_FILL_FRACTION = 0.40
"""An arm's volume over its outline's prism (profile area x rim width): the pocket, hollow and
cavity take the rest, the carriage adds to it (0.40 on the built arms of the 50 mm glass, the
iPhones', Pixels' and S23's, with the hollow's lid; 0.62 on the Mi A2's, whose carriage is a
larger share)."""
CRADLE_FILL_FRACTION = 0.65
"""The cradle's volume over its shell-and-rails estimate: windows and cuts take the rest (0.58
on the built iPhone 13, 0.71 on the Mi A2)."""
SOCKET_CLAMP_TOLERANCE_MM = 1e-6
"""Slack on the socket's allowed range (rounding)."""


class NoRoomForMount(Exception):
    """The mount finds no room beside the back arm: the parts are built without it and the gate
    says why (`assembly.tripod_socket` fails)."""


@dataclass(frozen=True)
class MassPoint:
    """A part's mass (g) at its centre of mass (phone frame, mm)."""

    name: str
    mass_g: float
    centre_mm: tuple[float, float, float]


@dataclass(frozen=True)
class TripodDims:
    """The tripod mount (see the module's doc for the frames; mm)."""

    up: tuple[float, float, float]  # vertical in use, phone frame
    tripod2phone: np.ndarray  # T: origin on the socket axis in the contact plane, z_T = up
    bed_side: float  # phone x sign of the cradle's bed face
    bed_x_mm: float  # phone x of the bed face
    slot_dir_x: float  # +-1: the nut's slot opens along this x_T
    foot_x_mm: tuple[float, float]  # x_T extent of the foot (the bed side clipped to the bed)
    foot_half_y_mm: float
    foot_height_mm: float
    hole_mm: float
    floor_mm: float
    slot_z_mm: tuple[float, float]  # z_T of the nut slot
    slot_width_mm: float  # across the flats (along y_T), with clearance
    nut_across_flats_mm: float
    nut_thickness_mm: float
    bore_height_mm: float  # z_T the screw's bore reaches
    web_x_mm: tuple[float, float]  # phone x of the web (sorted)
    web_yz_mm: tuple[tuple[float, float], ...]  # the web's outline in (y, z), phone frame
    masses: tuple[MassPoint, ...]  # the estimate the socket was placed by
    genus: int  # the hole + slot tunnel

    @property
    def socket_mm(self) -> np.ndarray:
        """The socket axis's point in the contact plane (phone frame)."""
        return self.tripod2phone[:3, 3].copy()

    @property
    def up_vec(self) -> np.ndarray:
        return np.asarray(self.up, float)


def up_direction(d: ResolvedDesign) -> np.ndarray:
    """Vertical in use (phone frame): the phone's normal, or the baseline from the back virtual
    camera to the front one (`targets.subject_along`)."""
    if d.targets.subject_along == "phone_normal":
        return np.array([0.0, 0.0, 1.0])
    centres = {}
    for n, cam in d.cameras.items():
        m = d.mirrors[n]
        centres[n] = cam.centre_mm - 2 * np.dot(cam.centre_mm - m.centre_mm, m.normal) * m.normal
    b = centres["front"] - centres["back"]
    return b / np.linalg.norm(b)


def tripod_frame(up: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """4x4 T -> phone: z_T = up, y_T the phone's +y made square to up, x_T = y_T x z_T."""
    y = np.array([0.0, 1.0, 0.0]) - up[1] * up
    y /= np.linalg.norm(y)
    out = np.eye(4)
    out[:3, 0], out[:3, 1], out[:3, 2], out[:3, 3] = np.cross(y, up), y, up, origin
    return out


def phone_mass_g(d: ResolvedDesign) -> float:
    """The profile's phone mass, or its body's volume at `PHONE_DENSITY_G_CM3`."""
    if d.phone_mass_g is not None:
        return d.phone_mass_g
    return d.body_height_mm * d.body_width_mm * d.body_thickness_mm * 1e-3 * PHONE_DENSITY_G_CM3


def _polygon_area_centroid(pts) -> tuple[float, np.ndarray]:
    p = np.asarray(pts, float)
    x, y = p[:, 0], p[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    a = cross.sum() / 2
    c = np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6 * a)
    return abs(a), c


def _arm_mass(d: ResolvedDesign, arm: ArmDims) -> MassPoint:
    area, (cy, cz) = _polygon_area_centroid(arm.profile_yz_mm)
    volume = area * 2 * arm.rim_half_mm * ARM_FILL_FRACTION
    centre = arm.k2phone @ np.array([0.0, cy, cz, 1.0])
    rho = d.printer.filament_density_g_cm3 * 1e-3
    return MassPoint(f"arm_{arm.camera}", volume * rho, tuple(float(v) for v in centre[:3]))


def _cradle_mass(d: ResolvedDesign, c: CradleDims, arms: dict[str, ArmDims]) -> MassPoint:
    """The cradle as plates, side walls, end wall, rails with their webs, the rails' boxes and
    the wall ribs."""
    w, L = c.wall_mm, c.length_mm
    width = 2 * (c.inner_half_x_mm + w)
    plates = width * L * (c.plate_z_mm[1] - c.plate_z_mm[0] - 2 * c.inner_half_z_mm)
    sides = 2 * L * 2 * c.inner_half_z_mm * w
    end = width * (c.plate_z_mm[1] - c.plate_z_mm[0]) * w
    parts = [(plates + sides + end, np.array([0.0, -L / 2, 0.0]))]
    for a in arms.values():
        z0, z1 = a.rail_z_mm
        rail = 2 * a.rail_half_x_mm * (a.rail_y_mm[1] - a.rail_y_mm[0]) * (z1 - z0)
        web = 2 * a.web_half_y_mm * abs(a.web_x_end_mm) * (z1 - z0)
        yc = (a.rail_y_mm[0] + a.rail_y_mm[1]) / 2
        mid = (z0 + z1) / 2
        parts.append((rail, (a.k2phone @ np.array([0.0, yc, mid, 1.0]))[:3]))
        parts.append((web, (a.k2phone @ np.array([a.web_x_end_mm / 2, yc, mid, 1.0]))[:3]))
    for b in c.rail_boxes:  # overlapping the webs and each other a little: an estimate
        lo, hi = np.array(b.lo), np.array(b.hi)
        parts.append((float(np.prod(hi - lo)), (lo + hi) / 2))
    for r in (*c.wall_ribs, *c.plate_doublers):
        area, (cy, cz) = _polygon_area_centroid(r.yz_mm)
        parts.append((area * (r.x_mm[1] - r.x_mm[0]), np.array([sum(r.x_mm) / 2, cy, cz])))
    vol = sum(v for v, _ in parts) * CRADLE_FILL_FRACTION
    centre = sum(v * p for v, p in parts) / sum(v for v, _ in parts)
    rho = d.printer.filament_density_g_cm3 * 1e-3
    return MassPoint("cradle", vol * rho, tuple(float(v) for v in centre))


def rig_mass(d: ResolvedDesign, c: CradleDims, arms: dict[str, ArmDims]) -> list[MassPoint]:
    """The rig's masses without the tripod mount: phone (uniform body), cradle, arms, glass."""
    out = [
        MassPoint("phone", phone_mass_g(d), (0.0, -d.body_height_mm / 2, 0.0)),
        _cradle_mass(d, c, arms),
    ]
    for a in arms.values():
        out.append(_arm_mass(d, a))
    s = d.mirror_stock
    for n, m in d.mirrors.items():
        g = s.side_mm**2 * s.thickness_mm * 1e-3 * GLASS_DENSITY_G_CM3
        out.append(MassPoint(f"glass_{n}", g, tuple(float(v) for v in m.centre_mm)))
    return out


def centre_of_mass(masses) -> tuple[float, np.ndarray]:
    """(total g, centre mm) of mass points."""
    total = sum(m.mass_g for m in masses)
    centre = sum(m.mass_g * np.asarray(m.centre_mm, float) for m in masses) / total
    return total, centre


def _lowest(points: list[np.ndarray], up: np.ndarray) -> float:
    return min(float(p @ up) for p in points)


def _box_corners(lo, hi) -> list[np.ndarray]:
    return [
        np.array([a, b, c]) for a in (lo[0], hi[0]) for b in (lo[1], hi[1]) for c in (lo[2], hi[2])
    ]


def rig_points(c: CradleDims, arms: dict[str, ArmDims]) -> list[np.ndarray]:
    """Corners that bound the rig without the mount (phone frame): the cradle's box and each
    arm's and rail's box in K at both slider ends."""
    w = c.wall_mm
    pts = _box_corners(
        (-c.inner_half_x_mm - w, -c.length_mm, c.plate_z_mm[0]),
        (c.inner_half_x_mm + w, c.outer_y_max_mm, c.plate_z_mm[1]),
    )
    for a in arms.values():
        half_x = max(a.rim_half_mm, a.carriage_half_x_mm + a.clamp.boss_length_mm)
        ys = [p[0] for p in a.profile_yz_mm] + [a.carriage_y_mm[0]]
        for off in (-a.travel_mm, a.travel_mm):
            place = a.arm2phone(off)
            for p in _box_corners((-half_x, min(ys), a.min_z_mm), (half_x, max(ys), a.z_top_mm)):
                pts.append((place @ np.append(p, 1.0))[:3])
        for p in _box_corners(
            (-a.rail_half_x_mm, a.rail_y_mm[0], a.rail_z_mm[0]),
            (a.rail_half_x_mm, a.rail_y_mm[1], a.rail_z_mm[1]),
        ):
            pts.append((a.k2phone @ np.append(p, 1.0))[:3])
    return pts


def _tongue_y_lo(c: CradleDims, x_lo: float, x_hi: float) -> float:
    """Lowest y of the phone seat's tongue (with its slot) where it crosses x in [x_lo, x_hi];
    +inf if it does not."""
    t = c.seat.tongue if c.seat is not None else None
    if t is None:
        return math.inf
    (rx, ry), (ux, uy) = t.root_mm, t.direction
    along = (0.0, t.length_mm + t.slot_mm)
    across = t.width_mm / 2 + t.slot_mm
    xs = [rx + ux * a for a in along] + [rx - abs(uy) * across, rx + abs(uy) * across]
    ys = [ry + uy * a for a in along] + [ry - abs(ux) * across, ry + abs(ux) * across]
    if max(xs) < x_lo or min(xs) > x_hi:
        return math.inf
    return min(ys)


def tripod_dims(d: ResolvedDesign, c: CradleDims, arms: dict[str, ArmDims]) -> TripodDims:
    """Place and size the mount. Raises NoRoomForMount when the web finds no room beside the
    back arm (a back camera at the bed-side edge)."""
    ov, gap = CUTTER_OVERLAP_MM, TRIPOD_GAP_MM
    up = up_direction(d)
    bed = c.bed_side
    x_bed = bed * (c.inner_half_x_mm + c.wall_mm)
    back = arms["back"]
    cam = d.cameras["back"]

    af = TRIPOD_NUT_ACROSS_FLATS_MM + TRIPOD_NUT_CLEARANCE_MM
    corner = af / math.sqrt(3)  # the pocket's circumradius: centre to a corner
    slot_t = TRIPOD_NUT_THICKNESS_MM + TRIPOD_NUT_CLEARANCE_MM
    wall = TRIPOD_NUT_WALL_MM
    height = max(TRIPOD_FLOOR_MM + slot_t, TRIPOD_SCREW_REACH_MM) + wall
    half_y = af / 2 + wall
    slot_z = (TRIPOD_FLOOR_MM, TRIPOD_FLOOR_MM + slot_t)

    # the web: a strip at the bed-side edge, clear of the back carriage across x if it can be
    car_x = bed * cam.centre_mm[0] + back.carriage_half_x_mm  # toward the bed, bed-signed
    room = bed * x_bed - car_x - gap
    web_w = min(TRIPOD_WEB_WIDTH_MM, room) if room >= TRIPOD_WEB_MIN_WIDTH_MM else None
    y_arm = cam.centre_mm[1] + back.y_wedge_mm - gap  # the arm's body starts past it
    y_car = cam.centre_mm[1] + back.carriage_y_mm[0] - gap  # and its carriage
    if web_w is None:
        web_w, y_top = TRIPOD_WEB_WIDTH_MM, y_car
    else:
        y_top = y_arm
    web_x = tuple(sorted((x_bed - bed * ov, x_bed - bed * web_w)))
    win = c.windows["back"]
    if win.hi[0] >= web_x[0] and win.lo[0] <= web_x[1]:
        y_top = min(y_top, win.lo[1] - gap)
    for cut in c.view_cuts:
        if cut.sign < 0:
            y_top = min(y_top, cut.y_start_mm - gap)
    y_top = min(y_top, _tongue_y_lo(c, *web_x) - gap)
    if y_top - (-c.length_mm) < TRIPOD_WEB_MIN_JOINT_MM:
        raise NoRoomForMount(
            f"the tripod mount's web would join the back plate over {y_top + c.length_mm:.1f} mm "
            f"(at least {TRIPOD_WEB_MIN_JOINT_MM:g}): the back arm ({room:.1f} mm beside its "
            "carriage), its window or the phone seat's tongue leave no room at the cradle's "
            "bed-side edge"
        )

    # the contact plane, under everything; the socket under the centre of mass
    h0 = _lowest(rig_points(c, arms), up) - TRIPOD_CLEARANCE_MM
    base = rig_mass(d, c, arms)
    socket = np.zeros(3)
    # the foot stays below the back carriage along y: the carriage leaves its rail down its
    # free end, and the rail's web runs to the bed face beside it (the slot would cut it)
    y_max = y_car - half_y
    x_lim = x_bed - bed * (corner + wall)  # a wall between the nut's corner and the bed
    frame = tripod_frame(up, np.zeros(3))
    masses: list[MassPoint] = list(base)
    for _ in range(4):  # the mount's own mass moves the centre a little: iterate
        _, com = centre_of_mass(masses)
        socket = com - (com @ up - h0) * up
        socket[1] = min(socket[1], y_max)
        if bed * socket[0] > bed * x_lim:
            socket[0] = x_lim
        socket = socket - (socket @ up - h0) * up
        frame = tripod_frame(up, socket)
        foot_c = frame @ np.array([0.0, 0.0, height / 2, 1.0])
        # the foot's mid-plane where the web meets it (the foot leans when up is not +z)
        x_web = (web_x[0] + web_x[1]) / 2
        z_mid = foot_c[2] - (up[0] * (x_web - foot_c[0]) + up[1] * (socket[1] - foot_c[1])) / up[2]
        web_yz = _web_outline(c, y_top, socket, half_y, float(z_mid))
        area, (wy, wz) = _polygon_area_centroid(web_yz)
        rho = d.printer.filament_density_g_cm3 * 1e-3
        foot_len = abs(x_bed - socket[0]) + corner + wall
        masses = [
            *base,
            MassPoint("tripod web", area * web_w * rho, ((web_x[0] + web_x[1]) / 2, wy, wz)),
            MassPoint(
                "tripod foot",
                foot_len * 2 * half_y * height * rho,
                tuple(float(v) for v in foot_c[:3]),
            ),
            MassPoint("tripod nut", TRIPOD_NUT_MASS_G, tuple(float(v) for v in foot_c[:3])),
        ]
    slot_dir = -bed * float(np.sign(frame[0, 0]))  # x_T toward the cradle's far side
    # the bed side of the foot runs to the bed plane at every height of the foot (past it where
    # the foot leans; the builder cuts it flush with the bed face)
    x0, z0 = float(frame[0, 0]), float(frame[0, 2])
    at_bed = [(x_bed - socket[0] - h * z0) / x0 for h in (0.0, height)]
    x_out = max(at_bed, key=lambda v: -slot_dir * v) - slot_dir * ov
    x_in = slot_dir * (corner + wall)
    return TripodDims(
        up=tuple(float(v) for v in up),
        tripod2phone=frame,
        bed_side=bed,
        bed_x_mm=x_bed,
        slot_dir_x=slot_dir,
        foot_x_mm=tuple(sorted((x_in, x_out))),
        foot_half_y_mm=half_y,
        foot_height_mm=height,
        hole_mm=TRIPOD_SCREW_HOLE_MM,
        floor_mm=TRIPOD_FLOOR_MM,
        slot_z_mm=slot_z,
        slot_width_mm=af,
        nut_across_flats_mm=TRIPOD_NUT_ACROSS_FLATS_MM,
        nut_thickness_mm=TRIPOD_NUT_THICKNESS_MM,
        bore_height_mm=TRIPOD_SCREW_REACH_MM,
        web_x_mm=web_x,
        web_yz_mm=web_yz,
        masses=tuple(masses),
        genus=1,
    )


def _web_outline(
    c: CradleDims, y_top: float, socket: np.ndarray, half_y: float, z_foot: float
) -> tuple[tuple[float, float], ...]:
    """The web in (y, z): a rectangle from the foot's far end to `y_top`, from the foot's
    mid-height to the back plate's outer face (fused to it from the cradle's open end on). Its
    inner face carries the label (`adapter.sizing.label`)."""
    zt = c.plate_z_mm[0] + CUTTER_OVERLAP_MM
    y_far = socket[1] - half_y
    return ((y_top, zt), (y_top, z_foot), (y_far, z_foot), (y_far, zt))

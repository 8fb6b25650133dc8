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

import math
from dataclasses import dataclass

import numpy as np

from adapter.design import CAMERA_NAMES, CameraName, ResolvedDesign
from adapter.errors import ProfileError

CUTTER_OVERLAP_MM = 0.05
"""Cutters and added bodies overlap the body they modify by this much: coincident faces break
OCCT and manifold booleans (fabrication notes)."""
NUT_SLOT_CLEARANCE_MM = 0.2
"""Extra width and depth of a nut slot so an ISO nut drops in by hand."""
INSERT_WALL_MM = 1.6
"""Least plastic around a heat-set insert (common insert data sheets)."""
PUSH_OUT_HOLE_MAX_MM = 6.0
"""Largest push-out hole behind the mirror: a pencil tip pushes the glass out through it."""
PUSH_OUT_HOLE_MIN_MM = 1.5
"""Smallest useful push-out hole: a straightened paper clip."""
LIP_TAB_FRACTION = 1.0 / 3.0
"""Each of the four lip tabs spans this fraction of the mirror's side, so the rim flexes when
the glass is snapped in (a continuous lip would not let it in)."""
KEEP_OUT_MARGIN_MM = 1.0
"""Extra room each side of a keep-out zone (button, port) so a finger or plug reaches it."""
CHORD_TOLERANCE_MM = 0.02
"""Largest distance between a curved face and its triangles: a tenth of a 0.2 mm layer, far
below what FDM can print, and 10-50x fewer triangles than the library's micrometre default."""
ANGULAR_TOLERANCE_RAD = 0.25
"""Largest angle between neighbouring facets on a curve (about 25 segments per circle)."""
MIN_CARRIAGE_LENGTH_FACTOR = 2.0
"""A carriage at least this many rail widths long does not rock on its rail."""


@dataclass(frozen=True)
class ClampDims:
    """A screw clamp: boss, screw hole and nut slot or insert hole, in the clamp frame:
    x along the screw, outward, from the face the screw tip presses (x = 0 is the inner face
    of the wall the boss sits on); y is the way the nut slot opens; z = x cross y."""

    kind: str
    wall_mm: float
    boss_length_mm: float  # x from 0 to the boss's outer face (wall included)
    boss_half_y_mm: float
    boss_half_z_mm: float
    screw_hole_mm: float
    nut_slot_x_mm: tuple[float, float]
    nut_slot_width_mm: float  # along z
    nut_slot_reach_mm: float  # along +y past the screw axis
    insert_hole_mm: float
    insert_length_mm: float
    genus: int


@dataclass(frozen=True)
class ArmDims:
    """One mirror arm and its rail, in camera frame K (mm)."""

    camera: CameraName
    sign: float  # +1 front, -1 back
    k2phone: np.ndarray
    mirror_in_k: np.ndarray  # 4x4, mirror frame (u, v, n) -> K at slider offset 0
    beta_rad: float
    b_m_mm: float
    travel_mm: float
    kind: str
    seat_n_mm: float  # seat plane (glass rear face) in mirror n
    reflect_offset_mm: float  # reflecting plane = seat + this along n
    pocket_half_mm: float
    lip_top_n_mm: float
    lip_under_n_mm: float
    rear_n_mm: float
    rim_half_mm: float
    lip_inner_half_mm: float
    lip_tab_length_mm: float
    profile_yz_mm: tuple[tuple[float, float], ...]  # arm body outline in (Y, Z), extruded on X
    z_top_mm: float  # the print bed face of the arm
    y_wedge_mm: float  # the vertical face the carriage sits on
    z_carriage_mm: tuple[float, float]
    carriage_half_x_mm: float
    carriage_y_mm: tuple[float, float]
    cavity_half_x_mm: float
    cavity_y_mm: tuple[float, float]
    web_dir_x: float  # +1/-1: the side of the rail (in X_K) where its web runs to the bed
    web_half_y_mm: float
    slot_half_y_mm: float
    rail_half_x_mm: float
    rail_y_mm: tuple[float, float]
    rail_chamfer_mm: float
    rail_z_mm: tuple[float, float]
    web_x_end_mm: float  # X_K of the web's outer end (the cradle's bed face)
    tick_z_mm: tuple[float, ...]
    tick_zero_index: int
    tick_depth_mm: float
    tick_width_mm: float
    push_hole_mm: float
    push_hole_yz_mm: tuple[float, float]  # where the hole meets the seat, (Y, Z)
    push_hole_z0_mm: float
    clamp: ClampDims
    clamp_z_mm: float
    min_z_mm: float
    genus: int

    def arm2phone(self, slider_offset_mm: float = 0.0) -> np.ndarray:
        """4x4: the arm's build frame (K at offset 0) to the phone frame, slid
        `slider_offset_mm` along the optical axis."""
        shift = np.eye(4)
        shift[2, 3] = slider_offset_mm
        return self.k2phone @ shift

    def mirror_point(self, v_mm: float, n_mm: float) -> tuple[float, float]:
        """(Y, Z) in K of mirror-frame point (u=0, v, n)."""
        cb, sb = math.cos(self.beta_rad), math.sin(self.beta_rad)
        return v_mm * cb + n_mm * sb, self.b_m_mm + v_mm * sb - n_mm * cb


@dataclass(frozen=True)
class Box3:
    """An axis-aligned box in the phone frame: lower and upper corners (mm)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]


@dataclass(frozen=True)
class ViewCut:
    """Past y = `y_start_mm`, the cradle is cut flat to the phone's face plane on one side
    (sign * z >= `face_z_mm`, all x): there the view reflected off that side's mirror would
    graze the plate (its lower edge moved `camera_window_margin_mm` toward the cradle). A flat
    step, not a chamfer, keeps the topology simple: it only ever opens the end."""

    y_start_mm: float
    sign: float
    face_z_mm: float


@dataclass(frozen=True)
class CradleDims:
    """The cradle in the phone frame (mm)."""

    inner_half_x_mm: float
    inner_half_z_mm: float
    inner_y_max_mm: float
    length_mm: float  # y from -length to the end wall
    outer_y_max_mm: float
    wall_mm: float
    inner_radius_mm: float
    outer_radius_mm: float
    plate_z_mm: tuple[float, float]  # outer faces (back, front)
    bump_recesses: tuple[Box3, ...]
    windows: dict[CameraName, Box3]
    keep_out_cuts: tuple[Box3, ...]
    bed_side: float  # phone x sign of the side wall the cradle prints on
    view_cuts: tuple[ViewCut, ...]
    clamp: ClampDims
    clamp_y_mm: float
    genus: int


@dataclass(frozen=True)
class PartDims:
    """All derived sizes: the two arms (with rails) and the cradle."""

    arms: dict[CameraName, ArmDims]
    cradle: CradleDims
    chord_tolerance_mm: float


def _fail(design: ResolvedDesign, path: str, rule: str) -> ProfileError:
    return ProfileError.single(design.name, path, rule)


def _clamp_dims(d: ResolvedDesign) -> ClampDims:
    f, w = d.fasteners, d.wall_thickness_mm
    if f.clamp == "nut":
        slot_w = f.nut_across_flats_mm + NUT_SLOT_CLEARANCE_MM
        slot_t = f.nut_thickness_mm + NUT_SLOT_CLEARANCE_MM
        reach = f.nut_across_flats_mm / math.sqrt(3) + NUT_SLOT_CLEARANCE_MM / 2
        length = w + slot_t + w
        half_y = reach + w
        half_z = slot_w / 2 + w
        genus = 2  # the screw hole's two mouths and the slot's: three mouths, one void
        slot_x = (w, w + slot_t)
    else:
        iw = max(w, INSERT_WALL_MM)
        length = w + f.insert_length_mm
        half_y = half_z = f.insert_hole_mm / 2 + iw
        slot_w = reach = 0.0
        slot_x = (0.0, 0.0)
        genus = 1
    if f.screw_length_mm < length:
        raise _fail(d, "design.fasteners.screw_length_mm",
                    f"a {f.screw_length_mm:g} mm screw does not reach through the "
                    f"{length:.2f} mm clamp boss; use a screw at least {math.ceil(length)} mm long")
    if f.screw_head_diameter_mm <= f.screw_clearance_hole_mm:
        raise _fail(d, "design.fasteners.screw_head_diameter_mm",
                    "the screw head must be larger than its clearance hole")
    return ClampDims(f.clamp, w, length, half_y, half_z, f.screw_clearance_hole_mm, slot_x,
                     slot_w, reach, f.insert_hole_mm, f.insert_length_mm, genus)


def _k2phone(d: ResolvedDesign, name: CameraName) -> np.ndarray:
    cam = d.cameras[name]
    s = float(cam.axis[2])
    out = np.diag([s, 1.0, s, 1.0])
    out[:3, 3] = cam.centre_mm
    return out


def _arm_dims(d: ResolvedDesign, name: CameraName, bed_side: float, plate_outer_k: float,
              clamp: ClampDims) -> ArmDims:
    cam, mirror = d.cameras[name], d.mirrors[name]
    s = float(cam.axis[2])
    beta = math.radians(d.mirror_angle_deg)
    cb, sb = math.cos(beta), math.sin(beta)
    b_m = float(np.dot(mirror.centre_mm - cam.centre_mm, cam.axis))
    k2p = _k2phone(d, name)
    m_in_k = np.eye(4)
    m_in_k[:3, 0], m_in_k[:3, 1], m_in_k[:3, 2] = (-1, 0, 0), (0, cb, sb), (0, sb, -cb)
    m_in_k[:3, 3] = (0, 0, b_m)
    if not np.allclose(k2p @ m_in_k, mirror.mirror2phone(), atol=1e-9):
        raise AssertionError(f"{name}: the camera frame does not reproduce MirrorDesign")

    w, lip = d.wall_thickness_mm, d.mirror_lip_mm
    fits = d.fits
    side, thick = mirror.side_mm, mirror.thickness_mm
    seat_n = -thick if mirror.kind == "first_surface" else 0.0
    reflect_offset = -seat_n
    lip_under = seat_n + thick + fits.mirror_pocket_clearance_mm
    lip_top = lip_under + w
    rear = seat_n - w
    a_p = side / 2 + fits.mirror_pocket_clearance_mm
    rim = a_p + w

    def yz(v: float, n: float) -> tuple[float, float]:
        return v * cb + n * sb, b_m + v * sb - n * cb

    p1, f1, f2, p2 = yz(-rim, rear), yz(-rim, lip_top), yz(rim, lip_top), yz(rim, rear)

    c_s = fits.slider_clearance_mm
    rail = d.fasteners.screw_clearance_hole_mm + 2 * w  # the clamp screw bears on a full face
    y_w = p1[0]
    cav_y = (y_w - w - 2 * c_s - rail, y_w - w)
    car_y = (cav_y[0] - w, y_w + CUTTER_OVERLAP_MM)
    rail_y = (cav_y[0] + c_s, cav_y[1] - c_s)
    car_half_x = rail / 2 + c_s + w
    z_lo = p1[1]
    z_top = max(p2[1], z_lo + 2 * clamp.boss_half_y_mm, z_lo + MIN_CARRIAGE_LENGTH_FACTOR * rail)
    profile = (p1, f1, f2, (f2[0], z_top), (y_w, z_top))
    rail_top = z_top + d.slider_travel_mm
    web_dir = bed_side * s  # the bed side (phone x), in X_K
    web_end = s * (bed_side * (d.body_width_mm / 2 + fits.phone_clearance_mm + w)
                   - cam.centre_mm[0])
    if web_end * web_dir < rail / 2 + w:
        raise _fail(d, f"cameras.{name}.optical_centre.from_left_mm",
                    f"the {name} rail would stand off the cradle's edge; the camera is too close "
                    "to the side of the phone for this adapter")

    min_z = min(f1[1], z_lo)
    travel = d.slider_travel_mm
    if min_z - travel < plate_outer_k + c_s:
        raise _fail(d, "design.mirror.distance_mm",
                    f"at -{travel:g} mm slider travel the {name} arm would reach "
                    f"{min_z - travel:.2f} mm from the camera along its axis, into the cradle "
                    f"(its face is at {plate_outer_k + c_s:.2f} mm); increase distance_mm, "
                    "lower design.slider.travel_mm or angle_deg, or use a smaller mirror")
    # the reflected ray through the mirror's near edge must leave toward +y, or it would sweep
    # back over the rail (and the phone)
    if 4 * (b_m - travel) * sb <= side:
        raise _fail(d, "design.mirror.distance_mm",
                    f"at -{travel:g} mm slider travel the view reflected off the {name} mirror's "
                    "near edge turns back over the phone (4 (b_m - travel) sin beta <= l_m); "
                    "increase distance_mm or angle_deg")

    n_ticks = int(math.floor(travel / d.slider_tick_pitch_mm + 1e-9))
    ticks = tuple(z_lo + k * d.slider_tick_pitch_mm for k in range(-n_ticks, n_ticks + 1))

    hole = min(PUSH_OUT_HOLE_MAX_MM, (side / 2 - lip) * cb)
    if hole < PUSH_OUT_HOLE_MIN_MM:
        raise _fail(d, "design.mirror.angle_deg",
                    f"the push-out hole behind the mirror would be {hole:.2f} mm (< "
                    f"{PUSH_OUT_HOLE_MIN_MM:g} mm) at this steep angle and small mirror; lower "
                    "angle_deg or use a larger mirror")
    seat_c = yz(0.0, seat_n)
    if seat_c[0] - hole / 2 < y_w + w:
        raise _fail(d, "design.mirror.side_mm", "no room for the push-out hole behind the mirror")
    push_z0 = seat_c[1] - (hole / 2) * math.tan(beta) - CUTTER_OVERLAP_MM

    genus = 1 + clamp.genus  # push-out hole + clamp
    return ArmDims(
        camera=name, sign=s, k2phone=k2p, mirror_in_k=m_in_k, beta_rad=beta, b_m_mm=b_m,
        travel_mm=travel, kind=mirror.kind, seat_n_mm=seat_n, reflect_offset_mm=reflect_offset,
        pocket_half_mm=a_p, lip_top_n_mm=lip_top, lip_under_n_mm=lip_under, rear_n_mm=rear,
        rim_half_mm=rim, lip_inner_half_mm=side / 2 - lip,
        lip_tab_length_mm=side * LIP_TAB_FRACTION, profile_yz_mm=profile, z_top_mm=z_top,
        y_wedge_mm=y_w, z_carriage_mm=(z_lo, z_top), carriage_half_x_mm=car_half_x,
        carriage_y_mm=car_y, cavity_half_x_mm=rail / 2 + c_s, cavity_y_mm=cav_y,
        web_dir_x=web_dir, web_half_y_mm=w / 2, slot_half_y_mm=w / 2 + c_s,
        rail_half_x_mm=rail / 2, rail_y_mm=rail_y, rail_chamfer_mm=(rail - w) / 2,
        rail_z_mm=(plate_outer_k - CUTTER_OVERLAP_MM, rail_top), web_x_end_mm=web_end,
        tick_z_mm=ticks, tick_zero_index=n_ticks, tick_depth_mm=d.printer.nozzle_mm,
        tick_width_mm=d.printer.nozzle_mm, push_hole_mm=hole, push_hole_yz_mm=seat_c,
        push_hole_z0_mm=push_z0, clamp=clamp, clamp_z_mm=z_lo + clamp.boss_half_y_mm,
        min_z_mm=min_z, genus=genus)


@dataclass(frozen=True)
class _MirrorInK:
    mirror_in_k: np.ndarray
    travel_mm: float


def _arm_end(d: ResolvedDesign, name: CameraName) -> _MirrorInK:
    """The mirror frame in K (the same matrix `_arm_dims` builds), for the windows."""
    cam, mirror = d.cameras[name], d.mirrors[name]
    beta = math.radians(d.mirror_angle_deg)
    cb, sb = math.cos(beta), math.sin(beta)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = (-1, 0, 0), (0, cb, sb), (0, sb, -cb)
    m[:3, 3] = (0, 0, float(np.dot(mirror.centre_mm - cam.centre_mm, cam.axis)))
    return _MirrorInK(m, d.slider_travel_mm)


def _section_bbox(arm: ArmDims | _MirrorInK, side_mm: float, z_levels: list[float]) -> np.ndarray:
    """(xmin, ymin, xmax, ymax) in K of the camera-to-mirror ray bundle (apex at the camera,
    base the whole mirror) crossing the planes Z = z_levels, at both slider ends."""
    pts = [(0.0, 0.0)]
    for off in (-arm.travel_mm, arm.travel_mm):
        m = arm.mirror_in_k
        for su in (-1, 1):
            for sv in (-1, 1):
                q = m[:3, 3] + su * side_mm / 2 * m[:3, 0] + sv * side_mm / 2 * m[:3, 1]
                q = q + np.array([0.0, 0.0, off])
                for z in z_levels:
                    f = max(z, 0.0) / q[2]
                    pts.append((f * q[0], f * q[1]))
    a = np.array(pts)
    return np.array([a[:, 0].min(), a[:, 1].min(), a[:, 0].max(), a[:, 1].max()])


def _view_cut_start(d: ResolvedDesign, name: CameraName, z_out: float) -> float:
    """y from which the reflected view of `name`'s mirror (either slider end) passes below the
    plate's outer face z = `z_out` (phone frame), with the window margin; +inf if never."""
    cam, mirror = d.cameras[name], d.mirrors[name]
    out = math.inf
    for off in (-d.slider_travel_mm, d.slider_travel_mm):
        m = mirror.mirror2phone(off, cam.axis)
        v, nrm, centre = m[:3, 1], m[:3, 2], m[:3, 3]
        c_virtual = cam.centre_mm - 2 * np.dot(cam.centre_mm - centre, nrm) * nrm
        q = centre - mirror.side_mm / 2 * v  # the near edge (the plane holds the x axis)
        ray = q - c_virtual
        # the lower face of the bundle is the line q + t ray in (y, z); lower it by the margin
        normal = np.array([-ray[2], ray[1]])
        normal /= np.linalg.norm(normal)
        if np.dot(normal, (m[1, 1], m[2, 1])) < 0:
            normal = -normal  # toward the bundle
        qy, qz = q[1] - d.camera_window_margin_mm * normal[0], q[2] - d.camera_window_margin_mm * \
            normal[1]
        if abs(ray[2]) < 1e-12 or (z_out - qz) / ray[2] < 0:
            continue  # never comes down to the plate
        out = min(out, qy + (z_out - qz) / ray[2] * ray[1])
    return out


def _check_end_attached(d: ResolvedDesign, gaps: list[tuple[str, float, float]],
                        y_band: float, outer_y: float, half_x: float) -> None:
    """With both plates cut back, the end wall hangs on the side walls' band |z| < t/2 + c
    beyond y = `y_band`. Walk that band (left wall up, end wall across, right wall down): with
    two or more keep-out gaps on it, the piece between them would come loose."""
    on_path = []
    for where, a, b in gaps:
        if where == "end":
            on_path.append((a, b))
        elif b > y_band:
            lo, hi = max(a, y_band), b
            if where == "left":
                on_path.append((-half_x - (outer_y - lo), -half_x - (outer_y - hi)))
            else:
                on_path.append((half_x + (outer_y - hi), half_x + (outer_y - lo)))
    if len(on_path) >= 2:
        raise _fail(d, "phone.keep_out",
                    "with both plates cut back for the reflected views, the keep-out cuts would "
                    "cut a piece of the cradle's end loose; move the mirrors further out "
                    "(design.mirror.distance_mm) or drop a keep-out near the clamped end")


def resolve_dims(d: ResolvedDesign) -> PartDims:
    """All derived sizes of the parts. Raises ProfileError when a size cannot be met."""
    w, c = d.wall_thickness_mm, d.fits.phone_clearance_mm
    ov = CUTTER_OVERLAP_MM
    if w < 1.2:  # the schema's floor; kept here so the builders never see a thinner wall
        raise _fail(d, "design.wall_thickness_mm", "walls must be at least 1.2 mm")
    half_x, half_z = d.body_width_mm / 2 + c, d.body_thickness_mm / 2 + c
    bump_h = {n: (d.cameras[n].bump.height_mm if d.cameras[n].bump else 0.0)
              for n in CAMERA_NAMES}
    plate_t = {n: w + bump_h[n] for n in CAMERA_NAMES}
    plate_outer_k = c + w  # in K: -bump (face) + bump + c + w, the same for both cameras
    clamp = _clamp_dims(d)

    outer_y = c + w
    margin = d.camera_window_margin_mm
    ends = {n: _arm_end(d, n) for n in CAMERA_NAMES}

    # camera windows (phone frame), from the bundle at both slider ends, plus the margin
    win_xy = {}
    for n in CAMERA_NAMES:
        cam, s = d.cameras[n], float(d.cameras[n].axis[2])
        bb = _section_bbox(ends[n], d.mirrors[n].side_mm,
                           [max(0.0, -bump_h[n] + c), plate_outer_k])
        xs = sorted((cam.centre_mm[0] + s * bb[0], cam.centre_mm[0] + s * bb[2]))
        win_xy[n] = (xs[0] - margin, cam.centre_mm[1] + bb[1] - margin, xs[1] + margin,
                     cam.centre_mm[1] + bb[3] + margin)

    # where the reflected view would graze a plate, the cradle is cut flat to the face plane;
    # a step that starts in or near the window takes the window in (one opening, no sliver)
    steps, merged_window = {}, {}
    for n in CAMERA_NAMES:
        s_n = float(d.cameras[n].axis[2])
        y0 = _view_cut_start(d, n, s_n * (half_z + plate_t[n]))
        wy1 = win_xy[n][3]
        merged_window[n] = y0 < wy1 + w
        if merged_window[n]:
            y0 = min(y0, wy1 - ov)
        if y0 < outer_y:  # starts before the end wall, never in it (no sliver)
            steps[n] = ViewCut(min(y0, c - ov), s_n, half_z)
        else:
            merged_window[n] = False
    step_y = min((v.y_start_mm for v in steps.values()), default=math.inf)

    # the phone clamp: on +x unless a keep-out zone is in the way, then on -x
    r = d.body_corner_radius_mm
    hb = clamp.boss_half_y_mm
    top = -r - hb
    if clamp.boss_half_z_mm > half_z:  # the boss stands proud of the face: keep off the steps
        top = min(top, step_y - w - hb)
    options = []  # (y, side): the free place nearest the clamped end wins, +x on a tie
    for side_sign in (1.0, -1.0):
        edge = "+x" if side_sign > 0 else "-x"
        zones = [z for z in d.keep_out if z.edge == edge]
        for y in [top] + [z.span_mm[0] - KEEP_OUT_MARGIN_MM - hb for z in zones]:
            if y > top + 1e-9 or y - hb < -d.body_height_mm / 2:
                continue
            if all(y + hb < z.span_mm[0] - KEEP_OUT_MARGIN_MM
                   or y - hb > z.span_mm[1] + KEEP_OUT_MARGIN_MM for z in zones):
                options.append((y, side_sign))
    if not options:
        raise _fail(d, "phone.keep_out", "no room for the phone clamp screw on either side edge "
                    "near the clamped end")
    clamp_y, clamp_side = max(options)
    bed_side = -clamp_side

    arms = {n: _arm_dims(d, n, bed_side, plate_outer_k, clamp) for n in CAMERA_NAMES}
    length = max(-(d.cameras[n].centre_mm[1] + arms[n].rail_y_mm[0]) + w for n in CAMERA_NAMES)
    length = max(length, -(clamp_y - hb))
    if length > d.body_height_mm / 2:
        raise _fail(d, "phone.body.height_mm", f"the cradle would be {length:.1f} mm long, more "
                    "than half the phone; the cameras sit too far from the clamped end")

    # openings of the cavity, merged where they meet: genus = openings - 1 (+ the clamp's)
    parent: dict[str, str] = {"rim": "rim"}

    def find(k: str) -> str:
        while parent[k] != k:
            k = parent[k]
        return k

    def union(a: str, b: str) -> None:
        parent[find(a)] = find(b)

    recesses, windows = [], {}
    for n in CAMERA_NAMES:
        cam, arm = d.cameras[n], arms[n]
        s = arm.sign
        inner_face = s * half_z
        x0, y0, x1, y1 = win_xy[n]
        if x0 < -half_x or x1 > half_x or y1 > c or y0 < -length + w:
            raise _fail(d, f"cameras.{n}.optical_centre",
                        f"the {n} camera's window ({x0:.1f}..{x1:.1f}, {y0:.1f}..{y1:.1f} mm) "
                        "reaches the cradle's walls; the camera is too close to an edge")
        rail_y1 = cam.centre_mm[1] + arm.rail_y_mm[1]
        if y0 < rail_y1 + w or (n in steps and steps[n].y_start_mm < rail_y1 + w):
            raise _fail(d, f"cameras.{n}", f"the {n} camera's window reaches under its rail")
        zs = sorted((inner_face - s * ov, s * (half_z + plate_t[n] + ov)))
        windows[n] = Box3((x0, y0, zs[0]), (x1, y1, zs[1]))
        parent[f"window-{n}"] = f"window-{n}"
        if n in steps:
            parent[f"step-{n}"] = f"step-{n}"
            if merged_window[n]:
                union(f"window-{n}", f"step-{n}")
        if cam.bump is not None and cam.bump.centre_mm[1] + cam.bump.size_y_mm / 2 + c > -length:
            b = cam.bump
            z0, z1 = sorted((inner_face - s * ov, inner_face + s * (b.height_mm)))
            recesses.append(Box3(  # a groove open to the cavity: no new opening
                (b.centre_mm[0] - b.size_x_mm / 2 - c, -length - ov, z0),
                (b.centre_mm[0] + b.size_x_mm / 2 + c, b.centre_mm[1] + b.size_y_mm / 2 + c, z1)))

    cuts, gaps = [], []
    for i, zone in enumerate(d.keep_out):
        key = f"keep-out-{i}"
        a, b = zone.span_mm[0] - KEEP_OUT_MARGIN_MM, zone.span_mm[1] + KEEP_OUT_MARGIN_MM
        z0, z1 = -half_z, half_z
        if zone.edge in ("+x", "-x"):
            if b < -length:
                continue
            parent[key] = key
            sx = 1.0 if zone.edge == "+x" else -1.0
            if a < -length + w:
                a = -length - ov  # runs out of the open end: a notch, no sliver
                union(key, "rim")
            for n, cut in steps.items():
                if b > cut.y_start_mm - ov:  # nothing above it there: one opening
                    b = max(b, cut.y_start_mm + ov)
                    union(key, f"step-{n}")
            gaps.append((("left" if sx < 0 else "right"), a, b))
            # deep enough to follow the wall round a rounded corner (inside is cavity anyway)
            xs = sorted((sx * (half_x - max(ov, r)), sx * (half_x + w + ov)))
            cuts.append(Box3((xs[0], a, z0), (xs[1], b, z1)))
        elif zone.edge == "+y":
            a, b = max(a, -half_x + w), min(b, half_x - w)
            if b <= a:
                continue
            parent[key] = key
            for n in steps:  # a step opens the end wall's top above the cut
                union(key, f"step-{n}")
            gaps.append(("end", a, b))
            # from deep enough to follow the wall round a rounded corner
            cuts.append(Box3((a, c - max(ov, r), z0), (b, outer_y + ov, z1)))
    if len(steps) == 2:
        _check_end_attached(d, gaps, max(v.y_start_mm for v in steps.values()), outer_y,
                            half_x)
    openings = {find(k) for k in parent}
    genus = len(openings) - 1 + clamp.genus
    inner_r = r + c if r > 0 else 0.0
    outer_r = inner_r + w if r > 0 else 0.0
    cradle = CradleDims(
        inner_half_x_mm=half_x, inner_half_z_mm=half_z, inner_y_max_mm=c, length_mm=length,
        outer_y_max_mm=outer_y, wall_mm=w, inner_radius_mm=inner_r, outer_radius_mm=outer_r,
        plate_z_mm=(-(half_z + plate_t["back"]), half_z + plate_t["front"]),
        bump_recesses=tuple(recesses), windows=windows, keep_out_cuts=tuple(cuts),
        bed_side=bed_side, view_cuts=tuple(steps[n] for n in sorted(steps)), clamp=clamp,
        clamp_y_mm=clamp_y, genus=genus)
    return PartDims(arms=arms, cradle=cradle, chord_tolerance_mm=CHORD_TOLERANCE_MM)


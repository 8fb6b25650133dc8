"""Derived sizes of a mirror arm, its rail and the screw clamps, in camera frame K (see
`adapter.sizing.parts` for the frames). Pure arithmetic; raises ProfileError."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adapter.design import CameraName, ResolvedDesign
from adapter.optics import mirror_openings
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.base import fail as _fail
from adapter.sizing.hollow import cut_reaches, cut_top_z, hollow_cells, hollow_genus
from adapter.sizing.hood import HoodDims, hood_dims, hood_line, hood_top_z_mm
from adapter.sizing.mount import MountDims, mount_dims
from adapter.sizing.slider import (
    SCALE_DEPTH_MM,
    SCALE_LINE_NOZZLES,
    ShoeDims,
    StopGroove,
    scale_number_band,
    shoe_dims,
    stop_groove,
)

NUT_SLOT_CLEARANCE_MM = 0.2
"""Extra width and depth of a nut slot so an ISO nut drops in by hand."""
INSERT_WALL_MM = 1.6
"""Least plastic around a heat-set insert (common insert data sheets)."""
HOLLOW_MIN_BETA_DEG = 45.0
"""The wedge behind the seat is hollowed only when beta >= this: the hollow's ceiling (the seat
plate's rear) then overhangs at most 45 deg and prints without support."""
RAIL_SHOULDER_SPARE_MM = 0.3
"""Chamfer kept past the farthest place a web slot's edge can land on it: the rail head's 45 deg
chamfer each side of its web is `2 x design.fits.slider_clearance_mm` plus this
(`rail_shoulder_mm`), so a printed edge off by up to about 0.15 mm still lands on the chamfer,
whichever way the clearance has let the head sit across the slot."""
RAIL_WEB_COLLAR_MM = 3.0
"""How far past the carriage's side the web stays `rail_web_mm` thick before it narrows at 45 deg
to a wall's thickness on its way to the bed face: the rail's root is stiff across the web where
the rail bends and twists, and the rest of the web takes no more of the plate than a wall."""
MIN_BED_OPENING_MM = 0.4
"""A flexure's cut ends at least this far from the bed face (through the hollow's lid or short
of it), or the bed face moves out to a wall past the cut: nearer, it would leave a sliver of a
hole (narrower than a nozzle's line across) or a film of plastic in the first layers."""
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
    seat_n_mm: float  # the pocket's floor in mirror n
    reflect_offset_mm: float  # reflecting plane = datum (pads' undersides) + this along n
    pocket_half_mm: float
    lip_top_n_mm: float
    lip_under_n_mm: float
    rear_n_mm: float
    rim_half_mm: float
    lip_inner_half_mm: float
    mount: MountDims
    profile_yz_mm: tuple[tuple[float, float], ...]  # arm body outline in (Y, Z), extruded on X
    hollow_yz_mm: tuple[tuple[float, float], ...] | None  # the wedge's hollow, closed by a lid
    hollow_half_x_mm: float
    hollow_cells_x_mm: tuple[tuple[float, float], ...]  # X ranges of its cells, between ribs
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
    clamp: ClampDims
    clamp_z_mm: float
    stop: StopGroove  # the end-stop groove the shoe's nub runs in
    min_z_mm: float
    genus: int
    hood: HoodDims | None = None  # the stray-light hood (design.hood.enabled), fused to the body
    # the web is `web_half_y_mm` thick out to |X_K| = `web_thick_x_mm`, then narrows at 45 deg
    # to `web_thin_half_y_mm` (0: thick all the way to the bed face)
    web_thick_x_mm: float = 0.0
    web_thin_half_y_mm: float = 0.0

    def web_taper_x_mm(self) -> float:
        """|X_K| where the web's 45 deg narrowing ends (its thin part starts)."""
        return self.web_thick_x_mm + self.web_half_y_mm - self.web_thin_half_y_mm

    shoe: ShoeDims | None = None  # the pad the clamp screw presses (`adapter.sizing.slider`)

    @property
    def carriage_clamp_genus(self) -> int:
        """The genus the clamp and its shoe give the carriage."""
        return self.clamp.genus + (self.shoe.genus_delta if self.shoe is not None else 0)

    def number_band_mm(self) -> tuple[float, float] | None:
        """The band across the rail head (from its centre, along -web_dir_x) the scale's
        numbers take (`scale_number_band`), or None when the head has no room for them."""
        return scale_number_band(
            self.rail_half_x_mm,
            self.rail_chamfer_mm,
            (self.rail_y_mm[1] - self.rail_y_mm[0]) / 2 - self.stop.half_y_mm,
            self.tick_depth_mm,
            self.stop.depth_mm,
        )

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


def clamp_dims(d: ResolvedDesign) -> ClampDims:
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
        raise _fail(
            d,
            "design.fasteners.screw_length_mm",
            f"a {f.screw_length_mm:g} mm screw does not reach through the "
            f"{length:.2f} mm clamp boss; use a screw at least {math.ceil(length)} mm long",
        )
    if f.screw_head_diameter_mm <= f.screw_clearance_hole_mm:
        raise _fail(
            d,
            "design.fasteners.screw_head_diameter_mm",
            "the screw head must be larger than its clearance hole",
        )
    return ClampDims(
        f.clamp,
        w,
        length,
        half_y,
        half_z,
        f.screw_clearance_hole_mm,
        slot_x,
        slot_w,
        reach,
        f.insert_hole_mm,
        f.insert_length_mm,
        genus,
    )


def rail_width_mm(d: ResolvedDesign) -> float:
    """Width of a slider rail: the arm's clamp screw bears on a full face of it."""
    return d.fasteners.screw_clearance_hole_mm + 2 * d.wall_thickness_mm


def rail_shoulder_mm(d: ResolvedDesign) -> float:
    """Width of the rail head's 45 deg chamfer each side of its web (along Y_K): the head prints
    over the web without support, and the carriage's web slot (the web's width and the slider
    clearance c each side) lands its edges on the chamfers, the V seat `slider.play` checks.
    Before the screw is tight the head may sit up to c off the slot's centre, so an edge lands
    between the web's face and 2 c out along the chamfer; the chamfer is that and
    `RAIL_SHOULDER_SPARE_MM` wide, no wider: the rest of the head's width is the web's."""
    return 2 * d.fits.slider_clearance_mm + RAIL_SHOULDER_SPARE_MM


def rail_web_mm(d: ResolvedDesign) -> float:
    """Thickness (along Y_K) of the web next to a rail's head, through the carriage's slot: the
    head less its chamfered shoulders (`rail_shoulder_mm` each side), and never thinner than a
    wall. The web carries the rail's bending across it and its twist between the head and the
    rail's box (the gate's stiffness model found the rail's share of the strain energy there:
    5.0 mm of web with 1.2 mm shoulders gave the Pixel 7 0.047 / 0.070 deg, 6.2 mm 0.042 / 0.062
    deg for 1.4 g)."""
    return max(d.wall_thickness_mm, rail_width_mm(d) - 2 * rail_shoulder_mm(d))


def rail_low_y_mm(d: ResolvedDesign, name: CameraName) -> float:
    """Y_K of the rail's face nearest the cradle's open end (the same sum `arm_dims` makes):
    the cradle must reach past it, whichever side it prints on."""
    beta = math.radians(d.mirror_angle_deg)
    w, c_s = d.wall_thickness_mm, d.fits.slider_clearance_mm
    rim = d.mirrors[name].side_mm / 2 + d.fits.mirror_pocket_clearance_mm + w
    y_w = -rim * math.cos(beta) + _rear_n_mm(d, name) * math.sin(beta)
    return y_w - w - 2 * c_s - rail_width_mm(d) + c_s


def _mount(d: ResolvedDesign, name: CameraName) -> MountDims:
    return mount_dims(d, name)


def _rear_n_mm(d: ResolvedDesign, name: CameraName) -> float:
    """The seat plate's rear face in mirror n: a wall below the floor (the flexures' room
    reaches below it, into the wedge or the hollow)."""
    return _mount(d, name).floor_n_mm - d.wall_thickness_mm


def _k2phone(d: ResolvedDesign, name: CameraName) -> np.ndarray:
    cam = d.cameras[name]
    s = float(cam.axis[2])
    out = np.diag([s, 1.0, s, 1.0])
    out[:3, 3] = cam.centre_mm
    return out


def arm_dims(
    d: ResolvedDesign, name: CameraName, bed_side: float, plate_outer_k: float, clamp: ClampDims
) -> ArmDims:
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

    w = d.wall_thickness_mm
    fits = d.fits
    side = mirror.side_mm
    opening = mirror_openings(d)  # shared with the optics, so both see the same pads
    mount = _mount(d, name)
    seat_n = mount.floor_n_mm
    datum = mount.datum_n_mm
    reflect_offset = -datum
    lip_top = mount.pad_top_n_mm
    rear = _rear_n_mm(d, name)
    a_p = mount.pocket_u_half_mm
    rim = a_p + w

    def yz(v: float, n: float) -> tuple[float, float]:
        return v * cb + n * sb, b_m + v * sb - n * cb

    # The rim stops flush with the glass's front face (the datum): anything standing proud of
    # the reflecting plane shades its edges. Only the three datum pads rise above it.
    p1, f1, f2, p2 = yz(-rim, rear), yz(-rim, datum), yz(rim, datum), yz(rim, rear)
    # the flexures' cuts must stay inside the arm: below its bed face by a wall
    cut_z = max(cut_top_z(f, yz) for f in mount.flexures)

    c_s = fits.slider_clearance_mm
    rail = rail_width_mm(d)
    web = rail_web_mm(d)
    y_w = p1[0]
    cav_y = (y_w - w - 2 * c_s - rail, y_w - w)
    if abs(cav_y[0] + c_s - rail_low_y_mm(d, name)) > 1e-9:
        raise AssertionError(f"{name}: rail_low_y_mm does not match the arm")
    car_y = (cav_y[0] - w, y_w + CUTTER_OVERLAP_MM)
    rail_y = (cav_y[0] + c_s, cav_y[1] - c_s)
    car_half_x = rail / 2 + c_s + w
    z_lo = p1[1]
    z_top = max(p2[1], z_lo + 2 * clamp.boss_half_y_mm, z_lo + MIN_CARRIAGE_LENGTH_FACTOR * rail)
    line = hood_line(d, name, k2p, beta, b_m) if d.hood.enabled else None
    if line is not None:  # the hood prints on the arm's bed face: the bed reaches its far end
        z_top = max(z_top, hood_top_z_mm(line, d.hood.max_length_mm))

    hollow = _closed_hollow(d, y_w, rear, b_m, z_top, f2[0], line is not None)
    # the flexures' room is cut into solid wedge, would open through the bed face by more than
    # a wall, or ends at it: a wall under the bed face instead
    if (
        hollow is None
        or cut_z > z_top + w
        or any(abs(cut_top_z(f, yz) - z_top) < MIN_BED_OPENING_MM for f in mount.flexures)
    ):
        z_top = max(z_top, cut_z + w)
        hollow = _closed_hollow(d, y_w, rear, b_m, z_top, f2[0], line is not None)
    if hollow is not None and not any(cut_reaches(f, hollow, yz) for f in mount.flexures):
        hollow = None  # sealed, it would be a second shell inside the arm: solid instead
        z_top = max(z_top, cut_z + w)
    profile = (p1, f1, f2, (f2[0], z_top), (y_w, z_top))
    rail_top = z_top + d.slider_travel_mm
    web_dir = bed_side * s  # the bed side (phone x), in X_K
    web_end = s * (bed_side * (d.body_width_mm / 2 + d.cavity_clearance_mm + w) - cam.centre_mm[0])
    if web_end * web_dir < rail / 2 + w:
        raise _fail(
            d,
            f"cameras.{name}.optical_centre.from_left_mm",
            f"the {name} rail would stand off the cradle's edge; the camera is too close "
            "to the side of the phone for this adapter",
        )

    # the web is thick through the carriage's slot and a collar past it, a wall thick beyond
    # (it then takes no more of the plate than before, where the tongue and relief go)
    thick_x = car_half_x + RAIL_WEB_COLLAR_MM
    thin_half = w / 2
    if thick_x + web / 2 - thin_half >= abs(web_end) or web / 2 <= thin_half:
        thick_x, thin_half = 0.0, 0.0
    min_z = min(f1[1], z_lo)
    travel = d.slider_travel_mm
    if min_z - travel < plate_outer_k + c_s:
        raise _fail(
            d,
            "design.mirror.distance_mm",
            f"at -{travel:g} mm slider travel the {name} arm would reach "
            f"{min_z - travel:.2f} mm from the camera along its axis, into the cradle "
            f"(its face is at {plate_outer_k + c_s:.2f} mm); increase distance_mm, "
            "lower design.slider.travel_mm or angle_deg, or use a smaller mirror",
        )
    # the reflected ray through the mirror's near edge must leave toward +y, or it would sweep
    # back over the rail (and the phone)
    if 4 * (b_m - travel) * sb <= side:
        raise _fail(
            d,
            "design.mirror.distance_mm",
            f"at -{travel:g} mm slider travel the view reflected off the {name} mirror's "
            "near edge turns back over the phone (4 (b_m - travel) sin beta <= l_m); "
            "increase distance_mm or angle_deg",
        )

    tick_width = SCALE_LINE_NOZZLES * d.printer.nozzle_mm
    if d.slider_tick_pitch_mm - tick_width < d.printer.nozzle_mm:
        raise _fail(
            d,
            "design.slider.tick_pitch_mm",
            f"scale lines {tick_width:.2f} mm wide at a {d.slider_tick_pitch_mm:g} mm pitch leave "
            f"less than a {d.printer.nozzle_mm:g} mm nozzle's line between them; use a pitch of "
            f"at least {tick_width + d.printer.nozzle_mm:.2f} mm",
        )
    n_ticks = int(math.floor(travel / d.slider_tick_pitch_mm + 1e-9))
    ticks = tuple(z_lo + k * d.slider_tick_pitch_mm for k in range(-n_ticks, n_ticks + 1))

    hood = None if line is None else hood_dims(d, line, f2[0], z_top, a_p, datum, side / 2)
    stop = stop_groove(
        d.fasteners.screw_clearance_hole_mm, c_s, z_lo + clamp.boss_half_y_mm, travel
    )
    shoe = shoe_dims(
        w,
        cav_y,
        z_lo,
        z_lo + clamp.boss_half_y_mm,
        max(2 * clamp.boss_half_y_mm, MIN_CARRIAGE_LENGTH_FACTOR * rail),  # the coupon's
        stop.screw_radius_mm,
        stop.half_y_mm,
        c_s,
        clamp.kind,
    )
    cells = hollow_cells(mount, hollow, yz, rim - w)
    genus = clamp.genus + shoe.genus_delta + hollow_genus(mount, hollow, yz, z_top, cells)
    genus += 0 if hood is None else 1  # the glass's slot through the hood
    return ArmDims(
        camera=name,
        sign=s,
        k2phone=k2p,
        mirror_in_k=m_in_k,
        beta_rad=beta,
        b_m_mm=b_m,
        travel_mm=travel,
        kind=mirror.kind,
        seat_n_mm=seat_n,
        reflect_offset_mm=reflect_offset,
        pocket_half_mm=a_p,
        lip_top_n_mm=lip_top,
        lip_under_n_mm=datum,
        rear_n_mm=rear,
        rim_half_mm=rim,
        lip_inner_half_mm=opening.lip_inner_half_mm,
        mount=mount,
        profile_yz_mm=profile,
        hollow_yz_mm=hollow,
        hollow_half_x_mm=rim - w,
        hollow_cells_x_mm=cells,
        z_top_mm=z_top,
        y_wedge_mm=y_w,
        z_carriage_mm=(z_lo, z_top),
        carriage_half_x_mm=car_half_x,
        carriage_y_mm=car_y,
        cavity_half_x_mm=rail / 2 + c_s,
        cavity_y_mm=cav_y,
        web_dir_x=web_dir,
        web_half_y_mm=web / 2,
        slot_half_y_mm=web / 2 + c_s,
        rail_half_x_mm=rail / 2,
        rail_y_mm=rail_y,
        rail_chamfer_mm=(rail - web) / 2,
        rail_z_mm=(plate_outer_k - CUTTER_OVERLAP_MM, rail_top),
        web_x_end_mm=web_end,
        tick_z_mm=ticks,
        tick_zero_index=n_ticks,
        tick_depth_mm=SCALE_DEPTH_MM,
        tick_width_mm=tick_width,
        clamp=clamp,
        clamp_z_mm=z_lo + clamp.boss_half_y_mm,
        stop=stop,
        min_z_mm=min_z,
        genus=genus,
        hood=hood,
        web_thick_x_mm=thick_x,
        web_thin_half_y_mm=thin_half,
        shoe=shoe,
    )


def _closed_hollow(
    d: ResolvedDesign,
    y_wedge_mm: float,
    rear_n_mm: float,
    b_m_mm: float,
    z_top_mm: float,
    y_far_mm: float,
    hooded: bool,
) -> tuple[tuple[float, float], ...] | None:
    """The wedge's hollow in (Y, Z) of K, or None (a solid wedge): behind the seat plate's rear
    face (n = `rear_n_mm`), a wall inside the carriage face (`y_wedge_mm`) and closed by a lid a
    wall thick under the bed face (`z_top_mm`). Closed, the wedge is a box section: the gate's
    stiffness model gave the Mi A2's arms alone (cradle rigid) 0.027 / 0.023 deg of tilt open at
    the bed face and 0.008 / 0.006 deg with the lid, for 1.3 g per arm (docs/structure.md).
    The lid is the arm's first layers as it prints; the ceiling overhangs as before. With a
    hood's taller bed (`hooded`) the hollow keeps a wall inside the far face (`y_far_mm`)."""
    if d.mirror_angle_deg < HOLLOW_MIN_BETA_DEG:
        return None
    w = d.wall_thickness_mm
    beta = math.radians(d.mirror_angle_deg)
    cb, sb = math.cos(beta), math.sin(beta)
    ya = y_wedge_mm + w
    za = b_m_mm + (ya * sb - rear_n_mm) / cb  # on the rear face n = rear
    zb = z_top_mm - w  # the lid's inner face
    yb = ((zb - b_m_mm) * cb + rear_n_mm) / sb
    if zb - za > 2 * w and yb - ya > 2 * w and yb < y_far_mm - w:
        return ((ya, za), (yb, zb), (ya, zb))
    yc = y_far_mm - w
    zc = b_m_mm + (yc * sb - rear_n_mm) / cb
    if hooded and zb - zc > CUTTER_OVERLAP_MM and yc - ya > 2 * w:
        return ((ya, za), (yc, zc), (yc, zb), (ya, zb))
    return None


@dataclass(frozen=True)
class MirrorInK:
    mirror_in_k: np.ndarray
    travel_mm: float


def mirror_frame_in_k(d: ResolvedDesign, name: CameraName) -> MirrorInK:
    """The mirror frame in K (the same matrix `arm_dims` builds), for the windows."""
    cam, mirror = d.cameras[name], d.mirrors[name]
    beta = math.radians(d.mirror_angle_deg)
    cb, sb = math.cos(beta), math.sin(beta)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = (-1, 0, 0), (0, cb, sb), (0, sb, -cb)
    m[:3, 3] = (0, 0, float(np.dot(mirror.centre_mm - cam.centre_mm, cam.axis)))
    return MirrorInK(m, d.slider_travel_mm)


def bundle_section_bbox(
    arm: ArmDims | MirrorInK, side_mm: float, z_levels: list[float]
) -> np.ndarray:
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

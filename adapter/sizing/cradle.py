"""Derived sizes of the cradle (phone frame): windows, the cut-back for the reflected views,
keep-out cuts, the phone clamp's place, and the designed genus (the tripod mount and the label
are sized in `adapter.sizing.tripod` and `adapter.sizing.label`). Pure arithmetic; raises
ProfileError."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from adapter.design import CameraName, ResolvedDesign
from adapter.sizing.arm import ClampDims
from adapter.sizing.base import fail as _fail
from adapter.sizing.seat import PhoneSeat

if TYPE_CHECKING:
    from adapter.sizing.doubler import PlateDoubler
    from adapter.sizing.label import LabelDims
    from adapter.sizing.stiffening import WallRib
    from adapter.sizing.tripod import TripodDims

KEEP_OUT_MARGIN_MM = 1.0
"""Extra room each side of a keep-out zone (button, port) so a finger or plug reaches it."""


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
    clamp_z_mm: float  # the screw axis off the phone's mid-plane (see `place_phone_clamp`)
    genus: int
    label: LabelDims | None = None  # on the tripod web (`adapter.sizing.label`)
    seat: PhoneSeat | None = None
    rail_feet: tuple[Box3, ...] = ()  # `adapter.sizing.stiffening`: one per rail that has one
    rail_boxes: tuple[Box3, ...] = ()  # `adapter.sizing.stiffening.rail_box`: each rail's box
    wall_ribs: tuple[WallRib, ...] = ()  # `adapter.sizing.stiffening.wall_rib`: one per plate
    plate_doublers: tuple[PlateDoubler, ...] = ()  # `adapter.sizing.doubler`: where there is room
    tripod: TripodDims | None = None  # the tripod mount fused to the bed-side edge
    tripod_refusal: str = ""  # why there is no mount, when there is none


def view_floor_lines(d: ResolvedDesign, name: CameraName) -> list[tuple[float, ...]]:
    """The lower face of the reflected view of `name`'s mirror at each slider end, as a line in
    (y, z) (phone frame; the face holds the x axis): (y, z) of its mirror's near edge lowered
    by the window margin away from the bundle, and the face's direction (dy, dz) from there,
    away from the virtual camera."""
    cam, mirror = d.cameras[name], d.mirrors[name]
    out = []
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
        out.append(
            (
                float(q[1] - d.camera_window_margin_mm * normal[0]),
                float(q[2] - d.camera_window_margin_mm * normal[1]),
                float(ray[1]),
                float(ray[2]),
            )
        )
    return out


def view_cut_start(d: ResolvedDesign, name: CameraName, z_out: float) -> float:
    """y from which the reflected view of `name`'s mirror (either slider end) passes below the
    plate's outer face z = `z_out` (phone frame), with the window margin; +inf if never."""
    out = math.inf
    for qy, qz, ry, rz in view_floor_lines(d, name):
        if abs(rz) < 1e-12 or (z_out - qz) / rz < 0:
            continue  # never comes down to the plate
        out = min(out, qy + (z_out - qz) / rz * ry)
    return out


def check_end_attached(
    d: ResolvedDesign,
    gaps: list[tuple[str, float, float]],
    y_band: float,
    outer_y: float,
    half_x: float,
) -> None:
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
        raise _fail(
            d,
            "phone.keep_out",
            "with both plates cut back for the reflected views, the keep-out cuts would "
            "cut a piece of the cradle's end loose; move the mirrors further out "
            "(design.mirror.distance_mm) or drop a keep-out near the clamped end",
        )


CLAMP_MAX_OFFSET_FRACTION = 0.25
"""The phone clamp's screw may sit off the phone's mid-plane by at most this fraction of the
body thickness: its tip then still presses the flat middle half of the edge, clear of the
rounded rims, and the push stays nearly square to the edge (no twist of the phone)."""


CLAMP_SUPPORT_MARGIN_MM = 3.0
"""The opposite side wall (the edge's datum) must stand at least this far either side of the
clamp screw's line: a screw pushing beyond the wall's contact would turn the phone (yaw)."""


@dataclass(frozen=True)
class ClampPlace:
    """Where the phone clamp sits: y of its screw axis, the side wall (phone x sign) and z of the
    axis (0 = the phone's mid-plane)."""

    y_mm: float
    side: float
    z_mm: float


def _clamp_z(
    d: ResolvedDesign, clamp: ClampDims, y: float, steps: dict[CameraName, ViewCut], half_z: float
) -> float | None:
    """z of the clamp's axis at `y`, nearest the mid-plane, so the boss stays inside the side
    wall's band where a view cut-back has cut a plate flat to the face (beyond a wall's width of
    the boss); None if it does not fit. Where no plate is cut the boss may stand proud of the
    plates (it is on the side wall, out of every view)."""
    w, hb, hz = d.wall_thickness_mm, clamp.boss_half_y_mm, clamp.boss_half_z_mm
    lo, hi = -math.inf, math.inf
    for cut in steps.values():
        if cut.y_start_mm < y + hb + w - 1e-9:  # that plate is cut flat to the face here
            if cut.sign > 0:
                hi = half_z
            else:
                lo = -half_z
    if hi - lo < 2 * hz - 1e-9:
        return None
    z = min(max(0.0, lo + hz), hi - hz)
    if abs(z) > CLAMP_MAX_OFFSET_FRACTION * d.body_thickness_mm + 1e-9:
        return None
    return z


def place_phone_clamp(
    d: ResolvedDesign,
    clamp: ClampDims,
    steps: dict[CameraName, ViewCut],
    half_z: float,
    rails_length_mm: float,
) -> ClampPlace:
    """The phone clamp's place on a side wall, clear of the keep-out zones (with their margin)
    and of the rounded corner. Candidates: just below the corner, just below each view
    cut-back (a centred boss), just below each keep-out zone. The best one (in this order):
    does not make the cradle longer than the rails need; has its screw on the mid-plane
    (otherwise it is moved toward the plate that is not cut back, see `_clamp_z`); is nearest
    the clamped end; +x on a tie. Raises ProfileError if there is none."""
    hb, w = clamp.boss_half_y_mm, d.wall_thickness_mm
    top = -d.body_corner_radius_mm - hb
    ys = [top] + [cut.y_start_mm - w - hb for cut in steps.values()]
    best, best_key = None, None
    for side in (1.0, -1.0):
        edge = "+x" if side > 0 else "-x"
        zones = [z for z in d.keep_out if z.edge == edge]
        for y in ys + [z.span_mm[0] - KEEP_OUT_MARGIN_MM - hb for z in zones]:
            if y > top + 1e-9 or y - hb < -d.body_height_mm / 2:
                continue
            if not all(
                y + hb < z.span_mm[0] - KEEP_OUT_MARGIN_MM
                or y - hb > z.span_mm[1] + KEEP_OUT_MARGIN_MM
                for z in zones
            ):
                continue
            z_axis = _clamp_z(d, clamp, y, steps, half_z)
            if z_axis is None:
                continue
            longer = max(0.0, -(y - hb) - rails_length_mm)
            opposite = [z for z in d.keep_out if z.edge == ("-x" if side > 0 else "+x")]
            m = CLAMP_SUPPORT_MARGIN_MM
            supported = all(
                y + m < z.span_mm[0] - KEEP_OUT_MARGIN_MM
                or y - m > z.span_mm[1] + KEEP_OUT_MARGIN_MM
                for z in opposite
            )
            key = (not supported, round(longer, 6), abs(z_axis) > 1e-9, -y, -side)
            if best_key is None or key < best_key:
                best, best_key = ClampPlace(y, side, z_axis), key
    if best is None:
        raise _fail(
            d,
            "phone.keep_out",
            "no room for the phone clamp screw on either side edge "
            "near the clamped end (clear of the buttons, the corner and the view "
            "cut-backs)",
        )
    return best


def check_plates_attached(
    d: ResolvedDesign,
    gaps: list[tuple[str, float, float]],
    steps: dict[CameraName, ViewCut],
    length: float,
    wall: float,
) -> None:
    """Below its view cut-back (y < y_start) a plate hangs on the side walls there. If the
    keep-out cuts take both side walls away over that whole stretch (but for less than a wall's
    width), that part of the plate would come loose."""
    for n, cut in steps.items():
        lo, hi = -length, cut.y_start_mm
        if hi <= lo:
            continue
        held = False
        for where in ("left", "right"):
            spans = sorted((a, b) for w_, a, b in gaps if w_ == where)
            y, free = lo, 0.0
            for a, b in spans:
                free = max(free, min(a, hi) - y)
                y = max(y, b)
            free = max(free, hi - y)
            held = held or free > wall
        if not held:
            raise _fail(
                d,
                "phone.keep_out",
                f"the keep-out cuts on both side edges would cut the {n} plate's part "
                f"below its view cut-back (y < {hi:.1f} mm) loose; move the mirrors "
                "further out (design.mirror.distance_mm) or narrow a keep-out",
            )

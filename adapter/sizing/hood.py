"""Sizes of the optional stray-light hood on a mirror arm, in the arm's camera frame K (see
`adapter.sizing.parts`). Pure arithmetic.

Without a hood, the part of each camera's picture beyond the mirror's far (+v) edge looks
straight past the mirror, at the ceiling or the floor (`adapter.gate.stray`). The hood is a
visor past that edge: a prism along X_K whose (Y, Z) outline is bounded by

- the arm body's far face (Y = the rim's far corner), which it is fused to;
- its blocking face: the edge of the reflected view that leaves the mirror's far edge, moved
  `HOOD_RAY_CLEARANCE_MM` toward the mirror's plane. Seen along X_K (the mirror plane holds
  X_K, so a reflection keeps every ray's X component), every reflected ray leaves the mirror at
  an angle from Z_K of at least 180 deg - 2 beta - theta_F, theta_F being the angle of the
  camera's ray to the far edge (largest at -travel, when the camera is nearest the mirror),
  and every ray from the camera to the mirror lies on the same side: the hood stays out of
  both bundles at every slider position by construction (the gate measures it);
- the arm's bed face (Z = the arm's z_top), which the hood is printed on, so it needs no
  support: its blocking face looks up as the arm prints, and the slot the glass slides through
  overhangs like the mirror's seat.

The blocking face is long enough to meet the camera's steepest ray past the mirror (the edge of
its field of view, at +travel, when the camera is furthest), up to `design.hood.max_length_mm`;
the prism is as wide as the field of view at the bed face. The glass's way in (the pocket, open
at +v, cut through the hood) becomes a slot through it, with `mirror_pocket_clearance_mm` above
the glass's front face: one more through hole (genus + 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adapter.design import CameraName, ResolvedDesign
from adapter.optics import camera_pose
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.base import fail as _fail
from adapter.sizing.mount import POCKET_OPEN_REACH_MM

HOOD_RAY_CLEARANCE_MM = 0.5
"""Least distance from the hood to the edge of the reflected view it runs along: above the
tessellation's chord error and the glass's seating error, small enough to leave the hood its
reach."""
HOOD_REACH_MARGIN_MM = 1.0
"""The blocking face runs this far past the point where it meets the camera's steepest ray."""
HOOD_SIDE_MARGIN_MM = 1.0
"""The hood is this much wider, each side, than the field of view at its bed face."""
HOOD_VOID_OVERHANG_DEG = 45.0
"""The hood is hollow, open at the bed face; the void's ceiling leans this far from the
vertical as the arm prints (the FDM rule for overhangs without support), so the shell keeps a
wall's thickness under the blocking face where it is thinnest and more further out."""


@dataclass(frozen=True)
class HoodDims:
    """One arm's hood in its build frame K (mm, deg)."""

    profile_yz_mm: tuple[tuple[float, float], ...]  # the prism's outline in (Y, Z)
    half_x_mm: float  # the prism spans X in [-half_x, half_x]
    slot_mirror_mm: tuple[tuple[float, float, float], tuple[float, float, float]]  # (lo, hi)
    edge_angle_deg: float  # the blocking face's angle from Z_K toward +Y_K
    length_mm: float  # along the blocking face, from the glass's far edge to the bed face
    needed_length_mm: float  # to meet the camera's steepest ray (inf if it never does)
    z_top_mm: float  # the bed face it reaches (the arm's z_top)
    void_yz_mm: tuple[tuple[float, float], ...] | None  # the hollow inside it, open at the bed
    void_half_x_mm: float

    @property
    def covers_view(self) -> bool:
        """Whether the blocking face reaches the camera's steepest ray past the mirror."""
        return self.length_mm >= self.needed_length_mm - 1e-9


@dataclass(frozen=True)
class HoodLine:
    """The blocking face's line (K, (Y, Z)): through `start`, along `direction` (unit)."""

    start: np.ndarray
    direction: np.ndarray
    angle_rad: float
    needed_s_mm: float  # along the line from `start` to the steepest ray's crossing (+ margin)
    tan_half_x: float  # the field of view's largest |X_K / Z_K|


def _view_slopes(d: ResolvedDesign, name: CameraName, k2phone: np.ndarray) -> tuple[float, float]:
    """(largest Y_K/Z_K, largest |X_K/Z_K|) over the corners of the camera's picture."""
    cam = camera_pose(d.cameras[name])
    tx = math.tan(math.radians(cam.hfov_deg) / 2)
    ty = math.tan(math.radians(cam.vfov_deg) / 2)
    corners = np.array([(sx * tx, sy * ty, 1.0) for sx in (-1, 1) for sy in (-1, 1)])
    in_k = corners @ cam.camera2phone[:3, :3].T @ k2phone[:3, :3]
    return float(np.max(in_k[:, 1] / in_k[:, 2])), float(np.max(np.abs(in_k[:, 0] / in_k[:, 2])))


def hood_line(
    d: ResolvedDesign, name: CameraName, k2phone: np.ndarray, beta_rad: float, b_m_mm: float
) -> HoodLine:
    """The blocking face's line and how far along it the hood must reach. Raises ProfileError
    if the reflected view's edge leans over the camera (no room for a hood)."""
    travel = d.slider_travel_mm
    half = d.mirrors[name].side_mm / 2
    cb, sb = math.cos(beta_rad), math.sin(beta_rad)
    far = np.array([half * cb, b_m_mm + half * sb])  # the glass's far edge, on its plane
    # the camera sits at Z = -offset in the arm's frame: nearest the mirror at -travel
    theta_f = math.atan2(far[0], far[1] - travel)
    gamma = math.pi - 2 * beta_rad - theta_f
    if not math.pi / 2 - beta_rad < gamma < math.pi:
        raise _fail(
            d,
            "design.hood.enabled",
            f"the {name} mirror's reflected view leaves its far edge at "
            f"{math.degrees(gamma):.1f} deg from the camera's axis, leaving no room for a hood "
            "beside it; turn the hood off or use a larger angle_deg",
        )
    direction = np.array([math.sin(gamma), math.cos(gamma)])
    free = np.array([-math.cos(gamma), math.sin(gamma)])  # toward the mirror's plane
    start = far + HOOD_RAY_CLEARANCE_MM * free
    slope_y, slope_x = _view_slopes(d, name, k2phone)
    theta = math.atan(slope_y)
    needed = math.inf
    if theta < gamma:
        z_cam = -travel  # the camera furthest from the mirror (+travel) needs the longest hood
        s = ((start[1] - z_cam) * math.sin(theta) - start[0] * math.cos(theta)) / math.sin(
            gamma - theta
        )
        needed = max(0.0, s) + HOOD_REACH_MARGIN_MM
    return HoodLine(start, direction, gamma, needed, slope_x)


def hood_top_z_mm(line: HoodLine, max_length_mm: float) -> float:
    """Z_K of the hood's far end, the bed face it asks the arm for."""
    s = min(line.needed_s_mm, max_length_mm)
    return float(line.start[1] + s * line.direction[1])


def hood_dims(
    d: ResolvedDesign,
    line: HoodLine,
    far_face_y_mm: float,
    z_top_mm: float,
    pocket_u_half_mm: float,
    datum_n_mm: float,
    glass_half_mm: float,
) -> HoodDims:
    """The hood of an arm whose body's far face is Y = `far_face_y_mm` and whose bed face is
    Z = `z_top_mm` (at least `hood_top_z_mm`). The slot over the glass's way in is a box in the
    mirror frame from the glass's far edge (`glass_half_mm`) outward, from the pocket's top to
    `mirror_pocket_clearance_mm` above the glass's front face (`datum_n_mm`)."""
    ov = CUTTER_OVERLAP_MM
    y0 = far_face_y_mm - ov
    s_apex = (y0 - line.start[0]) / line.direction[0]
    apex = line.start + s_apex * line.direction
    s_top = (z_top_mm - line.start[1]) / line.direction[1]
    end = line.start + s_top * line.direction
    profile = ((y0, float(apex[1])), (float(end[0]), z_top_mm), (y0, z_top_mm))
    travel = d.slider_travel_mm
    half_x = (z_top_mm + travel) * line.tan_half_x + HOOD_SIDE_MARGIN_MM
    # the void: from the body's far face (less the cutters' overlap) under a ceiling at the
    # overhang limit, starting a wall's thickness inside the blocking face, out through the bed
    w = d.wall_thickness_mm
    lean = math.radians(HOOD_VOID_OVERHANG_DEG)
    z1 = float(apex[1]) + w / math.sin(line.angle_rad)
    z2 = z_top_mm + ov
    void = None
    if line.angle_rad > lean and z2 - z1 > 2 * w:
        void = ((y0 - ov, z1), (y0 - ov + (z2 - z1) * math.tan(lean), z2), (y0 - ov, z2))
    half = pocket_u_half_mm
    clearance = d.fits.mirror_pocket_clearance_mm
    slot = (
        (-half, glass_half_mm, datum_n_mm - ov),
        (half, POCKET_OPEN_REACH_MM, datum_n_mm + clearance),
    )
    return HoodDims(
        profile_yz_mm=profile,
        half_x_mm=float(half_x),
        slot_mirror_mm=slot,
        edge_angle_deg=math.degrees(line.angle_rad),
        length_mm=float(s_top),
        needed_length_mm=float(line.needed_s_mm),
        z_top_mm=z_top_mm,
        void_yz_mm=void,
        void_half_x_mm=float(half_x - w),
    )

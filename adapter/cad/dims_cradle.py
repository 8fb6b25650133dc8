"""Derived sizes of the cradle (phone frame): windows, the cut-back for the reflected views,
keep-out cuts, the phone clamp's place, and the designed genus. Pure arithmetic; raises
ProfileError."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adapter.cad.dims_arm import ClampDims
from adapter.cad.dims_base import fail as _fail
from adapter.design import CameraName, ResolvedDesign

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
    genus: int


def view_cut_start(d: ResolvedDesign, name: CameraName, z_out: float) -> float:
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


def check_end_attached(d: ResolvedDesign, gaps: list[tuple[str, float, float]],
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



"""Mirror poses read off the built geometry, and the optical rig they make.

The reflecting plane of each mirror is read from its arm's `reflecting_plane` joint, which the
arm builder made on the seat face it cut (the face is kept as a handle, not picked by index),
and cross-checked against the seat face's own B-rep (centre and normal). The mirror the optics
see is the part of the glass the lips and rim leave clear: seen from the camera, rays must pass
them both on the way in and on the way out (`clear_aperture`).

Frames: `mirror2phone` (columns u, v, normal toward the camera, centre of the reflecting plane)
in the phone frame at a slider offset; mm and degrees at the API.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adapter.cad.arm import reflecting_plane_pose, seat_pose_from_brep
from adapter.cad.assembly import BuiltAdapter
from adapter.design import CAMERA_NAMES, CameraName
from adapter.optics import body_edge_occluders, camera_pose
from analysis.rig import MirrorPose, Rig


@dataclass(frozen=True)
class PoseReading:
    """One mirror's reflecting plane as built, and how far it is from the design."""

    camera: CameraName
    slider_offset_mm: float
    mirror2phone: np.ndarray
    offset_from_design_mm: float
    tilt_from_design_deg: float
    joint_vs_brep_mm: float
    joint_vs_brep_deg: float


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(float(np.clip(a @ b, -1.0, 1.0))))


def read_pose(built: BuiltAdapter, camera: CameraName, slider_offset_mm: float) -> PoseReading:
    """The reflecting plane of `camera`'s mirror read off its built arm at a slider offset."""
    arm = built.arms[f"arm_{camera}"]
    pose = reflecting_plane_pose(arm, slider_offset_mm)
    brep_centre, brep_normal = seat_pose_from_brep(arm, slider_offset_mm)
    design = built.design.mirrors[camera].mirror2phone(slider_offset_mm,
                                                       built.design.cameras[camera].axis)
    centre, normal = pose[:3, 3], pose[:3, 2]
    return PoseReading(
        camera, slider_offset_mm, pose,
        float(np.linalg.norm(centre - design[:3, 3])), _angle_deg(normal, design[:3, 2]),
        float(np.linalg.norm(centre - brep_centre)), _angle_deg(normal, brep_normal))


def clear_aperture(name: str, mirror2phone: np.ndarray, glass_half_mm: float,
                   openings: tuple[tuple[float, float], tuple[float, float]],
                   camera_mm: np.ndarray) -> MirrorPose:
    """The rectangle of the reflecting plane that `camera_mm` sees past the arm's openings.

    `openings` gives, for the u and the v axis, (half-size, height above the reflecting plane)
    of what bounds the view along that axis (the lip tabs on the +/-u edges, the pocket's rim
    on the +/-v edges). In mirror coordinates, with the camera at height c_z and k = h / c_z, a
    point p of the plane is seen iff the incoming ray, which crosses the opening's plane at
    (1 - k) p + k c, and the outgoing one, at (1 + k) p - k c, both pass the opening: per axis,
    the intersection of two intervals, and of the glass itself. Raises ValueError if the camera
    is below an opening or nothing is clear.
    """
    u, v, n, m = (mirror2phone[:3, i] for i in range(4))
    rel = camera_mm - m
    cz = rel @ n
    spans = []
    for c, (a, h) in zip((rel @ u, rel @ v), openings, strict=True):
        k = h / cz if cz > 0 else math.inf
        if not k < 1:
            raise ValueError(f"{name}: the camera is not above the mirror's lip opening")
        lo = max(-glass_half_mm, (-a - k * c) / (1 - k), (-a + k * c) / (1 + k))
        hi = min(glass_half_mm, (a - k * c) / (1 - k), (a + k * c) / (1 + k))
        if not hi > lo:
            raise ValueError(f"{name}: the lips leave no part of the mirror clear")
        spans.append((lo, hi))
    (u0, u1), (v0, v1) = spans
    pose = mirror2phone.copy()
    pose[:3, 3] = m + (u0 + u1) / 2 * u + (v0 + v1) / 2 * v
    return MirrorPose(name, pose, u1 - u0, v1 - v0)


def built_rig(built: BuiltAdapter, slider_offset_mm: float = 0.0) -> tuple[Rig, dict]:
    """The optical rig of the geometry as built at a slider offset: camera poses from the
    design (the phone is not printed), mirrors read off the arms and cut to the clear aperture.
    Returns (rig, {camera: PoseReading})."""
    design = built.design
    readings = {n: read_pose(built, n, slider_offset_mm) for n in CAMERA_NAMES}
    mirrors = []
    for n in CAMERA_NAMES:
        dims = built.arms[f"arm_{n}"].dims
        openings = ((dims.lip_inner_half_mm, dims.lip_top_n_mm),
                    (dims.pocket_half_mm, dims.lip_under_n_mm))
        mirrors.append(clear_aperture(f"{n} mirror", readings[n].mirror2phone,
                                      design.mirrors[n].side_mm / 2, openings,
                                      design.cameras[n].centre_mm))
    cams = tuple(camera_pose(design.cameras[n]) for n in CAMERA_NAMES)
    rig = Rig(cams, tuple(mirrors), design.targets.subject_height_m, body_edge_occluders(design))
    return rig, readings

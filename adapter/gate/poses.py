"""Mirror poses read off the built geometry, and the optical rig they make.

The reflecting plane of each mirror is read from its arm's `reflecting_plane` joint, which the
arm builder made on the seat face it cut (the face is kept as a handle, not picked by index),
and cross-checked against the seat face's own B-rep (centre and normal). The mirror the optics
see is the part of the glass the lips and rim leave clear (`adapter.optics.clear_aperture`).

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
from adapter.optics import rig_from_mirror_poses
from analysis.rig import Rig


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
    design = built.design.mirrors[camera].mirror2phone(
        slider_offset_mm, built.design.cameras[camera].axis
    )
    centre, normal = pose[:3, 3], pose[:3, 2]
    return PoseReading(
        camera,
        slider_offset_mm,
        pose,
        float(np.linalg.norm(centre - design[:3, 3])),
        _angle_deg(normal, design[:3, 2]),
        float(np.linalg.norm(centre - brep_centre)),
        _angle_deg(normal, brep_normal),
    )


def built_rig(built: BuiltAdapter, slider_offset_mm: float = 0.0) -> tuple[Rig, dict]:
    """The optical rig of the geometry as built at a slider offset: camera poses from the
    design (the phone is not printed), mirrors read off the arms and cut to the clear aperture
    of the arm's lips and rim. Returns (rig, {camera: PoseReading})."""
    readings = {n: read_pose(built, n, slider_offset_mm) for n in CAMERA_NAMES}
    rig = rig_from_mirror_poses(built.design, {n: r.mirror2phone for n, r in readings.items()})
    return rig, readings

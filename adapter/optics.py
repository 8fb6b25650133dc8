"""Bridge from the resolved design to the optics model in `analysis` (pure numpy, no CAD).

The rig is built from poses only: camera poses from `CameraDesign`, mirror poses from
`MirrorDesign.mirror2phone()` (the reflecting plane: for a back-surface mirror its rear face;
refraction in the glass is ignored). Views are (front camera in front mirror, back camera in
back mirror), in that order.
"""

from __future__ import annotations

import numpy as np

from adapter.design import CAMERA_NAMES, CameraDesign, ResolvedDesign
from analysis.rig import CameraPose, MirrorPose, Occluder, Rig


def camera_pose(cam: CameraDesign) -> CameraPose:
    """The analysis pose of a designed camera (phone frame, mm)."""
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = cam.image_x, cam.image_y, cam.axis, cam.centre_mm
    return CameraPose(cam.name, m, cam.hfov_deg, cam.vfov_deg, cam.width_px, cam.height_px)


def body_edge_occluders(design: ResolvedDesign) -> tuple[tuple[Occluder, ...], ...]:
    """For each view, the edge where its camera's face meets the clamped end face (y = 0):
    reflected rays heading back toward the phone's face must clear it."""
    out = []
    for n in CAMERA_NAMES:
        z = design.cameras[n].face_z_mm
        inward = -np.sign(z)
        out.append((Occluder(f"phone edge at the clamped end ({n} face)",
                             np.array([0.0, 0.0, z]), np.array([1.0, 0.0, 0.0]),
                             np.array([0.0, -1.0, z + inward * 1.0])),))
    return tuple(out)


PHONE_NORMAL = np.array([0.0, 0.0, 1.0])


def subject_direction(design: ResolvedDesign) -> np.ndarray | None:
    """The subject's height direction the profile asks for (phone frame), or None for the
    model's own choice: the baseline projected across the mean view."""
    return PHONE_NORMAL if design.targets.subject_along == "phone_normal" else None


def design_rig(design: ResolvedDesign, slider_offset_mm: float = 0.0) -> Rig:
    """The optical rig of a resolved design, both sliders moved `slider_offset_mm` along their
    camera's optical axis (0: as designed). Each view is cut by the phone's clamped end edge on
    its camera's face (`body_edge_occluders`); the adapter's own parts are not modelled."""
    cams = tuple(camera_pose(design.cameras[n]) for n in CAMERA_NAMES)
    mirrors = tuple(
        MirrorPose(f"{n} mirror", design.mirrors[n].mirror2phone(
            slider_offset_mm, design.cameras[n].axis), design.mirrors[n].side_mm,
            design.mirrors[n].side_mm)
        for n in CAMERA_NAMES)
    return Rig(cams, mirrors, design.targets.subject_height_m, body_edge_occluders(design))

"""The predicted stereo pair of a resolved design (no CAD): what `calibrate` starts from and
compares with. Camera 1 = back, camera 2 = front; x2 = R x1 + T (mm); images flipped along
`flip_axis` first (`analysis.stereo`)."""

from __future__ import annotations

import math

import numpy as np

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.optics import design_rig
from analysis.stereo import Intrinsics, StereoPair, predicted_pair
from analysis.views import rig_views

FLIP = np.diag([-1.0, 1.0, 1.0])


def design_pair(design: ResolvedDesign, rig=None) -> StereoPair:
    """The predicted pair at full resolution, from the designed rig (or `rig`)."""
    views = {v.name: v for v in rig_views(design_rig(design) if rig is None else rig)}
    intr = {
        n: Intrinsics(
            design.cameras[n].width_px, design.cameras[n].height_px, design.cameras[n].hfov_deg
        )
        for n in CAMERA_NAMES
    }
    back, front = views["back"], views["front"]
    return predicted_pair(
        back.virtual2phone, intr["back"], front.virtual2phone, intr["front"], back.flip_axis
    )


def real_rotation(design: ResolvedDesign, name: str) -> np.ndarray:
    """The real camera's rotation (columns image x, image y, axis) in the phone frame."""
    c = design.cameras[name]
    return np.stack([c.image_x, c.image_y, c.axis], axis=1)


def rotation_angle_deg(r: np.ndarray) -> float:
    """Angle of a rotation matrix (deg)."""
    return math.degrees(math.acos(float(np.clip((np.trace(r) - 1) / 2, -1.0, 1.0))))


def mirror_dihedral_deg(design: ResolvedDesign, rotation: np.ndarray) -> float:
    """The angle between the two mirror planes (deg, 0..90) implied by a relative rotation R of
    the flipped virtual pair: each virtual camera is H_i Q_i F (mirror reflection H_i, real
    camera Q_i, image flip F), so H_front H_back = Q_front F R F Q_back^T, a rotation by twice
    the angle between the planes. It does not depend on where the mirrors are (b_m)."""
    m = real_rotation(design, "front") @ FLIP @ rotation @ FLIP @ real_rotation(design, "back").T
    return rotation_angle_deg(m) / 2


def axes_angle_deg(rotation: np.ndarray) -> float:
    """Angle between the two virtual optical axes (deg): camera 2's z seen from camera 1."""
    return math.degrees(math.acos(float(np.clip(rotation[2, 2], -1.0, 1.0))))

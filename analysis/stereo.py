"""The predicted stereo pair: what a calibration of the two virtual cameras should find.

Conventions are OpenCV's: a camera frame has x right, y down, z forward (the optical axis);
intrinsics K = [[f, 0, cx], [0, f, cy], [0, 0, 1]] in pixels; extrinsics (R, T) map camera-1
coordinates to camera-2 coordinates, x2 = R x1 + T, T in mm. Camera 1 is the back camera and
camera 2 the front camera, as in the paper's calibration.

Each virtual camera sees a mirror image; the transforms given here are the proper ones (after
flipping image axis `flip_axis`, see `analysis.reflection.virtual_camera`), so the numbers are
those of a calibration run on images flipped along that axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analysis.metrics import focal_px


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics of one camera at its full recorded resolution (pixels)."""

    width_px: int
    height_px: int
    hfov_deg: float

    @property
    def focal_px(self) -> float:
        return focal_px(self.width_px, self.hfov_deg)

    def matrix(self) -> np.ndarray:
        """K with the principal point at the image centre ((w - 1) / 2, (h - 1) / 2)."""
        f = self.focal_px
        return np.array(
            [[f, 0.0, (self.width_px - 1) / 2], [0.0, f, (self.height_px - 1) / 2], [0.0, 0.0, 1.0]]
        )


@dataclass(frozen=True)
class StereoPair:
    """The predicted calibration: intrinsics of both, R and T (mm) from camera 1 to 2."""

    camera1: Intrinsics
    camera2: Intrinsics
    rotation: np.ndarray
    translation_mm: np.ndarray
    flip_axis: int

    @property
    def baseline_mm(self) -> float:
        return float(np.linalg.norm(self.translation_mm))

    @property
    def rotation_angle_deg(self) -> float:
        """Angle of the relative rotation R (0 for parallel virtual cameras)."""
        c = (np.trace(self.rotation) - 1) / 2
        return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def relative_pose(
    camera1_to_world: np.ndarray, camera2_to_world: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(R, T) with x2 = R x1 + T for two proper 4x4 camera-to-world transforms.

    Raises ValueError if either rotation is not proper (det != +1): pass the flipped virtual
    cameras, not the raw reflections."""
    for name, m in (("camera1", camera1_to_world), ("camera2", camera2_to_world)):
        if not np.isclose(np.linalg.det(m[:3, :3]), 1.0, atol=1e-9):
            raise ValueError(
                f"{name}_to_world is not a proper rotation (det "
                f"{np.linalg.det(m[:3, :3]):+.3f}); flip the image axis first"
            )
    r1, t1 = camera1_to_world[:3, :3], camera1_to_world[:3, 3]
    r2, t2 = camera2_to_world[:3, :3], camera2_to_world[:3, 3]
    return r2.T @ r1, r2.T @ (t1 - t2)


def predicted_pair(
    virtual1_to_phone: np.ndarray,
    intrinsics1: Intrinsics,
    virtual2_to_phone: np.ndarray,
    intrinsics2: Intrinsics,
    flip_axis: int,
) -> StereoPair:
    """The stereo pair of two (proper, flipped) virtual cameras."""
    rotation, translation = relative_pose(virtual1_to_phone, virtual2_to_phone)
    return StereoPair(intrinsics1, intrinsics2, rotation, translation, flip_axis)

"""Scalar metrics of a stereo pair: axis angle, the real FOV in the figure plane, depth resolution.

Lengths in mm, distances to the scene in m, angles in degrees.
"""

from __future__ import annotations

import math

import numpy as np

from analysis.reflection import householder
from analysis.vectors import unit


def focal_px(width_px: float, hfov_deg: float) -> float:
    """Focal length in pixels of a pinhole camera (square pixels) from its image width and its
    full horizontal FOV in degrees."""
    return width_px / (2 * math.tan(math.radians(hfov_deg) / 2))


def axis_angle_deg(axis0, axis1) -> float:
    """Angle between two directions, in degrees (0..180)."""
    a, b = unit(axis0), unit(axis1)
    return math.degrees(math.atan2(np.linalg.norm(np.cross(a, b)), float(a @ b)))


def figure_plane_fov_deg(view, e) -> float:
    """The real camera's full FOV along the image axis closest to the figure plane: the subject
    direction e mapped back through the mirror into the real camera (hfov or vfov)."""
    cam = view.camera
    back = householder(view.mirror.normal) @ np.asarray(e, float)
    return cam.hfov_deg if abs(back @ cam.image_x) >= abs(back @ cam.image_y) else cam.vfov_deg


def depth_resolution(
    focal_px: float, baseline_mm: float, d_min_m: float | None
) -> dict[str, float | None]:
    """Depth change per pixel of disparity, dZ = Z^2 / (f_px b) (rectified approximation), in
    mm, at 1 m, 2 m and d_min (None where undefined)."""

    def dz(z_m):
        if z_m is None or not np.isfinite(z_m) or baseline_mm <= 0:
            return None
        return (z_m * 1000) ** 2 / (focal_px * baseline_mm)

    return {"1m": dz(1.0), "2m": dz(2.0), "d_min": dz(d_min_m)}

"""Reflection across a plane: the map from a real camera to its virtual camera.

A plane is given by a point `m` on it and its unit normal `n`. Reflection sends a point p to
p - 2 ((p - m) . n) n and a direction d to d - 2 (d . n) n. Its linear part H = I - 2 n n^T is
symmetric, orthogonal, an involution (H H = I) and has determinant -1: every virtual image is
mirror-flipped, so a virtual camera's proper rotation is H R diag(-1, 1, 1) with the image's
x axis flipped (see `virtual_camera`).
"""

from __future__ import annotations

import numpy as np

from analysis.vectors import unit


def householder(normal) -> np.ndarray:
    """H = I - 2 n n^T for a unit (or any non-zero) normal; raises ValueError for a zero one."""
    n = np.asarray(normal, dtype=float)
    norm = np.linalg.norm(n)
    if not norm > 0:
        raise ValueError("a plane normal must be non-zero")
    n = n / norm
    return np.eye(3) - 2.0 * np.outer(n, n)


def reflect_points(points, plane_point, normal) -> np.ndarray:
    """Reflect points (..., 3) across the plane through `plane_point` with `normal`."""
    n = unit(normal)
    p = np.asarray(points, float)
    return p - 2.0 * ((p - plane_point) @ n)[..., None] * n


def reflect_directions(directions, normal) -> np.ndarray:
    """Reflect direction vectors (..., 3) across a plane with `normal`."""
    n = unit(normal)
    d = np.asarray(directions, float)
    return d - 2.0 * (d @ n)[..., None] * n


def reflection2world(plane_point, normal) -> np.ndarray:
    """The 4x4 (improper) rigid transform of the reflection."""
    h = householder(normal)
    out = np.eye(4)
    out[:3, :3] = h
    out[:3, 3] = np.asarray(plane_point, float) - h @ np.asarray(plane_point, float)
    return out


def virtual_camera(camera2world: np.ndarray, plane_point, normal) -> tuple[np.ndarray, int]:
    """The virtual camera of a real camera seen in a planar mirror.

    `camera2world` is a 4x4 proper rigid transform whose rotation columns are the camera's
    image x, image y and optical axis. Returns (virtual_camera2world, flip_axis): a proper rigid
    transform whose columns are the virtual camera's image x, y and axis after flipping image
    axis `flip_axis` (0 = x: mirror each recorded image left-right before calibrating).
    """
    reflected = reflection2world(plane_point, normal) @ camera2world
    flip = np.diag([-1.0, 1.0, 1.0, 1.0])
    return reflected @ flip, 0

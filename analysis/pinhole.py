"""Pinhole cameras, projection and triangulation (pure numpy), the one code path that the
simulator's ground truth, `measure`'s uncertainty and the predicted measurement error share.

Conventions are OpenCV's and `analysis.stereo`'s: a camera frame has x right, y down, z forward;
K = [[f, 0, cx], [0, f, cy], [0, 0, 1]] in pixels; `camera2world` is a 4x4 proper rigid
transform (columns image x, image y, optical axis, centre; mm). A virtual camera is the proper
one of `analysis.reflection.virtual_camera`: its pixels are those of the recorded image flipped
along x (`flip_x`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: intrinsics `k` (3x3, px), pose `camera2world` (4x4, mm) and its image
    size in pixels."""

    k: np.ndarray
    camera2world: np.ndarray
    width_px: int
    height_px: int

    def projection(self) -> np.ndarray:
        """P = K [R^T | -R^T c] (3x4): world mm to homogeneous pixels."""
        r, c = self.camera2world[:3, :3], self.camera2world[:3, 3]
        return self.k @ np.hstack([r.T, (-r.T @ c)[:, None]])

    def to_camera(self, points_mm: np.ndarray) -> np.ndarray:
        """World points (..., 3) in this camera's frame (mm)."""
        r, c = self.camera2world[:3, :3], self.camera2world[:3, 3]
        return (np.asarray(points_mm, float) - c) @ r

    def project(self, points_mm: np.ndarray) -> np.ndarray:
        """Pixels (..., 2) of world points (..., 3); NaN for points not in front of it."""
        p = self.to_camera(points_mm)
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = p[..., :2] / p[..., 2:3]
        uv = uv * np.array([self.k[0, 0], self.k[1, 1]]) + self.k[:2, 2]
        return np.where(p[..., 2:3] > 0, uv, np.nan)

    def in_image(self, uv: np.ndarray) -> np.ndarray:
        """Which pixels (..., 2) fall inside the image (bool)."""
        u, v = uv[..., 0], uv[..., 1]
        return (u >= 0) & (v >= 0) & (u <= self.width_px - 1) & (v <= self.height_px - 1)


def flip_x(uv: np.ndarray, width_px: int) -> np.ndarray:
    """Mirror pixel coordinates left-right: u -> (w - 1) - u (its own inverse)."""
    out = np.array(uv, float, copy=True)
    out[..., 0] = (width_px - 1) - out[..., 0]
    return out


def pose_from_rt(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """The camera2world of a camera with x_cam = R x_world + T (OpenCV extrinsics)."""
    out = np.eye(4)
    out[:3, :3] = np.asarray(rotation, float).T
    out[:3, 3] = -np.asarray(rotation, float).T @ np.asarray(translation, float).ravel()
    return out


REFINE_ITERATIONS = 3
"""Gauss-Newton steps after the linear triangulation (each one roughly squares the relative
error of the estimate; three leave nothing to see in double precision)."""


def triangulate(p1: np.ndarray, p2: np.ndarray, uv1: np.ndarray, uv2: np.ndarray) -> np.ndarray:
    """Triangulation of matched pixels (..., 2) seen by projections P1, P2 (3x4): the linear
    (DLT) estimate, refined by Gauss-Newton on the reprojection error in both images (the
    maximum-likelihood point for equal Gaussian noise in the pixels of P1 and P2).

    The DLT alone minimises an algebraic error that depends on the world frame: with the same
    noisy pixels, points triangulated in a camera's own frame scatter twice as far as in a
    frame between the cameras (3 px of keypoint noise on the optimized Mi A2); the refined
    point does not depend on the frame. Returns points (..., 3) in the frame the projections
    map from. Vectorised over any leading axes (the Monte Carlo trials and the keypoints); NaN
    in, NaN out."""
    x = linear_triangulation(p1, p2, uv1, uv2)
    uv1, uv2 = np.asarray(uv1, float), np.asarray(uv2, float)
    for _ in range(REFINE_ITERATIONS):
        jtj = np.zeros((*x.shape[:-1], 3, 3))
        jtr = np.zeros(x.shape)
        for p, uv in ((p1, uv1), (p2, uv2)):
            h = x @ p[:, :3].T + p[:, 3]
            with np.errstate(divide="ignore", invalid="ignore"):
                r = uv - h[..., :2] / h[..., 2:3]
                # d(h_i / h_2)/dX = (P_i - (h_i / h_2) P_2) / h_2, for i = 0, 1
                jac = (p[None, :2, :3] - (h[..., :2, None] / h[..., 2:3, None]) * p[2, :3]) / (
                    h[..., 2:3, None]
                )
            jtj += np.swapaxes(jac, -1, -2) @ jac
            jtr += (np.swapaxes(jac, -1, -2) @ r[..., None])[..., 0]
        ok = np.all(np.isfinite(jtj), axis=(-2, -1)) & (np.abs(np.linalg.det(
            np.where(np.isfinite(jtj), jtj, 0.0))) > 0)  # fmt: skip
        safe = np.where(ok[..., None, None], jtj, np.eye(3))
        step = np.linalg.solve(safe, np.where(ok[..., None], jtr, 0.0)[..., None])[..., 0]
        x = x + np.where(ok[..., None], step, 0.0)
    return x


def linear_triangulation(
    p1: np.ndarray, p2: np.ndarray, uv1: np.ndarray, uv2: np.ndarray
) -> np.ndarray:
    """Linear (DLT) triangulation, rows normalised (see `triangulate`)."""
    uv1, uv2 = np.asarray(uv1, float), np.asarray(uv2, float)
    rows = np.stack(
        [
            uv1[..., 0:1] * p1[2] - p1[0],
            uv1[..., 1:2] * p1[2] - p1[1],
            uv2[..., 0:1] * p2[2] - p2[0],
            uv2[..., 1:2] * p2[2] - p2[1],
        ],
        axis=-2,
    )
    bad = ~np.all(np.isfinite(rows), axis=(-2, -1))
    rows = np.where(bad[..., None, None], 0.0, rows)
    # Normalise each row: the DLT's least-squares problem is badly scaled otherwise.
    rows = rows / np.maximum(np.linalg.norm(rows, axis=-1, keepdims=True), 1e-300)
    _, _, vt = np.linalg.svd(rows)
    x = vt[..., -1, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        out = x[..., :3] / x[..., 3:4]
    return np.where(bad[..., None], np.nan, out)


def board_points(cols: int, rows: int, square_mm: float) -> np.ndarray:
    """(cols * rows, 3) inner corners of a planar board in its own frame (z = 0, mm), row by
    row, x along the columns: the order OpenCV's chessboard detector returns them in."""
    xs, ys = np.meshgrid(np.arange(cols) * square_mm, np.arange(rows) * square_mm)
    return np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)


def rotation_about(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """The rotation by `angle_rad` about unit `axis` (Rodrigues)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    x = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle_rad) * x + (1 - np.cos(angle_rad)) * x @ x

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
    uv = [np.asarray(uv1, float), np.asarray(uv2, float)]
    for _ in range(REFINE_ITERATIONS):
        x = x + _gauss_newton_step(x, (p1, p2), uv)
    return x


def _gauss_newton_step(x: np.ndarray, projections, pixels) -> np.ndarray:
    """One Gauss-Newton step (..., 3) of the reprojection error of points x (..., 3) in the
    images of `projections` (3x4 each) at `pixels` (..., 2 each); 0 where the normal
    equations are singular or not finite. Written out per component: a batched LAPACK solve
    of the Monte Carlo's 50 000 3x3 systems cost 5 times as much."""
    xs = [x[..., k] for k in range(3)]
    # the symmetric J^T J (its upper triangle) and J^T r, per component
    jtj: dict[tuple[int, int], np.ndarray | float] = {
        (i, j): 0.0 for i in range(3) for j in range(i, 3)
    }
    jtr: list[np.ndarray | float] = [0.0, 0.0, 0.0]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for p, uv in zip(projections, pixels, strict=True):
            h = [p[k, 0] * xs[0] + p[k, 1] * xs[1] + p[k, 2] * xs[2] + p[k, 3] for k in range(3)]
            inv = 1.0 / h[2]
            for i in (0, 1):  # the image's x and y: one row of the Jacobian each
                ratio = h[i] * inv
                # d(h_i / h_2)/dX = (P_i - (h_i / h_2) P_2) / h_2
                row = [(p[i, k] - ratio * p[2, k]) * inv for k in range(3)]
                residual = uv[..., i] - ratio
                for a, b in jtj:
                    jtj[a, b] = jtj[a, b] + row[a] * row[b]
                for k in range(3):
                    jtr[k] = jtr[k] + row[k] * residual
        (a00, a01, a02, a11, a12, a22), (b0, b1, b2) = jtj.values(), jtr
        # the inverse of a symmetric 3x3 is its (symmetric) cofactor matrix over its determinant
        c00, c01, c02 = a11 * a22 - a12 * a12, a02 * a12 - a01 * a22, a01 * a12 - a02 * a11
        c11, c12, c22 = a00 * a22 - a02 * a02, a01 * a02 - a00 * a12, a00 * a11 - a01 * a01
        det = a00 * c00 + a01 * c01 + a02 * c02
        ok = np.isfinite(det) & (det != 0)
        det = np.where(ok, det, 1.0)
        step = np.stack(
            [
                (c00 * b0 + c01 * b1 + c02 * b2) / det,
                (c01 * b0 + c11 * b1 + c12 * b2) / det,
                (c02 * b0 + c12 * b1 + c22 * b2) / det,
            ],
            axis=-1,
        )
    return np.where(ok[..., None], step, 0.0)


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

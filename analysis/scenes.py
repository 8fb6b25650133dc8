"""Scenes for simulated calibration pairs: board poses inside the common view of two views,
seeded (pure numpy).

A pose is accepted when the board's outline (its four outer corners with the margin) lies in
both views (`View.contains`; the views are convex, so then the whole board does) and inside both
real images. Distances follow the paper's calibration: most boards close, some further away.
Lengths in mm, the rig's frame.
"""

from __future__ import annotations

import math

import numpy as np

from analysis.common_view import stereo_frame
from analysis.pinhole import rotation_about
from analysis.views import View

MAX_TILT_DEG = 35.0
"""Largest tilt of the board away from facing the cameras (Zhang's method needs tilts)."""

MAX_SPIN_DEG = 20.0
"""Largest turn of the board in its own plane."""

FAR_FRACTION = 0.3
"""Share of the boards placed further away (the paper: most close, others about 1 m further)."""

FAR_FACTOR = 1.8
"""How much further the far boards are than the nearest distance the board fits at."""

ATTEMPTS_PER_POSE = 400
"""Random tries per accepted pose before giving up (the board does not fit)."""


def board_fits(views: tuple[View, View], outline_world: np.ndarray) -> bool:
    """Is the board's outline (4, 3) inside both views?"""
    return all(bool(np.all(v.contains(outline_world))) for v in views)


def _pose(o, w, e, k, d, s, r, tilt_e, tilt_k, spin, centre_local) -> np.ndarray:
    """Board2world with the board's centre at O + d w + s e + r k, facing -w, then tilted."""
    base = np.stack([k, -e, -w], axis=1)  # board x along k, y down the height, normal to cameras
    rot = (
        rotation_about(e, tilt_e)
        @ rotation_about(k, tilt_k)
        @ base
        @ rotation_about(np.array([0.0, 0.0, 1.0]), spin)
    )
    out = np.eye(4)
    out[:3, :3] = rot
    out[:3, 3] = o + d * w + s * e + r * k - rot @ centre_local
    return out


def nearest_fit_mm(views, outline: np.ndarray, o, w, e, k) -> float | None:
    """The smallest distance d (mm along w, 50 mm steps up to 20 m) at which the board, facing
    the cameras and centred on O + d w, fits in both views; None if never."""
    centre = outline.mean(axis=0)
    for d in np.arange(50.0, 20000.0, 50.0):
        pose = _pose(o, w, e, k, d, 0, 0, 0, 0, 0, centre)
        if board_fits(views, outline @ pose[:3, :3].T + pose[:3, 3]):
            return float(d)
    return None


def board_poses(
    views: tuple[View, View], outline: np.ndarray, count: int, seed: int
) -> list[np.ndarray]:
    """`count` seeded board2world poses inside the common view. Raises ValueError if the board
    never fits in both views (a smaller board or another design is needed)."""
    v0, v1 = views
    o, w, e, k, ok = stereo_frame(v0.centre_mm, v1.centre_mm, v0.axis, v1.axis)
    if not ok:
        raise ValueError("the stereo frame is undefined for these views")
    near = nearest_fit_mm(views, outline, o, w, e, k)
    if near is None:
        raise ValueError("the board never fits in both views; use a smaller board")
    rng = np.random.default_rng(seed)
    centre = outline.mean(axis=0)
    poses: list[np.ndarray] = []
    for i in range(count):
        far = i >= round(count * (1 - FAR_FRACTION))
        lo, hi = (near * FAR_FACTOR * 0.9, near * FAR_FACTOR * 1.2) if far else (near, near * 1.4)
        for _ in range(ATTEMPTS_PER_POSE):
            d = rng.uniform(lo, hi)
            spread = 0.25 * d * math.tan(math.radians(10))
            s, r = rng.uniform(-spread, spread, 2)
            tilt = np.radians(rng.uniform(-MAX_TILT_DEG, MAX_TILT_DEG, 2))
            spin = math.radians(rng.uniform(-MAX_SPIN_DEG, MAX_SPIN_DEG))
            pose = _pose(o, w, e, k, d, s, r, tilt[0], tilt[1], spin, centre)
            if board_fits(views, outline @ pose[:3, :3].T + pose[:3, 3]):
                poses.append(pose)
                break
        else:
            raise ValueError(f"no pose found for board {i + 1} inside both views")
    return poses

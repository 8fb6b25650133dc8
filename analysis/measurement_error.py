"""Predicted error of body lengths measured with a stereo pair: Monte Carlo through the same
projection and triangulation code `measure` uses (`analysis.pinhole`).

The subject stands upright at a distance d along the stereo frame's mean viewing direction w
from the midpoint O of the virtual centres (`analysis.common_view.stereo_frame`), its height
along e, centred on the line O + d w, facing the cameras. Each trial projects the true
keypoints into both virtual cameras, adds independent Gaussian noise of `noise_px` per pixel
coordinate, triangulates, and measures the segments. Lengths in mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analysis.body import BODY_25, SEGMENTS, segment_index_pairs, standing_keypoints
from analysis.pinhole import Camera, triangulate


def body2world(o: np.ndarray, w: np.ndarray, e: np.ndarray, d_mm: float, height_mm: float):
    """The 4x4 pose of the standing figure's body frame (x right, y toward the cameras, z up;
    `analysis.body.standing_keypoints`) with its height along e centred on O + d w."""
    forward = -(w - (w @ e) * e)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, e)
    out = np.eye(4)
    out[:3, 0], out[:3, 1], out[:3, 2] = right, forward, e
    out[:3, 3] = o + d_mm * w - height_mm / 2 * e
    return out


def placed_keypoints(pose: np.ndarray, height_mm: float) -> np.ndarray:
    """(25, 3) BODY_25 keypoints of the figure at `pose` (world mm)."""
    pts = standing_keypoints(height_mm)
    local = np.array([pts[n] for n in BODY_25])
    return local @ pose[:3, :3].T + pose[:3, 3]


@dataclass(frozen=True)
class SegmentError:
    """One segment's predicted error over the trials (mm): bias (mean of measured - true),
    standard deviation, RMS and the mean absolute error (the paper's Table II statistic)."""

    true_mm: float
    bias_mm: float
    std_mm: float
    rms_mm: float
    mean_abs_mm: float

    def as_dict_cm(self) -> dict[str, float | None]:
        """In cm, JSON-ready: None where a keypoint is outside a view (NaN)."""
        return {
            f"{k}_cm": _cm(getattr(self, f"{k}_mm"))
            for k in ("true", "bias", "std", "rms", "mean_abs")
        }


def _cm(mm: float) -> float | None:
    return round(mm / 10, 3) if np.isfinite(mm) else None


def segment_errors(
    camera1: Camera,
    camera2: Camera,
    points_mm: np.ndarray,
    noise_px: float,
    trials: int,
    seed: int,
    names: tuple[str, ...] = BODY_25,
) -> dict[str, SegmentError]:
    """Monte Carlo error of each of `SEGMENTS` for keypoints `points_mm` (N, 3, world frame;
    order `names`) seen by two cameras. Points either camera does not see are NaN and so are
    the segments through them. Raises ValueError for a negative noise or no trials."""
    if noise_px < 0 or trials < 1:
        raise ValueError("noise_px must be >= 0 and trials >= 1")
    rng = np.random.default_rng(seed)
    uv = [c.project(points_mm) for c in (camera1, camera2)]
    for i, c in enumerate((camera1, camera2)):
        uv[i] = np.where(c.in_image(uv[i])[:, None], uv[i], np.nan)
    noisy = [u[None] + rng.normal(0.0, noise_px, (trials, *u.shape)) for u in uv]
    pairs = segment_index_pairs(names)
    # only the keypoints a segment joins (12 of BODY_25's 25): each point is triangulated on
    # its own, so the others would change nothing but the time (the noise is drawn for all,
    # as before, so the seeded draws stay the same)
    used = sorted({i for ab in pairs.values() for i in ab})
    xyz = np.full((trials, len(points_mm), 3), np.nan)
    xyz[:, used] = triangulate(
        camera1.projection(), camera2.projection(), noisy[0][:, used], noisy[1][:, used]
    )
    out = {}
    for name, (a, b) in pairs.items():
        true = float(np.linalg.norm(points_mm[a] - points_mm[b]))
        err = np.linalg.norm(xyz[:, a] - xyz[:, b], axis=-1) - true
        out[name] = SegmentError(
            true,
            float(np.mean(err)),
            float(np.std(err)),
            float(np.sqrt(np.mean(err**2))),
            float(np.mean(np.abs(err))),
        )
    return out


def mean_abs_cm(errors: dict[str, SegmentError]) -> float:
    """Mean absolute error over the segments, cm (the paper's 2.1 cm statistic)."""
    vals = [e.mean_abs_mm for e in errors.values() if np.isfinite(e.mean_abs_mm)]
    return float(np.mean(vals)) / 10 if vals else float("nan")


__all__ = ["SEGMENTS", "SegmentError", "body2world", "placed_keypoints", "segment_errors"]

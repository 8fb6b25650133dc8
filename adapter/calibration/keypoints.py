"""`measure`: triangulate OpenPose keypoints (BODY_25 or COCO-17 JSON, `people[0]
.pose_keypoints_2d`: x y confidence per point, raw image pixels) with a calibration, and the
paper's body lengths with their predicted uncertainty.

3D points are in the back virtual camera's frame (camera 1), mm. Each image's keypoints are
flipped as the calibration says, undistorted, then triangulated (`analysis.pinhole`). The
uncertainty of each length is a seeded Monte Carlo: the triangulated points projected back into
both calibrated cameras, `noise_px` Gaussian noise added, triangulated again.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from adapter.calibration.files import StoredCalibration
from adapter.errors import ProfileError
from analysis.body import LAYOUTS, PAPER_SEGMENT
from analysis.measurement_error import segment_errors
from analysis.pinhole import Camera, flip_x, pose_from_rt, triangulate

MAX_KEYPOINT_FILE_BYTES = 10_000_000
"""Largest keypoint JSON read (OpenPose writes a few kB per person)."""


def read_keypoints(path: Path) -> tuple[str, tuple, np.ndarray]:
    """(layout name, keypoint names, (N, 3) x y confidence) of the first person. Raises
    ProfileError (exit 2) for a missing or unreadable file, no person, or a point count that
    is neither BODY_25 (25) nor COCO-17 (17)."""
    if not path.is_file():
        raise ProfileError.single(str(path), "", "no such keypoint file")
    if path.stat().st_size > MAX_KEYPOINT_FILE_BYTES:
        raise ProfileError.single(str(path), "", "too large for an OpenPose keypoint file")
    try:
        data = json.loads(path.read_text())
        flat = data["people"][0]["pose_keypoints_2d"]
    except (json.JSONDecodeError, UnicodeDecodeError):
        raise ProfileError.single(str(path), "", "not JSON") from None
    except (KeyError, IndexError, TypeError):
        raise ProfileError.single(
            str(path), "people[0].pose_keypoints_2d", "missing: not an OpenPose file with a person"
        ) from None
    if not isinstance(flat, list) or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in flat
    ):
        raise ProfileError.single(str(path), "people[0].pose_keypoints_2d", "must be numbers")
    if len(flat) % 3 or len(flat) // 3 not in LAYOUTS:
        raise ProfileError.single(
            str(path),
            "people[0].pose_keypoints_2d",
            f"{len(flat)} values: expected x, y, confidence for 25 (BODY_25, 75 values) or 17 "
            "(COCO-17, 51 values) keypoints",
        )
    pts = np.asarray(flat, float).reshape(-1, 3)
    if not np.all(np.isfinite(pts)):
        raise ProfileError.single(str(path), "people[0].pose_keypoints_2d", "NaN or infinity")
    layout, names = LAYOUTS[len(pts)]
    return layout, names, pts


def _undistorted(cal: StoredCalibration, cam: str, px: np.ndarray) -> np.ndarray:
    import cv2

    w = cal.sizes[cam][0]
    flipped = flip_x(px, w) if cal.flips[cam] == 0 else px.copy()
    if cal.flips[cam] == 1:
        flipped[:, 1] = (cal.sizes[cam][1] - 1) - flipped[:, 1]
    n = cv2.undistortPoints(
        np.ascontiguousarray(flipped, np.float64).reshape(-1, 1, 2),
        cal.k[cam],
        cal.d[cam],
        P=cal.k[cam],  # undistorted pixels: the triangulation weighs pixels alike
    )
    return n.reshape(-1, 2)


def measure(
    cal: StoredCalibration,
    front: np.ndarray,
    back: np.ndarray,
    names: tuple,
    threshold: float,
    noise_px: float,
    trials: int,
    seed: int,
) -> dict:
    """measure.json's numbers: per keypoint its 3D point (or null under the threshold in either
    view), per segment its length and predicted uncertainty (cm)."""
    ok = (front[:, 2] >= threshold) & (back[:, 2] >= threshold)
    n1 = _undistorted(cal, "back", back[:, :2])
    n2 = _undistorted(cal, "front", front[:, :2])
    p1 = cal.k["back"] @ np.hstack([np.eye(3), np.zeros((3, 1))])
    p2 = cal.k["front"] @ np.hstack([cal.rotation, cal.translation_mm.reshape(3, 1)])
    xyz = triangulate(p1, p2, n1, n2)
    xyz[~ok] = np.nan
    # Uncertainty: the undistorted pinhole cameras of the calibration, camera 1 at the origin.
    cams = [
        Camera(cal.k["back"], np.eye(4), *cal.sizes["back"]),
        Camera(cal.k["front"], pose_from_rt(cal.rotation, cal.translation_mm), *cal.sizes["front"]),
    ]
    errs = segment_errors(
        cams[0], cams[1], np.nan_to_num(xyz, nan=0.0), noise_px, trials, seed, names
    )
    points = {
        n: (None if not ok[i] else [round(float(v), 2) for v in xyz[i]])
        for i, n in enumerate(names)
    }
    segments = {}
    for seg, e in errs.items():
        a, b = names_pair = _pair(seg, names)
        if not (ok[a] and ok[b]):
            segments[seg] = {"length_cm": None, "why": "a keypoint under the confidence threshold"}
            continue
        length = float(np.linalg.norm(xyz[a] - xyz[b])) / 10
        segments[seg] = {
            "length_cm": round(length, 2),
            "uncertainty_cm": round(e.std_mm / 10, 2),
            "bias_cm": round(e.bias_mm / 10, 2),
            "paper_column": PAPER_SEGMENT[seg],
            "keypoints": [names[i] for i in names_pair],
        }
    depth = [p[2] for p in xyz[ok]] if ok.any() else []
    return {
        "frame": "back virtual camera (camera 1), mm",
        "keypoints_used": int(ok.sum()),
        "keypoints_3d_mm": points,
        "segments_cm": segments,
        "median_depth_m": round(float(np.median(depth)) / 1000, 3) if len(depth) else None,
        "uncertainty": f"std over {trials} seeded trials of {noise_px:g} px keypoint noise",
    }


def _pair(seg: str, names: tuple) -> tuple[int, int]:
    from analysis.body import SEGMENTS

    a, b = SEGMENTS[seg]
    return names.index(a), names.index(b)

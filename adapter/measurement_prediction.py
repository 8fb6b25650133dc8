"""Predicted body-length error of a design, before printing (no CAD): `analyze` and the report.

A standing adult of the profile's `targets.subject_height_m` (proportions of the paper's person,
`analysis.body`) at d_min and at the working distance, taken as `targets.max_d_min_m` (the
distance the user plans the room for), seen by the two virtual cameras of the designed rig; each
keypoint gets Gaussian noise of `noise_px` pixels (per coordinate, full-resolution images;
`analyze --keypoint-noise-px`, by default `adapter.keypoint_noise.KEYPOINT_NOISE_PX`), and
`analysis.measurement_error` triangulates them `TRIALS` times (seeded).
"""

from __future__ import annotations

import numpy as np

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.keypoint_noise import KEYPOINT_NOISE_PX
from adapter.optics import design_rig, subject_direction
from analysis.body import PAPER_SEGMENT
from analysis.common_view import stereo_frame
from analysis.measurement_error import body2world, mean_abs_cm, placed_keypoints, segment_errors
from analysis.model import evaluate
from analysis.pinhole import Camera
from analysis.stereo import Intrinsics
from analysis.views import rig_views

TRIALS = 2000
"""Monte Carlo trials: the RMS of each segment is then known to about 1.6 % (1 / sqrt(2 n))."""

SEED = 15
"""Seed of the trials: the prediction is the same on every run."""


def virtual_cameras(design: ResolvedDesign, rig=None) -> dict[str, Camera]:
    """The two proper virtual cameras (pixels of the images flipped along x) of the designed rig
    (or of `rig`, for instance one read off the built arms), phone frame."""
    rig = design_rig(design) if rig is None else rig
    views = {v.name: v for v in rig_views(rig)}
    out = {}
    for n in CAMERA_NAMES:
        c = design.cameras[n]
        k = Intrinsics(c.width_px, c.height_px, c.hfov_deg).matrix()
        out[n] = Camera(k, views[n].virtual2phone, c.width_px, c.height_px)
    return out


def subject_pose(design: ResolvedDesign, d_m: float, rig=None) -> np.ndarray:
    """The standing figure's body2phone at distance `d_m` (the stereo frame of `analysis.model`:
    along the mean viewing direction from the midpoint of the virtual centres)."""
    rig = design_rig(design) if rig is None else rig
    v0, v1 = rig_views(rig)
    o, w, e, _, ok = stereo_frame(
        v0.centre_mm, v1.centre_mm, v0.axis, v1.axis, subject_direction(design)
    )
    if not ok:
        raise ValueError("the stereo frame is undefined for this rig")
    return body2world(o, w, e, d_m * 1000, design.targets.subject_height_m * 1000)


def predicted_errors(
    design: ResolvedDesign,
    noise_px: float = KEYPOINT_NOISE_PX,
    trials: int = TRIALS,
    seed: int = SEED,
) -> dict:
    """JSON-ready: per distance ("d_min", "working distance") the distance and each segment's
    true length and predicted error (cm), and the mean absolute error to hold against the
    paper's 2.1 cm. A design without a d_min gives only the working distance."""
    rig = design_rig(design)
    cams = virtual_cameras(design, rig)
    h_mm = design.targets.subject_height_m * 1000
    d_min = evaluate(rig, subject_direction(design)).d_min_m
    distances = {"working_distance": design.targets.max_d_min_m}
    if d_min is not None:
        distances = {"d_min": d_min, **distances}
    out: dict = {
        "keypoint_noise_px": noise_px,
        "trials": trials,
        "seed": seed,
        "subject_height_m": design.targets.subject_height_m,
        "working_distance_from": "targets.max_d_min_m",
        "paper_mean_difference_cm": 2.1,
        "at": {},
    }
    for label, d in distances.items():
        try:
            pose = subject_pose(design, d, rig)
        except ValueError as exc:  # no stereo frame: nothing to predict, said in words
            out["reason"] = str(exc)
            break
        pts = placed_keypoints(pose, h_mm)
        errs = segment_errors(cams["back"], cams["front"], pts, noise_px, trials, seed)
        out["at"][label] = {
            "distance_m": round(float(d), 4),
            "mean_abs_cm": _finite(mean_abs_cm(errs)),
            "segments_out_of_view": sorted(
                n for n, e in errs.items() if not np.isfinite(e.mean_abs_mm)
            ),
            "segments": {
                n: {**e.as_dict_cm(), "paper_column": PAPER_SEGMENT[n]} for n, e in errs.items()
            },
        }
    return out


def _finite(x: float) -> float | None:
    return round(float(x), 3) if np.isfinite(x) else None


def format_predicted(pred: dict) -> list[str]:
    """Plain-text lines for `analyze`'s table."""
    lines = [
        f"predicted body-length error ({pred['keypoint_noise_px']:g} px keypoint noise, "
        f"{pred['trials']} seeded trials; paper's measured mean: 2.1 cm)"
    ]
    for label, at in pred["at"].items():
        segs = {n: s for n, s in at["segments"].items() if s["rms_cm"] is not None}
        where = f"  at {label.replace('_', ' ')} {at['distance_m']:.2f} m"
        if not segs:
            lines.append(f"{where}: the figure is not in both views")
            continue
        worst = max(segs, key=lambda n: segs[n]["rms_cm"])
        lines.append(
            f"{where}: mean |error| {at['mean_abs_cm']:.2f} cm, worst {worst} rms "
            f"{segs[worst]['rms_cm']:.2f} cm"
            + (
                f" ({len(at['segments_out_of_view'])} out of view)"
                if at["segments_out_of_view"]
                else ""
            )
        )
    return lines

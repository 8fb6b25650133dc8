"""A standing adult as keypoints: OpenPose's BODY_25 and COCO-17 layouts, the paper's six body
lengths (its Table II) and a stick figure to render.

The figure's proportions are the paper's tape-measured person (Table II: lower arm 21.2, upper
arm 24.7, shoulders 31.0, hips 22.1, upper leg 38.9, lower leg 43.5 cm) scaled to the height,
taken as 1.80 m (the paper's h_avg); the vertical positions of the ankle, shoulder, neck and head
points are Drillis and Contini's fractions of the height. Lengths in mm.
"""

from __future__ import annotations

import math

import numpy as np

BODY_25 = (
    "Nose", "Neck", "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow", "LWrist", "MidHip",
    "RHip", "RKnee", "RAnkle", "LHip", "LKnee", "LAnkle", "REye", "LEye", "REar", "LEar",
    "LBigToe", "LSmallToe", "LHeel", "RBigToe", "RSmallToe", "RHeel",
)  # fmt: skip
"""OpenPose BODY_25 keypoint order (`pose_keypoints_2d` holds x, y, confidence for each)."""

COCO_17 = (
    "Nose", "LEye", "REye", "LEar", "REar", "LShoulder", "RShoulder", "LElbow", "RElbow",
    "LWrist", "RWrist", "LHip", "RHip", "LKnee", "RKnee", "LAnkle", "RAnkle",
)  # fmt: skip
"""COCO-17 keypoint order, with BODY_25's names."""

LAYOUTS = {25: ("BODY_25", BODY_25), 17: ("COCO-17", COCO_17)}
"""Keypoint layouts by their number of points."""

SEGMENTS = {
    "lower_arm_left": ("LElbow", "LWrist"),
    "lower_arm_right": ("RElbow", "RWrist"),
    "upper_arm_left": ("LShoulder", "LElbow"),
    "upper_arm_right": ("RShoulder", "RElbow"),
    "shoulder_width": ("LShoulder", "RShoulder"),
    "hip_width": ("LHip", "RHip"),
    "upper_leg_left": ("LHip", "LKnee"),
    "upper_leg_right": ("RHip", "RKnee"),
    "lower_leg_left": ("LKnee", "LAnkle"),
    "lower_leg_right": ("RKnee", "RAnkle"),
}
"""The paper's body lengths (Table II), each limb left and right: segment -> its two keypoints."""

PAPER_SEGMENT = {
    "lower_arm_left": "lower_arm",
    "lower_arm_right": "lower_arm",
    "upper_arm_left": "upper_arm",
    "upper_arm_right": "upper_arm",
    "shoulder_width": "shoulder_width",
    "hip_width": "hip_width",
    "upper_leg_left": "upper_leg",
    "upper_leg_right": "upper_leg",
    "lower_leg_left": "lower_leg",
    "lower_leg_right": "lower_leg",
}
"""Each segment's column in the paper's Table II (`paper-results.yaml`)."""

PAPER_PERSON_CM = {
    "lower_arm": 21.2,
    "upper_arm": 24.7,
    "shoulder_width": 31.0,
    "hip_width": 22.1,
    "upper_leg": 38.9,
    "lower_leg": 43.5,
}
"""The paper's tape measurements (Table II, cm): the figure's proportions."""

PAPER_PERSON_HEIGHT_MM = 1800.0
"""Height the paper's person is scaled from: its h_avg (1.8 m); the paper does not give it."""

ANKLE_FRACTION = 0.039
SHOULDER_FRACTION = 0.818
NECK_FRACTION = 0.870
NOSE_FRACTION = 0.925
EYE_FRACTION = 0.936
"""Drillis and Contini's heights of the ankle, shoulder, chin/neck, nose and eyes over the
stature (fractions of the height)."""

ARM_ABDUCTION_DEG = 12.0
"""Arms hang this far out from the body's sides, so elbows and wrists do not hide the hips."""

LIMB_RADIUS_FRACTION = 0.028
"""Capsule radius of the rendered limbs over the height (about 5 cm for 1.8 m)."""


def standing_keypoints(height_mm: float) -> dict[str, np.ndarray]:
    """BODY_25 keypoints of a person of `height_mm` standing upright, facing +y of the body
    frame: x to the person's right, y forward (toward the camera), z up from the floor (mm;
    right-handed)."""
    s = height_mm / PAPER_PERSON_HEIGHT_MM
    cm = {k: v * 10 * s for k, v in PAPER_PERSON_CM.items()}
    ankle = ANKLE_FRACTION * height_mm
    knee = ankle + cm["lower_leg"]
    hip = knee + cm["upper_leg"]
    shoulder = SHOULDER_FRACTION * height_mm
    hx, sx = cm["hip_width"] / 2, cm["shoulder_width"] / 2
    a = math.radians(ARM_ABDUCTION_DEG)
    elbow_x, elbow_z = sx + cm["upper_arm"] * math.sin(a), shoulder - cm["upper_arm"] * math.cos(a)
    wrist_x = elbow_x + cm["lower_arm"] * math.sin(a)
    wrist_z = elbow_z - cm["lower_arm"] * math.cos(a)
    head_y = 0.05 * height_mm
    eye, nose = EYE_FRACTION * height_mm, NOSE_FRACTION * height_mm
    foot = 0.11 * height_mm
    pts: dict[str, tuple[float, float, float]] = {
        "Nose": (0.0, head_y + 0.02 * height_mm, nose),
        "Neck": (0.0, 0.0, NECK_FRACTION * height_mm),
    }
    for side, sign in (("L", -1.0), ("R", 1.0)):
        pts |= {
            f"{side}Shoulder": (sign * sx, 0.0, shoulder),
            f"{side}Elbow": (sign * elbow_x, 0.0, elbow_z),
            f"{side}Wrist": (sign * wrist_x, 0.0, wrist_z),
            f"{side}Hip": (sign * hx, 0.0, hip),
            f"{side}Knee": (sign * hx, 0.0, knee),
            f"{side}Ankle": (sign * hx, 0.0, ankle),
            f"{side}Eye": (sign * 0.018 * height_mm, head_y + 0.04 * height_mm, eye),
            f"{side}Ear": (sign * 0.042 * height_mm, head_y, eye - 0.01 * height_mm),
            f"{side}BigToe": (sign * (hx - 0.01 * height_mm), foot, 0.0),
            f"{side}SmallToe": (sign * (hx + 0.02 * height_mm), 0.9 * foot, 0.0),
            f"{side}Heel": (sign * hx, -0.03 * height_mm, 0.0),
        }
    pts["MidHip"] = (0.0, 0.0, hip)
    return {n: np.array(pts[n], float) for n in BODY_25}


def segment_lengths_mm(points: dict[str, np.ndarray]) -> dict[str, float]:
    """Each of `SEGMENTS` measured between its keypoints (NaN where a point is missing)."""
    out = {}
    for name, (a, b) in SEGMENTS.items():
        pa, pb = points.get(a), points.get(b)
        out[name] = (
            float(np.linalg.norm(pa - pb)) if pa is not None and pb is not None else math.nan
        )
    return out


def segment_index_pairs(names: tuple[str, ...]) -> dict[str, tuple[int, int]]:
    """`SEGMENTS` as index pairs into a keypoint layout (BODY_25 or COCO-17 names)."""
    return {s: (names.index(a), names.index(b)) for s, (a, b) in SEGMENTS.items()}


FIGURE_BONES = (
    ("LAnkle", "LKnee"), ("LKnee", "LHip"), ("RAnkle", "RKnee"), ("RKnee", "RHip"),
    ("LHip", "RHip"), ("MidHip", "Neck"), ("LShoulder", "RShoulder"),
    ("LShoulder", "LElbow"), ("LElbow", "LWrist"), ("RShoulder", "RElbow"), ("RElbow", "RWrist"),
    ("LHeel", "LBigToe"), ("RHeel", "RBigToe"),
)  # fmt: skip
"""Capsules of the rendered stick figure (the head is a sphere on the neck)."""


def figure_capsules(points: dict[str, np.ndarray], height_mm: float) -> list[tuple]:
    """(a, b, radius_mm) capsules of the figure: one per bone, the head as a capsule of zero
    length above the neck (world points in, world capsules out)."""
    r = LIMB_RADIUS_FRACTION * height_mm
    caps = [(points[a], points[b], r) for a, b in FIGURE_BONES]
    head = (points["Neck"] + points["Nose"]) / 2 + np.array([0.0, 0.0, 0.03 * height_mm])
    caps.append((head, head, 0.065 * height_mm))
    return caps

"""The keypoint noise behind a predicted or measured body length: one default, one range, one
refusal, shared by `analyze` (the prediction before printing) and `measure` (each length's
uncertainty). Light to import: the commands' parsers read it."""

from __future__ import annotations

import math

KEYPOINT_NOISE_PX = 3.0
"""Keypoint noise per image coordinate (px, at the images' full resolution): OpenPose's keypoints
on a person a few metres away are off by a few pixels (the paper's 2.1 cm mean error at about
4 m on a 54 mm baseline implies noise of this order)."""

MAX_KEYPOINT_NOISE_PX = 100.0
"""Largest keypoint noise accepted (px): beyond it no keypoint is on the right limb."""


def check_keypoint_noise(value: float, flag: str = "--keypoint-noise-px") -> float:
    """`value` if it is a finite number of px in [0, MAX_KEYPOINT_NOISE_PX]; else raises
    ProfileError (one line naming `flag`, exit 2)."""
    from adapter.errors import ProfileError

    if not (math.isfinite(value) and 0 <= value <= MAX_KEYPOINT_NOISE_PX):
        raise ProfileError.single(
            flag, "", f"{value:g}: must be in [0, {MAX_KEYPOINT_NOISE_PX:g}] px"
        )
    return value

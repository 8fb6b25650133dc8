"""Mirror layouts from the paper's parameters, and the paper's idealised rig.

The model takes poses; this is where beta (mirror to phone plane), b_m (camera centre to mirror
centre along the optical axis) and l_m (side) become a pose. Same convention as
`adapter.design.design_mirror` (tests check they agree): the mirror folds the view toward
`fold` (the phone's +y), its normal n = sin(beta) fold - cos(beta) axis points at the camera,
v = cos(beta) fold + sin(beta) axis, u = v x n. Lengths mm, angles degrees.
"""

from __future__ import annotations

import math

import numpy as np

from analysis.rig import CameraPose, MirrorPose, Rig

FOLD = np.array([0.0, 1.0, 0.0])


def folded_mirror2phone(centre_mm, axis, angle_deg, distance_mm, fold=FOLD) -> np.ndarray:
    """4x4 mirror2phone of the mirror in front of a camera at `centre_mm` looking along `axis`.
    Broadcasts: angle_deg and distance_mm may be arrays (...), giving (..., 4, 4)."""
    beta = np.radians(np.asarray(angle_deg, float))[..., None]
    axis = np.asarray(axis, float)
    fold = np.asarray(fold, float)
    n = np.sin(beta) * fold - np.cos(beta) * axis
    v = np.cos(beta) * fold + np.sin(beta) * axis
    u = np.cross(v, n)
    centre = np.asarray(centre_mm, float) + np.asarray(distance_mm, float)[..., None] * axis
    out = np.zeros((*n.shape[:-1], 4, 4))
    out[..., :3, 0], out[..., :3, 1], out[..., :3, 2], out[..., :3, 3] = u, v, n, centre
    out[..., 3, 3] = 1.0
    return out


def folded_mirror(
    camera: CameraPose, angle_deg: float, distance_mm: float, side_mm: float, fold=FOLD
) -> MirrorPose:
    """A square mirror in front of `camera` (see the module docstring)."""
    return MirrorPose(
        f"{camera.name} mirror",
        folded_mirror2phone(camera.centre_mm, camera.axis, angle_deg, distance_mm, fold),
        side_mm,
        side_mm,
    )


def phone_camera(
    name: str,
    centre_mm,
    looks: float,
    hfov_deg: float,
    vfov_deg: float,
    width_px: int = 4000,
    height_px: int = 3000,
    long_side_along_y: bool = True,
) -> CameraPose:
    """A camera on a phone face looking along `looks` * z (+1 front, -1 back); the image width
    along the phone's length (y) if `long_side_along_y`, else along x."""
    axis = np.array([0.0, 0.0, float(np.sign(looks))])
    image_x = np.array([0.0, 1.0, 0.0]) if long_side_along_y else np.array([1.0, 0.0, 0.0])
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = image_x, np.cross(axis, image_x), axis, centre_mm
    return CameraPose(name, m, hfov_deg, vfov_deg, width_px, height_px)


def paper_rig(
    angle_deg: float = 55.0,
    distance_mm: float = 25.0,
    side_mm: float = 30.0,
    baseline_mm: float | None = 50.0,
    thickness_mm: float = 7.3,
    fov_deg: float = 80.0,
    subject_height_m: float = 1.8,
    angle_back_deg: float | None = None,
) -> Rig:
    """The paper's idealised rig: the two cameras one above the other on the phone's normal,
    the same FOV both ways. With `baseline_mm` the phone's thickness is chosen so the virtual
    centres are that far apart (the paper's assumed b); with None it is `thickness_mm`."""
    beta = math.radians(angle_deg)
    beta_b = math.radians(angle_back_deg if angle_back_deg is not None else angle_deg)
    rise = 2 * distance_mm * (math.cos(beta) ** 2 + math.cos(beta_b) ** 2)
    t = thickness_mm if baseline_mm is None else baseline_mm - rise
    front = phone_camera("front", [0.0, -10.0, t / 2], +1, fov_deg, fov_deg)
    back = phone_camera("back", [0.0, -10.0, -t / 2], -1, fov_deg, fov_deg)
    mirrors = (
        folded_mirror(front, angle_deg, distance_mm, side_mm),
        folded_mirror(back, math.degrees(beta_b), distance_mm, side_mm),
    )
    return Rig((front, back), mirrors, subject_height_m)

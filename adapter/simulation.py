"""What the two real cameras will record through the adapter: simulated calibration pairs and a
standing figure, with their ground truth (the `simulate` command's logic).

The rig is given (the designed one, or the one read off the built arms by the command); the
adapter's and the phone's meshes come in as an `overlay_maker` (`analysis.render`). Images are at
`scale` times the profile's image size (the size is `round(width_px * scale)` x
`round(height_px * scale)`, intrinsics from the same FOV), in the sensor's orientation, as the
phone saves them (no flip). Ground truth is in the phone frame and in the back virtual camera's
frame (camera 1 of the calibration; mm), pixels in the raw images.
"""

from __future__ import annotations

import numpy as np

from adapter.calibration.boards import BOARD_MARGIN_SQUARES, BoardSpec, pattern_image
from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.measurement_prediction import subject_pose
from adapter.optics import subject_direction
from analysis.body import BODY_25, figure_capsules, segment_lengths_mm, standing_keypoints
from analysis.measurement_error import placed_keypoints
from analysis.model import evaluate
from analysis.pinhole import Camera, flip_x
from analysis.render import Board, OverlayMaker, Scene, render
from analysis.scenes import board_poses
from analysis.stereo import Intrinsics
from analysis.views import rig_views

PATTERN_PX_PER_MM = 8.0
"""Resolution of the board's pattern image (0.125 mm: far below a pixel's footprint)."""


def _round(a: np.ndarray, nd: int = 6) -> list:
    return np.round(np.asarray(a, float), nd).tolist()


def scaled_cameras(design: ResolvedDesign, rig, scale: float) -> dict[str, dict]:
    """Per camera: image size, real K and pose, and the proper virtual camera at that size."""
    views = {v.name: v for v in rig_views(rig)}
    out = {}
    for cam, mirror in zip(rig.cameras, rig.mirrors, strict=True):
        w, h = max(8, round(cam.width_px * scale)), max(8, round(cam.height_px * scale))
        k = Intrinsics(w, h, cam.hfov_deg).matrix()
        out[cam.name] = {
            "size": (w, h),
            "k": k,
            "real": cam,
            "mirror": mirror,
            "virtual": Camera(k, views[cam.name].virtual2phone, w, h),
        }
    return out


def raw_pixels(cam: dict, points_mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(pixels (N, 2) in the raw image, visible (N,)) of world points seen through the mirror:
    the virtual camera's projection flipped back along x."""
    uv = cam["virtual"].project(points_mm)
    return flip_x(uv, cam["size"][0]), cam["virtual"].in_image(uv)


def _shot(cam: dict, scene: Scene, points_mm: np.ndarray, supersample: int, overlay):
    """One camera's raw image of `scene` and where `points_mm` land in it (pixels, visible)."""
    img, _ = render(
        cam["k"], cam["real"].camera2phone, cam["size"], cam["mirror"], scene,
        supersample=supersample, overlay=overlay,
    )  # fmt: skip
    px, vis = raw_pixels(cam, points_mm)
    return img, px, vis


def simulate(
    design: ResolvedDesign,
    rig,
    board: BoardSpec,
    pairs: int,
    seed: int,
    scale: float,
    supersample: int,
    overlay_maker: OverlayMaker | None = None,
) -> tuple[dict[str, np.ndarray], dict]:
    """({relative image path: RGB image}, ground truth JSON). Raises ValueError if the board
    does not fit in the common view."""
    cams = scaled_cameras(design, rig, scale)
    overlays = {
        n: None
        if overlay_maker is None
        else overlay_maker(n, c["k"], c["real"].camera2phone, c["size"])
        for n, c in cams.items()
    }
    views = rig_views(rig)
    up = design.cameras["front"].axis  # the phone lies flat, its normal up (the paper's rig)
    margin = BOARD_MARGIN_SQUARES * board.square_mm
    pattern = pattern_image(board, PATTERN_PX_PER_MM)
    poses = board_poses(views, board.outline_mm(), pairs, seed) if pairs > 0 else []
    back_v = cams["back"]["virtual"].camera2world
    phone2back = np.linalg.inv(back_v)
    images: dict[str, np.ndarray] = {}
    truth: dict = {
        "profile": design.name,
        "scale": scale,
        "supersample": supersample,
        "seed": seed,
        "board": board.text,
        "image_size_px": {n: list(cams[n]["size"]) for n in CAMERA_NAMES},
        "frames": "board2phone and points in the phone frame (mm); board2back and *_back_mm "
        "in the back virtual camera's frame (camera 1); pixels in the raw images as saved",
        "pairs": {},
    }
    from adapter.calibration.predicted import axes_angle_deg, design_pair, mirror_dihedral_deg

    pair = design_pair(design, rig)
    truth["simulated_pair"] = {
        "R": _round(pair.rotation, 9),
        "T_mm": _round(pair.translation_mm, 4),
        "baseline_mm": round(pair.baseline_mm, 4),
        "virtual_axes_angle_deg": round(axes_angle_deg(pair.rotation), 4),
        "mirror_dihedral_deg": round(mirror_dihedral_deg(design, pair.rotation), 4),
    }
    obj = board.object_points()
    for i, pose in enumerate(poses):
        name = f"pair{i + 1:02d}"
        scene = Scene(up, boards=(Board(pattern, board.extent_mm(), (-margin, -margin), pose),))
        corners = obj @ pose[:3, :3].T + pose[:3, 3]
        entry = {"board2phone": _round(pose), "board2back": _round(phone2back @ pose)}
        for n in CAMERA_NAMES:
            img, px, vis = _shot(cams[n], scene, corners, supersample, overlays[n])
            images[f"pairs/{name}_{n}.png"] = img
            entry[f"corners_{n}_px"] = _round(px, 4)
            entry[f"corners_{n}_visible"] = bool(vis.all())
        truth["pairs"][name] = entry
    d_min = evaluate(rig, subject_direction(design)).d_min_m
    if d_min is not None:
        h_mm = design.targets.subject_height_m * 1000
        pose = subject_pose(design, d_min, rig)
        pts = placed_keypoints(pose, h_mm)
        named = dict(zip(BODY_25, pts, strict=True))
        capsules = figure_capsules(named, h_mm)
        scene = Scene(up, capsules=tuple(capsules))
        fig = {
            "distance_m": round(d_min, 4),
            "height_m": design.targets.subject_height_m,
            "keypoints": list(BODY_25),
            "keypoints_phone_mm": _round(pts, 3),
            "keypoints_back_mm": _round(pts @ phone2back[:3, :3].T + phone2back[:3, 3], 3),
            "segments_cm": {k: round(v / 10, 4) for k, v in segment_lengths_mm(named).items()},
            "model_proportions_cm": {
                k: round(v / 10, 4) for k, v in segment_lengths_mm(standing_keypoints(h_mm)).items()
            },
        }
        for n in CAMERA_NAMES:
            img, px, vis = _shot(cams[n], scene, pts, supersample, overlays[n])
            images[f"figure/figure_{n}.png"] = img
            fig[f"keypoints_{n}_px"] = _round(px, 4)
            fig[f"keypoints_{n}_visible"] = [bool(v) for v in vis]
        truth["figure"] = fig
    return images, truth


def openpose_json(pixels: list, visible: list[bool]) -> dict:
    """An OpenPose BODY_25 file of one person (x, y, confidence; 0 0 0 where not visible)."""
    flat: list[float] = []
    for (x, y), v in zip(pixels, visible, strict=True):
        flat += [round(float(x), 3), round(float(y), 3), 1.0] if v else [0.0, 0.0, 0.0]
    return {"version": 1.3, "people": [{"person_id": [-1], "pose_keypoints_2d": flat}]}


NEAR_MM = 0.5
"""Triangles closer to a lens than this are not drawn (its own rim belongs to the camera)."""


def mesh_overlay_maker(meshes: dict):
    """An `analysis.render.OverlayMaker` over the placed meshes: every triangle projected by the
    real pinhole camera and filled far to near (painter's order), shaded by how squarely it
    faces the camera. Triangles reaching behind the lens are left out."""
    import cv2
    import numpy as np
    import trimesh

    mesh = trimesh.util.concatenate(list(meshes.values()))
    tris = mesh.triangles
    normals = mesh.face_normals

    def make(name, k, camera2world, size):
        w, h = size
        r, c = camera2world[:3, :3], camera2world[:3, 3]
        cam = (tris - c) @ r
        z = cam[..., 2]
        keep = np.all(z > NEAR_MM, axis=1)
        uv = cam[keep, :, :2] / z[keep, :, None] * [k[0, 0], k[1, 1]] + k[:2, 2]
        centre = tris[keep].mean(axis=1) - c
        facing = np.abs(np.einsum("ij,ij->i", normals[keep], centre))
        facing /= np.maximum(np.linalg.norm(centre, axis=1), 1e-9)
        depth = z[keep].mean(axis=1)
        order = np.argsort(-depth)
        shade = np.zeros((h, w), np.uint8)
        mask = np.zeros((h, w), np.uint8)
        shift = 4  # sub-pixel vertices for fillPoly (1/16 px)
        pts = np.rint(uv * (1 << shift)).astype(np.int64)
        inside = np.all(np.abs(pts) < (1 << 28), axis=(1, 2))
        for i in order[inside[order]]:
            val = int(1 + 254 * facing[i])
            cv2.fillPoly(shade, [pts[i].astype(np.int32)], val, lineType=cv2.LINE_8, shift=shift)
            cv2.fillPoly(mask, [pts[i].astype(np.int32)], 1, lineType=cv2.LINE_8, shift=shift)
        return mask.astype(bool), (shade.astype(float) - 1) / 254

    return make

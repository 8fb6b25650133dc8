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
from analysis.render import Board, OverlayMaker, Scene, render, render_over
from analysis.scenes import board_poses
from analysis.stereo import Intrinsics
from analysis.views import rig_views

PATTERN_PX_PER_MM = 8.0
"""Resolution of the board's pattern image (0.125 mm: far below a pixel's footprint)."""

WINDOW_NEAR_MM = 1.0
"""Camera-frame depth at which an object's hull is cut before it is projected for its window."""

WINDOW_PAD_PX = 3
"""Pixels added round the projected bounding box of an object before it is traced (the
anti-aliasing reaches one pixel past an object; the rest is rounding to spare)."""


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


def _clipped(points: np.ndarray, near: float) -> np.ndarray:
    """Camera-frame points (N, 3) of a convex hull cut by the plane z = near: the points in
    front and where every segment between one in front and one behind crosses the plane (a
    superset of the cut hull's corners)."""
    z = points[:, 2]
    front, back = points[z > near], points[z <= near]
    if len(back) == 0 or len(front) == 0:
        return front
    a, b = front[:, None], back[None, :]
    t = (near - a[..., 2:]) / (b[..., 2:] - a[..., 2:])
    return np.vstack([front, (a + t * (b - a)).reshape(-1, 3)])


def object_window(cam: dict, points_mm: np.ndarray, radius_mm: float = 0.0):
    """(x0, y0, x1, y1), half-open pixels of the raw image, holding every place where an object
    can be seen whose shape is the convex hull of `points_mm` (world; each point grown by
    `radius_mm`): through the mirror (the virtual camera's projection, flipped) and directly
    (the real camera's). A hull crossing a camera's image plane is cut there (`WINDOW_NEAR_MM`)
    and its cut edge projects far outside, so the window reaches the image's border that way."""
    w, h = cam["size"]
    real = Camera(cam["k"], cam["real"].camera2phone, w, h)
    lo, hi = np.array([np.inf, np.inf]), np.array([-np.inf, -np.inf])
    for camera, flipped in ((cam["virtual"], True), (real, False)):
        pts = _clipped(camera.to_camera(points_mm), WINDOW_NEAR_MM)
        if len(pts) == 0:
            continue  # wholly behind this camera
        f, c = camera.k[0, 0], camera.k[:2, 2]
        uv = pts[:, :2] / pts[:, 2:] * f + c
        if flipped:
            uv = flip_x(uv, w)
        # twice the sphere's on-axis image radius: off the axis its image is longer
        pad = WINDOW_PAD_PX + 2 * f * radius_mm / pts[:, 2:]
        lo_c, hi_c = (uv - pad).min(axis=0), (uv + pad).max(axis=0)
        if np.any(hi_c < 0) or lo_c[0] > w - 1 or lo_c[1] > h - 1:
            continue  # seen, but not in this image
        lo, hi = np.minimum(lo, lo_c), np.maximum(hi, hi_c)
    if not np.all(np.isfinite(lo)):
        return (0, 0, 0, 0)
    x0, y0 = (int(np.clip(np.floor(v), 0, m)) for v, m in zip(lo, (w, h), strict=True))
    x1, y1 = (int(np.clip(np.ceil(v) + 1, 0, m)) for v, m in zip(hi, (w, h), strict=True))
    return (x0, y0, x1, y1)


def _shot(cam: dict, scene: Scene, background, window, points_mm, supersample: int, overlay):
    """One camera's raw image of `scene` (traced in `window` over `background`, the empty
    room) and where `points_mm` land in it (pixels, visible)."""
    img = render_over(
        background, cam["k"], cam["real"].camera2phone, window, cam["mirror"], scene,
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
    # the empty room once per camera: each scene then traces only where its objects are seen
    rooms = {
        n: render(
            c["k"], c["real"].camera2phone, c["size"], c["mirror"], Scene(up),
            supersample=supersample, overlay=overlays[n],
        )[0]
        for n, c in cams.items()
    }  # fmt: skip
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
        outline = board.outline_mm() @ pose[:3, :3].T + pose[:3, 3]
        entry = {"board2phone": _round(pose), "board2back": _round(phone2back @ pose)}
        for n in CAMERA_NAMES:
            window = object_window(cams[n], outline)
            img, px, vis = _shot(
                cams[n], scene, rooms[n], window, corners, supersample, overlays[n]
            )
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
        ends = np.array([p for a, b, _ in capsules for p in (a, b)], float)
        radius = max(r for _, _, r in capsules)
        for n in CAMERA_NAMES:
            window = object_window(cams[n], ends, radius)
            img, px, vis = _shot(cams[n], scene, rooms[n], window, pts, supersample, overlays[n])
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

"""Calibrate the two virtual cameras from detected board pairs (OpenCV), starting from the
design's predicted pair.

Camera 1 = back, camera 2 = front; pixels are those of the images flipped as the design
predicts (or as the charuco markers show); x2 = R x1 + T with T in mm. Each camera is calibrated
alone (its intrinsics from the design as the first guess, k1 and k2 only: the boards cover a
part of each image, so k3 and tangential terms are not determined), then the pair jointly
(intrinsics refined, extrinsics from the predicted pair). The principal point stays at the image
centre and the pixels square (`PINHOLE_FLAGS`) unless asked otherwise: boards seen through a
mirror cover a corner of each image, and a free principal point then trades against the
virtual axes' directions (0.2 deg on the paper's rig at a fifth of full size).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from adapter.calibration.boards import MIN_CORNERS, Detection
from adapter.errors import ProfileError
from analysis.pinhole import triangulate
from analysis.stereo import StereoPair

MIN_PAIRS = 3
"""Fewest pairs with the board in both views: Zhang's method needs 3 views of a plane for the
intrinsics; the paper used 14."""

TERMINATION = (100, 1e-9)
"""Iterations and epsilon of OpenCV's Levenberg-Marquardt (more than its default 30)."""


@dataclass
class PairDetections:
    """One pair's detections (None where the board was not found) and its name."""

    name: str
    back: Detection | None
    front: Detection | None


@dataclass
class Calibration:
    """The result (see the module docstring for frames and units)."""

    k: dict[str, np.ndarray]
    d: dict[str, np.ndarray]
    sizes: dict[str, tuple[int, int]]
    rotation: np.ndarray
    translation_mm: np.ndarray
    essential: np.ndarray
    fundamental: np.ndarray
    rms_px: float
    single_rms_px: dict[str, float]
    pair_names: list[str]
    per_pair_rms_px: dict[str, dict[str, float]]
    board2back: dict[str, np.ndarray]
    plane_distance_mm: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def baseline_mm(self) -> float:
        return float(np.linalg.norm(self.translation_mm))


def _criteria():
    import cv2

    return (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, *TERMINATION)


def _f32(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float32)


def model_flags(free_principal_point: bool) -> int:
    """OpenCV flags of the camera model: k1, k2 (no k3, no tangential terms), intrinsics from
    the first guess; principal point fixed at the centre and square pixels unless
    `free_principal_point`."""
    import cv2

    flags = cv2.CALIB_USE_INTRINSIC_GUESS | cv2.CALIB_FIX_K3 | cv2.CALIB_ZERO_TANGENT_DIST
    if not free_principal_point:
        flags |= cv2.CALIB_FIX_PRINCIPAL_POINT | cv2.CALIB_FIX_ASPECT_RATIO
    return flags


def calibrate_one(
    dets: list[Detection], size: tuple[int, int], k0: np.ndarray, flags: int
) -> tuple[float, np.ndarray, np.ndarray]:
    """(rms px, K, D) of one camera from its views, K0 the first guess."""
    import cv2

    rms, k, d, _, _ = cv2.calibrateCamera(
        [_f32(x.object_mm) for x in dets],
        [_f32(x.image_px) for x in dets],
        size,
        k0.copy(),
        np.zeros(5),
        flags=flags,
        criteria=_criteria(),
    )
    return float(rms), k, d.ravel()


def _pose(det: Detection, k: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    import cv2

    ok, rvec, tvec = cv2.solvePnP(_f32(det.object_mm), _f32(det.image_px), k, d)
    return cv2.Rodrigues(rvec)[0], tvec.ravel()


def _common(a: Detection, b: Detection) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    ids, ia, ib = np.intersect1d(a.ids, b.ids, return_indices=True)
    return a.object_mm[ia], a.image_px[ia], b.image_px[ib]


def match_order(
    back: Detection, front: Detection, k: dict, d: dict, r0: np.ndarray, t0: np.ndarray
) -> Detection:
    """The front detection with its corners in the order that matches the back one. A
    chessboard's corners come back in either of two orders (its 180 deg symmetry); the one whose
    board pose agrees with the predicted pair (x2 = R0 x1 + T0) is kept. Charuco corners carry
    their ids and come back as they are."""
    if not front.two_orders:
        return front
    obj, px_b, _ = _common(back, front)
    rb, tb = _pose(Detection(px_b, obj, np.arange(len(obj))), k["back"], d["back"])
    expected = (r0 @ (rb @ obj.T + tb[:, None])).T + t0
    best, best_err = front, math.inf
    flipped = Detection(front.image_px[::-1].copy(), front.object_mm, front.ids, True)
    for cand in (front, flipped):
        rf, tf = _pose(cand, k["front"], d["front"])
        err = float(np.mean(np.linalg.norm((rf @ cand.object_mm.T).T + tf - expected, axis=1)))
        if err < best_err:
            best, best_err = cand, err
    return best


def plane_distances(
    obj: np.ndarray,
    px1: np.ndarray,
    px2: np.ndarray,
    cal: Calibration,
    r_board: np.ndarray,
    t_board: np.ndarray,
) -> dict[str, float]:
    """The paper's Table I for one pair: the board corners triangulated from both views
    against the board as calibrated (camera-1 frame): mean |difference| along X, Y, Z and the
    mean distance from the board's plane (mm)."""
    import cv2

    # undistorted pixels, so the triangulation weighs the two cameras' pixels alike
    k1, k2 = cal.k["back"], cal.k["front"]
    n1 = cv2.undistortPoints(_f32(px1).reshape(-1, 1, 2), k1, cal.d["back"], P=k1)
    n2 = cv2.undistortPoints(_f32(px2).reshape(-1, 1, 2), k2, cal.d["front"], P=k2)
    p1 = k1 @ np.hstack([np.eye(3), np.zeros((3, 1))])
    p2 = k2 @ np.hstack([cal.rotation, cal.translation_mm.reshape(3, 1)])
    xyz = triangulate(p1, p2, n1.reshape(-1, 2).astype(float), n2.reshape(-1, 2).astype(float))
    ideal = (r_board @ obj.T).T + t_board
    diff = np.abs(xyz - ideal)
    normal = r_board[:, 2]
    return {
        "X": float(diff[:, 0].mean()),
        "Y": float(diff[:, 1].mean()),
        "Z": float(diff[:, 2].mean()),
        "plane": float(np.mean(np.abs((xyz - t_board) @ normal))),
    }


def calibrate_pairs(
    pairs: list[PairDetections],
    sizes: dict[str, tuple[int, int]],
    predicted: StereoPair,
    *,
    corner_noise_px: float = 0.0,
    seed: int = 0,
    source: str = "IMAGES_DIR",
    free_principal_point: bool = False,
) -> Calibration:
    """Calibrate both cameras and the pair. `predicted` is the design's pair at the images'
    resolution. `corner_noise_px` adds seeded Gaussian noise to every detected corner (the
    validation bench's seam: a stated detector error). Raises ProfileError (exit 2) when fewer
    than `MIN_PAIRS` pairs show the board in both views."""
    import cv2

    rng = np.random.default_rng(seed)

    def noisy(det: Detection | None) -> Detection | None:
        if det is None or corner_noise_px <= 0:
            return det
        return Detection(
            det.image_px + rng.normal(0.0, corner_noise_px, det.image_px.shape),
            det.object_mm,
            det.ids,
        )

    pairs = [PairDetections(p.name, noisy(p.back), noisy(p.front)) for p in pairs]
    both = [p for p in pairs if p.back is not None and p.front is not None]
    if len(both) < MIN_PAIRS:
        raise ProfileError.single(
            source,
            "",
            f"the board is found in both views of {len(both)} pair(s); calibration needs at "
            f"least {MIN_PAIRS} (the paper used 14)",
        )
    try:
        return _calibrate(pairs, both, sizes, predicted, free_principal_point)
    except cv2.error as exc:  # degenerate views (all boards alike, too few corners)
        reason = str(exc).strip().splitlines()[-1][:160]
        raise ProfileError.single(
            source,
            "",
            f"OpenCV could not calibrate from these pairs ({reason}); take more "
            "pairs with the board tilted in different directions",
        ) from None


def _calibrate(pairs, both, sizes, predicted, free_principal_point) -> Calibration:
    """Each camera alone, then the pair (see `calibrate_pairs`)."""
    import cv2

    k0 = {"back": predicted.camera1.matrix(), "front": predicted.camera2.matrix()}
    k, d, single = {}, {}, {}
    for n in ("back", "front"):
        dets = [getattr(p, n) for p in pairs if getattr(p, n) is not None]
        single[n], k[n], d[n] = calibrate_one(
            dets, sizes[n], k0[n], model_flags(free_principal_point)
        )
    r0, t0 = predicted.rotation, predicted.translation_mm
    obj, img1, img2 = [], [], []
    for p in both:
        front = match_order(p.back, p.front, k, d, r0, t0)
        o, a, b = _common(p.back, front)
        if len(o) < MIN_CORNERS:
            continue
        obj.append(_f32(o))
        img1.append(_f32(a))
        img2.append(_f32(b))
    flags = model_flags(free_principal_point) | cv2.CALIB_USE_EXTRINSIC_GUESS
    rms, k1, d1, k2, d2, r, t, e, f, rvecs, tvecs, per_view = cv2.stereoCalibrateExtended(
        obj,
        img1,
        img2,
        k["back"].copy(),
        d["back"].copy(),
        k["front"].copy(),
        d["front"].copy(),
        sizes["back"],
        r0.copy(),
        t0.reshape(3, 1).copy(),
        flags=flags,
        criteria=_criteria(),
    )
    names = [p.name for p in both]
    cal = Calibration(
        {"back": k1, "front": k2},
        {"back": d1.ravel(), "front": d2.ravel()},
        dict(sizes),
        r,
        t.ravel(),
        e,
        f,
        float(rms),
        single,
        names,
        {
            n: {"back": float(v[0]), "front": float(v[1]), "pair": float(np.mean(v))}
            for n, v in zip(names, np.asarray(per_view).reshape(-1, 2), strict=True)
        },
        {},
    )
    for n, o, a, b, rv, tv in zip(names, obj, img1, img2, rvecs, tvecs, strict=True):
        rb = cv2.Rodrigues(np.asarray(rv))[0]
        tb = np.asarray(tv, float).ravel()
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = rb, tb
        cal.board2back[n] = pose
        cal.plane_distance_mm[n] = plane_distances(o.astype(float), a, b, cal, rb, tb)
    return cal

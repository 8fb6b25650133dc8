"""`calibrate` end to end: load the pairs, flip, detect, calibrate, compare with the design and
write the outputs (all checks first: bad input writes nothing)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from adapter.calibration.boards import BoardSpec, detect, markers_found
from adapter.calibration.files import (
    JSON_NAME,
    PICTURE_NAME,
    YAML_NAME,
    write_picture,
    write_yaml,
)
from adapter.calibration.images import find_pairs, flip, load_image
from adapter.calibration.predicted import axes_angle_deg, design_pair, mirror_dihedral_deg
from adapter.calibration.solve import Calibration, PairDetections, calibrate_pairs
from adapter.commands.common import write_json
from adapter.design import CAMERA_NAMES, ResolvedDesign, resolve
from adapter.errors import ProfileError
from adapter.outputs import staged_dir
from analysis.stereo import Intrinsics, StereoPair

SIZE_TOLERANCE_PX = 2.0
"""An image may differ from the profile's size scaled to its width by this much in height
(rounding of a downscaled copy)."""

SENSITIVITY_STEP = 0.5
"""Step (deg for beta, mm for b_m) of the finite differences that turn the measured rotation
and baseline into equal-mirror estimates of beta and b_m."""


def scaled_pair(design: ResolvedDesign, sizes: dict[str, tuple[int, int]], source: str):
    """The design's predicted pair at the images' sizes. Raises ProfileError for images that
    are not the profile's size or a scaled copy of it."""
    pred = design_pair(design)
    intr = {}
    for n in CAMERA_NAMES:
        c = design.cameras[n]
        w, h = sizes[n]
        if abs(h - w * c.height_px / c.width_px) > SIZE_TOLERANCE_PX:
            raise ProfileError.single(
                source,
                "",
                f"the {n} images are {w}x{h} px, not the profile's {c.width_px}x{c.height_px} "
                "(or a scaled copy): wrong phone, or a rotated or cropped image?",
            )
        intr[n] = Intrinsics(w, h, c.hfov_deg)
    pair = StereoPair(intr["back"], intr["front"], pred.rotation, pred.translation_mm, 0)
    return pred, pair


def _flips(board: BoardSpec, images: dict, predicted_axis: int) -> tuple[dict, dict]:
    """Per camera the flip to apply (image axis, or -1 for none) and what was decided: the
    design's flip, unless charuco markers decode only the other way round (an app that
    already mirrors its images)."""
    flips, notes = {}, {}
    for n in CAMERA_NAMES:
        flips[n], notes[n] = predicted_axis, "as the design predicts (one mirror)"
        if board.kind != "charuco":
            continue
        flipped = sum(markers_found(board, flip(im.gray, predicted_axis)) for im in images[n])
        raw = sum(markers_found(board, im.gray) for im in images[n])
        if raw > flipped:
            flips[n] = -1
            notes[n] = (
                f"not flipped: the markers decode only unflipped ({raw} against {flipped}), "
                "so the images were already mirrored (a camera app that mirrors them?)"
            )
    return flips, notes


def _as_flipped(gray: np.ndarray, axis: int) -> np.ndarray:
    return gray if axis < 0 else flip(gray, axis)


def mirror_estimates(loaded_factory, design: ResolvedDesign, cal: Calibration) -> dict:
    """Measured against predicted, and equal-mirror estimates of beta and b_m from finite
    differences of the design (`loaded_factory(overrides)` loads the profile with overrides)."""

    def numbers(d: ResolvedDesign) -> tuple[float, float]:
        p = design_pair(d)
        return mirror_dihedral_deg(d, p.rotation), p.baseline_mm

    beta, bm = design.mirror_angle_deg, design.mirror_distance_mm
    d0, b0 = numbers(design)
    d_beta, b_beta = numbers(
        resolve(loaded_factory([f"design.mirror.angle_deg={beta + SENSITIVITY_STEP}"]))
    )
    _, b_bm = numbers(
        resolve(loaded_factory([f"design.mirror.distance_mm={bm + SENSITIVITY_STEP}"]))
    )
    jac = np.array([[(d_beta - d0), 0.0], [(b_beta - b0), (b_bm - b0)]], float) / SENSITIVITY_STEP
    measured = np.array([mirror_dihedral_deg(design, cal.rotation), cal.baseline_mm])
    try:
        step = np.linalg.solve(jac, measured - np.array([d0, b0]))
        est = {
            "angle_deg": round(beta + float(step[0]), 3),
            "distance_mm": round(bm + float(step[1]), 3),
        }
    except np.linalg.LinAlgError:
        est = None
    pred = design_pair(design)
    return {
        "baseline_mm": {"measured": round(cal.baseline_mm, 3), "design": round(b0, 3)},
        "virtual_axes_angle_deg": {
            "measured": round(axes_angle_deg(cal.rotation), 4),
            "design": round(axes_angle_deg(pred.rotation), 4),
        },
        "mirror_dihedral_deg": {"measured": round(measured[0], 4), "design": round(d0, 4)},
        "equal_mirrors_estimate": est,
        "design_mirrors": {"angle_deg": beta, "distance_mm": bm},
        "cannot_separate": (
            "the relative rotation depends only on the mirrors' orientations: it fixes the "
            "dihedral angle between the two mirror planes, not each mirror's beta (only "
            "their sum); b_m moves only the virtual centres, and the baseline fixes one "
            "combination of both mirrors' b_m (and beta), not each. The estimate assumes both "
            "mirrors moved alike: measure one mirror's seat to split them"
        ),
    }


def run_calibration(
    loaded,
    loaded_factory,
    images_dir: Path,
    board: BoardSpec,
    target: Path,
    *,
    corner_noise_px: float = 0.0,
    seed: int = 0,
    free_principal_point: bool = False,
) -> dict:
    """Calibrate from `images_dir` and write the outputs to `target` (replaced whole). Returns
    calibration.json's content. Raises ProfileError (exit 2, nothing written) for bad input."""
    design = resolve(loaded)
    source = str(images_dir)
    found = find_pairs(images_dir)
    images = {n: [] for n in CAMERA_NAMES}
    loaded_imgs = {}
    for name, sides in found.items():
        loaded_imgs[name] = {n: load_image(sides[n]) for n in CAMERA_NAMES}
        for n in CAMERA_NAMES:
            images[n].append(loaded_imgs[name][n])
    sizes = {}
    for n in CAMERA_NAMES:
        first = images[n][0]
        for im in images[n]:
            if im.size != first.size:
                raise ProfileError.single(
                    str(im.path), "", f"{im.size[0]}x{im.size[1]} px, but {first.path.name} is "
                    f"{first.size[0]}x{first.size[1]}: one camera, one image size"
                )  # fmt: skip
        sizes[n] = first.size
    pred_full, pred = scaled_pair(design, sizes, source)
    flips, flip_notes = _flips(board, images, pred_full.flip_axis)
    pairs, skipped = [], {}
    for name, ims in loaded_imgs.items():
        dets = {n: detect(board, _as_flipped(ims[n].gray, flips[n])) for n in CAMERA_NAMES}
        missing = [n for n in CAMERA_NAMES if dets[n] is None]
        if missing:
            skipped[name] = f"no board found in the {' and '.join(missing)} view"
        pairs.append(PairDetections(name, dets["back"], dets["front"]))
    cal = calibrate_pairs(
        pairs,
        sizes,
        pred,
        corner_noise_px=corner_noise_px,
        seed=seed,
        source=source,
        free_principal_point=free_principal_point,
    )
    if not math.isfinite(cal.rms_px):
        raise ProfileError.single(source, "", "the calibration did not converge")
    planes = cal.plane_distance_mm
    result = {
        "profile": loaded.name,
        "profile_sha256": loaded.digest(),
        "board": board.text,
        "camera1": "back",
        "camera2": "front",
        "image_size_px": {n: list(sizes[n]) for n in CAMERA_NAMES},
        "flips": {
            n: {"axis": "x" if flips[n] == 0 else "none", "why": flip_notes[n]}
            for n in CAMERA_NAMES
        },  # fmt: skip
        "exif_orientation": {
            f"{name}_{n}": ims[n].orientation_applied
            for name, ims in loaded_imgs.items()
            for n in CAMERA_NAMES
        },
        "pairs_used": cal.pair_names,
        "pairs_skipped": skipped,
        "corner_noise_px_added": corner_noise_px,
        "principal_point": "free" if free_principal_point else "fixed at the image centre",
        "rms_px": round(cal.rms_px, 4),
        "single_camera_rms_px": {n: round(v, 4) for n, v in cal.single_rms_px.items()},
        "per_pair_rms_px": {
            p: {k: round(v, 4) for k, v in e.items()} for p, e in cal.per_pair_rms_px.items()
        },
        "baseline_mm": round(cal.baseline_mm, 3),
        "virtual_axes_angle_deg": round(axes_angle_deg(cal.rotation), 4),
        "K1": np.round(cal.k["back"], 4).tolist(),
        "K2": np.round(cal.k["front"], 4).tolist(),
        "D1": np.round(cal.d["back"], 6).tolist(),
        "D2": np.round(cal.d["front"], 6).tolist(),
        "R": np.round(cal.rotation, 9).tolist(),
        "T_mm": np.round(cal.translation_mm, 4).tolist(),
        "plane_distance_mm": {p: {k: round(v, 3) for k, v in e.items()} for p, e in planes.items()},
        "plane_distance_mean_mm": {
            k: round(float(np.mean([e[k] for e in planes.values()])), 3)
            for k in ("X", "Y", "Z", "plane")
        },
        "vs_design": mirror_estimates(loaded_factory, design, cal),
        "paper": {
            "rms_px": 1.23,
            "plane_distance_mean_mm": {"X": 3.49, "Y": 3.51, "Z": 3.79},
            "baseline_mm": 54.0,
            "pairs": 14,
        },  # fmt: skip
    }
    with staged_dir(target) as stage:
        write_yaml(stage / YAML_NAME, cal, flips, loaded.name, loaded.digest())
        write_json(stage / JSON_NAME, result)
        write_picture(stage / PICTURE_NAME, cal)
    return result

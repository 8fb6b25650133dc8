"""`calibrate`'s outputs and `measure`'s input: stereo_calibration.yml (OpenCV FileStorage),
calibration.json and the reprojection-error picture; reading a calibration back, checked
against the profile it is used with.

The YAML holds K1, D1, K2, D2, R, T (mm), E, F, image_width_i / image_height_i, flip_axis_i
(0: mirror each image left-right before using these numbers, -1: no flip), profile_name and
profile_sha256. Camera 1 = back, camera 2 = front; x2 = R x1 + T.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from adapter.calibration.solve import Calibration
from adapter.errors import ProfileError

YAML_NAME = "stereo_calibration.yml"
JSON_NAME = "calibration.json"
PICTURE_NAME = "reprojection_errors.png"
CAMERA_ORDER = ("back", "front")
"""Camera 1 and camera 2, as the paper."""


def write_yaml(path: Path, cal: Calibration, flips: dict[str, int], name: str, sha: str) -> None:
    """The calibration as OpenCV FileStorage YAML."""
    import cv2

    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    try:
        fs.write("profile_name", name)
        fs.write("profile_sha256", sha)
        for i, n in enumerate(CAMERA_ORDER, start=1):
            fs.write(f"camera_{i}", n)
            fs.write(f"image_width_{i}", int(cal.sizes[n][0]))
            fs.write(f"image_height_{i}", int(cal.sizes[n][1]))
            fs.write(f"flip_axis_{i}", int(flips[n]))
            fs.write(f"K{i}", np.asarray(cal.k[n], float))
            fs.write(f"D{i}", np.asarray(cal.d[n], float).reshape(1, -1))
        fs.write("R", np.asarray(cal.rotation, float))
        fs.write("T", np.asarray(cal.translation_mm, float).reshape(3, 1))
        fs.write("E", np.asarray(cal.essential, float))
        fs.write("F", np.asarray(cal.fundamental, float))
        fs.write("rms_px", float(cal.rms_px))
    finally:
        fs.release()


def write_picture(path: Path, cal: Calibration) -> None:
    """Mean reprojection error per pair and camera (the paper's figure), PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = cal.pair_names
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(max(5.0, 0.5 * len(names) + 2), 3.2), dpi=100)
    for off, n, label in ((-0.2, "back", "camera 1 (back)"), (0.2, "front", "camera 2 (front)")):
        ax.bar(x + off, [cal.per_pair_rms_px[p][n] for p in names], 0.4, label=label)
    ax.axhline(cal.rms_px, color="k", lw=1, ls="--", label=f"overall {cal.rms_px:.3f} px")
    ax.set_xticks(x, names, rotation=60, fontsize=7)
    ax.set_ylabel("mean reprojection error (px)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


@dataclass(frozen=True)
class StoredCalibration:
    """A calibration read back (see the module docstring)."""

    k: dict[str, np.ndarray]
    d: dict[str, np.ndarray]
    sizes: dict[str, tuple[int, int]]
    flips: dict[str, int]
    rotation: np.ndarray
    translation_mm: np.ndarray
    profile_name: str
    profile_sha256: str


def read_calibration(path: Path, profile_name: str, profile_sha: str) -> StoredCalibration:
    """Read stereo_calibration.yml. Raises ProfileError (exit 2) for a file that is missing,
    not a calibration, or of another profile (its name and digest are stored in it)."""
    import cv2

    if not path.is_file():
        raise ProfileError.single(str(path), "", "no such calibration file")
    try:
        fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    except cv2.error:
        raise ProfileError.single(str(path), "", "not an OpenCV FileStorage file") from None
    try:
        if not fs.isOpened():
            raise ProfileError.single(str(path), "", "not an OpenCV FileStorage file")

        def mat(key: str) -> np.ndarray:
            m = fs.getNode(key).mat()
            if m is None:
                raise ProfileError.single(str(path), key, "missing: not a stereo_calibration.yml")
            return np.asarray(m, float)

        def num(key: str) -> float:
            node = fs.getNode(key)
            if node.empty():
                raise ProfileError.single(str(path), key, "missing: not a stereo_calibration.yml")
            return node.real()

        name = fs.getNode("profile_name").string()
        sha = fs.getNode("profile_sha256").string()
        if sha != profile_sha:
            raise ProfileError.single(
                str(path),
                "profile_sha256",
                f"this calibration is of profile {name!r} ({sha[:12] or 'no digest'}), not of "
                f"{profile_name!r} ({profile_sha[:12]}): calibrate this adapter first",
            )
        k, d, sizes, flips = {}, {}, {}, {}
        for i, n in enumerate(CAMERA_ORDER, start=1):
            k[n], d[n] = mat(f"K{i}"), mat(f"D{i}").ravel()
            sizes[n] = (int(num(f"image_width_{i}")), int(num(f"image_height_{i}")))
            flips[n] = int(num(f"flip_axis_{i}"))
        return StoredCalibration(k, d, sizes, flips, mat("R"), mat("T").ravel(), name, sha)
    finally:
        fs.release()

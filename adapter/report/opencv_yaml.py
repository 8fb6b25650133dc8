"""Write a predicted stereo pair as an OpenCV FileStorage YAML file (readable with
`cv2.FileStorage(path, cv2.FILE_STORAGE_READ)`), so users can compare it with their own
calibration. Distortion is predicted as zero (a pinhole model); sizes are full resolution."""

from __future__ import annotations

import numpy as np

from analysis.stereo import StereoPair


def _matrix(name: str, m: np.ndarray) -> list[str]:
    m = np.atleast_2d(np.asarray(m, dtype=float))
    data = ", ".join(f"{x:.10g}" for x in m.ravel())
    return [
        f"{name}: !!opencv-matrix",
        f"   rows: {m.shape[0]}",
        f"   cols: {m.shape[1]}",
        "   dt: d",
        f"   data: [ {data} ]",
    ]


def stereo_yaml(pair: StereoPair, comment_lines: list[str]) -> str:
    """The file's text. `comment_lines` go into the header (what the numbers assume)."""
    lines = ["%YAML:1.0", "---"]
    lines += [f"# {c}" for c in comment_lines]
    for i, cam in ((1, pair.camera1), (2, pair.camera2)):
        lines += [f"image_width_{i}: {cam.width_px}", f"image_height_{i}: {cam.height_px}"]
        lines += _matrix(f"K{i}", cam.matrix())
        lines += _matrix(f"D{i}", np.zeros((1, 5)))
    lines += _matrix("R", pair.rotation)
    lines += _matrix("T", pair.translation_mm.reshape(3, 1))
    lines += [f"flip_image_axis: {pair.flip_axis}", f"baseline_mm: {pair.baseline_mm:.6f}"]
    return "\n".join(lines) + "\n"

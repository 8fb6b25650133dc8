"""The `analyze` numbers: the paper's closed forms for a resolved design, with the inputs they
assume, and the geometric baseline between the two virtual cameras.

No CAD here. The closed forms are evaluated per camera with that camera's FOV in the figure
plane, and with the baseline the mirrors actually give (not the paper's assumed 50 mm).
"""

from __future__ import annotations

import numpy as np

from adapter.design import CAMERA_NAMES, ResolvedDesign
from analysis import paper
from analysis.reflection import reflect_points


def virtual_centres_mm(design: ResolvedDesign) -> dict[str, np.ndarray]:
    """Each camera's centre reflected across its designed mirror plane (phone frame, mm)."""
    return {n: reflect_points(design.cameras[n].centre_mm, design.mirrors[n].centre_mm,
                              design.mirrors[n].normal) for n in CAMERA_NAMES}


def closed_form_analysis(design: ResolvedDesign) -> dict:
    """The paper's closed forms for this design, as a JSON-ready dict."""
    centres = virtual_centres_mm(design)
    baseline = float(np.linalg.norm(centres["front"] - centres["back"]))
    mirror = design.mirrors["front"]
    per_camera = {}
    for name in CAMERA_NAMES:
        cam = design.cameras[name]
        result = paper.evaluate(mirror.side_mm, design.mirror_angle_deg,
                                design.mirror_distance_mm, baseline, cam.figure_plane_fov_deg,
                                design.targets.subject_height_m)
        per_camera[name] = {"real_fov_deg": cam.figure_plane_fov_deg, **result.as_dict()}
    return {
        "inputs": {
            "mirror_side_mm": mirror.side_mm,
            "mirror_angle_deg": design.mirror_angle_deg,
            "mirror_distance_mm": design.mirror_distance_mm,
            "subject_height_m": design.targets.subject_height_m,
        },
        "baseline_mm": baseline,
        "virtual_centres_mm": {n: [float(x) for x in c] for n, c in centres.items()},
        "closed_form": per_camera,
        "assumptions": [
            "2D, in the plane of the phone's length and normal",
            "the whole mirror lies inside the real camera's FOV",
            "the inner rays bound the common view (true for beta above about 50 deg)",
            "baseline: the distance between the reflected camera centres of this design",
        ],
    }


def _fmt(x: float, digits: int = 3) -> str:
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def format_table(name: str, result: dict) -> str:
    """A readable text table of `closed_form_analysis`."""
    rows = [
        ("real FOV in the figure plane", "deg", "real_fov_deg", 2),
        ("alpha_L", "deg", "alpha_l_deg", 3),
        ("alpha_R", "deg", "alpha_r_deg", 3),
        ("alpha_virtual", "deg", "alpha_virtual_deg", 3),
        ("single-camera FOV kept", "%", "single_fov_pct", 2),
        ("alpha_in", "deg", "alpha_in_deg", 3),
        ("d_min", "m", "d_min_m", 4),
        ("h_FOV at d_min", "m", "h_fov_m", 3),
        ("common FOV", "%", "common_fov_pct", 2),
    ]
    inp = result["inputs"]
    lines = [
        f"{name}: mirror {inp['mirror_side_mm']:g} mm at beta {inp['mirror_angle_deg']:g} deg, "
        f"b_m {inp['mirror_distance_mm']:g} mm; subject {inp['subject_height_m']:g} m",
        f"baseline between the virtual cameras: {result['baseline_mm']:.2f} mm",
        "",
        f"{'paper closed form':32s} {'unit':>4s} {'front':>10s} {'back':>10s}",
    ]
    cf = result["closed_form"]
    for label, unit, key, digits in rows:
        lines.append(f"{label:32s} {unit:>4s} {_fmt(cf['front'][key], digits):>10s} "
                     f"{_fmt(cf['back'][key], digits):>10s}")
    return "\n".join(lines)

"""The `analyze` numbers: the paper's closed forms for a resolved design, with the inputs they
assume, and the geometric baseline between the two virtual cameras.

No CAD here. The closed forms are evaluated per camera with that camera's FOV in the figure
plane, and with the baseline the mirrors actually give (not the paper's assumed 50 mm).
"""

from __future__ import annotations

import numpy as np

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.optics import PHONE_NORMAL, design_rig, subject_direction
from analysis import model, paper
from analysis.reflection import reflect_points


def virtual_centres_mm(design: ResolvedDesign) -> dict[str, np.ndarray]:
    """Each camera's centre reflected across its designed mirror plane (phone frame, mm)."""
    return {
        n: reflect_points(
            design.cameras[n].centre_mm, design.mirrors[n].centre_mm, design.mirrors[n].normal
        )
        for n in CAMERA_NAMES
    }


def closed_form_analysis(design: ResolvedDesign) -> dict:
    """The paper's closed forms for this design, as a JSON-ready dict."""
    centres = virtual_centres_mm(design)
    baseline = float(np.linalg.norm(centres["front"] - centres["back"]))
    mirror = design.mirror_stock
    per_camera = {}
    for name in CAMERA_NAMES:
        cam = design.cameras[name]
        result = paper.evaluate(
            mirror.side_mm,
            design.mirror_angle_deg,
            design.mirror_distance_mm,
            baseline,
            cam.figure_plane_fov_deg,
            design.targets.subject_height_m,
        )
        # The closed forms give NaN where they have no answer; JSON gets null instead.
        values = {k: (v if np.isfinite(v) else None) for k, v in result.as_dict().items()}
        per_camera[name] = {"real_fov_deg": cam.figure_plane_fov_deg, **values}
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


OTHER_SUBJECT_ALONG = {"phone_normal": "baseline", "baseline": "phone_normal"}


def model_analysis(design: ResolvedDesign) -> dict:
    """The 3D model's numbers for this design (JSON-ready), with the subject along the
    profile's `targets.subject_along`, plus d_min with the subject along the other direction
    (they differ when the cameras sit at different places across the phone)."""
    from adapter.design_search import design_aperture
    from analysis.layout_search import sensitivity

    rig = design_rig(design)
    direction = subject_direction(design)
    result = model.evaluate(rig, direction)
    other_name = OTHER_SUBJECT_ALONG[design.targets.subject_along]
    other = model.evaluate(rig, PHONE_NORMAL if direction is None else None)
    sens = sensitivity(
        rig.cameras,
        rig.subject_height_m,
        design.mirror_angle_deg,
        design.mirror_distance_mm,
        design.mirror_stock.side_mm,
        occluders=rig.occluders,
        subject_direction=direction,
        aperture=design_aperture(design),  # the same clear apertures as `result`
    )
    return {
        **result.as_dict(),
        "sensitivity": sens,
        "subject_along": design.targets.subject_along,
        "subject_along_other": {
            "along": other_name,
            "d_min_m": other.d_min_m,
            "d_min_bound": other.d_min_bound,
            "d_min_detail": other.d_min_detail,
            "d_min_reason": other.d_min_reason,
        },
    }


def _fmt(x: float, digits: int = 3) -> str:
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def _two_camera_rows(title: str, rows, per_camera: dict) -> list[str]:
    """A title line and one line per (label, unit, key, digits) with the front and back values."""
    lines = [f"{title:32s} {'unit':>4s} {'front':>10s} {'back':>10s}"]
    for label, unit, key, digits in rows:
        lines.append(
            f"{label:32s} {unit:>4s} {_fmt(per_camera['front'][key], digits):>10s} "
            f"{_fmt(per_camera['back'][key], digits):>10s}"
        )
    return lines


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
        *_two_camera_rows("paper closed form", rows, result["closed_form"]),
    ]
    if "model" in result:
        lines += ["", *format_model(result["model"])]
    return "\n".join(lines)


def format_model(m: dict) -> list[str]:
    """The 3D model's section of the `analyze` table."""
    v = {x["name"]: x for x in m["views"]}
    rows = [
        ("real FOV in the figure plane", "deg", "real_figure_plane_fov_deg", 2),
        ("alpha_virtual", "deg", "alpha_virtual_deg", 3),
        ("inner ray (toward the other)", "deg", "inner_ray_deg", 3),
        ("outer ray (away)", "deg", "outer_ray_deg", 3),
        ("extent across the figure plane", "deg", "across_deg", 2),
        ("real image filled by the mirror", "%", "image_fill_pct", 1),
    ]
    lines = _two_camera_rows("3D model", rows, v)
    for name in ("front", "back"):
        if v[name]["inner_set_by"]:
            lines.append(
                f"  {name}: inner ray set by {v[name]['inner_set_by']}, outer by "
                f"{v[name]['outer_set_by']}"
            )
    lines.append(
        f"baseline {m['baseline_mm']:.2f} mm, angle between the virtual axes "
        f"{m['axis_angle_deg']:.2f} deg; images are mirror-flipped (flip image x)"
    )
    if m["d_min_m"] is None:
        lines.append(f"d_min: never ({m['d_min_reason']})")
    else:
        dz = m["dz_per_px_mm"]
        lines += [
            f"d_min {m['d_min_m']:.4f} m (subject centred, along {m['subject_along']}), set by "
            f"the {m['d_min_bound']}: "
            f"{m['d_min_detail']}",
            f"d_min placed freely {_fmt(m['d_min_free_m'], 4)} m; common FOV at d_min "
            f"{_fmt(m['common_fov_pct'], 2)} % (paper's metric, smaller camera)",
            f"depth per pixel of disparity (f {m['focal_px']:.0f} px): {_fmt(dz['1m'], 1)} mm "
            f"at 1 m, {_fmt(dz['2m'], 1)} mm at 2 m, {_fmt(dz['d_min'], 1)} mm at d_min: "
            f"{_fmt(m['segment_40cm_error_pct'], 1)} % of a 40 cm body segment",
        ]
    for key, unit, what in (("angle", "deg", "deg of beta"), ("distance", "mm", "mm of b_m")):
        x = m["sensitivity"][key]
        lines.append(
            f"per {what} (printing error): d_min {_fmt(x[f'd_min_m_at_minus_1{unit}'])}"
            f" / {_fmt(x[f'd_min_m_at_plus_1{unit}'])} m at -1 / +1 {unit}, baseline "
            f"{x[f'baseline_mm_per_{unit}']:+.2f} mm per {unit}"
        )
    n = m["subject_along_other"]
    words = {"phone_normal": "the phone's normal", "baseline": "the baseline"}
    lines.append(
        f"subject along {words[n['along']]} instead of {words[m['subject_along']]}: "
        "d_min "
        + (
            f"{n['d_min_m']:.4f} m ({n['d_min_bound']})"
            if n["d_min_m"] is not None
            else f"never ({n['d_min_reason']})"
        )
    )
    return lines

"""The `analyze` pictures for a resolved design: out/<name>/ray_diagram.* and dmin_vs_beta.*."""

from __future__ import annotations

from pathlib import Path

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.optics import camera_pose, design_rig, subject_direction


def write_pictures(
    design: ResolvedDesign,
    folder: Path,
    rig=None,
    result=None,
    *,
    with_optimum: bool = True,
    formats: tuple[str, ...] = ("svg", "png"),
) -> list[Path]:
    """Write the ray diagram and the d_min-against-beta plot; returns the files written.
    `rig` and `result` default to the design's own (the gate passes the rig as built).
    `with_optimum` runs the optimizer's search to draw its layout as a second curve (about
    1 s); the build's report leaves it out (the design's own curve is what it shows).
    `formats`: the files written per picture."""
    from analysis import model, plots

    rig = rig if rig is not None else design_rig(design)
    result = result if result is not None else model.evaluate(rig, subject_direction(design))
    m = design.mirrors["front"]
    # The body cut at the cameras' mean x: the whole width would smear across the side view.
    x = float(sum(design.cameras[n].centre_mm[0] for n in CAMERA_NAMES) / 2)
    box = (
        (x, -design.body_height_mm, -design.body_thickness_mm / 2),
        (x, 0.0, design.body_thickness_mm / 2),
    )
    title = (
        f"{design.phone_name}: beta {design.mirror_angle_deg:g} deg, "
        f"b_m {design.mirror_distance_mm:g} mm, l_m {m.side_mm:g} mm"
    )
    paths = plots.ray_diagram(rig, result, folder / "ray_diagram", title, box, formats)
    optimum = _optimum(design, rig) if with_optimum else None
    paths += plots.dmin_vs_beta(
        rig,
        design.mirror_angle_deg,
        design.mirror_distance_mm,
        m.side_mm,
        folder / "dmin_vs_beta",
        title,
        optimum,
        subject_direction=subject_direction(design),
        formats=formats,
    )
    return paths


def _optimum(design: ResolvedDesign, rig) -> tuple[float, float, float] | None:
    """The optimizer's best (beta, b_m, l_m) at the design's mirror size, or None."""
    from adapter.design_search import buildable_mask
    from analysis import layout_search

    m = design.mirrors["front"]
    t = design.targets
    cams = tuple(camera_pose(design.cameras[n]) for n in CAMERA_NAMES)
    best = layout_search.search(
        cams,
        t.subject_height_m,
        [m.side_mm],
        min_baseline_mm=t.min_baseline_mm,
        min_common_fov_pct=t.min_common_fov_pct,
        mask=buildable_mask(design),
        occluders=rig.occluders,
        subject_direction=subject_direction(design),
    )
    return (best[0].angle_deg, best[0].distance_mm, best[0].side_mm) if best else None

"""The `analyze` pictures for a resolved design: out/<name>/ray_diagram.* and dmin_vs_beta.*."""

from __future__ import annotations

from pathlib import Path

from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.optics import design_rig, subject_direction


def write_pictures(
    design: ResolvedDesign,
    folder: Path,
    rig=None,
    result=None,
    optimum=None,
    *,
    formats: tuple[str, ...] = ("svg", "png"),
) -> list[Path]:
    """Write the ray diagram and the d_min-against-beta plot; returns the files written.
    `rig` and `result` default to the design's own (the gate passes the rig as built);
    `optimum` (beta, b_m, l_m), e.g. `optimize`'s #1, adds its curve to the plot (the build's
    report leaves it out: the design's own curve is what it shows). `formats`: the files
    written per picture."""
    from analysis import model, plots

    rig = rig if rig is not None else design_rig(design)
    result = result if result is not None else model.evaluate(rig, subject_direction(design))
    m = design.mirror_stock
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

"""The report's "What each camera will see": the raw images of the two real cameras through the
built adapter (mirror-reversed, sensor orientation, as the phone saves them), a standing figure
at d_min in the room, ray-traced by `adapter.simulation` at a small size. Self-contained:
`camera_view_figures` makes the figure, `camera_views_section` the section."""

from __future__ import annotations

import io

import numpy as np

from adapter.report.document import Figure, Paragraph, Section

CAMERA_VIEW_SCALE = 0.06
"""Image size of the report's camera views, as a fraction of each camera's (240 x 180 px for a
4000 x 3000 camera): enough to see the mirror, the adapter and the figure, under a second."""

FIGURE_NAME = "camera_views"


def camera_view_figures(design, built, rig) -> dict[str, Figure]:
    """{"camera_views": one PNG with the back and front images side by side}, or {} when the
    design has no d_min or no stereo frame (no figure to place)."""
    from PIL import Image

    from adapter.calibration.boards import parse_board
    from adapter.simulation import mesh_overlay_maker, simulate

    maker = mesh_overlay_maker(built.placed_meshes(0.0))
    try:
        images, truth = simulate(  # no board pairs: only the figure
            design, rig, parse_board("chessboard:4x3:20"), 0, 0, CAMERA_VIEW_SCALE, 2, maker
        )
    except ValueError:  # no stereo frame to place the figure in: a failing design's report
        return {}
    if "figure" not in truth:
        return {}
    back, front = images["figure/figure_back.png"], images["figure/figure_front.png"]
    gap = 8
    h = max(back.shape[0], front.shape[0])
    canvas = np.full((h, back.shape[1] + gap + front.shape[1], 3), 255, np.uint8)
    canvas[: back.shape[0], : back.shape[1]] = back
    canvas[: front.shape[0], back.shape[1] + gap :] = front
    buf = io.BytesIO()
    Image.fromarray(canvas).save(buf, format="PNG")
    caption = (
        f"Back (left) and front (right) camera images as saved, a "
        f"{design.targets.subject_height_m:g} m figure at d_min "
        f"{truth['figure']['distance_m']:.2f} m: the mirror's view (mirror-reversed), the "
        "adapter and the phone in grey, the room beside"
    )
    return {FIGURE_NAME: Figure(FIGURE_NAME, caption, png=buf.getvalue())}


def camera_views_section(figures: dict) -> tuple[Section, ...]:
    """The section, or none when there is no picture."""
    if FIGURE_NAME not in figures:
        return ()
    text = (
        "Ray-traced through the built adapter (mirrors read off the arms, cut to the clear "
        "aperture; the adapter's and the phone's meshes). `python -m adapter simulate` writes "
        "such images at any size, with calibration boards and the ground truth."
    )
    return (Section("What each camera will see", (Paragraph(text), figures[FIGURE_NAME])),)

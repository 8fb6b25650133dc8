"""What each camera will see, ray-traced: the raw images of the two real cameras through the
built adapter (mirror-reversed, sensor orientation, as the phone saves them), a standing figure
at d_min in the room, by `adapter.simulation` at a small size. Self-contained:
`simulated_view_figures` gives one figure per camera under the names the report's "What each
camera will see" section shows (`CAMERA_VIEW_NAMES`), beside the optics-model drawings."""

from __future__ import annotations

import io

from adapter.report.document import Figure

CAMERA_VIEW_SCALE = 0.06
"""Image size of the report's camera views, as a fraction of each camera's (240 x 180 px for a
4000 x 3000 camera): enough to see the mirror, the adapter and the figure, under a second."""

CAMERA_VIEW_NAMES = {"front": "camera_sim_front", "back": "camera_sim_back"}
"""Figure name of each camera's picture (the report's hook for what each camera sees)."""


def simulated_view_figures(design, rig, placed_meshes: dict) -> dict[str, Figure]:
    """{figure name: PNG of that camera's raw image} for both cameras, or {} when the design
    has no d_min or no stereo frame (no figure to place). `rig` is the rig as built (mirrors
    read off the arms), `placed_meshes` the parts and the phone in the phone frame (trimesh,
    `BuiltAdapter.placed_meshes(0.0)`): no CAD kernel needed here."""
    from PIL import Image

    from adapter.calibration.boards import parse_board
    from adapter.simulation import mesh_overlay_maker, simulate

    maker = mesh_overlay_maker(placed_meshes)
    try:
        images, truth = simulate(  # no board pairs: only the figure
            design, rig, parse_board("chessboard:4x3:20"), 0, 0, CAMERA_VIEW_SCALE, 2, maker
        )
    except ValueError:  # no stereo frame to place the figure in: a failing design's report
        return {}
    if "figure" not in truth:
        return {}
    out = {}
    for cam, name in CAMERA_VIEW_NAMES.items():
        buf = io.BytesIO()
        img = images[f"figure/figure_{cam}.png"]
        Image.fromarray(img).save(buf, format="PNG")
        caption = (
            f"{cam} camera, {img.shape[1]} x {img.shape[0]} px, as saved: a "
            f"{design.targets.subject_height_m:g} m figure at d_min "
            f"{truth['figure']['distance_m']:.2f} m in the mirror (mirror-reversed), the "
            "adapter and the phone in grey, the room beside (ray-traced through the built "
            "adapter; `python -m adapter simulate` writes such images at any size)"
        )
        out[name] = Figure(name, caption, png=buf.getvalue())
    return out

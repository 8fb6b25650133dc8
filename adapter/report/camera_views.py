"""What each camera will see, drawn from the optics model: the camera's picture frame, the
mirror's outline projected into it and the part of the mirror the camera sees (where the
scene appears, mirrored). The `simulate` command's rendered images can replace these
(same figure names: `adapter.report.maker.CAMERA_VIEW_FIGURES`)."""

from __future__ import annotations

import io
import math

import numpy as np

SIZE_IN = (4.6, 3.6)
"""Figure size (inches) of one camera's picture."""


def project_px(cam, points_mm: np.ndarray) -> np.ndarray:
    """Pixel (u right, v down) of phone-frame points in the real camera (pinhole, centred)."""
    r, c = cam.camera2phone[:3, :3], cam.camera2phone[:3, 3]
    p = (np.asarray(points_mm, float) - c) @ r  # camera frame: x right, y down, z forward
    fx = cam.width_px / 2 / math.tan(math.radians(cam.hfov_deg) / 2)
    fy = cam.height_px / 2 / math.tan(math.radians(cam.vfov_deg) / 2)
    z = np.maximum(p[:, 2], 1e-6)
    return np.column_stack(
        [cam.width_px / 2 + fx * p[:, 0] / z, cam.height_px / 2 + fy * p[:, 1] / z]
    )


def mirror_outline_mm(mirror) -> np.ndarray:
    """The mirror's four corners (phone frame, mm)."""
    hu, hv = mirror.size_u_mm / 2, mirror.size_v_mm / 2
    c, u, v = mirror.centre_mm, mirror.u, mirror.v
    return np.array(
        [c - hu * u - hv * v, c + hu * u - hv * v, c + hu * u + hv * v, c - hu * u + hv * v]
    )


def camera_view_png(view, fill_pct: float | None) -> bytes:
    """One camera's picture frame with its mirror drawn in (PNG bytes)."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon, Rectangle

    cam = view.camera
    w, h = cam.width_px, cam.height_px
    fig = Figure(figsize=SIZE_IN, dpi=110)
    ax = fig.add_subplot()
    ax.add_patch(Rectangle((0, 0), w, h, facecolor="0.55", edgecolor="black"))
    outline = project_px(cam, mirror_outline_mm(view.mirror))
    ax.add_patch(Polygon(outline, closed=True, fill=False, edgecolor="0.2", linestyle="--", lw=1))
    if view.empty_reason is None and len(view.polygon_mm) >= 3:
        seen = project_px(cam, view.polygon_mm)
        ax.add_patch(Polygon(seen, closed=True, facecolor="#bfe3f5", edgecolor="#1f6fa8", lw=1.2))
        cx, cy = seen.mean(axis=0)
        label = "the scene, seen in the mirror\n(mirrored: flip before matching)"
        ax.text(cx, cy, label, ha="center", va="center", fontsize=7, color="#0b3d61")
        # the rest of the picture: beside the mirror's far edge, where the frame shows
        gaps = {"right": w - seen[:, 0].max(), "left": seen[:, 0].min()}
        side = max(gaps, key=lambda k: gaps[k])
        if gaps[side] > 0.12 * w:
            x = (seen[:, 0].max() + w) / 2 if side == "right" else seen[:, 0].min() / 2
            text = "the arm and\nthe room\nbeside it"
            ax.text(x, h / 2, text, color="white", fontsize=7, ha="center", va="center")
    ax.set_xlim(0, w)
    ax.set_ylim(h, 0)  # image rows grow downward
    ax.set_aspect("equal")
    ax.set_xticks([0, w])
    ax.set_yticks([0, h])
    ax.tick_params(labelsize=6)
    fill = "" if fill_pct is None else f": the mirror fills {fill_pct:.0f} %"
    ax.set_title(f"{view.name} camera, {w} x {h} px{fill}", fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()

"""Shaded pictures of meshes (the printed parts, the assembly) with matplotlib's Agg backend:
no display, no OpenGL. Returns PNG bytes; the same meshes give the same bytes."""

from __future__ import annotations

import io

import numpy as np
import trimesh

LIGHT = np.array([0.4, -0.5, 0.75])
"""Light direction for the flat shading (view space is matplotlib's default)."""
COLOURS = {
    "cradle": (0.30, 0.55, 0.85),
    "arm_front": (0.90, 0.55, 0.20),
    "arm_back": (0.85, 0.35, 0.30),
    "phone_dummy": (0.55, 0.55, 0.55),
    "mirror": (0.75, 0.90, 0.95),
}
"""One colour per part family, so the assembly reads at a glance."""


def _colour(name: str) -> tuple[float, float, float]:
    for key, c in COLOURS.items():
        if name.startswith(key):
            return c
    return (0.6, 0.6, 0.6)


def render_png(
    meshes: dict[str, trimesh.Trimesh],
    title: str,
    size_in=(5.0, 3.6),
    elev_deg: float = 22.0,
    azim_deg: float = -58.0,
    dpi: int = 110,
) -> bytes:
    """A flat-shaded 3D view of named meshes (same units on every axis)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = Figure(figsize=size_in, dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    light = LIGHT / np.linalg.norm(LIGHT)
    lo = np.min([m.bounds[0] for m in meshes.values()], axis=0)
    hi = np.max([m.bounds[1] for m in meshes.values()], axis=0)
    for name in sorted(meshes):
        mesh = meshes[name]
        shade = 0.35 + 0.65 * np.clip(mesh.face_normals @ light, 0, 1)
        base = np.array(_colour(name))
        colours = np.clip(shade[:, None] * base[None, :], 0, 1)
        ax.add_collection3d(
            Poly3DCollection(mesh.triangles, facecolors=colours, edgecolors="none", linewidths=0)
        )
    centre, half = (lo + hi) / 2, float(np.max(hi - lo)) / 2
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=elev_deg, azim=azim_deg)
    ax.set_xlabel("x (mm)", fontsize=7)
    ax.set_ylabel("y (mm)", fontsize=7)
    ax.set_zlabel("z (mm)", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.set_title(title, fontsize=9)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()

"""The report's pictures without CAD: the shaded renderer draws closed meshes without cracks or
shards and hides what is behind, and the 3D view draws its meshes in headless Chromium (and
draws nothing when given nothing)."""

from __future__ import annotations

import io

import numpy as np
import pytest
import trimesh

from adapter.report.part_pictures import BACKGROUND, View, render_png
from adapter.report.viewer import ViewerItem, viewer_html
from tests import chromium


def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def _background(px: np.ndarray) -> np.ndarray:
    return np.all(px == BACKGROUND, axis=-1)


def test_a_sphere_is_drawn_without_cracks():
    """Every pixel well inside the sphere's outline is drawn (a crack or a wrongly culled
    sliver would show the white background)."""
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=10.0)
    px = _pixels(render_png({"cradle": sphere}, "", size_px=(300, 300)))
    filled = ~_background(px)
    ys, xs = np.nonzero(filled[40:255])  # between the title band and the scale bar
    ys = ys + 40
    cy, cx, r = (ys.min() + ys.max()) / 2, (xs.min() + xs.max()) / 2, (xs.max() - xs.min()) / 2
    yy, xx = np.mgrid[: px.shape[0], : px.shape[1]]
    inside = (yy - cy) ** 2 + (xx - cx) ** 2 < (0.9 * r) ** 2
    assert inside.sum() > 1000
    assert filled[inside].all()


def test_the_nearer_part_hides_the_farther_one():
    near = trimesh.creation.box((10, 10, 10))
    far = trimesh.creation.box((10, 10, 10))
    far.apply_translation((0, 0, -30))  # straight behind, seen from +z
    view = View(toward=(0, 0, 1), up=(0, 1, 0))
    px = _pixels(render_png({"arm_front": near, "cradle": far}, "", (300, 300), view))
    centre = px[150 + 17, 150]  # the title band shifts the picture down a little
    # the near box's face is orange (red > blue); the far one's is blue
    assert centre[0] > centre[2]
    # and swapping which box is near swaps the colour
    px2 = _pixels(render_png({"arm_front": far, "cradle": near}, "", (300, 300), view))
    assert px2[150 + 17, 150][2] > px2[150 + 17, 150][0]


def test_same_meshes_same_bytes():
    box = trimesh.creation.box((5, 8, 3))
    assert render_png({"cradle": box}, "x") == render_png({"cradle": box.copy()}, "x")


@pytest.mark.browser
@pytest.mark.skipif(
    chromium.CHROMIUM is None, reason="chromium not installed (.ci/run installs it)"
)
def test_3d_view_draws_its_meshes_and_nothing_without_them(tmp_path):
    fallback = render_png({"cradle": trimesh.creation.box((1, 1, 1))}, "")
    lit = {}
    for case, items in (
        ("box", [ViewerItem("cradle", "cradle", trimesh.creation.box((40, 20, 10)))]),
        ("empty", []),
    ):
        page = tmp_path / f"{case}.html"
        page.write_text(f"<!DOCTYPE html><html><body>{viewer_html(items, fallback)}</body></html>")
        dom, console = chromium.run_page(page, tmp_path / f"chromium-{case}")
        viewer = chromium.attributes(dom, "viewer")
        assert viewer["data-viewer"] == "ready", viewer
        assert not console, console
        assert "data-errors" not in chromium.attributes(dom, "body")
        lit[case] = int(viewer["data-lit-pixels"])
    assert lit["box"] > 5000 and lit["empty"] == 0

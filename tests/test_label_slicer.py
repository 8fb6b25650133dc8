"""The label prints legibly: the Mi A2 cradle's web, cut out round its label and sliced by
PrusaSlicer at 0.2 mm layers, leaves the glyphs open in the layers of the deboss: the empty
area inside the label's box matches the glyphs' area and each glyph is its own gap."""

from __future__ import annotations

import manifold3d
import numpy as np
import pytest
import trimesh
from scipy import ndimage

from adapter.cad.export import transformed, write_stl
from adapter.cad.label import label_texts
from adapter.cad.validity import to_manifold
from adapter.sizing.label import BOLD_STROKE_PER_EM, LABEL_DEPTH_MM
from tests.slicer import NEEDS_SLICER, extrusions, slice_at_layers

pytestmark = [pytest.mark.cad, pytest.mark.slicer, NEEDS_SLICER]
LAYER_MM = 0.2
PIXEL_MM = 0.1
LINE_HALF_PIXELS = 2
"""An extrusion covers this many pixels each side of its centre line (0.45 mm lines)."""
CROP_MARGIN_MM = 3.0


def _crop(mesh: trimesh.Trimesh, lo, hi) -> trimesh.Trimesh:
    size = np.subtract(hi, lo)
    box = manifold3d.Manifold.cube(tuple(size)).translate(tuple(lo))
    g = (to_manifold(mesh) ^ box).to_mesh()
    return trimesh.Trimesh(np.asarray(g.vert_properties)[:, :3], np.asarray(g.tri_verts))


def test_the_label_is_a_top_face_deboss_with_strokes_of_two_nozzles(mi_a2):
    lab = mi_a2.built.dims.cradle.label
    assert lab is not None and lab.depth_mm >= 0.6
    assert BOLD_STROKE_PER_EM * lab.font_mm >= 2 * mi_a2.design.printer.nozzle_mm - 1e-9
    # the face is horizontal and on top as the cradle prints: its normal maps to +z
    to_print = mi_a2.built.part2print("cradle")
    normal = to_print[:3, :3] @ np.array([-lab.into_x, 0.0, 0.0])
    assert normal == pytest.approx([0.0, 0.0, 1.0])


def test_the_labels_glyphs_are_open_in_the_gcode(mi_a2, tmp_path):
    built = mi_a2.built
    lab, t = built.dims.cradle.label, built.dims.cradle.tripod
    y0, z0, y1, z1 = lab.box_mm
    web = t.web_x_mm[1] - t.web_x_mm[0]
    xs = sorted((t.bed_x_mm - t.bed_side * (web + 0.6), t.bed_x_mm + t.bed_side))
    m = CROP_MARGIN_MM
    piece = _crop(built.meshes["cradle"], (xs[0], y0 - m, z0 - m), (xs[1], y1 + m, z1 + m))
    to_print = built.part2print("cradle")
    printed = transformed(piece, to_print)
    stl, gcode = tmp_path / "label.stl", tmp_path / "label.gcode"
    write_stl(printed, stl)
    done = slice_at_layers(stl, gcode, LAYER_MM)
    assert done.returncode == 0, done.stdout + done.stderr
    moves = extrusions(gcode.read_text(errors="replace"))
    # the slicer centres the piece: find the shift from its first layer's footprint
    first = np.array([p for z, a, b in moves if z < 1.5 * LAYER_MM for p in (a, b)])
    shift = (first.min(0) + first.max(0)) / 2 - (printed.bounds[0][:2] + printed.bounds[1][:2]) / 2
    corners = np.array([[lab.face_x_mm, y, z, 1.0] for y in (y0, y1) for z in (z0, z1)])
    corners = corners @ to_print.T
    face_z = corners[0, 2]
    assert corners[:, 2] == pytest.approx(face_z)  # the face is level as printed
    lo, hi = corners[:, :2].min(0) + shift, corners[:, :2].max(0) + shift
    texts = label_texts(lab)
    glyph_area = sum(x.area for x in texts)
    glyphs = sum(len(x.faces()) for x in texts)
    layers = sorted(
        {z for z, _, _ in moves if face_z - LABEL_DEPTH_MM + LAYER_MM < z < face_z + 1e-6}
    )
    assert len(layers) >= 2
    n = ((hi - lo) / PIXEL_MM).astype(int) + 1
    for layer in layers:
        pts = []
        for z, a, b in moves:
            if abs(z - layer) < 1e-6:
                k = max(2, int(np.linalg.norm(b - a) / (PIXEL_MM / 3)))
                pts.append(a + np.linspace(0, 1, k)[:, None] * (b - a))
        ij = ((np.concatenate(pts) - lo) / PIXEL_MM).astype(int)
        ij = ij[(ij >= 0).all(axis=1) & (ij < n).all(axis=1)]
        covered = np.zeros(n[::-1], bool)
        covered[ij[:, 1], ij[:, 0]] = True
        covered = ndimage.binary_dilation(covered, iterations=LINE_HALF_PIXELS)
        empty = ~covered
        area = empty.sum() * PIXEL_MM**2
        assert area == pytest.approx(glyph_area, rel=0.35), (layer, area, glyph_area)
        labels, count = ndimage.label(empty)
        sizes = ndimage.sum(empty, labels, range(1, count + 1)) * PIXEL_MM**2
        assert (sizes > 0.3).sum() >= 0.8 * glyphs, (layer, sizes)

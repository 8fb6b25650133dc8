"""The slider's scale prints: the coupon's rail (the real rail cut short) sliced by PrusaSlicer
at 0.2 mm layers shows each scale line as a gap between separate extrusions in the rail's top
layers, one per pitch, the majors on both sides of the stop groove."""

from __future__ import annotations

import numpy as np
import pytest

from adapter.cad.coupon import coupon_meshes
from adapter.cad.export import tessellate, write_stl
from tests.slicer import NEEDS_SLICER, extrusions, slice_at_layers

pytestmark = [pytest.mark.cad, pytest.mark.slicer, NEEDS_SLICER]
LAYER_MM = 0.2
BIN_MM = 0.1
EDGE_MARGIN_MM = 0.3
"""The strips are read this far from the groove's edge: clear of the perimeter round it."""


def _gaps(xs: np.ndarray, lo: float, hi: float) -> list[float]:
    """Centres of the empty runs of `BIN_MM` bins between lo and hi where no point falls."""
    bins = np.arange(lo, hi + BIN_MM, BIN_MM)
    hist, _ = np.histogram(xs, bins)
    out, run = [], []
    for i, n in enumerate(hist):
        if n == 0:
            run.append(i)
        elif run:
            out.append(bins[run[0]] + len(run) * BIN_MM / 2)
            run = []
    return out


def test_scale_lines_are_separate_extrusions_in_the_gcode(tmp_path, mi_a2):
    design, built = mi_a2.design, mi_a2.built  # the session's build (tests/conftest.py)
    piece, mesh = coupon_meshes(built)["rail"]
    d = built.dims.arms["back"]
    stl = tmp_path / "rail.stl"
    write_stl(mesh, stl)
    gcode = tmp_path / "rail.gcode"
    done = slice_at_layers(stl, gcode, LAYER_MM)
    assert done.returncode == 0, done.stdout + done.stderr
    moves = extrusions(gcode.read_text(errors="replace"))
    top = max(z for z, _, _ in moves)
    assert top == pytest.approx(mesh.bounds[1][2], abs=LAYER_MM)
    # the layers inside the lines' depth, below the top by less than it
    layers = sorted({z for z, _, _ in moves if z > top - d.tick_depth_mm + 1e-6})
    assert len(layers) >= 2  # at least two layers deep
    pitch = design.slider_tick_pitch_mm
    # the lines the piece holds whole (its ends are cut across the rail, in K along Z)
    verts = tessellate(piece.solid).vertices
    k_verts = np.linalg.inv(d.k2phone) @ np.c_[verts, np.ones(len(verts))].T
    z_lo, z_hi = k_verts[2].min(), k_verts[2].max()
    whole = [z for z in d.tick_z_mm if z_lo + d.tick_width_mm < z < z_hi - d.tick_width_mm]
    n_lines = len(whole)
    assert n_lines >= len(d.tick_z_mm) - 1
    for layer in layers:
        pts = []
        for z, a, b in moves:
            if z != layer:
                continue
            k = max(2, int(np.linalg.norm(b - a) / 0.02))
            pts.append(a + np.linspace(0, 1, k)[:, None] * (b - a))
        pts = np.concatenate(pts)
        # the two strips either side of the stop groove (the rail's Y runs along print y; the
        # head is all there is at these layers), kept off the groove's edge
        y0, y1 = pts[:, 1].min(), pts[:, 1].max()
        assert y1 - y0 == pytest.approx(d.rail_y_mm[1] - d.rail_y_mm[0], abs=0.5)
        strip = (d.rail_y_mm[1] - d.rail_y_mm[0]) / 2 - d.stop.half_y_mm - EDGE_MARGIN_MM
        found = []
        for lo, hi in ((y0, y0 + strip), (y1 - strip, y1)):
            band = pts[(pts[:, 1] >= lo) & (pts[:, 1] <= hi)]
            found.append(_gaps(band[:, 0], band[:, 0].min(), band[:, 0].max()))
        lines = max(found, key=len)  # the strip with every line
        majors = min(found, key=len)
        assert len(lines) == n_lines, (layer, lines)
        assert np.allclose(np.diff(lines), pitch, atol=2.5 * BIN_MM), (layer, lines)
        z0 = d.tick_z_mm[d.tick_zero_index]
        want_majors = sum(1 for z in whole if abs((z - z0) / 5.0 - round((z - z0) / 5.0)) < 1e-6)
        assert len(majors) == want_majors, (layer, majors)

"""The fast booleans give the plain ones' solids: the batched cut and fuse without history
against build123d's own, the planar frusta against tapered extrusions, and the layered
deboss (flush glyphs, glued cut) against cutting the glyphs out past the face, on a small
plate (volume, faces, genus, box). Glyphs that cross the face are caught (the plain cut then
runs)."""

from __future__ import annotations

import dataclasses
import math

import pytest
from build123d import Cylinder, FontStyle, GeomType, Plane, Pos, Rectangle, Text, extrude

from adapter.cad.deboss import debossed, layered_deboss
from adapter.cad.export import tessellate
from adapter.cad.geom import box, cut_all, fuse_all, mouth_chamfer, native_stderr_silenced
from adapter.cad.label import label_deboss
from adapter.cad.rail import scale_number_debosses
from adapter.sizing.base import CUTTER_OVERLAP_MM

pytestmark = pytest.mark.cad

PLATE_TOP_MM = 3.0
DEPTH_MM = 0.6


def _same_solid(a, b, rel=1e-6):
    assert a.is_valid and b.is_valid
    assert a.volume == pytest.approx(b.volume, rel=rel)
    assert len(a.faces()) == len(b.faces()) and len(a.edges()) == len(b.edges())
    assert tessellate(a).euler_number == tessellate(b).euler_number
    lo_a, hi_a = a.bounding_box().min, a.bounding_box().max
    lo_b, hi_b = b.bounding_box().min, b.bounding_box().max
    # OCCT pads a curved face's box by 1e-7 mm
    assert (lo_a - lo_b).length < 1e-6 and (hi_a - hi_b).length < 1e-6


def test_the_batched_booleans_give_build123ds_solids():
    base = box((0, 0, 0), (40, 20, 6))
    holes = [Pos(5 + 6 * i, 10, 3) * Cylinder(2, 8) for i in range(5)]  # through z 0..6
    bosses = [box((2 + 8 * i, -3, 1), (6 + 8 * i, 1, 5)) for i in range(4)]
    _same_solid(cut_all(base, holes, "holes"), base.cut(*holes).clean(), rel=1e-12)
    _same_solid(fuse_all(base, bosses, "bosses"), base.fuse(*bosses).clean(), rel=1e-12)
    assert cut_all(base, holes, "holes").volume == pytest.approx(base.volume - 5 * math.pi * 4 * 6)


@pytest.mark.parametrize("into", [1.0, -1.0])
def test_the_planar_frustum_is_the_tapered_extrusion(into):
    """`mouth_chamfer`'s frustum (planar sides) against build123d's 45 deg tapered extrusion
    (B-spline sides) of the same rectangle: the same solid, cut from a block the same way."""
    lo, hi, z_face, c = (-3.0, -2.0), (4.0, 5.5), 10.0, 0.45
    fast = mouth_chamfer(lo, hi, z_face, into, c)
    g = c + CUTTER_OVERLAP_MM
    start = Plane.XY.offset(z_face - into * CUTTER_OVERLAP_MM) * Pos(0.5, 1.75)
    rect = Rectangle(hi[0] - lo[0] + 2 * g, hi[1] - lo[1] + 2 * g)
    plain = extrude(start * rect, amount=g, dir=(0, 0, into), taper=45)
    assert {f.geom_type for f in fast.faces()} == {GeomType.PLANE}
    _same_solid(fast, plain, rel=1e-9)
    block = box((-10, -10, z_face - 5 * (into > 0)), (10, 10, z_face + 5 * (into < 0)))
    _same_solid(cut_all(block, [fast], "fast"), cut_all(block, [plain], "plain"), rel=1e-9)


def _text_plate():
    """A plate, its top face's deboss plane (at the floor) and bold text with islands."""
    plate = box((-20, -10, 0), (20, 10, PLATE_TOP_MM))
    plane = Plane.XY.offset(PLATE_TOP_MM - DEPTH_MM)
    with native_stderr_silenced():
        text = Text("A8 0d", font_size=6.0, font_style=FontStyle.BOLD)
    return plate, plane, text.faces()


def test_the_layered_deboss_gives_the_plain_cut():
    plate, plane, glyphs = _text_plate()
    deboss = layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 8))
    assert deboss.layered
    fast = debossed(plate, [deboss], "text")
    plain = cut_all(plate, deboss.cutters(), "text")
    _same_solid(fast, plain)
    assert plate.volume - fast.volume > 10 * DEPTH_MM  # the text is there


def test_no_layered_deboss_without_room_for_its_margin():
    _, plane, glyphs = _text_plate()
    assert layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 8)).layered
    assert not layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 2.0)).layered
    assert len(layered_deboss(glyphs, plane, DEPTH_MM, (0, 0, 1, 1)).cutters()) == len(glyphs)


def test_glyphs_that_cross_the_face_take_the_plain_cut():
    """A deboss deeper than its floor's plane is below the face: the flush prisms stick out
    through it, the glued cut's volume check fails and the plain cut runs instead."""
    plate, plane, glyphs = _text_plate()
    deep = dataclasses.replace(layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 8)))
    deep = dataclasses.replace(deep, depth_mm=DEPTH_MM + 0.4)
    assert deep.layered
    _same_solid(debossed(plate, [deep], "text"), cut_all(plate, deep.cutters(), "text"))


def test_the_library_phone_takes_the_fast_paths(mi_a2):
    """The Mi A2's label and every scale number are layered (none falls back to the plain cut,
    which would cost the build a second), and its parts' volumes are read once and kept."""
    built = mi_a2.built  # the session's build (tests/conftest.py)
    assert label_deboss(built.dims.cradle.label).layered
    for n in ("front", "back"):
        assert all(t.layered for t in scale_number_debosses(built.dims.arms[n]))
    for n in ("cradle", "arm_front", "arm_back"):
        assert built.volume_mm3(n) == built.solid(n).volume

"""The fast booleans give the plain ones' solids: the batched cut and fuse without history
against build123d's own, and the layered deboss (pocket, glued layer, glued domes) against
cutting the glyphs and fusing sunk domes, on a small plate (volume, faces, genus, box).
Gluing a piece that crosses a face is caught (the plain booleans then run)."""

from __future__ import annotations

import math

import pytest
from build123d import Cylinder, FontStyle, GeomType, Plane, Pos, Rectangle, Text, extrude

from adapter.cad.deboss import Deboss, glue_all, layered_deboss, plain_cutters
from adapter.cad.export import tessellate
from adapter.cad.geom import box, cut_all, fuse_all, mouth_chamfer, native_stderr_silenced
from adapter.cad.label import label_deboss
from adapter.cad.phone_seat import dome_solid
from adapter.cad.rail import scale_number_debosses
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.seat import Dome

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
    """A plate, its top face's deboss plane (at the floor), bold text with islands (A, 8, 0)
    and a dome on the top face."""
    plate = box((-20, -10, 0), (20, 10, PLATE_TOP_MM))
    plane = Plane.XY.offset(PLATE_TOP_MM - DEPTH_MM)
    with native_stderr_silenced():
        text = Text("A8 0d", font_size=6.0, font_style=FontStyle.BOLD)
    dome = Dome((12.0, 5.0, PLATE_TOP_MM + 0.8), 1.0, 2.5, 0.8)
    return plate, plane, text.faces(), dome


def test_the_layered_deboss_gives_the_plain_cut():
    plate, plane, glyphs, dome = _text_plate()
    deboss = layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 8))
    assert deboss is not None and len(deboss.layers) == 1 + 5  # islands: A, 8 (two), 0, d
    glued = glue_all(
        cut_all(plate, [deboss.pocket], "pocket"),
        [*deboss.layers, dome_solid(dome, sunk_mm=0.0)],
        "layers",
    )
    plain = fuse_all(cut_all(plate, deboss.cutters(), "text"), [dome_solid(dome)], "dome")
    assert glued is not None
    _same_solid(glued, plain)
    assert plate.volume - glued.volume > 10 * DEPTH_MM  # the text is there


def test_no_layered_deboss_without_room_for_its_margin():
    _, plane, glyphs, _ = _text_plate()
    assert layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 8)) is not None
    assert layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 2.0)) is None
    assert len(plain_cutters(glyphs, plane, DEPTH_MM)) == len(glyphs)


def test_gluing_a_piece_that_crosses_a_face_is_refused():
    plate, plane, glyphs, dome = _text_plate()
    deboss = layered_deboss(glyphs, plane, DEPTH_MM, (-15, -8, 15, 8))
    # no pocket cut: the layer lies inside the plate, its faces crossing none but overlapping
    assert glue_all(plate, list(deboss.layers), "layers") is None
    # a dome sunk into the face crosses it
    assert glue_all(plate, [dome_solid(dome)], "dome") is None


def test_the_library_phone_takes_the_fast_paths(mi_a2):
    """The Mi A2's label and every scale number are layered (none falls back to the plain cut,
    which would cost the build a second), and its parts' volumes are read once and kept."""
    built = mi_a2.built  # the session's build (tests/conftest.py)
    assert isinstance(label_deboss(built.dims.cradle.label), Deboss)
    for n in ("front", "back"):
        layered, plain = scale_number_debosses(built.dims.arms[n])
        assert layered and not plain
    for n in ("cradle", "arm_front", "arm_back"):
        assert built.volume_mm3(n) == built.solid(n).volume

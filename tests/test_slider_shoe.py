"""The slider's shoe: the clamp screw presses a tongue cut free in the carriage wall, whose nub
runs in the stop groove. Checked on the Mi A2's session build; broken arms (the shoe's slots
filled, the shoe cut away, the nub gone) fail `slider.shoe`."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from adapter.cad.validity import to_manifold
from adapter.gate.slider import _box, _clamp_frame, shoe_check, shoe_findings
from adapter.sizing.coupon import short_carriage_mm
from adapter.sizing.slider import SHOE_ROOT_MARGIN_MM, shoe_strain

pytestmark = pytest.mark.cad


def _mesh(m) -> trimesh.Trimesh:
    g = m.to_mesh()
    return trimesh.Trimesh(np.asarray(g.vert_properties)[:, :3], np.asarray(g.tri_verts))


@pytest.fixture(scope="module")
def back(mi_a2):
    arm = mi_a2.built.arms["arm_back"]
    return arm.dims, to_manifold(mi_a2.built.meshes["arm_back"])


def test_the_shoe_passes_and_its_checks_are_in_the_gate(mi_a2):
    by_name = {c.name: c for c in mi_a2.gate.checks}
    for cam in ("front", "back"):
        c = by_name[f"slider.shoe.{cam}"]
        assert c.passed, c.line()
        assert c.number >= 3.0
        assert by_name[f"slider.end_stop.{cam}"].passed


def test_the_shoe_fits_the_coupons_carriage_and_bends_as_sized(back):
    d, _ = back
    s = d.shoe
    assert s.y_root_mm - s.y_open_mm == pytest.approx(short_carriage_mm(d) - SHOE_ROOT_MARGIN_MM)
    assert s.strain == pytest.approx(
        shoe_strain(s.thickness_mm, s.nub_mm - (d.cavity_half_x_mm - d.rail_half_x_mm), s.y_root_mm)
    )
    assert s.strain < 0.02
    # the nub, clamped (the shoe on the rail's face), stands clear of the groove's floor
    assert s.nub_mm < d.stop.depth_mm
    assert 2 * s.nub_half_mm < 2 * d.stop.half_y_mm


def _in_k(d, lo, hi):
    return _box(lo, hi).transform(_clamp_frame(d)[:3, :4])


def test_filled_slots_a_missing_shoe_or_nub_fail(back):
    d, arm = back
    s = d.shoe
    ok = shoe_findings(d, arm)
    assert shoe_check("back", d, ok).passed
    hw = s.half_width_mm
    y0, y1 = s.y_open_mm, s.y_root_mm
    # the slot behind the shoe printed shut: the shoe cannot give
    shut = arm + _in_k(d, (s.back_slot_x_mm[0], y0, -hw), (s.back_slot_x_mm[1], y1, hw))
    found = shoe_findings(d, to_manifold(_mesh(shut)))
    assert found["free"] > 1.0 and not shoe_check("back", d, found).passed
    # the shoe cut away: the screw would reach the rail
    gone = arm - _in_k(
        d, (-s.nub_mm - 0.1, y0 - 0.1, -hw - 0.01), (s.back_slot_x_mm[0], y1, hw + 0.01)
    )
    found = shoe_findings(d, to_manifold(_mesh(gone)))
    check = shoe_check("back", d, found)
    assert not check.passed and "reaches the rail" in check.value
    # the nub shaved off: nothing runs in the stop groove
    shaved = arm - _in_k(d, (-s.nub_mm - 0.1, y0, -hw), (-0.02, y1, hw))
    check = shoe_check("back", d, shoe_findings(d, to_manifold(_mesh(shaved))))
    assert not check.passed and "no nub" in check.value

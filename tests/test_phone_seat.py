"""The phone seat, the plate link and the screen coverage, measured on the built cradle of the
iPhone 15 (the phone whose back plate used to hang on a 7.4 mm^2 strip): the designed seat
passes, a bare screw seat (no pads, no tongue) and the old link fail their checks."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from cad_profiles import ROOT

from adapter.cad.cradle import build_cradle
from adapter.cad.export import tessellate
from adapter.gate.phone_seat import (
    SEAT_TILT_LIMIT_DEG,
    plate_link_check,
    plate_links_mm2,
    rotation,
    screen_coverage_pct,
    seating,
    seating_check,
    virtual_rotation_deg,
)
from adapter.gate.poses import built_rig
from adapter.sizing.plate_cuts import MIN_PLATE_LINK_MM2

pytestmark = pytest.mark.cad

IPHONE = ROOT / "phones" / "apple_iphone_15.yaml"


@pytest.fixture(scope="module")
def built(builds):
    return builds.get(IPHONE).built  # the session's build (tests/conftest.py)


def _with_seat(built, **changes):
    """The same adapter with the cradle rebuilt from a changed phone seat."""
    cradle = dataclasses.replace(
        built.dims.cradle, seat=dataclasses.replace(built.dims.cradle.seat, **changes)
    )
    dims = dataclasses.replace(built.dims, cradle=cradle)
    solid = build_cradle(dims)
    meshes = {**built.meshes, "cradle": tessellate(solid)}
    return dataclasses.replace(built, dims=dims, cradle=solid, meshes=meshes)


def test_designed_seat_holds_the_phone_still(built):
    rig, _ = built_rig(built, 0.0)
    s = seating(built, rig)
    assert s.worst_tilt_deg <= SEAT_TILT_LIMIT_DEG
    assert s.virtual_deg <= SEAT_TILT_LIMIT_DEG
    assert set(s.held) == {"front", "end", f"side{built.dims.cradle.bed_side:+.0f}"}
    # the tongue's dome reaches into the body by its designed interference (chord error aside)
    assert s.tongue_reach_mm == pytest.approx(0.5, abs=0.08)
    assert seating_check(s, built.dims.cradle.seat.tongue.strain).passed


def test_bare_screw_seat_fails_phone_seating(built):
    bare = _with_seat(built, pads=(), tongue=None)
    rig, _ = built_rig(bare, 0.0)
    s = seating(bare, rig)
    check = seating_check(s, None)
    assert not check.passed
    # the cavity's 0.3 mm per face lets the phone pitch: well over a tenth of a degree
    assert s.tilt_deg[0] > 0.5
    assert s.tongue_reach_mm is None
    assert "front" not in s.held


@pytest.mark.parametrize(
    ("axis", "low", "high"),
    [((0, 1, 0), 1.2, 1.5), ((0, 0, 1), 1.2, 1.5), ((1, 0, 0), -0.01, 0.01)],
    ids=["roll", "yaw", "pitch"],
)
def test_virtual_cameras_turn_against_each_other_when_the_phone_rolls_or_yaws(
    built, axis, low, high
):
    """Issue 11: a roll or yaw of 0.7 deg turns the two virtual cameras about 1.3 deg against
    each other; a pitch (about the mirrors' common x axis) turns both alike."""
    rig, _ = built_rig(built, 0.0)
    motion = np.eye(4)
    motion[:3, :3] = rotation(np.radians(0.7) * np.asarray(axis, float))
    assert low <= virtual_rotation_deg(rig, motion) <= high


def test_plate_link_is_a_real_section_and_the_old_strip_fails(built):
    links = plate_links_mm2(built)
    assert min(links.values()) >= MIN_PLATE_LINK_MM2
    assert plate_link_check(links).passed
    old = _with_seat(built, strips=())
    old_links = plate_links_mm2(old)
    # the keep-out notches leave the back plate 3.7 mm of 2 mm side wall below its cut-back
    assert old_links["back"] == pytest.approx(7.4, abs=0.3)
    assert not plate_link_check(old_links).passed


def test_screen_coverage_is_the_cradle_over_the_screen(built):
    d, c = built.design, built.dims.cradle
    pct = screen_coverage_pct(built)
    # at most the cradle's whole length across the face, at least the plate below its cut-back
    full = 100 * c.length_mm / d.body_height_mm
    assert 0.5 * full < pct <= full + 0.1


def test_screen_relief_uncovers_screen_and_lead_in_chamfers_the_mouth(built):
    c = built.dims.cradle
    seat = c.seat
    assert seat.relief is not None
    covered = _with_seat(built, relief=None)
    x0, x1 = seat.relief.x_mm
    freed = (
        100
        * (x1 - x0)
        * (seat.relief.y_top_mm + c.length_mm)
        / (built.design.body_width_mm * (built.design.screen_y_mm[1] - built.design.screen_y_mm[0]))
    )
    gain = screen_coverage_pct(covered) - screen_coverage_pct(built)
    assert gain == pytest.approx(freed, rel=0.05)
    # the lead-in: a 45 deg chamfer round the mouth takes a sliver off every inner edge there
    sharp = _with_seat(built, lead_in_mm=0.0)
    removed = sharp.cradle.volume - built.cradle.volume
    e = seat.lead_in_mm
    rim = 4 * (c.inner_half_x_mm + c.inner_half_z_mm)
    assert 0.2 * rim * e**2 / 2 < removed < rim * e**2 / 2 * 1.05


def test_preload_relief_hides_only_the_tongue_contact(built):
    """The interference check ignores the tongue's designed preload zone and nothing else: the
    tongue overlaps the phone as built, a phone pushed into a side wall still interferes."""
    from adapter.cad.validity import interference_failures, intersection_volume
    from adapter.gate.phone_seat import relieved_meshes

    placed = built.placed_meshes(0.0)
    assert intersection_volume(placed["cradle"], placed["phone_dummy"]) > 1.0  # the preload
    pair = {n: placed[n] for n in ("cradle", "phone_dummy")}
    assert interference_failures(relieved_meshes(built, pair), "seat") == []
    pushed = dict(pair)
    pushed["phone_dummy"] = placed["phone_dummy"].copy()
    pushed["phone_dummy"].apply_translation((0.8, 0.0, 0.0))  # past the 0.3 mm side gap
    assert interference_failures(relieved_meshes(built, pushed), "seat")

"""The mirror mounts and the sliders as built: the glass's way in and its capture, the slider's
end stops and clamped play; each check fails on a deliberately broken layout."""

from __future__ import annotations

import dataclasses
import math

import pytest

from adapter.cad.arm import build_arm
from adapter.cad.cradle import build_cradle
from adapter.cad.export import tessellate
from adapter.cad.geom import loc
from adapter.cad.rail import scale_labels, scale_number_cutters
from adapter.cad.validity import to_manifold
from adapter.design import CAMERA_NAMES
from adapter.gate.mirror_mount import (
    capture,
    capture_check,
    insertion,
    insertion_check,
    mount_checks,
)
from adapter.gate.slider import end_stop, end_stop_check, play_check, slider_checks
from adapter.sizing.mount import PLA_YIELD_STRAIN
from adapter.sizing.slider import SCALE_FONT_MM

pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def built(mi_a2):
    return mi_a2.built  # the session's build (tests/conftest.py)


def _arm_with(built, camera, **mount_changes):
    """The arm rebuilt from its dims with the mount changed: (dims, mesh)."""
    d = built.dims.arms[camera]
    d2 = dataclasses.replace(d, mount=dataclasses.replace(d.mount, **mount_changes))
    dims = dataclasses.replace(built.dims, arms={**built.dims.arms, camera: d2})
    return d2, tessellate(build_arm(dims, camera).part)


def test_every_mount_and_slider_check_passes_on_the_mi_a2(built):
    checks = mount_checks(built) + slider_checks(built)
    assert len(checks) == 10  # insertion, capture, end stop, play, shoe per arm
    for c in checks:
        assert c.passed, c.line()


@pytest.mark.parametrize("camera", CAMERA_NAMES)
def test_insertion_bends_each_flexure_by_its_designed_travel(built, camera):
    """The deflection read off the swept glass is the designed one: the thickest glass's rear
    face against each nub's top, and the strain is 1.5 t d / L^2 of it."""
    d = built.arms[f"arm_{camera}"].dims
    m, mount = d.mount, built.design.mount
    got = insertion(d, built.meshes[f"arm_{camera}"])
    assert got.passed
    assert got.rigid_mm3 <= 1e-3 and got.clear_at_end and not got.not_free
    for f in m.flexures:
        catch = mount.preload_mm if f.role == "spring" else mount.latch_catch_mm
        want = 2 * m.thickness_tolerance_mm + catch
        assert got.deflections_mm[f.name] == pytest.approx(want, abs=0.01), f.name
        # what the sizing's check_mount predicts (the optimizer refuses by it)
        assert m.insertion_deflection_mm(f) == pytest.approx(want, abs=1e-9), f.name
        t, lever = mount.flexure_thickness_mm, f.lever_mm
        assert got.strains[f.name] == pytest.approx(1.5 * t * want / lever**2, rel=0.02)
        assert 0 < got.strains[f.name] <= PLA_YIELD_STRAIN
    assert m.preload_force_n() > 10 * m.glass_weight_n()


def test_a_spring_too_soft_for_its_glass_fails_capture(built):
    d = built.arms["arm_front"].dims
    soft = tuple(
        dataclasses.replace(f, thickness_mm=0.3) if f.role == "spring" else f
        for f in d.mount.flexures
    )
    d2 = dataclasses.replace(d, mount=dataclasses.replace(d.mount, flexures=soft))
    check = capture_check("front", d2, capture(d, built.meshes["arm_front"]))
    assert not check.passed and "preload only" in check.value


def test_a_pocket_closed_at_its_open_end_fails_insertion(built):
    """The old layout's fault: rigid material across the glass's way in."""
    d, mesh = _arm_with(built, "back", pocket_v1_mm=built.dims.arms["back"].mount.side_mm / 2)
    got = insertion(d, mesh)
    assert got.rigid_mm3 > 1.0
    check = insertion_check("back", d, got)
    assert not check.passed
    assert "rigid arm" in check.value


def test_a_rigid_catch_fails_insertion(built):
    """The latch's nub treated as rigid (not a flexure): the glass cannot pass it."""
    d = built.arms["arm_back"].dims
    rigid = dataclasses.replace(
        d,
        mount=dataclasses.replace(
            d.mount, flexures=tuple(f for f in d.mount.flexures if f.role != "latch")
        ),
    )
    got = insertion(rigid, built.meshes["arm_back"])
    assert got.rigid_mm3 > 0.1
    assert not insertion_check("back", rigid, got).passed


def test_a_stiff_short_flexure_fails_insertion_on_strain(built):
    d = built.arms["arm_front"].dims
    f = d.mount.flexures[0]
    short = dataclasses.replace(f, v_root_mm=f.nub_v_mm[0] - 2.0, thickness_mm=3.0)
    d2 = dataclasses.replace(
        d, mount=dataclasses.replace(d.mount, flexures=(short, *d.mount.flexures[1:]))
    )
    dims = dataclasses.replace(built.dims, arms={**built.dims.arms, "front": d2})
    got = insertion(d2, tessellate(build_arm(dims, "front").part))
    assert got.strains[short.name] > PLA_YIELD_STRAIN
    assert not insertion_check("front", d2, got).passed


def test_capture_blocks_all_six_directions_and_fails_without_the_latch(built):
    d = built.arms["arm_front"].dims
    blocked = capture(d, built.meshes["arm_front"])
    assert sorted(blocked) == ["+n", "+u", "+v", "-n", "-u", "-v"]
    assert all(v > 1e-3 for v in blocked.values()), blocked
    springs = tuple(f for f in d.mount.flexures if f.role == "spring")
    d2, mesh = _arm_with(built, "front", flexures=springs)
    loose = capture(d2, mesh)
    assert loose["+v"] <= 1e-3  # nothing stops it sliding out
    check = capture_check("front", d2, loose)
    assert not check.passed and "+v" in check.value


def test_no_end_stop_fails_the_slider_stop_check(built):
    d = built.arms["arm_back"].dims
    open_top = dataclasses.replace(
        d, stop=dataclasses.replace(d.stop, z_mm=(d.stop.z_mm[0], d.rail_z_mm[1] + 1.0))
    )
    dims = dataclasses.replace(built.dims, arms={**built.dims.arms, "back": open_top})
    cradle = to_manifold(tessellate(build_cradle(dims)))
    overlap = end_stop(open_top, cradle)
    check = end_stop_check("back", open_top, overlap)
    assert not check.passed
    assert "+ end" in check.value
    assert overlap[-d.travel_mm - 1.0] > 1e-3  # the other end still stops


def test_a_slot_wider_than_the_rail_head_fails_the_play_check(built):
    d = built.arms["arm_back"].dims
    assert play_check("back", d).passed
    wide = dataclasses.replace(d, slot_half_y_mm=(d.rail_y_mm[1] - d.rail_y_mm[0]) / 2 + 0.1)
    check = play_check("back", wide)
    assert not check.passed
    across, length = (
        2 * (d.cavity_half_x_mm - d.rail_half_x_mm),
        d.z_carriage_mm[1] - d.z_carriage_mm[0],
    )
    assert check.number == pytest.approx(math.degrees(math.atan(across / length)))


def test_scale_numbers_are_cut_into_the_rail_every_5_mm(built):
    """One number per 5 mm line ("-5", "0", "5" for +/-5 mm of travel), each debossed into the
    rail head's -Y face across its line: the cradle holds no material where its glyphs are."""
    d = built.dims.arms["front"]
    labels = scale_labels(d)
    assert [t for _, t in labels] == ["-5", "0", "5"]
    cutters = scale_number_cutters(d)
    assert len(cutters) == len(labels)
    cradle = built.solid("cradle")
    place = loc(d.k2phone)
    for (z, _), cut in zip(labels, cutters, strict=True):
        bb = cut.bounding_box()
        assert bb.min.Z < z < bb.max.Z  # centred on its line, along the rail
        assert bb.max.Y - d.rail_y_mm[0] <= d.tick_depth_mm + 1e-6  # into the -Y face only
        assert bb.size.X >= 0.9 * SCALE_FONT_MM  # the glyphs' height, across the head
        assert (place * cut).intersect(cradle) is None or (
            (place * cut).intersect(cradle).volume < 1e-3
        )
        assert cut.volume > 1.0  # real strokes, 0.6 mm deep

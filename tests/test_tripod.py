"""The tripod mount: its sizing (pure arithmetic) and its gate checks on the Mi A2's session
build, each shown failing on a deliberately broken layout (cheap mesh edits, no new CAD)."""

from __future__ import annotations

from dataclasses import replace

import manifold3d
import numpy as np
import pytest
import trimesh

from adapter.design import resolve
from adapter.profile import load_profile
from adapter.sizing.parts import resolve_dims
from adapter.sizing.tripod import (
    TRIPOD_CLEARANCE_MM,
    MassPoint,
    centre_of_mass,
    rig_points,
    up_direction,
)
from tests.conftest import MI_A2

pytestmark = pytest.mark.cad


def _mesh(m: manifold3d.Manifold) -> trimesh.Trimesh:
    g = m.to_mesh()
    return trimesh.Trimesh(np.asarray(g.vert_properties)[:, :3], np.asarray(g.tri_verts))


@pytest.fixture(scope="module")
def built(mi_a2):
    return mi_a2.built


def test_both_tripod_checks_pass_on_the_mi_a2_and_are_in_its_gate(mi_a2):
    by_name = {c.name: c for c in mi_a2.gate.checks}
    for name in ("assembly.tripod_socket", "assembly.tripod_balance"):
        assert by_name[name].passed, by_name[name].line()
    assert by_name["assembly.tripod_balance"].number < 5.0


def test_the_socket_is_under_the_contact_plane_clear_of_every_part_by_the_clearance():
    d = resolve(load_profile(MI_A2))
    dims = resolve_dims(d)
    t = dims.cradle.tripod
    up = up_direction(d)
    lowest = min(float(p @ up) for p in rig_points(dims.cradle, dims.arms))
    assert t.socket_mm @ up == pytest.approx(lowest - TRIPOD_CLEARANCE_MM)
    assert np.allclose(t.tripod2phone[:3, 2], up)
    assert t.genus == 1


def test_subject_along_the_baseline_turns_the_socket_onto_the_baseline():
    loaded = load_profile(MI_A2, overrides=["targets.subject_along=baseline"])
    d = resolve(loaded)
    up = up_direction(d)
    assert up[2] > 0.9 and abs(up[0]) > 0.05  # the cameras sit at different x
    t = resolve_dims(d).cradle.tripod
    assert np.allclose(t.tripod2phone[:3, 2], up)


def test_the_socket_sits_under_the_estimated_centre_and_the_mesh_agrees(built):
    from adapter.gate.tripod import balance, rig_masses

    t = built.dims.cradle.tripod
    _, com = centre_of_mass(t.masses)
    r = com - t.socket_mm
    assert np.linalg.norm(r - (r @ t.up_vec) * t.up_vec) < 1.0
    total, offset, moment = balance(t, rig_masses(built))
    assert 200 < total < 360  # a 166 g phone, about 134 g of PLA, the glass and the nut
    assert offset < 5.0
    assert moment == pytest.approx(total * 1e-3 * 9.81 * offset * 1e-3)


def test_a_heavy_far_phone_fails_the_balance(built):
    from adapter.gate.tripod import balance_check, rig_masses

    t = built.dims.cradle.tripod
    masses = [m for m in rig_masses(built) if m.name != "phone"]
    masses.append(MassPoint("phone", 400.0, (0.0, -120.0, 0.0)))
    check = balance_check(t, masses)
    assert not check.passed and check.number > 15


def test_a_cradle_without_its_foot_fails_the_socket_check(built):
    from adapter.cad.validity import to_manifold
    from adapter.gate.tripod import socket_check, socket_findings

    t = built.dims.cradle.tripod
    cradle = to_manifold(built.meshes["cradle"])
    z = t.socket_mm[2] + t.foot_height_mm + 1.0
    cut = manifold3d.Manifold.cube((400, 400, 100)).translate((-200, -200, z - 100))
    footless = _mesh(cradle - cut)
    others = {n: m for n, m in built.placed_meshes(5.0).items() if n != "cradle"}
    found = socket_findings(t, footless, others)
    check = socket_check(t, found)
    assert not check.passed
    assert found.lowest_other_mm < 0  # the back arm now hangs below the head's plane
    assert found.nut_overlap_mm3 == 0 and max(found.held.values()) <= 0.5  # nothing holds it


def test_a_filled_slot_and_a_thin_wall_fail_the_socket_check(built):
    from adapter.cad.validity import to_manifold
    from adapter.gate.tripod import socket_findings

    t = built.dims.cradle.tripod
    cradle = to_manifold(built.meshes["cradle"])
    others = {n: m for n, m in built.placed_meshes(0.0).items() if n != "cradle"}
    ok = socket_findings(t, built.meshes["cradle"], others)
    assert not ok.failures()
    # plug the slot outside the nut's seat: the way in is blocked, the nut still fits
    r = t.slot_width_mm / 3**0.5
    end = t.foot_x_mm[1] if t.slot_dir_x > 0 else t.foot_x_mm[0]
    xs = sorted((t.slot_dir_x * (r + 1.0), end))
    z0, z1 = t.slot_z_mm
    plug = (
        manifold3d.Manifold.cube((xs[1] - xs[0], t.slot_width_mm, z1 - z0))
        .translate((xs[0], -t.slot_width_mm / 2, z0))
        .transform(t.tripod2phone[:3, :4])
    )
    plugged = socket_findings(t, _mesh(cradle + plug), others)
    assert plugged.path_overlap_mm3 > 1.0 and plugged.nut_overlap_mm3 <= 1e-3
    # shave 2 mm off the foot's side: the wall round the nut's flats is too thin
    y_face = t.socket_mm[1] + t.foot_half_y_mm
    shave = manifold3d.Manifold.cube((400, 10, 400)).translate((-200, y_face - 2.0, -200))
    thin = socket_findings(t, _mesh(cradle - shave), others)
    assert thin.wall_missing_mm3 > 1.0
    assert any("wall" in f for f in thin.failures())


def test_the_library_profiles_give_masses_or_the_schema_estimates_them():
    from adapter.sizing.tripod import phone_mass_g

    d = resolve(load_profile(MI_A2))
    assert phone_mass_g(d) == pytest.approx(158.7 * 75.4 * 7.3e-3 * 2.0)
    heavy = resolve(load_profile(MI_A2, overrides=["phone.mass_g=166"]))
    assert phone_mass_g(heavy) == 166.0


def test_replacing_the_up_direction_moves_the_contact_plane_check(built):
    from adapter.gate.tripod import socket_findings

    t = built.dims.cradle.tripod
    tilted = replace(t, up=(0.0, np.sin(0.2), np.cos(0.2)))
    others = {n: m for n, m in built.placed_meshes(0.0).items() if n != "cradle"}
    found = socket_findings(tilted, built.meshes["cradle"], others)
    assert found.contact_area_mm2 < 150 or found.contact_tilt_deg > 0.1


def test_a_back_camera_at_the_bed_edge_builds_without_a_mount_and_says_why(built):
    """Five of 150 random buildable phones (seed 3) leave the web no room beside the back
    carriage: sizing gives no mount (no refusal), the gate reports why (advisory)."""
    from adapter.sizing.tripod import NoRoomForMount, tripod_dims

    d = resolve(load_profile(MI_A2))
    dims = resolve_dims(d)
    back = dims.arms["back"]
    # the bed side on the back camera's side, its wall just past the carriage
    x = d.cameras["back"].centre_mm[0] + back.carriage_half_x_mm + 1.0 - dims.cradle.wall_mm
    crowded = replace(dims.cradle, bed_side=1.0, inner_half_x_mm=x)
    with pytest.raises(NoRoomForMount, match="no room"):
        tripod_dims(d, crowded, {**dims.arms, "back": back})
    from adapter.gate.tripod import tripod_checks

    c = replace(built.dims.cradle, tripod=None, tripod_refusal="no room here")
    (check,) = tripod_checks(replace(built, dims=replace(built.dims, cradle=c)))
    assert not check.passed and check.advisory and "no room here" in check.detail

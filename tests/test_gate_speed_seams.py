"""The faster forms of the gate's, the scenes' and the exports' steps against the plain ones
they replaced: the stray view's rays cast in a batch against each obstacle's box, the parts'
solids converted once and moved, one point classifier per solid, the STEP assembly on shared
handles."""

from __future__ import annotations

import manifold3d
import numpy as np
import pytest

from adapter.cad.validity import interference_failures, to_manifold
from adapter.gate.occlusion import LENS_CLEARANCE_MM
from adapter.gate.stray import STRAY_REACH_MM, pixel_directions, stray_view
from analysis.render import mirror_hit
from analysis.rig import CameraPose, MirrorPose

pytestmark = pytest.mark.cad


def _per_ray(camera, mirror, obstacles) -> int:
    """The stray view's blocked count as it was first written: every ray off the mirror cast
    at every obstacle until one is hit."""
    dirs = pixel_directions(camera)
    on_mirror, _, _ = mirror_hit(camera.centre_mm, dirs, mirror)
    blocked = 0
    for d in dirs[~on_mirror]:
        start = (camera.centre_mm + LENS_CLEARANCE_MM * d).tolist()
        end = (camera.centre_mm + STRAY_REACH_MM * d).tolist()
        blocked += any(s.ray_cast(start, end) for s in obstacles)
    return blocked


def test_the_batched_stray_view_counts_what_each_ray_cast_counts():
    camera = CameraPose("c", np.eye(4), 100.0, 80.0, 640, 480)  # looks along +z
    pose = np.eye(4)
    pose[:3, 1], pose[:3, 2], pose[:3, 3] = (0, -1, 0), (0, 0, -1), (5, 0, 10)
    mirror = MirrorPose("m", pose, 10.0, 20.0)
    rng = np.random.default_rng(7)
    obstacles = [  # overlapping boxes, one behind the camera (its box meets no ray)
        manifold3d.Manifold.cube(list(rng.uniform(5, 30, 3))).translate(list(t))
        for t in rng.uniform(-40, 40, (6, 3)) + (0, 0, 30)
    ] + [manifold3d.Manifold.cube([5.0, 5.0, 5.0]).translate([0.0, 0.0, -20.0])]
    view = stray_view(camera, mirror, obstacles)
    assert 0 < view.adapter < view.rays - view.mirror  # some rays blocked, some stray
    assert view.adapter == _per_ray(camera, mirror, obstacles)


def test_the_parts_solids_are_converted_once_and_placed_like_their_meshes(mi_a2):
    built = mi_a2.built
    assert built.manifold("cradle") is built.manifold("cradle")
    travel = built.design.slider_travel_mm
    solids = built.placed_manifolds(travel)
    for name, mesh in built.placed_meshes(travel).items():
        plain = to_manifold(mesh)
        assert solids[name].volume() == pytest.approx(plain.volume(), rel=1e-6), name
        assert solids[name].bounding_box() == pytest.approx(plain.bounding_box(), abs=1e-4)
        assert solids[name].genus() == plain.genus()


def test_a_replaced_mesh_is_converted_anew(mi_a2):
    import dataclasses

    built = mi_a2.built
    before = built.manifold("arm_front").volume()
    small = built.meshes["arm_front"].copy()
    small.apply_scale(0.5)
    other = dataclasses.replace(built, meshes={**built.meshes, "arm_front": small})
    assert other.manifold("arm_front").volume() == pytest.approx(before / 8, rel=1e-6)
    other.meshes["arm_front"] = built.meshes["arm_front"]
    assert other.manifold("arm_front").volume() == pytest.approx(before, rel=1e-6)


def test_interference_converts_each_mesh_once_and_finds_each_overlap():
    import trimesh

    boxes = {
        n: trimesh.creation.box(
            (10, 10, 10), transform=trimesh.transformations.translation_matrix(t)
        )
        for n, t in (("a", (0, 0, 0)), ("b", (8, 0, 0)), ("c", (0, 9, 0)), ("far", (99, 0, 0)))
    }
    found = {f.split(": ")[0]: f.split(": ")[1] for f in interference_failures(boxes, "here")}
    assert {k: float(v.split()[0]) for k, v in found.items()} == pytest.approx(
        {  # overlaps of 2 x 10, 10 x 1 and 2 x 1 mm, 10 mm deep; "far" meets nothing
            "interference-a-b-here": 200.0,
            "interference-a-c-here": 100.0,
            "interference-b-c-here": 20.0,
        }
    )


def test_one_classifier_per_solid_answers_like_is_inside():
    from build123d import Box, Cylinder

    from adapter.report.scene import InsideTest

    solid = Box(20, 20, 20) - Cylinder(4, 30)
    inside = InsideTest(solid)
    rng = np.random.default_rng(3)
    points = [*rng.uniform(-12, 12, (40, 3)), (10.0, 0.0, 0.0), (4.0, 0.0, 0.0), (0, 0, 0)]
    assert [inside(p) for p in points] == [solid.is_inside(tuple(p)) for p in points]
    assert inside((10.0, 0.0, 0.0)) and not inside((0.0, 0.0, 0.0))  # on a face; in the hole


def test_the_step_assembly_leaves_its_parts_as_they_were(tmp_path):
    from build123d import Box, Pos

    from adapter.cad.export import write_step

    parts = [Pos(30 * i, 0, 0) * Box(10, 10, 10) for i in range(2)]
    for i, p in enumerate(parts):
        p.label = f"part_{i}"
    write_step(parts, tmp_path / "a.step")
    write_step(parts, tmp_path / "b.step")
    assert [(p.parent, p.label) for p in parts] == [(None, "part_0"), (None, "part_1")]
    text = (tmp_path / "a.step").read_text()
    assert "PRODUCT('part_0'" in text and "PRODUCT('part_1'" in text
    assert (tmp_path / "a.step").read_bytes() == (tmp_path / "b.step").read_bytes()


def test_the_mirror_pose_is_the_joint_of_the_placed_part(mi_a2):
    from adapter.cad.arm import JOINT_LABEL, joint_matrix, reflecting_plane_pose

    built = mi_a2.built
    for name, arm in built.arms.items():
        for off in (-built.design.slider_travel_mm, 0.0, 1.7):
            placed = joint_matrix(arm.placed(off).joints[JOINT_LABEL].location)
            assert np.allclose(reflecting_plane_pose(arm, off), placed, atol=1e-12), (name, off)


def _3mf_model_lines(parts) -> str:
    """The 3MF model's vertex and triangle lines written a line at a time (the first writer)."""
    out = []
    for _, mesh in parts:
        out += [
            f'     <vertex x="{x:.6f}" y="{y:.6f}" z="{z:.6f}"/>\n' for x, y, z in mesh.vertices
        ]
        out += [f'     <triangle v1="{a}" v2="{b}" v3="{c}"/>\n' for a, b, c in mesh.faces]
    return "".join(out)


def test_the_3mf_text_is_the_line_at_a_time_text_and_reads_back(tmp_path):
    import zipfile

    import trimesh

    from adapter.cad.export import read_3mf_objects, write_3mf

    ball = trimesh.creation.icosphere(3)
    ball.vertices = ball.vertices * 40 + np.random.default_rng(5).normal(
        0, 1, (len(ball.vertices), 3)
    )
    ball.vertices[0] = (-0.0, -4e-7, 123456.5)  # a negative zero, a rounding to -0, a large value
    parts = [("ball", ball), ("box", trimesh.creation.box((3, 4, 5)))]
    write_3mf(parts, tmp_path / "p.3mf")
    model = zipfile.ZipFile(tmp_path / "p.3mf").read("3D/3dmodel.model").decode()
    lines = [ln + "\n" for ln in model.splitlines() if "<vertex " in ln or "<triangle " in ln]
    assert "".join(lines) == _3mf_model_lines(parts)
    back = read_3mf_objects(tmp_path / "p.3mf")
    for name, mesh in parts:
        assert np.allclose(back[name].vertices, mesh.vertices, atol=5e-7)
        assert np.array_equal(back[name].faces, mesh.faces)


def test_a_3mf_vertex_without_a_number_is_refused(tmp_path):
    import zipfile

    import trimesh

    from adapter.cad.export import read_3mf_objects, write_3mf

    write_3mf([("box", trimesh.creation.box())], tmp_path / "p.3mf")
    model = zipfile.ZipFile(tmp_path / "p.3mf").read("3D/3dmodel.model").decode()
    with zipfile.ZipFile(tmp_path / "bad.3mf", "w") as z:
        z.writestr("3D/3dmodel.model", model.replace(' y="', ' w="', 1))
    with pytest.raises(ValueError, match="'box': a vertex without 3 numbers"):
        read_3mf_objects(tmp_path / "bad.3mf")


def test_a_part_volume_is_computed_once_per_solid(mi_a2):
    import dataclasses

    from build123d import Box

    built = mi_a2.built
    assert built.volume_mm3("cradle") == pytest.approx(built.cradle.volume, rel=1e-12)
    other = dataclasses.replace(built)
    assert other.volume_mm3("cradle") == built.volume_mm3("cradle")
    other.cradle = Box(10, 10, 10)  # a solid replaced after a first question
    assert other.volume_mm3("cradle") == pytest.approx(1000.0)


def _cast_each(solid, starts, ends) -> np.ndarray:
    return np.array(
        [bool(solid.ray_cast(a.tolist(), b.tolist())) for a, b in zip(starts, ends, strict=True)]
    )


@pytest.mark.parametrize("spread_mm", [2.0, 30.0])
def test_segments_clipped_to_their_hull_meet_what_the_whole_solid_meets(spread_mm):
    """A fan of segments (a camera's rays to an aperture) against a solid of several pieces,
    one with a hole: clipped to the fan's hull or not, the same segments are blocked."""
    from adapter.gate.occlusion import CLIP_MIN_SEGMENTS, clipped_to_hull, segments_blocked

    ring = manifold3d.Manifold.cylinder(4.0, 6.0) - manifold3d.Manifold.cylinder(4.0, 3.0)
    solid = (
        manifold3d.Manifold.cube([40.0, 3.0, 3.0]).translate([-20.0, 9.0, 20.0])
        + ring.translate([5.0, -4.0, 28.0])
        + manifold3d.Manifold.cube([3.0, 3.0, 60.0]).translate([-60.0, 0.0, 0.0])  # off the fan
    )
    rng = np.random.default_rng(int(spread_mm))
    ends = np.column_stack([rng.uniform(-spread_mm, spread_mm, (2, 900)).T, np.full(900, 50.0)])
    ends = ends * [5.0, 5.0, 1.0] if spread_mm < 10 else ends
    starts = np.zeros_like(ends) + [0.0, 0.0, 0.5]
    assert len(starts) >= CLIP_MIN_SEGMENTS
    plain = _cast_each(solid, starts, ends)
    assert 0 < plain.sum() < len(plain)
    assert np.array_equal(segments_blocked(solid, starts, ends), plain)
    pieces = clipped_to_hull(solid, starts, ends)
    assert 1 <= len(pieces) <= 2  # the far bar is not in the fan's hull
    assert sum(p.volume() for p in pieces) < solid.volume()


def test_a_fan_that_meets_nothing_clips_the_solid_away():
    from adapter.gate.occlusion import clipped_to_hull, segments_blocked

    solid = manifold3d.Manifold.cube([10.0, 10.0, 10.0]).translate([30.0, 0.0, 0.0])
    rng = np.random.default_rng(1)
    ends = np.column_stack([rng.uniform(-5, 5, (2, 100)).T, np.full(100, 40.0)])
    starts = np.zeros_like(ends)
    assert clipped_to_hull(solid, starts, ends) == []
    assert not segments_blocked(solid, starts, ends).any()
    flat = np.column_stack([rng.uniform(-5, 5, 100), np.zeros(100), np.full(100, 40.0)])
    assert len(clipped_to_hull(solid, starts, flat)) == 1  # no volume spanned: the whole solid

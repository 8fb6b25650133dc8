"""CAD parts over every profile in phones/ and the schema-range extremes: valid solids, the
mirror pose read back off the built geometry, mesh validity and genus, no interference and
clear ray bundles at both slider ends, the slider engaging its rail, fits, keep-outs, walls."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from cad_profiles import EXTREMES, PHONES, write_extreme

from adapter.cad.arm import JOINT_LABEL, reflecting_plane_pose, seat_pose_from_brep
from adapter.cad.assembly import PRINTED_PARTS, build_parts, tessellate_all
from adapter.cad.export import transformed
from adapter.cad.geom import rounded_rectangle
from adapter.cad.stages import part_failures
from adapter.cad.validity import genus, intersection_volume
from adapter.design import CAMERA_NAMES, resolve
from adapter.profile import load_profile
from adapter.sizing.parts import CLAMP_MAX_OFFSET_FRACTION, KEEP_OUT_MARGIN_MM
from tests.conftest import gate_without_stiffness

CASES = [p.stem for p in PHONES] + sorted(EXTREMES)
PROBE_MM = 0.05


def _probe(centre, axes=None, size=(PROBE_MM, PROBE_MM, PROBE_MM)) -> trimesh.Trimesh:
    """A small box centred at `centre` with edges along `axes` (rows) and the given sizes."""
    m = np.eye(4)
    m[:3, :3] = np.eye(3) if axes is None else np.asarray(axes, float).T
    m[:3, 3] = centre
    return trimesh.creation.box(extents=size, transform=m)


def _inside(mesh: trimesh.Trimesh, point) -> bool:
    probe = _probe(point)
    return intersection_volume(probe, mesh) > 0.99 * probe.volume


def _outside(mesh: trimesh.Trimesh, point) -> bool:
    return intersection_volume(_probe(point), mesh) < 1e-12


pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def extremes_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("profiles")


@pytest.fixture(scope="module", params=CASES)
def phone_build(request, builds, extremes_dir):
    """The case's build and gate, made once per session (tests.conftest.BuildCache)."""
    name = request.param
    path = (
        next(p for p in PHONES if p.stem == name)
        if name not in EXTREMES
        else write_extreme(name, extremes_dir)
    )
    return builds.get(path)


@pytest.fixture(scope="module")
def built(phone_build):
    return phone_build.built


def test_parts_are_one_valid_solid_each(built):
    for n in (*PRINTED_PARTS, "phone_dummy"):
        s = built.solid(n)
        assert s.is_valid, n
        assert len(s.solids()) == 1, n
        assert s.volume > 0, n


@pytest.mark.parametrize("camera", CAMERA_NAMES)
def test_reflecting_plane_read_back_matches_design(built, camera):
    arm = built.arms[f"arm_{camera}"]
    mirror, cam = built.design.mirrors[camera], built.design.cameras[camera]
    t = built.design.slider_travel_mm
    assert JOINT_LABEL in arm.part.joints
    for off in (-t, 0.0, t):
        want = mirror.mirror2phone(off, cam.axis)
        centre, normal = seat_pose_from_brep(arm, off)  # the seat face's own B-rep
        assert np.allclose(centre, want[:3, 3], atol=1e-6), (off, centre, want[:3, 3])
        assert np.allclose(normal, want[:3, 2], atol=1e-9), (off, normal, want[:3, 2])
        pose = reflecting_plane_pose(arm, off)  # the joint the design gate reads
        assert np.allclose(pose[:3, 3], want[:3, 3], atol=1e-6)
        assert np.allclose(pose[:3, :3], want[:3, :3], atol=1e-9)
    # the datum pads touch the glass's front face: the reflecting plane itself for a
    # first-surface mirror, the glass thickness in front of it for a back-surface one
    refl = arm.dims.mirror_in_k
    want_n = mirror.thickness_mm if mirror.kind == "back_surface" else 0.0
    assert len(arm.datum_faces) == 3
    for face in arm.datum_faces:
        c = np.array(tuple(face.center()))
        n = np.array(tuple(face.normal_at(face.center())))
        assert np.allclose(n, -refl[:3, 2], atol=1e-9)
        assert np.dot(c - refl[:3, 3], refl[:3, 2]) == pytest.approx(want_n, abs=1e-9)


def test_printed_meshes_valid_with_designed_genus(phone_build):
    built, meshes = phone_build.built, phone_build.meshes
    assert part_failures(built, meshes) == []
    for n in PRINTED_PARTS:
        assert genus(meshes[n]) == built.genus(n), n
        assert meshes[n].bounds[0][2] == pytest.approx(0.0, abs=1e-9), n


def test_every_library_phone_passes_its_whole_gate(phone_build):
    """phones/*.yaml are the profiles users print: each meets its own targets as built."""
    if phone_build.design.name in EXTREMES:
        pytest.skip("schema-range profiles must build, not meet a phone's targets")
    gate = phone_build.gate  # run on the print meshes' validity, as `build` runs it
    assert {c.name for c in gate.checks} >= {"print.parts", "assembly.interference"}
    assert gate.passed, gate.failures()


def test_no_interference_and_views_clear_at_both_slider_ends(phone_build):
    checks = {c.name: c for c in phone_build.gate.checks}
    for name in ("assembly.interference", "occlusion.front", "occlusion.back"):
        assert checks[name].passed, checks[name].line()


def test_front_and_back_arms_are_the_same_shape(built):
    f, b = built.arms["arm_front"], built.arms["arm_back"]
    assert f.volume_mm3 == pytest.approx(b.volume_mm3, rel=1e-6)
    assert built.genus("arm_front") == built.genus("arm_back")


@pytest.mark.parametrize("camera", CAMERA_NAMES)
def test_slider_rides_on_its_rail(built, camera):
    """Along the travel, the rail's axis lies in the cradle and in the carriage's cavity, and
    the carriage's wall beside it is solid arm."""
    arm = built.arms[f"arm_{camera}"]
    d = arm.dims
    yc = sum(d.rail_y_mm) / 2
    z_mid = sum(d.z_carriage_mm) / 2
    for off in (-d.travel_mm, 0.0, d.travel_mm):
        placed = built.placed_meshes(off, with_phone=False)
        k2p = d.k2phone
        rail_pt = (k2p @ np.array([0.0, yc, z_mid + off, 1.0]))[:3]
        wall_pt = (k2p @ np.array([0.0, d.cavity_y_mm[0] - d.clamp.wall_mm / 2, z_mid + off, 1.0]))[
            :3
        ]
        assert _inside(placed["cradle"], rail_pt), off
        assert _outside(placed[f"arm_{camera}"], rail_pt), off
        assert _inside(placed[f"arm_{camera}"], wall_pt), off


def test_cradle_fits_the_body(built):
    d, c = built.design, built.dims.cradle
    clearance = d.fits.phone_clearance_mm
    assert c.inner_half_x_mm == pytest.approx(d.body_width_mm / 2 + clearance)
    assert c.inner_half_z_mm == pytest.approx(d.body_thickness_mm / 2 + clearance)
    assert c.inner_y_max_mm == pytest.approx(clearance)
    if d.body_corner_radius_mm > 0:
        assert c.inner_radius_mm == pytest.approx(d.body_corner_radius_mm + clearance)
    # the side walls hold the body: just past the body's edge (beyond the clearance) is cradle
    mesh = built.meshes["cradle"]
    for s in (-1, 1):
        edge = "+x" if s > 0 else "-x"
        free = [
            y
            for y in np.linspace(-c.length_mm + c.wall_mm, -d.body_corner_radius_mm - 1, 7)
            if all(
                not (z.span_mm[0] - 2 < y < z.span_mm[1] + 2) for z in d.keep_out if z.edge == edge
            )
            and abs(y - c.clamp_y_mm) > c.clamp.boss_half_y_mm
        ]
        for y in free:
            assert _inside(mesh, (s * (c.inner_half_x_mm + c.wall_mm / 2), y, 0.0)), (edge, y)
            assert _outside(mesh, (s * (c.inner_half_x_mm - PROBE_MM), y, 0.0)), (edge, y)


def test_keep_out_zones_are_free(built):
    d, c = built.design, built.dims.cradle
    mesh = built.meshes["cradle"]
    depth = c.wall_mm + 1.0
    for zone in d.keep_out:
        lo, hi = zone.span_mm
        if zone.edge in ("+x", "-x"):
            if hi < -c.length_mm:
                continue
            s = 1.0 if zone.edge == "+x" else -1.0
            x0, x1 = sorted((s * d.body_width_mm / 2, s * (d.body_width_mm / 2 + depth)))
            box = trimesh.creation.box(
                bounds=[
                    (x0, max(lo, -c.length_mm), -d.body_thickness_mm / 2),
                    (x1, hi, d.body_thickness_mm / 2),
                ]
            )
        elif zone.edge == "+y":
            box = trimesh.creation.box(
                bounds=[(lo, 0.0, -d.body_thickness_mm / 2), (hi, depth, d.body_thickness_mm / 2)]
            )
        else:
            continue
        assert intersection_volume(box, mesh) <= 1e-3, zone.name


def test_walls_at_least_the_minimum(built):
    d = built.design
    w = d.wall_thickness_mm
    c = built.dims.cradle
    assert c.wall_mm >= w
    assert c.plate_z_mm[1] - c.inner_half_z_mm >= w - 1e-9
    assert -c.plate_z_mm[0] - c.inner_half_z_mm >= w - 1e-9
    for n in CAMERA_NAMES:
        a = built.dims.arms[n]
        assert a.seat_n_mm - a.rear_n_mm >= w - 1e-9  # seat plate
        assert a.rim_half_mm - a.pocket_half_mm >= w - 1e-9  # rim
        # the lips are tabs with their own thickness (thin on purpose: they shade the mirror)
        assert a.lip_top_n_mm - a.lip_under_n_mm == pytest.approx(d.mirror_lip_thickness_mm)
        assert a.carriage_half_x_mm - a.cavity_half_x_mm >= w - 1e-9
        assert a.web_half_y_mm * 2 >= w
        # on the geometry: behind the seat (off the flexures) there is at least a wall of
        # solid arm
        m = a.mirror_in_k
        u_off = max(f.u_mm[1] + f.slot_mm for f in a.mount.flexures)  # off the flexures
        q = m[:3, 3] + a.seat_n_mm * m[:3, 2] + (u_off + a.pocket_half_mm) / 2 * m[:3, 0]
        probe = _probe(q - (w / 2) * m[:3, 2], m[:3, :3].T, (0.1, 0.1, w - 0.02))
        assert intersection_volume(probe, built.meshes[f"arm_{n}"]) > 0.99 * probe.volume


def test_lips_cover_at_most_the_lip_width(built):
    d = built.design
    for n in CAMERA_NAMES:
        a = built.dims.arms[n]
        covered = d.mirrors[n].side_mm / 2 - a.lip_inner_half_mm
        assert covered == pytest.approx(d.mirror_lip_mm)
        assert covered <= 1.5


def test_seat_faces_up_when_printed(built):
    for n in CAMERA_NAMES:
        arm = built.arms[f"arm_{n}"]
        m = built.part2print(f"arm_{n}")
        normal = m[:3, :3] @ arm.dims.mirror_in_k[:3, 2]
        assert normal[2] > 0


def test_cradle_prints_on_its_bed_side_with_the_rail_webs_on_the_bed(built):
    m = built.part2print("cradle")
    mesh = transformed(built.meshes["cradle"], m)
    assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    for n in CAMERA_NAMES:
        a = built.dims.arms[n]
        yc = sum(a.rail_y_mm) / 2
        for z in a.rail_z_mm:
            end = m @ a.k2phone @ np.array([a.web_x_end_mm, yc, z, 1.0])
            assert end[2] == pytest.approx(0.0, abs=1e-9), n


@pytest.mark.parametrize(
    "overrides, path",
    [
        (["design.mirror.side_mm=10", "design.mount.flexure_slot_mm=2"], "design.mirror.side_mm"),
        (
            [
                "design.mirror.side_mm=60",
                "design.mirror.angle_deg=30",
                "design.mirror.distance_mm=40",
            ],
            "phone.keep_out",
        ),
        (["design.mirror.side_mm=60", "design.mirror.angle_deg=30"], "design.mirror.distance_mm"),
        (["design.fasteners.screw_length_mm=5"], "design.fasteners.screw_length_mm"),
    ],
)
def test_sizes_that_cannot_be_met_raise_a_clear_profile_error(overrides, path):
    from adapter.errors import ProfileError
    from adapter.sizing.parts import resolve_dims

    design = resolve(load_profile(PHONES[0].parent / "mi_a2.yaml", overrides))
    with pytest.raises(ProfileError) as info:
        resolve_dims(design)
    assert info.value.problems[0].path == path


def test_views_crossing_over_the_other_arm_fail_the_bundle_check():
    """At beta = 30 deg the Mi A2's two reflected views fold back across the phone and hit the
    other arm: the build must refuse rather than export."""
    design = resolve(load_profile(PHONES[0].parent / "mi_a2.yaml", ["design.mirror.angle_deg=30"]))
    b = build_parts(design)
    tessellate_all(b)
    checks = {c.name: c for c in gate_without_stiffness(b).checks}  # its occlusion is read
    assert not checks["occlusion.back"].passed
    assert checks["occlusion.back"].number > 0  # a share of the common view, named
    assert checks["occlusion.back"].detail.startswith("blocked by ")


@pytest.mark.parametrize("camera", CAMERA_NAMES)
def test_rail_ticks_every_pitch_over_the_travel(built, camera):
    d = built.dims.arms[camera]
    design = built.design
    n = int(np.floor(design.slider_travel_mm / design.slider_tick_pitch_mm + 1e-9))
    z = np.array(d.tick_z_mm)
    assert len(z) == 2 * n + 1
    assert np.allclose(np.diff(z), design.slider_tick_pitch_mm)
    # tick 0 is where the carriage's lower end sits at the design b_m
    assert z[d.tick_zero_index] == pytest.approx(d.z_carriage_mm[0])
    mesh = built.meshes["cradle"]
    # the lines are cut into the rail's screw-side face (its top as printed), across the strip
    # between the face's -Y edge and the stop groove
    x_face = -d.web_dir_x * (d.rail_half_x_mm - d.tick_depth_mm / 2)
    y_strip = (d.rail_y_mm[0] + (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2 - d.stop.half_y_mm) / 2
    for k in (0, d.tick_zero_index, len(z) - 1):
        line = (d.k2phone @ np.array([x_face, y_strip, z[k], 1.0]))[:3]
        assert _outside(mesh, line), k
    assert d.tick_width_mm >= 0.45 and d.tick_depth_mm >= 0.4  # a 0.4 mm nozzle's line, 2 layers
    if len(z) > 1:
        between = (z[0] + z[1]) / 2
        solid = (d.k2phone @ np.array([x_face, y_strip, between, 1.0]))[:3]
        assert _inside(mesh, solid)


def test_clamp_holes_match_the_fasteners(built):
    """The arm's clamp screw hole (along X_K at the clamp height, on the side away from the
    web) is the screw's clearance size, and the nut slot or insert hole is there; the shoe
    under the hole is solid (the screw presses it, not the rail)."""
    f = built.design.fasteners
    for camera in CAMERA_NAMES:
        d = built.dims.arms[camera]
        mesh = built.meshes[f"arm_{camera}"]
        yc = sum(d.rail_y_mm) / 2
        out = -d.web_dir_x
        c = d.clamp
        # the plain screw hole's span in clamp x (none where an insert meets the shoe's slot)
        x_ins = c.boss_length_mm - f.insert_length_mm
        if d.shoe is None:
            span = (0.0, c.wall_mm)  # the carriage wall
        elif f.clamp == "nut":
            span = (c.nut_slot_x_mm[1], c.boss_length_mm)  # the boss past the nut
        else:
            span = (d.shoe.back_slot_x_mm[1], x_ins) if x_ins > d.shoe.back_slot_x_mm[1] else None
        if d.shoe is not None:
            x_shoe = out * (d.cavity_half_x_mm + d.shoe.thickness_mm / 2)
            assert _inside(mesh, (x_shoe, yc, d.clamp_z_mm))
        if span is not None:
            x_wall = out * (d.cavity_half_x_mm + sum(span) / 2)
            r_in = f.screw_clearance_hole_mm / 2 - 0.1
            r_out = f.screw_clearance_hole_mm / 2 + 0.1
            assert _outside(mesh, (x_wall, yc + r_in, d.clamp_z_mm))
            assert _inside(mesh, (x_wall, yc + r_out, d.clamp_z_mm))
        if f.clamp == "nut":
            x_nut = out * (d.cavity_half_x_mm + sum(d.clamp.nut_slot_x_mm) / 2)
            assert _outside(mesh, (x_nut, yc + f.nut_across_flats_mm / 2 - 0.1, d.clamp_z_mm))
        else:
            x_ins = out * (d.cavity_half_x_mm + d.clamp.boss_length_mm - f.insert_length_mm / 2)
            assert _outside(mesh, (x_ins, yc + f.insert_hole_mm / 2 - 0.1, d.clamp_z_mm))
            assert _inside(mesh, (x_ins, yc + f.insert_hole_mm / 2 + 0.1, d.clamp_z_mm))


@pytest.mark.parametrize("camera", CAMERA_NAMES)
def test_mirror_glass_sits_in_its_pocket_with_the_fit_clearance(built, camera):
    """The glass (side x side x thickness, its front face on the datum pads, against the -v end
    wall) fits the pocket at both slider ends touching only the springs, which it pushes down by
    the preload and the thickness tolerance; grown across u by 0.9 of the clearance it still
    fits, grown past the clearance it does not."""
    mirror = built.design.mirrors[camera]
    cam = built.design.cameras[camera]
    c = built.design.fits.mirror_pocket_clearance_mm
    t = built.design.slider_travel_mm
    mount = built.arms[f"arm_{camera}"].dims.mount
    tol = built.design.mount.glass_thickness_tolerance_mm
    n1 = mirror.thickness_mm if mirror.kind == "back_surface" else 0.0
    n0 = n1 - mirror.thickness_mm
    e = 1e-3

    def mirror_box(lo, hi, off: float) -> trimesh.Trimesh:
        g = trimesh.creation.box(bounds=[lo, hi])
        g.apply_transform(mirror.mirror2phone(off, cam.axis))
        return g

    def glass(grow: float, off: float) -> trimesh.Trimesh:
        h = mirror.side_mm / 2
        return mirror_box((-h - grow, -h + e, n0 + e), (h + grow, h, n1 - e), off)

    for off in (-t, t):
        arm = built.placed_meshes(off, with_phone=False)[f"arm_{camera}"]
        springs = [f for f in mount.flexures if f.role == "spring"]
        on_springs = 0.0
        for f in springs:
            lo, hi = f.zone()
            nub = mirror_box(lo, hi, off)
            got = trimesh.boolean.intersection([glass(0.0, off), nub, arm], engine="manifold")
            assert len(got.vertices) > 0, f.name  # the spring presses the glass
            on_springs += got.volume
            span = (got.vertices - mirror.mirror2phone(off, cam.axis)[:3, 3]) @ (
                mirror.mirror2phone(off, cam.axis)[:3, 2]
            )
            assert span.max() - span.min() == pytest.approx(tol + mount.preload_mm, abs=2e-3)
        assert intersection_volume(glass(0.0, off), arm) == pytest.approx(on_springs, abs=1e-3)
        assert intersection_volume(glass(0.9 * c, off), arm) == pytest.approx(on_springs, abs=1e-3)
        assert intersection_volume(glass(c + 0.05, off), arm) > on_springs + 1e-3


def test_phone_clamp_is_clear_of_keep_outs_and_view_cuts(built):
    """The cradle's phone clamp: its boss clear of the keep-out zones on its edge (with their
    margin) and below the rounded corner; where a plate is cut back for a view, the boss stays
    inside the side wall's band (whole walls round the nut); its screw near the mid-plane;
    the screw's clearance hole goes through the side wall there."""
    d, c = built.design, built.dims.cradle
    cl, y, z = c.clamp, c.clamp_y_mm, c.clamp_z_mm
    side = -c.bed_side
    edge = "+x" if side > 0 else "-x"
    for zone in d.keep_out:
        if zone.edge == edge:
            assert (
                y + cl.boss_half_y_mm < zone.span_mm[0] - KEEP_OUT_MARGIN_MM
                or y - cl.boss_half_y_mm > zone.span_mm[1] + KEEP_OUT_MARGIN_MM
            ), zone.name
    assert y + cl.boss_half_y_mm <= -d.body_corner_radius_mm + 1e-9
    assert abs(z) <= CLAMP_MAX_OFFSET_FRACTION * d.body_thickness_mm + 1e-9
    for cut in c.view_cuts:
        if cut.y_start_mm < y + cl.boss_half_y_mm + c.wall_mm - 1e-9:
            assert cut.sign * (z + cut.sign * cl.boss_half_z_mm) <= c.inner_half_z_mm + 1e-9
    mesh = built.meshes["cradle"]
    x_wall = side * (c.inner_half_x_mm + c.wall_mm / 2)
    r = d.fasteners.screw_clearance_hole_mm / 2
    assert _outside(mesh, (x_wall, y, z))
    assert _outside(mesh, (x_wall, y + r - 0.1, z))
    assert _inside(mesh, (x_wall, y + r + 0.2, z))


@pytest.mark.parametrize(
    ("w", "h", "r", "area"),
    [
        (10.5, 10.5, 5.25, np.pi * 5.25**2),  # a round lens ring: a circle
        (20.0, 10.0, 5.0, 10.0 * 10.0 + np.pi * 25.0),  # a stadium, both ways round
        (10.0, 20.0, 5.0, 10.0 * 10.0 + np.pi * 25.0),
        (20.0, 10.0, 2.0, 200.0 - (4 - np.pi) * 4.0),
        (20.0, 10.0, 0.0, 200.0),
    ],
)
def test_rounded_rectangle_handles_fully_rounded_ends(w, h, r, area):
    shape = rounded_rectangle(w, h, r)
    assert shape.area == pytest.approx(area, rel=1e-6)
    bb = shape.bounding_box()
    assert pytest.approx(w) == bb.size.X
    assert pytest.approx(h) == bb.size.Y
    with pytest.raises(ValueError):
        rounded_rectangle(w, h, min(w, h) / 2 + 0.01)


def test_cradle_carries_its_debossed_label(built):
    """The profile's digest (and name where it fits) is debossed into the tripod web's inner
    face (the cradle's top face as it prints): a blind cut `depth_mm` deep, only within the
    label's box on that face."""
    import dataclasses

    from adapter.cad.cradle import build_cradle

    c = built.dims.cradle
    lab = c.label
    if lab is None:  # the library phones all take one (tests/test_sizing.py)
        pytest.skip("the tripod web's face is too small or thin for the label at its font")
    assert built.design.profile_digest[:8] in " ".join(lab.lines)
    plain = build_cradle(dataclasses.replace(built.dims, cradle=dataclasses.replace(c, label=None)))
    removed = plain.volume - built.cradle.volume
    y0, z0, y1, z1 = lab.box_mm
    assert 0 < removed < (y1 - y0) * (z1 - z0) * lab.depth_mm
    # everything removed lies in the label's slab under the web's inner face
    xs = sorted((lab.face_x_mm - lab.into_x * 0.01, lab.face_x_mm + lab.into_x * lab.depth_mm))
    band = trimesh.creation.box(
        bounds=[(xs[0] - 0.01, y0 - 0.1, z0 - 0.1), (xs[1] + 0.01, y1 + 0.1, z1 + 0.1)]
    )
    from adapter.cad.export import tessellate

    assert intersection_volume(band, tessellate(plain)) - intersection_volume(
        band, built.meshes["cradle"]
    ) == pytest.approx(removed, rel=0.05)

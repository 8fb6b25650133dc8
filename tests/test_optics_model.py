"""The 3D optics model against independent computation (all randomness seeded)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from optics_helpers import explicit_visible, in_real_fov, on_mirror, random_motion

from analysis import paper
from analysis.layout import folded_mirror, paper_rig, phone_camera
from analysis.model import evaluate
from analysis.reflection import householder, reflect_points, virtual_camera
from analysis.rig import MirrorPose, Rig
from analysis.views import make_view

SCALARS = (
    "baseline_mm",
    "axis_angle_deg",
    "d_min_m",
    "d_min_free_m",
    "common_fov_pct",
    "segment_40cm_error_pct",
)
VIEW_SCALARS = (
    "alpha_virtual_deg",
    "inner_ray_deg",
    "outer_ray_deg",
    "across_deg",
    "image_fill_pct",
    "real_figure_plane_fov_deg",
)


def asymmetric_rig() -> Rig:
    """Cameras at different places on the two faces, different FOVs, different angles."""
    front = phone_camera("front", [10.0, -8.0, 3.65], +1, 67.8, 52.3, 5184, 3880)
    back = phone_camera("back", [27.7, -10.0, -4.45], -1, 63.1, 49.4)
    return Rig(
        (front, back),
        (folded_mirror(front, 53.0, 24.0, 30.0), folded_mirror(back, 56.0, 27.0, 25.0)),
        1.8,
    )


def test_reflection_is_an_involution_with_det_minus_one():
    rng = np.random.default_rng(1)
    for _ in range(20):
        n = rng.normal(size=3)
        h = householder(n)
        assert np.allclose(h @ h, np.eye(3))
        assert np.linalg.det(h) == pytest.approx(-1.0)
        m = rng.normal(size=3)
        p = rng.normal(size=(5, 3))
        assert np.allclose(reflect_points(reflect_points(p, m, n), m, n), p)
        cam = random_motion(rng)
        v, flip = virtual_camera(cam, m, n)
        assert flip == 0
        assert np.linalg.det(v[:3, :3]) == pytest.approx(1.0)
        # Flipping image x back gives exactly the reflected (improper) frame.
        assert np.allclose(v[:3, :3] @ np.diag([-1, 1, 1]), h @ cam[:3, :3])


@pytest.mark.parametrize("make", [paper_rig, asymmetric_rig])
def test_random_rays_traced_through_the_mirror_are_in_the_view(make):
    rng = np.random.default_rng(2)
    rig = make().moved(random_motion(rng))
    for cam, mirror in zip(rig.cameras, rig.mirrors, strict=True):
        view = make_view(cam, mirror)
        c = cam.centre_mm
        # Forward: real rays through the mirror, reflected at the hit point, extended.
        d = rng.normal(size=(4000, 3))
        d /= np.linalg.norm(d, axis=1)[:, None]
        t = ((mirror.centre_mm - c) @ mirror.normal) / (d @ mirror.normal)
        hit = c + t[:, None] * d
        sel = (t > 0) & on_mirror(mirror, hit) & in_real_fov(cam, d)
        assert sel.sum() > 50
        r = d[sel] - 2 * (d[sel] @ mirror.normal)[:, None] * mirror.normal
        far = hit[sel] + rng.uniform(1, 5000, size=(sel.sum(), 1)) * r
        assert np.all(view.contains(far, tol=1e-6))
        # The reflected ray, extended backward, passes through the virtual centre.
        back = np.cross(hit[sel] - view.centre_mm, r)
        assert np.allclose(back, 0, atol=1e-6 * np.linalg.norm(hit[sel] - view.centre_mm))
        # Both ways on random points near the view.
        pts = view.centre_mm + rng.normal(size=(20000, 3)) * 300
        truth = explicit_visible(cam, mirror, pts)
        assert truth.sum() > 100
        hs = view.halfspaces
        margin = np.min(np.abs(pts @ hs[:, :3].T + hs[:, 3]), axis=1) > 1e-6
        assert np.array_equal(view.contains(pts)[margin], truth[margin])


def test_paper_case_matches_the_closed_form():
    r = evaluate(paper_rig())
    assert r.baseline_mm == pytest.approx(50.0)
    assert r.d_min_m == pytest.approx(3.6855, abs=5e-5)
    assert r.d_min_bound == "inner rays"
    for v in r.views:
        m = np.array(v.virtual_camera2phone)
        assert np.linalg.det(m[:3, :3]) == pytest.approx(1.0)
        assert np.allclose(m[:3, 3], v.virtual_centre_mm) and np.allclose(m[:3, 2], v.virtual_axis)
        assert v.alpha_virtual_deg == pytest.approx(47.082, abs=5e-4)
        assert v.inner_ray_deg == pytest.approx(14.089, abs=5e-4)
    assert r.common_fov_pct == pytest.approx(29.10, abs=5e-3)


@pytest.mark.parametrize("beta", [53.0, 55.0, 58.0])
@pytest.mark.parametrize("side,dist", [(30.0, 25.0), (20.0, 15.0), (25.0, 20.0), (40.0, 30.0)])
def test_agrees_with_closed_form_where_its_assumptions_hold(beta, side, dist):
    # A wide real FOV keeps the whole mirror in view; above ~50 deg the inner rays bind.
    rig = paper_rig(beta, dist, side, baseline_mm=None, fov_deg=150.0)
    r = evaluate(rig)
    assert r.d_min_bound == "inner rays"
    expect = paper.evaluate(side, beta, dist, r.baseline_mm, 150.0, 1.8)
    assert r.d_min_m == pytest.approx(expect.d_min_m, rel=1e-9)
    assert r.views[0].alpha_virtual_deg == pytest.approx(expect.alpha_virtual_deg, abs=1e-9)
    assert r.views[1].inner_ray_deg == pytest.approx(expect.alpha_in_deg, abs=1e-9)
    # The paper's baseline is not an input: t + 4 b_m cos^2 beta.
    assert r.baseline_mm == pytest.approx(7.3 + 4 * dist * math.cos(math.radians(beta)) ** 2)


def test_outer_rays_bind_near_45_deg():
    h, b = 1.8, None
    for beta in (45.0, 46.0, 47.0, 48.0):
        rig = paper_rig(beta, baseline_mm=b)
        r = evaluate(rig)
        assert r.d_min_bound == "outer rays"
        # Independent 2D: the top must stay below the diverging outer ray of the lower view.
        a_l = float(paper.alpha_l_deg(30.0, beta, 25.0))
        theta = math.radians(2 * beta - 90 + a_l)
        d_outer = (h * 1000 - r.baseline_mm) / (2 * math.tan(theta)) / 1000
        assert r.d_min_m == pytest.approx(d_outer, rel=1e-9)
        cf = float(paper.d_min_m(30.0, beta, 25.0, r.baseline_mm, h))
        assert r.d_min_m > cf


def test_mirror_larger_than_the_real_view():
    rig = paper_rig(55.0, 25.0, 50.0, baseline_mm=None, fov_deg=80.0)
    r = evaluate(rig)
    assert float(paper.alpha_virtual_deg(50.0, 55.0, 25.0)) > 80  # the formula's impossible 90
    for v in r.views:
        assert v.alpha_virtual_deg <= 80.0 + 1e-9
        assert v.inner_set_by.startswith("real FOV")
    assert r.d_min_bound == "real FOV"


def test_per_camera_fov_clips_the_inner_ray():
    front = phone_camera("front", [0, -10.0, 3.65], +1, 80.0, 60.0)
    back = phone_camera("back", [0, -10.0, -3.65], -1, 60.0, 45.0)
    rig = Rig(
        (front, back), (folded_mirror(front, 55, 25, 30), folded_mirror(back, 55, 25, 30)), 1.8
    )
    r = evaluate(rig)
    a_r = float(paper.alpha_r_deg(30.0, 55.0, 25.0))
    # The back camera sees only 30 deg off-axis toward the inner edge, not alpha_R.
    assert r.views[1].inner_ray_deg == pytest.approx(90 + 30.0 - 110, abs=1e-9)
    assert r.views[0].inner_ray_deg == pytest.approx(90 + a_r - 110, abs=1e-9)
    assert r.d_min_detail.startswith("back view: real FOV")


def test_cameras_at_different_places_baseline_is_the_reflected_distance():
    rig = asymmetric_rig()
    r = evaluate(rig)
    cs = [
        reflect_points(c.centre_mm, m.centre_mm, m.normal)
        for c, m in zip(rig.cameras, rig.mirrors, strict=True)
    ]
    assert r.baseline_mm == pytest.approx(float(np.linalg.norm(cs[0] - cs[1])))
    # The subject direction: the baseline projected perpendicular to the mean virtual axis.
    w = np.add(*[np.array(v.virtual_axis) for v in r.views])
    w = w / np.linalg.norm(w)
    e = np.array(r.subject_direction)
    assert abs(e @ w) < 1e-12
    assert np.linalg.norm(np.cross(np.cross(cs[0] - cs[1], w), np.cross(e, w))) < 1e-9


def test_segment_at_d_min_fits_and_closer_does_not():
    rng = np.random.default_rng(3)
    for rig in (paper_rig(), paper_rig(47.0), asymmetric_rig()):
        rig = rig.moved(random_motion(rng))
        r = evaluate(rig)
        views = [make_view(c, m) for c, m in zip(rig.cameras, rig.mirrors, strict=True)]
        c0, c1 = views[0].centre_mm, views[1].centre_mm
        w = views[0].axis + views[1].axis
        w /= np.linalg.norm(w)
        e = np.array(r.subject_direction)
        o = (c0 + c1) / 2
        h = rig.subject_height_m * 1000

        def fits(d_mm, o=o, w=w, e=e, h=h, views=views):
            ends = np.array([o + d_mm * w - h / 2 * e, o + d_mm * w + h / 2 * e])
            return all(v.contains(ends, tol=1e-6).all() for v in views)

        d = r.d_min_m * 1000
        assert fits(d) and fits(1.5 * d) and not fits(0.99 * d)
        assert r.d_min_free_m <= r.d_min_m + 1e-9


def test_rigid_motion_invariance():
    rng = np.random.default_rng(4)
    for rig in (
        paper_rig(),
        paper_rig(47.0),
        asymmetric_rig(),
        paper_rig(55, 25, 50, baseline_mm=None),
    ):
        ref = evaluate(rig)
        for _ in range(5):
            moved = evaluate(rig.moved(random_motion(rng)))
            for key in SCALARS:
                assert getattr(moved, key) == pytest.approx(getattr(ref, key), rel=1e-7), key
            assert moved.d_min_bound == ref.d_min_bound
            assert moved.d_min_detail == ref.d_min_detail
            for va, vb in zip(ref.views, moved.views, strict=True):
                for key in VIEW_SCALARS:
                    assert getattr(vb, key) == pytest.approx(getattr(va, key), rel=1e-7), key
                assert (va.inner_set_by, va.outer_set_by) == (vb.inner_set_by, vb.outer_set_by)


def test_symmetric_rig_gives_symmetric_results():
    for beta in (47.0, 55.0):
        r = evaluate(paper_rig(beta, baseline_mm=None))
        a, b = r.views
        for key in VIEW_SCALARS:
            assert getattr(a, key) == pytest.approx(getattr(b, key), rel=1e-12)
        assert r.d_min_free_m == pytest.approx(r.d_min_m, rel=1e-9)
        assert abs(r.d_min_free_offset_mm[0]) < 1e-6
        assert np.allclose(np.abs(r.subject_direction), [0, 0, 1])


def test_image_fill_agrees_with_monte_carlo():
    rng = np.random.default_rng(5)
    rig = asymmetric_rig()
    r = evaluate(rig)
    for cam, mirror, v in zip(rig.cameras, rig.mirrors, r.views, strict=True):
        th = math.tan(math.radians(cam.hfov_deg) / 2)
        tv = math.tan(math.radians(cam.vfov_deg) / 2)
        xy = rng.uniform(-1, 1, size=(100000, 2)) * [th, tv]
        d = cam.axis + xy[:, :1] * cam.image_x + xy[:, 1:] * cam.image_y
        t = ((mirror.centre_mm - cam.centre_mm) @ mirror.normal) / (d @ mirror.normal)
        hit = cam.centre_mm + t[:, None] * d
        frac = np.mean((t > 0) & on_mirror(mirror, hit))
        assert v.image_fill_pct / 100 == pytest.approx(frac, abs=0.005)


def _no_nan(r):
    json.dumps(r.as_dict(), allow_nan=False)


def test_camera_behind_the_mirror_is_answered():
    rig = paper_rig()
    m = rig.mirrors[0].mirror2phone.copy()
    m[:3, 0], m[:3, 2] = -m[:3, 0], -m[:3, 2]
    bad = Rig(rig.cameras, (MirrorPose("front mirror", m, 30, 30), rig.mirrors[1]), 1.8)
    r = evaluate(bad)
    assert r.d_min_m is None and "behind its mirror" in r.d_min_reason
    _no_nan(r)


def test_mirror_outside_the_real_view_is_answered():
    rig = paper_rig()
    m = rig.mirrors[1].mirror2phone.copy()
    m[:3, 3] += [500.0, 0, 0]
    r = evaluate(Rig(rig.cameras, (rig.mirrors[0], MirrorPose("back", m, 30, 30)), 1.8))
    assert r.d_min_m is None and "does not see its mirror" in r.d_min_reason
    assert r.views[1].image_fill_pct == 0
    _no_nan(r)


def test_views_that_never_overlap_are_answered():
    r = evaluate(paper_rig(65.0, baseline_mm=None))
    assert float(paper.alpha_in_deg(30, 65, 25)) < 0
    assert r.d_min_m is None and r.d_min_free_m is None
    assert "never" in r.d_min_reason
    _no_nan(r)
    for beta in np.linspace(30, 75, 31):
        _no_nan(evaluate(paper_rig(float(beta), baseline_mm=None)))


def _reflect_rig_across_phone_plane(rig: Rig) -> Rig:
    """The rig mirrored across z = 0, cameras swapped; frames made proper again by flipping
    the image x axis (cameras) and u (mirrors)."""
    from analysis.rig import CameraPose

    s = np.diag([1.0, 1.0, -1.0, 1.0])
    flip = np.diag([-1.0, 1.0, 1.0, 1.0])
    cams = tuple(
        CameraPose(
            c.name, s @ c.camera2phone @ flip, c.hfov_deg, c.vfov_deg, c.width_px, c.height_px
        )
        for c in rig.cameras[::-1]
    )
    mirs = tuple(
        MirrorPose(m.name, s @ m.mirror2phone @ flip, m.size_u_mm, m.size_v_mm)
        for m in rig.mirrors[::-1]
    )
    return Rig(cams, mirs, rig.subject_height_m)


def test_mirror_image_rig_gives_swapped_results():
    rig = asymmetric_rig()
    a, b = evaluate(rig), evaluate(_reflect_rig_across_phone_plane(rig))
    for key in SCALARS:
        assert getattr(b, key) == pytest.approx(getattr(a, key), rel=1e-9), key
    for va, vb in zip(a.views, b.views[::-1], strict=True):
        for key in VIEW_SCALARS:
            assert getattr(vb, key) == pytest.approx(getattr(va, key), rel=1e-9), key
    # The same physical camera (names travel with the cameras) sets d_min the same way.
    assert a.d_min_bound == b.d_min_bound
    assert a.d_min_detail.split(" view")[0] == b.d_min_detail.split(" view")[0]

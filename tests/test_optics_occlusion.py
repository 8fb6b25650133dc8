"""Occlusion by the phone's clamped end edge, against explicit ray tracing through a box."""

from __future__ import annotations

import numpy as np
import pytest
from optics_helpers import explicit_visible, mirror_hit, random_motion, segment_hits_box

from analysis.layout import folded_mirror, phone_camera
from analysis.model import d_min_only_m, evaluate
from analysis.rig import Occluder, Rig
from analysis.views import rig_views

T = 7.3
BOX = (np.array([-1e5, -160.0, -T / 2]), np.array([1e5, 0.0, T / 2]))


def low_rig(occluded: bool = True) -> Rig:
    """Mirrors close to the cameras at 46 deg: the inner rays graze the phone's face."""
    front = phone_camera("front", [0.0, -8.0, T / 2], +1, 68.0, 52.0)
    back = phone_camera("back", [0.0, -10.0, -T / 2], -1, 63.0, 49.0)
    occ = (
        (
            (
                Occluder(
                    "front edge",
                    np.array([0, 0, T / 2]),
                    np.array([1.0, 0, 0]),
                    np.array([0, -1.0, T / 2 - 1]),
                ),
            ),
            (
                Occluder(
                    "back edge",
                    np.array([0, 0, -T / 2]),
                    np.array([1.0, 0, 0]),
                    np.array([0, -1.0, -T / 2 + 1]),
                ),
            ),
        )
        if occluded
        else ((), ())
    )
    return Rig(
        (front, back),
        (folded_mirror(front, 46.0, 9.0, 20.0), folded_mirror(back, 46.0, 9.0, 20.0)),
        1.8,
        occ,
    )


def test_occluded_view_matches_explicit_tracing_through_the_body():
    rng = np.random.default_rng(20)
    rig = low_rig()
    motion = random_motion(rng)
    moved = rig.moved(motion)
    lo, hi = BOX
    for cam, mirror, view in zip(moved.cameras, moved.mirrors, rig_views(moved), strict=True):
        pts_phone = np.array([0, 60.0, 0]) + rng.normal(size=(20000, 3)) * [60, 80, 60]
        pts = pts_phone @ motion[:3, :3].T + motion[:3, 3]
        hit = mirror_hit(cam, mirror, pts)
        inv = np.linalg.inv(motion)
        blocked = segment_hits_box(hit @ inv[:3, :3].T + inv[:3, 3], pts_phone, lo, hi)
        truth = explicit_visible(cam, mirror, pts) & ~blocked
        hs = view.halfspaces
        margin = np.min(np.abs(pts @ hs[:, :3].T + hs[:, 3]), axis=1) > 1e-6
        assert truth[margin].sum() > 100 and (blocked & explicit_visible(cam, mirror, pts)).any()
        assert np.array_equal(view.contains(pts)[margin], truth[margin])


def test_occlusion_only_ever_increases_d_min_and_is_named():
    free, cut = evaluate(low_rig(False)), evaluate(low_rig(True))
    assert cut.d_min_m > free.d_min_m
    assert cut.d_min_bound == "occluder"
    assert d_min_only_m(low_rig(True)) == pytest.approx(cut.d_min_m, rel=1e-12)
    for a, b in zip(free.views, cut.views, strict=True):
        assert b.inner_ray_deg < a.inner_ray_deg
        # Independent: the ray from the virtual centre grazing the edge (y = 0, z = +-t/2);
        # the mean viewing direction is +y and the subject direction z for this rig.
        cy, cz = b.virtual_centre_mm[1], b.virtual_centre_mm[2]
        edge_z = T / 2 if cz > 0 else -T / 2
        assert b.inner_ray_deg == pytest.approx(
            np.degrees(np.arctan2(abs(cz - edge_z), -cy)), abs=1e-9
        )
        assert b.inner_set_by.endswith("edge")
        assert b.outer_ray_deg == pytest.approx(a.outer_ray_deg)

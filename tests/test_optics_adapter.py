"""The bridge from the resolved design to the optics rig."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from adapter.design import resolve
from adapter.optics import design_rig
from adapter.optics_summary import virtual_centres_mm
from adapter.profile import load_profile
from analysis.batch import evaluate_layouts
from analysis.model import evaluate
from analysis.views import rig_views

PROFILE = Path(__file__).resolve().parents[1] / "phones" / "mi_a2.yaml"


@pytest.fixture(scope="module")
def design():
    return resolve(load_profile(PROFILE))


def test_rig_poses_come_from_the_design(design):
    rig = design_rig(design)
    for cam, name in zip(rig.cameras, ("front", "back"), strict=True):
        cd = design.cameras[name]
        assert np.allclose(cam.centre_mm, cd.centre_mm) and np.allclose(cam.axis, cd.axis)
        assert (cam.hfov_deg, cam.vfov_deg) == (cd.hfov_deg, cd.vfov_deg)
        assert cam.focal_px == pytest.approx(cd.focal_px)
    centres = virtual_centres_mm(design)
    for view, name in zip(rig_views(rig), ("front", "back"), strict=True):
        assert np.allclose(view.centre_mm, centres[name])
        assert view.empty_reason is None


def test_slider_moves_both_mirrors_along_their_axes(design):
    base, moved = design_rig(design), design_rig(design, 2.0)
    for a, b, cam in zip(base.mirrors, moved.mirrors, base.cameras, strict=True):
        # the reflecting plane moves 2 mm along the axis (the clear aperture's centre within
        # it shifts a little, as the camera sees the lips from another place)
        assert np.allclose(a.normal, b.normal)
        assert (b.centre_mm - a.centre_mm) @ a.normal == pytest.approx(2.0 * cam.axis @ a.normal)
    r0, r1 = evaluate(base), evaluate(moved)
    assert r1.baseline_mm > r0.baseline_mm


def test_batch_on_the_design_rig_matches_the_model(design):
    rig = design_rig(design)
    r = evaluate(rig)
    b = evaluate_layouts(
        rig.cameras,
        rig.subject_height_m,
        design.mirror_angle_deg,
        design.mirror_distance_mm,
        design.mirrors["front"].side_mm,
        occluders=rig.occluders,
    )
    assert b.d_min_m[0] == pytest.approx(r.d_min_m, rel=1e-12)
    assert b.baseline_mm[0] == pytest.approx(r.baseline_mm, rel=1e-12)

"""The vectorised model and the optimizer against the one-rig model (seeded)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.batch import evaluate_layouts
from analysis.layout import folded_mirror, folded_mirror2phone, paper_rig, phone_camera
from analysis.layout_search import sensitivity
from analysis.model import d_min_only_m, evaluate
from analysis.rig import Occluder, Rig

OCC = (
    (
        Occluder(
            "front edge", np.array([0, 0, 3.65]), np.array([1.0, 0, 0]), np.array([0, -1.0, 2.65])
        ),
    ),
    (
        Occluder(
            "back edge", np.array([0, 0, -3.65]), np.array([1.0, 0, 0]), np.array([0, -1.0, -2.65])
        ),
    ),
)


def cameras():
    front = phone_camera("front", [10.0, -8.0, 3.65], +1, 67.8, 52.3, 5184, 3880)
    back = phone_camera("back", [27.7, -10.0, -4.45], -1, 63.1, 49.4)
    return front, back


@pytest.mark.parametrize("occ", [((), ()), OCC, (OCC[0], ())])
def test_batch_agrees_with_the_one_rig_model(occ):
    rng = np.random.default_rng(10)
    cams = cameras()
    n = 150
    a = rng.uniform(30, 75, n)
    d = rng.uniform(5, 60, n)
    s = rng.choice([10.0, 20.0, 30.0, 50.0], n)
    batch = evaluate_layouts(cams, 1.8, a, d, s, occluders=occ)
    n_finite = 0
    for i in range(n):
        rig = Rig(cams, tuple(folded_mirror(c, a[i], d[i], s[i]) for c in cams), 1.8, occ)
        r = evaluate(rig)
        assert batch.baseline_mm[i] == pytest.approx(r.baseline_mm, rel=1e-12)
        only = d_min_only_m(rig)
        if r.d_min_m is None:
            assert not np.isfinite(batch.d_min_m[i]) and not np.isfinite(only)
        else:
            n_finite += 1
            assert batch.d_min_m[i] == pytest.approx(r.d_min_m, rel=1e-9)
            assert only == pytest.approx(r.d_min_m, rel=1e-12)
            assert batch.common_fov_pct[i] == pytest.approx(r.common_fov_pct, rel=1e-9)
    assert 25 < n_finite < n


def test_layout_matches_the_adapters_design_mirror():
    from adapter.design import CameraDesign, design_mirror

    for sign in (1.0, -1.0):
        axis = np.array([0, 0, sign])
        image_x = np.array([0.0, 1.0, 0.0])
        cam = CameraDesign(
            "front" if sign > 0 else "back",
            np.array([3.0, -9.0, 4.0 * sign]),
            axis,
            image_x,
            np.cross(axis, image_x),
            60,
            45,
            4000,
            3000,
            3.65 * sign,
            None,
        )
        for beta in (40.0, 55.0, 70.0):
            md = design_mirror(cam, beta, 22.0, 30.0, 2.0, "first_surface")
            ours = folded_mirror2phone(cam.centre_mm, axis, beta, 22.0)
            assert np.allclose(md.mirror2phone(), ours)


def test_sensitivity_matches_finite_differences_of_the_closed_form():
    # Where the closed form holds, d(d_min)/d(beta) has an independent numeric derivative.
    from analysis import paper

    rig = paper_rig(55.0, 25.0, 30.0, baseline_mm=None, fov_deg=150.0)
    sens = sensitivity(rig.cameras, 1.8, 55.0, 25.0, 30.0)

    def cf(beta, dist):
        b = 7.3 + 4 * dist * math.cos(math.radians(beta)) ** 2
        return float(paper.d_min_m(30.0, beta, dist, b, 1.8))

    h = 1e-4
    for key, unit, grad in (
        ("angle", "deg", (cf(55 + h, 25) - cf(55 - h, 25)) / (2 * h)),
        ("distance", "mm", (cf(55, 25 + h) - cf(55, 25 - h)) / (2 * h)),
    ):
        x = sens[key]
        mean = (x[f"d_min_m_per_{unit}_below"] + x[f"d_min_m_per_{unit}_above"]) / 2
        assert mean == pytest.approx(grad, rel=2e-2)
        # the rates are the quoted +/-0.1 values' differences, nothing else
        assert x[f"d_min_m_per_{unit}_above"] == pytest.approx(
            (x[f"d_min_m_at_plus_0.1{unit}"] - sens["d_min_m"]) / 0.1, rel=1e-12
        )
    assert not sens["angle"]["kink"] and not sens["distance"]["kink"]
    assert sens["distance"]["baseline_mm_per_mm"] == pytest.approx(
        4 * math.cos(math.radians(55)) ** 2, rel=1e-6
    )

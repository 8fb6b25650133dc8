"""Occlusion of a view bundle by obstacle solids: exact intrusion, clearances, sampled
blocked fraction, and the promise that a 1 mm obstacle at the mirror cannot hide."""

from __future__ import annotations

import manifold3d
import numpy as np
import pytest

from adapter.gate.occlusion import (
    RAY_PITCH_MM,
    Bundle,
    aperture_samples,
    bundle_solids,
    trace,
)

pytestmark = pytest.mark.cad


def _bundle() -> Bundle:
    # Camera at the origin looking +z; a 20 mm square mirror in the plane z = 30 at 45 deg
    # is replaced by a flat aperture there, folding rays toward +y: virtual centre mirrored.
    half = 10.0
    aperture = np.array(
        [[-half, -half, 30], [half, -half, 30], [half, half, 30], [-half, half, 30]], float
    )
    # A virtual centre above the aperture makes the scene-side rays continue upward (+z).
    return Bundle("test", np.zeros(3), aperture, np.array([0.0, 0.0, 0.0]), 100.0)


def _box(lo, hi) -> manifold3d.Manifold:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return manifold3d.Manifold.cube((hi - lo).tolist()).translate(lo.tolist())


def test_samples_cover_the_aperture_at_the_pitch():
    pts = aperture_samples(_bundle().aperture_mm)
    assert len(pts) == pytest.approx((20 / RAY_PITCH_MM) ** 2, rel=0.01)
    assert np.all(np.abs(pts[:, :2]) < 10) and np.allclose(pts[:, 2], 30)


def test_bundle_solids_are_valid_convex_volumes():
    approach, departure = bundle_solids(_bundle())
    assert approach.status() == manifold3d.Error.NoError
    # A pyramid of height 30 on a 20 mm square (less the clearances): about 20*20*30/3.
    assert approach.volume() == pytest.approx(20 * 20 * 30 / 3, rel=0.05)
    assert departure.volume() > 0


def test_clear_view_is_unblocked_and_reports_clearance():
    # Beside the camera-to-mirror rays and below the mirror: about 2 mm from both bundles.
    wall = _box([12, -20, 0], [20, 20, 29])
    result = trace(_bundle(), {"wall": wall})
    assert result.blocked == 0 and result.blockers() == []
    assert 1.5 < result.obstructions[0].clearance_mm < 2.5


def test_half_blocked_view_is_half():
    # A slab covering x > 0 between camera and mirror blocks half the rays.
    slab = _box([0, -30, 10], [30, 30, 12])
    result = trace(_bundle(), {"slab": slab})
    assert result.blocked_fraction == pytest.approx(0.5, abs=0.03)
    assert result.blockers() == ["slab"]
    assert result.obstructions[0].intrusion_mm3 > 1


@pytest.mark.parametrize("seed", range(5))
def test_a_1mm_obstacle_at_the_mirror_cannot_hide(seed):
    rng = np.random.default_rng(seed)
    centre = np.append(rng.uniform(-8, 8, 2), 29.0)
    cube = (
        manifold3d.Manifold.cube([1, 1, 1], True)
        .rotate(rng.uniform(0, 90, 3).tolist())
        .translate(centre.tolist())
    )
    result = trace(_bundle(), {"speck": cube})
    assert result.blocked >= 1
    assert result.obstructions[0].intrusion_mm3 > 0.1


def test_common_mask_weights_the_common_view():
    slab = _box([0, -30, 10], [30, 30, 12])
    result = trace(_bundle(), {"slab": slab}, common_mask=lambda p, d: p[:, 0] > 0)
    assert result.common_blocked_fraction == pytest.approx(1.0, abs=0.02)

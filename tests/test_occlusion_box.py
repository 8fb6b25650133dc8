"""The occlusion trace casts only the rays whose segment meets an obstacle's bounding box: the
box test never drops a segment that meets the solid (checked against the solid's own ray
cast, axis-parallel segments and segments ending on a face included)."""

from __future__ import annotations

import manifold3d
import numpy as np
import pytest

from adapter.gate.occlusion import segments_blocked, segments_meet_box

pytestmark = pytest.mark.cad


def test_the_box_test_keeps_every_segment_that_meets_the_solid():
    rng = np.random.default_rng(13)
    solid = manifold3d.Manifold.cube([4.0, 6.0, 2.0]).translate([1.0, -3.0, 0.5])
    box = solid.bounding_box()
    starts = rng.uniform(-8, 8, (3000, 3))
    ends = rng.uniform(-8, 8, (3000, 3))
    # axis-parallel segments through and beside the box, and segments ending on its faces
    ends[:300] = starts[:300] * [1, 1, 0] + [0, 0, 7]
    ends[300:600, 0] = 1.0
    hits = np.array(
        [bool(solid.ray_cast(s.tolist(), e.tolist())) for s, e in zip(starts, ends, strict=True)]
    )
    meets = segments_meet_box(starts, ends, box)
    assert not np.any(hits & ~meets)  # nothing that meets the solid is dropped
    assert np.any(hits) and np.any(~meets)  # and the test does sort segments out
    assert np.array_equal(
        segments_blocked(solid, starts, ends), hits
    )  # the trace's answer is unchanged

"""Elephant's-foot chamfers on the bed-side mouths of the arms' fits, read off the Mi A2's
session build; a square edge (the chamfer filled back in) fails the check."""

from __future__ import annotations

import manifold3d
import numpy as np
import pytest
import trimesh

from adapter.cad.validity import to_manifold
from adapter.design import CAMERA_NAMES
from adapter.gate.chamfers import _band, chamfer_check, left_share, mouths
from adapter.sizing.base import ELEPHANT_FOOT_CHAMFER_MM

pytestmark = pytest.mark.cad


def _mesh(m: manifold3d.Manifold) -> trimesh.Trimesh:
    g = m.to_mesh()
    return trimesh.Trimesh(np.asarray(g.vert_properties)[:, :3], np.asarray(g.tri_verts))


def test_every_bed_side_mouth_is_chamfered_and_the_check_is_in_the_gate(mi_a2):
    by_name = {c.name: c for c in mi_a2.gate.checks}
    assert by_name["print.bed_chamfers"].passed, by_name["print.bed_chamfers"].line()
    for cam in CAMERA_NAMES:
        arm = mi_a2.built.arms[f"arm_{cam}"]
        shares = left_share(arm.dims, mi_a2.built.meshes[f"arm_{cam}"])
        assert set(shares) == {"channel", "web slot"}
        assert max(shares.values()) <= 0.01


def test_the_chamfer_is_45_deg_and_its_designed_width(mi_a2):
    """The channel's mouth is `ELEPHANT_FOOT_CHAMFER_MM` wider each way at the bed face and its
    nominal size the chamfer's width above it: the removed ring's volume is c^2 / 2 per mm of
    its edge."""
    arm = mi_a2.built.arms["arm_back"]
    d, c = arm.dims, ELEPHANT_FOOT_CHAMFER_MM
    (lo, hi) = mouths(d)["channel"]
    part = to_manifold(mi_a2.built.meshes["arm_back"])
    ring = _band(lo, hi, c, d.z_top_mm - c, d.z_top_mm)
    # the ring is plastic but where the chamfer took it (and where the web slot opens it)
    left = (part ^ ring).volume()
    full = ring.volume()
    sides = 2 * (hi[0] - lo[0]) + 2 * (hi[1] - lo[1])
    slot = 2 * d.slot_half_y_mm
    removed_expected = c * c / 2 * (sides - slot)
    assert full - left == pytest.approx(removed_expected + slot * c * c, rel=0.15)


def test_a_square_bed_edge_fails_the_chamfer_check(mi_a2):
    built = mi_a2.built
    shares = {}
    for cam in CAMERA_NAMES:
        d = built.arms[f"arm_{cam}"].dims
        part = to_manifold(built.meshes[f"arm_{cam}"])
        if cam == "back":  # fill the channel's chamfer back in: a square edge
            lo, hi = mouths(d)["channel"]
            c = ELEPHANT_FOOT_CHAMFER_MM
            outline = _band(lo, hi, c + 2.0, d.z_top_mm - c - 0.05, d.z_top_mm)
            part = part + (outline ^ to_manifold(built.meshes[f"arm_{cam}"]).hull())
            part = part - manifold3d.Manifold.cube((hi[0] - lo[0], hi[1] - lo[1], 10.0)).translate(
                (lo[0], lo[1], d.z_top_mm - 5.0)
            )
        shares[f"arm_{cam}"] = left_share(d, _mesh(part))
    check = chamfer_check(shares)
    assert not check.passed and "arm_back channel" in check.value
    assert check.number > 0.5

"""The nuts of the report's pictures and 3D view: one in every nut slot the built parts have
(as many as the bill of materials buys), on its screw's axis, its flats toward the slot's walls
so it fits the slot without touching the plastic, and pulled out along the slot in the
exploded view."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from adapter.cad.validity import to_manifold
from adapter.report.facts import bom
from adapter.report.scene import assembly_scene, exploded_scene, nut_mesh, screw_holes

pytestmark = pytest.mark.cad

OVERLAP_MM3 = 1e-3
"""Overlap of two meshes taken as none (the tessellation's rounding)."""


def _overlap_mm3(a: trimesh.Trimesh, b: trimesh.Trimesh) -> float:
    return (to_manifold(a) ^ to_manifold(b)).volume()


def test_a_nut_sits_in_every_nut_slot_without_touching_it(mi_a2):
    built = mi_a2.built
    holes = screw_holes(built, 0.0)
    scene = assembly_scene(built, 0.0, holes=holes)
    nuts = {k: m for k, m in scene.items() if k.startswith("nut_")}
    volumes = {n: built.solid(n).volume for n in ("cradle", "arm_front", "arm_back")}
    assert len(nuts) == bom(built.design, volumes)["nuts_or_inserts"]["count"] == 3
    assert sorted(k.split("_", 2)[2] for k in nuts) == ["arm_back", "arm_front", "cradle"]
    for i, hole in enumerate(holes):
        nut = nuts[f"nut_{i + 1}_{hole.part}"]
        assert nut.is_watertight
        f = built.design.fasteners
        assert nut.volume == pytest.approx(
            np.sqrt(3) / 2 * f.nut_across_flats_mm**2 * f.nut_thickness_mm, 1e-6
        )
        # on the screw's axis, between its tip and its head
        off = nut.centroid - hole.tip_mm
        along = float(np.dot(off, hole.outward))
        assert np.linalg.norm(off - along * hole.outward) < 1e-6
        assert 0 < along < hole.length_mm
        # in its slot: no plastic in the nut, the screw through it
        part = scene[hole.part]
        assert _overlap_mm3(nut, part) < OVERLAP_MM3
        assert _overlap_mm3(nut, scene[f"screw_{i + 1}_{hole.part}"]) > 1.0
        # turned by 30 deg its corners would face the walls: it would not fit (the flats'
        # direction is read off the slot, not guessed)
        turn = trimesh.transformations.rotation_matrix(np.pi / 6, hole.outward, nut.centroid)
        turned = nut.copy()
        turned.apply_transform(turn)
        assert _overlap_mm3(turned, part) > 0.5


def test_the_exploded_view_pulls_each_nut_out_of_its_slot(mi_a2):
    built = mi_a2.built
    exploded = exploded_scene(built)
    for i, hole in enumerate(screw_holes(built, 0.0)):
        slot = hole.nut
        pulled = exploded[f"nut_{i + 1}_{hole.part}"]
        part = exploded[hole.part]
        moved = pulled.centroid - nut_mesh(built, slot).centroid
        shift = part.centroid - mi_a2.built.placed_meshes(0.0)[hole.part].centroid
        assert np.dot(moved - shift, slot.opening) > 5.0  # out along the slot's opening
        assert _overlap_mm3(pulled, part) < OVERLAP_MM3

"""The stray view and the stray-light hood on the built Mi A2: without the hood about a third of
each picture looks past the mirror; with it the figure drops under the target, the hood stays
out of every ray bundle, the glass still slides in and the whole gate passes; a hood moved into
the view fails its check."""

from __future__ import annotations

import json
import math

import manifold3d
import numpy as np
import pytest

from adapter.cad.validity import genus
from adapter.gate.hood import built_hood, hood_checks
from adapter.gate.poses import built_rig
from adapter.gate.run import offsets, view_bundle
from adapter.gate.stray import STRAY_TARGET_PCT, stray_checks, stray_view
from adapter.sizing.hood import HOOD_RAY_CLEARANCE_MM
from analysis.rig import CameraPose, MirrorPose
from analysis.views import rig_views
from tests.conftest import MI_A2

pytestmark = pytest.mark.cad

TESSELLATION_MM = 0.05
"""How much nearer the tessellated hood may come to the rays than its B-rep outline."""


@pytest.fixture(scope="module")
def hooded():
    from adapter.build import build_and_gate
    from adapter.design import resolve
    from adapter.profile import load_profile

    built, _, gate = build_and_gate(resolve(load_profile(MI_A2, ["design.hood.enabled=true"])))
    return built, gate


def _checks(gate) -> dict:
    return {c.name: c for c in gate.checks}


def test_a_synthetic_picture_is_split_into_mirror_adapter_and_stray():
    camera = CameraPose("c", np.eye(4), 90.0, 90.0, 640, 640)  # looks along +z
    pose = np.eye(4)
    pose[:3, 1], pose[:3, 2], pose[:3, 3] = (0, -1, 0), (0, 0, -1), (5, 0, 10)
    mirror = MirrorPose("m", pose, 10.0, 20.0)  # the half x > 0 of the picture at z = 10
    box = manifold3d.Manifold.cube([50.0, 50.0, 1.0]).translate([-50.0, -50.0, 20.0])
    view = stray_view(camera, mirror, [box])  # the quarter x < 0, y < 0 shows the box
    assert view.mirror / view.rays == pytest.approx(0.5)
    assert view.adapter / view.rays == pytest.approx(0.25)
    assert view.stray_pct == pytest.approx(25.0)
    (check,) = stray_checks({0.0: {"c": view}}, False, ("c",))
    assert check.advisory and not check.passed and check.number == pytest.approx(25.0)


def test_without_the_hood_a_third_of_each_picture_looks_past_the_mirror(mi_a2):
    checks = _checks(mi_a2.gate)
    for cam in ("front", "back"):
        stray = checks[f"optics.stray_view.{cam}"]
        assert 25.0 < stray.number < 40.0 and stray.advisory and not stray.passed
        assert f"occlusion.hood.{cam}" not in checks


def test_the_hood_cuts_the_stray_view_and_the_whole_gate_passes(hooded, mi_a2):
    built, gate = hooded
    assert gate.passed, gate.failures()
    checks = _checks(gate)
    for cam in ("front", "back"):
        stray = checks[f"optics.stray_view.{cam}"]
        assert stray.passed and stray.number <= STRAY_TARGET_PCT
        assert stray.number < _checks(mi_a2.gate)[f"optics.stray_view.{cam}"].number / 5
        hood = checks[f"occlusion.hood.{cam}"]
        assert hood.passed and hood.number >= HOOD_RAY_CLEARANCE_MM - TESSELLATION_MM
        assert checks[f"assembly.mirror_insertion.{cam}"].passed
        # the hood is part of the printed arm, one body of the designed genus
        assert built_hood(built, cam).volume() > 0
        assert genus(built.meshes[f"arm_{cam}"]) == built.arms[f"arm_{cam}"].dims.genus


def test_a_hood_moved_into_the_view_fails_its_check(hooded):
    built, _ = hooded
    bundles = {off: [view_bundle(built, v) for v in _views(built, off)] for off in offsets(built)}
    gamma = math.radians(built.arms["arm_front"].dims.hood.edge_angle_deg)
    into_view = 2.0 * np.array([0.0, math.cos(gamma), -math.sin(gamma)])  # across its edge
    moved = built_hood(built, "front").translate(into_view.tolist())
    (good,) = hood_checks(built, bundles, ("front",))
    (bad,) = hood_checks(built, bundles, ("front",), {"front": moved})
    assert good.passed and not bad.passed and "inside the ray bundles" in bad.value


def _views(built, off):
    rig, _ = built_rig(built, off)
    return [v for v in rig_views(rig) if v.empty_reason is None]


def test_the_coupon_of_a_hooded_arm_is_the_mount_alone(hooded, tmp_path):
    """The hood's tip over the rim would bridge the glass's slot in the pocket piece (one more
    hole than the mount's designed genus): the coupon leaves the hood out."""
    from adapter.cad import coupon
    from adapter.sizing.coupon import pocket_genus

    built, _ = hooded
    report = coupon.write_coupon(built, tmp_path / "coupon")
    d = built.arms[f"arm_{coupon.COUPON_CAMERA}"].dims
    assert report["pieces"]["pocket"]["genus"] == pocket_genus(d)


def test_the_report_says_matte_black_and_locked_exposure_and_why(mi_a2_outputs):
    text = (mi_a2_outputs.folder / "report.md").read_text()
    assert "matte black PLA" in text and "scatters room light into the lens" in text
    assert "lock exposure and focus" in text and "meters the whole picture" in text
    facts = json.loads((mi_a2_outputs.folder / "report.json").read_text())
    stray = {c["name"]: c for c in facts["checks"] if c["name"].startswith("optics.stray_view.")}
    assert set(stray) == {"optics.stray_view.front", "optics.stray_view.back"}
    worst = max(c["number"] for c in stray.values())
    assert f"up to {worst:.0f} % of each camera's picture looks straight past the mirror" in text

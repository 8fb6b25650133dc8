"""The design gate reads the geometry that will be printed: a correct part reads back as
designed, a deliberately wrong arm is caught, and the clear aperture is what the lips leave."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from adapter.cad.arm import build_arm
from adapter.cad.export import tessellate
from adapter.design import resolve
from adapter.gate.poses import read_pose
from adapter.gate.run import POSE_TOLERANCE_DEG, POSE_TOLERANCE_MM
from adapter.optics import clear_aperture
from adapter.profile import load_profile
from tests.conftest import MI_A2, gate_without_stiffness

pytestmark = pytest.mark.cad


@pytest.fixture(scope="module")
def built(mi_a2):
    return mi_a2.built


@pytest.fixture(scope="module")
def gate(mi_a2):
    return mi_a2.gate


def _checks(gate):
    return {c.name: c for c in gate.checks}


def test_correct_parts_read_back_as_designed(built, gate):
    for off in (-built.design.slider_travel_mm, 0.0, built.design.slider_travel_mm):
        for cam in ("front", "back"):
            r = read_pose(built, cam, off)
            assert r.offset_from_design_mm <= POSE_TOLERANCE_MM
            assert r.tilt_from_design_deg <= POSE_TOLERANCE_DEG
            assert r.joint_vs_brep_mm < 1e-6 and r.joint_vs_brep_deg < 1e-4
    checks = _checks(gate)
    assert checks["geometry.mirror_pose.front"].passed
    assert checks["geometry.mirror_pose.back"].passed
    assert gate.passed, gate.failures()


def _wrong_arm(built, camera: str, rotate_deg: float = 0.0, shift_mm: float = 0.0):
    """A copy of `built` whose `camera` arm is turned `rotate_deg` about its mirror's u axis
    (through the mirror's centre), or placed `shift_mm` along the camera's axis: the kind of
    mistake a bad transform makes. (Turning only the seat inside the arm would leave the mount's
    pads and springs apart from the pocket: no arm to build.)"""
    dims = built.dims.arms[camera]
    a = math.radians(rotate_deg)
    u, c = dims.mirror_in_k[:3, 0], dims.mirror_in_k[:3, 3]
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    rot = np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * (k @ k)  # Rodrigues, about u
    turn = np.eye(4)
    turn[:3, :3] = rot
    turn[:3, 3] = c - rot @ c
    move = np.eye(4)
    move[2, 3] = shift_mm
    bad = dataclasses.replace(dims, k2phone=dims.k2phone @ turn @ move)
    arms = {**built.dims.arms, camera: bad}
    wrong = dataclasses.replace(
        built,
        dims=dataclasses.replace(built.dims, arms=arms),
        arms=dict(built.arms),
        meshes=dict(built.meshes),
    )
    wrong.arms[f"arm_{camera}"] = build_arm(wrong.dims, camera)
    wrong.meshes[f"arm_{camera}"] = tessellate(wrong.arms[f"arm_{camera}"].part)
    return wrong


@pytest.fixture(scope="module")
def wrong_front_gate(built):
    """`wrong_front_gate(rotate_deg, shift_mm)`: the gate of the Mi A2 with its front arm
    turned or shifted (`_wrong_arm`), each layout gated once in this module."""
    gates = {}

    def gate_of(rotate_deg: float, shift_mm: float = 0.0):
        key = (rotate_deg, shift_mm)
        if key not in gates:
            wrong = _wrong_arm(built, "front", rotate_deg, shift_mm)
            gates[key] = gate_without_stiffness(wrong)  # its poses and optics are read
        return gates[key]

    return gate_of


@pytest.mark.parametrize(
    "rotate_deg, shift_mm, off_deg, off_mm", [(2.0, 0.0, 2.0, None), (0.0, 3.0, 0.0, 3.0)]
)
def test_a_wrong_arm_is_caught(wrong_front_gate, rotate_deg, shift_mm, off_deg, off_mm):
    gate = wrong_front_gate(rotate_deg, shift_mm)
    checks = _checks(gate)
    pose = checks["geometry.mirror_pose.front"]
    assert not pose.passed and checks["geometry.mirror_pose.back"].passed
    r = gate.poses[0.0]["front"]
    assert r.tilt_from_design_deg == pytest.approx(off_deg, abs=1e-6)
    if off_mm is not None:
        assert r.offset_from_design_mm == pytest.approx(off_mm, abs=1e-6)
    assert any(line.startswith("geometry.mirror_pose.front:") for line in gate.failures())


def test_the_optics_run_on_the_geometry_not_the_profile(wrong_front_gate, gate):
    wrong_gate = wrong_front_gate(rotate_deg=2.0)  # the turned arm test_a_wrong_arm gated
    # beta is 2 deg off on the printed part: d_min moves by tens of percent (optics note)
    assert abs(wrong_gate.model.d_min_m / gate.model.d_min_m - 1) > 0.1


def test_clear_aperture_is_the_glass_when_nothing_stands_proud():
    pose = np.eye(4)
    m = clear_aperture("m", pose, 15.0, ((14.0, 0.0), (15.25, 0.0)), np.array([0, -20, 14.0]))
    assert (m.size_u_mm, m.size_v_mm) == pytest.approx((28.0, 30.0))


def test_clear_aperture_matches_traced_rays():
    # A lip opening 1 mm above the plane: a point is clear iff both the ray from the camera and
    # the reflected ray pass the opening, checked here ray by ray.
    cam = np.array([0.0, -20.0, 14.0])
    a, h = 12.0, 1.0
    m = clear_aperture("m", np.eye(4), 15.0, ((a, h), (a, h)), cam)
    lo = m.centre_mm[:2] - [m.size_u_mm / 2, m.size_v_mm / 2]
    hi = m.centre_mm[:2] + [m.size_u_mm / 2, m.size_v_mm / 2]
    rng = np.random.default_rng(11)
    for p in rng.uniform(-15, 15, size=(400, 2)):
        t = h / cam[2]
        incoming = p + t * (cam[:2] - p)
        outgoing = p - t * (cam[:2] - p)
        clear = np.all(np.abs(incoming) <= a) and np.all(np.abs(outgoing) <= a)
        inside = np.all(p >= lo - 1e-9) and np.all(p <= hi + 1e-9)
        assert clear == inside, p


def test_gate_times_each_of_its_parts(gate):
    assert set(gate.seconds) == {
        "poses-and-optics",
        "interference",
        "phone-seat",
        "mirror-mount",
        "occlusion",
        "stray-view",
        "structure",
    }
    assert all(v > 0 for v in gate.seconds.values())


def test_a_mirror_its_lips_hide_is_refused_in_words(tmp_path):
    # Found by the design-space sweep: a small mirror close to its camera, seen past thick lips.
    from adapter.errors import ProfileError
    from adapter.optics import design_rig

    overrides = [
        "design.mirror.side_mm=10",
        "design.mirror_lip_mm=1.5",
        "design.mirror_lip_thickness_mm=3",
        "design.mirror.angle_deg=60",
        "design.mirror.distance_mm=6",
    ]
    with pytest.raises(ProfileError) as info:
        design_rig(resolve(load_profile(MI_A2, overrides)))
    problem = info.value.problems[0]
    assert problem.path == "design.mirror_lip_mm"
    assert "mirror: its camera sits below the top of its lips" in problem.rule

"""The stray-light hood's sizes (no CAD): its blocking face stays out of every ray of both
bundles at every slider position by construction, it reaches the camera's steepest ray past
the mirror when allowed to, and it is printed on the arm's bed face."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from adapter.design import CAMERA_NAMES, resolve
from adapter.optics import design_rig
from adapter.profile import load_profile
from adapter.sizing.hood import HOOD_RAY_CLEARANCE_MM, hood_line
from adapter.sizing.parts import resolve_dims
from tests.conftest import ROOT

PHONES = ["mi_a2.yaml", "apple_iphone_13.yaml", "mi_a2_optimized.yaml"]


def _design(name: str, **hood):
    design = resolve(load_profile(ROOT / "phones" / name))
    return dataclasses.replace(design, hood=design.hood.model_copy(update=hood))


def _bundle_points_k(design, arm, offset: float, camera: str) -> np.ndarray:
    """(Y, Z) in the arm's build frame of points on every ray of the camera's two bundles (the
    whole clear aperture: camera to mirror, then 400 mm along the reflection), at `offset`."""
    rig = design_rig(design, offset)
    i = CAMERA_NAMES.index(camera)
    cam, mirror = rig.cameras[i], rig.mirrors[i]
    su, sv = np.meshgrid(np.linspace(-0.5, 0.5, 21), np.linspace(-0.5, 0.5, 21))
    pts = (
        mirror.centre_mm
        + (su.reshape(-1, 1) * mirror.size_u_mm) * mirror.u
        + (sv.reshape(-1, 1) * mirror.size_v_mm) * mirror.v
    )
    incoming = pts - cam.centre_mm
    incoming /= np.linalg.norm(incoming, axis=1, keepdims=True)
    out = incoming - 2 * (incoming @ mirror.normal)[:, None] * mirror.normal
    t = np.linspace(0, 1, 15)[:, None, None]
    approach = cam.centre_mm + t * (pts - cam.centre_mm)
    departure = pts + 400 * t * out
    phone = np.vstack([approach.reshape(-1, 3), departure.reshape(-1, 3)])
    phone2arm = np.linalg.inv(arm.arm2phone(offset))
    return (phone @ phone2arm[:3, :3].T + phone2arm[:3, 3])[:, 1:]


@pytest.mark.parametrize("name", PHONES)
def test_the_hood_stays_clear_of_both_bundles_at_every_slider_position(name):
    design = _design(name, enabled=True)
    dims = resolve_dims(design)
    t = design.slider_travel_mm
    for cam in CAMERA_NAMES:
        arm = dims.arms[cam]
        line = hood_line(design, cam, arm.k2phone, arm.beta_rad, arm.b_m_mm)
        free = np.array([-math.cos(line.angle_rad), math.sin(line.angle_rad)])
        # the hood lies on the mirror-plane side of its blocking face...
        outline = np.array(arm.hood.profile_yz_mm)
        assert np.min((outline - line.start) @ free) > -1e-9
        # ...and every ray of both bundles at least the clearance on the other side
        for off in (-t, 0.0, t):
            pts = _bundle_points_k(design, arm, off, cam)
            assert np.max((pts - line.start) @ free) <= -HOOD_RAY_CLEARANCE_MM + 1e-6


def test_a_hood_built_for_the_designed_distance_alone_would_enter_the_view():
    """The broken layout: the edge of the reflected view taken at the design distance instead of
    the slider's near end leans into the view that leaves the mirror at -travel."""
    design = _design("mi_a2.yaml", enabled=True)
    arm = resolve_dims(design).arms["front"]
    still = dataclasses.replace(design, slider_travel_mm=0.0)
    line = hood_line(still, "front", arm.k2phone, arm.beta_rad, arm.b_m_mm)
    free = np.array([-math.cos(line.angle_rad), math.sin(line.angle_rad)])
    pts = _bundle_points_k(design, arm, -design.slider_travel_mm, "front")
    assert np.max((pts - line.start) @ free) > 0.0


def _cuts_through_bed(arm) -> int:
    """Flexure cuts whose far, deep corner lies past the arm's bed face."""
    return sum(
        max(arm.mirror_point(v, f.relief_n_mm)[1] for v in (f.v_root_mm, f.v_tip_mm + f.slot_mm))
        > arm.z_top_mm
        for f in arm.mount.flexures
    )


def test_the_hood_prints_on_the_arms_bed_face_and_adds_one_through_hole():
    plain = resolve_dims(_design("mi_a2.yaml")).arms
    hooded = resolve_dims(_design("mi_a2.yaml", enabled=True)).arms
    for cam in CAMERA_NAMES:
        a, b = plain[cam], hooded[cam]
        assert a.hood is None and b.hood is not None
        outline = np.array(b.hood.profile_yz_mm)
        assert outline[:, 1].max() == pytest.approx(b.z_top_mm)
        assert b.z_top_mm > a.z_top_mm
        # the glass's slot through the hood is one more through hole; a flexure's cut that
        # reaches through the bed face (the hollow's lid) is one more mouth of the hollow, and
        # the hood's taller bed keeps them all under it
        assert _cuts_through_bed(b) == 0
        assert b.genus == a.genus + 1 - _cuts_through_bed(a)
        # the void's ceiling leans 45 deg: it prints without support
        (y1, z1), (y2, z2), _ = b.hood.void_yz_mm
        assert math.degrees(math.atan2(y2 - y1, z2 - z1)) == pytest.approx(45.0)


def test_the_hood_reaches_the_steepest_ray_when_it_may():
    short = resolve_dims(_design("mi_a2.yaml", enabled=True, max_length_mm=10.0)).arms["front"]
    long = resolve_dims(_design("mi_a2.yaml", enabled=True, max_length_mm=60.0)).arms["front"]
    assert not short.hood.covers_view and long.hood.covers_view
    assert long.hood.length_mm == pytest.approx(long.hood.needed_length_mm)
    assert short.hood.length_mm < 10.0 + 1e-9

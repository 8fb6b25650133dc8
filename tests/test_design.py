"""The resolved design: camera and mirror poses in the phone frame, from the profile alone."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adapter.design import resolve
from adapter.optics_summary import virtual_centres_mm
from adapter.profile import load_profile
from analysis.reflection import reflect_directions
from tests.conftest import MI_A2


@pytest.fixture(scope="module")
def mi_a2():
    return resolve(load_profile(MI_A2))


def test_cameras_on_opposite_faces_looking_away(mi_a2):
    front, back = mi_a2.cameras["front"], mi_a2.cameras["back"]
    assert front.axis @ back.axis == pytest.approx(-1)
    assert front.face_z_mm - back.face_z_mm == pytest.approx(7.3)
    # Back camera 10 mm from the left seen from the back = 10 mm from the right seen from the
    # front; the back lens stands on its 0.8 mm bump.
    assert back.centre_mm == pytest.approx([75.4 / 2 - 10, -10, -7.3 / 2 - 0.8])
    assert front.centre_mm == pytest.approx([-75.4 / 2 + 47.7, -8, 7.3 / 2])


@pytest.mark.parametrize("name", ["front", "back"])
def test_mirror_pose_follows_beta_and_b_m(mi_a2, name):
    cam, mirror = mi_a2.cameras[name], mi_a2.mirrors[name]
    assert np.linalg.norm(mirror.centre_mm - cam.centre_mm) == pytest.approx(25)
    # Angle between the mirror plane and the phone plane is beta.
    tilt = math.degrees(math.acos(abs(mirror.normal @ np.array([0, 0, 1.0]))))
    assert tilt == pytest.approx(55)
    frame = np.column_stack([mirror.u, mirror.v, mirror.normal])
    assert frame.T @ frame == pytest.approx(np.eye(3))
    assert np.linalg.det(frame) == pytest.approx(1)
    assert mirror.normal @ cam.axis < 0  # the reflective side faces the camera


@pytest.mark.parametrize("beta", [45.0, 55.0, 62.5])
def test_virtual_axis_and_baseline(beta):
    d = resolve(load_profile(MI_A2, [f"design.mirror.angle_deg={beta}"]))
    b = math.radians(beta)
    for name in ("front", "back"):
        virtual_axis = reflect_directions(d.cameras[name].axis, d.mirrors[name].normal)
        assert virtual_axis[1] == pytest.approx(math.sin(2 * b))  # folded past the top
        assert abs(virtual_axis[2]) == pytest.approx(abs(math.cos(2 * b)), abs=1e-12)
    centres = virtual_centres_mm(d)
    # Along the normal: lens-to-lens distance plus 4 b_m cos^2(beta) (the optics note).
    lens_gap = d.cameras["front"].centre_mm[2] - d.cameras["back"].centre_mm[2]
    dz = centres["front"][2] - centres["back"][2]
    assert dz == pytest.approx(lens_gap + 4 * 25 * math.cos(b) ** 2)


def test_clamping_the_bottom_turns_the_phone_half_a_turn():
    top = resolve(load_profile(MI_A2))
    bottom = resolve(load_profile(MI_A2, ["phone.clamp_end=bottom"]))
    for name in ("front", "back"):
        t, u = top.cameras[name].centre_mm, bottom.cameras[name].centre_mm
        assert u[0] == pytest.approx(-t[0])
        assert u[1] == pytest.approx(-(158.7 + t[1]))
        assert u[2] == pytest.approx(t[2])
    assert top.keep_out[0].edge == "+x" and bottom.keep_out[0].edge == "-x"


@pytest.mark.parametrize("kind, seat", [("first_surface", -2.0), ("back_surface", 0.0)])
def test_one_mirror_stock_for_both_arms_and_its_seat(kind, seat):
    design = resolve(
        load_profile(MI_A2, [f"design.mirror.kind={kind}", "design.mirror.thickness_mm=2"])
    )
    stock = design.mirror_stock
    for m in design.mirrors.values():
        assert (m.side_mm, m.thickness_mm, m.kind) == (stock.side_mm, stock.thickness_mm, kind)
    assert stock.seat_n_mm == seat  # the glass's rear face, from the reflecting plane

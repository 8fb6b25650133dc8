"""The finer strain-energy breakdown of the rails and arms (`adapter.structure.fine_regions`, a
diagnostic): points placed in K on each piece of a sized rail and arm get that piece's name;
the other regions keep theirs. Sizes only, no CAD."""

from __future__ import annotations

import numpy as np
import pytest

from adapter.design import resolve
from adapter.profile import load_profile
from adapter.sizing.parts import resolve_dims
from adapter.structure.fine_regions import fine_energy_regions
from tests.conftest import ROOT


@pytest.fixture(scope="module")
def dims():
    return resolve_dims(resolve(load_profile(ROOT / "phones" / "google_pixel_7.yaml")))


def _phone(arm, pts_k):
    q = np.c_[np.asarray(pts_k, float), np.ones(len(pts_k))]
    return (arm.k2phone @ q.T).T[:, :3]


def test_each_piece_of_a_rail_and_an_arm_is_named(dims):
    for cam in ("front", "back"):
        a = dims.arms[cam]
        yc = (a.rail_y_mm[0] + a.rail_y_mm[1]) / 2
        z0, z1 = a.z_carriage_mm
        wd = a.web_dir_x
        rail_k = [
            (0.0, yc, z0 - 1.0),
            (0.0, yc, (z0 + z1) / 2),
            (0.0, yc, z1 + 1.0),
            (wd * (a.rail_half_x_mm + 1.0), yc, (z0 + z1) / 2),  # the web past the head
        ]
        rel = np.array([(0.0, 0.0, a.rear_n_mm + 0.2)])  # the seat plate, behind the glass
        seat = (a.mirror_in_k[:3, :3] @ rel.T).T + a.mirror_in_k[:3, 3]
        car_y = (a.carriage_y_mm[0] + 0.5, (z0 + z1) / 2)
        arm_k = [
            (wd * (a.cavity_half_x_mm + 0.5), *car_y),  # the carriage's web-side wall
            (-wd * (a.carriage_half_x_mm + 0.5), *car_y),  # the clamp's boss
            tuple(seat[0]),
        ]
        centres = np.vstack([_phone(a, rail_k), _phone(a, arm_k), [[0.0, 0.0, 0.0]]])
        coarse = np.array([f"{cam} rail"] * 4 + [f"{cam} arm"] * 3 + ["walls"], dtype=object)
        names = list(fine_energy_regions(centres, coarse, dims))
        assert names == [
            f"{cam} rail head below carriage",
            f"{cam} rail head in carriage",
            f"{cam} rail head above carriage",
            f"{cam} rail web",
            f"{cam} arm carriage",
            f"{cam} arm boss",
            f"{cam} arm seat plate",
            "walls",
        ]

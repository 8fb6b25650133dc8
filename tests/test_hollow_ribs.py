"""The arm's hollow wedge split by ribs beside the latch's cut (`adapter.sizing.hollow`): sizes
only, no CAD. Each rib keeps a line of plastic to every flexure's cut, each cell of the hollow
is reached by a cut (none is sealed), and the designed genus counts each cell's mouths."""

from __future__ import annotations

import dataclasses
import math

import pytest

from adapter.design import CAMERA_NAMES, resolve
from adapter.profile import load_profile
from adapter.sizing.hollow import (
    HOLLOW_RIB_MARGIN_MM,
    HOLLOW_RIB_THICKNESS_MM,
    cut_reaches,
    cut_top_z,
    hollow_cells,
    hollow_genus,
)
from adapter.sizing.parts import resolve_dims
from tests.conftest import ROOT

PHONES = sorted((ROOT / "phones").glob("*.yaml"))


@pytest.fixture(scope="module", params=PHONES, ids=lambda p: p.stem)
def sized(request):
    d = resolve(load_profile(request.param))
    return d, resolve_dims(d)


def _yz(arm):
    cb, sb = math.cos(arm.beta_rad), math.sin(arm.beta_rad)
    return lambda v, n: (v * cb + n * sb, arm.b_m_mm + v * sb - n * cb)


def _cut_x(f):
    (u0, _, _), (u1, _, _) = f.slot_box()
    return -u1, -u0


def test_ribs_stand_clear_of_every_cut_and_leave_no_cell_sealed(sized):
    d, dims = sized
    for cam in CAMERA_NAMES:
        arm = dims.arms[cam]
        cells = arm.hollow_cells_x_mm
        half = arm.hollow_half_x_mm
        assert cells[0][0] == pytest.approx(-half) and cells[-1][1] == pytest.approx(half)
        ribs = [(a[1], b[0]) for a, b in zip(cells, cells[1:], strict=False)]
        for x0, x1 in ribs:
            assert x1 - x0 == pytest.approx(HOLLOW_RIB_THICKNESS_MM)
            for f in arm.mount.flexures:
                c0, c1 = _cut_x(f)
                assert c1 <= x0 - HOLLOW_RIB_MARGIN_MM + 1e-9 or c0 >= x1 + HOLLOW_RIB_MARGIN_MM
        yz = _yz(arm)
        for x0, x1 in cells:
            reached = [
                f
                for f in arm.mount.flexures
                if cut_reaches(f, arm.hollow_yz_mm, yz) and _cut_x(f)[0] < x1 and x0 < _cut_x(f)[1]
            ]
            assert reached, (cam, x0, x1)
        if arm.mount.side_mm >= 50:  # the 50 mm glass has room for a rib each side of the latch
            assert len(ribs) == 2, cam


def test_the_genus_counts_each_cells_mouths(sized):
    """One hollow of three cells: the latch's cut opens the middle one to the pocket and the bed
    face (one handle), each spring's cut opens its outer cell to the pocket only (none)."""
    _, dims = sized
    for cam in CAMERA_NAMES:
        arm = dims.arms[cam]
        yz = _yz(arm)
        cells = arm.hollow_cells_x_mm
        whole = ((-arm.hollow_half_x_mm, arm.hollow_half_x_mm),)
        mouths = {
            f.name: 1 + int(cut_top_z(f, yz) > arm.z_top_mm)
            for f in arm.mount.flexures
            if cut_reaches(f, arm.hollow_yz_mm, yz)
        }
        one_void = sum(mouths.values()) - 1
        assert hollow_genus(arm.mount, arm.hollow_yz_mm, yz, arm.z_top_mm, whole) == one_void
        split = hollow_genus(arm.mount, arm.hollow_yz_mm, yz, arm.z_top_mm, cells)
        assert split == one_void - (len(cells) - 1)


def test_a_cell_no_cut_reaches_gets_no_rib(sized):
    """Springs whose cuts stop short of the hollow would leave the outer cells sealed (a second
    shell inside the arm): the hollow stays one cell."""
    _, dims = sized
    arm = dims.arms["back"]
    yz = _yz(arm)
    shallow = tuple(
        dataclasses.replace(f, relief_n_mm=f.top_n_mm - 0.1) if f.role == "spring" else f
        for f in arm.mount.flexures
    )
    mount = dataclasses.replace(arm.mount, flexures=shallow)
    assert not any(cut_reaches(f, arm.hollow_yz_mm, yz) for f in shallow if f.role == "spring")
    cells = hollow_cells(mount, arm.hollow_yz_mm, yz, arm.hollow_half_x_mm, 2.0)
    assert cells == ((-arm.hollow_half_x_mm, arm.hollow_half_x_mm),)

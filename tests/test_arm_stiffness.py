"""The arm side of the stiffness load path (docs/structure.md): the wedge behind the seat is a
closed box (its hollow has a lid at the bed face), the carriage is bonded to its rail only where
the clamp makes it bear (the shoe and the web slot's two edges), and with the cradle made rigid
the arms alone keep their mirrors inside their share of the tilt budget; the open hollow of
before does not."""

from __future__ import annotations

import dataclasses

import manifold3d
import numpy as np
import pytest

from adapter.cad.arm import build_arm
from adapter.cad.assembly import BuiltAdapter, tessellate_all
from adapter.cad.validity import genus, to_manifold
from adapter.design import CAMERA_NAMES
from adapter.gate.poses import built_rig
from adapter.gate.structure import MAX_MIRROR_TILT_DEG
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.structure.model import BOND_MARGIN_MM, analyse, carriage_bonds
from tests.conftest import ROOT

pytestmark = pytest.mark.cad

ARM_SIDE_SHARE = 0.5
"""The arms' share of the tilt budget with the cradle rigid (the cradle's side takes the rest)."""


def _arm_side(built: BuiltAdapter):
    _, poses = built_rig(built, 0.0)
    return analyse(
        built.placed_meshes(0.0, with_phone=False),
        built.dims,
        built.design,
        {n: poses[n].mirror2phone for n in CAMERA_NAMES},
        rigid=("cradle",),
    )


PROBE_MM = 0.5
"""Edge of the cube probing a point for plastic."""


def _filled(part: manifold3d.Manifold, p) -> float:
    """Share of a small cube at `p` (mm, the part's frame) inside the part."""
    cube = manifold3d.Manifold.cube((PROBE_MM,) * 3, center=True).translate(tuple(p))
    return (part ^ cube).volume() / PROBE_MM**3


@pytest.fixture(scope="module")
def built(mi_a2):
    return mi_a2.built


@pytest.fixture(scope="module")
def open_hollow(built):
    """The same adapter with the arms' hollow of before: open through the bed face (no lid)."""
    arms = {}
    for n, a in built.dims.arms.items():
        pts = list(a.hollow_yz_mm)
        lid = max(z for _, z in pts)
        mouth = a.z_top_mm + CUTTER_OVERLAP_MM
        beta = a.beta_rad
        out = []
        for y, z in pts:
            if z == lid and y != pts[0][0]:  # the far corner, on the rear face: slid up it
                y += (mouth - z) / np.tan(beta)
            out.append((y, mouth if z == lid else z))
        arms[n] = dataclasses.replace(a, hollow_yz_mm=tuple(out))
    dims = dataclasses.replace(built.dims, arms=arms)
    parts = {f"arm_{n}": build_arm(dims, n) for n in CAMERA_NAMES}
    old = BuiltAdapter(built.design, dims, built.cradle, parts, built.phone)
    tessellate_all(old)
    return old


def test_the_hollow_is_closed_by_a_lid_a_wall_thick(built):
    """Plastic in the lid over the hollow's whole mouth, a void above it; the arm is one body of
    its designed genus (the hollow opens to the pocket only through the flexures' cuts)."""
    w = built.design.wall_thickness_mm
    for cam in CAMERA_NAMES:
        arm = built.arms[f"arm_{cam}"]
        d = arm.dims
        mesh = built.meshes[f"arm_{cam}"]
        ys = [y for y, _ in d.hollow_yz_mm]
        lid = max(z for _, z in d.hollow_yz_mm)
        assert lid == pytest.approx(d.z_top_mm - w)
        y_mid = ys[0] + 0.3 * (max(ys) - ys[0])
        xs = np.linspace(-0.8, 0.8, 5) * d.hollow_half_x_mm
        in_lid = [(x, y_mid, d.z_top_mm - w / 2) for x in xs]
        in_void = [(x, y_mid, lid - 1.0) for x in xs]
        part = to_manifold(mesh)
        assert all(_filled(part, p) == pytest.approx(1.0) for p in in_lid), cam
        assert all(_filled(part, p) == 0.0 for p in in_void), cam
        assert mesh.body_count == 1 and genus(mesh) == d.genus


def test_the_carriage_is_bonded_where_the_clamp_makes_it_bear(built):
    """Three contacts along the carriage: the shoe on the rail's screw-side face, and the web
    slot's edges on the head's two chamfers. The head's side faces (its fit gap) are not in any
    of them."""
    for cam in CAMERA_NAMES:
        d = built.dims.arms[cam]
        bonds = {r.name.removeprefix(f"{cam} "): r for r in carriage_bonds(d)}
        assert set(bonds) == {"shoe", "slot edge low", "slot edge high"}
        k2p = d.arm2phone(0.0)

        def at(x, y, z, k2p=k2p):
            return (k2p @ np.array([x, y, z, 1.0]))[:3][None, :]

        yc = (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2
        screw_face = -d.web_dir_x * d.rail_half_x_mm
        assert bonds["shoe"].contains(at(screw_face, yc, d.clamp_z_mm))[0]
        for side, sy in (("low", -1), ("high", 1)):
            edge = (d.web_dir_x * d.cavity_half_x_mm, yc + sy * d.slot_half_y_mm, d.clamp_z_mm)
            assert bonds[f"slot edge {side}"].contains(at(*edge))[0]
            # the head's side face, half way across it: in its fit gap, held by no contact
            gap = (0.0, yc + sy * (d.rail_half_x_mm + BOND_MARGIN_MM + 0.5), d.clamp_z_mm)
            assert not any(r.contains(at(*gap))[0] for r in bonds.values())


def test_the_arms_alone_keep_inside_their_share_and_the_open_hollow_does_not(
    built, open_hollow, mi_a2_structure
):
    """With the cradle rigid the lidded arms tilt their mirrors under half the budget; the open
    hollow of before (an open section, weak in torsion) tilts them at least three times as far
    for little less plastic."""
    closed = mi_a2_structure(rigid=("cradle",))  # _arm_side(built), read by test_structure_gate
    opened = _arm_side(open_hollow)
    for n in CAMERA_NAMES:
        assert closed.mirrors[n].tilt_deg < ARM_SIDE_SHARE * MAX_MIRROR_TILT_DEG, n
        assert opened.mirrors[n].tilt_deg > 3 * closed.mirrors[n].tilt_deg, n
        lid_mm3 = built.arms[f"arm_{n}"].volume_mm3 - open_hollow.arms[f"arm_{n}"].volume_mm3
        assert 0 < lid_mm3 < 0.2 * built.arms[f"arm_{n}"].volume_mm3, n


def test_the_ribs_split_the_hollow_and_the_arm_keeps_its_genus(builds):
    """The Pixel 7's 50 mm arms: plastic through each rib between the seat plate and the lid,
    a void in each cell beside it; the arm is one body of its designed genus (each cell opens to
    the pocket through a flexure's cut)."""
    built = builds.get(ROOT / "phones" / "google_pixel_7.yaml").built
    for cam in CAMERA_NAMES:
        d = built.dims.arms[cam]
        cells = d.hollow_cells_x_mm
        assert len(cells) == 3, cam
        ys = [y for y, _ in d.hollow_yz_mm]
        zs = [z for _, z in d.hollow_yz_mm]
        # a point well inside the hollow's triangle (its centroid), in each rib and each cell
        y, z = sum(ys) / len(ys), sum(zs) / len(zs)
        part = to_manifold(built.meshes[f"arm_{cam}"])
        for a, b in zip(cells, cells[1:], strict=False):
            assert _filled(part, ((a[1] + b[0]) / 2, y, z)) == pytest.approx(1.0), cam
        for x0, x1 in cells:
            assert _filled(part, ((x0 + x1) / 2, y, z)) == 0.0, cam
        mesh = built.meshes[f"arm_{cam}"]
        assert mesh.body_count == 1 and genus(mesh) == d.genus, cam

"""The stiffness checks on built parts: the model's figures come from the generated geometry,
the Mi A2 holds its mirrors under its own weight, and the iPhone 13, whose back plate, rail and
arm hang on a 2.0 x 3.7 mm strip of side wall, fails the tilt check on that weight alone."""

from __future__ import annotations

import pytest

from adapter.cad.assembly import build_parts, tessellate_all
from adapter.design import CAMERA_NAMES, resolve
from adapter.gate.poses import built_rig
from adapter.gate.structure import (
    MAX_MIRROR_TILT_DEG,
    STRUCTURE_BLOCKING,
    structure_checks,
    tilt_and_stress_checks,
)
from adapter.profile import load_profile
from adapter.structure.model import Region, analyse, phone_contacts
from tests.conftest import MI_A2, ROOT

pytestmark = pytest.mark.cad


def _built(path):
    """A fresh build of a profile the session's `builds` do not hold (a modified layout)."""
    b = build_parts(resolve(load_profile(path)))
    tessellate_all(b)
    return b


def _weight_only(built, contacts=None):
    _, poses = built_rig(built, 0.0)
    return analyse(
        built.placed_meshes(0.0, with_phone=False),
        built.dims,
        built.design,
        {n: poses[n].mirror2phone for n in CAMERA_NAMES},
        contacts=contacts,
        handling_load_n=0.0,
    )


def _faces_held(built):
    """Today's contacts plus both plates held on the phone's faces (a preloaded seat)."""
    d, c = built.design, built.dims.cradle
    w, t = d.body_width_mm / 2, d.body_thickness_mm / 2
    faces = [
        Region("front face", (-w, -c.length_mm, t), (w, 0.0, c.inner_half_z_mm)),
        Region("back face", (-w, -c.length_mm, -c.inner_half_z_mm), (w, 0.0, -t)),
    ]
    return phone_contacts(built.dims, d) + faces


@pytest.fixture(scope="module")
def mi_a2(builds):
    return builds.get(MI_A2).built  # the session's builds (tests/conftest.py)


@pytest.fixture(scope="module")
def iphone_13(builds):
    return builds.get(ROOT / "phones" / "apple_iphone_13.yaml").built


def test_the_gate_reports_tilt_and_stress_with_their_targets(mi_a2):
    _, poses = built_rig(mi_a2, 0.0)
    checks, result = structure_checks(mi_a2, poses)
    assert [c.name for c in checks] == ["structure.mirror_tilt", "structure.stress"]
    tilt, stress = checks
    assert tilt.limit == MAX_MIRROR_TILT_DEG and stress.limit == 10.0
    assert tilt.number == pytest.approx(max(m.tilt_deg for m in result.mirrors.values()))
    assert all(n in tilt.value for n in CAMERA_NAMES)
    assert tilt.advisory == (not STRUCTURE_BLOCKING)
    # the whole rig hangs on the model: cradle + two arms (PLA) + two glasses
    d = mi_a2.design
    pla = sum(mi_a2.solid(n).volume for n in ("cradle", "arm_front", "arm_back"))
    glass = sum(m.side_mm**2 * m.thickness_mm for m in d.mirrors.values())
    want_g = (pla * d.printer.filament_density_g_cm3 + glass * 2.5) / 1000
    # the voxel fill samples slanted walls on lines 1 mm apart at the 3 mm pitch: within 3 %
    assert result.mass_g == pytest.approx(want_g, rel=0.03)
    assert result.dropped_mm3 == 0.0
    # the handling load dominates: its tilt is far above the weight's
    for m in result.mirrors.values():
        assert m.tilt_deg > 3 * m.gravity_tilt_deg > 0


def test_a_seat_that_holds_the_plates_passes_under_its_own_weight(mi_a2):
    held = _weight_only(mi_a2, _faces_held(mi_a2))
    tilt, stress = tilt_and_stress_checks(held, advisory=False)
    assert tilt.passed and stress.passed, tilt.line()
    # and holding the plates is what stiffens it: with today's play they bend
    free = _weight_only(mi_a2)
    for n in CAMERA_NAMES:
        assert free.mirrors[n].tilt_deg > 2 * held.mirrors[n].tilt_deg


def test_the_iphone_13s_thin_link_fails_the_tilt_check(iphone_13, mi_a2):
    """The back plate, rail and arm hang on a 2.0 x 3.7 mm strip of side wall: under its own
    weight alone the back mirror tilts past the limit, several times the Mi A2's."""
    result = _weight_only(iphone_13)
    tilt, _ = tilt_and_stress_checks(result, advisory=False)
    assert not tilt.passed and tilt.blocks
    back = result.mirrors["back"].tilt_deg
    assert back > MAX_MIRROR_TILT_DEG
    assert back > 3 * _weight_only(mi_a2).mirrors["back"].tilt_deg


def test_an_arm_held_by_nothing_is_refused(mi_a2):
    """No phone contact: nothing holds the rig, the model says so in words."""
    _, poses = built_rig(mi_a2, 0.0)
    far = phone_contacts(mi_a2.dims, mi_a2.design)[0]
    away = type(far)("nowhere", (1e4, 1e4, 1e4), (1e4 + 1, 1e4 + 1, 1e4 + 1))
    with pytest.raises(ValueError, match="not joined to the phone"):
        analyse(
            mi_a2.placed_meshes(0.0, with_phone=False),
            mi_a2.dims,
            mi_a2.design,
            {n: poses[n].mirror2phone for n in CAMERA_NAMES},
            contacts=[away],
        )


def test_a_rig_too_large_for_the_budget_is_modelled_coarser(mi_a2):
    _, poses = built_rig(mi_a2, 0.0)
    result = analyse(
        mi_a2.placed_meshes(0.0, with_phone=False),
        mi_a2.dims,
        mi_a2.design,
        {n: poses[n].mirror2phone for n in CAMERA_NAMES},
        max_elements=3000,
    )
    assert result.elements <= 3000 and result.pitch_mm > 3.0
    tilt, _ = tilt_and_stress_checks(result, advisory=False)
    assert f"at {result.pitch_mm:g} mm" in tilt.detail

"""The stiffness checks on built parts: the model holds the phone where the seat does (the datum
wall and screw, the three pads, the tongue, the end wall), its figures come from the generated
geometry, the detail says where the compliance is, the rail feet and webs are what stiffen the
rails (the old rails tilt the mirrors much further), and an overload fails the stress check."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from adapter.cad.arm import build_arm
from adapter.cad.assembly import BuiltAdapter, tessellate_all
from adapter.cad.cradle import build_cradle, wall_rib_solid
from adapter.design import CAMERA_NAMES
from adapter.gate.poses import built_rig
from adapter.gate.structure import (
    MAX_MIRROR_TILT_DEG,
    MAX_STRESS_MPA,
    STRESS_BLOCKING,
    STRUCTURE_BLOCKING,
    structure_checks,
    tilt_and_stress_checks,
)
from adapter.structure.model import analyse, phone_contacts
from tests.conftest import ROOT

pytestmark = pytest.mark.cad


def _analyse(built, contacts=None, handling_load_n=None, **kw):
    _, poses = built_rig(built, 0.0)
    extra = {} if handling_load_n is None else {"handling_load_n": handling_load_n}
    return analyse(
        built.placed_meshes(0.0, with_phone=False),
        built.dims,
        built.design,
        {n: poses[n].mirror2phone for n in CAMERA_NAMES},
        contacts=contacts,
        **extra,
        **kw,
    )


@pytest.fixture(scope="module")
def built(mi_a2):
    return mi_a2.built


@pytest.fixture(scope="module")
def as_built(mi_a2_structure):
    """The model of the Mi A2 as built: the session build's gate's own (`mi_a2_structure`)."""
    return mi_a2_structure()


def test_the_gate_reports_tilt_and_stress_with_their_targets(mi_a2, built):
    """The session build's gate ran `structure_checks` on these parts (one model, not two)."""
    checks = [c for c in mi_a2.gate.checks if c.name.startswith("structure.")]
    result = mi_a2.gate.structure
    assert [c.name for c in checks] == ["structure.mirror_tilt", "structure.stress"]
    tilt, stress = checks
    assert tilt.limit == MAX_MIRROR_TILT_DEG and stress.limit == MAX_STRESS_MPA
    assert tilt.number == pytest.approx(max(m.tilt_deg for m in result.mirrors.values()))
    assert all(n in tilt.value for n in CAMERA_NAMES)
    assert tilt.advisory == (not STRUCTURE_BLOCKING)
    assert stress.advisory == (not STRESS_BLOCKING) and stress.passed
    # the whole rig hangs on the model: cradle + two arms (PLA) + two glasses
    d = built.design
    pla = sum(built.solid(n).volume for n in ("cradle", "arm_front", "arm_back"))
    glass = sum(m.side_mm**2 * m.thickness_mm for m in d.mirrors.values())
    want_g = (pla * d.printer.filament_density_g_cm3 + glass * 2.5) / 1000
    # the voxel fill samples slanted walls on lines 1 mm apart at the 3 mm pitch: within 3 %
    assert result.mass_g == pytest.approx(want_g, rel=0.03)
    assert result.dropped_mm3 == 0.0
    # the handling load dominates: its tilt is far above the weight's
    for m in result.mirrors.values():
        assert m.tilt_deg > 3 * m.gravity_tilt_deg > 0
    # where the compliance is: every region's share of the strain energy, adding up to all
    shares = result.energy_share
    assert sum(shares.values()) == pytest.approx(1.0)
    assert {"front rail", "back rail", "front arm", "back arm", "front rail foot"} <= set(shares)
    top = max(shares, key=lambda k: shares[k])
    assert f"strain energy by region: {top} {100 * shares[top]:.0f} %" in tilt.detail


def test_the_model_holds_the_phone_where_the_seat_does(built):
    """Wall and screw hold all three components, each pad and the tongue the face's normal, the
    end wall y; each pad's region is round its dome's apex on the front plate's inner face."""
    regions = {r.name: r for r in phone_contacts(built.dims, built.design)}
    seat = built.dims.cradle.seat
    pads = [regions[f"datum pad {i + 1}"] for i in range(len(seat.pads))]
    assert len(pads) == 3
    assert regions["datum wall"].axes == regions["clamp screw"].axes == (0, 1, 2)
    assert regions["spring tongue"].axes == (2,) and regions["end wall"].axes == (1,)
    for region, dome in zip(pads, seat.pads, strict=True):
        assert region.axes == (2,)
        assert region.contains(np.array([dome.apex_mm]))[0]
        assert region.lo_mm[2] >= built.design.body_thickness_mm / 2 - 1e-9  # on the front
    tongue = seat.tongue.dome
    assert regions["spring tongue"].contains(np.array([tongue.apex_mm]))[0]
    assert regions["spring tongue"].hi_mm[2] < 0  # on the back plate


@pytest.fixture(scope="module")
def old_rails(built):
    """The same adapter with the rails of before the stiffening: a web one wall thick (2 mm,
    the carriage's slot with it) and no foot under either rail."""
    w = built.design.wall_thickness_mm
    c_s = built.design.fits.slider_clearance_mm
    arms = {
        n: dataclasses.replace(
            a,
            web_half_y_mm=w / 2,
            slot_half_y_mm=w / 2 + c_s,
            rail_chamfer_mm=a.rail_half_x_mm - w / 2,
            web_thick_x_mm=0.0,
            web_thin_half_y_mm=0.0,
        )
        for n, a in built.dims.arms.items()
    }
    cradle = dataclasses.replace(built.dims.cradle, rail_feet=(), rail_boxes=(), wall_ribs=())
    dims = dataclasses.replace(built.dims, arms=arms, cradle=cradle)
    parts = {f"arm_{n}": build_arm(dims, n) for n in CAMERA_NAMES}
    old = BuiltAdapter(built.design, dims, build_cradle(dims), parts, built.phone)
    tessellate_all(old)
    return old


@pytest.fixture(scope="module")
def no_boxes(built):
    """The same adapter without the rails' boxes and the wall ribs (the feet and thick webs
    kept)."""
    dims = dataclasses.replace(
        built.dims, cradle=dataclasses.replace(built.dims.cradle, rail_boxes=(), wall_ribs=())
    )
    out = BuiltAdapter(built.design, dims, build_cradle(dims), built.arms, built.phone)
    tessellate_all(out)
    return out


def test_the_rail_feet_and_webs_stiffen_the_rails(built, as_built, old_rails, no_boxes):
    """The old rails (no feet, no boxes, thin webs) tilt both mirrors at least twice as far;
    the feet are on the cradle (their volume is in it) and the check fails on the old
    layout."""
    c = built.dims.cradle
    assert len(c.rail_feet) >= 2  # one per rail at least (a second box in front of the numbers)
    feet = sum(float(np.prod(np.subtract(b.hi, b.lo))) for b in c.rail_feet)
    w = built.design.wall_thickness_mm
    arms = built.dims.arms.values()
    assert all(a.web_thin_half_y_mm == 0 for a in arms)  # the Mi A2's webs are thick throughout
    webs = sum(
        (2 * a.web_half_y_mm - w) * abs(a.web_x_end_mm) * (a.rail_z_mm[1] - a.rail_z_mm[0])
        for a in arms
    )
    # the feet sit on the plates outside the cavity and the webs grew: most of their volume
    added = no_boxes.cradle.volume - old_rails.cradle.volume
    assert 0.5 * (feet + webs) < added <= feet + webs
    weak = _analyse(old_rails)
    for n in CAMERA_NAMES:
        assert weak.mirrors[n].tilt_deg > 2 * as_built.mirrors[n].tilt_deg
    tilt, _ = tilt_and_stress_checks(weak, advisory=False)
    assert not tilt.passed and tilt.blocks


def test_the_rig_holds_its_mirrors_under_its_own_weight(built):
    """Without the handling load (the rig turned any way, nobody touching it) both mirrors stay
    well inside the limit, and the peak stress is a fraction of the limit."""
    result = _analyse(built, handling_load_n=0.0)
    tilt, stress = tilt_and_stress_checks(result, advisory=False)
    assert tilt.passed and stress.passed, tilt.line()
    assert tilt.number < MAX_MIRROR_TILT_DEG / 2
    assert "strain energy by region" in tilt.detail


def test_a_load_past_what_the_parts_take_fails_the_stress_check_and_blocks(built, as_built):
    """Linear elasticity: ten times the handling load is the same rig with parts a tenth as
    strong. Its peak stress grows with the load, past the limit, and the check blocks."""
    heavy = _analyse(built, handling_load_n=20.0)
    assert heavy.peak_stress_mpa > 5 * as_built.peak_stress_mpa
    _, stress = tilt_and_stress_checks(heavy, not STRUCTURE_BLOCKING, not STRESS_BLOCKING)
    assert heavy.peak_stress_mpa > MAX_STRESS_MPA
    assert not stress.passed and stress.blocks == STRESS_BLOCKING


def test_an_arm_held_by_nothing_is_refused(built):
    """No phone contact: nothing holds the rig, the model says so in words."""
    far = phone_contacts(built.dims, built.design)[0]
    away = type(far)("nowhere", (1e4, 1e4, 1e4), (1e4 + 1, 1e4 + 1, 1e4 + 1))
    with pytest.raises(ValueError, match="not joined to the phone"):
        _analyse(built, [away])


def test_a_rig_too_large_for_the_budget_is_modelled_coarser(built, as_built):
    result = _analyse(built, max_elements=3000)
    assert result.elements <= 3000 and result.pitch_mm > 3.0
    tilt, _ = tilt_and_stress_checks(result, advisory=False)
    assert f"at {result.pitch_mm:g} mm" in tilt.detail and "reads low" in tilt.detail
    at_pitch, _ = tilt_and_stress_checks(as_built, advisory=False)
    assert as_built.pitch_mm == 3.0 and "reads low" not in at_pitch.detail


def test_each_side_made_rigid_leaves_the_other_sides_own_tilt(built, as_built, mi_a2_structure):
    """The diagnostic seam: with the arms rigid the tilt is the cradle side's own, with the
    cradle rigid the arms'. Each is below the whole, the two add up to about the whole (the
    figures are bounds over the load directions, so not exactly), the rigid side holds no
    strain energy, and the mass is the same. A name that is no region is refused up front."""
    arms_rigid = mi_a2_structure(rigid=("arms",))
    cradle_rigid = mi_a2_structure(rigid=("cradle",))
    for n in CAMERA_NAMES:
        whole = as_built.mirrors[n].tilt_deg
        cradle_side, arm_side = arms_rigid.mirrors[n].tilt_deg, cradle_rigid.mirrors[n].tilt_deg
        assert 0 < cradle_side < whole and 0 < arm_side < whole
        assert 0.8 * whole < cradle_side + arm_side < 1.2 * whole
        assert arms_rigid.energy_share[f"{n} arm"] < 1e-3
    # the lidded arms are stiff enough that the rigid cradle's leftover (a RIGID_FACTOR-th of
    # its own) is about a thousandth of theirs
    assert sum(v for k, v in cradle_rigid.energy_share.items() if "arm" not in k) < 5e-3
    assert arms_rigid.mass_g == pytest.approx(as_built.mass_g)
    with pytest.raises(ValueError, match="no region 'front rails'"):
        _analyse(built, rigid=("front rails",))


def test_the_rail_boxes_and_wall_ribs_stiffen_the_cradle_side(built, no_boxes, mi_a2_structure):
    """With the arms rigid (the cradle side's own tilt), the rails without their boxes and the
    wall ribs tilt both mirrors at least twice as far; both are in the cradle (its volume grew
    by most of theirs: they overlap the webs, the feet and each other) and the genus is
    unchanged (the boxes' cells open upward as printed)."""
    c = built.dims.cradle
    assert {(b.lo[2] + b.hi[2]) > 0 for b in c.rail_boxes} == {True, False}
    assert sorted(r.camera for r in c.wall_ribs) == sorted(CAMERA_NAMES)
    with_boxes = mi_a2_structure(rigid=("arms",))
    without = _analyse(no_boxes, rigid=("arms",))
    for n in CAMERA_NAMES:
        assert without.mirrors[n].tilt_deg > 2 * with_boxes.mirrors[n].tilt_deg, n
        assert with_boxes.energy_share[f"{n} rail box"] > 0
        assert with_boxes.energy_share[f"{n} wall rib"] > 0
    added = built.solid("cradle").volume - no_boxes.cradle.volume
    boxes = sum(float(np.prod(np.subtract(b.hi, b.lo))) for b in c.rail_boxes)
    ribs = sum(wall_rib_solid(r).volume for r in c.wall_ribs)
    assert 0.3 * (boxes + ribs) < added < boxes + ribs
    genus = {b: 1 - a.meshes["cradle"].euler_number // 2 for b, a in ((1, built), (0, no_boxes))}
    assert genus[1] == genus[0] == c.genus


def test_a_weak_cradle_fails_the_tilt_check_and_blocks_when_the_check_blocks(mi_a2, no_boxes):
    """The Mi A2 without its rails' boxes and wall ribs (the feet and webs kept), the rest as
    built: its mirrors tilt past the limit, so `structure.mirror_tilt` fails. Asked to block
    (`tilt_blocking`, whatever `STRUCTURE_BLOCKING` says) it rejects the gate, named in the
    failure lines the build exits 1 with; advisory it is reported failed and the gate passes.
    The gate's own setting is one of the two."""
    _, poses = built_rig(no_boxes, 0.0)
    checks, result = structure_checks(no_boxes, poses, tilt_blocking=True)
    tilt = checks[0]
    assert tilt.name == "structure.mirror_tilt"
    assert tilt.number > MAX_MIRROR_TILT_DEG and not tilt.passed and tilt.blocks
    assert "advisory" not in tilt.detail
    others = [c for c in mi_a2.gate.checks if not c.name.startswith("structure.")]
    assert not any(c.blocks for c in others)  # the Mi A2 as built passes the rest
    blocked = dataclasses.replace(mi_a2.gate, checks=(*others, *checks), structure=result)
    assert not blocked.passed
    assert [line.split(":")[0] for line in blocked.failures()] == ["structure.mirror_tilt"]
    advisory = tilt_and_stress_checks(result, advisory=True, stress_advisory=not STRESS_BLOCKING)
    assert not advisory[0].passed and not advisory[0].blocks
    waved = dataclasses.replace(mi_a2.gate, checks=(*others, *advisory), structure=result)
    assert waved.passed and waved.failures() == []
    gate = tilt_and_stress_checks(result, not STRUCTURE_BLOCKING, not STRESS_BLOCKING)[0]
    assert gate.blocks == STRUCTURE_BLOCKING  # the switch alone decides the gate's


def test_the_plate_doublers_stiffen_the_pixel_8s_back_plate(builds):
    """The Pixel 8's back plate is a strip between its open end and the view cut-back that the
    spring tongue's slot narrows (43 % of the strain energy before the doublers): without its
    doublers (the cradle rebuilt, the rest as built) the back mirror tilts at least 1.3 times
    as far and the back plate holds more of the energy; the doublers are in the cradle (its
    volume grew by most of theirs: they overlap the wall rib) and the genus is unchanged."""
    b = builds.get(ROOT / "phones" / "google_pixel_8.yaml")
    built, with_doublers = b.built, b.gate.structure
    c = built.dims.cradle
    assert sorted(x.camera for x in c.plate_doublers) == sorted(CAMERA_NAMES)
    dims = dataclasses.replace(built.dims, cradle=dataclasses.replace(c, plate_doublers=()))
    bare = BuiltAdapter(built.design, dims, build_cradle(dims), built.arms, built.phone)
    tessellate_all(bare)
    without = _analyse(bare)
    assert without.pitch_mm == with_doublers.pitch_mm
    back = with_doublers.mirrors["back"].tilt_deg
    assert without.mirrors["back"].tilt_deg > 1.3 * back
    assert without.energy_share["back plate"] > with_doublers.energy_share["back plate"]
    added = built.solid("cradle").volume - bare.cradle.volume
    doublers = sum(wall_rib_solid(x).volume for x in c.plate_doublers)
    assert 0.5 * doublers < added <= doublers + 1e-6
    genus = [1 - a.meshes["cradle"].euler_number // 2 for a in (built, bare)]
    assert genus == [c.genus, c.genus]

"""The rail feet and webs as sized (no CAD): on every library phone each foot stands on its
plate's outer face under its rail, stays under the carriage at the slider's lowest end, off
the camera windows, the spring tongue and the screen relief; the web is the head less its
shoulders and the carriage's slot still seats on the chamfers."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from adapter.design import CAMERA_NAMES, resolve
from adapter.profile import load_profile
from adapter.sizing.arm import (
    RAIL_SHOULDER_SPARE_MM,
    RAIL_WEB_COLLAR_MM,
    rail_shoulder_mm,
    rail_web_mm,
)
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.parts import rail_rects, resolve_dims
from adapter.sizing.slider import clamped_play_deg
from adapter.sizing.stiffening import (
    KEEP_OUT_LIFT_MM,
    RAIL_BOX_CLEARANCE_MM,
    RAIL_BOX_MIN_CELL_MM,
    RAIL_FOOT_CLEARANCE_MM,
    WALL_RIB_END_HEIGHT_MM,
    rail_box,
    rail_foot,
    seat_keep_out,
    thick_web,
    tongue_keep_out,
)
from tests.cad_profiles import EXTREMES, write_extreme
from tests.conftest import ROOT

PHONES = sorted((ROOT / "phones").glob("*.yaml"))


@pytest.fixture(scope="module", params=PHONES, ids=lambda p: p.stem)
def sized(request):
    d = resolve(load_profile(request.param))
    return d, resolve_dims(d)


def _k(arm, p):
    """Phone-frame points (n, 3) in the arm's camera frame K."""
    q = np.c_[np.asarray(p, float), np.ones(len(p))]
    return (np.linalg.inv(arm.k2phone) @ q.T).T[:, :3]


def _overlap(a, b) -> bool:
    """Do two (x0, y0, x1, y1) rectangles overlap (more than touch)?"""
    return a[0] < b[2] - 1e-9 and b[0] < a[2] - 1e-9 and a[1] < b[3] - 1e-9 and b[1] < a[3] - 1e-9


def test_every_rail_has_a_foot_on_its_plate_under_the_carriage(sized):
    d, dims = sized
    c = dims.cradle
    for n in CAMERA_NAMES:
        arm = dims.arms[n]
        s = arm.sign
        mine = [b for b in c.rail_feet if (b.lo[2] + b.hi[2]) * s > 0]
        assert mine, f"{n}: no foot"
        for b in mine:
            k = _k(arm, [b.lo, b.hi])
            z0, z1 = sorted(k[:, 2])
            y0, y1 = sorted(k[:, 1])
            # from the plate's outer face (sunk the overlap into it; a lift off it over a
            # keep-out) ...
            assert z0 == pytest.approx(arm.rail_z_mm[0] + KEEP_OUT_LIFT_MM * _lifted(arm, b))
            far, plate = (b.hi[2], c.plate_z_mm[1]) if s > 0 else (b.lo[2], c.plate_z_mm[0])
            assert s * far > s * plate + CUTTER_OVERLAP_MM
            # ... up to a clearance under the carriage at -travel, and short of its wedge face
            assert z1 <= arm.z_carriage_mm[0] - arm.travel_mm - RAIL_FOOT_CLEARANCE_MM + 1e-9
            assert y1 <= arm.y_wedge_mm - RAIL_FOOT_CLEARANCE_MM + 1e-9
            # within the cradle: not past its open end nor its outer side walls
            assert b.lo[1] >= -c.length_mm - 1e-9
            assert max(abs(b.lo[0]), abs(b.hi[0])) <= c.inner_half_x_mm + c.wall_mm + 1e-9
            assert z1 - z0 > CUTTER_OVERLAP_MM


def test_the_feet_keep_off_the_windows_the_tongue_and_the_relief(sized):
    d, dims = sized
    c = dims.cradle
    seat = c.seat
    for n in CAMERA_NAMES:
        s = dims.arms[n].sign
        win = c.windows[n]
        keep = seat_keep_out(seat, n)
        for b in (b for b in c.rail_feet if (b.lo[2] + b.hi[2]) * s > 0):
            rect = (b.lo[0], b.lo[1], b.hi[0], b.hi[1])
            assert not _overlap(rect, (win.lo[0], win.lo[1], win.hi[0], win.hi[1]))
            for r in keep:
                assert not _overlap(rect, r) or _lifted(dims.arms[n], b), (n, rect, r)
    assert seat.tongue is not None and len(seat_keep_out(seat, "back")) == 1
    assert len(seat_keep_out(seat, "front")) == (seat.relief is not None)


def _lifted(arm, b) -> bool:
    """Does box `b` (phone frame) stand `KEEP_OUT_LIFT_MM` or more off `arm`'s plate?"""
    z0 = min(_k(arm, [b.lo, b.hi])[:, 2])
    return z0 >= arm.rail_z_mm[0] + KEEP_OUT_LIFT_MM - 1e-9


def test_over_the_tongue_the_box_and_foot_run_on_lifted_off_the_plate():
    """On the iPhone 13 the tongue's keep-out lies on the camera's side of the back web: the
    back box and foot stand on the plate up to it and run on to the wedge line, over its strip
    a lift off the plate (the tongue bends out into that gap), on the plate either side of it
    (the gap opens toward the camera only: no tunnel)."""
    d = resolve(load_profile(ROOT / "phones" / "apple_iphone_13.yaml"))
    dims = resolve_dims(d)
    c, arm = dims.cradle, dims.arms["back"]
    centre = d.cameras["back"].centre_mm
    (keep,) = seat_keep_out(c.seat, "back")
    wedge = centre[1] + arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM
    for parts in (_mine(c.rail_boxes, arm), _mine(c.rail_feet, arm)):
        over = [b for b in parts if _overlap((b.lo[0], b.lo[1], b.hi[0], b.hi[1]), keep)]
        assert over and all(_lifted(arm, b) for b in over)
        for b in over:
            assert (b.lo[0], b.hi[0], b.hi[1]) == pytest.approx((keep[0], keep[2], wedge))
        on_plate = [b for b in parts if not _lifted(arm, b)]
        assert min(b.hi[1] for b in on_plate) == pytest.approx(keep[1])
        past = [b for b in on_plate if b.hi[1] == pytest.approx(wedge)]
        assert {b.lo[1] for b in past} == {keep[1]}
        assert min(b.hi[0] for b in past) == pytest.approx(keep[0])
        assert max(b.lo[0] for b in past) >= keep[2] - 1e-9
    # the keep-out cut both short (7.2 of 10.7 mm along y) before
    plain = [b for b in _mine(c.rail_boxes, arm) if not _overlap_y(b, keep[1], wedge)]
    assert len(plain) == 3


def _overlap_y(b, y0: float, y1: float) -> bool:
    return b.lo[1] < y1 - 1e-9 and y0 < b.hi[1] - 1e-9


def test_a_keep_out_moves_the_foot_to_the_side_that_keeps_the_rail_root(sized):
    """A keep-out across the foot's upper part leaves the part under the rail's root."""
    d, dims = sized
    arm = dims.arms["back"]
    centre = tuple(d.cameras["back"].centre_mm)
    free = rail_foot(arm, -dims.cradle.length_mm, centre, [])
    lo, hi = free[0].lo, free[0].hi
    root_y1 = centre[1] + arm.rail_y_mm[1]
    band = (lo[0] - 1, root_y1 + 0.5, hi[0] + 1, hi[1] + 1)
    clipped = rail_foot(arm, -dims.cradle.length_mm, centre, [band])
    on_plate = [b for b in clipped if not _lifted(arm, b)]
    assert on_plate and not any(
        _overlap((b.lo[0], b.lo[1], b.hi[0], b.hi[1]), band) for b in on_plate
    )
    # from the open end, or (beside the keep-out) on from where it cut the foot short
    assert {round(b.lo[1], 6) for b in on_plate} <= {round(lo[1], 6), round(band[1], 6)}
    assert min(b.lo[1] for b in on_plate) == pytest.approx(lo[1])


def test_the_web_is_the_head_less_its_shoulders_and_the_slot_still_seats(sized):
    d, dims = sized
    for arm in dims.arms.values():
        head = 2 * arm.rail_half_x_mm
        assert 2 * arm.web_half_y_mm == pytest.approx(rail_web_mm(d))
        assert 2 * arm.web_half_y_mm == pytest.approx(
            max(d.wall_thickness_mm, head - 2 * rail_shoulder_mm(d))
        )
        assert arm.rail_chamfer_mm == pytest.approx(arm.rail_half_x_mm - arm.web_half_y_mm)
        # with the head anywhere its clearance lets it sit across the slot, each edge lands on
        # its chamfer (between the web's face and the chamfer's outer end, less the spare)
        c = d.fits.slider_clearance_mm
        for offset in (-c, 0.0, c):
            landing = arm.slot_half_y_mm + offset - arm.web_half_y_mm
            assert 0.0 <= landing <= arm.rail_chamfer_mm - RAIL_SHOULDER_SPARE_MM + 1e-9
        half_y = (arm.rail_y_mm[1] - arm.rail_y_mm[0]) / 2
        clamped, _ = clamped_play_deg(
            arm.z_carriage_mm[1] - arm.z_carriage_mm[0],
            arm.cavity_half_x_mm - arm.rail_half_x_mm,
            half_y,
            arm.slot_half_y_mm,
            arm.web_half_y_mm,
        )
        assert clamped == 0.0
        # a slot as wide as the head would not seat: the check is not vacuous
        wide = dataclasses.replace(arm, slot_half_y_mm=half_y + 0.1)
        assert clamped_play_deg(1.0, 0.25, half_y, wide.slot_half_y_mm, arm.web_half_y_mm)[0] > 0


def test_the_thick_web_stops_short_of_what_the_seat_needs(sized):
    """The web is thick all the way to the bed face unless the tongue or the relief lies on its
    strip; a keep-out laid across the strip makes it narrow at 45 deg before it, never nearer
    the head than the part the seat was placed around."""
    d, dims = sized
    for n in CAMERA_NAMES:
        arm = dims.arms[n]
        centre = tuple(d.cameras[n].centre_mm)
        if arm.web_thin_half_y_mm > 0:  # clipped: its thin part is a wall, then a third rect
            assert arm.web_thin_half_y_mm == pytest.approx(d.wall_thickness_mm / 2)
            assert len(rail_rects(arm)) == 3
            continue
        assert len(rail_rects(arm)) == 2
        yc = centre[1] + (arm.rail_y_mm[0] + arm.rail_y_mm[1]) / 2
        before = dataclasses.replace(
            arm, web_thick_x_mm=arm.carriage_half_x_mm + RAIL_WEB_COLLAR_MM, web_thin_half_y_mm=1.0
        )
        end = abs(arm.web_x_end_mm)
        along = (before.web_thick_x_mm + end) / 2  # between the seat's part and the bed face
        taper = before.web_half_y_mm - 1.0
        if along - 1 - taper <= before.web_thick_x_mm:
            continue  # a web too short to narrow on its way
        x_mid = centre[0] + arm.sign * arm.web_dir_x * along
        clipped = thick_web(before, centre, [(x_mid - 1, yc - 1, x_mid + 1, yc + 1)])
        assert clipped.web_thin_half_y_mm == 1.0
        assert clipped.web_taper_x_mm() == pytest.approx(along - 1)
        assert clipped.web_thick_x_mm == pytest.approx(along - 1 - taper)
        assert thick_web(before, centre, []).web_thin_half_y_mm == 0.0  # nothing in the way
        # a keep-out off the web's strip changes nothing
        off = thick_web(before, centre, [(x_mid - 1, yc + 5, x_mid + 1, yc + 7)])
        assert off.web_thin_half_y_mm == 0.0


def _mine(boxes, arm):
    return [b for b in boxes if (b.lo[2] + b.hi[2]) * arm.sign > 0]


def test_every_rail_has_a_box_beside_the_carriage_behind_its_wedge(sized):
    """Each rail's box runs along its web from a clearance past the carriage's side to the bed
    face, between the cradle's open end (or a keep-out) and a clearance short of the wedge face,
    from the plate's outer face to the rail's top: out of the carriage's way over its whole
    travel (the carriage only moves along the rail) and out of the bundles (they start at the
    camera, past the wedge face). It has a lid at the rail's top and a cap on the bed face, and
    keeps off the windows, the tongue and the relief."""
    d, dims = sized
    c = dims.cradle
    for n in CAMERA_NAMES:
        arm = dims.arms[n]
        mine = _mine(c.rail_boxes, arm)
        # lid, cap, and a solid or a skin and a thick web; over a keep-out on the camera's
        # side of the web the thick web lifted and, from the bed face to it, on the plate
        assert len(mine) in (3, 4, 5, 6), n
        k = np.array([_k(arm, [b.lo, b.hi]) for b in mine])  # (boxes, 2, 3) in K
        xk = np.sort(k[:, :, 0] * arm.web_dir_x, axis=1)  # toward the bed face
        yk, zk = np.sort(k[:, :, 1], axis=1), np.sort(k[:, :, 2], axis=1)
        assert xk[:, 0].min() == pytest.approx(arm.carriage_half_x_mm + RAIL_BOX_CLEARANCE_MM)
        assert xk[:, 1].max() == pytest.approx(abs(arm.web_x_end_mm))
        assert yk[:, 1].max() <= arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM + 1e-9
        assert yk[:, 0].min() >= -c.length_mm - d.cameras[n].centre_mm[1] - 1e-9
        assert zk[:, 0].min() == pytest.approx(arm.rail_z_mm[0])
        assert zk[:, 1].max() == pytest.approx(arm.rail_z_mm[1])
        t = d.wall_thickness_mm
        lid = [i for i in range(len(mine)) if zk[i, 1] - zk[i, 0] == pytest.approx(t)]
        cap = [i for i in range(len(mine)) if xk[i, 1] - xk[i, 0] == pytest.approx(t)]
        assert lid and cap, n
        win = c.windows[n]
        for b in mine:
            rect = (b.lo[0], b.lo[1], b.hi[0], b.hi[1])
            assert not _overlap(rect, (win.lo[0], win.lo[1], win.hi[0], win.hi[1]))
            for r in seat_keep_out(c.seat, n):
                assert not _overlap(rect, r) or _lifted(arm, b), (n, rect, r)


def test_a_narrow_cell_is_filled_and_a_keep_out_across_the_web_leaves_no_box(sized):
    """The box is hollow (a skin at the open end, the web thickened to the wedge line) only
    where the slot between them is at least `RAIL_BOX_MIN_CELL_MM` wide; a keep-out across the
    web's strip leaves no box; one on the camera's side of the web only narrows it."""
    d, dims = sized
    c = dims.cradle
    for n in CAMERA_NAMES:
        arm = dims.arms[n]
        centre = tuple(d.cameras[n].centre_mm)
        free = rail_box(arm, -c.length_mm, centre, d.wall_thickness_mm, [])
        web_y0 = sum(arm.rail_y_mm) / 2 - arm.web_half_y_mm
        cell = web_y0 - (-c.length_mm - centre[1] + d.wall_thickness_mm)
        assert len(free) == (4 if cell >= RAIL_BOX_MIN_CELL_MM else 3)
        lo = np.min([b.lo for b in free], axis=0)
        hi = np.max([b.hi for b in free], axis=0)
        web_y = centre[1] + sum(arm.rail_y_mm) / 2
        across = (lo[0], web_y - 0.5, hi[0], web_y + 0.5)
        assert rail_box(arm, -c.length_mm, centre, d.wall_thickness_mm, [across]) == []
        edge = web_y + arm.web_half_y_mm + 0.3
        beside = (lo[0], edge, hi[0], hi[1] + 1)
        narrowed = rail_box(arm, -c.length_mm, centre, d.wall_thickness_mm, [beside])
        on_plate = [b for b in narrowed if not _lifted(arm, b)]
        assert on_plate and max(b.hi[1] for b in on_plate) == pytest.approx(edge)
        assert max(b.hi[1] for b in narrowed) == pytest.approx(max(b.hi[1] for b in free))


BOXLESS = {("thick_walls_bottom_clamp", "back")}
"""Rails whose carriage comes within two walls of the bed face: no room for a box beside it
(the 6 mm walls' layout: the back carriage's side lies 1.35 mm from the bed face)."""


@pytest.mark.parametrize("name", [p.stem for p in PHONES] + sorted(EXTREMES))
def test_every_rail_has_its_box_on_every_phone_and_extreme(name, tmp_path):
    """A keep-out on the web's strip beside the web (the screen relief on the small phone's
    thin front web, the tongue) narrows the box, never removes it: each rail of every library
    phone and extreme layout has a box, except where the carriage leaves no room beside it."""
    path = write_extreme(name, tmp_path) if name in EXTREMES else ROOT / "phones" / f"{name}.yaml"
    d = resolve(load_profile(path))
    dims = resolve_dims(d)
    for n in CAMERA_NAMES:
        arm = dims.arms[n]
        room = abs(arm.web_x_end_mm) - arm.carriage_half_x_mm - RAIL_BOX_CLEARANCE_MM
        mine = _mine(dims.cradle.rail_boxes, arm)
        assert bool(mine) == ((name, n) not in BOXLESS), (name, n)
        assert (room >= 2 * d.wall_thickness_mm) == ((name, n) not in BOXLESS), (name, n, room)


def test_each_plate_has_a_wall_rib_on_the_bed_face_beside_the_phone(sized):
    """The rib lies on the bed face (the datum side wall's outer face) a wall thick, outside
    the phone's width; it runs from the open end to the end wall's outer face, as high as the
    rail up to the box's end (behind the wedge face), then tapers to its end height."""
    d, dims = sized
    c = dims.cradle
    bed = c.bed_side * (c.inner_half_x_mm + c.wall_mm)
    for n in CAMERA_NAMES:
        arm = dims.arms[n]
        (rib,) = [r for r in c.wall_ribs if r.camera == n]
        assert bed in rib.x_mm and rib.x_mm[1] - rib.x_mm[0] == pytest.approx(c.wall_mm)
        assert min(abs(x) for x in rib.x_mm) >= d.body_width_mm / 2
        b = rib.bounds()
        assert b.lo[1] == pytest.approx(-c.length_mm) and b.hi[1] == pytest.approx(c.outer_y_max_mm)
        s, centre = arm.sign, d.cameras[n].centre_mm
        face = c.plate_z_mm[1] if s > 0 else c.plate_z_mm[0]
        heights = {round(y, 6): s * (z - face) for y, z in rib.yz_mm}
        assert max(heights.values()) == pytest.approx(s * (centre[2] + s * arm.rail_z_mm[1] - face))
        assert min(heights.values()) == pytest.approx(-CUTTER_OVERLAP_MM)
        tall = [y for y, z in rib.yz_mm if s * (z - face) > WALL_RIB_END_HEIGHT_MM + 1e-6]
        assert max(tall) <= centre[1] + arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM + 1e-9
        at_end = [s * (z - face) for y, z in rib.yz_mm if y == pytest.approx(c.outer_y_max_mm)]
        # past the wedge face the rib clears the arm's body at its lowest where that overhangs
        # (or comes within a clearance of) the rib
        x, reach = d.cameras[n].centre_mm[0], arm.rim_half_mm + RAIL_BOX_CLEARANCE_MM
        over = x - reach < rib.x_mm[1] and rib.x_mm[0] < x + reach
        lowest = s * (centre[2] + s * (arm.min_z_mm - arm.travel_mm) - face)
        past = [s * (z - face) for y, z in rib.yz_mm if y > max(tall) + 1e-9]
        if over:
            assert max(past) <= lowest - RAIL_BOX_CLEARANCE_MM + 1e-9
        else:
            assert max(at_end) == pytest.approx(WALL_RIB_END_HEIGHT_MM)


def test_a_doubler_over_a_keep_out_is_lifted_and_only_over_the_tongue(sized):
    """A plate doubler prism lies on the plate off every keep-out (windows, tongue, relief), or
    over the spring tongue's keep-out only, its base `KEEP_OUT_LIFT_MM` off the plate."""
    d, dims = sized
    c = dims.cradle
    for x in c.plate_doublers:
        n = x.camera
        b = x.bounds()
        rect = (b.lo[0], b.lo[1], b.hi[0], b.hi[1])
        face = c.plate_z_mm[1] if dims.arms[n].sign > 0 else c.plate_z_mm[0]
        base = min(dims.arms[n].sign * (z - face) for _, z in x.yz_mm)
        win = c.windows[n]
        assert not _overlap(rect, (win.lo[0], win.lo[1], win.hi[0], win.hi[1]))
        tongue = tongue_keep_out(c.seat, n)
        for r in seat_keep_out(c.seat, n):
            if _overlap(rect, r):
                assert r in tongue and base == pytest.approx(KEEP_OUT_LIFT_MM), (n, x)
        if base > 0:
            assert any(_overlap(rect, r) for r in tongue), (n, x)


def test_the_pixel_7s_back_doubler_crosses_its_tongue_to_the_rail():
    """The Pixel 7's back tongue lies across the back plate's strip between the bed face and the
    rail: the doubler stands on the plate up to the tongue's keep-out, over it a lift off the
    plate (the tongue bends out into the gap) and on the plate again past it up to the rail's
    head's far face."""
    d = resolve(load_profile(ROOT / "phones" / "google_pixel_7.yaml"))
    dims = resolve_dims(d)
    c, arm = dims.cradle, dims.arms["back"]
    (keep,) = tongue_keep_out(c.seat, "back")
    back = sorted((x for x in c.plate_doublers if x.camera == "back"), key=lambda x: x.x_mm[0])
    assert [x.x_mm for x in back][:2] == [
        pytest.approx((c.bed_side * (c.inner_half_x_mm + c.wall_mm), keep[0])),
        pytest.approx((keep[0], keep[2])),
    ]
    head = d.cameras["back"].centre_mm[0] + arm.rail_half_x_mm
    assert back[2].x_mm == pytest.approx((keep[2], head))
    face = c.plate_z_mm[0]
    bases = [max(z for _, z in x.yz_mm) for x in back]
    assert bases == pytest.approx([face + CUTTER_OVERLAP_MM, face - KEEP_OUT_LIFT_MM, bases[0]])

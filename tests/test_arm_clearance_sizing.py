"""The cradle's stiffening keeps clear of the arms over the whole slider travel, as sized (no
CAD): on every library phone and every schema extreme, each rail foot, rail box, wall rib and
plate doubler (the pieces lifted over the spring tongue included) lies a
`RAIL_BOX_CLEARANCE_MM` (or `RAIL_FOOT_CLEARANCE_MM`) short of where the arm's carriage, body
and hood reach at -travel. The arm's reach is read off its own outlines (not `arm_envelope`'s
boxes), so the sizing's simplification is checked too."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from cad_profiles import EXTREMES, PHONES, write_extreme

from adapter.design import CAMERA_NAMES, resolve
from adapter.profile import load_profile
from adapter.sizing.doubler import PLATE_DOUBLER_HEIGHT_MM
from adapter.sizing.parts import resolve_dims
from adapter.sizing.stiffening import (
    RAIL_BOX_CLEARANCE_MM,
    RAIL_FOOT_CLEARANCE_MM,
    WALL_RIB_END_HEIGHT_MM,
    WallRib,
)

CLEARANCE_MM = min(RAIL_BOX_CLEARANCE_MM, RAIL_FOOT_CLEARANCE_MM)
TOL_MM = 1e-6  # rounding: a gap of exactly the clearance is clear
CASES = [p.stem for p in PHONES] + sorted(EXTREMES)


@pytest.fixture(scope="module", params=CASES)
def sized(request, tmp_path_factory):
    name = request.param
    if name in EXTREMES:
        path = write_extreme(name, tmp_path_factory.mktemp("extremes"))
    else:
        path = next(p for p in PHONES if p.stem == name)
    d = resolve(load_profile(path))
    return d, resolve_dims(d)


def _pieces(arm) -> list[tuple[float, np.ndarray]]:
    """(half width in X_K, (Y, Z) outline in K) of each prism of the arm on the web's side."""
    y0, y1 = arm.carriage_y_mm
    z0, z1 = arm.z_carriage_mm
    out = [(arm.carriage_half_x_mm, np.array([(y0, z0), (y1, z0), (y1, z1), (y0, z1)]))]
    out.append((arm.rim_half_mm, np.array(arm.profile_yz_mm)))
    if arm.hood is not None:
        out.append((arm.hood.half_x_mm, np.array(arm.hood.profile_yz_mm)))
    return out


def _lowest_z(outline: np.ndarray, y0: float, y1: float) -> float:
    """The least Z of a closed (Y, Z) outline over Y in [y0, y1] (inf where it is not there)."""
    zs = [z for y, z in outline if y0 <= y <= y1]
    for (ya, za), (yb, zb) in zip(outline, np.roll(outline, -1, axis=0), strict=True):
        for y in (y0, y1):
            if min(ya, yb) <= y <= max(ya, yb) and ya != yb:
                zs.append(za + (zb - za) * (y - ya) / (yb - ya))
    return min(zs, default=np.inf)


def _reach_failures(arm, centre, x_mm, y_mm, top_k) -> list[str]:
    """Where a prism over phone x `x_mm`, phone y `y_mm` reaching `top_k` along Z_K meets one
    of the arm's pieces (widened by the clearance) at -travel."""
    out = []
    for half_x, outline in _pieces(arm):
        xs = sorted(centre[0] + arm.sign * x for x in (-half_x, half_x))
        if x_mm[1] <= xs[0] - CLEARANCE_MM + TOL_MM or x_mm[0] >= xs[1] + CLEARANCE_MM - TOL_MM:
            continue  # a clearance or more beside it
        gap = CLEARANCE_MM - TOL_MM
        ys = (y_mm[0] - centre[1] - gap, y_mm[1] - centre[1] + gap)
        low = _lowest_z(outline, *ys) - arm.travel_mm
        if top_k > low - CLEARANCE_MM + TOL_MM:
            out.append(f"y {y_mm[0]:.2f}..{y_mm[1]:.2f}: {top_k:.2f} > {low:.2f} - clearance")
    return out


def _rib_failures(rib: WallRib, arm, centre) -> list[str]:
    """The rib's outline, edge by edge along its top, against the arm's reach."""
    top = rib.yz_mm[1:-1]  # the outline starts and ends on the base
    out = []
    for (ya, za), (yb, zb) in zip(top[:-1], top[1:], strict=True):
        top_k = max(arm.sign * (z - centre[2]) for z in (za, zb))
        out += _reach_failures(arm, centre, rib.x_mm, sorted((ya, yb)), top_k)
    return out


def test_the_wall_ribs_keep_clear_of_the_arm_over_its_travel(sized):
    d, dims = sized
    for n in CAMERA_NAMES:
        (rib,) = [r for r in dims.cradle.wall_ribs if r.camera == n]
        assert not _rib_failures(rib, dims.arms[n], d.cameras[n].centre_mm), n


def test_the_rail_boxes_and_feet_keep_clear_of_the_arm_over_its_travel(sized):
    d, dims = sized
    c = dims.cradle
    for n in CAMERA_NAMES:
        arm, centre = dims.arms[n], d.cameras[n].centre_mm
        for b in (*c.rail_boxes, *c.rail_feet):
            if (b.lo[2] + b.hi[2]) * arm.sign <= 0:
                continue  # the other plate's
            top_k = max(arm.sign * (z - centre[2]) for z in (b.lo[2], b.hi[2]))
            x, y = (b.lo[0], b.hi[0]), (b.lo[1], b.hi[1])
            assert not _reach_failures(arm, centre, x, y, top_k), (n, b)


@pytest.mark.parametrize("name", ["small_mirror_38deg", "thick_walls_bottom_clamp"])
def test_a_full_height_rib_over_an_overhanging_arm_fails_the_clearance(name, tmp_path):
    """The check is not empty: the rib the sizing made before the arm's reach capped it (as
    high as the rail from the open end to the box's end, then the straight taper to the end
    height) meets the back arm on these layouts, whose back arm overhangs the datum wall (the
    CAD gate measured 343 and 4781 mm^3 of interference at -travel)."""
    d = resolve(load_profile(write_extreme(name, tmp_path)))
    dims = resolve_dims(d)
    c, arm, centre = dims.cradle, dims.arms["back"], d.cameras["back"].centre_mm
    (rib,) = [r for r in c.wall_ribs if r.camera == "back"]
    face, s = c.plate_z_mm[0], arm.sign
    y0, y1 = rib.yz_mm[0][0], rib.yz_mm[-1][0]
    top = centre[2] + s * arm.rail_z_mm[1]
    y_box = centre[1] + arm.y_wedge_mm - RAIL_BOX_CLEARANCE_MM
    end, base = face + s * WALL_RIB_END_HEIGHT_MM, rib.yz_mm[0][1]
    old = ((y0, base), (y0, top), (y_box, top), (y1, end), (y1, base))
    assert _rib_failures(dataclasses.replace(rib, yz_mm=old), arm, centre)
    assert not _rib_failures(rib, arm, centre)


def _doubler_failures(doubler, arm, centre) -> list[str]:
    """The doubler's top, a polyline (its outline less the two base corners), against the
    arm's reach (the lowest of each piece within a clearance along y, at -travel, less the
    clearance): both are piecewise linear, so comparing them at every corner of either (each
    piece's corners a clearance either side) is exact."""
    top = sorted(doubler.yz_mm[2:])
    ys_top = np.array([y for y, _ in top])
    z_top = np.array([arm.sign * (z - centre[2]) for _, z in top])  # along Z_K
    out = []
    for half_x, outline in _pieces(arm):
        xs = sorted(centre[0] + arm.sign * x for x in (-half_x, half_x))
        x_mm = doubler.x_mm
        if x_mm[1] <= xs[0] - CLEARANCE_MM + TOL_MM or x_mm[0] >= xs[1] + CLEARANCE_MM - TOL_MM:
            continue
        corners = [centre[1] + y + e for y, _ in outline for e in (-CLEARANCE_MM, CLEARANCE_MM)]
        for y in sorted({*ys_top, *corners}):
            if not ys_top[0] <= y <= ys_top[-1]:
                continue
            k = y - centre[1]
            low = _lowest_z(outline, k - CLEARANCE_MM, k + CLEARANCE_MM) - arm.travel_mm
            z = float(np.interp(y, ys_top, z_top))
            if z > low - CLEARANCE_MM + TOL_MM:
                out.append(f"y {y:.2f}: {z:.2f} > {low:.2f} - clearance")
    return out


def test_the_plate_doublers_keep_clear_of_the_arm_over_its_travel(sized):
    """Each doubler's top (stepped and sloped under the arm's lower face, chamfered along the
    view's lower face) against the reach of its plate's arm."""
    d, dims = sized
    for doubler in dims.cradle.plate_doublers:
        n = doubler.camera
        assert np.isfinite([*doubler.x_mm, *np.ravel(doubler.yz_mm)]).all(), doubler
        assert not _doubler_failures(doubler, dims.arms[n], d.cameras[n].centre_mm), n


def test_a_doubler_flat_at_its_greatest_height_fails_the_clearance():
    """The check is not empty: the Pixel 8's back doubler is `PLATE_DOUBLER_HEIGHT_MM` high
    only behind the arm's lower face; made that high over its whole length (a flat top) it
    meets the back arm at -travel."""
    path = next(p for p in PHONES if p.stem == "google_pixel_8")
    d = resolve(load_profile(path))
    dims = resolve_dims(d)
    arm, centre = dims.arms["back"], d.cameras["back"].centre_mm
    (doubler,) = [b for b in dims.cradle.plate_doublers if b.camera == "back"]
    face = dims.cradle.plate_z_mm[0]
    high = face - PLATE_DOUBLER_HEIGHT_MM
    assert doubler.bounds().lo[2] == pytest.approx(high)
    flat = (*doubler.yz_mm[:2], *((y, high) for y, _ in doubler.yz_mm[2:]))
    assert _doubler_failures(dataclasses.replace(doubler, yz_mm=flat), arm, centre)
    assert not _doubler_failures(doubler, arm, centre)

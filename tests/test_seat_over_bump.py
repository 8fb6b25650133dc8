"""A phone whose spring tongue lands on its camera bar (a new user's Pixel 9 from the template:
a 64 x 22 mm bar 2.5 mm proud across the back): the tongue's dome presses the bar's flat top,
as the sizing designs it, and the seating check sees that preload. It used to probe the dome
from the body's face, read a 2 mm gap, find no preload and fail the phone at 0.92 deg."""

from __future__ import annotations

import shutil

import pytest
from cad_profiles import ROOT

from adapter.cad.assembly import build_parts, tessellate_all
from adapter.design import resolve
from adapter.gate.phone_seat import SEAT_TILT_LIMIT_DEG, seating
from adapter.gate.poses import built_rig
from adapter.profile import load_profile

pytestmark = pytest.mark.cad

PROFILE = """\
extends: base/common.yaml
phone:
  name: "Pixel 9 from the template"
  body:
    height_mm: 152.8
    width_mm: 72.0
    thickness_mm: 8.5
    corner_radius_mm: 10.0
    provenance:
      default: {status: estimated, note: "spec sheet from memory"}
  keep_out:
    - {name: buttons, side: right, start_mm: 30, length_mm: 40,
       provenance: {status: estimated, note: "photos"}}
cameras:
  back:
    optical_centre: {from_top_mm: 14.0, from_left_mm: 14.0}
    bump: {centre_from_top_mm: 18.0, centre_from_left_mm: 36.0, width_mm: 64.0,
           length_mm: 22.0, height_mm: 2.5, corner_radius_mm: 8.0}
    fov: {diagonal_deg: 82}
    image: {width_px: 4080, height_px: 3072}
    provenance:
      default: {status: estimated, note: "photos and a spec sheet"}
  front:
    optical_centre: {from_top_mm: 10.0, from_left_mm: 36.0}
    bump: null
    fov: {diagonal_deg: 95}
    image: {width_px: 4000, height_px: 3000}
    provenance:
      default: {status: estimated, note: "photos and a spec sheet"}
design:
  mirror: {side_mm: 30, angle_deg: 55, distance_mm: 25}
"""


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bar_phone")
    shutil.copytree(ROOT / "phones" / "base", folder / "base")
    (folder / "bar_phone.yaml").write_text(PROFILE)
    b = build_parts(resolve(load_profile(folder / "bar_phone.yaml")))
    tessellate_all(b)
    return b


def test_the_tongue_lands_on_the_camera_bar(built):
    tongue, bar = built.dims.cradle.seat.tongue, built.design.cameras["back"].bump
    x, y, z = tongue.dome.apex_mm
    assert abs(x - bar.centre_mm[0]) < bar.size_x_mm / 2 - bar.corner_radius_mm
    assert abs(y - bar.centre_mm[1]) < bar.size_y_mm / 2
    # the apex reaches past the bar's top (not the body's face) by the designed preload
    assert z == pytest.approx(bar.centre_mm[2] - bar.height_mm + 0.5)


def test_the_tongue_on_the_bar_preloads_the_phone_onto_its_pads(built):
    rig, _ = built_rig(built, 0.0)
    s = seating(built, rig)
    assert s.tongue_reach_mm == pytest.approx(0.5, abs=0.08)
    assert "front" in s.held
    assert s.worst_tilt_deg <= SEAT_TILT_LIMIT_DEG

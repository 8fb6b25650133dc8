"""A camera bump in the body's rounded corner on a thin phone (issue 12's random_12_36: 5.4 mm
thin, a 14.6 mm corner, the bump in the corner): the profile rules refuse a bump whose outline
leaves the body's (the cradle met it in its corner wall), and a bump as far into the corner as
they allow clears the cradle built round it."""

from __future__ import annotations

import math

import pytest
import yaml

from adapter.cad.cradle import build_cradle
from adapter.cad.export import tessellate
from adapter.cad.phone_dummy import build_phone_dummy
from adapter.cad.validity import interference_failures
from adapter.design import resolve
from adapter.errors import ProfileError
from adapter.gate.phone_seat import preload_relieved
from adapter.profile import load_profile
from adapter.profile.rules import CORNER_TOLERANCE_MM
from adapter.sizing.parts import resolve_dims
from tests.conftest import ROOT

pytestmark = pytest.mark.cad

CORNER_MM, BUMP_MM, BUMP_RADIUS_MM = 14.6, 16.0, 4.0


def _corner_phone(tmp_path, past_mm: float):
    """A thin phone whose back bump (a 16 mm square, 4 mm round) sits on the corner's diagonal,
    its outline `past_mm` past the body's rounded corner (negative: inside)."""
    data = yaml.safe_load((ROOT / "tests/bad_profiles/_good.yaml").read_text())
    r, rb = CORNER_MM, BUMP_RADIUS_MM
    # the bump's inner corner e + rb from both edges: sqrt(2) (r - e - rb) - (r - rb) = past
    e = r - rb - (past_mm + r - rb) / math.sqrt(2)
    c = round(e + BUMP_MM / 2, 4)
    data["phone"]["body"].update(thickness_mm=5.4, corner_radius_mm=r, width_mm=84.5, height_mm=161)
    data["phone"]["keep_out"] = []
    back = data["cameras"]["back"]
    back["optical_centre"] = {"from_top_mm": c, "from_left_mm": c}
    back["bump"] = {
        "centre_from_top_mm": c,
        "centre_from_left_mm": c,
        "width_mm": BUMP_MM,
        "length_mm": BUMP_MM,
        "height_mm": 0.8,
        "corner_radius_mm": rb,
    }
    path = tmp_path / f"corner_{past_mm:+g}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_bump_as_far_into_the_corner_as_the_rules_allow_clears_the_cradle(tmp_path):
    with pytest.raises(ProfileError, match="past the body's rounded corner"):
        load_profile(_corner_phone(tmp_path, 0.3))
    design = resolve(load_profile(_corner_phone(tmp_path, CORNER_TOLERANCE_MM / 2)))
    bump = design.cameras["back"].bump
    # the bump's square footprint does reach into the round (this is the corner case)
    assert abs(bump.centre_mm[0]) + bump.size_x_mm / 2 > design.body_width_mm / 2 - CORNER_MM / 2
    dims = resolve_dims(design)
    meshes = {
        "cradle": tessellate(build_cradle(dims)),
        "phone_dummy": tessellate(build_phone_dummy(design)),
    }
    assert interference_failures(preload_relieved(dims.cradle.seat, meshes), "seated") == []

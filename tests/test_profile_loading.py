"""Loading profiles: strict YAML scalars, `extends` merging, `--set` overrides, provenance."""

from __future__ import annotations

import numpy as np
import pytest

from adapter.errors import ProfileError
from adapter.profile import load_profile
from adapter.profile.summary import estimated_fields, estimated_pct, provenance_counts
from adapter.profile.yaml_strict import parse_scalar, read_yaml_text
from tests.conftest import MI_A2, ROOT

GOOD = ROOT / "tests" / "bad_profiles" / "_good.yaml"


@pytest.mark.parametrize(
    "text, value",
    [
        ("50", 50),
        ("-3", -3),
        ("1e-3", 1e-3),
        ("2.5", 2.5),
        (".5", 0.5),
        ("true", True),
        ("false", False),
        ("no", "no"),
        ("yes", "yes"),
        ("on", "on"),
        ("null", None),
        ("~", None),
        ("'55'", "55"),
        ('"x"', "x"),
        ("0o17", "0o17"),
        ("1_000", "1_000"),
        ("12:30", "12:30"),
        ("[1, 2]", [1, 2]),
    ],
)
def test_scalars_follow_yaml_1_2_core_rules(text, value):
    assert parse_scalar(text) == value
    assert type(parse_scalar(text)) is type(value)


def test_nan_and_inf_parse_as_floats_for_the_schema_to_reject():
    assert parse_scalar(".nan") != parse_scalar(".nan")
    assert parse_scalar("-.inf") == float("-inf")


def test_duplicate_key_reports_line():
    with pytest.raises(ProfileError) as info:
        read_yaml_text("a: 1\nb:\n  c: 1\n  c: 2\n", "x.yaml")
    problem = info.value.problems[0]
    assert (problem.path, problem.line) == ("b.c", 4)


def test_mi_a2_loads():
    loaded = load_profile(MI_A2)
    assert loaded.profile.design.mirror.angle_deg == 55
    assert loaded.profile.phone.body.height_mm == 158.7
    assert len(loaded.digest()) == 64


def test_extends_merges_deeply_and_child_wins(tmp_path):
    (tmp_path / "base.yaml").write_text(GOOD.read_text())
    child = tmp_path / "child.yaml"
    child.write_text("extends: base.yaml\ndesign:\n  mirror:\n    angle_deg: 50\n")
    loaded = load_profile(child)
    assert loaded.profile.design.mirror.angle_deg == 50
    assert loaded.profile.design.mirror.distance_mm == 25  # kept from the base
    assert [p.split("/")[-1] for p in loaded.chain] == ["base.yaml", "child.yaml"]


def test_extends_into_subfolder_is_allowed(tmp_path):
    (tmp_path / "base").mkdir()
    (tmp_path / "base" / "common.yaml").write_text(GOOD.read_text())
    child = tmp_path / "p.yaml"
    child.write_text("extends: base/common.yaml\n")
    assert load_profile(child).profile.phone.name == "Test phone"


def test_set_overrides_one_value():
    loaded = load_profile(MI_A2, ["design.mirror.angle_deg=50", "design.slider.travel_mm=7"])
    assert loaded.profile.design.mirror.angle_deg == 50
    assert loaded.profile.design.slider.travel_mm == 7
    assert loaded.digest() != load_profile(MI_A2).digest()


@pytest.mark.parametrize(
    "override, rule",
    [
        ("design.mirror.angle_deg=95", "design.mirror.angle_deg = 95: must be between 30 and 75"),
        ("design.mirror.angle_deg=abc", "design.mirror.angle_deg = 'abc': must be a number"),
        (
            "design.mirror.colour=5",
            "design.mirror.colour: unknown key (allowed here: side_mm, "
            "thickness_mm, kind, angle_deg, distance_mm)",
        ),
        ("phone.keep_out.name=x", "phone.keep_out.name: cannot be set from the command line"),
        ("design.mirror.angle_deg", "expected key=value"),
        ("=5", "expected key=value"),
        ("design.mirror.distance_mm=5", "2 b_m must exceed l_m sin(beta)"),
    ],
)
def test_bad_set_is_rejected_with_the_rule(override, rule):
    with pytest.raises(ProfileError) as info:
        load_profile(MI_A2, [override])
    text = str(info.value)
    assert rule in text
    assert text.startswith(f"{MI_A2} (--set):")


def test_set_is_validated_like_the_file():
    with pytest.raises(ProfileError) as from_set:
        load_profile(MI_A2, ["design.mirror.angle_deg=95"])
    assert from_set.value.problems[0].rule == "must be between 30 and 75"


def test_provenance_covers_every_number():
    loaded = load_profile(MI_A2)
    counts = provenance_counts(loaded.profile)
    body_numbers, camera_numbers, keep_out_numbers = 4, (2 + 6 + 3 + 2) + (2 + 3 + 2), 2 * 2
    assert sum(counts.values()) == body_numbers + camera_numbers + keep_out_numbers
    assert counts["sourced"] == 3 + 1 + 1  # body (3), both focal lengths
    fields = estimated_fields(loaded.profile)
    assert "phone.body.corner_radius_mm" in fields
    assert "cameras.back.fov.focal_length_mm" not in fields
    assert "phone.keep_out[1].length_mm" in fields
    assert 0 < estimated_pct(loaded.profile) < 100


def test_missing_provenance_is_named(tmp_path):
    text = GOOD.read_text().replace(
        '      default: {status: measured, note: "test data"}\n  keep_out',
        "      height_mm: {status: measured, note: calipers}\n  keep_out",
    )
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with pytest.raises(ProfileError) as info:
        load_profile(path)
    assert "no provenance for width_mm, thickness_mm, corner_radius_mm" in str(info.value)


def _outside_rounded_rect(px, py, w, h, r):
    """Signed distance (mm, > 0 outside) of points from a w x h rectangle with corner radius r,
    corner at the origin (the textbook rounded-box distance: an oracle independent of the rule)."""
    qx = np.abs(px - w / 2) - (w / 2 - r)
    qy = np.abs(py - h / 2) - (h / 2 - r)
    out = np.hypot(np.maximum(qx, 0), np.maximum(qy, 0))
    return out + np.minimum(np.maximum(qx, qy), 0) - r


def test_bump_past_corner_is_how_far_its_outline_leaves_the_body():
    from adapter.profile.rules import bump_past_corner_mm
    from adapter.profile.schema_phone import Body, Bump

    rng = np.random.default_rng(3)
    prov = {"default": {"status": "estimated", "note": "test"}}
    body = Body(height_mm=150, width_mm=70, thickness_mm=6, corner_radius_mm=12, provenance=prov)
    t = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    for _ in range(200):
        side, rb = rng.uniform(4, 20), rng.uniform(0, 9)
        rb = min(rb, side / 2)
        cx, cy = rng.uniform(side / 2, side / 2 + 10, 2)  # in the top-left corner's reach
        bump = Bump(
            centre_from_top_mm=cy,
            centre_from_left_mm=cx,
            width_mm=side,
            length_mm=side,
            height_mm=1,
            corner_radius_mm=rb,
        )
        # the bump's outline: its inner square's corners, each grown by rb
        h = side / 2 - rb
        pts = [
            (cx + sx * h + rb * np.cos(t), cy + sy * h + rb * np.sin(t))
            for sx in (-1, 1)
            for sy in (-1, 1)
        ]
        worst = max(_outside_rounded_rect(x, y, 70, 150, 12).max() for x, y in pts)
        assert bump_past_corner_mm(body, bump) == pytest.approx(max(worst, 0.0), abs=1e-4)


def test_a_bump_past_the_rounded_corner_is_refused_in_one_line(tmp_path):
    # issue 12's random_12_36: a 5.4 mm body with a 14.6 mm corner, the bump's square footprint
    # past the round (the cradle met it in the corner wall: 7.4 mm^3 of interference)
    (tmp_path / "base.yaml").write_text((ROOT / "tests/bad_profiles/_good.yaml").read_text())
    (tmp_path / "p.yaml").write_text(
        "extends: base.yaml\nphone: {body: {corner_radius_mm: 14.6, thickness_mm: 5.4}}\n"
        "cameras: {back: {optical_centre: {from_top_mm: 8, from_left_mm: 8}, bump: "
        "{centre_from_top_mm: 8.3, centre_from_left_mm: 8.3, width_mm: 16.5, length_mm: 16.5, "
        "height_mm: 0.8, corner_radius_mm: 4.1}}}\n"
    )
    with pytest.raises(ProfileError) as info:
        load_profile(tmp_path / "p.yaml")
    (line,) = info.value.lines()
    # the bump's inner corner 4.15 mm from both edges: sqrt(2) (14.6 - 4.15) - (14.6 - 4.1)
    assert "cameras.back.bump: the bump reaches 4.28 mm past the body's rounded corner" in line

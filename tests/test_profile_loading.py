"""Loading profiles: strict YAML scalars, `extends` merging, `--set` overrides, provenance."""

from __future__ import annotations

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

"""The phone library in phones/: every profile validates, carries provenance for every number,
and the Mi A2 still resolves exactly as before it was moved onto phones/base/common.yaml."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from adapter.cli import main
from adapter.errors import ProfileError
from adapter.profile import load_profile
from adapter.profile.summary import estimated_fields, estimated_pct, provenance_counts

ROOT = Path(__file__).resolve().parent.parent
PHONES = ROOT / "phones"
BASE = PHONES / "base" / "common.yaml"
PROFILES = sorted(PHONES.glob("*.yaml"))
# The issue asks for these at least (galaxy_a54 was left out: every geometric number would be a
# guess).
EXPECTED = {
    "mi_a2",
    "google_pixel_7",
    "google_pixel_8",
    "apple_iphone_13",
    "apple_iphone_15",
    "samsung_galaxy_s23",
}


def test_library_holds_the_expected_phones():
    assert {p.stem for p in PROFILES} >= EXPECTED


@pytest.mark.parametrize("path", PROFILES, ids=lambda p: p.stem)
def test_profile_validates_and_extends_the_base(path):
    loaded = load_profile(path)
    assert Path(loaded.chain[0]).resolve() == BASE.resolve(), "every phone starts from the base"
    # the shared values really come from the base, not from a copy in the phone's file
    assert loaded.profile.targets.subject_height_m == 1.8
    assert loaded.profile.design.mirror.kind == "first_surface"


@pytest.mark.parametrize("path", PROFILES, ids=lambda p: p.stem)
def test_every_number_has_a_status_and_a_note(path):
    profile = load_profile(path).profile
    for group in (profile.phone.body, profile.cameras.front, profile.cameras.back):
        for leaf, entry in group.statuses().items():
            assert entry is not None, leaf
            assert entry.note.strip(), leaf


@pytest.mark.parametrize("path", PROFILES, ids=lambda p: p.stem)
def test_estimated_share_is_reported_and_below_100_pct(path):
    profile = load_profile(path).profile
    pct = estimated_pct(profile)
    assert 0 <= pct < 100
    counts = provenance_counts(profile)
    assert counts["sourced"] + counts["measured"] > 0
    # the listed estimated fields agree with the share
    assert len(estimated_fields(profile)) == counts["estimated"]


@pytest.mark.parametrize("path", PROFILES, ids=lambda p: p.stem)
def test_cameras_sit_on_their_faces(path):
    """Positions are seen from each camera's face; a centred punch hole is at width / 2."""
    profile = load_profile(path).profile
    width = profile.phone.body.width_mm
    for cam in (profile.cameras.front, profile.cameras.back):
        assert 0 < cam.optical_centre.from_left_mm < width
        assert 0 < cam.optical_centre.from_top_mm < profile.phone.body.height_mm / 2


def test_mi_a2_resolves_as_its_golden_file():
    # tests/golden/mi_a2_resolved.json pins the Mi A2's resolution (first made before the
    # profile moved onto `extends: base/common.yaml`). A difference means the phone changed:
    # see tests/golden/README.md (regenerate with tests/golden/regen.py only for a meant change).
    from tests.golden import regen

    text = (ROOT / "tests" / "golden" / "mi_a2_resolved.json").read_text()
    loaded = load_profile(PHONES / "mi_a2.yaml")
    assert loaded.profile.model_dump(mode="json") == json.loads(text)
    assert regen.mi_a2_resolved() == text  # the script writes exactly the file compared
    assert len(loaded.chain) == 2


def test_base_is_not_a_phone():
    with pytest.raises(ProfileError) as err:
        load_profile(BASE)
    assert {p.path for p in err.value.problems} >= {"phone", "cameras"}


def test_phones_command_lists_each_phone_with_its_estimated_share(capsys, tmp_path):
    assert main(["phones", str(PHONES), "--out", str(tmp_path)]) == 0  # an empty check cache
    out = capsys.readouterr().out
    for path in PROFILES:
        line = next(ln for ln in out.splitlines() if ln.startswith(path.stem + " "))
        assert " loads " in line and line.rstrip().endswith("not checked") and "%" in line
    assert "common" not in out, "the base must not be listed as a phone"


def test_phones_verbose_lists_the_estimated_fields(capsys):
    assert main(["phones", str(PHONES), "--verbose"]) == 0
    out = capsys.readouterr().out
    expected = estimated_fields(load_profile(PHONES / "apple_iphone_13.yaml").profile)
    assert "cameras.back.bump.height_mm" in expected
    block = out.split("apple_iphone_13", 1)[1].split("\napple_iphone_15", 1)[0]
    assert [
        ln.split("estimated: ", 1)[1] for ln in block.splitlines() if "estimated: " in ln
    ] == expected

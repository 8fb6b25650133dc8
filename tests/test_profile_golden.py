"""Golden bad-profile corpus: each tests/bad_profiles/NAME.yaml sits beside NAME.expected, the
exact message lines it must produce. The corpus covers syntax, types, ranges, unknown and
duplicate keys, refused tags, `extends` cycles and escapes, and cross-field build rules."""

from __future__ import annotations

from pathlib import Path

import pytest

from adapter.errors import ProfileError
from adapter.profile import load_profile
from tests.conftest import ROOT, run_cli

CORPUS = ROOT / "tests" / "bad_profiles"
CASES = sorted(p.stem for p in CORPUS.glob("*.yaml") if not p.stem.startswith("_"))


def test_corpus_is_large_and_complete():
    assert len(CASES) >= 20
    missing = [c for c in CASES if not (CORPUS / f"{c}.expected").is_file()]
    assert not missing, f"cases without an .expected file: {missing}"


def test_corpus_base_is_valid(in_root):
    load_profile("tests/bad_profiles/_good.yaml")


@pytest.mark.parametrize("case", CASES)
def test_bad_profile_message(case, in_root):
    expected = (CORPUS / f"{case}.expected").read_text().strip()
    with pytest.raises(ProfileError) as info:
        load_profile(f"tests/bad_profiles/{case}.yaml")
    assert "\n".join(info.value.lines()) == expected


def _problem_line_ok(line: str) -> bool:
    head = line.split(":", 1)[0]
    return head.startswith("tests/bad_profiles/") and head.endswith(".yaml")


@pytest.mark.parametrize(
    "case",
    [
        "angle_out_of_range",
        "duplicate_key",
        "python_tag",
        "binary",
        "extends_self",
        "mirror_too_large",
        "alias_bomb",
        "deep_nesting",
        "key_with_newline",
        "extends_long_name",
    ],
)
def test_cli_rejects_with_status_2_no_traceback_no_output(case, tmp_path, cli):
    out = tmp_path / "out"
    result = cli("analyze", f"tests/bad_profiles/{case}.yaml", "--out", str(out))
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert lines and all(_problem_line_ok(line) for line in lines), result.stderr
    assert not out.exists(), "a rejected profile must write nothing"


def test_debug_shows_traceback(tmp_path):
    result = run_cli(
        "--debug", "analyze", "tests/bad_profiles/angle_out_of_range.yaml", "--out", str(tmp_path)
    )
    assert result.returncode != 0
    assert "Traceback" in result.stderr and "ProfileError" in result.stderr


def test_python_tag_builds_nothing(tmp_path, in_root):
    marker = tmp_path / "owned"
    profile = tmp_path / "evil.yaml"
    profile.write_text(f'notes: !!python/object/apply:os.system ["touch {marker}"]\n')
    with pytest.raises(ProfileError):
        load_profile(profile)
    assert not marker.exists()


def test_every_problem_is_reported_not_just_the_first(tmp_path):
    profile = tmp_path / "two.yaml"
    text = (CORPUS / "_good.yaml").read_text()
    text = text.replace("angle_deg: 55", "angle_deg: 95").replace("height_mm: 150", "height_mm: -1")
    profile.write_text(text)
    with pytest.raises(ProfileError) as info:
        load_profile(profile)
    paths = [p.path for p in info.value.problems]
    assert "design.mirror.angle_deg" in paths and "phone.body.height_mm" in paths


def test_messages_name_the_file_that_set_the_value(tmp_path):
    base = tmp_path / "base.yaml"
    base.write_text((CORPUS / "_good.yaml").read_text().replace("angle_deg: 55", "angle_deg: 99"))
    child = tmp_path / "child.yaml"
    child.write_text("extends: base.yaml\nphone:\n  body:\n    width_mm: 1\n")
    with pytest.raises(ProfileError) as info:
        load_profile(child)
    where = {p.path: Path(p.file).name for p in info.value.problems}
    assert where == {"design.mirror.angle_deg": "base.yaml", "phone.body.width_mm": "child.yaml"}

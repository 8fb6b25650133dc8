"""The command line: analyze, schema, phones and --help, run as a user would."""

from __future__ import annotations

import json

import pytest

from tests.conftest import run_cli


def test_analyze_prints_table_and_writes_json(mi_a2_analysis):
    result = mi_a2_analysis  # `python -m adapter analyze phones/mi_a2.yaml`, once per session
    assert result.returncode == 0, result.stderr
    assert "alpha_virtual" in result.stdout and "47.082" in result.stdout
    data = json.loads((result.folder / "analysis.json").read_text())
    assert data["closed_form"]["front"]["alpha_virtual_deg"] == pytest.approx(47.082, abs=1e-3)
    assert data["inputs"]["mirror_angle_deg"] == 55


def test_analyze_json_to_stdout_equals_file(tmp_path, cli):
    result = cli(
        "analyze",
        "phones/mi_a2.yaml",
        "--json",
        "--out",
        str(tmp_path),
        "--set",
        "design.mirror.angle_deg=50",
    )
    assert result.returncode == 0, result.stderr
    printed = json.loads(result.stdout)
    assert printed == json.loads((tmp_path / "mi_a2.analysis" / "analysis.json").read_text())
    assert printed["inputs"]["mirror_angle_deg"] == 50
    assert printed["overrides"] == ["design.mirror.angle_deg=50"]


def test_analyze_does_not_import_build123d(mi_a2_analysis):
    assert mi_a2_analysis.returncode == 0, mi_a2_analysis.stderr
    assert "numpy" in mi_a2_analysis.imported  # the import timings were read
    cad = {m for m in mi_a2_analysis.imported if m.split(".")[0] in ("build123d", "OCP")}
    assert not cad, sorted(cad)[:5]


def test_schema_is_json_schema():
    result = run_cli("schema")
    assert result.returncode == 0
    schema = json.loads(result.stdout)
    assert set(schema["required"]) == {"phone", "cameras", "design", "targets"}


def test_phones_lists_profiles():
    result = run_cli("phones")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "mi_a2" in result.stdout and "Xiaomi Mi A2" in result.stdout
    assert "loads" in result.stdout and "%" in result.stdout


@pytest.mark.parametrize(
    "args", [["--help"], ["analyze", "--help"], ["schema", "--help"], ["phones", "--help"]]
)
def test_help_has_examples(args, cli):
    result = cli(*args)
    assert result.returncode == 0
    assert "example" in result.stdout


def test_unknown_command_is_bad_input():
    result = run_cli("frobnicate")
    assert result.returncode == 2
    assert "Traceback" not in result.stderr


def test_missing_file_is_bad_input(tmp_path, cli):
    result = cli("analyze", "phones/nope.yaml", "--out", str(tmp_path))
    assert result.returncode == 2
    assert result.stderr.strip() == "phones/nope.yaml: file not found"

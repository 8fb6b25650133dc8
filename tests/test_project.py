"""Project hygiene: CI runs the README's test command, and the code stays ruff-clean."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys

import pytest

from tests.conftest import ROOT


def _readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    block = re.search(r"## Quick start.*?```sh\n(.*?)```", text, re.S)
    assert block, "README has no quick-start block"
    return [line for line in block.group(1).splitlines() if line.strip()]


def test_readme_quick_start_is_two_commands_and_ci_runs_the_test_one():
    commands = _readme_commands()
    assert len(commands) == 2
    assert "pytest" in commands[1]
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert commands[1] in ci


def test_ci_checks_lint_format_and_types():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    for line in (
        ".venv/bin/python -m ruff check .",
        ".venv/bin/python -m ruff format --check .",
        ".venv/bin/python -m mypy",
    ):
        assert line in ci, line


def test_readme_gives_the_fast_lane():
    assert 'pytest -q -m "not cad and not slow"' in (ROOT / "README.md").read_text()


def test_readme_first_command_uses_the_default_profile():
    assert "phones/mi_a2.yaml" in _readme_commands()[0]


def test_readme_commands_make_and_use_a_venv_that_git_ignores():
    """Debian and Ubuntu refuse `pip install` into the system Python (PEP 668): each command
    makes the venv and runs everything from it, and the venv is never committed."""
    for command in _readme_commands():
        steps = [s.strip() for s in command.split("&&")]
        assert steps[0] == "python3 -m venv .venv"
        assert all(s.startswith(".venv/bin/") for s in steps[1:]), command
    ignored = (ROOT / ".gitignore").read_text().split()
    assert ".venv/" in ignored
    text = (ROOT / "README.md").read_text()
    assert "Python 3.11" in text and "minutes" in text


@pytest.mark.skipif(
    shutil.which("ruff") is None
    and subprocess.run([sys.executable, "-m", "ruff", "--version"], capture_output=True).returncode
    != 0,
    reason="ruff not installed (it is in the [test] extra)",
)
def test_ruff_clean():
    result = subprocess.run(
        [sys.executable, "-m", "ruff", "check", str(ROOT)], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_analysis_never_imports_the_cad_or_adapter():
    """`analysis/` is pure numpy: `adapter` uses it, never the reverse."""
    offenders = []
    for path in sorted((ROOT / "analysis").glob("*.py")):
        for n, line in enumerate(path.read_text().splitlines(), 1):
            words = line.strip().split()
            if (
                words[:1] in (["import"], ["from"])
                and len(words) > 1
                and (words[1].split(".")[0] in ("adapter", "build123d", "OCP"))
            ):
                offenders.append(f"{path.name}:{n}: {line.strip()}")
    assert not offenders


def test_the_export_verifier_imports_nothing_from_the_tool():
    """bench/verify_*.py check the exported files independently of the tool's code."""
    offenders = []
    paths = sorted((ROOT / "bench").glob("verify_*.py"))
    assert len(paths) >= 3, "the verifier's modules moved"
    for path in paths:
        for n, line in enumerate(path.read_text().splitlines(), 1):
            words = line.strip().split()
            if words[:1] in (["import"], ["from"]) and words[1].split(".")[0] == "adapter":
                offenders.append(f"{path.name}:{n}: {line.strip()}")
    assert not offenders


CAD_IMPORT = re.compile(
    r"^\s*(from|import)\s+(build123d|OCP|adapter\.(cad|build|gate|sweep))\b", re.M
)
CAD_COMMAND = re.compile(r"\b(run_cli|cli|main)\(\s*\[?\s*\"(build|check|coupon)\"")
LANES = {
    "cad": lambda text: CAD_IMPORT.search(text) or CAD_COMMAND.search(text),
    "slicer": lambda text: "prusa-slicer" in text,
    "browser": lambda text: "chromium." in text,
}


def test_every_test_module_is_in_its_lanes():
    """A module that builds CAD (imports it or runs a command that does) carries
    `pytestmark = pytest.mark.cad`; one that drives the slicer or the browser carries that
    mark on the module or on each test that does (the fast lane is -m "not cad and not slow").
    A module whose `build` commands are all refused before any CAD work says so in a
    module-level `NO_CAD_BECAUSE = "..."` instead."""
    missing = []
    for path in sorted((ROOT / "tests").glob("test_*.py")):
        text = path.read_text()
        if path.name == "test_project.py":
            continue  # this rule's own patterns are in it
        stmt = re.search(r"^pytestmark\s*=\s*(\[.*?^\]|.*?$)", text, re.M | re.S)
        module_marks = set(re.findall(r"pytest\.mark\.(\w+)", stmt.group(1) if stmt else ""))
        for lane, needs in LANES.items():
            if not needs(text):
                continue
            if lane == "cad" and "cad" not in module_marks and "\nNO_CAD_BECAUSE = " not in text:
                missing.append(f"{path.name}: pytestmark = pytest.mark.cad")
            elif lane != "cad" and lane not in module_marks and f"mark.{lane}" not in text:
                missing.append(f"{path.name}: pytest.mark.{lane}")
    assert not missing, missing


def test_the_lane_rule_sees_a_cad_module():
    assert LANES["cad"]("import numpy\nfrom adapter.cad.arm import build_arm\n")
    assert LANES["cad"]('    done = run_cli("build", "phones/mi_a2.yaml")')
    assert LANES["cad"]('    done = cli("check", "phones/mi_a2.yaml")')
    assert not LANES["cad"]("x = \"'build123d' in sys.modules\"\nfrom adapter.design import x")

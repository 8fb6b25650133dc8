"""Every exported STL and the 3MF plate slice without errors in PrusaSlicer (command line)."""

from __future__ import annotations

import shutil
import subprocess

import pytest
from cad_profiles import BASE

from adapter.build import build_adapter
from adapter.cad.assembly import PRINTED_PARTS
from adapter.profile import load_profile

SLICER = shutil.which("prusa-slicer")
pytestmark = pytest.mark.skipif(
    SLICER is None, reason="prusa-slicer is not installed (the .ci/run script installs it)"
)


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    folder = tmp_path_factory.mktemp("slice") / "mi_a2"
    build_adapter(load_profile(BASE), folder)
    return folder


@pytest.mark.parametrize("name", [*(f"{n}.stl" for n in PRINTED_PARTS), "plate.3mf"])
def test_slices_without_errors(out, name, tmp_path):
    gcode = tmp_path / "part.gcode"
    done = subprocess.run(
        [SLICER, "--export-gcode", str(out / name), "--output", str(gcode)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    text = gcode.read_text(errors="replace")
    assert "G1" in text
    log = (done.stdout + done.stderr).lower()
    assert "[error]" not in log and "error:" not in log, log
    assert "slicing result exported" in log

"""Every exported STL and the 3MF plate slice without errors in PrusaSlicer (command line).
The plate is the session's one slice of it (`mi_a2_plate_sliced`), which test_print_settings
reads too."""

from __future__ import annotations

import subprocess

import pytest

from adapter.cad.assembly import PRINTED_PARTS
from tests.slicer import SLICER

pytestmark = [
    pytest.mark.cad,
    pytest.mark.slicer,
    pytest.mark.skipif(
        SLICER is None, reason="prusa-slicer is not installed (the .ci/run script installs it)"
    ),
]


@pytest.fixture(scope="module")
def out(mi_a2_outputs):
    return mi_a2_outputs.folder


def _assert_sliced(done: subprocess.CompletedProcess, gcode: str) -> None:
    assert done.returncode == 0, done.stdout + done.stderr
    assert "G1" in gcode
    log = (done.stdout + done.stderr).lower()
    assert "[error]" not in log and "error:" not in log, log
    assert "slicing result exported" in log


@pytest.mark.parametrize("name", [f"{n}.stl" for n in PRINTED_PARTS])
def test_slices_without_errors(out, name, tmp_path):
    gcode = tmp_path / "part.gcode"
    done = subprocess.run(
        [SLICER, "--export-gcode", str(out / name), "--output", str(gcode)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    _assert_sliced(done, gcode.read_text(errors="replace"))


def test_the_plate_slices_without_errors(mi_a2_plate_sliced):
    _assert_sliced(mi_a2_plate_sliced.done, mi_a2_plate_sliced.gcode)

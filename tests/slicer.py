"""What the slicing tests share: PrusaSlicer where it is installed (`.ci/run` installs it), a
skip mark where it is not, one STL sliced at a fixed layer height, and the extruding moves of
the G-code it writes."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

SLICER = shutil.which("prusa-slicer")
NEEDS_SLICER = pytest.mark.skipif(
    SLICER is None, reason="prusa-slicer is not installed (.ci/run installs it)"
)
SLICE_TIMEOUT_S = 300


def slice_at_layers(stl: Path, gcode: Path, layer_mm: float) -> subprocess.CompletedProcess:
    """PrusaSlicer's command line on `stl` into `gcode`: every layer (the first too)
    `layer_mm` high, no skirt; the finished process (its return code unchecked)."""
    assert SLICER is not None
    layers = ["--layer-height", str(layer_mm), "--first-layer-height", str(layer_mm)]
    return subprocess.run(
        [SLICER, "--export-gcode", str(stl), *layers, "--skirts", "0", "--output", str(gcode)],
        capture_output=True,
        text=True,
        timeout=SLICE_TIMEOUT_S,
        check=False,
    )


def extrusions(gcode: str) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """(z, start xy, end xy) of every extruding G1 move (absolute or relative E)."""
    out, x, y, z, e, relative = [], 0.0, 0.0, 0.0, 0.0, False
    for line in gcode.splitlines():
        line = line.split(";", 1)[0].strip()
        if line.startswith("M83"):
            relative = True
        elif line.startswith("M82"):
            relative = False
        elif line.startswith("G92"):
            m = re.search(r"E(-?[\d.]+)", line)
            if m:
                e = float(m.group(1))
        elif line.startswith(("G1 ", "G0 ")):
            words = dict((w[0], float(w[1:])) for w in line.split()[1:] if w[0] in "XYZE")
            nx, ny, nz = words.get("X", x), words.get("Y", y), words.get("Z", z)
            extruded = False
            if "E" in words:
                de = words["E"] if relative else words["E"] - e
                e = e + de if relative else words["E"]
                extruded = de > 0
            if extruded and (nx, ny) != (x, y):
                out.append((nz, np.array([x, y]), np.array([nx, ny])))
            x, y, z = nx, ny, nz
    return out

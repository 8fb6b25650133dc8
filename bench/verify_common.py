"""What bench/verify_exports.py and bench/verify_step.py share: a check's result, the
tolerances that are not the STEP's, mesh genus and manifold conversion, and the gate's
tolerances read off report.json. Imports nothing from `adapter/`. Lengths in mm."""

from __future__ import annotations

import re
from dataclasses import dataclass

import manifold3d
import numpy as np
import trimesh

NS_3MF = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"
VOLUME_REL_TOL = 0.005
"""A reloaded mesh's volume within 0.5 % of the report's (the B-rep solid's)."""
BED_Z_MM = 1e-6
"""A print lies on z = 0 to within this."""
SIZE_TOL_MM = 0.01
"""The report rounds print sizes to 0.01 mm."""
PLATE_MATCH_MM = 1e-5
"""The 3MF writes vertices to 1e-6 mm: an object matches its STL (float32) to this."""


@dataclass(frozen=True)
class Result:
    """One check: its name, whether it passed, the figure found and the target."""

    name: str
    passed: bool
    value: str
    target: str

    def line(self) -> str:
        return (
            f"{'pass' if self.passed else 'FAIL'}  {self.name}: {self.value} (target {self.target})"
        )


def _genus(mesh: trimesh.Trimesh) -> int:
    return int(round((2 - mesh.euler_number) / 2))


def _manifold(mesh: trimesh.Trimesh) -> manifold3d.Manifold:
    return manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.asarray(mesh.vertices, np.float32),
            tri_verts=np.asarray(mesh.faces, np.uint32),
        )
    )


def _limit(report: dict, check: str, pattern: str) -> list[float]:
    """Numbers read off the target text of the report's check `check` (the gate's tolerance)."""
    for c in report["checks"]:
        if c["name"].startswith(check):
            found = re.findall(pattern, c["target"])
            if found:
                return [float(x) for x in (found[0] if isinstance(found[0], tuple) else found)]
    raise ValueError(f"report.json has no check {check} with a target like {pattern!r}")

"""The gate's stiffness checks: the voxel finite-element model of the cradle and both arms
(`adapter.structure.model`) at the design slider position, each mirror's tilt and the peak
stress against their limits.

Both checks are reported (report.json, the report) on every build; whether they block the
build is `STRUCTURE_BLOCKING`.
"""

from __future__ import annotations

from adapter.cad.assembly import BuiltAdapter
from adapter.checks import Check
from adapter.design import CAMERA_NAMES
from adapter.gate.poses import PoseReading
from adapter.structure.model import (
    E_PLA_MPA,
    HANDLING_LOAD_N,
    StructureResult,
    analyse,
)

MAX_MIRROR_TILT_DEG = 0.05
"""Largest tilt of a mirror's seat under the rig's weight plus the handling loads: 0.05 deg
turns a virtual camera by 0.1 deg, a few pixels at f = 3256 px (issue 11)."""
MAX_STRESS_MPA = 10.0
"""Largest von Mises stress: PLA yields at about 50 MPa printed and creeps under lasting load
well below that; 10 MPa leaves a factor of 5 (issue 11)."""
STRUCTURE_BLOCKING = False
"""Whether a failed stiffness check rejects the build. Off for now: with the phone seat of
today (plates with play on the phone's faces, one screw) and the rails and arms of today, every
library phone's mirrors tilt 0.4-0.9 deg under the 2 N handling load (bench/RESULTS.md), and
the seat, rail and arm redesigns of issue 11 (A, B) are not merged yet. The figures are
reported on every build; turn this on once those land."""


def structure_checks(
    built: BuiltAdapter, poses: dict[str, PoseReading]
) -> tuple[list[Check], StructureResult | None]:
    """`structure.mirror_tilt` and `structure.stress` of the built adapter, with the mirror
    poses read back at the design slider position."""
    meshes = built.placed_meshes(0.0, with_phone=False)
    mirror2phone = {n: poses[n].mirror2phone for n in CAMERA_NAMES}
    advisory = not STRUCTURE_BLOCKING
    try:
        result = analyse(meshes, built.dims, built.design, mirror2phone)
    except ValueError as exc:
        return [
            Check(
                name,
                False,
                "no model",
                target,
                str(exc),
                None,
                limit,
                advisory,
            )
            for name, target, limit in (
                ("structure.mirror_tilt", f"< {MAX_MIRROR_TILT_DEG:g} deg", MAX_MIRROR_TILT_DEG),
                ("structure.stress", f"< {MAX_STRESS_MPA:g} MPa", MAX_STRESS_MPA),
            )
        ], None
    return tilt_and_stress_checks(result, advisory), result


def tilt_and_stress_checks(result: StructureResult, advisory: bool) -> list[Check]:
    """The two checks of a model result."""
    m = result.mirrors
    worst = max(m.values(), key=lambda x: x.tilt_deg)
    model = (
        f"voxel FE, {result.elements} elements at {result.pitch_mm:g} mm, E = "
        f"{E_PLA_MPA / 1000:g} GPa, {result.mass_g:.0f} g with the glass"
    )
    tilt = Check(
        "structure.mirror_tilt",
        worst.tilt_deg < MAX_MIRROR_TILT_DEG,
        ", ".join(f"{n} {m[n].tilt_deg:.3f} deg" for n in CAMERA_NAMES),
        f"< {MAX_MIRROR_TILT_DEG:g} deg",
        f"own weight (any direction) plus {HANDLING_LOAD_N:g} N at each arm tip (any "
        f"direction); own weight alone: "
        + ", ".join(f"{n} {m[n].gravity_tilt_deg:.3f} deg" for n in CAMERA_NAMES)
        + f"; {model}",
        worst.tilt_deg,
        MAX_MIRROR_TILT_DEG,
        advisory,
    )
    at = ", ".join(f"{x:.0f}" for x in result.peak_stress_at_mm)
    stress = Check(
        "structure.stress",
        result.peak_stress_mpa < MAX_STRESS_MPA,
        f"{result.peak_stress_mpa:.2f} MPa",
        f"< {MAX_STRESS_MPA:g} MPa",
        f"peak von Mises, same loads, at ({at}) mm in the phone frame; {model}",
        result.peak_stress_mpa,
        MAX_STRESS_MPA,
        advisory,
    )
    return [tilt, stress]

"""The gate's stiffness checks: the voxel finite-element model of the cradle and both arms
(`adapter.structure.model`) at the design slider position, each mirror's tilt and the peak
stress against their limits.

Both checks are reported (report.json, the report) on every build; whether they block the
build is `STRUCTURE_BLOCKING` (the tilt) and `STRESS_BLOCKING` (the stress).
"""

from __future__ import annotations

from adapter.cad.assembly import BuiltAdapter
from adapter.checks import Check
from adapter.design import CAMERA_NAMES
from adapter.gate.poses import PoseReading
from adapter.structure.model import (
    E_PLA_MPA,
    HANDLING_LOAD_N,
    PITCH_MM,
    StructureResult,
    analyse,
)

MAX_MIRROR_TILT_DEG = 0.05
"""Largest tilt of a mirror's seat under the rig's weight plus the handling loads: 0.05 deg
turns a virtual camera by 0.1 deg, a few pixels at f = 3256 px (issue 11)."""
MAX_STRESS_MPA = 10.0
"""Largest von Mises stress: PLA yields at about 50 MPa printed and creeps under lasting load
well below that; 10 MPa leaves a factor of 5 (issue 11)."""
STRESS_BLOCKING = True
"""Whether a failed `structure.stress` rejects the build: on, every library phone's peak stress
is under 6 MPa (bench/RESULTS.md), with the limit at 10."""
STRUCTURE_BLOCKING = True
"""Whether a failed `structure.mirror_tilt` rejects the build. On: modelled honestly at the 3 mm
pitch (no phone coarser, `MAX_ELEMENTS`), every library phone's mirrors tilt 0.030-0.048 deg
under the rig's weight plus 2 N at each tip (the Pixel 8's back the highest; under 0.01 deg
under their own weight alone: docs/structure.md), so a layout that tilts a mirror past the
limit is rejected like any other failed check (the weak-cradle test in
tests/test_structure_gate.py). Turned off, the check is reported as advisory with
`ADVISORY_REASON`."""
ADVISORY_REASON = (
    "advisory (STRUCTURE_BLOCKING off): every library phone passes at the 3 mm pitch, the "
    "whole rig tilting 0.030-0.048 deg under its weight plus the 2 N tip loads "
    "(docs/structure.md)"
)
"""Why the tilt check does not block, shown in its detail while `STRUCTURE_BLOCKING` is off."""


def structure_checks(
    built: BuiltAdapter, poses: dict[str, PoseReading], tilt_blocking: bool | None = None
) -> tuple[list[Check], StructureResult | None]:
    """`structure.mirror_tilt` and `structure.stress` of the built adapter, with the mirror
    poses read back at the design slider position. `tilt_blocking` says whether a failed tilt
    rejects the build; None (the gate's) reads `STRUCTURE_BLOCKING` (a seam: a test asks for
    either behaviour whatever the switch's setting)."""
    meshes = built.placed_meshes(0.0, with_phone=False)
    mirror2phone = {n: poses[n].mirror2phone for n in CAMERA_NAMES}
    advisory = not (STRUCTURE_BLOCKING if tilt_blocking is None else tilt_blocking)
    stress_advisory = not STRESS_BLOCKING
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
                adv,
            )
            for name, target, limit, adv in (
                (
                    "structure.mirror_tilt",
                    f"< {MAX_MIRROR_TILT_DEG:g} deg",
                    MAX_MIRROR_TILT_DEG,
                    advisory,
                ),
                ("structure.stress", f"< {MAX_STRESS_MPA:g} MPa", MAX_STRESS_MPA, stress_advisory),
            )
        ], None
    return tilt_and_stress_checks(result, advisory, stress_advisory), result


COARSE_NOTE = " (coarser than the gate's pitch: the model converges from below, so it reads low)"
"""Added to the model's description when a rig too large for `MAX_ELEMENTS` is modelled
coarser than `PITCH_MM`."""
ENERGY_SHOWN = 5
"""Regions named in the strain-energy breakdown of the tilt check's detail (the largest)."""


def energy_text(result: StructureResult) -> str:
    """Where the compliance is: each region's share of the strain energy under the handling
    loads (all six tip cases; the weight's without them), largest first."""
    shares = list(result.energy_share.items())[:ENERGY_SHOWN]
    if not shares:
        return "no strain energy"
    return "strain energy by region: " + ", ".join(
        f"{name} {100 * share:.0f} %" for name, share in shares
    )


def tilt_and_stress_checks(
    result: StructureResult, advisory: bool, stress_advisory: bool | None = None
) -> list[Check]:
    """The two checks of a model result; `advisory` for the tilt, `stress_advisory` for the
    stress (default: the same)."""
    if stress_advisory is None:
        stress_advisory = advisory
    m = result.mirrors
    worst = max(m.values(), key=lambda x: x.tilt_deg)
    model = (
        f"voxel FE, {result.elements} elements at {result.pitch_mm:g} mm, E = "
        f"{E_PLA_MPA / 1000:g} GPa, {result.mass_g:.0f} g with the glass"
        + (COARSE_NOTE if result.pitch_mm > PITCH_MM else "")
    )
    tilt = Check(
        "structure.mirror_tilt",
        worst.tilt_deg < MAX_MIRROR_TILT_DEG,
        ", ".join(f"{n} {m[n].tilt_deg:.3f} deg" for n in CAMERA_NAMES),
        f"< {MAX_MIRROR_TILT_DEG:g} deg",
        f"own weight (any direction) plus {HANDLING_LOAD_N:g} N at each arm tip (any "
        f"direction); own weight alone: "
        + ", ".join(f"{n} {m[n].gravity_tilt_deg:.3f} deg" for n in CAMERA_NAMES)
        + f"; {model}; {energy_text(result)}"
        + (f"; {ADVISORY_REASON}" if advisory else ""),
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
        stress_advisory,
    )
    return [tilt, stress]

"""The stray-light hood against every ray bundle: the part of each arm inside its hood's outline
(`adapter.sizing.hood`), as built and placed at each slider position, intersected with both
views' bundles (`adapter.gate.occlusion.bundle_solids`) and its nearest distance to them
measured. The hood is sized to stay `HOOD_RAY_CLEARANCE_MM` out of the reflected view it runs
beside; this check proves it on the tessellated arm, for its own view and the other camera's.

Units mm, g; phone frame.
"""

from __future__ import annotations

import manifold3d
import numpy as np

from adapter.checks import Check
from adapter.gate.occlusion import INTRUSION_TOLERANCE_MM3, Bundle, bundle_solids
from adapter.sizing.hood import HOOD_RAY_CLEARANCE_MM, HoodDims

GAP_SEARCH_MM = 20.0
"""Clearances are measured up to this (a larger gap is reported as this value)."""


def hood_region(hood: HoodDims) -> manifold3d.Manifold:
    """The hood's outline (its (Y, Z) prism along X) in the arm's build frame K, as a solid."""
    section = manifold3d.CrossSection([[list(p) for p in hood.profile_yz_mm]])
    prism = manifold3d.Manifold.extrude(section, 2 * hood.half_x_mm)
    # extrude runs along the section's z: map (x, y, z) -> (X = z - half_x, Y = x, Z = y)
    m = np.array([[0.0, 0.0, 1.0, -hood.half_x_mm], [1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])
    return prism.transform(m)


def built_hood(built, camera: str) -> manifold3d.Manifold | None:
    """The arm's material inside its hood's outline (build frame K); None without a hood."""
    arm = built.arms[f"arm_{camera}"]
    if arm.dims.hood is None:
        return None
    return built.manifold(f"arm_{camera}") ^ hood_region(arm.dims.hood)


def hood_checks(
    built,
    bundles: dict[float, list[Bundle]],
    cameras: tuple[str, ...],
    hoods: dict[str, manifold3d.Manifold] | None = None,
) -> list[Check]:
    """`occlusion.hood.<camera>` for each arm with a hood: its intrusion into every bundle of
    both views at every slider offset in `bundles` ({offset: bundles}), and its nearest gap.
    `hoods` ({camera: solid in the arm's build frame}) replaces the built hoods (a seam for
    tests: a hood moved into a view)."""
    out = []
    density = built.design.printer.filament_density_g_cm3
    for cam in cameras:
        hood = built_hood(built, cam) if hoods is None else hoods.get(cam)
        if hood is None:
            continue
        worst_gap, where, intrusion = float("inf"), "", 0.0
        for off, found in bundles.items():
            placed = hood.transform(built.arms[f"arm_{cam}"].dims.arm2phone(off)[:3, :4])
            for bundle in found:
                for part in bundle_solids(bundle):
                    intrusion += max(0.0, (placed ^ part).volume())
                    gap = placed.min_gap(part, GAP_SEARCH_MM)
                    if gap < worst_gap:
                        worst_gap, where = gap, f"the {bundle.name} view at {off:+g} mm"
        dims = built.arms[f"arm_{cam}"].dims.hood
        grams = hood.volume() * density / 1000
        ok = intrusion <= INTRUSION_TOLERANCE_MM3
        out.append(
            Check(
                f"occlusion.hood.{cam}",
                ok,
                (
                    f"clear of every ray bundle; nearest {worst_gap:.2f} mm ({where})"
                    if ok
                    else f"{intrusion:.3f} mm^3 inside the ray bundles"
                ),
                f"nothing in any view's rays (sized {HOOD_RAY_CLEARANCE_MM:g} mm clear)",
                f"hood {dims.length_mm:.1f} mm long at {dims.edge_angle_deg:.1f} deg, "
                f"{2 * dims.half_x_mm:.0f} mm wide, {grams:.1f} g"
                + ("" if dims.covers_view else f"; {dims.needed_length_mm:.1f} mm would cover"),
                worst_gap,
                0.0,
            )
        )
    return out

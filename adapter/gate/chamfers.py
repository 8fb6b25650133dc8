"""Gate check `print.bed_chamfers`: every fit that touches the bed as printed (each arm's carriage
channel and web slot, at the arm's bed face) has its elephant's-foot chamfer
(`ELEPHANT_FOOT_CHAMFER_MM`), read off the arm's mesh: a band round the mouth's nominal outline,
half the chamfer wide, is empty in the first layer's height above the bed and is plastic a
layer above the chamfer (manifold3d). The cradle's fits stand clear of its bed: the phone's
cavity lies a wall above it, the rails' heads far above it (only their webs reach it)."""

from __future__ import annotations

import manifold3d
import trimesh

from adapter.cad.assembly import BuiltAdapter
from adapter.cad.validity import to_manifold
from adapter.checks import Check
from adapter.design import CAMERA_NAMES
from adapter.sizing.base import ELEPHANT_FOOT_CHAMFER_MM
from adapter.sizing.parts import ArmDims

BED_BAND_MM = 0.15
"""Height above the bed in which the band must be empty (inside the chamfer)."""
ABOVE_GAP_MM = 0.1
"""The reference band starts this far past the chamfer."""
ABOVE_BAND_MM = 0.3
"""Height of the reference band."""
LEFT_LIMIT = 0.05
"""Largest share of the reference plastic left in the bed band: chamfered."""


def mouths(d: ArmDims) -> dict[str, tuple[tuple[float, float], tuple[float, float]]]:
    """The bed-side mouths (X, Y) in K of the arm's fits: the carriage channel and its web slot
    (out to the carriage's outer face)."""
    wd = d.web_dir_x
    yc = (d.rail_y_mm[0] + d.rail_y_mm[1]) / 2
    xs = sorted((wd * d.cavity_half_x_mm, wd * d.carriage_half_x_mm))
    return {
        "channel": (
            (-d.cavity_half_x_mm, d.cavity_y_mm[0]),
            (d.cavity_half_x_mm, d.cavity_y_mm[1]),
        ),
        "web slot": ((xs[0], yc - d.slot_half_y_mm), (xs[1], yc + d.slot_half_y_mm)),
    }


def _band(lo, hi, grow: float, z0: float, z1: float) -> manifold3d.Manifold:
    def rect(g: float) -> manifold3d.Manifold:
        return manifold3d.Manifold.cube(
            (hi[0] - lo[0] + 2 * g, hi[1] - lo[1] + 2 * g, z1 - z0)
        ).translate((lo[0] - g, lo[1] - g, z0))

    return rect(grow) - rect(0.0)


def left_share(d: ArmDims, mesh: trimesh.Trimesh) -> dict[str, float]:
    """Per mouth: plastic in the band next to the bed over plastic in the band above the
    chamfer (0: chamfered, about 1: a square edge)."""
    part = to_manifold(mesh)
    c, z = ELEPHANT_FOOT_CHAMFER_MM, d.z_top_mm  # the bed face (the arm prints on it)
    out = {}
    for name, (lo, hi) in mouths(d).items():
        at_bed = (part ^ _band(lo, hi, c / 2, z - BED_BAND_MM, z)).volume()
        z_ref = z - c - ABOVE_GAP_MM
        above = (part ^ _band(lo, hi, c / 2, z_ref - ABOVE_BAND_MM, z_ref)).volume()
        scale = BED_BAND_MM / ABOVE_BAND_MM
        out[name] = float(at_bed / (above * scale)) if above > 0 else 1.0
    return out


def chamfer_check(shares: dict[str, dict[str, float]]) -> Check:
    worst = max(v for s in shares.values() for v in s.values())
    bad = [f"{arm} {m}" for arm, s in shares.items() for m, v in s.items() if v > LEFT_LIMIT]
    n = sum(len(s) for s in shares.values())
    return Check(
        "print.bed_chamfers",
        not bad,
        f"{n} bed-side fit mouths chamfered {ELEPHANT_FOOT_CHAMFER_MM:g} mm x 45 deg"
        if not bad
        else "square bed-side edge: " + ", ".join(bad),
        f"<= {LEFT_LIMIT:.0%} of the plastic in a {ELEPHANT_FOOT_CHAMFER_MM / 2:g} mm band round "
        f"each mouth left in the first {BED_BAND_MM:g} mm",
        "; ".join(f"{arm} {m} {v:.1%}" for arm, s in shares.items() for m, v in s.items()),
        worst,
        LEFT_LIMIT,
    )


def chamfer_checks(built: BuiltAdapter) -> list[Check]:
    shares = {}
    for cam in CAMERA_NAMES:
        name = f"arm_{cam}"
        shares[name] = left_share(built.arms[name].dims, built.meshes[name])
    return [chamfer_check(shares)]

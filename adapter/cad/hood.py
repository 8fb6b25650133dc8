"""Solids of the optional stray-light hood (sized in `adapter.sizing.hood`), in the arm's build
frame K: a prism along X_K fused to the arm body before its cuts, so the pocket's cut (open at
+v, out through the arm) runs on through it as the glass's slot, and a cut that gives that slot
its clearance above the glass's front face."""

from __future__ import annotations

from build123d import Plane, Polygon, Solid, extrude

from adapter.cad.geom import box, loc
from adapter.sizing.parts import ArmDims


def hood_adds(d: ArmDims) -> list[Solid]:
    """The hood's prism (nothing when the arm has no hood)."""
    if d.hood is None:
        return []
    outline = Polygon(*d.hood.profile_yz_mm, align=None)
    return [extrude(Plane.YZ * outline, amount=d.hood.half_x_mm, both=True)]


def hood_cuts(d: ArmDims) -> list[Solid]:
    """The slot's room above the glass through the hood and the hood's void, open at the bed face
    (nothing when the arm has no hood)."""
    if d.hood is None:
        return []
    lo, hi = d.hood.slot_mirror_mm
    out = [loc(d.mirror_in_k) * box(lo, hi)]
    if d.hood.void_yz_mm is not None:
        outline = Polygon(*d.hood.void_yz_mm, align=None)
        out.append(extrude(Plane.YZ * outline, amount=d.hood.void_half_x_mm, both=True))
    return out

"""The cradle as it is with the phone in: its spring tongue bent back by the preload, for the
exported assembly (`assembly.step`). The printed cradle (its STL, the 3MF) keeps the free
tongue, whose dome reaches `PRELOAD_INTERFERENCE_MM` past the phone's face by design; in the
assembly that reach is taken up by the tongue's deflection, so the assembly's bodies touch at
the dome instead of overlapping, and an interference check on the STEP sees what a person
holding the adapter would: nothing passes through anything.

Phone frame, mm. The tongue is turned as a rigid lever about its root's inner edge (a bent
cantilever's shape differs from it by hundredths of a mm over its length): far enough that
the dome's crown moves back by exactly the preload.
"""

from __future__ import annotations

import math

import numpy as np
from build123d import Axis, Shape, Solid
from OCP.BOPAlgo import BOPAlgo_CellsBuilder
from OCP.collections import List_TopoDS_Shape

from adapter.cad.geom import box, one_solid
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.seat import Tongue


def tongue_turn_deg(t: Tongue, deflection_mm: float) -> float:
    """The turn (degrees) about the tongue's root's inner edge that moves its dome's sphere,
    and so the crown's highest point, back by `deflection_mm`. The sphere's centre lies
    `along` from the root and `down` below the inner face (negative: behind it); turned by
    phi it is at -along sin(phi) + down cos(phi), which must be down - deflection."""
    dome = t.dome
    along = float(np.hypot(dome.apex_mm[0] - t.root_mm[0], dome.apex_mm[1] - t.root_mm[1]))
    down = dome.sign * (dome.apex_mm[2] - t.z_mm[1]) - dome.sphere_radius_mm
    r = math.hypot(along, down)
    # -along sin(phi) + down cos(phi) = r cos(phi + psi), cos(psi) = down / r, sin(psi) = along / r
    psi = math.atan2(along, down)
    return math.degrees(math.acos((down - deflection_mm) / r) - psi)


def with_tongue_deflected(cradle: Solid, t: Tongue, deflection_mm: float) -> Solid:
    """`cradle` with the tongue `t` turned back (away from the phone) so its dome's crown
    moves by `deflection_mm`. The tongue is taken out by a box over its footprint (to the
    middle of its slot at the sides and the tip, from its root) and put back turned; its root
    face turns into the plate, so the two fuse into one solid. Raises ValueError if the
    booleans do not give one solid."""
    (rx, ry), (ux, uy) = t.root_mm, t.direction
    half = t.width_mm / 2 + t.slot_mm / 2
    reach = t.length_mm + t.slot_mm / 2
    outer, inner = t.z_mm
    s = t.dome.sign
    ov = CUTTER_OVERLAP_MM
    zs = sorted((outer - s * ov, t.dome.apex_mm[2] + s * ov))
    ends = [(rx, ry), (rx + ux * reach, ry + uy * reach)]
    if ux:
        lo = (min(e[0] for e in ends), ry - half, zs[0])
        hi = (max(e[0] for e in ends), ry + half, zs[1])
    else:
        lo = (rx - half, min(e[1] for e in ends), zs[0])
        hi = (rx + half, max(e[1] for e in ends), zs[1])
    cutter = box(lo, hi)
    tongue = one_solid(cradle.intersect(cutter), "the cradle's tongue")
    # about the root's inner edge, the turn that takes the tip away from the phone (-s z)
    pivot = (rx, ry, inner)
    across = (-uy * s, ux * s, 0.0)
    turned = tongue.rotate(Axis(pivot, across), tongue_turn_deg(t, deflection_mm))
    out = one_solid(_outside_plus(cradle, cutter, turned), "the cradle with its tongue deflected")
    out.label = cradle.label
    return out


def _shapes(*shapes: Shape) -> List_TopoDS_Shape:
    out = List_TopoDS_Shape()
    for s in shapes:
        out.Append(s.wrapped)
    return out


def _outside_plus(base: Solid, cutter: Solid, added: Solid) -> Shape:
    """(base - cutter) + added in one general fuse (OCCT's cells builder): a cut and then a
    fuse of the whole cradle took 0.7 s, this 0.3 s."""
    cells = BOPAlgo_CellsBuilder()
    for s in (base, cutter, added):
        cells.AddArgument(s.wrapped)
    cells.Perform()
    cells.AddToResult(_shapes(base), _shapes(cutter, added), 1, False)
    cells.AddToResult(_shapes(added), _shapes(), 1, False)
    cells.RemoveInternalBoundaries()
    return Shape.cast(cells.Shape())

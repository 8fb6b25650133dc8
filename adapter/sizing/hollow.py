"""The arm's hollow wedge: which flexure cuts open into it, the ribs that split it into cells,
and the handles (genus) the voids give the arm. In camera frame K (see `adapter.sizing.parts`);
pure arithmetic.

The hollow (`adapter.sizing.arm`) is a closed box behind the seat plate, open to the pocket only
through the flexures' cuts that reach it. Under a load at the arm's tip the seat plate, cut
through along its middle by the latch's slot and beside it by the springs', takes most of the
arm's strain energy (the gate's model: 5-8 % of the whole rig's on the iPhone 13 and Pixel 7,
more than the arm's side walls, lid and carriage). A rib across the hollow beside the latch's
cut, from the lid to the seat plate, holds the plate where it is cut: each rib
`HOLLOW_RIB_THICKNESS_MM` thick, in a plane of constant X_K (along the mirror's slope), standing
on the lid as the arm prints (bed face down), so it prints without support.
"""

from __future__ import annotations

import numpy as np

from adapter.sizing.mount import Flexure, MountDims

HOLLOW_RIB_THICKNESS_MM = 1.2
"""Thickness of a hollow's rib: three 0.4 mm lines. The gate's model (Pixel 7, whole rig):
no ribs 0.043 / 0.064 deg, 1.2 mm ribs 0.039 / 0.062 deg for 3.5 g, a wall's 2 mm 0.038 / 0.062
deg for 5.9 g: a rib works in its own plane, where a thin one is nearly as stiff."""
HOLLOW_RIB_MARGIN_MM = 0.4
"""Least plastic between a hollow's rib and a flexure's cut beside it (one 0.4 mm line): the
rib never thins a cut's wall to a film, and never enters the room a flexure bends into."""


def cut_top_z(f: Flexure, yz) -> float:
    """Z in K of a flexure's cut's corner nearest the bed face (its room's far, deep corner)."""
    return max(yz(v, f.relief_n_mm)[1] for v in (f.v_root_mm, f.v_tip_mm + f.slot_mm))


def cut_reaches(f: Flexure, hollow, yz) -> bool:
    """Whether a flexure's cut (a box in the mirror frame, seen in (Y, Z)) overlaps the hollow
    (a convex polygon in (Y, Z)): separating-axis test of two convex polygons, with a margin so
    that a touch does not count."""
    (_, v0, n0), (_, v1, n1) = f.slot_box()
    box = [yz(v0, n0), yz(v1, n0), yz(v1, n1), yz(v0, n1)]
    for poly in (box, list(hollow)):
        for i in range(len(poly)):
            (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
            ax = np.array((y1 - y0, x0 - x1))
            pa = [float(np.dot(ax, p)) for p in box]
            pb = [float(np.dot(ax, p)) for p in hollow]
            if max(pa) <= min(pb) + 1e-6 or max(pb) <= min(pa) + 1e-6:
                return False
    return True


def _cut_x(f: Flexure) -> tuple[float, float]:
    """X_K range of a flexure's cut (u = -X_K), its slots included."""
    lo, hi = f.slot_box()[0][0], f.slot_box()[1][0]
    return -hi, -lo


def hollow_cells(
    mount: MountDims, hollow, yz, half_x_mm: float, rib_mm: float = HOLLOW_RIB_THICKNESS_MM
) -> tuple[tuple[float, float], ...]:
    """The X_K ranges of the hollow's cells: the hollow (X within +-`half_x_mm`) less a rib
    `rib_mm` thick beside the latch's cut on each side, `HOLLOW_RIB_MARGIN_MM` from it, where
    the gap to the next cut leaves that margin on its other side too. One cell (no rib) when
    there is no room, no latch, or a cell no cut reaches (it would be sealed: a second shell)."""
    whole = ((-half_x_mm, half_x_mm),)
    spans = sorted(_cut_x(f) for f in mount.flexures)
    latch = [_cut_x(f) for f in mount.flexures if f.role == "latch"]
    if hollow is None or not latch:
        return whole
    ribs = []
    for a, b in zip(spans, spans[1:], strict=False):
        if latch[0] not in (a, b):
            continue
        gap = b[0] - a[1]
        if gap < rib_mm + 2 * HOLLOW_RIB_MARGIN_MM:
            continue
        # beside the latch's cut, where the seat plate is cut along the glass's middle (the
        # model: Pixel 7 0.037 / 0.061 deg there, 0.039 / 0.062 in the middle of the gap)
        x0 = a[1] + HOLLOW_RIB_MARGIN_MM if a == latch[0] else b[0] - HOLLOW_RIB_MARGIN_MM - rib_mm
        ribs.append((x0, x0 + rib_mm))
    if not ribs:
        return whole
    edges = [-half_x_mm, *(x for r in ribs for x in r), half_x_mm]
    cells = tuple((edges[i], edges[i + 1]) for i in range(0, len(edges), 2))
    reaching = [_cut_x(f) for f in mount.flexures if cut_reaches(f, hollow, yz)]
    for x0, x1 in cells:
        if not any(c[0] < x1 and x0 < c[1] for c in reaching):
            return whole
    return cells


def hollow_genus(
    mount: MountDims, hollow, yz, z_top_mm: float, cells: tuple[tuple[float, float], ...]
) -> int:
    """The handles the flexures' cuts and the closed hollow give the arm. Each cut opens to the
    pocket, and to the bed face too where it reaches past it (through the lid); a void with m
    mouths is m - 1 handles. Each cell of the hollow (`hollow_cells`) and the cuts that reach
    it are one void; a cut that reaches none is its own."""
    joined: dict[tuple[float, float], list[int]] = {cell: [] for cell in cells}
    alone = 0
    for f in mount.flexures:
        mouths = 1 + int(cut_top_z(f, yz) > z_top_mm)
        x0, x1 = _cut_x(f)
        into = (
            [c for c in cells if c[0] < x1 and x0 < c[1]]
            if hollow is not None and cut_reaches(f, hollow, yz)
            else []
        )
        if into:
            joined[into[0]].append(mouths)
        else:
            alone += mouths - 1
    return sum(sum(m) - 1 for m in joined.values() if m) + alone

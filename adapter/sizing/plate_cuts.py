"""Cuts and keeps in the cradle's plates (phone frame, mm): the link strips that tie a plate
cut back for its view to the end wall when the keep-out notches would leave it hanging on a
sliver of side wall, and the front plate's screen relief. Pure arithmetic; raises
ProfileError."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adapter.design import CAMERA_NAMES, CameraName, ResolvedDesign
from adapter.sizing.base import CUTTER_OVERLAP_MM
from adapter.sizing.base import fail as _fail

RELIEF_GRID_MM = 0.5
"""Spacing of the candidate edges of the screen relief."""
MIN_PLATE_LINK_MM2 = 30.0
"""Least section of side and end wall a plate (with its rail, arm and mirror, up to about 55 g
and the 2 N handling load of issue 11) may hang on: about 15 mm of 2 mm wall. The iPhones' old
2.0 x 3.7 mm link (7.4 mm^2) sagged about 1 deg under the rig's own weight."""
RELIEF_MARGIN_MM = 1.0
"""Plate kept between the screen relief and a pad, a window, a rail's foot or a cut-back."""
RELIEF_SIDE_FRAME_MM = 6.0
"""Plate kept along each side wall beside the screen relief: it carries the wall's link."""
RELIEF_MIN_MM = 4.0
"""A screen relief narrower or shallower than this is not worth the cut."""
LINK_STRIP_WIDTH_MM = 6.0
"""How far a link strip reaches in from the side wall's inner face over the cavity."""


@dataclass(frozen=True)
class LinkStrip:
    """A strip of plate kept (not cut back for the view) along one side wall from the plate's
    view cut-back to the end wall: x in `x_mm`, y in `y_mm`, z in `z_mm`."""

    camera: CameraName
    x_mm: tuple[float, float]
    y_mm: tuple[float, float]
    z_mm: tuple[float, float]
    side: float
    section_mm2: float


@dataclass(frozen=True)
class ScreenRelief:
    """A notch cut into the front plate from the cradle's open end, over the screen: x in
    `x_mm`, y from past the open end to `y_top_mm`, through the plate (z in `z_mm`)."""

    x_mm: tuple[float, float]
    y_top_mm: float
    z_mm: tuple[float, float]


def wall_link_mm2(
    gaps: list[tuple[str, float, float]], side: str, y0: float, y1: float, wall: float
) -> float:
    """Area (mm^2) of the `side` wall left between y0 and y1 by the keep-out gaps."""
    spans = sorted((a, b) for w_, a, b in gaps if w_ == side)
    free, y = 0.0, y0
    for a, b in spans:
        if a > y:
            free += min(a, y1) - y
        y = max(y, b)
        if y >= y1:
            break
    if y < y1:
        free += y1 - y
    return max(free, 0.0) * wall


def link_strips(
    d: ResolvedDesign,
    gaps: list[tuple[str, float, float]],
    steps: dict,
    length: float,
    half_x: float,
    plate_z: dict[CameraName, tuple[float, float]],
    outer_y: float,
    avoid: dict[CameraName, list],
) -> tuple[tuple[LinkStrip, ...], dict[str, float]]:
    """For each plate cut back for its view: the wall section it hangs on below the cut-back
    (both side walls); where that is under MIN_PLATE_LINK_MM2, a strip of plate kept along the
    side wall whose section up to the end wall is larger, clear of that plate's windows and
    recesses. Returns the strips and each plate's estimated link section. Raises ProfileError
    if no strip gets the plate over the threshold."""
    w, ov = d.wall_thickness_mm, CUTTER_OVERLAP_MM
    strips, sections = [], {}
    for n in CAMERA_NAMES:
        if n not in steps:
            sections[n] = math.inf
            continue
        y_cut = steps[n].y_start_mm
        base = sum(wall_link_mm2(gaps, s, -length, y_cut, w) for s in ("left", "right"))
        sections[n] = base
        if base >= MIN_PLATE_LINK_MM2:
            continue
        best = None
        for side, sx in (("left", -1.0), ("right", 1.0)):
            xs = sorted((sx * (half_x - LINK_STRIP_WIDTH_MM), sx * (half_x + w + ov)))
            if any(
                not (xs[1] < a or xs[0] > b or outer_y < c or y_cut > e) for a, c, b, e in avoid[n]
            ):
                continue
            # what the strip adds: its side wall above the cut-back, and the end wall under it
            sec = base + wall_link_mm2(gaps, side, y_cut, 0.0, w) + LINK_STRIP_WIDTH_MM * w
            if best is None or sec > best[0]:
                best = (sec, side, sx, xs)
        if best is None or best[0] < MIN_PLATE_LINK_MM2:
            raise _fail(
                d,
                "phone.keep_out",
                f"the {n} plate would hang on {base:.1f} mm^2 of side wall (below its view "
                f"cut-back), less than {MIN_PLATE_LINK_MM2:g} mm^2, and no link strip along a "
                "side wall helps; narrow a keep-out or move the mirrors further out",
            )
        sec, side, sx, xs = best
        sections[n] = sec
        strips.append(LinkStrip(n, (xs[0], xs[1]), (y_cut - ov, outer_y + ov), plate_z[n], sx, sec))
    return tuple(strips), sections


def screen_relief(
    d: ResolvedDesign,
    length: float,
    y_top: float,
    avoid: list,
    plate_z: tuple[float, float],
) -> ScreenRelief | None:
    """The largest rectangular notch in the front plate from the open end that keeps
    RELIEF_MARGIN_MM from everything in `avoid` (x0, y0, x1, y1: pads, windows, the rail's foot)
    and RELIEF_SIDE_FRAME_MM from the side walls, reaches no higher than `y_top` (the view
    cut-back) or the screen's top, and uncovers screen: None if none is RELIEF_MIN_MM wide and
    deep. The notch opens into the cradle's open end, so the cradle's genus does not change."""
    m = RELIEF_MARGIN_MM
    top = min(y_top - m, d.screen_y_mm[1])
    hw = d.body_width_mm / 2 - RELIEF_SIDE_FRAME_MM
    xs = np.arange(-hw, hw + 1e-9, RELIEF_GRID_MM)
    if len(xs) < 2:
        return None
    xa, xb = xs[:, None], xs[None, :]  # every pair of edges, xa < xb above the diagonal
    yt = np.full((len(xs), len(xs)), top)
    for a, c, b, _ in avoid:  # each thing over the notch's width lowers its top:
        # those pairs with xa < b + m and xb > a - m, a block of rows and columns (xs ascends)
        i = np.searchsorted(xs, b + m, side="left")
        j = np.searchsorted(xs, a - m, side="right")
        np.minimum(yt[:i, j:], c - m, out=yt[:i, j:])
    depth = yt + length
    area = (xb - xa) * depth
    ok = np.triu(np.ones(yt.shape, bool), 1) & (xb - xa >= RELIEF_MIN_MM)
    area = np.where(ok & (depth >= RELIEF_MIN_MM) & (area > 0.0), area, 0.0)
    k = int(np.argmax(area))  # the first of the largest, row by row
    if area.flat[k] <= 0.0:
        return None
    i, j = np.unravel_index(k, area.shape)
    return ScreenRelief((float(xs[i]), float(xs[j])), float(yt[i, j]), plate_z)

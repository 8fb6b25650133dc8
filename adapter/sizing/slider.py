"""Sizes of the slider's end stop and its play, in camera frame K (see `adapter.sizing.parts`).
Pure arithmetic.

The clamp screw's tip runs in a groove in the rail's face (the face it presses): the groove's
closed ends are the end stops, so with the screw in (even loosened a turn) the arm cannot leave
the rail; the arm goes on and off the rail with the screw backed out. Tightened, the screw
pushes the rail's chamfered side into the carriage's web slot: the slot's two edges and the
screw tip hold the rail across both transverse directions along the carriage's length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SCREW_MAJOR_UNDER_CLEARANCE_MM = 0.4
"""The screw's thread diameter is its clearance hole less this (an M3 in its 3.4 mm FDM hole)."""
STOP_GROOVE_DEPTH_MM = 1.0
"""Depth of the stop groove: two turns of an M3 (0.5 mm pitch) loosened leave the tip in it."""
LOOSENED_ENGAGEMENT_FRACTION = 0.5
"""The end-stop check takes the screw loosened until its tip is this far into the groove."""
SCALE_DEPTH_MM = 0.6
"""Depth of the scale's lines: three 0.2 mm layers (two at 0.3), so the slicer leaves them open
in the rail's top face (fabrication notes: at least 0.6 mm deep)."""
SCALE_LINE_NOZZLES = 1.25
"""A scale line is this many nozzle widths wide (0.5 mm at 0.4: wider than one 0.45 mm line)."""
SCALE_MAJOR_MM = 5.0
"""Every line a multiple of this from zero runs across both sides of the stop groove."""
SCALE_FONT_MM = 4.0
"""Height of the scale's digits: about the smallest text a 0.4 mm nozzle prints legibly
(fabrication notes); the rail head (a clearance hole and two walls, 7.4 mm for M3) holds it."""
SLIDER_PLAY_LIMIT_DEG = 0.1
"""Largest tilt the clamped carriage may have on its rail."""


@dataclass(frozen=True)
class StopGroove:
    """The groove in the rail's screw-side face (K, at slider offset 0)."""

    half_y_mm: float
    z_mm: tuple[float, float]
    depth_mm: float
    screw_radius_mm: float


def stop_groove(
    screw_clearance_hole_mm: float, slider_clearance_mm: float, clamp_z_mm: float, travel_mm: float
) -> StopGroove:
    """The groove for a screw at `clamp_z_mm` over +/- `travel_mm`."""
    r = (screw_clearance_hole_mm - SCREW_MAJOR_UNDER_CLEARANCE_MM) / 2
    reach = travel_mm + r + slider_clearance_mm
    return StopGroove(
        r + slider_clearance_mm,
        (clamp_z_mm - reach, clamp_z_mm + reach),
        STOP_GROOVE_DEPTH_MM,
        r,
    )


def clamped_play_deg(
    carriage_length_mm: float,
    slider_clearance_mm: float,
    rail_half_y_mm: float,
    slot_half_y_mm: float,
    web_half_y_mm: float,
) -> tuple[float, float]:
    """(clamped, unclamped) tilt (deg) of the carriage about the rail's cross axis (X_K, which
    turns the mirror in the figure plane) allowed by the fit clearances over the carriage's
    length. Clamped: the screw pushes the rail's chamfered side into the web slot; if the
    slot's two edges land on the two chamfers (the slot is wider than the web and narrower
    than the head) they centre it and the clamped play is zero, otherwise the rail keeps its
    clearance across Y. Unclamped: the clearance each side, both ways, over the length."""
    across = 2 * slider_clearance_mm
    unclamped = math.degrees(math.atan(across / carriage_length_mm))
    seated = web_half_y_mm < slot_half_y_mm < rail_half_y_mm
    clamped = 0.0 if seated else unclamped
    return clamped, unclamped


SCALE_NUMBER_MARGIN_MM = 0.4
"""Plastic kept between the numbers and the head's edges (one 0.4 mm line)."""
SCALE_MIN_FONT_MM = 3.0
"""Numbers shorter than this are left off (unreadable at a 0.4 mm nozzle)."""


def scale_number_band(
    rail_half_mm: float, chamfer_mm: float, strip_mm: float, line_depth_mm: float, groove_mm: float
) -> tuple[float, float] | None:
    """(lo, hi) across the rail head's -Y face (measured toward its screw-side face from the
    head's centre) where the numbers fit: the flat part of the face (the chamfer toward the
    web taken off), a margin from each edge, and clear of the stop groove where the strip
    beside it is too narrow to keep the numbers out of it. None if under `SCALE_MIN_FONT_MM`."""
    lo = -(rail_half_mm - chamfer_mm) + SCALE_NUMBER_MARGIN_MM
    hi = rail_half_mm - SCALE_NUMBER_MARGIN_MM
    if strip_mm < line_depth_mm + SCALE_NUMBER_MARGIN_MM:
        hi -= groove_mm
    return (lo, hi) if hi - lo >= SCALE_MIN_FONT_MM else None

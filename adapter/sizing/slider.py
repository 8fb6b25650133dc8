"""Sizes of the slider's shoe, end stop and play, in camera frame K (see
`adapter.sizing.parts`). Pure arithmetic.

The clamp screw does not touch the rail: it presses a shoe, a tongue cut free in the carriage's
clamp-side wall (open at the carriage's low end, its root toward the bed face), whose inner face
bears on the rail's face either side of the stop groove, as a gib does in a machine slide: the
load is spread over the shoe instead of the screw's tip denting and creeping into the PLA. A nub
on the shoe runs in the groove; the groove's closed ends are the end stops: with the screw in
(even loosened) the shoe cannot give, so the arm cannot leave the rail. With the screw backed
out the shoe flexes (`shoe_strain`) and the nub's ramps let the arm on and off. Tightened, the
screw pushes the rail's chamfered side into the carriage's web slot: the slot's two edges and the
shoe hold the rail across both transverse directions along the carriage's length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from adapter.sizing.base import CUTTER_OVERLAP_MM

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
SHOE_THICKNESS_MM = 1.2
"""Thickness of the shoe: three 0.4 mm lines (it stands as the arm prints)."""
SHOE_SLOT_MM = 0.8
"""Width of the slots beside and behind the shoe: twice the nozzle, so the slicer leaves them
open; behind it, room for the nub to ride over the rail's face."""
SHOE_NUB_MM = 0.8
"""Height of the nub over the shoe's face: clamped it stands this deep in the 1 mm groove (clear
of its floor); at rest, less the slider clearance, it catches the groove's ends; its 45 deg ramps
let it ride over the rail's face when the screw is backed out."""
SHOE_MARGIN_MM = 0.4
"""Plastic kept between the shoe's slots and the carriage's side walls (one 0.4 mm line)."""
SHOE_ROOT_MARGIN_MM = 1.0
"""The shoe's root stands this far inside the coupon's short carriage (so the coupon's slider
has it whole)."""
SHOE_LOOSENED_MM = 0.2
"""The end-stop check takes the screw backed this far off the shoe (a bit under half a turn)."""
SHOE_AREA_RATIO_MIN = 3.0
"""The shoe's bearing area on the rail is at least this many times the screw thread's section
(a cap screw's chamfered tip bears on less than its section)."""


@dataclass(frozen=True)
class ShoeDims:
    """The shoe in the clamp frame (`ClampDims`: x out through the wall from its inner face,
    y along K's Z from the screw's axis, z across the rail's face): x in [0, thickness], z within
    +-half_width, y from the carriage's low end `y_open_mm` to its root `y_root_mm`. The nub
    (x from -nub to 0) is `nub_half_mm` long and wide at its tip, its ramps 45 deg."""

    thickness_mm: float
    half_width_mm: float
    slot_mm: float
    y_open_mm: float
    y_root_mm: float
    nub_mm: float
    nub_half_mm: float
    back_slot_x_mm: tuple[float, float]  # the slot behind the shoe, clamp x
    strain: float  # bending strain when the nub rides over the rail's face
    bearing_mm2: float  # the shoe's face on the rail, either side of the groove
    genus_delta: int  # the shoe's slots join the nut slot to the carriage's channel


def shoe_strain(thickness_mm: float, deflection_mm: float, length_mm: float) -> float:
    """Bending strain 1.5 t d / L^2 of a cantilever of thickness t pushed d at length L."""
    return 1.5 * thickness_mm * deflection_mm / length_mm**2


def shoe_dims(
    wall_mm: float,
    cavity_y_mm: tuple[float, float],
    z_lo_mm: float,
    clamp_z_mm: float,
    short_carriage_mm: float,
    screw_radius_mm: float,
    groove_half_mm: float,
    slider_clearance_mm: float,
    clamp_kind: str,
) -> ShoeDims:
    """The shoe for a clamp screw at `clamp_z_mm` (K) on a carriage from `z_lo_mm`, its root
    within the coupon's short carriage."""
    half = (cavity_y_mm[1] - cavity_y_mm[0]) / 2 - SHOE_MARGIN_MM - SHOE_SLOT_MM
    y_open = z_lo_mm - clamp_z_mm
    y_root = y_open + short_carriage_mm - SHOE_ROOT_MARGIN_MM
    length = y_root  # root to the nub (on the screw's axis)
    ride = SHOE_NUB_MM - slider_clearance_mm
    t = SHOE_THICKNESS_MM
    back = (t, max(wall_mm, t + SHOE_SLOT_MM) + CUTTER_OVERLAP_MM)
    return ShoeDims(
        thickness_mm=t,
        half_width_mm=half,
        slot_mm=SHOE_SLOT_MM,
        y_open_mm=y_open,
        y_root_mm=y_root,
        nub_mm=SHOE_NUB_MM,
        nub_half_mm=screw_radius_mm,
        back_slot_x_mm=back,
        strain=shoe_strain(t, ride, length),
        bearing_mm2=2 * (half - groove_half_mm) * (y_root - y_open),
        genus_delta=-1 if clamp_kind == "nut" else 0,
    )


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
    """The groove for the shoe's nub (as wide as the screw, `ShoeDims`) at `clamp_z_mm` over
    +/- `travel_mm`: its ends stand a nub's half-length, its ramp and a clearance past it."""
    r = (screw_clearance_hole_mm - SCREW_MAJOR_UNDER_CLEARANCE_MM) / 2
    reach = travel_mm + r + SHOE_NUB_MM + slider_clearance_mm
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

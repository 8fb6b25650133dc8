"""Schema of the adapter's design (mirrors, slider, fits, fasteners), the user's targets and
the printer. Fits and fasteners are named, documented values with reasons; geometry code takes
them from the resolved design and never uses a bare number instead."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from adapter.profile.fields import Strict, choice, quantity


class Mirror(Strict):
    """The two square planar mirrors (the same stock for both cameras)."""

    side_mm: float = quantity("Mirror side l_m (square mirror).", ge=10, le=60)
    thickness_mm: float = quantity("Glass (or acrylic) thickness.", ge=0.5, le=6)
    kind: Literal["first_surface", "back_surface"] = Field(
        description="first_surface: reflects at its front face (no ghost image); back_surface: "
        "an ordinary mirror, reflecting at its rear face through the glass."
    )
    angle_deg: float = quantity(
        "Mirror angle beta between the mirror plane and the phone plane "
        "(45 makes the virtual axis parallel to the phone).",
        ge=30,
        le=75,
    )
    distance_mm: float = quantity(
        "b_m: camera centre to the centre of the reflecting plane, "
        "along the camera's optical axis.",
        ge=5,
        le=80,
    )


class Slider(Strict):
    """The baseline slider: each arm slides along the phone's normal on a rail."""

    travel_mm: float = quantity(
        "Slider travel each way around the design distance b_m.",
        ge=1,
        le=20,
        default=5.0,
        reason="+/-5 mm covers printing error and the paper's baseline tuning.",
    )
    tick_pitch_mm: float = quantity(
        "Spacing of the scale's lines on the rail.",
        ge=1,
        le=5,
        default=1.0,
        reason="1 mm steps make a setting repeatable by eye.",
    )


class Fits(Strict):
    """Print clearances, per side (0.4 mm nozzle FDM)."""

    phone_clearance_mm: float = quantity(
        "Gap between the phone body and the cradle, per side.",
        ge=0.05,
        le=1.5,
        default=0.3,
        reason="a sliding fit (0.2-0.3 mm per side on FDM) lets the phone slide in by hand; "
        "the clamp, not friction, holds it.",
    )
    mirror_pocket_clearance_mm: float = quantity(
        "Gap between the mirror's edges (and back) and its pocket, per side.",
        ge=0.05,
        le=1.0,
        default=0.25,
        reason="stock glass + 0.2-0.3 mm drops in without forcing.",
    )
    slider_clearance_mm: float = quantity(
        "Gap between a slider and its rail, per side.",
        ge=0.05,
        le=1.0,
        default=0.25,
        reason="sliding fit 0.2-0.3 mm per side on FDM.",
    )


class Fasteners(Strict):
    """The slider clamp: an M3 screw into a nut trap or a heat-set insert."""

    clamp: Literal["nut", "heat_set_insert"] = choice(
        "What the clamp screw threads into.",
        default="nut",
        reason="an M3 nut needs no soldering iron.",
    )
    screw_clearance_hole_mm: float = quantity(
        "Screw clearance hole diameter.",
        ge=1.5,
        le=8,
        default=3.4,
        reason="M3 clearance hole for FDM.",
    )
    screw_head_diameter_mm: float = quantity(
        "Screw head diameter.",
        ge=3,
        le=12,
        default=5.5,
        reason="ISO 4762 M3 socket head cap screw.",
    )
    screw_length_mm: float = quantity(
        "Clamp screw length.", ge=4, le=30, default=10.0, reason="M3x10, the commonest stock."
    )
    nut_across_flats_mm: float = quantity(
        "Nut size across flats.", ge=3, le=12, default=5.5, reason="ISO 4032 M3 nut."
    )
    nut_thickness_mm: float = quantity(
        "Nut thickness.", ge=1, le=8, default=2.4, reason="ISO 4032 M3 nut."
    )
    insert_hole_mm: float = quantity(
        "Hole diameter for the heat-set insert.",
        ge=2,
        le=8,
        default=4.0,
        reason="typical M3 x 4 insert; take the exact size from its data sheet.",
    )
    insert_length_mm: float = quantity(
        "Heat-set insert length.", ge=2, le=10, default=4.0, reason="typical M3 x 4 insert."
    )


class MirrorMount(Strict):
    """How each glass is held: it slides into its pocket along the mirror's slope, is pressed by
    two flexure springs onto three datum pads on its reflecting side, and a flexure latch stops
    it sliding out. No glue needed."""

    glass_thickness_tolerance_mm: float = quantity(
        "Tolerance (+/-) of the glass's thickness the pocket takes.",
        ge=0,
        le=1,
        default=0.2,
        reason="cut float and first-surface mirror glass is sold at +/-0.2 mm.",
    )
    preload_mm: float = quantity(
        "How far each spring is pushed down by the thinnest glass (the least preload travel).",
        ge=0.05,
        le=1,
        default=0.2,
        reason="0.2 mm of spring travel presses a 50 mm glass with over ten times its weight "
        "and still leaves a printed spring far below PLA's yield strain.",
    )
    latch_catch_mm: float = quantity(
        "How far the latch's catch rises past the rear face of the thinnest glass.",
        ge=0.3,
        le=2,
        default=0.6,
        reason="three 0.2 mm layers: a catch a fingernail presses down, that a knock does not "
        "ride over.",
    )
    flexure_thickness_mm: float = quantity(
        "Thickness of the printed springs and latch (their bending direction).",
        ge=0.8,
        le=3,
        default=1.2,
        reason="three 0.4 mm extrusions: stiff enough to preload, thin enough to stay under 2 % "
        "strain when the glass goes in.",
    )
    flexure_slot_mm: float = quantity(
        "Gap cut round each spring and the latch.",
        ge=0.4,
        le=2,
        default=0.6,
        reason="wider than one 0.4 mm extrusion, so the slicer leaves it open and the flexure "
        "prints free.",
    )


class Hood(Strict):
    """The optional stray-light hood on each arm: a printed visor past the mirror's far edge
    that stops the camera looking straight past the mirror (at the ceiling or the floor), kept
    out of every ray bundle of the stereo views; the glass slides in through a slot in it."""

    enabled: bool = choice(
        "Print a hood on each arm.",
        default=False,
        reason="off: every library phone passes the whole gate with it, but it adds 3-22 g per "
        "hood (17-60 g in all with the longer arms and rails, up to twice the plastic) and "
        "raises the mirrors' tilt under load (structure.mirror_tilt, already over its target); "
        "turn it on for rooms with lamps or windows in view: it cuts the view past the mirror "
        "from 20-35 % of each picture to 1-13 %.",
    )
    max_length_mm: float = quantity(
        "Longest visor past the mirror's far edge, along the edge of the reflected view "
        "(the hood is cut shorter where it already covers the camera's field of view).",
        ge=5,
        le=60,
        default=40.0,
        reason="covers the whole field of view of every library phone's cameras; a shorter "
        "hood is lighter and lets the edge of the picture see past it.",
    )


class Design(Strict):
    """The adapter's design: the optics-defining mirror pose and the print parameters."""

    mirror: Mirror = Field(description="The mirrors' stock and pose (beta, b_m).")
    slider: Slider = choice("Baseline slider.", default=Slider(), reason="see each field's reason.")
    fits: Fits = choice("Print fits.", default=Fits(), reason="see each field's reason.")
    fasteners: Fasteners = choice(
        "Clamp hardware.", default=Fasteners(), reason="see each field's reason."
    )
    mount: MirrorMount = choice(
        "How the glass is held in its pocket.",
        default=MirrorMount(),
        reason="see each field's reason.",
    )
    hood: Hood = choice(
        "The optional stray-light hood on each arm.",
        default=Hood(),
        reason="see each field's reason.",
    )
    wall_thickness_mm: float = quantity(
        "Smallest wall anywhere in a printed part.",
        ge=1.2,
        le=6,
        default=2.0,
        reason="1.2 mm is the FDM minimum; 2 mm (five 0.4 mm perimeters) keeps the arms stiff so "
        "the mirror angle holds.",
    )
    mirror_lip_mm: float = quantity(
        "How far the three datum pads reach over the mirror's edge.",
        ge=0.3,
        le=1.5,
        default=1.0,
        reason="holds the glass while covering little of it (at most 1.5 mm).",
    )
    mirror_lip_thickness_mm: float = quantity(
        "Thickness of the datum pads over the mirror's front face.",
        ge=0.4,
        le=3.0,
        default=0.8,
        reason="four 0.2 mm layers hold a glued mirror, and a lip stands proud of the glass by "
        "this much: every 0.1 mm of it shades about 0.1 mm more of the mirror's edge at "
        "the oblique angles these mirrors are seen at.",
    )
    camera_window_margin_mm: float = quantity(
        "Extra room around each camera's ray bundle where the cradle is cut away.",
        ge=0,
        le=10,
        default=1.0,
        reason="covers placement error of the phone in its cradle.",
    )


class Targets(Strict):
    """What the user needs from the stereo pair."""

    subject_height_m: float = quantity(
        "Height of the subject that must fit in both views.", gt=0.01, le=5
    )
    subject_along: Literal["phone_normal", "baseline"] = choice(
        "Direction of the subject's height: along the phone's normal, or along the baseline "
        "between the virtual cameras (projected across the view; they differ when the two "
        "cameras sit at different places across the phone).",
        default="phone_normal",
        reason="the paper's rig lies flat, its normal vertical, and a standing subject is "
        "vertical whatever the cameras' offsets.",
    )
    max_d_min_m: float = quantity(
        "Largest acceptable d_min: the subject must fit in both views from this distance on.",
        gt=0.05,
        le=50,
    )
    min_common_fov_pct: float = quantity(
        "Smallest acceptable common FOV, the paper's %FOV metric at d_min.", ge=0, le=100
    )
    min_baseline_mm: float = quantity(
        "Smallest acceptable baseline between the virtual cameras.", ge=0, le=500
    )


class Printer(Strict):
    """The FDM printer the parts are laid out for."""

    bed_x_mm: float = quantity(
        "Bed size in x.",
        ge=80,
        le=1000,
        default=250.0,
        reason="Prusa MK4 class bed (250 x 210 mm), a common size.",
    )
    bed_y_mm: float = quantity(
        "Bed size in y.",
        ge=80,
        le=1000,
        default=210.0,
        reason="Prusa MK4 class bed (250 x 210 mm), a common size.",
    )
    max_height_mm: float = quantity(
        "Largest print height.", ge=50, le=1000, default=210.0, reason="Prusa MK4 class printer."
    )
    nozzle_mm: float = quantity(
        "Nozzle diameter.", ge=0.1, le=1.2, default=0.4, reason="the common default nozzle."
    )
    filament_density_g_cm3: float = quantity(
        "Density of the filament, for the mass of each part (from its solid volume: an upper "
        "bound, a slicer's infill uses less).",
        ge=0.8,
        le=2.5,
        default=1.24,
        reason="PLA, the usual first material.",
    )

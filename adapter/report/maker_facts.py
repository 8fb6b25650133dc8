"""The maker's numbers of one build (`report.json` "maker"): what the adapter will measure,
what to buy and why, how long each part prints, where each screw goes and what the slider
does. Pure arithmetic on the facts the build already has; no CAD.
"""

from __future__ import annotations

import math

from adapter.design import ResolvedDesign

WORKING_FACTORS = (1.5, 2.0)
"""Working distances, as multiples of d_min, at which the report gives the depth error per
pixel (besides d_min itself and the target distance `targets.max_d_min_m`)."""
PRINT_RATE_G_PER_H = 11.0
"""A documented estimate of the print time from the part's solid mass (walls dominate thin
parts, so solid mass is the right measure). Measured with Debian's prusa-slicer (default
printer, 0.2 mm layers, 3 perimeters, 20 % infill) on the Mi A2's parts: an arm 81 min for
11.2 g (8.3 g/h), the cradle 145 min for 31.1 g (12.9 g/h), all three 11.2 g/h; so a part's
estimate is within about 30 %. Slice plate.3mf for the real figure."""
MINIMUM_PRINT_MIN = 10.0
"""Heating, homing and the first layer: the least a print takes."""


def print_settings_rows(nozzle_mm: float) -> tuple[tuple[str, str], ...]:
    """The print settings the fits, walls and the stiffness model assume (FDM, PLA): the ones
    plate.3mf carries (`adapter.cad.print_settings`, one source), for a `nozzle_mm` nozzle."""
    from adapter.cad import print_settings as ps

    brim = ", ".join(f"{mm:g} mm on the {n}" for n, mm in ps.BRIM_MM.items())
    return (
        ("nozzle", f"{nozzle_mm:g} mm"),
        ("material", "PLA at your filament's temperatures (about 200-215 C nozzle, 55-60 C bed)"),
        ("layer height", f"{ps.LAYER_OF_NOZZLE * nozzle_mm:g} mm"),
        ("perimeters (walls)", str(ps.PERIMETERS)),
        ("top / bottom layers", f"{ps.SOLID_LAYERS} / {ps.SOLID_LAYERS}"),
        ("infill", f"{ps.INFILL_PCT} % rectilinear (the stiffness check assumes solid parts)"),
        ("supports", "as each part's row above says (plate.3mf turns them off)"),
        ("brim", brim or "none"),
        ("elephant's foot compensation", f"{ps.ELEPHANT_FOOT_MM:g} mm (the fits are sized for it)"),
    )


MIRROR_SEARCH_TERMS = (
    "first surface mirror {side} x {side} mm",
    "front surface mirror glass {thickness} mm",
    "front surface aluminium mirror, cut to size",
)
"""Words that find first-surface (front-coated) mirror glass in shops: ordinary mirrors are
back-coated and give a ghost image."""
BACK_SURFACE_SEARCH_TERMS = ("glass mirror {side} x {side} mm, {thickness} mm thick",)


PHONE_CLAMP_PAD = {
    "item": "self-adhesive felt or TPU pad",
    "count": 1,
    "size": "about 5 mm across, 1 mm thick",
    "for": "the phone clamp's screw tip (nothing hard on the phone's edge)",
    "tolerance": "0.5-1.5 mm thick, at most 8 mm across",
    "search": ["self-adhesive felt pads 1 mm", "TPU bumper pads 1 mm"],
}
"""The pad assembly step 5 sticks on the phone clamp's screw tip (`adapter.sizing.seat`:
nothing hard touches the phone's finish)."""


def depth_error_mm_per_px(distance_m: float, focal_px: float, baseline_mm: float) -> float:
    """Depth change per pixel of disparity at `distance_m`: dZ = Z^2 / (f B), in mm."""
    z_mm = distance_m * 1000.0
    return z_mm * z_mm / (focal_px * baseline_mm)


def measurement(model: dict, target_m: float) -> dict:
    """Depth error per pixel of disparity at d_min, at the target distance and at working
    distances beyond d_min."""
    f, b, d_min = model["focal_px"], model["baseline_mm"], model["d_min_m"]
    rows = []
    if d_min is not None and b:
        rows.append({"distance_m": round(d_min, 3), "what": "d_min"})
        rows += [
            {"distance_m": round(k * d_min, 3), "what": f"{k:g} x d_min"} for k in WORKING_FACTORS
        ]
    if d_min is None or target_m > d_min:
        rows.append({"distance_m": target_m, "what": "the target distance"})
    rows.sort(key=lambda r: r["distance_m"])
    for r in rows:
        r["dz_per_px_mm"] = (
            round(depth_error_mm_per_px(r["distance_m"], f, b), 2) if b and f else None
        )
    return {
        "focal_px": round(f, 1),
        "baseline_mm": round(b, 2) if b else None,
        "depth_error": rows,
        "formula": "dZ = Z^2 / (f B) per pixel of disparity",
    }


def shopping(design: ResolvedDesign, bom: dict) -> list[dict]:
    """What to buy: each item with what it is for, its tolerance and search terms."""
    m = design.mirrors["front"]
    fits, f = design.fits, design.fasteners
    clear = fits.mirror_pocket_clearance_mm
    terms = MIRROR_SEARCH_TERMS if m.kind == "first_surface" else BACK_SURFACE_SEARCH_TERMS
    items = [
        {
            **bom["mirrors"],
            "for": "the two mirrors, one in each arm's pocket, reflecting side toward the camera",
            "tolerance": (
                f"side {m.side_mm - clear:.1f}-{m.side_mm + clear:.1f} mm (the pocket is "
                f"{m.side_mm + 2 * clear:.1f} mm), thickness {m.thickness_mm:g} mm "
                f"+/- {design.mount.glass_thickness_tolerance_mm:g} mm (what the pocket's "
                "springs are checked for)"
            ),
            "search": [
                t.format(side=f"{m.side_mm:g}", thickness=f"{m.thickness_mm:g}") for t in terms
            ],
        },
        {
            **bom["screws"],
            "for": "one phone clamp in the cradle's side wall and one slider clamp in each arm",
            "tolerance": f"length {f.screw_length_mm:g} mm or up to 2 mm longer",
            "search": [f"M3x{f.screw_length_mm:g} socket head cap screw ISO 4762"],
        },
        {
            **bom["nuts_or_inserts"],
            "for": "one behind each clamp screw (in the slot beside its hole)",
            "tolerance": "ISO 4032 (regular) nuts; thin nuts also fit"
            if f.clamp == "nut"
            else "the insert's data sheet must give the hole size in the profile",
            "search": ["M3 hex nut ISO 4032"] if f.clamp == "nut" else ["M3 heat set insert brass"],
        },
        PHONE_CLAMP_PAD,
        {
            **bom["tripod_nut"],
            "for": "the tripod socket: it slides into the slot in the foot under the phone",
            "tolerance": "a plain (finished) hex nut; a thin jam nut holds fewer threads",
            "search": ['1/4"-20 hex nut steel', "1/4 inch UNC camera tripod nut"],
        },
        {
            "item": "PLA filament",
            "count": 1,
            "size": f"{bom['filament_total_g']:.0f} g (solid; less with infill)",
            "for": "the three printed parts",
            "tolerance": "1.75 mm; matte black for the arms (a light or glossy arm beside the "
            "mirror scatters room light into the lens)",
            "search": ["matte black PLA filament 1.75 mm", "PLA filament 1.75 mm"],
        },
    ]
    return items


def print_times(parts: dict, filament_g: dict) -> dict:
    """Estimated print time per part (minutes), from its mass (`PRINT_RATE_G_PER_H`)."""
    out = {
        n: round(max(MINIMUM_PRINT_MIN, filament_g[n] / PRINT_RATE_G_PER_H * 60.0)) for n in parts
    }
    return {
        "minutes": out,
        "total_minutes": sum(out.values()),
        "source": f"estimate: {PRINT_RATE_G_PER_H:g} g per hour of solid PLA "
        "(slice plate.3mf in PrusaSlicer for the real time)",
    }


def slider(design: ResolvedDesign, model_over_slider: dict) -> dict:
    """The slider's travel, ticks and what each end does to the optics."""
    rows = [
        {"offset_mm": float(off), **{k: v for k, v in r.items()}}
        for off, r in sorted(model_over_slider.items(), key=lambda kv: float(kv[0]))
    ]
    return {
        "travel_mm": design.slider_travel_mm,
        "tick_pitch_mm": design.slider_tick_pitch_mm,
        "ticks_each_way": int(math.floor(design.slider_travel_mm / design.slider_tick_pitch_mm)),
        "design_b_m_mm": design.mirror_distance_mm,
        "over_travel": rows,
    }

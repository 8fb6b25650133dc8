"""PrusaSlicer settings carried in `plate.3mf`: one global set (Metadata/Slic3r_PE.config, the
"; key = value" lines PrusaSlicer writes) and per-object overrides
(Metadata/Slic3r_PE_model.config), as PrusaSlicer 2.5's 3MF reader takes them
(src/libslic3r/Format/3mf.cpp). The layer height is set per object: PrusaSlicer 2.5 gives each
object its own layer height and ignores the global one when slicing a 3MF from the command
line (checked in tests/test_print_settings.py).

Choices (0.4 mm nozzle, PLA):
- supports off everywhere: every part is laid out to print without them (`supports`); where a
  part would need some, they grow from the bed only, never inside the phone slot or a mirror
  pocket, where they would be trapped;
- a brim on the cradle, which stands on one narrow side wall (no skirt: the brim primes the
  nozzle, and the G-code then shows which part has one);
- 100 % infill and enough perimeters for a 2 mm wall to be all perimeters: the stiffness check
  models solid parts.
"""

from __future__ import annotations

from dataclasses import dataclass

from adapter.cad.assembly import PRINTED_PARTS, supports
from adapter.design import ResolvedDesign

LAYER_OF_NOZZLE = 0.5
"""Layer height as a share of the nozzle: 0.2 mm at 0.4 mm, the usual quality/strength balance."""
PERIMETERS = 4
"""Perimeters per wall: 4 x 0.45 mm extrusions fill a 2 mm wall (no sparse infill in it)."""
SOLID_LAYERS = 5
"""Top and bottom solid layers: 1 mm at 0.2 mm layers."""
INFILL_PCT = 100
"""Solid parts, as the stiffness check (adapter/structure) models them."""
ELEPHANT_FOOT_MM = 0.2
"""PrusaSlicer's first-layer shrink (`elefant_foot_compensation`, its spelling): the first
layer, squashed onto the bed, spreads about this much; the fits' clearances assume it is taken
back (Prusa's own PLA profiles use 0.2 mm; PrusaSlicer's bare default is 0)."""
BRIM_MM = {"cradle": 5.0}
"""Brim width per part: the cradle prints standing on one side wall, tall and narrow; the arms
lie on their flat backs and need none. Fits in the plate's `BED_GAP_MM`."""


@dataclass(frozen=True)
class PlateSettings:
    """Global settings and per-object overrides, as text values in a fixed order."""

    global_config: tuple[tuple[str, str], ...]
    per_object: dict[str, tuple[tuple[str, str], ...]]


def _num(x: float) -> str:
    return f"{x:g}"


def plate_settings(design: ResolvedDesign) -> PlateSettings:
    """The settings for the design's printer (nozzle, bed, height, filament density)."""
    p = design.printer
    layer = _num(LAYER_OF_NOZZLE * p.nozzle_mm)
    bx, by = _num(p.bed_x_mm), _num(p.bed_y_mm)
    global_config = (
        ("bed_shape", f"0x0,{bx}x0,{bx}x{by},0x{by}"),
        ("bottom_solid_layers", str(SOLID_LAYERS)),
        ("brim_width", "0"),
        ("elefant_foot_compensation", _num(ELEPHANT_FOOT_MM)),
        ("fill_density", f"{INFILL_PCT}%"),
        ("fill_pattern", "rectilinear"),  # PrusaSlicer refuses the others at 100 %
        ("filament_density", _num(p.filament_density_g_cm3)),
        ("filament_type", "PLA"),
        ("first_layer_height", layer),
        ("layer_height", layer),
        ("max_print_height", _num(p.max_height_mm)),
        ("nozzle_diameter", _num(p.nozzle_mm)),
        ("perimeters", str(PERIMETERS)),
        ("skirts", "0"),
        ("support_material", "0"),
        ("support_material_auto", "0"),
        ("top_solid_layers", str(SOLID_LAYERS)),
    )
    per_object = {}
    for name in PRINTED_PARTS:
        need, _ = supports(name, design)
        keys = [
            ("layer_height", layer),
            ("brim_width", _num(BRIM_MM.get(name, 0.0))),
            ("support_material", "1" if need else "0"),
            ("support_material_auto", "1" if need else "0"),
            ("support_material_buildplate_only", "1"),
        ]
        per_object[name] = tuple(keys)
    return PlateSettings(global_config, per_object)


def settings_facts(s: PlateSettings) -> dict:
    """The settings as report.json lists them: {"global": {key: value}, "per_object": {part:
    {key: value}}}, PrusaSlicer's keys and text values, as plate.3mf carries them."""
    return {
        "global": dict(s.global_config),
        "per_object": {n: dict(keys) for n, keys in s.per_object.items()},
    }


def print_config_text(s: PlateSettings) -> str:
    """Metadata/Slic3r_PE.config."""
    return "".join(f"; {k} = {v}\n" for k, v in s.global_config)


def model_config_text(s: PlateSettings, objects: list[tuple[str, int]]) -> str:
    """Metadata/Slic3r_PE_model.config for the 3MF's objects (name, triangle count), ids from
    1 in order, one volume (a model part) each."""
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n<config>\n']
    for i, (name, triangles) in enumerate(objects, start=1):
        out.append(f' <object id="{i}" instances_count="1">\n')
        out.append(f'  <metadata type="object" key="name" value="{name}"/>\n')
        for k, v in s.per_object.get(name, ()):
            out.append(f'  <metadata type="object" key="{k}" value="{v}"/>\n')
        out.append(f'  <volume firstid="0" lastid="{triangles - 1}">\n')
        out.append(f'   <metadata type="volume" key="name" value="{name}"/>\n')
        out.append('   <metadata type="volume" key="volume_type" value="ModelPart"/>\n')
        out.append("  </volume>\n </object>\n")
    out.append("</config>\n")
    return "".join(out)

"""Profiles for the CAD tests: every profile in phones/, and profiles at the ends of the schema's
ranges built from phones/mi_a2.yaml (written to a temporary folder).

Where an extreme combination is rejected (by the loader's rules or by the CAD's own size rules,
both with a clear message), the nearest buildable one is used; each entry says what changed.
"""

from __future__ import annotations

import copy
from pathlib import Path

import yaml

from adapter.profile.loader import load_profile_data

ROOT = Path(__file__).resolve().parents[1]
PHONES = sorted((ROOT / "phones").glob("*.yaml"))
BASE = ROOT / "phones" / "mi_a2.yaml"


def _set(data: dict, dotted: str, value) -> None:
    keys = dotted.split(".")
    for k in keys[:-1]:
        data = data.setdefault(k, {})
    data[keys[-1]] = value


EXTREMES: dict[str, dict] = {
    # smallest phone the schema allows (80 x 40 x 4 mm); the Mi A2's right-edge keep-out and
    # front camera position do not fit on it, so they are moved onto the small body
    "small_phone": {
        "phone.body": {"height_mm": 80, "width_mm": 40, "thickness_mm": 4, "corner_radius_mm": 0},
        "phone.keep_out": [{"name": "power", "side": "right", "start_mm": 30, "length_mm": 20}],
        "cameras.front.optical_centre": {"from_top_mm": 8, "from_left_mm": 28},
        "cameras.back.bump": None,
    },
    # largest phone (260 x 200 x 20 mm, 40 mm corners), thick 6 mm bump
    "large_phone": {
        "phone.body": {
            "height_mm": 260,
            "width_mm": 200,
            "thickness_mm": 20,
            "corner_radius_mm": 40,
        },
        "cameras.back.optical_centre": {"from_top_mm": 12, "from_left_mm": 60},
        "cameras.back.bump": {
            "centre_from_top_mm": 20,
            "centre_from_left_mm": 60,
            "width_mm": 30,
            "length_mm": 40,
            "height_mm": 6,
            "corner_radius_mm": 5,
        },
        "cameras.front.optical_centre": {"from_top_mm": 10, "from_left_mm": 100},
    },
    # smallest mirror the mount takes and thinnest glass at a shallow angle; b_m 24 mm, near
    # the nearest at which the 25 mm glass's arm clears the cradle at -travel, the front plate
    # keeps room for its pads' triangle and the views pass clear of the arm and the cradle (at
    # 20 mm 1.1 % of the front view is blocked). 38 deg, not the schema's 30: below
    # about 38 deg the reflected views fold back over the cradle's end and the gate's
    # occlusion check refuses the design (test_views_crossing_over_the_other_arm_fail_...)
    "small_mirror_38deg": {
        "design.mirror": {
            # 25 mm, not the schema's 10: the slide-in mount's springs on a smaller glass bend
            # past PLA's 2 % as it goes in (the sizing's check_mount refuses it)
            "side_mm": 25,
            "thickness_mm": 0.5,
            "kind": "first_surface",
            "angle_deg": 38,
            "distance_mm": 24,
        },
    },
    # largest mirror, thickest glass its springs hold, steepest angle, back-surface: b_m raised
    # to 60 mm, the nearest distance at which the arm clears the cradle at -travel
    "large_mirror_75deg_back_surface": {
        "design.mirror": {
            "side_mm": 60,
            # 2.5 mm, not the schema's 6: the springs hold a 60 mm glass on its pads with at
            # least 5 x its weight only up to about 2.9 mm (check_mount)
            "thickness_mm": 2.5,
            "kind": "back_surface",
            "angle_deg": 75,
            "distance_mm": 60,
        },
    },
    # longest slider travel at the finest tick pitch, heat-set inserts, thinnest walls, widest
    # clearances; window margin 4 mm (10, the schema's top, makes the front window reach the
    # end wall on the Mi A2)
    "long_travel_inserts": {
        "design.slider": {"travel_mm": 20, "tick_pitch_mm": 1},
        "design.mirror.distance_mm": 45,
        "design.fasteners": {"clamp": "heat_set_insert", "screw_length_mm": 12},
        "design.wall_thickness_mm": 1.2,
        "design.mirror_lip_mm": 1.5,
        "design.camera_window_margin_mm": 4,
        "design.fits": {
            "phone_clearance_mm": 1.5,
            "mirror_pocket_clearance_mm": 1.0,
            "slider_clearance_mm": 1.0,
        },
    },
    # thickest walls, bottom end clamped; b_m 34 mm so the thicker arm clears the cradle
    "thick_walls_bottom_clamp": {
        "design.mirror.distance_mm": 34,
        "design.wall_thickness_mm": 6,
        "design.fasteners": {"screw_length_mm": 20},
        "phone.clamp_end": "bottom",
        "cameras.back.optical_centre": {"from_top_mm": 150, "from_left_mm": 10},
        "cameras.back.bump": None,
        "cameras.front.optical_centre": {"from_top_mm": 150, "from_left_mm": 47.7},
        "phone.keep_out": [],
    },
}


def write_extreme(name: str, folder: Path) -> Path:
    """Write the extreme profile `name` as YAML in `folder` and return its path."""
    data = copy.deepcopy(load_profile_data(BASE)[0])  # merged: `extends` already resolved
    for key, value in EXTREMES[name].items():
        _set(data, key, copy.deepcopy(value))
    made_up = {"default": {"status": "estimated", "note": "schema-range test profile"}}
    for group in (data["cameras"]["front"], data["cameras"]["back"], data["phone"]["body"]):
        group["provenance"] = copy.deepcopy(made_up)
    for zone in data["phone"]["keep_out"]:
        zone.setdefault("provenance", {"status": "estimated", "note": "schema-range test"})
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path

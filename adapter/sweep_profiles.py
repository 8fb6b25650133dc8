"""Random valid profiles across the schema's ranges, for the design-space sweep.

`random_profile(rng)` draws every number uniformly within its schema range (camera and bump
positions within the drawn body), writes nothing and returns plain profile data. Draws that
break a cross-field rule are drawn again, so every returned profile loads; `draws` counts the
attempts. No CAD here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel

from adapter.profile.rules import buildability_problems
from adapter.profile.schema import Profile
from adapter.profile.schema_design import Mirror
from adapter.profile.schema_phone import Body


def _range(model: type[BaseModel], field: str) -> tuple[float, float]:
    lo = hi = None
    for meta in model.model_fields[field].metadata:
        lo = getattr(meta, "ge", getattr(meta, "gt", lo))
        hi = getattr(meta, "le", getattr(meta, "lt", hi))
    return float(lo), float(hi)


def _u(rng: np.random.Generator, model: type[BaseModel], field: str) -> float:
    lo, hi = _range(model, field)
    return round(float(rng.uniform(lo, hi)), 3)


def _camera(rng: np.random.Generator, h: float, w: float, with_bump: bool) -> dict:
    # Cameras live near the clamped end on real phones; anywhere in the top 40 % here.
    from_top = round(float(rng.uniform(2, 0.4 * h)), 3)
    from_left = round(float(rng.uniform(2, w - 2)), 3)
    hfov = round(float(rng.uniform(50, 100)), 2)
    vfov = round(hfov * float(rng.uniform(0.6, 0.85)), 2)
    cam = {
        "optical_centre": {"from_top_mm": from_top, "from_left_mm": from_left},
        "bump": None,
        "fov": {"horizontal_deg": hfov, "vertical_deg": vfov},
        "image": {"width_px": 4000, "height_px": 3000},
        "provenance": {"default": {"status": "estimated", "note": "random sweep"}},
    }
    if with_bump:
        size = float(rng.uniform(6, 20))
        half = size / 2
        cam["bump"] = {
            "centre_from_top_mm": round(min(max(from_top, half), h - half), 3),
            "centre_from_left_mm": round(min(max(from_left, half), w - half), 3),
            "width_mm": round(size, 3),
            "length_mm": round(size, 3),
            "height_mm": round(float(rng.uniform(0, 3)), 3),
            "corner_radius_mm": round(size / 4, 3),
        }
    return cam


@dataclass(frozen=True)
class Drawn:
    data: dict
    draws: int


def random_profile(rng: np.random.Generator, max_draws: int = 1000) -> Drawn:
    """A random profile that passes the schema and the cross-field rules.

    Raises RuntimeError if `max_draws` attempts all break a rule (the ranges do not combine)."""
    for attempt in range(1, max_draws + 1):
        h, w, t = (_u(rng, Body, f) for f in ("height_mm", "width_mm", "thickness_mm"))
        data = {
            "phone": {
                "name": f"sweep phone {attempt}",
                "body": {
                    "height_mm": h,
                    "width_mm": w,
                    "thickness_mm": t,
                    "corner_radius_mm": round(float(rng.uniform(0, min(w / 2 - 1, 15))), 3),
                    "provenance": {"default": {"status": "estimated", "note": "random sweep"}},
                },
                "keep_out": [],
            },
            "cameras": {"front": _camera(rng, h, w, False), "back": _camera(rng, h, w, True)},
            "design": {
                "mirror": {
                    "side_mm": _u(rng, Mirror, "side_mm"),
                    "thickness_mm": _u(rng, Mirror, "thickness_mm"),
                    "kind": str(rng.choice(["first_surface", "back_surface"])),
                    "angle_deg": _u(rng, Mirror, "angle_deg"),
                    "distance_mm": _u(rng, Mirror, "distance_mm"),
                }
            },
            "targets": {
                "subject_height_m": 1.8,
                "max_d_min_m": 6.0,
                "min_common_fov_pct": 10,
                "min_baseline_mm": 20,
            },
        }
        try:
            profile = Profile.model_validate(data)
        except ValueError:
            continue
        if not buildability_problems(profile, lambda _path: "sweep"):
            return Drawn(data, attempt)
    raise RuntimeError(f"no valid profile in {max_draws} draws")

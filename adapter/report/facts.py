"""Every number of the design-review report, as one JSON-ready dict (`report.json`).

The HTML and Markdown are rendered from these facts (`adapter.report.review`), so the three
never disagree. Nothing here reads the clock: a build date appears only when
SOURCE_DATE_EPOCH is set, so two builds of one profile give the same report.
"""

from __future__ import annotations

import importlib.metadata
import os
import platform
import time

import numpy as np

from adapter import __version__
from adapter.design import CAMERA_NAMES, ResolvedDesign
from adapter.measurement_prediction import predicted_errors
from adapter.optics_summary import closed_form_analysis
from adapter.profile.loader import LoadedProfile
from adapter.profile.summary import estimated_fields, estimated_pct
from analysis.stereo import Intrinsics, predicted_pair

LIBRARIES = (
    "build123d",
    "cadquery-ocp-novtk",
    "trimesh",
    "manifold3d",
    "numpy",
    "pydantic",
    "PyYAML",
    "matplotlib",
)


def versions() -> dict[str, str]:
    """The tool, Python, the libraries and the CAD kernel."""
    out = {"catadioptric-adapter": __version__, "python": platform.python_version()}
    for name in LIBRARIES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    try:
        import OCP

        out["OCCT (via OCP)"] = getattr(OCP, "__version__", "unknown")
    except ImportError:
        out["OCCT (via OCP)"] = "not installed"
    return out


def build_date() -> str | None:
    """ISO date from SOURCE_DATE_EPOCH, or None (no wall-clock time in the report)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if not epoch or not epoch.strip().isdigit():
        return None
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(int(epoch)))


def _vec(x) -> list[float]:
    return [round(float(v), 6) for v in np.asarray(x).ravel()]


def stereo_facts(design: ResolvedDesign, views) -> tuple[dict, object]:
    """The predicted calibration of the virtual pair (camera 1 = back, camera 2 = front)."""
    by_name = {v.name: v for v in views}
    intr = {
        n: Intrinsics(
            design.cameras[n].width_px, design.cameras[n].height_px, design.cameras[n].hfov_deg
        )
        for n in CAMERA_NAMES
    }
    back, front = by_name["back"], by_name["front"]
    pair = predicted_pair(
        back.virtual2phone, intr["back"], front.virtual2phone, intr["front"], back.flip_axis
    )
    facts = {
        "camera1": "back",
        "camera2": "front",
        "K1": pair.camera1.matrix().round(4).tolist(),
        "K2": pair.camera2.matrix().round(4).tolist(),
        "R": pair.rotation.round(9).tolist(),
        "T_mm": _vec(pair.translation_mm),
        "baseline_mm": round(pair.baseline_mm, 4),
        "rotation_angle_deg": round(pair.rotation_angle_deg, 4),
        "flip_image_axis": "x" if pair.flip_axis == 0 else "y",
        "distortion": "predicted zero (pinhole)",
    }
    return facts, pair


def tripod_nut_item() -> dict:
    """The tripod socket's nut (`adapter.sizing.tripod`)."""
    from adapter.sizing.tripod import TRIPOD_NUT_ACROSS_FLATS_MM, TRIPOD_NUT_THICKNESS_MM

    return {
        "item": '1/4"-20 UNC hex nut (ASME B18.2.2)',
        "count": 1,
        "size": f'7/16" ({TRIPOD_NUT_ACROSS_FLATS_MM:g} mm) across flats, '
        f'7/32" ({TRIPOD_NUT_THICKNESS_MM:g} mm) thick',
    }


def bom(design: ResolvedDesign, volumes_mm3: dict[str, float]) -> dict:
    """Bill of materials: mirrors, screws and nuts or inserts, the tripod nut, filament per
    part."""
    m = design.mirror_stock
    f = design.fasteners
    clamps = 3  # two slider clamps and the phone clamp
    holder = (
        {
            "item": "M3 hex nut (ISO 4032)",
            "count": clamps,
            "size": f"{f.nut_across_flats_mm:g} mm across flats, {f.nut_thickness_mm:g} mm",
        }
        if f.clamp == "nut"
        else {
            "item": "M3 heat-set insert",
            "count": clamps,
            "size": f"hole {f.insert_hole_mm:g} mm, length {f.insert_length_mm:g} mm",
        }
    )
    density = design.printer.filament_density_g_cm3
    filament = {n: round(v / 1000 * density, 2) for n, v in volumes_mm3.items()}
    return {
        "mirrors": {
            "item": f"{m.kind.replace('_', '-')} mirror, square",
            "count": 2,
            "size": f"{m.side_mm:g} x {m.side_mm:g} x {m.thickness_mm:g} mm",
        },
        "screws": {
            "item": f"M3 x {f.screw_length_mm:g} socket head cap screw (ISO 4762)",
            "count": clamps,
            "size": f"head {f.screw_head_diameter_mm:g} mm",
        },
        "nuts_or_inserts": holder,
        "tripod_nut": tripod_nut_item(),
        "filament_g": filament,
        "filament_total_g": round(sum(filament.values()), 2),
        "filament_density_g_cm3": density,
    }


def maker_facts(design: ResolvedDesign, facts: dict, screws: list[dict]) -> dict:
    """The maker's numbers (`adapter.report.maker_facts`) from the other facts; `screws` says
    how many clamp screws each part takes (found on the built parts)."""
    from adapter.report import maker_facts as mf

    return {
        "measurement": mf.measurement(facts["model_as_built"], design.targets.max_d_min_m),
        "shopping": mf.shopping(design, facts["bom"]),
        "print_time": mf.print_times(facts["parts"], facts["bom"]["filament_g"]),
        "slider": mf.slider(design, facts["model_over_slider"]),
        "screws": screws,
    }


def collect(
    loaded: LoadedProfile,
    design: ResolvedDesign,
    gate,
    views,
    cad: dict,
    files: dict[str, str],
    prediction: dict | None = None,
) -> tuple[dict, object]:
    """All facts of one build. `cad` is the CAD's own report (parts, supports); `files` maps
    each written file to its SHA-256; `prediction` is `predicted_errors(design)` where it was
    already computed (else it is computed here). Returns (facts, predicted stereo pair)."""
    from adapter.cad.print_settings import plate_settings, settings_facts

    stereo, pair = stereo_facts(design, views)
    volumes = {n: p["volume_mm3"] for n, p in cad["parts"].items()}
    poses = {
        str(off): {
            n: {
                "centre_mm": _vec(r.mirror2phone[:3, 3]),
                "normal": _vec(r.mirror2phone[:3, 2]),
                "offset_from_design_mm": r.offset_from_design_mm,
                "tilt_from_design_deg": r.tilt_from_design_deg,
            }
            for n, r in readings.items()
        }
        for off, readings in gate.poses.items()
    }
    occlusion = {
        str(off): {
            n: {
                "rays": r.rays,
                "blocked": r.blocked,
                "common_rays": r.common_rays,
                "common_blocked": r.common_blocked,
                "obstructions": [o.__dict__ for o in r.obstructions],
            }
            for n, r in results.items()
        }
        for off, results in gate.occlusion.items()
    }
    facts = {
        "status": "PASS" if gate.passed else "FAIL",
        "phone": design.phone_name,
        "profile": {
            "file": loaded.shown,
            "chain": list(loaded.chain),
            "overrides": list(loaded.overrides),
            "sha256": loaded.digest(),
            "resolved": loaded.profile.model_dump(mode="json"),
            "estimated_pct": round(estimated_pct(loaded.profile), 1),
            "estimated_fields": estimated_fields(loaded.profile),
        },
        "checks": [c.as_dict() for c in gate.checks],
        "closed_form": closed_form_analysis(design),
        "model_as_built": gate.model.as_dict(),
        "model_over_slider": {
            str(off): {
                "d_min_m": r.d_min_m,
                "baseline_mm": r.baseline_mm,
                "common_fov_pct": r.common_fov_pct,
            }
            for off, r in gate.model_by_offset.items()
        },
        "mirror_poses": poses,
        "clear_aperture_mm": {
            v.name: [round(v.mirror.size_u_mm, 3), round(v.mirror.size_v_mm, 3)] for v in views
        },
        "occlusion": occlusion,
        "parts": cad["parts"],
        "print_settings": settings_facts(plate_settings(design)),
        "bom": bom(design, volumes),
        "stereo_pair": stereo,
        "predicted_measurement_error": (
            prediction if prediction is not None else predicted_errors(design)
        ),
        "files_sha256": files,
        "versions": versions(),
        "build_date": build_date(),
    }
    return facts, pair

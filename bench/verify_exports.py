"""Independent checks of a build folder (`out/<phone>/`): what a reviewer runs on the exported
files alone, never on the tool's internals (this script imports nothing from `adapter/`).

It reads `report.json` only for what the report claims (the parts, their designed volume and
genus, the print settings, the profile's sizes, the design's beta and b_m, the gate's
tolerances) and checks the claims on the files:

- each STL: watertight, consistent winding, one body, positive volume within 0.5 % of the
  report's, the report's genus, lying on the bed (z min = 0) with the report's print size;
- `plate.3mf` (read as XML, not with the tool's reader): millimetres, one object per STL with
  the same triangles (up to its place on the bed), every object inside the bed and on it, and
  the PrusaSlicer settings the report lists (global and per object);
- `assembly.step` (OCCT through build123d): millimetres, one valid solid per part and the phone
  dummy, each printed part of the report's volume and genus, the phone dummy the profile's
  size, no two bodies intersecting by more than the gate's interference limit, and each
  mirror's reflecting plane (the datum pads' faces on the arm) at the designed beta and b_m
  within the gate's tolerance.

Run: python bench/verify_exports.py out/mi_a2 [out/other ...]. Prints one line per check and
exits 1 if any fails. All lengths in mm, angles in degrees.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import trimesh

sys.path.insert(0, str(Path(__file__).resolve().parent))  # its sibling modules, run as a script
from verify_common import (  # noqa: E402
    BED_Z_MM,
    NS_3MF,
    PLATE_MATCH_MM,
    SIZE_TOL_MM,
    VOLUME_REL_TOL,
    Result,
    _genus,
)
from verify_step import step_results  # noqa: E402


def mesh_results(name: str, mesh: trimesh.Trimesh, part: dict, where: str) -> list[Result]:
    """One printed part's mesh as reloaded (`where`: stl or 3mf) against its report entry."""
    vol, want = float(mesh.volume), float(part["volume_mm3"])
    err = abs(vol - want) / want
    return [
        Result(
            f"{where}.{name}.closed",
            bool(mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume),
            f"watertight {mesh.is_watertight}, winding {mesh.is_winding_consistent}",
            "watertight, consistent",
        ),
        Result(f"{where}.{name}.bodies", mesh.body_count == 1, str(mesh.body_count), "1"),
        Result(
            f"{where}.{name}.volume",
            vol > 0 and err <= VOLUME_REL_TOL,
            f"{vol:.1f} mm^3 ({err * 100:.3f} % off the report's {want:.1f})",
            f"> 0, within {VOLUME_REL_TOL * 100:g} %",
        ),
        Result(
            f"{where}.{name}.genus",
            _genus(mesh) == part["genus"],
            str(_genus(mesh)),
            str(part["genus"]),
        ),
    ]


def stl_results(folder: Path, report: dict) -> tuple[list[Result], dict[str, trimesh.Trimesh]]:
    out, meshes = [], {}
    for name, part in report["parts"].items():
        mesh = trimesh.load_mesh(folder / f"{name}.stl", file_type="stl")
        meshes[name] = mesh
        out += mesh_results(name, mesh, part, "stl")
        lo, hi = mesh.bounds
        out.append(
            Result(f"stl.{name}.on_bed", abs(lo[2]) <= BED_Z_MM, f"z min {lo[2]:.2e} mm", "0")
        )
        size = np.round(hi - lo, 2)
        want = np.asarray(part["print_size_mm"])
        out.append(
            Result(
                f"stl.{name}.print_size",
                bool(np.all(np.abs(size - want) <= SIZE_TOL_MM + 1e-9)),
                " x ".join(f"{s:g}" for s in size) + " mm",
                " x ".join(f"{s:g}" for s in want) + " mm (report)",
            )
        )
    return out, meshes


def read_3mf(path: Path) -> tuple[str, dict[str, trimesh.Trimesh], dict[str, str]]:
    """(unit, name -> mesh with its build item's transform applied, archive name -> text of
    the other files)."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("3D/3dmodel.model"))
        extra = {n: z.read(n).decode() for n in z.namelist() if n.startswith("Metadata/")}
    objects = {}
    for obj in root.iter(f"{NS_3MF}object"):
        v = [[float(e.get(k)) for k in "xyz"] for e in obj.iter(f"{NS_3MF}vertex")]
        f = [[int(e.get(k)) for k in ("v1", "v2", "v3")] for e in obj.iter(f"{NS_3MF}triangle")]
        objects[obj.get("id")] = (obj.get("name"), np.array(v), np.array(f))
    meshes = {}
    for item in root.iter(f"{NS_3MF}item"):
        name, v, f = objects[item.get("objectid")]
        m = np.eye(4)
        if item.get("transform"):
            t = [float(x) for x in item.get("transform").split()]
            m[:3, :3] = np.array(t[:9]).reshape(4, 3)[:3].T if len(t) == 12 else np.eye(3)
            m[:3, 3] = t[9:12]
        mesh = trimesh.Trimesh(v, f, process=True)
        mesh.apply_transform(m)
        meshes[name] = mesh
    return root.get("unit", "millimeter"), meshes, extra


def _config_values(text: str) -> dict[str, str]:
    return dict(re.findall(r"^; (\S+) = (.*)$", text, flags=re.M))


def _object_settings(text: str) -> dict[str, dict[str, str]]:
    out = {}
    for obj in ET.fromstring(text).iter("object"):
        keys = {m.get("key"): m.get("value") for m in obj.findall("metadata")}
        out[keys.pop("name")] = keys
    return out


def plate_results(folder: Path, report: dict, stls: dict[str, trimesh.Trimesh]) -> list[Result]:
    unit, meshes, extra = read_3mf(folder / "plate.3mf")
    out = [Result("3mf.unit", unit == "millimeter", unit, "millimeter")]
    names = sorted(report["parts"])
    out.append(
        Result("3mf.objects", sorted(meshes) == names, ", ".join(sorted(meshes)), ", ".join(names))
    )
    printer = report["profile"]["resolved"]["printer"]
    bed = (printer["bed_x_mm"], printer["bed_y_mm"])
    for name in names:
        if name not in meshes:
            continue
        mesh, stl = meshes[name], stls[name]
        out += mesh_results(name, mesh, report["parts"][name], "3mf")
        lo, hi = mesh.bounds
        inside = lo[0] >= 0 and lo[1] >= 0 and hi[0] <= bed[0] and hi[1] <= bed[1]
        out.append(
            Result(
                f"3mf.{name}.on_bed",
                bool(inside and abs(lo[2]) <= BED_Z_MM),
                f"x {lo[0]:.1f}..{hi[0]:.1f}, y {lo[1]:.1f}..{hi[1]:.1f}, z min {lo[2]:.1e} mm",
                f"inside 0..{bed[0]:g} x 0..{bed[1]:g}, z min 0",
            )
        )
        same = len(mesh.faces) == len(stl.faces)
        if same:  # the same triangles, moved to its place on the bed
            shift = mesh.bounds[0] - stl.bounds[0]
            a = np.sort(np.round((mesh.triangles - shift).reshape(-1, 9), 4), axis=0)
            b = np.sort(np.round(stl.triangles.reshape(-1, 9), 4), axis=0)
            dev = float(np.abs(a - b).max())
            same = dev <= PLATE_MATCH_MM + 1e-4  # rounding to 1e-4 above
        out.append(
            Result(
                f"3mf.{name}.same_as_stl",
                bool(same),
                f"{len(mesh.faces)} vs {len(stl.faces)} triangles",
                "the STL's triangles, translated",
            )
        )
    want = report.get("print_settings")
    if want is None:
        out.append(Result("3mf.settings", False, "report.json lists none", "the report's settings"))
        return out
    got_global = _config_values(extra.get("Metadata/Slic3r_PE.config", ""))
    diff = {k: (got_global.get(k), v) for k, v in want["global"].items() if got_global.get(k) != v}
    out.append(
        Result(
            "3mf.settings.global",
            not diff,
            f"{len(want['global']) - len(diff)} of {len(want['global'])} as listed"
            + (f"; differ (file, report): {diff}" if diff else ""),
            "every setting the report lists",
        )
    )
    got_obj = _object_settings(extra.get("Metadata/Slic3r_PE_model.config", "<config/>"))
    for name, keys in want["per_object"].items():
        got = got_obj.get(name, {})
        diff = {k: (got.get(k), v) for k, v in keys.items() if got.get(k) != v}
        out.append(
            Result(
                f"3mf.settings.{name}",
                not diff,
                "as listed" if not diff else f"differ (file, report): {diff}",
                "the report's per-object settings",
            )
        )
    return out


def verify(folder: Path, with_step: bool = True) -> list[Result]:
    """Every check of the build folder `folder` (see the module docstring)."""
    report = json.loads((folder / "report.json").read_text())
    out, stls = stl_results(folder, report)
    out += plate_results(folder, report, stls)
    if with_step:
        out += step_results(folder, report)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, help="build folders (out/<phone>/)")
    parser.add_argument("--no-step", action="store_true", help="skip the STEP (its import is slow)")
    args = parser.parse_args()
    failed = 0
    for folder in args.folders:
        print(f"{folder}:")
        for r in verify(folder, not args.no_step):
            print("  " + r.line())
            failed += not r.passed
    print(f"{failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

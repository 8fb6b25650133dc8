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
import itertools
import json
import math
import re
import sys
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass
from pathlib import Path

import manifold3d
import numpy as np
import trimesh

NS_3MF = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"
VOLUME_REL_TOL = 0.005
"""A reloaded mesh's volume within 0.5 % of the report's (the B-rep solid's)."""
BED_Z_MM = 1e-6
"""A print lies on z = 0 to within this."""
SIZE_TOL_MM = 0.01
"""The report rounds print sizes to 0.01 mm."""
PLATE_MATCH_MM = 1e-5
"""The 3MF writes vertices to 1e-6 mm: an object matches its STL (float32) to this."""
STEP_CHORD_MM = 0.01
"""Chord tolerance of the STEP solids' tessellation for the interference check: finer than
the gate's meshes, so mesh noise stays under the limit."""
SEARCH_DEG, SEARCH_MM = 5.0, 2.0
"""Window round the designed mirror plane in which the datum faces are looked for; what is
found there is then measured against the gate's much smaller tolerance."""


@dataclass(frozen=True)
class Result:
    """One check: its name, whether it passed, the figure found and the target."""

    name: str
    passed: bool
    value: str
    target: str

    def line(self) -> str:
        return (
            f"{'pass' if self.passed else 'FAIL'}  {self.name}: {self.value} (target {self.target})"
        )


def _genus(mesh: trimesh.Trimesh) -> int:
    return int(round((2 - mesh.euler_number) / 2))


def _manifold(mesh: trimesh.Trimesh) -> manifold3d.Manifold:
    return manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.asarray(mesh.vertices, np.float32),
            tri_verts=np.asarray(mesh.faces, np.uint32),
        )
    )


def _limit(report: dict, check: str, pattern: str) -> list[float]:
    """Numbers read off the target text of the report's check `check` (the gate's tolerance)."""
    for c in report["checks"]:
        if c["name"].startswith(check):
            found = re.findall(pattern, c["target"])
            if found:
                return [float(x) for x in (found[0] if isinstance(found[0], tuple) else found)]
    raise ValueError(f"report.json has no check {check} with a target like {pattern!r}")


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


def _step_meshes(solids: dict) -> dict[str, trimesh.Trimesh]:
    out = {}
    for name, s in solids.items():
        verts, tris = s.tessellate(STEP_CHORD_MM, math.radians(5.0))
        out[name] = trimesh.Trimesh(
            np.array([tuple(v) for v in verts]), np.array(tris, dtype=np.int64), process=True
        )
    return out


def designed_planes(report: dict) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per camera: (camera centre, optical axis, reflecting plane's normal toward the camera)
    in the phone frame, from the profile as docs/architecture.md defines the frames: origin at
    the clamped end's centre, +y out of it, +z the screen's normal; the camera centre on the
    lens (the bump's top where it has one); x seen from the screen for the front camera and
    from the back for the back one; a phone clamped at its bottom turned 180 deg about z."""
    prof = report["profile"]["resolved"]
    body = prof["phone"]["body"]
    w, t = body["width_mm"], body["thickness_mm"]
    beta = math.radians(prof["design"]["mirror"]["angle_deg"])
    out = {}
    for cam, s in (("front", 1.0), ("back", -1.0)):
        c = prof["cameras"][cam]
        oc = c["optical_centre"]
        x, y = (oc["from_left_mm"] - w / 2) * s, -oc["from_top_mm"]
        if prof["phone"]["clamp_end"] == "bottom":  # turned 180 deg about z
            x, y = -x, -(body["height_mm"] - oc["from_top_mm"])
        z = s * (t / 2 + (c.get("bump") or {}).get("height_mm", 0.0))
        axis = np.array([0.0, 0.0, s])
        normal = np.array([0.0, math.sin(beta), 0.0]) - math.cos(beta) * axis
        out[cam] = (np.array([x, y, z]), axis, normal)
    return out


def _datum_plane(arm, normal: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """The plane of the arm's datum faces: planar faces facing -normal (toward the glass)
    within the search window of the designed plane through `point`; the coplanar group nearest
    the design. Returns (point on it, its normal toward the camera, how many faces)."""
    from build123d import GeomType

    found = []
    for f in arm.faces():
        if f.geom_type != GeomType.PLANE:
            continue
        n = np.array(tuple(f.normal_at(f.center())))
        c = np.array(tuple(f.center()))
        if n @ -normal < math.cos(math.radians(SEARCH_DEG)):
            continue
        offset = float((c - point) @ normal)
        if abs(offset) <= SEARCH_MM:
            found.append((offset, f, -n))
    groups: dict[float, list] = {}
    for offset, f, n in found:
        key = next((k for k in groups if abs(k - offset) < 1e-4), offset)
        groups.setdefault(key, []).append((f, n))
    candidates = [(abs(k), k, g) for k, g in groups.items() if len(g) >= 3]
    if not candidates:
        raise ValueError("no three coplanar datum faces near the designed plane")
    _, _, group = min(candidates, key=lambda c: c[0])
    pts = np.vstack([[tuple(v) for v in f.vertices()] for f, _ in group])
    centre = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centre)
    n = vt[2] if vt[2] @ group[0][1] > 0 else -vt[2]
    return centre, n, len(group)


def step_results(folder: Path, report: dict) -> list[Result]:
    from build123d import import_step

    path = folder / "assembly.step"
    text = path.read_text(errors="replace")
    out = [
        Result(
            "step.unit",
            "SI_UNIT(.MILLI.,.METRE.)" in text,
            "mm" if "SI_UNIT(.MILLI.,.METRE.)" in text else "not mm",
            "mm",
        )
    ]
    root = import_step(str(path))
    solids = {s.label: s for s in root.children}
    names = sorted([*report["parts"], "phone_dummy"])
    out.append(
        Result("step.bodies", sorted(solids) == names, ", ".join(sorted(solids)), ", ".join(names))
    )
    for name, s in solids.items():
        ok = len(s.solids()) == 1 and s.is_valid
        out.append(
            Result(
                f"step.{name}.solid",
                ok,
                f"{len(s.solids())} solid(s), valid {s.is_valid}",
                "one valid solid",
            )
        )
        if name in report["parts"]:
            want = report["parts"][name]["volume_mm3"]
            err = abs(s.volume - want) / want
            out.append(
                Result(
                    f"step.{name}.volume",
                    err <= VOLUME_REL_TOL,
                    f"{s.volume:.1f} mm^3 ({err * 100:.3f} % off the report's)",
                    f"within {VOLUME_REL_TOL * 100:g} %",
                )
            )
    prof = report["profile"]["resolved"]
    body = prof["phone"]["body"]
    if "phone_dummy" in solids:
        bumps = sum(
            (prof["cameras"][c].get("bump") or {}).get("height_mm", 0.0) for c in ("front", "back")
        )
        want = np.array([body["width_mm"], body["height_mm"], body["thickness_mm"] + bumps])
        bb = solids["phone_dummy"].bounding_box()
        got = np.array([bb.size.X, bb.size.Y, bb.size.Z])
        out.append(
            Result(
                "step.phone_dummy.size",
                bool(np.all(np.abs(got - want) <= SIZE_TOL_MM)),
                " x ".join(f"{v:.2f}" for v in got) + " mm",
                " x ".join(f"{v:.2f}" for v in want) + " mm (profile: body, bumps)",
            )
        )
    (limit,) = _limit(report, "assembly.interference", r"<= ([0-9.eE+-]+) mm\^3")
    meshes = _step_meshes(solids)
    for name, part in report["parts"].items():
        if name in meshes:  # the solid as the STEP holds it, triangulated here
            m = meshes[name]
            out.append(
                Result(
                    f"step.{name}.genus",
                    bool(m.is_watertight) and _genus(m) == part["genus"],
                    f"{_genus(m)} (watertight {m.is_watertight})",
                    str(part["genus"]),
                )
            )
    for (na, a), (nb, b) in itertools.combinations(sorted(meshes.items()), 2):
        vol = float((_manifold(a) ^ _manifold(b)).volume())
        out.append(
            Result(
                f"step.interference.{na}.{nb}",
                vol <= limit,
                f"{vol:.4f} mm^3",
                f"<= {limit:g} mm^3",
            )
        )
    tol_mm, tol_deg = _limit(report, "geometry.mirror_pose", r"<= ([0-9.]+) mm, <= ([0-9.]+) deg")
    for cam, (centre, axis, normal) in designed_planes(report).items():
        arm = solids.get(f"arm_{cam}")
        if arm is None:
            continue
        d = prof["design"]["mirror"]
        point = centre + d["distance_mm"] * axis
        try:
            p, n, count = _datum_plane(arm, normal, point)
        except ValueError as exc:
            out.append(Result(f"step.mirror_plane.{cam}", False, str(exc), "the datum pads' plane"))
            continue
        beta = math.degrees(math.acos(abs(float(n @ np.array([0.0, 0.0, 1.0])))))
        b_m = float((p - centre) @ n / (axis @ n))
        db, dd = abs(beta - d["angle_deg"]), abs(b_m - d["distance_mm"])
        out.append(
            Result(
                f"step.mirror_plane.{cam}",
                db <= tol_deg and dd <= tol_mm,
                f"beta {beta:.4f} deg, b_m {b_m:.4f} mm from {count} datum faces "
                f"({db:.4f} deg, {dd:.4f} mm off)",
                f"{d['angle_deg']:g} deg, {d['distance_mm']:g} mm "
                f"within {tol_deg:g} deg, {tol_mm:g} mm",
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
